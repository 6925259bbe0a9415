"""One test per claim of the paper, at ``quick`` scale (N = 4000, seed 1), where the claims are meant to hold.

Each asserts that :mod:`liqdem.claims`, with the criteria and tolerances stated there, finds the
claim reproduced; the claims are those of its registry (``claims.ids()``).  A claim that does not
reproduce at this scale is marked ``xfail(strict=True)`` in ``XFAIL_QUICK``, keyed by claim id, with the
outcome it is expected to have and our numbers: the test raises the exception of the outcome it finds
(:class:`Partly` or :class:`NotReproduced`) and the mark expects that one, so a claim that starts to hold
(XPASS) or fails differently (another outcome, another error) fails the run and the list must be updated.
The criteria are never loosened to make a test pass.  The numbers in the reasons are
from the quick data in the default configuration (six walls, lever
arm μ_r·a, μ_prep calibrated on seeds 1–3 at quick scale: 0.1561 / 0.2300 / 0.2545).  Every x86-64
machine with AVX2 and FMA computes the same bits (``tests/test_machine_bits.py``); the same seed-1
files are the robustness campaign's seed 1.  How often each claim holds over five seeds and at the paper's size: the
book's status chapter.
"""

import pytest

from liqdem import claims

pytestmark = pytest.mark.claims


class ClaimNotReproduced(AssertionError):
    """A claim's outcome is not "reproduced"; the subclass names the outcome."""


class Partly(ClaimNotReproduced):
    """Outcome "partly"."""


class NotReproduced(ClaimNotReproduced):
    """Outcome "not reproduced" (or any outcome other than reproduced and partly)."""


XFAIL_QUICK = {  # claim id -> (the outcome it is expected to have, why it is expected not to hold at quick scale)
    "UC1-cyclic-ninth-cycle": ("not reproduced",
        "quick (N = 4000, walls, e = 0.787): initial liquefaction in cycle 15, six cycles after the paper's 9th "
        "(12-15 over seeds 1-5 of the robustness campaign): the dense sample resists cyclic loading longer than "
        "the paper's"),
    "UC1-cyclic-liquefaction": ("partly",
        "quick: initial liquefaction in cycle 15, but the double-amplitude strain grows from at most 2.8 % before "
        "it to at least 8.3 % from it on, a jump of 2.93 where the claim asks for 3 (partly in 4 of the robustness "
        "campaign's 5 seeds)"),
    "UC2-force-trends": ("partly",
        "quick: before the quasi-steady state the mean falls (-1.73 mN) and the COV rises (+0.20) as in the paper, "
        "and after it the mean rises (+2.06 mN), but the COV rises too (+0.025) where the paper's falls"),
}
"""The only list of expected failures (plain literals: the book's *How this book was checked* reads them)."""
OUTCOME_ERRORS = {"partly": Partly, "not reproduced": NotReproduced}


def _param(cid):
    if cid in XFAIL_QUICK:
        outcome, why = XFAIL_QUICK[cid]
        return pytest.param(cid, id=cid, marks=pytest.mark.xfail(reason=f"{outcome}: {why}", strict=True,
                                                                 raises=OUTCOME_ERRORS[outcome]))
    return pytest.param(cid, id=cid)


@pytest.mark.parametrize("claim_id", [_param(c) for c in claims.ids()])
def test_claim(claims_results, claim_id):
    r = claims_results[claim_id]
    if r.outcome != "reproduced":
        raise (Partly if r.outcome == "partly" else NotReproduced)(f"{claim_id}: {r.outcome}: {r.our_result}")


def test_every_claim_is_evaluated(claims_results):
    """:func:`liqdem.claims.evaluate` decides every registered claim once; every xfail names one."""
    assert list(claims_results) == list(claims.ids())
    assert set(XFAIL_QUICK) <= set(claims.ids())
    assert all(outcome in OUTCOME_ERRORS for outcome, _ in XFAIL_QUICK.values())


def test_evaluate_all_matches(claims_dir, claims_results):
    again = {r.claim_id: r.outcome for r in claims.evaluate_all(claims_dir)}
    assert again == {k: r.outcome for k, r in claims_results.items()}


def test_results_are_well_formed(claims_results):
    for r in claims_results.values():
        assert r.paper_statement and r.our_result and isinstance(r.details, dict)
        assert r.outcome in claims.OUTCOMES
