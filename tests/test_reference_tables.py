"""The book's reference tables (liqdem.studies.reference_tables) and that every new figure function
draws a labelled figure from the committed files."""

import matplotlib
import numpy as np
import pytest
import xarray as xr

from liqdem import knobs, presets
from liqdem.studies import benchmarks as bm
from liqdem.studies import ensemble_plots, figures, paper_size as ps, preparation_plots, reference_tables as ref
from liqdem.studies.sources import beyond_dir, load_beyond

matplotlib.use("Agg")


def test_knob_rows_spell_every_knob_three_ways():
    rows, header = ref.knob_rows()
    assert len(rows) == len(knobs.KNOBS) and len(header) == 4
    k = knobs.KNOBS[0]
    assert rows[0][0].startswith(f"<code>{k.name}</code><br>") and rows[0][2] == ref.APPLIES[k.tests]


def test_xfail_rows_read_the_literals_of_a_test_file(tmp_path):
    from liqdem import claims
    cid = claims.ids()[0]
    f = tmp_path / "test_x.py"
    f.write_text(f"XFAIL_QUICK = {{{cid!r}: ('partly', 'too small'), 'no-such-claim': ('partly', 'x')}}\nOTHER = 1\n")
    rows, header = ref.xfail_rows(f)
    assert rows == [["quick", cid, "partly", "too small"]] and len(header) == 4
    assert ref.xfail_rows()[0], "the committed test of the claims lists its expected failures"


def test_file_tables(tmp_path):
    xr.Dataset({"a": ("seed", [1.0, 2.0])}, attrs={"kind": "ensemble", "git_commit": "0123456789abcdef",
                                                  "created": "2026-12-24T10:11:12+00:00"}).to_netcdf(tmp_path / "e.nc")
    rows, _ = ref.beyond_file_rows(tmp_path)
    assert rows == [["e.nc", "0123456789", "–", "ensemble", "seed 2", "2026-12-24T10:11"]]
    assert ref.dirty_files(tmp_path) == []
    xr.Dataset(attrs={"kind": "ensemble", "git_commit": "0123456789abcdef", "created": "2026-12-24T10:11:12+00:00",
                      "source_commits": "fedcba9876543210-dirty, 0123456789abcdef"}).to_netcdf(tmp_path / "f.nc")
    xr.Dataset(attrs={"kind": "derived", "git_commit": "0123456789abcdef-dirty", "created": "2026-12-24T10:11:12+00:00",
                      "cases_git_commit": "0123456789abcdef"}).to_netcdf(tmp_path / "g.nc")
    rows, header = ref.beyond_file_rows(tmp_path)
    assert header[2] == "runs made by" and rows[1][2] == "0123456789, fedcba9876-dirty" and rows[2][2] == "0123456789"
    assert ref.dirty_files(tmp_path) == ["f.nc", "g.nc"]
    for f in ("f.nc", "g.nc"):
        (tmp_path / f).unlink()
    (tmp_path / "run.ckpt.nc").write_text("")        # a run in progress: not listed
    rows, _ = ref.data_file_rows(tmp_path)
    assert [r[0] for r in rows] == ["e.nc"] and rows[0][5].endswith("problems")
    assert len(ref.beyond_file_rows(beyond_dir())[0]) == len(list(beyond_dir().glob("*.nc")))
    h = {"UC1": xr.Dataset(attrs={"scale": "ci", "n_particles": 1000, "void_ratio_before_shear": 0.75123,
                                  "end_reason": "axial_strain_max", "git_commit": "abcdef0123456789", "created": "now"})}
    assert ref.run_rows(h)[0][0] == ["UC1", "ci", 1000, "0.7512", "axial_strain_max", "abcdef0123", "now"]


def test_cost_rows_take_seed_medians_and_the_paper_stages():
    size = load_beyond("size.nc")
    tts = {"stages": [{"stage": "prepare UC1", "wall_s": 120.0}, {"stage": "test UC1", "wall_s": 300.0},
                      {"stage": "test UC1-cyclic", "wall_s": 600.0}]}
    rows, header = ref.cost_rows(size, tts)
    assert rows[-1] == ["paper", f"{presets.SCALES['paper']}", "2", "2", "5", "10"]
    prep = size.sel(scale="ci")["preparation_wall_s"].sum("size_test").values / 60
    assert rows[0][3] == f"{np.median(prep):.0f}" and len(header) == 6


def test_the_cyclic_share_is_of_the_scales_that_ran_it():
    size = load_beyond("size.nc")
    tts = {"stages": [{"stage": "prepare UC1", "wall_s": 120.0}, {"stage": "test UC1", "wall_s": 300.0},
                      {"stage": "test UC1-cyclic", "wall_s": 980.0}]}
    mins = ref.cost_minutes(size, tts)
    assert mins["paper"] == pytest.approx((2.0, 5.0, 980 / 60)) and np.isnan(mins["ci"][2])
    quick = 100 * mins["quick"][2] / sum(mins["quick"])
    assert repr(ref.cyclic_share(size, tts)) == "–".join(sorted({f"{round(quick)}", "70"}, key=float)) + " %"


@pytest.fixture
def close_figures():
    import matplotlib.pyplot as plt
    yield
    plt.close("all")


def test_the_figures_of_the_committed_files_are_labelled(close_figures):
    runs = ps.load(beyond_dir())
    figs = [preparation_plots.phi0_figure(runs["phi0"], runs["phi0_paper"]),
            ensemble_plots.paper_size_curves(load_beyond("paper_size_default.nc"), load_beyond("paper_size_default_rate.nc")),
            ensemble_plots.calibration(presets.CALIBRATIONS.get((presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM)),
                                       presets.DEFAULT_BOUNDARY, presets.ROLLING_LEVER_ARM),
            figures.fig_throughput(bm.load()["results"]["records"])]
    for fig in figs:
        assert fig.axes and all(ax.has_data() for ax in fig.axes if ax.get_label() != "<colorbar>")
        figures.check_labels(fig)
    assert preparation_plots.phi0_figure(None, None) is None and ensemble_plots.paper_size_curves(None) is None


def test_the_sample_figures_of_a_hand_made_sample(close_figures):
    from tests.test_void_ratios import SAMPLES
    fig = preparation_plots.void_ratio_stages(SAMPLES)
    figures.check_labels(fig)
    assert len(fig.axes[0].lines) == 6        # a marker line and the paper's e per sample
    fig = preparation_plots.size_distribution(SAMPLES)
    figures.check_labels(fig)


def test_intro_verdict_counts_this_build_and_the_paper_size_ensemble():
    from liqdem import claims
    from liqdem.studies import status_tables
    ids = [c.claim_id for c in status_tables.paper_claims()]
    results = [claims.ClaimResult(claim_id=c, paper_statement="", our_result="", outcome=o)
               for c, o in zip(ids, ["reproduced", "partly", "not reproduced"] * len(ids))]
    uc1 = xr.Dataset(attrs={"scale": "quick", "n_particles": presets.SCALES["quick"]})
    v = ref.intro_verdict(results, uc1, None)
    n = len(ids)
    assert (v["i_n_claims"], v["i_reproduced"], v["i_partly"], v["i_not"]) == (n, len(ids[0::3]), len(ids[1::3]), len(ids[2::3]))
    sizes = status_tables.scale_sizes()
    assert str(v["i_particles"]) == str(sizes["n_particles_quick"]) and str(v["i_paper_particles"]) == str(sizes["n_particles_paper"])
    assert not {"i_paper_seeds", "i_paper_held", "i_paper_partly", "i_paper_not"} & set(v)
    paper = load_beyond("paper_size_default.nc")
    v = ref.intro_verdict(results, uc1, paper)
    got = status_tables.at_paper_size(paper)
    assert str(v["i_paper_held"]) == str(len(got["held"])) and str(v["i_paper_seeds"]) == status_tables.runs(paper)["seeds"]
    assert [m.claim for m in v["i_paper_not"].marks] == got["not"] and [m.claim for m in v["i_paper_partly"].marks] == got["partly"]
    assert all(m.scope == "paper" for m in v["i_paper_not"].marks)


def test_schema_tables_read_the_json(tmp_path):
    import json
    f = tmp_path / "schema.json"
    f.write_text(json.dumps({"schema_version": "9.9.9", "kinds": {
        "history": {"description": "A `history`.", "attributes": [{}], "variables": [
            {"name": "p", "dims": ["record"], "units": "Pa", "required": True, "meaning": "Mean `p`."},
            {"name": "cycle_number", "dims": ["cycle_index"], "units": "1", "required": False,
             "group": "cycle_table", "meaning": "Cycle."},
            {"name": "x", "dims": None, "units": "m", "required": False, "meaning": "X."}]},
        "checkpoint": {"description": "C.", "extends": "history", "attributes": [], "variables": [{"name": "y"}]},
        "ensemble": {"description": "E.", "attributes": [], "variables": []}}}))
    assert ref.schema_version(f) == "9.9.9"
    rows, header = ref.schema_variable_rows("history", f)
    assert rows == [["p", "record", "Pa", "always", "Mean p."],
                    ["cycle_<wbr>number", "cycle_<wbr>index", "1", "cyclic tests", "Cycle."],
                    ["x", "(grid)", "m", "optional", "X."]] and header[2] == "units"
    assert ref._breakable("a[k]<b") == "a[<wbr>k]&lt;b"
    rows, _ = ref.schema_kind_rows(f)
    assert rows == [["history", "A history.", "3", 1], ["checkpoint", "C.", "1 + those of history", 0],
                    ["ensemble", "E.", "its own per file", 0]]
    # the committed schema: every history variable has its units
    assert all(r[2] != "–" for r in ref.schema_variable_rows()[0])
