"""Elementary functions of the compiled kernel: arc tangents, sine and cosine, and the planar
norm. The lane loops (:func:`atan2_lanes`, :func:`sincos_rows`) and the kernels they call are
inlined at numba's IR level, so that each loop is vectorised where it is used; the scalar
helpers (:func:`wrap`, :func:`rem2pi`, :func:`hypot`) are ordinary compiled functions that LLVM
inlines.

The rules call the two-argument arc tangent ten times per UAV and rule evaluation (the
azimuths and elevations of (12)-(25)); through libm each call is an out-of-line call into a
correctly rounded routine, about a third of the kernel's time. :func:`atan2` here is the
classic fdlibm (Sun, 1993) algorithm: reduction of ``|y/x|`` to one of five intervals,
``atan`` of the reduced argument by an odd polynomial of degree 23, the interval's constant
added in two parts. Its error is below 1 ulp; it differs from libm's ``atan2`` by at most
1 ulp (``tests/stability/test_kernel_math.py``), as NumPy's own SIMD ``arctan2`` already does
in some cases, so the backends agree to rounding, not bit for bit. The interval is selected,
not branched to, so that the rule stage answers all the arc tangents of one UAV's rule
evaluation at once in SIMD lanes (:func:`atan2_lanes` over :func:`lane_buffer`).

:func:`sincos` is fdlibm's sine and cosine (FreeBSD's ``k_sin.c`` and ``k_cos.c`` after the
medium-size Cody-Waite reduction of ``e_rem_pio2.c`` by pi/2 in three 33-bit parts), written
without branches: the quadrant picks the kernel by selects, so that a loop of it over an array
runs in SIMD lanes (:func:`sincos_rows`), where libm's ``sin`` and ``cos`` are two out-of-line
calls per angle, 16 per agent-step of the kernel. Its error is below 1 ulp, so it differs from
libm's by at most 1 ulp (``tests/stability/test_kernel_math.py``); NumPy's own ``sin`` and
``cos`` on this machine's AVX-512 are not libm's either.

:func:`hypot` is ``sqrt(x^2 + y^2)``: the planar distances here are metres and rule sums, far
from overflow and underflow, where libm's scaling buys nothing.
"""

from __future__ import annotations

import math

import numpy as np
from llvmlite import ir
from numba import carray, njit, types
from numba.extending import intrinsic

# fdlibm s_atan.c: atan(0.5), atan(1), atan(1.5), atan(inf) in two parts, and the polynomial.
_HI0, _HI1, _HI2, _HI3 = (4.63647609000806093515e-01, 7.85398163397448278999e-01,
                          9.82793723247329054082e-01, 1.57079632679489655800e+00)
_LO0, _LO1, _LO2, _LO3 = (2.26987774529616870924e-17, 3.06161699786838301793e-17,
                          1.39033110312309984516e-17, 6.12323399573676603587e-17)
_A0, _A1, _A2, _A3 = (3.33333333333329318027e-01, -1.99999999998764832476e-01,
                      1.42857142725034663711e-01, -1.11111104054623557880e-01)
_A4, _A5, _A6, _A7 = (9.09088713343650656196e-02, -7.69187620504482999495e-02,
                      6.66107313738753120669e-02, -5.83357013379057348645e-02)
_A8, _A9, _A10 = (4.97687799461593236017e-02, -3.65315727442169155270e-02,
                  1.62858201153657823623e-02)
_PI = 3.14159265358979311600e+00
_PI_LO = 1.2246467991473531772e-16
# fdlibm k_sin.c, k_cos.c (FreeBSD) and e_rem_pio2.c: the polynomials, 2/pi, and pi/2 in parts.
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, \
    -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, \
    1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, \
    2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, \
    -1.13596475577881948265e-11
_INVPIO2 = 6.36619772367581382433e-01
_PIO2_1, _PIO2_1T = 1.57079632673412561417e+00, 6.07710050650619224932e-11
_PIO2_2, _PIO2_2T = 6.07710050630396597660e-11, 2.02226624879595063154e-21
_PIO2_3, _PIO2_3T = 2.02226624871116645580e-21, 8.47842766036889956997e-32
_ROUND = 6755399441055744.0  # 1.5 * 2**52: x + _ROUND - _ROUND rounds x to an integer
#: :func:`sincos` is accurate for ``|x| <= SINCOS_LIMIT`` (the multiple of pi/2 taken off has
#: at most 20 bits, so that its products with the 33-bit parts of pi/2 are exact).
SINCOS_LIMIT = 2.0**19 * 1.5707963267948966
#: Columns of :func:`lane_buffer`: arc tangents answered together by :func:`atan2_lanes`
#: (four SIMD vectors of four doubles).
LANES = 16


@njit(cache=True, inline="always", error_model="numpy")
def atan_positive(x: float) -> float:
    """``atan(x)`` for ``x >= 0`` (``inf`` included): fdlibm's ``atan``, without branches.

    fdlibm picks one of five reductions of ``x`` (``(2 x - 1) / (2 + x)``, ``(x - 1) / (x + 1)``,
    ``(x - 1.5) / (1 + 1.5 x)``, ``-1 / x``, or none) and adds the interval's constant in two
    parts; here the interval's constants are selected, not branched to, as
    ``(a x - b) / (a + b x)`` (or ``-1 / x``), so that a loop over many arguments runs in SIMD
    lanes. The operations on the selected constants are fdlibm's, and so is the result, bit for
    bit (the first interval's ``x - x s`` is computed as ``0 - ((x s - 0) - x)``, the same
    number; ``tests/stability/test_kernel_math.py`` holds it against fdlibm's branches).
    """
    q1 = x >= 0.4375
    q2 = x >= 0.6875
    q3 = x >= 1.1875
    q4 = x >= 2.4375
    hi = _HI3 if q4 else (_HI2 if q3 else (_HI1 if q2 else (_HI0 if q1 else 0.0)))
    lo = _LO3 if q4 else (_LO2 if q3 else (_LO1 if q2 else (_LO0 if q1 else 0.0)))
    a = 1.0 if q2 else (2.0 if q1 else 1.0)
    b = 1.5 if q3 else (1.0 if q1 else 0.0)
    r = (-1.0 if q4 else a * x - b) / (x if q4 else a + b * x)  # one division
    z = r * r
    w = z * z
    s1 = z * (_A0 + w * (_A2 + w * (_A4 + w * (_A6 + w * (_A8 + w * _A10)))))
    s2 = w * (_A1 + w * (_A3 + w * (_A5 + w * (_A7 + w * _A9))))
    return hi - ((r * (s1 + s2) - lo) - r)


@njit(cache=True, inline="always", error_model="numpy")
def atan(x: float) -> float:
    """``atan(x)``, within 1 ulp of ``math.atan``."""
    if x != x:
        return x
    return math.copysign(atan_positive(abs(x)), x)


@njit(cache=True, inline="always", error_model="numpy")
def atan2_finite(y: float, x: float) -> float:
    """``atan2(y, x)`` for finite ``x`` and ``y`` (signed zeros included), without branches:
    a loop of it runs in SIMD lanes (:func:`atan2_lanes`). At ``x = 0`` it divides by zero on
    purpose (``y / 0 = inf`` reduces to pi/2, ``0 / 0`` is replaced): callers compile with
    ``error_model="numpy"`` (IEEE division), as the kernel does."""
    ax, ay = abs(x), abs(y)
    z = atan_positive(ay / ax)  # ay / 0 = inf: pi / 2; 0 / 0 is replaced below
    z = _PI - (z - _PI_LO) if x < 0.0 else z
    zero = _PI if math.copysign(1.0, x) < 0.0 else 0.0  # atan2(+-0, +-0)
    return math.copysign(zero if (ay == 0.0 and ax == 0.0) else z, y)


@njit(cache=True, inline="always", error_model="numpy")
def atan2(y: float, x: float) -> float:
    """``atan2(y, x)`` in ``[-pi, pi]``, within 1 ulp of ``math.atan2``; non-finite arguments
    and ``x = 0`` (where the result is exact) go to ``math.atan2``, so that no caller divides
    by zero, whatever its error model."""
    if not (0.0 < abs(x) < math.inf and abs(y) < math.inf):
        return math.atan2(y, x)
    return atan2_finite(y, x)


@njit(cache=True, inline="always", error_model="numpy")
def atan2_lanes(lanes: np.ndarray) -> None:
    """``lanes[2, t] = atan2(lanes[0, t], lanes[1, t])`` over the columns of ``lanes`` (the
    first loop runs in SIMD lanes); non-finite arguments are redone with libm."""
    for t in range(lanes.shape[1]):
        lanes[2, t] = atan2_finite(lanes[0, t], lanes[1, t])
    for t in range(lanes.shape[1]):
        if not (abs(lanes[1, t]) < math.inf and abs(lanes[0, t]) < math.inf):
            lanes[2, t] = math.atan2(lanes[0, t], lanes[1, t])


@intrinsic
def _stack_lanes(typingctx):
    """A pointer to ``3 * LANES`` doubles on the stack of the calling function (its entry
    block: one buffer per call, not per loop iteration)."""
    def codegen(context, builder, signature, args):
        with builder.goto_entry_block():
            buffer = builder.alloca(ir.ArrayType(ir.DoubleType(), 3 * LANES))
        buffer.align = 64
        return builder.bitcast(buffer, ir.DoubleType().as_pointer())
    return types.CPointer(types.float64)(), codegen


@njit(cache=True, inline="always", error_model="numpy")
def lane_buffer() -> np.ndarray:
    """The ``(3, LANES)`` buffer of :func:`atan2_lanes`, on the caller's stack.

    An array the caller allocated (``np.empty``) costs an allocation per call, and one passed
    in as an argument may, for all the compiler knows, share memory with every other array
    argument, so that each store to it forces the others' values to be read again; this one
    is neither (the kernel's rule stage: 1.13x on the N = 1e4 swarm, 1.02x on the batch,
    against 1.03x and 0.88x with ``np.empty``)."""
    # an intrinsic's typing context is numba's, given at compile time, not the caller's
    return carray(_stack_lanes(), (3, LANES))  # type: ignore[call-arg]


@njit(cache=True, inline="always", error_model="numpy")
def _kernel_sin(x: float, y: float) -> float:
    """``sin(x + y)`` for ``|x| <= pi/4``, ``|y|`` below half an ulp of ``x``: ``k_sin.c``."""
    z = x * x
    w = z * z
    r = _S2 + z * (_S3 + z * _S4) + z * w * (_S5 + z * _S6)
    v = z * x
    return x - ((z * (0.5 * y - v * r) - y) - v * _S1)


@njit(cache=True, inline="always", error_model="numpy")
def _kernel_cos(x: float, y: float) -> float:
    """``cos(x + y)`` for ``|x| <= pi/4``, ``|y|`` below half an ulp of ``x``: ``k_cos.c``."""
    z = x * x
    w = z * z
    r = z * (_C1 + z * (_C2 + z * _C3)) + w * w * (_C4 + z * (_C5 + z * _C6))
    hz = 0.5 * z
    w = 1.0 - hz
    return w + (((1.0 - w) - hz) + (z * r - x * y))


@njit(cache=True, inline="always", error_model="numpy")
def sincos(x: float) -> tuple[float, float]:
    """``(sin(x), cos(x))`` for ``|x| <= SINCOS_LIMIT``, within 1 ulp of libm's, branch-free.

    ``x = n pi/2 + y0 + y1``: ``n`` the nearest integer to ``x 2/pi``, ``y0 + y1`` the
    remainder to about 118 bits (``e_rem_pio2.c``'s second iteration, taken always; the third
    where the remainder cancels below ``2^-49 |x|``); the quadrant ``n mod 4`` selects the
    kernel and the sign. Outside the limit (and for infinities) the result is meaningless:
    :func:`sincos_rows` redoes those arguments with libm; NaN gives NaN.
    """
    fn = (x * _INVPIO2 + _ROUND) - _ROUND
    r1 = x - fn * _PIO2_1  # exact
    w = fn * _PIO2_2
    r = r1 - w
    w = fn * _PIO2_2T - ((r1 - r) - w)
    y0 = r - w
    t = r
    w3 = fn * _PIO2_3
    r3 = t - w3
    w3 = fn * _PIO2_3T - ((t - r3) - w3)
    third = abs(y0) < abs(x) * 1.7763568394002505e-15  # 2^-49: the remainder cancelled
    r = r3 if third else r
    w = w3 if third else w
    y0 = r - w
    y1 = (r - y0) - w
    ks = _kernel_sin(y0, y1)
    kc = _kernel_cos(y0, y1)
    q = fn - 4.0 * math.floor(0.25 * fn)  # n mod 4, in 0 .. 3
    odd = q == 1.0 or q == 3.0
    s = kc if odd else ks
    c = ks if odd else kc
    s = -s if q >= 2.0 else s
    c = -c if (q == 1.0 or q == 2.0) else c
    return s, c


@njit(cache=True, inline="always", error_model="numpy")
def sincos_rows(x: np.ndarray, sin_out: np.ndarray, cos_out: np.ndarray) -> None:
    """``sin_out[t], cos_out[t] = sin(x[t]), cos(x[t])`` over three rows of equal length
    (unit stride: the first loop runs in SIMD lanes); arguments beyond
    :data:`SINCOS_LIMIT`, and infinities, are redone with libm."""
    for t in range(x.shape[0]):
        s, c = sincos(x[t])
        sin_out[t] = s
        cos_out[t] = c
    for t in range(x.shape[0]):
        if abs(x[t]) > SINCOS_LIMIT:
            sin_out[t] = math.sin(x[t])
            cos_out[t] = math.cos(x[t])


TWO_PI = 2.0 * math.pi


@njit(cache=True, error_model="numpy")
def rem2pi(x: float) -> float:
    """``numpy.remainder(x, 2 pi)``, bit for bit, without ``fmod`` on ``(-2 pi, 4 pi)``: there
    ``fmod(x, 2 pi)`` is ``x`` or (Sterbenz) the exact ``x - 2 pi``, and the sign fix-up of
    the remainder adds ``2 pi`` to a negative ``x``."""
    if 0.0 <= x < TWO_PI:
        return x
    if -TWO_PI < x < 0.0:
        return x + TWO_PI
    if TWO_PI <= x < 2.0 * TWO_PI:
        return x - TWO_PI
    return np.remainder(x, TWO_PI)


@njit(cache=True, error_model="numpy")
def wrap(a: float) -> float:
    """:func:`swarmstab.stability.angles.wrap`, bit for bit."""
    return math.pi - rem2pi(math.pi - a)


@njit(cache=True, error_model="numpy")
def hypot(x: float, y: float) -> float:
    """``sqrt(x^2 + y^2)`` (no overflow scaling: the kernel's arguments are far from it)."""
    return math.sqrt(x * x + y * y)


__all__ = ["LANES", "SINCOS_LIMIT", "atan", "atan2", "atan2_finite", "atan2_lanes",
           "atan_positive", "hypot", "lane_buffer", "rem2pi", "sincos", "sincos_rows", "wrap"]
