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


def test_the_measured_rolling_limit_agrees_with_the_kernel_when_the_overlap_changes():
    """measure.limit_status takes the lever's δ from F_n (the last force evaluation's, as the kernel's cap), not
    from the branch at the positions after the particle update: the capped spring counts, at the cap to
    rounding.  Taken from the branch, the spring here reads 0.9975 of its limit and is missed."""
    from liqdem.kernels.contact_law import hertz_overlap
    from .helpers import R
    sim, mat, t, c = _rolling_at_cap_while_the_overlap_grows()
    assert t.rolling_at_limit[0] and bool(c["status"][0] & 2)
    fn, mr, rstar = c["fn"][0], np.linalg.norm(c["mr"][0]), R / 2
    then = hertz_overlap(mat.effective_modulus, rstar, fn)   # δ of the last force evaluation
    assert mr / (0.12 * math.sqrt(rstar * then) * fn) == pytest.approx(1.0, abs=1e-14)
    now = 2 * R - np.linalg.norm(c["branch"][0])          # δ at the positions after the update: larger
    assert mr / (0.12 * math.sqrt(rstar * now) * fn) < 1.0 - 1e-3


# ----------------------------------------------------------------------------- the chapter's section (sliding_book)

TOLS = [0.0, 1e-9, 1e-6, 1e-3, 1e-2, 0.05]


def _rec(g, p, f, strong=0.1, weak=0.5, **extra):
    """A record at γ = ``g`` (1), p' = ``p`` (Pa) with the fraction ``f`` at every tolerance but ε = 0 (0.8 f)."""
    return dict(shear_strain=g, p=p, fractions={repr(t): (0.8 * f if t == 0.0 else f) for t in TOLS},
                strong_fraction=strong, weak_fraction=weak, kernel_flag_fraction=f, mean_ratio=0.7,
                max_ratio=1.0 + 2.0 ** -50, rolling_limit_fraction=0.25, **extra)


def _case(**kw):
    base = dict(mu=0.32, damping=0.7, dt=1e-7, erate=35.0, relax_steps=5000, rolling=None, drained=False,
                lateral_stress=95e3, rolling_every=10)
    return dict(base, **kw)


def _made(free=0.30, roll=0.80, shift=0.01):
    """A hand-made check: each variant has records at γ = 0, 1 % and 10 % in both codes (YADE's fractions
    ``shift`` above liqdem's); ``base`` liquefies at 10 % (p' = 1 kPa), where YADE is 0.1 above."""
    def variant(f, case, p_end=1e5, strong=0.1):
        liq = [_rec(0.0, 1e5, 0.02), _rec(0.01, 5e4, f, strong), _rec(0.10, p_end, f, strong)]
        yade = [dict(r, fractions={k: v + shift for k, v in r["fractions"].items()}) for r in liq]
        if p_end < 5e3:
            yade[2] = dict(yade[2], fractions={k: v + 0.1 for k, v in liq[2]["fractions"].items()})
        return {"case": case, "liqdem": liq, "yade": yade}
    sc = {"base": variant(free, _case(), p_end=1e3), "drained": variant(free, _case(drained=True)),
          "damping_0.2": variant(free + 0.02, _case(damping=0.2)), "slow_rate": variant(free - 0.04, _case(erate=3.5)),
          "mu_0.5": variant(0.2, _case(mu=0.5), strong=0.03), "drained_mu_0.5": variant(0.2, _case(mu=0.5, drained=True)),
          "rolling_paper": variant(roll, _case(rolling="paper"), strong=0.65),
          "drained_rolling_paper": variant(roll, _case(rolling="paper", drained=True), strong=0.65),
          "rolling_radius": variant(roll + 0.04, _case(rolling="radius")),
          "rolling_mu_r_0.12": variant(free, _case(rolling="mu_r_0.12"))}
    snaps = [dict(_rec(0.0, 1e5, 0.0), max_ratio=1.3), _rec(0.02, 9e4, 0.75), _rec(0.05, 8e4, 0.70), _rec(0.2, 7e4, 0.6)]
    sample = lambda f, liq: {"records": [dict(_rec(0.0, 1e5, 0.01), liquefied=False),  # noqa: E731
                                         dict(_rec(0.01, 5e4, f, rolling_limit_fraction_fn_overlap=0.3,
                                                   rolling_kernel_flag_fraction=0.29), liquefied=liq)]}
    return {"provenance": {"git_commit": "0123456789abcdef", "yade_version": "2023.02a-1"}, "tolerances": TOLS,
            "histories": {t: {"band_2_10": {"git_commit": "fedcba9876543210"}, "snapshots": snaps} for t in ("UC1", "UC2")},
            "samples": {f"{t}_{k}": sample(f, k == "free") for t in ("UC1", "UC2", "UC3")
                        for k, f in (("rolling", 0.77), ("free", 0.3))}, "shared_case": sc}


def test_book_values_of_a_hand_made_check():
    from liqdem.studies import sliding_book as sb
    r = sb.book_values(_made())
    v = r["values"]
    assert r["case"] == "spring"
    assert str(v["sc_max_diff"]) == "1.0" and str(v["sc_max_diff_liq"]) == "10.0"   # the liquefied record apart
    assert str(v["sc_free"]) == "30–31" and str(v["sc_roll"]) == "80–81" and str(v["sc_radius"]) == "84–85"
    assert str(v["sc_roll_strong"]) == "65" and str(v["sc_free_strong"]) == "10"
    assert str(v["sc_damp_rate"]) == "4"                     # slow_rate's 4 points; γ = 0 and the liquefied end left out
    assert str(v["sc_liq_g"]) == "10" and str(v["sc_liq_p"]) == "1"
    assert str(v["sc_tol_add"]) == "0.0" and str(v["sc_exact_miss"]) == "20"   # snapshots at 2 and 5 %, not 0 or 20 %
    assert str(v["sc_max_excess"]) == "8.9 × 10⁻¹⁶" and str(v["sc_dt"]) == "10⁻⁷" and str(v["sc_p0"]) == "100.0"
    assert str(v["sc_s_roll"]) == "77.0" and str(v["sc_liq_UC2"]) == "1.0" and str(v["sc_commit"]) == "0123456789"
    assert sb.book_values(_made(shift=0.05))["case"] == "differ"
    assert sb.book_values(_made(roll=0.30))["case"] == "agree"
    case, values = sb.verification(_made(), "3")
    assert case == "agree" and values["pack_n"] == "3" and str(values["sc_yade"]) == "2023.02a-1"
    assert str(values["sc_max_diff"]) == "1.0" and str(values["sc_agree"]) == "3"
    assert sb.verification(_made(shift=0.05), "3")[0] == "differ"


def test_tables_of_a_hand_made_check():
    from liqdem.studies import sliding_book as sb
    d = _made()
    rows, head = sb.tolerance_table(d)
    assert [r[:2] for r in rows] == [["UC1", "2.0"], ["UC1", "5.0"], ["UC2", "2.0"], ["UC2", "5.0"]]
    assert rows[0][3:] == ["60.0", "75.0", "75.0", "75.0", "75.0", "75.0", "10.0 / 50.0", "25.0"] and len(head) == 11
    rows, head = sb.shared_table(d, strains=(0.0, 0.01))
    assert [r[:3] for r in rows] == [["liqdem", "0", "100.0"], ["YADE", "0", "100.0"], ["liqdem", "1", "50.0"],
                                     ["YADE", "1", "50.0"]]
    assert rows[3][6] == "31.0" and len(rows[3]) == len(head)
    d["shared_case"]["slow_rate"]["yade"] = None
    rows, head = sb.variant_table(d, picks=(("slow_rate", 0.01), ("rolling_paper", 0.1)))
    assert rows[0] == ["undrained, ε̇_a = 3.5 s⁻¹", "1.0", "50.0", "26.0 / 10.0 / 50.0", "–", "–"]
    assert rows[1][0] == "undrained, rolling, L_r = μ_r·a" and rows[1][5] == "81.0 / 65.0 / 50.0"
    rows, head = sb.rolling_count_table(d, "UC3_rolling")
    assert rows == [["1", "50.0", "25.0", "30.0", "29.0"]] and len(head) == 5


def test_variant_names_and_powers_of_ten():
    from liqdem.studies import sliding_book as sb
    assert sb.label(_case(mu=0.5, drained=True, damping=0.2), _case()) == "drained, μ = 0.5, α = 0.2"
    assert sb.label(_case(rolling="radius"), _case()) == "undrained, rolling, L_r = μ_r·R*"
    assert sb._sci(1e-7) == "10⁻⁷" and sb._sci(3.5e-4) == "3.5 × 10⁻⁴" and sb._sci(100.0) == "10²"


def test_pack_values_from_a_hand_made_header(tmp_path):
    from liqdem.studies import sliding_book as sb
    f = tmp_path / "p.txt"
    f.write_text("# N 3\n# cell 1 1 1\n# porosity 0.4\n# stress_xx_yy_zz_Pa 9e4 1e5 1.1e5\n0 0 0 1e-4\n")
    assert {k: str(v) for k, v in sb.pack_values(f).items()} == dict(sc_pack_n="3", sc_pack_e="0.667", sc_pack_p="100")


def test_the_committed_check_reads_as_the_section_says():
    """The committed file: the codes agree within AGREE_POINTS while p' lasts, the spring lifts the fraction, and
    every table row is as wide as its header."""
    from liqdem.studies import sliding_book as sb
    d = sb.load()
    r = sb.book_values(d)
    assert r["case"] == "spring" and float(str(r["values"]["sc_max_diff"])) <= sb.AGREE_POINTS
    assert str(r["values"]["sc_s_roll"]) == "77.1" and str(r["values"]["sc_s_free"]) == "30.2"
    for rows, head in (sb.tolerance_table(d), sb.shared_table(d), sb.variant_table(d), sb.rolling_count_table(d)):
        assert rows and all(len(x) == len(head) for x in rows)
    assert len(sb.tolerance_table(d)[0]) == len(sb.band(d)) == 9
    from liqdem.studies.sources import repo_root
    assert str(sb.pack_values(repo_root() / d["provenance"]["pack"])["sc_pack_n"]) == "2000"


def test_the_file_says_whether_its_rolling_count_is_the_fixed_one():
    from liqdem.studies import sliding_book as sb
    rec = {"shear_strain": 0.02, "p": 5e4, "rolling_limit_fraction": 0.3, "rolling_limit_fraction_fn_overlap": 0.3,
           "rolling_kernel_flag_fraction": 0.3}
    d = {"samples": {"UC3_rolling": {"records": [dict(rec), dict(rec)]}}}
    assert sb.measured_as_fixed(d)
    d["samples"]["UC3_rolling"]["records"][1]["rolling_limit_fraction"] = 0.28      # the old count, low
    assert not sb.measured_as_fixed(d)
