"""One test per claim of the paper, at ``ci`` scale (N = 1000).

Each asserts the outcome computed by :mod:`liqdem.claims` with the tolerances stated there.
A claim that does not reproduce at this scale is marked ``xfail`` (not strict) with our
numbers; the criteria are never weakened to make a test pass.  The book's status chapter
shows the same table for the book's data.
"""

import pytest

pytestmark = pytest.mark.claims


def _check(ci_claims, claim_id):
    r = ci_claims[claim_id]
    assert r.outcome == "reproduced", f"{claim_id}: {r.outcome}: {r.our_result}"


def test_uc3_static_liquefaction(ci_claims):
    _check(ci_claims, "UC3-static-liquefaction")


def test_uc3_force_trends(ci_claims):
    _check(ci_claims, "UC3-force-trends")


def test_uc2_quasi_steady_state(ci_claims):
    _check(ci_claims, "UC2-quasi-steady-state")


def test_uc2_force_trends(ci_claims):
    _check(ci_claims, "UC2-force-trends")


def test_uc1_no_liquefaction(ci_claims):
    _check(ci_claims, "UC1-no-liquefaction")


def test_uc1_force_trends(ci_claims):
    _check(ci_claims, "UC1-force-trends")


def test_cyclic_liquefaction(ci_claims):
    _check(ci_claims, "UC1-cyclic-liquefaction")


def test_cyclic_force_trends(ci_claims):
    _check(ci_claims, "UC1-cyclic-force-trends")


def test_cyclic_path_like_uc3(ci_claims):
    _check(ci_claims, "UC1-cyclic-path-like-UC3")


def test_cyclic_first_loading_like_uc1(ci_claims):
    _check(ci_claims, "UC1-cyclic-first-loading")


def test_loose_liquefies_dense_does_not(ci_claims):
    _check(ci_claims, "loose-liquefies-dense-does-not")


def test_fn_tracks_p_over_z(ci_claims):
    _check(ci_claims, "fn-tracks-p-over-Z")


def test_every_claim_has_a_test(ci_claims):
    """The claims of :func:`liqdem.claims.evaluate` and the tests above are the same set."""
    import sys
    mod = sys.modules[__name__]
    n_tests = sum(1 for k in dir(mod) if k.startswith("test_") and k != "test_every_claim_has_a_test")
    assert n_tests == len(ci_claims)


def test_evaluate_all_matches(ci_dir, ci_claims):
    from liqdem import claims
    again = {r.claim_id: r.outcome for r in claims.evaluate_all(ci_dir)}
    assert again == {k: r.outcome for k, r in ci_claims.items()}
