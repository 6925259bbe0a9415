"""liqdem.studies.model_book: the model chapter's values and case codes, and its words rendered from them."""

from pathlib import Path

import pytest

from liqdem.studies import model_book, study, words

BEYOND = Path(__file__).resolve().parents[1] / "book" / "data" / "beyond"


def _s3(shift=(), uc3=(), premise=None, pruned=()):
    return {"e_shift": list(shift), "denser": (min(shift) > 0) if shift else None, "uc3": list(uc3),
            "uc3_flows": list(uc3).count("flows"), "uc3_letters": "".join(x[0].upper() for x in uc3),
            "premise_holds": premise, "pruned": list(pruned)}


@pytest.mark.parametrize("shift, case", [((), "none"), ((0.01, 0.02), "denser"), ((-0.01, 0.02), "differs")])
def test_stage3_shift_case(shift, case):
    v = model_book.stage3_values(_s3(shift), {"why": None})
    assert v["shift_case"] == case and v["why_case"] == "none"
    text = words.sentences("model", "stage3", v)["ps3_shift"].text
    assert text == {"none": "–", "denser": "is denser between the walls than at quick scale, by 0.010–0.020 in e",
                    "differs": "differs from quick scale by -0.010 to +0.020 in e"}[case]


def test_stage3_premise_pruned_and_why():
    s3 = _s3(uc3=["quasi", "flows"], premise=False,
             pruned=[("UC3", "r1", {"seeds": 3}), ("UC1-cyclic", "r2", {"median_n_l": 14.0})])
    why = {"others": 2, "eligible": 0, "e_tol": 0.01, "default_eligible": True, "only_eligible": True, "deviation": 0.004}
    got = words.sentences("model", "stage3", model_book.stage3_values(s3, {"why": why}))
    assert got["ps3_box"].text == "the loose sample of the rule's first row flows in 1 of 2 seeds"
    assert got["ps3_premise"].text.endswith("so the premise fails: the pruned cases must run")
    assert got["ps3_pruned"].text == ("UC3 of r1 (at quick: UC3 flows in 0 of 3 seeds); UC1-cyclic of r2 (at quick: "
                                      "median N_L 14, a seed without liquefaction counted as 30)")
    assert got["ps3_why"].text.startswith("neither of the two rows prepared with the paper's μ_prep is eligible")
    assert got["ps3_why"].text.endswith("is the only eligible row (largest |Δe| 0.004)")


def test_stage2_values_name_the_eligible_rows():
    assert model_book.stage2_values({("a", "G"): 0.02}) == {"any_eligible": False, "eligible_rows": ""}
    v = model_book.stage2_values({("a", "G"): 0.005, ("b", "I"): 0.03})
    assert v == {"any_eligible": True, "eligible_rows": "a (G)"}


def test_model_form_values_follow_the_study():
    srows = study.rows(study.load(BEYOND))
    v = model_book.model_form_values(srows, BEYOND)
    best, second = study.closest(srows), study.runner_up(srows)
    assert v["has_best"] == (best is not None) and v["has_second"] == (second is not None)
    if second is not None:
        assert v["second_delta"] == pytest.approx(second["distance"] - best["distance"]) and v["second_delta"] >= 0
    assert v["n_near"] in (0, 1, 2)
    assert [x["name"] for x in v["best_two"]] == [study.name(r) for r in (best, second) if r is not None]
    for item in v["other_walls"]:
        assert item["case"] in ("not-run", "denser", "not-denser")
    got = words.sentences("model", "model_form", v)
    assert (got["mf_earlier"].text == "") == (v["earlier_case"] == "none")
