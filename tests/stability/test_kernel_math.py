"""The kernel's own arc tangents and planar norm against libm (``math``), fdlibm's branches and
exact values."""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest
from numba import njit

from swarmstab.stability import backends, kernel_math

pytestmark = pytest.mark.skipif(not backends.numba_available(), reason="numba does not import")


@njit(cache=False)
def _atan2_all(y, x, out):
    for i in range(y.size):
        out[i] = kernel_math.atan2(y[i], x[i])


@njit(cache=False)
def _atan_all(x, out):
    for i in range(x.size):
        out[i] = kernel_math.atan(x[i])


def _ulps(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    return np.abs(got - want) / np.spacing(np.abs(want))


def _wide(rng, n: int) -> np.ndarray:
    """Signed values over 18 decades, both signs, and every interval of the reduction."""
    return rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-9, 9, n)


def test_atan2_within_one_ulp_of_libm(rng):
    y, x = _wide(rng, 200_000), _wide(rng, 200_000)
    out = np.empty_like(y)
    _atan2_all(y, x, out)
    want = np.array([math.atan2(a, b) for a, b in zip(y, x, strict=True)])
    assert _ulps(out, want).max() <= 1.0
    assert np.all(np.sign(out) == np.sign(want))


def test_atan2_at_the_interval_boundaries_and_exact_angles():
    # the reduction's breakpoints 7/16, 11/16, 19/16, 39/16 and their neighbours
    r = np.array([7 / 16, 11 / 16, 19 / 16, 39 / 16])
    r = np.concatenate([r, np.nextafter(r, 0), np.nextafter(r, 4)])
    y = np.concatenate([r, -r, r, -r])
    x = np.concatenate([np.ones(12), np.ones(12), -np.ones(12), -np.ones(12)])
    out = np.empty_like(y)
    _atan2_all(y, x, out)
    want = np.array([math.atan2(a, b) for a, b in zip(y, x, strict=True)])
    assert _ulps(out, want).max() <= 1.0
    exact = [(1.0, 1.0, math.pi / 4), (1.0, 0.0, math.pi / 2), (0.0, -1.0, math.pi),
             (-0.0, -1.0, -math.pi), (-1.0, 0.0, -math.pi / 2), (1.0, -1.0, 3 * math.pi / 4)]
    ys, xs = np.array([e[0] for e in exact]), np.array([e[1] for e in exact])
    out = np.empty(len(exact))
    _atan2_all(ys, xs, out)
    assert out.tolist() == [e[2] for e in exact]


def test_atan2_signed_zeros_infinities_and_nan_as_libm():
    vals = [0.0, -0.0, 1.0, -1.0, math.inf, -math.inf, math.nan]
    y = np.array([a for a in vals for _ in vals])
    x = np.array([b for _ in vals for b in vals])
    out = np.empty_like(y)
    _atan2_all(y, x, out)
    for a, b, got in zip(y, x, out, strict=True):
        want = math.atan2(a, b)
        if math.isnan(want):
            assert math.isnan(got), (a, b)
        else:
            assert got == want and math.copysign(1, got) == math.copysign(1, want), (a, b)


def test_atan_within_one_ulp_of_libm(rng):
    x = np.concatenate([_wide(rng, 100_000), [0.0, -0.0, math.inf, -math.inf]])
    out = np.empty_like(x)
    _atan_all(x, out)
    want = np.array([math.atan(v) for v in x])
    assert _ulps(out, want).max() <= 1.0
    assert math.copysign(1, out[-3]) == -1.0  # atan(-0) = -0


def _fdlibm_atan_positive(x: float) -> float:
    """fdlibm's ``s_atan.c`` for ``x >= 0``, with its branches, in Python's doubles (the same
    operations, each rounded once): the reference of the kernel's branch-free selection."""
    k = kernel_math
    if x < 0.4375:
        hi = None
    elif x < 0.6875:
        hi, lo, x = k._HI0, k._LO0, (2.0 * x - 1.0) / (2.0 + x)
    elif x < 1.1875:
        hi, lo, x = k._HI1, k._LO1, (x - 1.0) / (x + 1.0)
    elif x < 2.4375:
        hi, lo, x = k._HI2, k._LO2, (x - 1.5) / (1.0 + 1.5 * x)
    else:
        hi, lo, x = k._HI3, k._LO3, -1.0 / x
    z = x * x
    w = z * z
    s1 = z * (k._A0 + w * (k._A2 + w * (k._A4 + w * (k._A6 + w * (k._A8 + w * k._A10)))))
    s2 = w * (k._A1 + w * (k._A3 + w * (k._A5 + w * (k._A7 + w * k._A9))))
    if hi is None:
        return x - x * (s1 + s2)
    return hi - ((x * (s1 + s2) - lo) - x)


@njit(cache=False)
def _atan_positive_all(x, out):
    for i in range(x.size):
        out[i] = kernel_math.atan_positive(x[i])


def test_atan_positive_selects_what_fdlibm_branches_to_bit_for_bit(rng):
    edges = np.array([0.4375, 0.6875, 1.1875, 2.4375])
    x = np.concatenate([np.abs(_wide(rng, 50_000)), rng.uniform(0, 3, 50_000), edges,
                        np.nextafter(edges, 0), np.nextafter(edges, 4), [0.0, 5e-324, math.inf]])
    out = np.empty_like(x)
    _atan_positive_all(x, out)
    want = np.array([_fdlibm_atan_positive(float(v)) for v in x])
    assert np.array_equal(out.view(np.int64), want.view(np.int64))


@njit(cache=False, error_model="numpy")
def _atan2_in_lanes(y, x, out):
    lanes = kernel_math.lane_buffer()
    for start in range(0, y.size, kernel_math.LANES):
        for t in range(kernel_math.LANES):
            lanes[0, t], lanes[1, t] = y[start + t], x[start + t]
        kernel_math.atan2_lanes(lanes)
        for t in range(kernel_math.LANES):
            out[start + t] = lanes[2, t]


def test_atan2_in_lanes_is_the_scalar_atan2_bit_for_bit(rng):
    vals = [0.0, -0.0, 1.0, -1.0, 1e-300, math.inf, -math.inf, math.nan]
    specials = np.array([(a, b) for a in vals for b in vals])
    pairs = np.concatenate([np.column_stack([_wide(rng, 20_000), _wide(rng, 20_000)]),
                            specials])
    pairs = pairs[rng.permutation(len(pairs))]  # specials share the lanes with ordinary pairs
    pairs = pairs[:len(pairs) // kernel_math.LANES * kernel_math.LANES]
    y, x = np.ascontiguousarray(pairs[:, 0]), np.ascontiguousarray(pairs[:, 1])
    out, want = np.empty_like(y), np.empty_like(y)
    _atan2_in_lanes(y, x, out)
    _atan2_all(y, x, want)
    assert np.array_equal(out.view(np.int64), want.view(np.int64))
    assert np.isnan(out).sum() == (np.isnan(y) | np.isnan(x)).sum() > 0


def test_hypot_is_the_rounded_planar_norm(rng):
    x, y = rng.normal(0, 500, 1000), rng.normal(0, 500, 1000)
    got = np.array([kernel_math.hypot(a, b) for a, b in zip(x, y, strict=True)])
    assert _ulps(got, np.hypot(x, y)).max() <= 1.0
    assert kernel_math.hypot(3.0, 4.0) == 5.0


@njit(cache=False)
def _sincos_all(x, s, c):
    kernel_math.sincos_rows(x, s, c)


def _libm_sincos(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    def one(f, v):
        try:
            return f(v)
        except ValueError:  # math.sin(inf): libm's NaN
            return math.nan
    return (np.array([one(math.sin, v) for v in x]), np.array([one(math.cos, v) for v in x]))


@pytest.mark.parametrize("half_width", [1e-3, 8.0, 1e5, 1.1 * kernel_math.SINCOS_LIMIT])
def test_sincos_within_one_ulp_of_libm(rng, half_width):
    # the kernel's angles (a few radians), tiny ones, and beyond the reduction's limit (libm)
    x = rng.uniform(-half_width, half_width, 100_000)
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_all(x, s, c)
    want_s, want_c = _libm_sincos(x)
    assert _ulps(s, want_s).max() <= 1.0
    assert _ulps(c, want_c).max() <= 1.0


def test_sincos_near_multiples_of_half_pi_zeros_and_non_finite():
    # where the remainder cancels (cos(pi/2) = 6.1e-17 must keep its digits), signed zeros,
    # subnormals, infinities and NaN as libm
    x = np.array([q * math.pi / 2 for q in range(-64, 65)]
                 + [0.0, -0.0, 5e-324, -5e-324, 1e-300, math.inf, -math.inf, math.nan, 1e300])
    x = np.concatenate([x, np.nextafter(x, math.inf), np.nextafter(x, -math.inf)])
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_all(x, s, c)
    want_s, want_c = _libm_sincos(x)
    for got, want in ((s, want_s), (c, want_c)):
        nan = np.isnan(want)
        assert np.array_equal(np.isnan(got), nan)
        assert _ulps(got[~nan], want[~nan]).max() <= 1.0
        assert np.array_equal(np.signbit(got[~nan]), np.signbit(want[~nan]))


def _doubles_nearest_half_pi_multiples(remainder_below: Fraction) -> np.ndarray:
    """The doubles nearest to ``k pi/2``, ``k = 1 .. 2^19`` (the reduction's whole range),
    whose distance to ``k pi/2`` is below ``remainder_below``: found in exact rational
    arithmetic against a 280-bit pi/2."""
    with mpmath.workprec(300):
        half_pi = Fraction(int(mpmath.floor(mpmath.pi / 2 * 2**280)), 2**280)
    out = []
    for k in range(1, 2**19 + 1):
        exact = k * half_pi
        x = float(exact)  # correctly rounded
        if abs(Fraction(x) - exact) < remainder_below:
            out.append(x)
    return np.array(out)


def test_sincos_is_correctly_rounded_where_the_reduction_cancels():
    # The hardest arguments of the reduction: the doubles within 2^-46 of a multiple of pi/2
    # (1101 of them up to SINCOS_LIMIT; the closest, 29 pi/2, within 2^-60.5). There sin or
    # cos is the remainder itself, and the other one is 1 to the last bit, so a reduction
    # that keeps every bit of the remainder gives the correctly rounded values: equal to a
    # 300-bit reference. (Without e_rem_pio2's third iteration 20 of them are 1 ulp off.)
    x = _doubles_nearest_half_pi_multiples(Fraction(1, 2**46))
    assert x.size > 1000
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_all(x, s, c)
    with mpmath.workprec(300):
        want_s = np.array([float(mpmath.sin(mpmath.mpf(v))) for v in x])
        want_c = np.array([float(mpmath.cos(mpmath.mpf(v))) for v in x])
    assert np.array_equal(s, want_s)
    assert np.array_equal(c, want_c)
