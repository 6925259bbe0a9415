"""One test per claim of the paper, at ``ci`` scale (N = 1000).

Each asserts that :mod:`liqdem.claims`, with the criteria and tolerances stated there, finds the
claim reproduced; the claims are those of its registry (``claims.ids()``).  A claim that does not
reproduce at this scale is marked ``xfail`` (not strict) in ``XFAIL_CI``, keyed by claim id, with
our numbers; the criteria are never loosened to make a test pass.  The numbers in the reasons are
from the ci data of 2026-12-17 (second session) on an AVX2 machine, in the default configuration
(six walls, lever arm μ_r·a, μ_prep calibrated on seeds 1–3 at quick scale: 0.1561 / 0.2300 /
0.2545): at N = 1000 the box is about ten grains wide, so its global void ratios (0.846 / 0.903 /
0.909) lie far above the paper's 0.745 / 0.783 / 0.792, which the calibration meets (to 0.002 in the seed means) at the paper's
size.  The results are chaotic, so another CPU's rounding gives another, equally valid draw; an
xfail that passes shows as XPASS.  How often each monotonic claim holds over seeds 1–5 at ci scale:
the performance chapter (``book/data/beyond/size.nc``).  The book's status chapter shows the same table
for the book's data.
"""

import pytest

from liqdem import claims

pytestmark = pytest.mark.claims

XFAIL_CI = {  # claim id -> why it is expected not to hold at ci scale (the only list of expected failures)
    "UC2-quasi-steady-state":
        "ci (N = 1000, walls, global e = 0.903): UC2 flows like UC3 - after its peak (62.5 kPa) q falls by "
        "58.5 kPa to p' = 1.0 kPa at gamma = 4.6 % with no quasi-steady state; at quick scale see the "
        "robustness campaign (Beyond the paper) for how often it appears",
    "UC2-force-trends":
        "ci: before the p' minimum the mean falls (-3.16 mN) and the COV rises (+0.34) as in the paper, but "
        "UC2 liquefies, so there is no 'after the quasi-steady state' branch",
    "UC1-cyclic-first-loading":
        "ci: on the first loading fn_mean matches UC1 within 0.7 % and fn_cov within 3.4 % (tolerance 5 %); "
        "held in the 2026-12-17 data, but at N = 1000 the COV differs between draws by about that much",
    "loose-liquefies-dense-does-not":
        "ci: UC3 liquefies and UC1 does not (p'_min 81.7 % of p'0), but at N = 1000 the preparation's scatter "
        "exceeds the 0.006 between the medium and loose samples' void ratios (0.903 / 0.909), so UC2 and UC3 "
        "can swap in another draw (in the 2026-12-17 data they do not, and the claim holds)",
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
