"""The kernels' atan2 and hypot (posekit.core._kernel_math), compiled as the kernels compile
them, agree with math.atan2 and math.hypot to 1 ulp (float64) over a million random inputs
of log-uniform magnitude in every quadrant and over adversarial ones (the reduction's
breakpoints +- 1 ulp, |y| = |x|, signed zeros, subnormals, the largest floats, tiny and huge
ratios); float32 kernels to 1 ulp of the float64 result rounded to float32.
"""

from __future__ import annotations

import functools
import math
from decimal import Decimal, getcontext

import numpy as np
import pytest

from posekit.core import _kernel_math as km
from posekit.core import _kernel_source

numba = pytest.importorskip("numba")

LOOPS = """

@njit(error_model="numpy")
def atan2_v(y, x, out):
    for i in range(len(y)):
        out[i] = atan2(y[i], x[i])
    return 0


@njit(error_model="numpy")
def hypot_v(y, x, out):
    for i in range(len(y)):
        out[i] = hypot(x[i], y[i])
    return 0
"""


@functools.cache
def compiled(float_type: str):
    """atan2 and hypot rewritten and compiled as the kernels do (``F`` = ``float_type``)."""
    done: dict[str, str] = {}
    consts: dict[str, object] = {}
    for f in (km.atan2, km.hypot):
        _kernel_source._copy(f, f.__name__, done, consts)
    head = ["import math", "import numpy as np", "from numba import njit", f"F = {float_type}"]
    head += [f"{k} = {_kernel_source._const(v)}" for k, v in sorted(consts.items())]
    return _kernel_source.load("\n\n\n".join(["\n".join(head), *done.values()]) + LOOPS)


def run(name: str, y: np.ndarray, x: np.ndarray) -> np.ndarray:
    mod = compiled("float" if y.dtype == np.float64 else "np.float32")
    out = np.empty_like(y)
    getattr(mod, f"{name}_v")(y, x, out)
    return out


def reference(name: str, y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """math.atan2 / math.hypot on the float64 values, rounded to the dtype of ``y``."""
    f = math.atan2 if name == "atan2" else (lambda b, a: math.hypot(a, b))
    pairs = zip(y.astype(np.float64).tolist(), x.astype(np.float64).tolist(), strict=True)
    want = [f(b, a) for b, a in pairs]
    with np.errstate(over="ignore"):  # float32 hypot(max, max) is infinite
        return np.array(want).astype(y.dtype)


def ulps(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    """The distance in units in the last place between two float arrays of one dtype (signed
    zeros apart by one, as neighbours on the ordered line of floats)."""
    it = np.int64 if got.dtype == np.float64 else np.int32

    def ordered(a: np.ndarray) -> np.ndarray:
        i = a.view(it).astype(np.int64)
        return np.where(i < 0, np.iinfo(it).min - i - 1, i)

    return np.abs(ordered(got) - ordered(want))


def log_uniform(rng: np.random.Generator, n: int, lo: float, hi: float) -> np.ndarray:
    return 10.0 ** rng.uniform(lo, hi, n) * rng.choice([-1.0, 1.0], n)


def random_inputs(dtype, n: int = 1_000_000) -> tuple[np.ndarray, np.ndarray]:
    """Magnitudes log-uniform over the dtype's range, and ratios near 1 (the reduction's
    working range), random signs: every quadrant and octant."""
    rng = np.random.default_rng(7)
    e = 300 if dtype == np.float64 else 37
    m = n // 2
    y, x = log_uniform(rng, m, -e, e), log_uniform(rng, m, -e, e)
    x2 = log_uniform(rng, n - m, -e // 2, e // 2)
    y2 = x2 * rng.uniform(-1.0, 1.0, n - m) * rng.choice([1.0, 0.3, 3.0], n - m)
    return np.concatenate([y, y2]).astype(dtype), np.concatenate([x, x2]).astype(dtype)


def adversarial_inputs(dtype) -> tuple[np.ndarray, np.ndarray]:
    """Breakpoints of the reduction (3/16, 3/8, 5/8, 7/8 and k/4) +- 2 ulp, |y| = |x|, zeros of
    both signs, subnormals, the extremes of the range, tiny and huge ratios; all signs."""
    info = np.finfo(dtype)
    ts = [3 / 16, 3 / 8, 5 / 8, 7 / 8, 0.25, 0.5, 0.75, 1.0]
    t = np.array(ts, dtype)
    up, down = np.nextafter(t, dtype(2)), np.nextafter(t, dtype(0))
    two = dtype(2)
    ratios = np.concatenate([t, up, down, np.nextafter(up, two), np.nextafter(down, -two)])
    scales = np.array([1.0, 3.0, info.tiny, info.smallest_subnormal * 7, info.max / 2], dtype)
    y = (ratios[:, None] * scales[None, :]).ravel()
    x = np.broadcast_to(scales, (len(ratios), len(scales))).ravel()
    specials = [0.0, info.smallest_subnormal, info.tiny, 1e-30, 1.0, 1e30, info.max]
    if dtype == np.float64:
        specials += [1e-310, 1e-300, 1e300, 1e-200, 1e200]
    s = np.array(specials, dtype)
    sy, sx = (a.ravel() for a in np.meshgrid(s, s))
    y, x = np.concatenate([y, x, sy]), np.concatenate([x, y, sx])
    signs = [(a, b) for a in (1, -1) for b in (1, -1)]
    ys = np.concatenate([dtype(a) * y for a, b in signs])
    xs = np.concatenate([dtype(b) * x for a, b in signs])
    return ys, xs


@pytest.mark.parametrize("name", ["atan2", "hypot"])
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("inputs", [random_inputs, adversarial_inputs])
def test_within_one_ulp(name, dtype, inputs) -> None:
    y, x = inputs(dtype)
    got, want = run(name, y, x), reference(name, y, x)
    d = ulps(got, want)
    assert d.max() <= 1, (d.max(), y[d.argmax()], x[d.argmax()], got[d.argmax()])


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_atan2_signed_zeros_and_axes_exact(dtype) -> None:
    z, o = dtype(0.0), dtype(1.0)
    y = np.array([z, -z, z, -z, o, -o, z, -z, o, -o, o], dtype)
    x = np.array([z, z, -z, -z, z, -z, o, -o, -o, o, o], dtype)
    got, want = run("atan2", y, x), reference("atan2", y, x)
    assert np.array_equal(got, want)
    assert np.array_equal(np.signbit(got), np.signbit(want))


@pytest.mark.parametrize("name", ["atan2", "hypot"])
def test_nan_gives_nan(name) -> None:
    y = np.array([np.nan, 1.0, np.nan, 0.0])
    x = np.array([1.0, np.nan, np.nan, np.nan])
    assert np.isnan(run(name, y, x)).all()


def test_constants_recomputed() -> None:
    """atan(k/4), pi/2 and pi as hi + lo: hi on 24 bits, hi + lo within 2^-75 relative of
    the value (recomputed here with Decimal's own series, Machin's formula for pi)."""
    getcontext().prec = 50

    def atan(x: Decimal) -> Decimal:
        total, term, k = Decimal(0), x, 0
        while abs(term) > Decimal(10) ** -48:
            total += term / (2 * k + 1)
            term, k = -term * x * x, k + 1
        return total

    pi = 16 * atan(Decimal(1) / 5) - 4 * atan(Decimal(1) / 239)
    values = [atan(Decimal(k) / 4) if k < 4 else pi / 4 for k in range(1, 5)] + [pi / 2, pi]
    names = ["_A1", "_A2", "_A3", "_A4", "_PI2", "_PI"]
    for v, name in zip(values, names, strict=True):
        hi, lo = getattr(km, name + "H"), getattr(km, name + "L")
        assert float(np.float32(hi)) == hi
        assert abs(Decimal(hi) + Decimal(lo) - v) <= v * Decimal(2) ** -75
    assert tuple((-1) ** k / (2 * k + 1) for k in range(1, 13)) == km._T


def test_scale_literals_are_powers_of_two() -> None:
    """The literals of the scalings are the powers of two their comments name."""
    import inspect
    import re

    found = 0
    for f in (km.atan2, km.hypot):
        for line in inspect.getsource(f).splitlines():
            m = re.search(r"s = ([0-9.e+-]+) if hi [<>] ([0-9.e+-]+) else [^#]*# (.*)", line)
            if m:
                pa, pb = (int(p.strip().removeprefix("2^")) for p in m.group(3).split(","))
                assert float(m.group(1)) == 2.0**pa
                assert float(m.group(2)) == 2.0**pb
                found += 1
    assert found == 6
