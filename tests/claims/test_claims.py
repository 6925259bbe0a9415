"""One test per claim of the paper, at ``ci`` scale (N = 1000).

Each asserts that :mod:`liqdem.claims`, with the criteria and tolerances stated there, finds the
claim reproduced; the claims are those of its registry (``claims.ids()``).  A claim that does not
reproduce at this scale is marked ``xfail`` (not strict) in ``XFAIL_CI``, keyed by claim id, with
our numbers; the criteria are never loosened to make a test pass.  The numbers in the reasons are
from the ci data of 2026-12-17 on an AVX2 machine (calibrated preparation, compressions at I = 1e-3,
lever arm μ_r·a: void ratios 0.759 / 0.777 / 0.791 against the paper's 0.745 / 0.783 / 0.792; the
results are chaotic, so another CPU's rounding gives another, equally valid draw); an xfail that
passes shows as XPASS.  The book's status chapter shows the same table for the book's data.
"""

import pytest

from liqdem import claims

pytestmark = pytest.mark.claims

XFAIL_CI = {  # claim id -> why it is expected not to hold at ci scale (the only list of expected failures)
    "UC2-quasi-steady-state":
        "ci (N = 1000, e = 0.777 with the calibrated preparation): UC2 flows like UC3 - after its peak q "
        "falls by 71.5 kPa to p' = 1.0 kPa at gamma = 9.6 % with no quasi-steady state; our flow/no-flow "
        "boundary lies below the paper's (between 0.783 and 0.792), see the model chapter's study",
    "UC2-force-trends":
        "ci: before the p' minimum the mean falls (-2.28 mN) and the COV rises (+0.12) as in the paper, but "
        "UC2 liquefies, so there is no 'after the quasi-steady state' branch",
    "UC1-force-trends":
        "ci: the mean falls to its minimum at gamma = 11.3 % then rises (+1.44 mN) as in the paper, but the "
        "COV does not keep rising: -0.026 last vs first third (noise 0.004)",
    "UC1-cyclic-first-loading":
        "ci: on the first loading fn_mean matches UC1 within 1.0 % but fn_cov differs by up to 5.1 % "
        "(tolerance 5 %)",
    "loose-liquefies-dense-does-not":
        "ci: UC3 liquefies and UC1 does not, but at N = 1000 the preparation's scatter (about +-0.01) "
        "exceeds the 0.009 between the paper's medium and loose targets, so UC2 and UC3 can swap (in the "
        "2026-12-17 data they do not: 0.759 / 0.777 / 0.791, and the claim holds)",
}


def _param(cid):
    if cid in XFAIL_CI:
        return pytest.param(cid, id=cid, marks=pytest.mark.xfail(reason=XFAIL_CI[cid], strict=False))
    return pytest.param(cid, id=cid)


@pytest.mark.parametrize("claim_id", [_param(c) for c in claims.ids()])
def test_claim(ci_claims, claim_id):
    r = ci_claims[claim_id]
    assert r.outcome == "reproduced", f"{claim_id}: {r.outcome}: {r.our_result}"


def test_every_claim_is_evaluated(ci_claims):
    """:func:`liqdem.claims.evaluate` decides every registered claim once; every xfail names one."""
    assert list(ci_claims) == list(claims.ids())
    assert set(XFAIL_CI) <= set(claims.ids())


def test_evaluate_all_matches(ci_dir, ci_claims):
    again = {r.claim_id: r.outcome for r in claims.evaluate_all(ci_dir)}
    assert again == {k: r.outcome for k, r in ci_claims.items()}


def test_results_are_well_formed(ci_claims):
    for r in ci_claims.values():
        assert r.paper_statement and r.our_result and isinstance(r.details, dict)
        assert r.outcome in claims.OUTCOMES
