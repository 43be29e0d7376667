"""The kernels' elementary functions (:mod:`posekit.core._kernel_math`), compiled with numba
as in the kernels, against x87 ``long double`` (libm's ``sinl``, ``cosl``: an oracle to
about 0.06 ulp of a double, measured against ``math.sin``) and against libm."""

from __future__ import annotations

import math

import numpy as np
import pytest

from posekit.core import _kernel_math, _kernels

numba = pytest.importorskip("numba")

# -- sin, cos ---------------------------------------------------------------------------

LIMIT = _kernel_math.LIMIT


def _pio2_scaled(bits: int) -> int:
    """``floor(π/2 · 2**bits)`` (Machin's formula in integers, 21 guard bits)."""
    one = 1 << (bits + 21)

    def arctan_inv(n: int) -> int:
        x = s = one // n
        k, sign = 1, -1
        while x:
            x //= n * n
            k += 2
            s += sign * (x // k)
            sign = -sign
        return s

    return (16 * arctan_inv(5) - 4 * arctan_inv(239)) >> 22  # π 2**bits, halved


def closest_to_multiples_of_pio2(count: int, digits: int = 53) -> tuple[np.ndarray, float]:
    """The ``count`` floats (of ``digits`` significant bits: 53 doubles, 24 float32) in
    ``(0, LIMIT]`` closest to a multiple ``k π/2`` (for every k, the nearest float to
    ``k π/2``), and ``log2`` of the smallest distance."""
    bits = 300
    pio2 = _pio2_scaled(bits)
    best = []
    for k in range(1, int(LIMIT / (math.pi / 2)) + 1):
        y = k * pio2
        ulp = 1 << (y.bit_length() - digits)
        d = y % ulp
        x, dist = (y - d, d) if 2 * d < ulp else (y - d + ulp, ulp - d)
        best.append((dist, x))
    best.sort()
    xs = np.array([math.ldexp(x, -bits) for _, x in best[:count]])
    return xs, math.log2(best[0][0]) - bits


@pytest.fixture(scope="module")
def worst() -> tuple[np.ndarray, float]:
    return closest_to_multiples_of_pio2(2000)


def _around(x: np.ndarray, ulps: int) -> np.ndarray:
    """``x`` and its neighbours up to ``ulps`` doubles either side."""
    out, lo, hi = [x], x, x
    for _ in range(ulps):
        lo, hi = np.nextafter(lo, -np.inf), np.nextafter(hi, np.inf)
        out += [lo, hi]
    return np.concatenate(out)


def inputs(rng: np.random.Generator, worst: np.ndarray) -> np.ndarray:
    """Random (uniform in [-4π, 4π], log-uniform magnitudes up to LIMIT) and adversarial."""
    n = 500_000
    mag = np.exp2(rng.uniform(-30.0, math.log2(LIMIT), n)) * rng.choice([-1.0, 1.0], n)
    k = np.arange(-64, 65)
    edges = [
        k * (np.pi / 2),
        k * (np.pi / 4),
        np.array([np.pi / 4 * 4097, 3 * np.pi / 4 * 3001, 1e5 * np.pi]),
        np.round(LIMIT / (np.pi / 2) - np.arange(40)) * (np.pi / 2),
        np.array([LIMIT, 2.0**-27, 2.0**-26, 2.0**-1022, 1e-300]),
    ]
    tiny = np.array([0.0, 5e-324, 1e-310, 2.0**-60])
    return np.concatenate(
        [
            rng.uniform(-4 * np.pi, 4 * np.pi, n),
            mag,
            _around(np.concatenate(edges), 4),
            _around(worst, 1),
            -worst,
            tiny,
            -tiny,
        ]
    )


def _sincos_loop(f32: bool):
    """A compiled loop over :func:`~posekit.core._kernel_math.sincos` as a kernel module
    of that float type holds it (its results rounded to the array's dtype)."""
    sincos = _kernels._module(f32).sincos

    @numba.njit
    def loop(x, s, c):
        for i in range(x.shape[0]):
            s[i], c[i] = sincos(x[i])

    return loop


def _ulps(got: np.ndarray, want: np.ndarray, digits: int) -> np.ndarray:
    """``|got - want|`` in ulps of ``want`` (a ``digits``-bit significand), ``want`` exact."""
    _, e = np.frexp(want.astype(np.float64))
    ulp = np.ldexp(np.longdouble(1.0), np.maximum(e, -1021) - digits)
    return np.asarray(np.abs(got.astype(np.longdouble) - want) / ulp, dtype=np.float64)


def test_the_smallest_reduced_argument_is_as_documented(worst) -> None:
    """The module docstring's premise: over all doubles up to LIMIT, ``|x - k π/2|`` is at
    least ``2**-60.49``, at x = 45.553093477052."""
    xs, log2_min = worst
    assert xs[0] == 45.553093477052
    assert -60.5 < log2_min < -60.48
    assert np.all(np.abs(xs) <= LIMIT * (1 + 2**-52))


def test_the_smallest_reduced_float32_argument_is_as_documented() -> None:
    """_sincos_narrow's premise: over all float32 up to LIMIT, ``|x - k π/2|`` is at least
    ``2**-27.83``, at x = 252.89821 (k = 161)."""
    xs, log2_min = closest_to_multiples_of_pio2(3, digits=24)
    assert float(np.float32(xs[0])) == xs[0]
    assert abs(xs[0] - 252.89821) < 1e-5
    assert -27.84 < log2_min < -27.83


def test_sincos_float64_within_one_ulp(worst) -> None:
    x = inputs(np.random.default_rng(7), worst[0])
    x = x[np.abs(x) <= LIMIT]
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_loop(False)(x, s, c)
    xl = x.astype(np.longdouble)
    es, ec = _ulps(s, np.sin(xl), 53), _ulps(c, np.cos(xl), 53)
    assert es.max() <= 0.8, (es.max(), x[es.argmax()])  # proven < 0.97, measured 0.78
    assert ec.max() <= 0.8, (ec.max(), x[ec.argmax()])  # proven < 0.92
    libm_s = np.array([math.sin(v) for v in x])
    libm_c = np.array([math.cos(v) for v in x])
    assert _ulps(s, libm_s.astype(np.longdouble), 53).max() <= 1.0
    assert _ulps(c, libm_c.astype(np.longdouble), 53).max() <= 1.0


def test_sincos_float32_is_the_rounded_float64(worst) -> None:
    """A float32 kernel computes sine and cosine in float64 (_sincos_narrow, to 2**-36
    relative): rounded once, within half an ulp and 2**-12 of float32; at the float32
    inputs closest to multiples of π/2 too. Plain Python gives the same numbers."""
    near, _ = closest_to_multiples_of_pio2(300, digits=24)
    x = np.concatenate([inputs(np.random.default_rng(8), worst[0]), near, -near])
    x = x.astype(np.float32)
    x = x[np.abs(x) <= LIMIT]
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_loop(True)(x, s, c)
    xl = x.astype(np.longdouble)
    assert _ulps(s, np.sin(xl), 24).max() <= 0.5 + 2**-12
    assert _ulps(c, np.cos(xl), 24).max() <= 0.5 + 2**-12
    py = np.array([_kernel_math._sincos_narrow(float(v)) for v in x[:: len(x) // 500]])
    np.testing.assert_array_equal(py.astype(np.float32)[:, 0], s[:: len(x) // 500])
    np.testing.assert_array_equal(py.astype(np.float32)[:, 1], c[:: len(x) // 500])


def test_the_float32_kernel_takes_the_shorter_path() -> None:
    """``F(1e-50) == 0.0`` is constant in a kernel: the float32 loop holds only
    _sincos_narrow's arithmetic (far fewer float64 additions than sincos's TwoSums)."""
    import re

    counts = []
    for f32 in (False, True):
        loop = _sincos_loop(f32)
        x = np.ones(4, np.float32 if f32 else np.float64)
        loop(x, x.copy(), x.copy())
        asm = loop.inspect_asm(loop.signatures[0])
        counts.append(len(re.findall(r"\tv(add|sub)[sp]d", asm)))
    assert counts[1] < 0.6 * counts[0], counts


def test_sincos_signed_zero_tiny_and_subnormal() -> None:
    x = np.array([0.0, -0.0, 5e-324, -5e-324, 1e-310, -(2.0**-28), 2.0**-27])
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_loop(False)(x, s, c)
    np.testing.assert_array_equal(s, [math.sin(v) for v in x])
    np.testing.assert_array_equal(np.signbit(s), np.signbit(x))
    np.testing.assert_array_equal(c, 1.0)


def test_sincos_plain_python_is_the_compiled_one() -> None:
    """The module is plain Python on floats: the same numbers uncompiled."""
    x = np.random.default_rng(9).uniform(-100.0, 100.0, 200)
    s, c = np.empty_like(x), np.empty_like(x)
    _sincos_loop(False)(x, s, c)
    py = np.array([_kernel_math.sincos(float(v)) for v in x])
    np.testing.assert_array_equal(py[:, 0], s)
    np.testing.assert_array_equal(py[:, 1], c)
    assert _kernel_math.sin(float(x[0])) == s[0]
    assert _kernel_math.cos(float(x[0])) == c[0]
