"""The sliding-fraction check (liqdem.studies.sliding_check): the cap criterion on hand-made contact
tables, the YADE output reader on a hand-made file, the shared case's step schedule, and the law's cap
as the measurement sees it on two spheres."""

import json
import math

import numpy as np
import pytest

from liqdem.studies import sliding_check as sc


def test_cap_ratio_takes_vectors_or_magnitudes_and_drops_open_contacts():
    fn = np.array([1.0, 2.0, 0.0, 4.0])
    ft = np.array([[0.3, 0.4, 0.0], [0.0, 0.0, 0.64], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    r = sc.cap_ratio(fn, ft, 0.5)
    np.testing.assert_allclose(r, [1.0, 0.64, 0.0])
    np.testing.assert_allclose(sc.cap_ratio(fn, np.linalg.norm(ft, axis=1), np.full(4, 0.5)), r)


def test_cap_fractions_by_tolerance_on_a_hand_made_table():
    # ratios: just above the cap by rounding, one ulp below it, 1 - 5e-7, 1 - 5e-3, 0.97, 0.5
    r = np.array([1.0 + 2.2e-16, 1.0 - 1.1e-16, 1.0 - 5e-7, 1.0 - 5e-3, 0.97, 0.5])
    f = sc.cap_fractions(r)
    assert list(f) == [repr(t) for t in sc.TOLERANCES]
    assert f["0.0"] == pytest.approx(1 / 6)          # exactly at the cap misses the contact one ulp below it
    assert f["1e-09"] == pytest.approx(2 / 6)
    assert f["1e-06"] == pytest.approx(3 / 6)
    assert f["0.001"] == pytest.approx(3 / 6)
    assert f["0.01"] == pytest.approx(4 / 6)
    assert f["0.05"] == pytest.approx(5 / 6)
    assert math.isnan(sc.cap_fractions(np.array([]))["0.0"])


def test_histogram_bins_sum_to_one_and_the_last_holds_the_cap():
    r = np.array([0.05, 0.55, 0.955, 0.9995, 1.0, 1.0 + 1e-15])
    h = sc.ratio_histogram(r)
    assert len(h) == len(sc.HIST_EDGES) - 1
    assert sum(h) == pytest.approx(1.0)
    assert h[-1] == pytest.approx(2 / 6)
    assert h[0] == pytest.approx(1 / 6) and h[5] == pytest.approx(1 / 6)


def test_record_steps_and_shear_strain_follow_constant_volume():
    case = sc.Case(dt=1e-7, erate=30.0, shear_strains=(0.015, 0.03))
    assert case.record_steps() == [3333, 6667]      # γ = 1.5 ε_a, ε_a = ε̇·Δt·steps
    e = 0.01                                          # log axial strain; laterals at constant volume
    edges0 = np.array([1.0, 2.0, 3.0])
    edges = edges0 * np.array([math.exp(e / 2), math.exp(e / 2), math.exp(-e)])
    assert sc.shear_strain(edges, edges0) == pytest.approx(1.5 * e, rel=1e-12)


def test_yade_command_names_its_arguments_and_the_readings_it_has(monkeypatch):
    monkeypatch.setitem(sc.ROLLING, "length", lambda: sc._rolling(lever_arm="length", length=12e-6))
    with pytest.raises(ValueError):
        sc.yade_command(sc.Case(rolling="length"), "x.npz")
    assert sc.yade_command(sc.Case(rolling="paper"), "x.npz")[13] == "rolling:2.0:12.0:contact_radius:10"
    cmd = sc.yade_command(sc.Case(), "x.npz")
    assert cmd[:4] == ["yade", "-n", "-x", "-j1"] and cmd[4].endswith("bench/sliding_yade.py")
    assert cmd[7:12] == ["0.32", "0.7", "1e-07", "35.0", "5000"] and len(cmd) == 13
    assert sc.yade_command(sc.Case(drained=True), "x.npz")[13] == "drained:95000.0:1000.0:100.0"
    assert cmd[12] == ",".join(str(k) for k in sc.Case().record_steps())


def test_yade_records_from_a_hand_made_file(tmp_path):
    f = tmp_path / "y.npz"
    np.savez(f, meta=json.dumps({}), rec_steps=np.array([0, 10]),
             cell=np.array([[1.0, 1.0, 1.0], [math.exp(0.005), math.exp(0.005), math.exp(-0.01)]]),
             p=np.array([1e5, 9e4]), q=np.array([0.0, 2e4]), offset=np.array([0, 2, 5]),
             fn=np.array([1.0, 2.0, 1.0, 1.0, 1.0]), fs=np.array([0.32, 0.1, 0.32, 0.32, 0.0]),
             mu=np.full(5, 0.32), yade_sliding=np.array([1, 0, 1, 0, 0]), ratio_sliding_law=np.array([0.5, 1 / 3]),
             rolling_ratio=np.array([0.0, 0.0, 1.0, 0.5, 0.9995]))
    from liqdem.studies import sliding_peer
    r = sc.yade_records(sliding_peer.read_npz(f))
    assert [x["n_contacts"] for x in r] == [2, 3]
    assert r[1]["shear_strain"] == pytest.approx(0.015)
    assert r[0]["fractions"]["1e-09"] == pytest.approx(0.5)
    assert r[1]["fractions"]["1e-09"] == pytest.approx(2 / 3)
    assert r[1]["kernel_flag_fraction"] == pytest.approx(1 / 3) and r[1]["yade_ratio_sliding"] == pytest.approx(1 / 3)
    assert r[0]["rolling_limit_fraction"] == 0.0 and r[1]["rolling_limit_fraction"] == pytest.approx(2 / 3)


def test_a_sliding_pair_sits_at_the_cap_to_rounding_and_a_tolerance_of_1e9_counts_it():
    """Two spheres driven tangentially: the stored F_s is μF_n to a few ulp (so ε = 1e-9 counts it), and
    the measurement's fractions agree with the kernel's flag."""
    from liqdem.measure import contact_arrays
    from liqdem.params import Integration, Material

    from .helpers import R, two_spheres
    mat = Material(rolling=None, friction=0.32)
    sim = two_spheres(4e-3 * R, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    sim.v[0, 1] = 1.0                                # fast tangential motion: the trial force passes the cap
    sim.run(20)
    c = contact_arrays(sim, status=False)
    r = sc.cap_ratio(c["fn"], c["ft"], mat.friction)
    assert r.size == 1 and abs(r[0] - 1.0) < 1e-14
    assert sc.cap_fractions(r)["1e-09"] == 1.0
    assert sim.pair_table().sliding[0]


def test_the_cap_follows_a_falling_normal_force_and_below_it_the_shear_force_is_kept():
    """The law of the book (PFC 4.0): a sliding contact whose F_n falls is scaled back to μF_n with the new F_n
    in the same step; a contact below the cap keeps |F_s| when F_n falls (no rescaling with k_s)."""
    from liqdem.params import Integration, Material

    from .helpers import BOX, R, two_spheres
    mat = Material(rolling=None, friction=0.32)
    for v_t, at_cap in ((1.0, True), (1e-3, False)):
        sim = two_spheres(4e-3 * R, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
        sim.v[0, 1] = v_t
        sim.run(20 if at_cap else 1)
        t0 = sim.pair_table()
        fs0, fn0 = np.linalg.norm(t0.shear_force[0]), t0.normal_force[0]
        sim.v[:] = 0.0
        sim.w[:] = 0.0
        sim.s[1, 0] += 0.5e-3 * R / BOX              # open the contact a little: F_n falls by about a fifth
        sim.run(1)
        t = sim.pair_table()
        fs, fn = np.linalg.norm(t.shear_force[0]), t.normal_force[0]
        assert fn < 0.9 * fn0
        if at_cap:
            assert fs == pytest.approx(mat.friction * fn, rel=1e-12) and t.sliding[0]
        else:
            assert fs == pytest.approx(fs0, rel=1e-12) and fs < 0.5 * mat.friction * fn and not t.sliding[0]


def test_markdown_rows_of_a_hand_made_result():
    rec = sc.summary(np.array([1.0, 0.5, 1.0, 0.2]), fn=np.array([3.0, 1.0, 1.0, 1.0]), shear_strain=0.01, p=5e4,
                     q=1e4, rolling_limit_fraction=0.25)
    assert rec["strong_fraction"] == 1.0 and rec["weak_fraction"] == pytest.approx(1 / 3)
    res = {"v": {"liqdem": [rec], "yade": None}}
    assert sc.variant_rows(res, "v", strains=(0.01,)) == ["| v | 1.00 | 50.0 | 50.0 / 100.0 / 33.3 | – | – |"]
    row = sc.chapter_rows([rec], "UC1")[0]
    assert row.startswith("| UC1 | 1.0 | 50.0 | 50.0 |") and row.endswith("| 100.0 / 33.3 | 25.0 |")
    assert row.count("|") == len(sc.TOLERANCES) + 6


def _rolling_at_cap_while_the_overlap_grows():
    """Two spheres approaching (δ grows by about 1 % a step) with one spinning, μ_r = 0.12 (L_r = μ_r·a): after
    20 steps the rolling spring is at its cap.  Returns (sim, material, pair table, contact arrays)."""
    from liqdem.measure import contact_arrays
    from liqdem.params import Integration, Material, RollingResistance

    from .helpers import R, two_spheres
    mat = Material(rolling=RollingResistance(coefficient=0.12), friction=0.32)
    sim = two_spheres(4e-3 * R, material=mat, integration=Integration(local_damping=0.0, dt=1e-8))
    sim.v[0, 0] = 0.34                               # m/s towards the other sphere: v·Δt ≈ 1 % of δ
    sim.w[0, 2] = 100.0                              # rad/s: the rolling spring reaches its cap in a few steps
    sim.run(20)
    return sim, mat, sim.pair_table(), contact_arrays(sim)


def test_the_stored_rolling_moment_is_at_the_cap_of_the_last_force_evaluation():
    """The kernel capped M_r at μ_r·a(δ)·F_n with the δ of its own evaluation (recovered from F_n by Hertz)."""
    from .helpers import R
    sim, mat, t, c = _rolling_at_cap_while_the_overlap_grows()
    assert t.rolling_at_limit[0]
    fn, mr = c["fn"][0], np.linalg.norm(c["mr"][0])
    delta = (3.0 * fn / (4.0 * mat.effective_modulus * math.sqrt(R / 2))) ** (2.0 / 3.0)
    assert mr == pytest.approx(0.12 * math.sqrt(R / 2 * delta) * fn, rel=1e-12)


@pytest.mark.xfail(strict=True, reason="measure.limit_status (src/liqdem/measure.py:118) takes the overlap of the "
                   "rolling lever from the branch at the positions after the last particle update, while F_n and M_r "
                   "are those of the last force evaluation: a capped spring reads 0.9975 of its limit here and is "
                   "not counted (rolling_yield_fraction low where δ changes fast, i.e. at low p'); the sliding "
                   "criterion does not use the branch and is not affected")
def test_the_measured_rolling_limit_agrees_with_the_kernel_when_the_overlap_changes():
    sim, mat, t, c = _rolling_at_cap_while_the_overlap_grows()
    assert bool(c["status"][0] & 2) == bool(t.rolling_at_limit[0])
