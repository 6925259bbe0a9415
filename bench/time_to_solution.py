#!/usr/bin/env python3
"""Time to solution of one data set (`make data SCALE=...`): every stage, from the files' own records.

usage: time_to_solution.py DATA_DIR [--output bench/time_to_solution.json] [--make-wall SECONDS] [--note TEXT]

Reads the sample files (<sample>.sample.nc: the preparation stages with steps and wall time,
and the phase split) and the test histories (<test>.nc: wall time, steps, phase split, the
time step and its factor, the inertial number of the shear, threads, and what the test gave: the
void ratio before shear, the largest q, the cycle of initial liquefaction) that `liqdem run all` wrote, and
prints a table; --output writes the same as JSON (atomically).  --make-wall adds the wall
time of the whole `make data` as measured outside (interpreter start-up and file checks
included); --note records how the runs were made (e.g. that they shared the machine).
Particle-steps/s is N * steps / wall of the stage.
"""
import argparse
import json
import os
import sys
import time

import xarray as xr

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "src"))
from liqdem.ncio import portable_path  # noqa: E402


def stages(d):
    rows = []
    for s in ("UC1", "UC2", "UC3"):
        f = os.path.join(d, f"{s}.sample.nc")
        if not os.path.exists(f):
            continue
        with xr.open_dataset(f) as ds:
            n = int(ds.sizes["particle"])
            for st in json.loads(ds.attrs["preparation_stages"]):
                rows.append({"stage": f"prepare {s}: {st['name']}", "n_particles": n, "steps": int(st["steps"]),
                             "wall_s": float(st["wall_s"])})
            rows[-1]["phases"] = json.loads(ds.attrs.get("preparation_phase_wall_s", "{}"))
    for t in ("UC1", "UC2", "UC3", "UC1-cyclic"):
        f = os.path.join(d, f"{t}.nc")
        if not os.path.exists(f):
            continue
        with xr.open_dataset(f) as ds:
            n = int(ds.attrs["n_particles"])
            integration = json.loads(ds.attrs["config"])["integration"]
            steps = int(ds["step"].values[-1] - ds["step"].values[0])
            inum = ds["inertial_number"].values
            rows.append({"stage": f"test {t}", "n_particles": n, "steps": steps, "wall_s": float(ds.attrs["test_wall_s"]),
                         "phases": json.loads(ds.attrs.get("phase_wall_s", "{}")), "threads": int(ds.attrs["threads"]),
                         "dt_median_s": float(ds["dt"].median()), "inertial_number_median": float(xr.DataArray(inum).median()),
                         "density_scale": integration["density_scale"], "dt_fraction": integration["dt_fraction"],
                         "end_reason": ds.attrs.get("end_reason", ""),
                         # what the run produced, to set beside another run of the same data set
                         "void_ratio_before_shear": float(ds.attrs["void_ratio_before_shear"]),
                         "q_max_Pa": float(ds["q"].max()),
                         **({"initial_liquefaction_cycle": int(ds.attrs["initial_liquefaction_cycle"])}
                            if t == "UC1-cyclic" else {})})
    for r in rows:
        r["particle_steps_per_s"] = r["n_particles"] * r["steps"] / r["wall_s"] if r["wall_s"] > 0 else None
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data_dir", help="folder written by `liqdem run all` (e.g. data/paper)")
    ap.add_argument("--output", default=None, help="JSON file to write (atomically)")
    ap.add_argument("--make-wall", type=float, default=None, help="wall time of the whole make data (s), measured outside")
    ap.add_argument("--note", default="", help="how the runs were made, kept in the JSON (e.g. 'shared the 2 cores with ...')")
    a = ap.parse_args(argv)
    rows = stages(a.data_dir)
    if not rows:
        print(f"{a.data_dir}: no sample or history files", file=sys.stderr)
        return 2
    total = sum(r["wall_s"] for r in rows)
    print(f"{'stage':42s} {'N':>6s} {'steps':>9s} {'wall [s]':>9s} {'M p-steps/s':>11s}")
    for r in rows:
        print(f"{r['stage']:42s} {r['n_particles']:6d} {r['steps']:9d} {r['wall_s']:9.1f} {r['particle_steps_per_s'] / 1e6:11.2f}")
    print(f"{'sum of the stages':42s} {'':6s} {'':9s} {total:9.1f}  ({total / 60:.1f} min)")
    if a.make_wall:
        print(f"{'make data (measured outside)':42s} {'':6s} {'':9s} {a.make_wall:9.1f}  ({a.make_wall / 60:.1f} min)")
    if a.output:
        doc = {"date_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "data_dir": portable_path(os.path.abspath(a.data_dir)),
               "nproc": os.cpu_count(), "stages": rows, "sum_of_stages_s": total, "make_data_wall_s": a.make_wall,
               "steps_total": sum(r["steps"] for r in rows),
               "particle_steps_total": sum(r["steps"] * r["n_particles"] for r in rows), "note": a.note}
        tmp = f"{a.output}.tmp{os.getpid()}"
        with open(tmp, "w") as f:
            json.dump(doc, f, indent=1)
        os.replace(tmp, a.output)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
