"""One test per claim of the paper, at ``ci`` scale (N = 1000).

Each asserts that :mod:`liqdem.claims`, with the criteria and tolerances stated there, finds the
claim reproduced; the claims are those of its registry (``claims.ids()``).  A claim that does not
reproduce at this scale is marked ``xfail`` (not strict) in ``XFAIL_CI``, keyed by claim id, with
our numbers; the criteria are never loosened to make a test pass.  The numbers in the reasons are
from the ci data of 2026-12-18 (the time step at 0.3 of the stable step, the default since then) on
an AVX2 machine, in the default configuration (six walls, lever arm μ_r·a, μ_prep calibrated on seeds
1–3 at quick scale: 0.1561 / 0.2300 / 0.2545): at N = 1000 the box is about ten grains wide, so its
global void ratios (0.852 / 0.914 / 0.919) lie far above the paper's 0.745 / 0.783 / 0.792, which the
calibration meets (to 0.002 in the seed means) at the paper's size.  The results are chaotic, so
another CPU's rounding, or another time step, gives another, equally valid draw; an xfail that passes
shows as XPASS.  How often each monotonic claim holds over seeds 1–5 at ci scale, at the old and the
new step: the performance chapter (``book/data/beyond/size.nc``, ``dt_convergence_ci.nc``).  The book's
status chapter shows the same table for the book's data.
"""

import pytest

from liqdem import claims

pytestmark = pytest.mark.claims

XFAIL_CI = {  # claim id -> why it is expected not to hold at ci scale (the only list of expected failures)
    "UC2-quasi-steady-state":
        "ci (N = 1000, walls, global e = 0.914): UC2 flows like UC3 - after its peak q falls by 73.3 kPa and "
        "p' reaches 0.9 kPa at gamma = 5.6 % with no q minimum before it; over seeds 1-5 at ci the claim holds "
        "in 1 (time step 0.2) and 2 (0.3) of 5; at quick scale see the robustness campaign (Beyond the paper)",
    "UC2-force-trends":
        "ci: before the p' minimum the mean falls (-2.95 mN) and the COV rises (+0.43) as in the paper, but "
        "UC2 liquefies, so there is no 'after the quasi-steady state' branch (partly in 4 of 5 ci seeds at 0.2, "
        "5 of 5 at 0.3)",
    "UC1-force-trends":
        "ci: the mean falls to its minimum (3.44 mN at gamma = 3.2 %) and then rises as in the paper, but the "
        "COV shows no clear trend over the test (-0.027, noise 0.003); over seeds 1-5 at ci the claim holds in "
        "2 of 5 at both time steps (0.2: seeds 1 and 5; 0.3: seeds 2 and 3), at quick scale in 4 of 5 "
        "(robustness campaign)",
    "UC1-cyclic-first-loading":
        "ci: on the first loading fn_mean matches UC1 within 0.8 % and fn_cov within 4.2 % (tolerance 5 %); "
        "held in the 2026-12-18 data, but at N = 1000 the COV differs between draws by about that much",
    "loose-liquefies-dense-does-not":
        "ci: UC3 liquefies and UC1 does not (p'_min 77.4 % of p'0), but at N = 1000 the preparation's scatter "
        "(seed sd 0.01) exceeds the 0.005 between the medium and loose samples' void ratios (0.914 / 0.919), so "
        "UC2 and UC3 can swap in another draw (in the 2026-12-18 data they do not, and the claim holds)",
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
