"""Elementary functions of the compiled kernel, inlined: arc tangents and the planar norm.

The rules call the two-argument arc tangent ten times per UAV and rule evaluation (the
azimuths and elevations of (12)-(25)); through libm each call is an out-of-line call into a
correctly rounded routine, about a third of the kernel's time. :func:`atan2` here is the
classic fdlibm (Sun, 1993) algorithm: reduction of ``|y/x|`` to one of five intervals,
``atan`` of the reduced argument by an odd polynomial of degree 23, the interval's constant
added in two parts. Its error is below 1 ulp; it differs from libm's ``atan2`` by at most
1 ulp (``tests/stability/test_kernel_math.py``), as NumPy's own SIMD ``arctan2`` already does
in some cases, so the backends agree to rounding, not bit for bit.

:func:`hypot` is ``sqrt(x^2 + y^2)``: the planar distances here are metres and rule sums, far
from overflow and underflow, where libm's scaling buys nothing.
"""

from __future__ import annotations

import math

from numba import njit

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


@njit(cache=True, inline="always", error_model="numpy")
def atan_positive(x: float) -> float:
    """``atan(x)`` for ``x >= 0`` (``inf`` included): fdlibm's ``atan``."""
    if x < 0.4375:
        hi = lo = -1.0
    elif x < 0.6875:
        hi, lo = _HI0, _LO0
        x = (2.0 * x - 1.0) / (2.0 + x)
    elif x < 1.1875:
        hi, lo = _HI1, _LO1
        x = (x - 1.0) / (x + 1.0)
    elif x < 2.4375:
        hi, lo = _HI2, _LO2
        x = (x - 1.5) / (1.0 + 1.5 * x)
    else:
        hi, lo = _HI3, _LO3
        x = -1.0 / x
    z = x * x
    w = z * z
    s1 = z * (_A0 + w * (_A2 + w * (_A4 + w * (_A6 + w * (_A8 + w * _A10)))))
    s2 = w * (_A1 + w * (_A3 + w * (_A5 + w * (_A7 + w * _A9))))
    if hi < 0.0:
        return x - x * (s1 + s2)
    return hi - ((x * (s1 + s2) - lo) - x)


@njit(cache=True, inline="always", error_model="numpy")
def atan(x: float) -> float:
    """``atan(x)``, within 1 ulp of ``math.atan``."""
    if x != x:
        return x
    return math.copysign(atan_positive(abs(x)), x)


@njit(cache=True, inline="always", error_model="numpy")
def atan2(y: float, x: float) -> float:
    """``atan2(y, x)`` in ``[-pi, pi]``, within 1 ulp of ``math.atan2``; signed zeros, both
    zero and non-finite arguments go to ``math.atan2``."""
    ax, ay = abs(x), abs(y)
    if (ay == 0.0 and ax == 0.0) or not (ax < math.inf and ay < math.inf):
        return math.atan2(y, x)
    z = atan_positive(ay / ax) if ax > 0.0 else 0.5 * _PI
    if x < 0.0:
        z = _PI - (z - _PI_LO)
    return math.copysign(z, y)


@njit(cache=True, inline="always", error_model="numpy")
def hypot(x: float, y: float) -> float:
    """``sqrt(x^2 + y^2)`` (no overflow scaling: the kernel's arguments are far from it)."""
    return math.sqrt(x * x + y * y)


__all__ = ["atan", "atan2", "atan_positive", "hypot"]
