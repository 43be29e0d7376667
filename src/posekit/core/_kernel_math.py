"""Elementary functions the compiled kernels use in place of libm's scalar calls.

numba compiles ``math.atan2``, ``math.hypot``, ``math.sin`` and ``math.cos`` to calls
into libm, which LLVM cannot vectorise (PyPI's llvmlite has no SVML). The functions below
are plain Python on floats, branch-free (conditional expressions only, no loops, so LLVM
turns them into selects): :mod:`posekit.core._kernel_source` copies them into the kernels
as it copies the formula functions, and a loop calling them vectorises. :func:`atan2` and
:func:`hypot` compute in the kernel's float type (their constants exist in float32 too);
the sine and cosine (:data:`FLOAT64`) keep their literals and constants in float64: a
float32 kernel computes them in float64 and rounds the results once. Where float32 needs
less (atan2's series, the sine's reduction and series), a function tests
:func:`_float32`, a constant in a kernel. The kernels pass
them finite numbers only (a pose with a NaN or infinite entry, or an angle beyond
:data:`LIMIT`, is counted and handed to the NumPy path, which uses libm); a NaN gives NaN.

atan2, hypot
------------
:func:`atan2` and :func:`hypot` are within 1.5 ulp (proven in their docstrings; measured:
1 ulp) for every finite input, in float64 and in float32.

sin, cos
--------
:func:`sincos` gives ``(sin x, cos x)`` for ``|x| <= LIMIT`` (``2**20``) within 1 ulp;
the kernels count a pose with an angle beyond ``LIMIT`` (or not finite) as one the NumPy
path computes, with libm. A float32 kernel takes :func:`_sincos_narrow`: a two-part
reduction and shorter series in float64, within ``0.5 + 2**-12`` ulp of float32 once
rounded (its docstring has the bound). The bound of :func:`sincos`:

- *Reduction.* ``k = rint(x 2/π)`` (the ``1.5·2**52`` shift rounds ties to even), so
  ``|k| < 2**20`` and ``|r| <= π/4 + 2**-31`` for ``r = x - k π/2``. ``π/2 = P1 + P2 + P3
  + P4 + δ`` with P1, P2, P3 of 32 significant bits (``k·Pi`` exact) and ``|δ| < 2**-159``.
  ``x - k P1`` is exact (Sterbenz: ``x`` and ``k P1`` lie within a factor 2 of each other
  for ``k != 0``); the two subtractions of ``k P2``, ``k P3`` are error-free sums (TwoSum)
  whose errors join ``-k P4``: ``r = rh + rl`` (``|rl| <= ulp(rh)/2``) with an absolute
  error below ``2**-53 (|e1| + |e2| + 2 |k P4|) + |k δ| < 2**-104 |r| + 2**-136``. Over all
  doubles with ``|x| <= LIMIT`` the smallest ``|r|`` is ``2**-60.49`` (x = 45.553093477052,
  ``k = 29``; tests/test_kernel_math.py enumerates every k): the reduction's relative
  error is below ``2**-75``.
- *Polynomials.* Taylor series on ``|r| <= 0.7854``: ``sin r = r + r³ S(r²)`` to ``r¹⁷``
  (truncation ``< 2**-62.8 sin r``), ``cos r = 1 - r²/2 + r⁴ C(r²)`` to ``r¹⁸``
  (``< 2**-67.5 cos r``); coefficients ``±1/n!`` correctly rounded. ``rl`` enters to first
  order: ``sin(rh + rl) = sin rh + rl (1 - rh²/2)``, ``cos(rh + rl) = cos rh - rl rh``
  (neglected terms ``< 0.02 ulp``).
- *Rounding.* sin: the correction ``r³ S + ...`` is at most ``0.103 |r|`` and carries at
  most ``5.6 ε`` relative error (``ε = 2**-53``: ``r²``, ``r·r²``, Horner, product), at
  most ``0.47 r³/2**e`` ulp of a result in ``[2**e, 2**(e+1))``, i.e. ``< 0.46 ulp``
  (largest at ``r = π/4``); with the final addition's 0.5 ulp: ``< 0.97 ulp``. cos: ``1 -
  r²/2`` is summed exactly (the rounding of ``w = 1 - r²/2`` is recovered, Sterbenz), the
  rounding of ``r²`` costs ``<= 0.31 ulp``, the rest ``< 0.1 ulp``, the final addition 0.5:
  ``< 0.92 ulp``. The quadrant (``k mod 4``) only swaps and negates.
- *Measured* (tests/test_kernel_math.py, against x87 ``long double``): at most 0.77 ulp
  over random, log-uniform and adversarial inputs.

``|x| < 2**-27`` gives ``(x, 1.0)``, both correctly rounded (so ``sin(-0.0) = -0.0``).
"""

from __future__ import annotations

import math
from typing import Any

#: The functions a float32 kernel computes in float64 (the reduction by π/2 needs it).
FLOAT64 = frozenset(
    {
        *("sincos", "sin", "cos", "_two_sum", "_poly8", "_poly5"),
        *("_sincos_narrow", "_quadrant", "_float32"),
    }
)
#: The kernel's float type. A kernel module defines its own (``float`` or ``np.float32``);
#: plain Python computes in float64.
F = float


def _float32() -> bool:
    """Whether the kernel computes in float32 (1e-50 rounds to 0 there only): a constant
    test, with which a function takes the shorter path float32 needs (numba compiles both
    branches, LLVM keeps one)."""
    return F(1e-50) == 0.0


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
    (``<= 1/8`` for ``k >= 1``); ``atan(u)`` by its Taylor series to ``u^25`` (``u^11`` in
    float32); then the octant: ``±(B ± (atan(c) + atan(u)))`` with ``B`` in {0, π/2, π},
    the sign of ``y`` copied (so zeros of both signs give what ``math.atan2`` gives).

    Error (float64, ``ε = 2^-53``): the numerator is exact (``lo - hi/4``, ``lo - hi/2``,
    ``lo - hi`` by Sterbenz, their operands within a factor 2; ``(lo - hi) + hi/4`` for
    ``c = 3/4`` likewise), the denominator and the division round (relative ``2ε``; ``ε``
    for ``k = 0``, where the denominator is ``hi``). The series' remainder is below
    ``|u| (3/16)^24 / 25 < 2^-62 |u|``; its rounding (Estrin's scheme: at most ``6ε``
    relative on ``p``, ``|u p| < 0.0118 |u|``) below ``ε |u| / 12``. ``atan(c)``, π/2
    and π are kept to about 77 bits (hi + lo) and added by exact Fast2Sum steps, so the
    result carries one final rounding (0.5 ulp) plus ``2ε |u|``. For ``k = 0`` that is
    ``0.5 ulp(u) <= 1 ulp`` of the result; for ``k >= 1`` ``|u| / atan(t) <= 0.33``
    (at ``t = 3/16`` and ``3/8``), ``<= 0.5 ulp``; the constant offset ``B`` only makes the
    result larger. Hence < 1.5 ulp (+ 2^-60 relative). In float32 (``ε = 2^-24``) the
    series stops at ``u^11`` (remainder below ``|u| (3/16)^10 / 13 < 2^-27.9 |u|``), the
    same argument holds. Measured (tests/test_kernel_math.py, 10^6 random and 2176
    adversarial inputs): at most 1 ulp from ``math.atan2`` (2.6% of random inputs 1 ulp
    apart), in float64 and float32. Inputs below 2^-100 or above 2^100 are first scaled
    by 2^60 or 2^-60 (exact; it keeps ``hi / 4`` and ``hi + c lo`` away from underflow
    and overflow).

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
    z2 = z * z
    if _float32():  # the series to u^11
        p = z * ((_T[0] + z * _T[1]) + z2 * ((_T[2] + z * _T[3]) + z2 * _T[4]))
    else:  # Estrin's scheme: a shorter chain of dependent operations than Horner's
        b0 = (_T[0] + z * _T[1]) + z2 * (_T[2] + z * _T[3])
        b1 = (_T[4] + z * _T[5]) + z2 * (_T[6] + z * _T[7])
        b2 = (_T[8] + z * _T[9]) + z2 * (_T[10] + z * _T[11])
        z4 = z2 * z2
        p = z * ((b0 + z4 * b1) + (z4 * z4) * b2)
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


# -- sin, cos ---------------------------------------------------------------------------

#: The largest ``|x|`` :func:`sincos` takes (within 1 ulp up to here).
LIMIT = 2.0**20

#: ``2/π`` rounded; ``1.5·2**52``: ``(y + _SHIFT) - _SHIFT`` is ``y`` rounded to an
#: integer, ties to even, for ``|y| < 2**51``.
_INV_PIO2 = 0.6366197723675814
_SHIFT = 6755399441055744.0
#: ``π/2`` in four parts: three of 32 significant bits (times ``|k| < 2**21`` exact), the
#: fourth rounded (``0x1.921fb544p+0``, ``0x1.0b4611a6p-34``, ``0x1.3198a2ep-69``,
#: ``0x1.b839a252049c1p-104``).
_PIO2_1 = 1.5707963267341256
_PIO2_2 = 6.077100506303966e-11
_PIO2_3 = 2.0222662487111665e-21
_PIO2_4 = 8.4784276603689e-32
#: Below this ``|x|``, ``sin x = x`` and ``cos x = 1`` correctly rounded.
_TINY = 2.0**-27
#: ``-1/3!, 1/5!, ..., 1/17!`` and ``1/4!, -1/6!, ..., -1/18!``.
_SIN = tuple((-1) ** j / math.factorial(2 * j + 1) for j in range(1, 9))
_COS = tuple((-1) ** j / math.factorial(2 * j) for j in range(2, 10))


def _two_sum(a: float, b: float) -> tuple[float, float]:
    """``(s, e)``: ``s = fl(a + b)`` and ``e = a + b - s`` exactly (Knuth's TwoSum)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _poly8(z: float, c: tuple[float, ...]) -> float:
    """``c[0] + c[1] z + ... + c[7] z⁷`` by Horner's rule, written out."""
    p = c[6] + z * c[7]
    p = c[5] + z * p
    p = c[4] + z * p
    p = c[3] + z * p
    p = c[2] + z * p
    p = c[1] + z * p
    return c[0] + z * p


def _poly5(z: float, c: tuple[float, ...]) -> float:
    """``c[0] + c[1] z + ... + c[4] z⁴`` by Horner's rule, written out."""
    return c[0] + z * (c[1] + z * (c[2] + z * (c[3] + z * c[4])))


def _quadrant(x: float, k: float, s: float, c: float) -> tuple[float, float]:
    """``(sin x, cos x)`` from those of ``r = x - k π/2``: swapped and negated by ``k mod 4``;
    ``(x, 1.0)`` for ``|x| < 2**-27`` (both correctly rounded, ``sin(-0.0) = -0.0``)."""
    q = k - 4.0 * ((k * 0.25 + _SHIFT) - _SHIFT)  # k mod 4, as -2 (or 2), -1, 0, 1
    odd = q == 1.0 or q == -1.0
    u = c if odd else s
    v = s if odd else c
    u = -u if q < 0.0 or q > 1.5 else u
    v = -v if q > 0.5 or q < -1.5 else v
    tiny = abs(x) < _TINY
    return (x if tiny else u), (1.0 if tiny else v)


def _sincos_narrow(x: float) -> tuple[float, float]:
    """``(sin x, cos x)`` of a float32 ``x`` with ``|x| <= LIMIT``, in float64, to a relative
    error below ``2**-36`` (rounded to float32: within ``0.5 + 2**-12`` ulp).

    ``x - k P1`` is exact as in :func:`sincos`; ``π/2 - P1`` rounded to a double
    (``_PIO2_2 + _PIO2_3``, relative error ``2**-53``) times ``|k| < 2**20`` and the
    subtraction leave ``r`` an absolute error below ``2**-66 + 2**-53 |r|``: relative
    ``< 2**-38`` as ``|r| >= 2**-27.83`` for every float32 ``x`` up to LIMIT (at
    x = 252.89821, ``k = 161``; tests/test_kernel_sincos.py enumerates every k). Taylor
    series to ``r¹¹`` and ``r¹²`` on ``|r| <= π/4 + 2**-31``: truncation below
    ``2**-36.7 |sin r|`` and ``2**-40 cos r``; their rounding a few ``2**-53``.
    """
    k = (x * _INV_PIO2 + _SHIFT) - _SHIFT
    r = (x - k * _PIO2_1) - k * (_PIO2_2 + _PIO2_3)
    z = r * r
    s = r + r * z * _poly5(z, _SIN)
    c = 1.0 - 0.5 * z + z * z * _poly5(z, _COS)
    return _quadrant(x, k, s, c)


def sincos(x: float) -> tuple[float, float]:
    """``(sin x, cos x)`` within 1 ulp for ``|x| <= LIMIT`` (the module's bound); in a
    float32 kernel :func:`_sincos_narrow`'s shorter reduction and series, rounded once.

    Examples
    --------
    >>> s, c = sincos(1.0)
    >>> abs(s - math.sin(1.0)) <= 1e-16 and abs(c - math.cos(1.0)) <= 1e-16
    True
    """
    if _float32():
        sn, cn = _sincos_narrow(x)
        return sn, cn
    k = (x * _INV_PIO2 + _SHIFT) - _SHIFT
    s1, e1 = _two_sum(x - k * _PIO2_1, -(k * _PIO2_2))
    s2, e2 = _two_sum(s1, -(k * _PIO2_3))
    r, lo = _two_sum(s2, (e1 + e2) - k * _PIO2_4)
    z = r * r
    s = r + (r * z * _poly8(z, _SIN) + lo * (1.0 - 0.5 * z))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (((1.0 - w) - hz) + (z * z * _poly8(z, _COS) - r * lo))
    u, v = _quadrant(x, k, s, c)
    return u, v


def sin(x: float) -> float:
    """``sin x`` by :func:`sincos` (in a kernel the unused cosine is dropped)."""
    return sincos(x)[0]


def cos(x: float) -> float:
    """``cos x`` by :func:`sincos` (a sine and cosine of one angle share its work)."""
    return sincos(x)[1]
