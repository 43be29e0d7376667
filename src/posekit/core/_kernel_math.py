"""Elementary functions the compiled kernels use in place of libm's scalar calls.

numba compiles ``math.atan2`` and ``math.hypot`` to calls into libm, which LLVM cannot
vectorise (PyPI's llvmlite has no SVML). The functions below are plain Python on floats,
written with conditional expressions only (LLVM turns them into selects): copied into the
kernels (:func:`posekit.core._kernel_source.source`, like the formula functions) a loop
calling them vectorises. The kernels pass them finite numbers only (a pose with a NaN or
infinite entry is counted and handed to the NumPy path); a NaN gives NaN.

Every float literal here becomes ``F(literal)`` in a kernel, so the same code computes in
float32 for a float32 kernel; the constants are chosen to exist in both formats.
"""

from __future__ import annotations

import math
from typing import Any

# -- atan2, hypot ------------------------------------------------------------------------


def _atan_decimal(x: Any) -> Any:
    """atan(x) for a Decimal 0 <= x <= 1, to 50 digits (two halvings, then the Taylor
    series)."""
    from decimal import Decimal, localcontext

    with localcontext() as ctx:
        ctx.prec = 60
        for _ in range(2):  # atan(x) = 2 atan(x / (1 + sqrt(1 + x^2)))
            x = x / (1 + (1 + x * x).sqrt())
        term, total, k, x2 = x, x, 1, x * x
        while abs(term) > Decimal(10) ** -58:
            term = -term * x2
            total += term / (2 * k + 1)
            k += 1
        return 4 * total


def _split(v: Any) -> tuple[float, float]:
    """The Decimal ``v`` as ``hi + lo``: ``hi`` on 24 bits (exact in float32 and float64),
    ``lo`` the rest rounded to float64 (in float32 it keeps 24 more bits: 48 in all)."""
    from decimal import Decimal

    m, e = math.frexp(float(v))
    hi = math.ldexp(float(round(m * 2**24)), e - 24)
    return hi, float(v - Decimal(hi))


def _constants() -> tuple[tuple[float, float], ...]:
    """atan(k / 4) for k = 1 ... 4, π and π/2, each split as hi + lo."""
    from decimal import Decimal

    pi = 4 * _atan_decimal(Decimal(1))
    atans = [_atan_decimal(Decimal(k) / 4) for k in range(1, 5)]
    return tuple(_split(v) for v in (*atans, pi, pi / 2))


(_A1H, _A1L), (_A2H, _A2L), (_A3H, _A3L), (_A4H, _A4L), (_PIH, _PIL), (_PI2H, _PI2L) = _constants()
#: The Taylor coefficients of atan(u) / u - 1 in u^2: -1/3, 1/5, ..., 1/25.
_T = tuple((-1.0) ** k / (2 * k + 1) for k in range(1, 13))


def atan2(y: float, x: float) -> float:
    """``math.atan2(y, x)`` for finite ``x``, ``y``, branch-free: error < 1.5 ulp.

    Method: ``t = lo / hi`` in [0, 1] (``lo, hi`` = the smaller and larger of ``|x|, |y|``),
    ``atan(t) = atan(c) + atan(u)``, ``u = (t - c) / (1 + c t) = (lo - c hi) / (hi + c lo)``
    with ``c = k / 4`` (``k = 0`` for ``t <= 3/16``, else the nearest), so ``|u| <= 3/16``
    (``<= 1/8`` for ``k >= 1``); ``atan(u)`` by its Taylor series to ``u^25``; then the
    octant: ``±(B ± (atan(c) + atan(u)))`` with ``B`` in {0, π/2, π}, the sign of ``y``
    copied (so zeros of both signs give what ``math.atan2`` gives).

    Error (float64, ``ε = 2^-53``): the numerator is exact (``lo - hi/4``, ``lo - hi/2``,
    ``lo - hi`` by Sterbenz, their operands within a factor 2; ``(lo - hi) + hi/4`` for
    ``c = 3/4`` likewise), the denominator and the division round (relative ``2ε``; ``ε``
    for ``k = 0``, where the denominator is ``hi``). The series' remainder is below
    ``|u| (3/16)^24 / 25 < 2^-62 |u|``, its rounding below ``ε |u| / 85``. ``atan(c)``, π/2
    and π are kept to about 77 bits (hi + lo) and added by exact Fast2Sum steps, so the
    result carries one final rounding (0.5 ulp) plus ``2ε |u|``. For ``k = 0`` that is
    ``0.5 ulp(u) <= 1 ulp`` of the result; for ``k >= 1`` ``|u| / atan(t) <= 0.33``
    (at ``t = 3/16`` and ``3/8``), ``<= 0.5 ulp``; the constant offset ``B`` only makes the
    result larger. Hence < 1.5 ulp (+ 2^-60 relative); measured (tests/test_kernel_math.py,
    10^6 random and 2176 adversarial inputs): at most 1 ulp from ``math.atan2`` (2.6% of
    random inputs 1 ulp apart), in float64 and float32. Inputs below 2^-100 or above
    2^100 are first scaled by 2^60 or 2^-60
    (exact; it keeps ``hi / 4`` and ``hi + c lo`` away from underflow and overflow).

    Examples
    --------
    >>> import math
    >>> atan2(1.0, -1.0) == 3 * math.pi / 4
    True
    >>> atan2(-0.0, -0.0) == -math.pi, math.copysign(1.0, atan2(-0.0, 0.0))
    (True, -1.0)
    """
    ax, ay = abs(x), abs(y)
    swap = ay > ax
    hi = ay if swap else ax
    lo = ax if swap else ay
    s = 1.152921504606847e18 if hi < 7.888609052210118e-31 else 1.0  # 2^60, 2^-100
    s = 8.673617379884035e-19 if hi > 1.2676506002282294e30 else s  # 2^-60, 2^100
    hi, lo = hi * s, lo * s
    k1, k2, k3 = lo > 0.1875 * hi, lo > 0.375 * hi, lo > 0.625 * hi
    k4 = lo > 0.875 * hi
    q = 0.25 * hi
    a = hi if k3 else (0.5 * hi if k2 else (q if k1 else 0.0))
    b = 0.0 if k4 else (q if k3 else 0.0)
    c = 1.0 if k4 else (0.75 if k3 else (0.5 if k2 else (0.25 if k1 else 0.0)))
    den = hi + c * lo
    u = ((lo - a) + b) / (1.0 if hi == 0.0 else den)
    ch = _A4H if k4 else (_A3H if k3 else (_A2H if k2 else (_A1H if k1 else 0.0)))
    cl = _A4L if k4 else (_A3L if k3 else (_A2L if k2 else (_A1L if k1 else 0.0)))
    z = u * u
    p = _T[10] + z * _T[11]
    p = _T[5] + z * (_T[6] + z * (_T[7] + z * (_T[8] + z * (_T[9] + z * p))))
    p = z * (_T[0] + z * (_T[1] + z * (_T[2] + z * (_T[3] + z * (_T[4] + z * p)))))
    r = ch + u  # Fast2Sum: ch = 0 or ch >= |u|
    tail = ((ch - r) + u) + (u * p + cl)
    xneg = math.copysign(1.0, x) < 0.0
    bh = _PI2H if swap else (_PIH if xneg else 0.0)
    bl = _PI2L if swap else (_PIL if xneg else 0.0)
    g = -1.0 if swap != xneg else 1.0
    r, tail = g * r, g * tail
    h = bh + r  # Fast2Sum: bh = 0 or bh >= pi / 2 > |r|
    return math.copysign(h + (((bh - h) + r) + (bl + tail)), y)


def hypot(x: float, y: float) -> float:
    """``math.hypot(x, y)`` for finite ``x``, ``y``, branch-free: ``sqrt(x² + y²)``, scaled
    by a power of two where the squares would overflow or underflow.

    Error: the squares and their sum round (relative ``2ε`` at most, ``ε = 2^-53``), the
    square root halves that (``ε``) and rounds once more: < 1.5 ulp; measured at most 1 ulp
    from ``math.hypot`` (tests/test_kernel_math.py; 9% of random inputs 1 ulp apart).
    The scale (2^∓86 beyond 2^±40, 2^∓600 beyond 2^±500: the
    last exist in float64 only and are never chosen in float32) is exact.

    Examples
    --------
    >>> hypot(3.0, -4.0), hypot(3e300, 4e300)
    (5.0, 5e+300)
    """
    ax, ay = abs(x), abs(y)
    hi = ax if ax > ay else ay
    lo = ay if ax > ay else ax
    s = 1.2924697071141057e-26 if hi > 1099511627776.0 else 1.0  # 2^-86, 2^40
    s = 7.737125245533627e25 if hi < 9.094947017729282e-13 else s  # 2^86, 2^-40
    s = 2.409919865102884e-181 if hi > 3.273390607896142e150 else s  # 2^-600, 2^500
    s = 4.149515568880993e180 if hi < 3.054936363499605e-151 else s  # 2^600, 2^-500
    hi, lo = hi * s, lo * s
    return math.sqrt(hi * hi + lo * lo) / s
