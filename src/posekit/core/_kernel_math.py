"""Elementary functions the compiled kernels use in place of libm's scalar calls.

Plain Python on floats, branch-free (conditional expressions only, no loops), so that
numba inlines them and LLVM vectorises the loop that calls them (libm's ``sin``/``cos``
are scalar calls that no loop vectorises; PyPI's llvmlite has no SVML).
:mod:`posekit.core._kernel_source` copies them into the kernels as it copies the formula
functions, but keeps their literals and constants in float64: a float32 kernel computes
them in float64 and rounds the results once.

sin, cos
--------
:func:`sincos` gives ``(sin x, cos x)`` for ``|x| <= LIMIT`` (``2**20``) within 1 ulp;
the kernels count a pose with an angle beyond ``LIMIT`` (or not finite) as one the NumPy
path computes, with libm. The bound:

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


def sincos(x: float) -> tuple[float, float]:
    """``(sin x, cos x)`` within 1 ulp for ``|x| <= LIMIT`` (the module's bound).

    Examples
    --------
    >>> s, c = sincos(1.0)
    >>> abs(s - math.sin(1.0)) <= 1e-16 and abs(c - math.cos(1.0)) <= 1e-16
    True
    """
    k = (x * _INV_PIO2 + _SHIFT) - _SHIFT
    s1, e1 = _two_sum(x - k * _PIO2_1, -(k * _PIO2_2))
    s2, e2 = _two_sum(s1, -(k * _PIO2_3))
    r, lo = _two_sum(s2, (e1 + e2) - k * _PIO2_4)
    z = r * r
    s = r + (r * z * _poly8(z, _SIN) + lo * (1.0 - 0.5 * z))
    hz = 0.5 * z
    w = 1.0 - hz
    c = w + (((1.0 - w) - hz) + (z * z * _poly8(z, _COS) - r * lo))
    q = k - 4.0 * ((k * 0.25 + _SHIFT) - _SHIFT)  # k mod 4, as -2 (or 2), -1, 0, 1
    odd = q == 1.0 or q == -1.0
    u = c if odd else s
    v = s if odd else c
    u = -u if q < 0.0 or q > 1.5 else u
    v = -v if q > 0.5 or q < -1.5 else v
    tiny = abs(x) < _TINY
    return (x if tiny else u), (1.0 if tiny else v)


def sin(x: float) -> float:
    """``sin x`` by :func:`sincos` (in a kernel the unused cosine is dropped)."""
    return sincos(x)[0]


def cos(x: float) -> float:
    """``cos x`` by :func:`sincos` (a sine and cosine of one angle share its work)."""
    return sincos(x)[1]
