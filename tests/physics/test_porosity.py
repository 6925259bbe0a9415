"""liqdem.porosity: the exact volume of spheres inside a box, against closed forms and a lattice."""

import math

import numpy as np
import pytest

from liqdem import porosity
from liqdem.porosity import disk_in_rectangle, sphere_in_box

VOL = 4.0 / 3.0 * math.pi


def test_a_sphere_wholly_inside_or_outside():
    c = np.array([[0.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    v = sphere_in_box(c, np.array([1.0, 1.0]), [-2, -2, -2], [2, 2, 2])
    assert v[0] == pytest.approx(VOL, rel=1e-15) and v[1] == 0.0


@pytest.mark.parametrize("h", [0.05, 0.3, 0.999, 1.5])
def test_a_cap_cut_by_one_face(h):
    """The part beyond a plane at distance 1 − h from the centre: the cap πh²(3R − h)/3."""
    v = sphere_in_box(np.zeros((1, 3)), np.array([1.0]), [-2, -2, 1.0 - h], [2, 2, 2])[0]
    assert v == pytest.approx(math.pi * h * h * (3.0 - h) / 3.0, rel=1e-12, abs=1e-15)


def test_a_half_a_quarter_and_an_eighth_by_symmetry():
    one = np.array([1.0])
    z = np.zeros((1, 3))
    assert sphere_in_box(z, one, [0, -2, -2], [2, 2, 2])[0] == pytest.approx(VOL / 2, rel=1e-12)
    assert sphere_in_box(z, one, [0, 0, -2], [2, 2, 2])[0] == pytest.approx(VOL / 4, rel=1e-12)
    assert sphere_in_box(z, one, [0, 0, 0], [2, 2, 2])[0] == pytest.approx(VOL / 8, rel=1e-12)


def test_a_box_inside_the_sphere_is_counted_whole():
    v = sphere_in_box(np.zeros((1, 3)), np.array([1.0]), [-0.5, -0.5, -0.5], [0.5, 0.5, 0.5])[0]
    assert v == pytest.approx(1.0, rel=1e-12)


def test_volumes_add_up_when_a_box_is_split():
    rng = np.random.default_rng(3)
    c = rng.uniform(0.0, 10.0, (3000, 3))
    r = rng.uniform(0.3, 0.6, 3000)
    whole = sphere_in_box(c, r, [1, 1, 1], [9, 9, 9])
    parts = sum(sphere_in_box(c, r, lo, hi) for lo, hi in (([1, 1, 1], [4.3, 9, 9]), ([4.3, 1, 1], [9, 6.1, 9]),
                                                              ([4.3, 6.1, 1], [9, 9, 9])))
    assert np.max(np.abs(parts - whole) / (VOL * r ** 3)) < 1e-9     # the quadrature's error


def test_against_a_fine_grid_of_points():
    rng = np.random.default_rng(7)
    n = 160
    g = (np.arange(n) + 0.5) / n * 2.0 - 1.0
    pts = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    for _ in range(4):
        c, r = rng.uniform(-0.6, 0.6, 3), rng.uniform(0.4, 1.0)
        lo, hi = rng.uniform(-1.2, -0.1, 3), rng.uniform(0.1, 1.2, 3)
        p = pts * r + c
        inside = (np.sum((p - c) ** 2, axis=1) <= r * r) & np.all((p >= lo) & (p <= hi), axis=1)
        grid = inside.sum() * (2 * r / n) ** 3
        assert sphere_in_box(c[None], np.array([r]), lo, hi)[0] == pytest.approx(grid, abs=4e-3 * VOL * r ** 3)


def test_the_disk_in_a_rectangle_matches_its_halves_and_quarters():
    rho = np.array([1.0])
    assert disk_in_rectangle(rho, -2, 2, -2, 2)[0] == pytest.approx(math.pi)
    assert disk_in_rectangle(rho, 0, 2, -2, 2)[0] == pytest.approx(math.pi / 2)
    assert disk_in_rectangle(rho, 0, 2, 0, 2)[0] == pytest.approx(math.pi / 4)
    assert disk_in_rectangle(rho, -2, 0, -2, 0)[0] == pytest.approx(math.pi / 4)
    assert disk_in_rectangle(np.array([0.0]), -1, 1, -1, 1)[0] == 0.0


class _Lattice:
    """A simple cubic lattice of equal spheres (spacing 2R) between walls: the shape porosity needs."""

    def __init__(self, k=10, radius=1.0):
        from types import SimpleNamespace
        x = (np.arange(k) + 0.5) * 2 * radius
        self.positions = np.stack(np.meshgrid(x, x, x, indexing="ij"), -1).reshape(-1, 3)
        self.radius = np.full(self.positions.shape[0], radius)
        self.walls = SimpleNamespace(active=True, pos=np.array([0.0, 2 * k * radius] * 3))
        self.d50 = 2.0 * radius
        self.box_lengths = np.full(3, 2.0 * k * radius)


def test_a_simple_cubic_lattice_has_e_6_over_pi_minus_1_in_every_region_and_shell():
    from liqdem.porosity import region_void_ratio, void_ratio_profile
    lat = _Lattice()
    e = 6.0 / math.pi - 1.0
    for inset in (0.5, 1.0, 1.5, 2.0, 3.0):      # whole periods: faces through centres or at the tangent planes
        assert region_void_ratio(lat, inset) == pytest.approx(e, rel=1e-9)
    prof = void_ratio_profile(lat, 1.0, 7)
    assert np.allclose(prof[:5], e, rtol=1e-9) and np.all(np.isnan(prof[5:]))


def test_a_periodic_cell_has_a_profile_of_nans_of_the_asked_length():
    """No walls, no shells: NaN of the fixed length (a campaign gridding periodic and walls combines its
    cases into one array; the empty profile it had failed to broadcast there), empty without a length."""
    from types import SimpleNamespace
    from liqdem.porosity import void_ratio_profile
    cell = SimpleNamespace(walls=SimpleNamespace(active=False))
    prof = void_ratio_profile(cell, 1.0, 8)
    assert prof.shape == (8,) and np.all(np.isnan(prof))
    assert void_ratio_profile(cell, 1.0).shape == (0,)


@pytest.mark.parametrize("n", [1, 2, 5, porosity.NODES])
def test_the_gauss_legendre_rule_is_numpys_and_exact_to_degree_2n_minus_1(n):
    x, w = porosity.gauss_legendre(n)
    xr_, wr = np.polynomial.legendre.leggauss(n)
    np.testing.assert_allclose(x, xr_, rtol=0, atol=1e-15)
    np.testing.assert_allclose(w, wr, rtol=1e-12, atol=0)   # numpy's end weights at n = 24 are 1e-13 off
    if n == 24:   # w_1 of the 24-point rule, 0.01234122979998719954680566707... (to 1 ulp)
        assert w[0] == pytest.approx(0.012341229799987199547, rel=3e-16)
    for k in range(2 * n):
        exact = 0.0 if k % 2 else 2.0 / (k + 1)
        assert np.sum(w * x ** k) == pytest.approx(exact, abs=1e-14)


def test_the_compiled_arccos_and_arcsin_are_the_c_librarys_bits():
    """kernels.libm gives exactly the C library's values (packing.elementwise of math.acos/asin), on the
    domain's ends, signed zeros, subnormals and a million random points, for any shape and stride."""
    from liqdem.kernels.libm import acos_each, asin_each
    from liqdem.packing import elementwise
    ends = [-1.0, 1.0, 0.0, -0.0, 5e-324, -5e-324, np.nextafter(1.0, 0.0), np.nextafter(-1.0, 0.0), 0.5]
    x = np.concatenate([ends, np.random.default_rng(7).uniform(-1.0, 1.0, 1_000_000)])
    for compiled, fn in ((acos_each, math.acos), (asin_each, math.asin)):
        for a in (x, x[:-1].reshape(-1, 4, 2), x[::3]):
            got, want = compiled(a), elementwise(fn, a)
            assert got.shape == a.shape
            assert np.array_equal(got.view(np.int64), want.view(np.int64))
