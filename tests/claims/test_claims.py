"""One test per claim of the paper, at ``ci`` scale (N = 1000).

Each asserts that :mod:`liqdem.claims`, with the criteria and tolerances stated there, finds the
claim reproduced.  A claim that does not reproduce at this scale is marked ``xfail`` (not strict)
with our numbers; the criteria are never loosened to make a test pass.  The numbers in the
reasons are from the ci data of 2026-12-12 (preparation with the paper's μ_prep: void ratios
0.697 / 0.729 / 0.734 against the paper's 0.745 / 0.783 / 0.792); the μ_prep calibration will
change them, and an xfail that then passes shows as XPASS.  The book's status chapter shows the
same table for the book's data.
"""

import pytest

pytestmark = pytest.mark.claims

XFAIL_CI = {
    "UC3-static-liquefaction":
        "ci: UC3 (e = 0.734) does not liquefy: after the peak (83.8 kPa) p' only falls to 41 % of p'0, "
        "q to 62 % of the peak, then both rise (needed p' <= 5 %, q <= 10 %)",
    "UC3-force-trends":
        "ci: before the peak the mean falls and the COV rises, but after it (no liquefaction) the mean "
        "rises (+8.6 mN) and the COV falls (-0.11)",
    "UC1-force-trends":
        "ci: the mean falls then rises, but the COV rises only over the first ~3 % of shear strain and "
        "then falls slowly (last vs first third -0.072, noise 0.0024)",
    "UC1-cyclic-path-like-UC3":
        "ci: UC1-cyclic's per-cycle mean falls and COV rises, but the non-liquefying UC3 does not "
        "(mean +8.6 mN, COV no clear trend)",
    "UC1-cyclic-first-loading":
        "ci: on the first loading fn_mean matches UC1 within 0.5 % but fn_cov differs by up to 5.8 % "
        "(tolerance 5 %)",
    "loose-liquefies-dense-does-not":
        "ci: void ratios are ordered and UC1 does not liquefy, but UC3 does not liquefy either "
        "(p'_min / p'0 = 0.41)",
}

CLAIM_IDS = ("UC3-static-liquefaction", "UC3-force-trends", "UC2-quasi-steady-state", "UC2-force-trends",
             "UC1-no-liquefaction", "UC1-force-trends", "UC1-cyclic-liquefaction", "UC1-cyclic-force-trends",
             "UC1-cyclic-path-like-UC3", "UC1-cyclic-first-loading", "loose-liquefies-dense-does-not",
             "fn-tracks-p-over-Z")


def _param(cid):
    if cid in XFAIL_CI:
        return pytest.param(cid, id=cid, marks=pytest.mark.xfail(reason=XFAIL_CI[cid], strict=False))
    return pytest.param(cid, id=cid)


@pytest.mark.parametrize("claim_id", [_param(c) for c in CLAIM_IDS])
def test_claim(ci_claims, claim_id):
    r = ci_claims[claim_id]
    assert r.outcome == "reproduced", f"{claim_id}: {r.outcome}: {r.our_result}"


def test_every_claim_has_a_test(ci_claims):
    """The claims of :func:`liqdem.claims.evaluate` and the tests above are the same set."""
    assert set(CLAIM_IDS) == set(ci_claims)
    assert set(XFAIL_CI) <= set(CLAIM_IDS)


def test_evaluate_all_matches(ci_dir, ci_claims):
    from liqdem import claims
    again = {r.claim_id: r.outcome for r in claims.evaluate_all(ci_dir)}
    assert again == {k: r.outcome for k, r in ci_claims.items()}


def test_results_are_well_formed(ci_claims):
    for r in ci_claims.values():
        assert r.paper_statement and r.our_result and isinstance(r.details, dict)
        assert r.outcome in ("reproduced", "partly", "not reproduced")
