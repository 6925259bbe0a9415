"""liqdem.studies.beyond_book: the values and case codes of the chapter 'Beyond the paper', and its words
(book/words/beyond.yml) rendered from them, on hand-made inputs for each case and on the committed files."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from liqdem.studies import beyond_book, outcomes, robustness_tables, size_tables, words

BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"


def _say(section, values):
    return {k: v.text for k, v in words.sentences("beyond", section, values).items()}


def _uc1():
    """A UC1-like history: the mean normal force of its first snapshot (four contacts, N) and p0 (Pa)."""
    return xr.Dataset({"contact_normal_force": ("contact", np.full(6, 4e-3)), "snapshot_offset": ("snap", [0, 4, 6])},
                      attrs={"p0": 100e3})


@pytest.fixture(scope="module")
def committed():
    return beyond_book.load(BEYOND)


def _setup(stale=(), n=(5, 3, 5, 5, 1), **mismatch):
    """The setup section's values with seed counts ``n`` (robustness, csr, size at ci, quick, paper) and
    ``mismatch`` ({file: stale tuples}) for the files named in ``stale``."""
    out = {"csr_values": [{"csr": 0.2}, {"csr": 0.25}], "stale": [{"file": k, "name": k} for k in stale],
           "all_default": not stale}
    for prefix, k in zip(("rob_n", "csr_n", "size_n_ci", "size_n_quick", "size_n_paper"), n):
        out.update(beyond_book.seed_count(prefix, k))
    for f in beyond_book.FILES:
        out[f"{f}_mismatch"] = beyond_book.mismatch_items(mismatch.get(f))
    return out


def test_seed_counts_are_words():
    got = _say("setup", _setup(n=(5, 1, 0, 12, 1)))
    assert (got["rob_nseeds"], got["csr_nseeds"], got["size_nseeds_ci"]) == ("five seeds", "one seed", "no seeds")
    assert (got["size_nseeds_quick"], got["size_nseeds_paper"]) == ("12 seeds", "one seed")
    assert got["csr_range"] == "0.20, 0.25"


def test_the_files_made_with_another_configuration_are_named_with_how_they_differ():
    got = _say("setup", _setup())
    assert (got["beyond_stale"], got["beyond_all_default"]) == ("none", "all three files were made with it")
    got = _say("setup", _setup(stale=("csr", "size"), csr=[("unrecorded", None, None, None)],
                               size=[("mu_prep", "UC2", [0.2], [0.25]), ("boundary", None, ["periodic"], ["walls"])]))
    assert got["beyond_stale"] == ("csr.nc: it was made before the files recorded their configuration (an earlier "
                                   "default); size.nc: μ_prep of UC2 [0.2] (default [0.25]); boundary ['periodic'] "
                                   "(default ['walls'])")
    assert got["beyond_all_default"] == "some files were not made with it, see the list"
    assert got["why_size"] == "μ_prep of UC2 [0.2] (default [0.25]); boundary ['periodic'] (default ['walls'])"


def test_setup_values_of_the_committed_files(committed):
    files, _ = committed
    v = beyond_book.setup_values(files, _uc1())
    assert (v["rob_n"], v["csr_n"]) == (files["robustness"].sizes["seed"], files["csr"].sizes["seed"])
    counts = size_tables.seed_counts(files["size"])
    assert [v[f"size_n_{sc}"] for sc in beyond_book.SIZES] == [counts[f"size_nseeds_{sc}"] for sc in beyond_book.SIZES]
    stale = robustness_tables.stale(files)
    assert v["all_default"] == (not stale) and [x["file"] for x in v["stale"]] == list(stale)
    assert {"study_dt", "n_particles_paper", "paper_e_uc3", "size_seedlist_paper", "lr_over_R"} <= set(v["glue"])
    got = _say("setup", v)
    assert got["csr_range"] == ", ".join(f"{x:.2f}" for x in files["csr"]["csr"].values)


def test_the_tables_headers_name_the_seeds(committed):
    files, _ = committed
    rob = files["robustness"]
    rows, header = beyond_book.void_ratio_table(rob)
    assert header == ["sample"] + [f"seed {s}" for s in rob["seed"].values] + ["mean", "std"] and len(rows) == 3
    rows, header = beyond_book.claim_table(rob, outcomes.column(rob))
    assert header[-1] == "per seed (" + ", ".join(map(str, rob["seed"].values)) + ")" and len(header) == 4


def test_the_spread_lists_the_claims_of_every_some_and_no_seed(committed):
    files, _ = committed
    rob = files["robustness"]
    v = beyond_book.spread_values(rob, outcomes.column(rob))
    assert not {"claims_every", "claims_some", "claims_never"} & set(v["glue"]) and "e_std_max" in v["glue"]
    got = _say("spread", v)
    assert got["claims_every"] == ", ".join(f"{x['name']} ({x['k']} of {x['n']})" for x in v["claims_every"])
    assert _say("spread", {"claims_every": [], "claims_some": [{"name": "a", "k": 1, "n": 2}], "claims_never": []}) == \
        {"claims_every": "none", "claims_some": "a (1 of 2)", "claims_never": "none"}


@pytest.mark.parametrize("left, text", [
    ([], "q_amp = 40, 50 kPa, seeds 1, 2"),
    ([30.0, 45.0], "q_amp = 40, 50 kPa, seeds 1, 2 (of the campaign's amplitudes, 30, 45 kPa have not been run yet)")])
def test_the_runs_of_the_resistance_curve_against_its_grid(left, text):
    v = {**beyond_book.grid_values({"ran": [40.0, 50.0], "left": left, "seeds": [1, 2]}), "csr_stale": False,
         "csr_mismatch": []}
    assert _say("csr", v)["csr_grid"] == text and _say("csr", v)["csr_stale_note"] == ""


def test_a_stale_resistance_file_is_said_so(committed):
    v = {**beyond_book.grid_values({"ran": [40.0], "left": [], "seeds": [1]}), "csr_stale": True,
         "csr_mismatch": beyond_book.mismatch_items([("mu_prep", "UC1", [0.1], [0.12])])}
    assert _say("csr", v)["csr_stale_note"] == (
        "NOT the default configuration of this book: μ_prep of UC1 [0.1] (default [0.12]). The table and the "
        "figure below are those of the configuration the file was made with.")
    files, _ = committed
    cv = beyond_book.csr_values(files["csr"], BEYOND.parents[1] / "campaigns" / "csr.yaml")
    assert cv["figure_note"] == ("" if not cv["csr_stale"] else beyond_book.STALE_FIGURE_NOTE)
    assert cv["table"][1][:2] == ["q_amp (kPa)", "CSR"] and "b_q_borrowed" in cv["glue"]
    assert [x["q"] for x in cv["ran"]] == sorted(float(q) / 1e3 for q in files["csr"]["q_amp"].values)


def test_the_power_law_fit_or_its_absence():
    v = beyond_book.fit_values({"a": 0.4601, "b": 0.15782, "runs": 8})
    assert _say("fit", v)["csr_fit"] == "fit through 8 liquefied runs: CSR = 0.460 N_L^(-0.158)"
    assert v["glue"] == {"csr_b": 0.15782}
    v = beyond_book.fit_values(None)
    assert _say("fit", v)["csr_fit"] == "too few liquefied runs for a fit" and math.isnan(v["glue"]["csr_b"])


def test_the_threshold_and_each_seed_s_amplitudes():
    th = {"csr_none_max": 0.2, "csr_cap": 60, "low": (30.0, 0.0412)}
    v = beyond_book.threshold_values(th, [(1, 40.0, 50.0), (3, None, None)])
    assert _say("threshold", v) == {"csr_low": ", at 30 kPa only 0.04",
                                    "csr_thresholds": "seed 1: 40 → 50 kPa; seed 3: –"}
    assert v["glue"] == {"csr_none_max": 0.2, "csr_cap": 60} and "low" in th     # the study's dict is left alone
    assert _say("threshold", beyond_book.threshold_values({"low": None}, [])) == {"csr_low": "", "csr_thresholds": ""}


@pytest.mark.parametrize("own, ens, text", [
    (None, None, "no paper-scale run in the size check; the default's paper-size ensemble has not been run yet"),
    ({"n": 1, "seeds": "1", "uc3": ""}, None,
     "the size check's run at the paper's size (seed 1; UC3 –); the default's paper-size ensemble has not been run "
     "yet"),
    ({"n": 2, "seeds": "1–2", "uc3": "QF"}, {"n": 3, "seeds": "1–3", "uc3": "QQQ"},
     "the size check's runs at the paper's size (seeds 1–2; UC3 QF) and the default's paper-size ensemble, three "
     "seeds (1–3; UC3 QQQ)"),
    (None, {"n": 1, "seeds": "4", "uc3": "F"},
     "no paper-scale run in the size check and the default's paper-size ensemble, one seed (4; UC3 F)")])
def test_what_the_verdict_at_the_paper_s_size_rests_on(own, ens, text):
    v = {**beyond_book.evidence_values({"own": own, "ensemble": ens}),
         **beyond_book.verdict_values({"scale": "paper", "differ": [], "as_paper": ["UC1"]})}
    assert _say("size", v)["size_paper_evidence"] == text


@pytest.mark.parametrize("differ, as_paper, text", [
    ([], ["UC1", "UC2", "UC3"], "At paper scale every sample responds as the paper's."),
    ([("UC3", "Q", "F")], ["UC1", "UC2"], "At paper scale UC3 (Q, the paper: F) does not respond as the paper's, "
                                          "while UC1, UC2 do."),
    ([("UC2", "FF", "Q"), ("UC3", "QQ", "F")], ["UC1"],
     "At paper scale UC2 (FF, the paper: Q), UC3 (QQ, the paper: F) do not respond as the paper's, while UC1 does."),
    ([("UC1", "Q", "D"), ("UC2", "F", "Q"), ("UC3", "Q", "F")], [],
     "At paper scale UC1 (Q, the paper: D), UC2 (F, the paper: Q), UC3 (Q, the paper: F) do not respond as the "
     "paper's.")])
def test_the_responses_at_the_largest_scale_against_the_paper_s(differ, as_paper, text):
    v = {**beyond_book.evidence_values({"own": None, "ensemble": None}),
         **beyond_book.verdict_values({"scale": "paper", "differ": differ, "as_paper": as_paper})}
    assert _say("size", v)["size_verdict"] == text


def test_the_size_check_of_the_committed_files(committed):
    files, paper = committed
    v = beyond_book.size_values(files["size"], paper)
    against = size_tables.against_paper(files["size"])
    assert v["n_differ"] == min(len(against["differ"]), 2) and v["has_ens"] == (paper is not None)
    assert {"size_e_global", "b_uc3_paper", "frac_paper"} <= set(v["glue"])
    got = _say("size", v)
    assert got["size_verdict"].startswith(f"At {against['scale']} scale ")
    assert all(t in got["size_verdict"] for t, _, _ in against["differ"])


def test_the_wall_times_or_how_to_make_them(committed):
    files, _ = committed
    v = beyond_book.wall_values(files["size"], None)
    assert v["has_rows"] == bool(size_tables.wall_time_rows(files["size"])) and _say("walls", v)["size_no_walls"] == ""
    assert "UC1-cyclic" in v["table"].data and isinstance(v["glue"]["size_nl_quick"], str)
    none = beyond_book.wall_values(xr.Dataset(coords={"scale": ["ci"], "seed": [1]}), None)
    assert none["table"] is None and none["glue"]["size_nl_paper"] == "–"
    assert _say("walls", none)["size_no_walls"].startswith("no paper-scale run in size.nc: make data SCALE=paper")


def test_the_mu_prep_gap_or_that_it_is_not_recorded(committed):
    assert _say("mu_gap", {"has_gap": False, "gap": None})["dmu_23"] == "(not recorded in this file)"
    files, _ = committed
    v = beyond_book.mu_gap_values(files["robustness"])
    assert _say("mu_gap", v)["dmu_23"] == f"{robustness_tables.mu_prep_gap(files['robustness']):.4f}"
