"""Numerical edges of the functional core: huge and tiny magnitudes, integers too large
for a float, scaled weights, exact angle wrapping, and float32 kept as float32.

References are closed forms in Python floats (``math``'s sin and cos reduce any finite
argument exactly) and exact rational arithmetic (:class:`fractions.Fraction`); scipy is not
needed here.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import posekit as pk
from posekit.core import angvec, average, interp, lie, quaternions
from strategies import hand_skew, max_err, orthonormality, rodrigues, unit_vectors

PI = math.pi
#: Vectors whose norm is exact in floats: |(3, 4, 0)| = 5, |(2, 3, 6)| = 7, |(1, 4, 8)| = 9.
EXACT_NORM = ((3.0, 4.0, 0.0, 5.0), (2.0, 3.0, 6.0, 7.0), (1.0, 4.0, 8.0, 9.0))
#: Binary exponents of the scale of a rotation vector, from subnormal to near overflow:
#: both sides of the rescaling switch (|ω|² outside [1e-280, 1e280]) and far beyond.
EXPONENTS = st.integers(min_value=-1070, max_value=1019)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(27182)


def permuted(v: tuple[float, ...], perm: int, signs: int) -> np.ndarray:
    a = np.array(v[:3])[list([(0, 1, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)][perm])]
    return a * np.array([1.0 if signs >> k & 1 else -1.0 for k in range(3)])


# -- huge and tiny rotation vectors ------------------------------------------------------


@given(st.sampled_from(EXACT_NORM), st.integers(0, 3), st.integers(0, 7), EXPONENTS, st.booleans())
def test_trexp_of_any_finite_rotation_vector_is_the_rotation_about_its_axis(
    v: tuple[float, ...], perm: int, signs: int, e: int, batch: bool
) -> None:
    # ω = 2^e v has the exact norm θ = 2^e |v|: trexp(ω) = angvec2r(θ, v) to rounding
    w = np.ldexp(permuted(v, perm, signs), e)
    theta = math.ldexp(v[3], e)
    R = pk.trexp(w[None] if batch else w)
    R = R[0] if batch else R
    assert np.isfinite(R).all()
    assert max_err(R, rodrigues(theta, w / theta)) <= 1e-15
    assert max_err(R, pk.angvec2r(theta, w)) <= 1e-15
    assert orthonormality(R) <= 2e-15  # about 5 eps at worst (seen at 2^983 (2, 3, 6))


@given(unit_vectors(), st.floats(1e140, 1e307), st.floats(-5.0, 5.0))
def test_trexp_of_a_huge_twist_is_finite_with_the_closed_form_translation(
    n: np.ndarray, scale: float, v: float
) -> None:
    # ω = θ e_k exactly: V = I + (1 - cos θ)/θ [e]x + (1 - sin θ / θ) [e]x²
    k = int(np.argmax(np.abs(n)))
    w = np.zeros(3)
    w[k] = scale
    xi = np.concatenate((v * n, w))
    T = pk.trexp(xi)
    K = hand_skew(np.eye(3)[k])
    V = np.eye(3) + (1 - math.cos(scale)) / scale * K + (1 - math.sin(scale) / scale) * (K @ K)
    assert np.isfinite(T).all()
    assert max_err(T[:3, :3], rodrigues(scale, np.eye(3)[k])) <= 1e-15
    assert max_err(T[:3, 3], V @ (v * n)) <= 1e-14
    np.testing.assert_array_equal(pk.trexp(xi[None])[0], T)


@pytest.mark.parametrize("theta", [1e3, 1e20, 1e139, 1e141, 1e200, 1e300, 1.7e308])
@pytest.mark.parametrize("k", [0, 1, 2])
def test_jacobians_of_huge_rotation_vectors_match_the_closed_forms(theta: float, k: int) -> None:
    w = np.zeros(3)
    w[k] = theta
    K = hand_skew(np.eye(3)[k])
    s, c, h = math.sin(theta), math.cos(theta), 0.5 * theta
    Jl = np.eye(3) + (1 - c) / theta * K + (1 - s / theta) * (K @ K)
    d = 1 - h * math.cos(h) / math.sin(h)
    assert max_err(pk.trjacl(w), Jl) <= 1e-15
    assert max_err(pk.trjacr(w), Jl.T) <= 1e-15
    if not math.isfinite(d):  # (θ/2) cot(θ/2) overflows: so does the inverse
        with pytest.raises(ValueError, match=r"^x: the inverse Jacobian is not finite"):
            pk.trjacl(w, inv=True)
        return
    Jl_inv = np.eye(3) - h * K + d * (K @ K)
    scale = np.maximum(1.0, np.abs(Jl_inv))
    assert np.max(np.abs(pk.trjacl(w, inv=True) - Jl_inv) / scale) <= 1e-15
    assert np.max(np.abs(pk.trjacr(w, inv=True) - Jl_inv.T) / scale) <= 1e-15


@given(unit_vectors(), EXPONENTS, st.tuples(*[st.floats(-5.0, 5.0)] * 3))
def test_jacobians_at_every_scale_are_finite_and_satisfy_jl_equals_ad_jr(
    n: np.ndarray, e: int, v: tuple[float, float, float]
) -> None:
    for x in (np.ldexp(n, e), np.concatenate((v, np.ldexp(n, e)))):
        Jl, Jr = pk.trjacl(x), pk.trjacr(x)
        assert np.isfinite(Jl).all()
        assert np.isfinite(Jr).all()
        assert max_err(Jl, pk.tr2adjoint(pk.trexp(x)) @ Jr) <= 1e-14
        refused = ""
        try:
            Ji = pk.trjacl(x, inv=True)
        except ValueError as exc:  # the SE(3) inverse grows as |ω|³ and may overflow
            refused = str(exc)
        if refused:
            assert refused.startswith("x: the inverse Jacobian is not finite")
            assert x.shape == (6,)
            assert e > 300
        else:
            assert np.isfinite(Ji).all()


@given(unit_vectors(), st.integers(min_value=-145, max_value=124), st.booleans())
def test_float32_rotation_vectors_at_every_scale(n: np.ndarray, e: int, twist: bool) -> None:
    w = np.ldexp(n, e).astype(np.float32)
    x = np.concatenate((np.array([1.0, -2.0, 0.5], np.float32), w)) if twist else w
    T, Jl, Jr = pk.trexp(x), pk.trjacl(x), pk.trjacr(x)
    for a in (T, Jl, Jr):
        assert a.dtype == np.float32
        assert np.isfinite(a).all()
    assert orthonormality(T[:3, :3].astype(float)) <= 1e-6
    assert max_err(Jl, pk.tr2adjoint(pk.trexp(x)) @ Jr) <= 2e-6


@pytest.mark.parametrize(
    "f", [pk.trexp, pk.trjacl, pk.trjacr, lambda x: pk.trjacl(x, inv=True)], ids=str
)
@pytest.mark.parametrize(
    "x", [[1.7e308, 1.7e308, 0.0], [0, 0, 0, -1.2e308, 1.2e308, 1.2e308], [[1.5e308, 0, 1.5e308]]]
)
def test_rotation_vectors_whose_norm_overflows_are_refused_naming_x(
    f: Callable[[object], object], x: object
) -> None:
    with pytest.raises(
        ValueError, match=r"^x: expected a rotation vector whose norm is a finite float"
    ):
        f(x)


# -- integers too large for a float ------------------------------------------------------

BIG = 10**400
FAST_PATHS: list[tuple[str, Callable[[], object]]] = [
    ("q", lambda: pk.q2r([BIG, 0, 0, 0])),
    ("q", lambda: pk.q2tr([0, BIG, 0, 0])),
    ("q1", lambda: pk.qqmul([BIG, 0, 0, 0], [1, 0, 0, 0])),
    ("q2", lambda: pk.qqmul([1, 0, 0, 0], (0, 0, 0, -BIG))),
    ("q", lambda: pk.qvmul([BIG, 0, 0, 0], [1, 2, 3])),
    ("v", lambda: pk.qvmul([1, 0, 0, 0], [1, BIG, 3])),
    ("q", lambda: pk.qnorm([BIG, 0, 0, 0])),
    ("q", lambda: pk.qinv([BIG, 0, 0, 0])),
    ("q", lambda: pk.qunit([BIG, 0, 0, 0])),
    ("q", lambda: pk.qconj([BIG, 0, 0, 0])),
    ("points", lambda: pk.homtrans(np.eye(4), [BIG, 0, 0])),
    ("x", lambda: pk.trexp([BIG, 0, 0])),
    ("x", lambda: pk.trexp([0, 0, 0, 0, 0, BIG])),
    ("theta", lambda: pk.angvec2r(BIG, [1, 0, 0])),
    ("v", lambda: pk.angvec2r(1, [0, 0, BIG])),
    ("v", lambda: pk.angvec2tr(1.0, (BIG, 0, 0))),
    ("s", lambda: pk.trinterp(pk.rotx(0.1), pk.rotx(0.2), BIG)),
    ("s", lambda: pk.trinterp(pk.trotx(0.1), -BIG)),
]


@pytest.mark.parametrize(("name", "call"), FAST_PATHS)
def test_integers_too_large_for_a_float_are_named_on_every_fast_path(
    name: str, call: Callable[[], object]
) -> None:
    with pytest.raises(
        ValueError, match=f"^{name}: expected finite numbers, got an integer too large"
    ):
        call()


# -- weights -----------------------------------------------------------------------------


def poses(rng: np.random.Generator, n: int) -> np.ndarray:
    T = pk.transl(rng.uniform(-5.0, 5.0, (n, 3))) @ pk.trexp(
        np.concatenate((np.zeros((n, 3)), rng.normal(scale=0.4, size=(n, 3))), axis=-1)
    )
    return T


def test_the_weights_of_the_issue_give_the_same_pose() -> None:
    T = pk.transl([[0, 0, 0], [1, 0, 0], [0, 2, 0]]) @ pk.trotx([0.1, 0.2, 0.3])
    ref = pk.trmean(T, weights=(1, 1, 1.7))
    huge = pk.trmean(T, weights=(1e308, 1e308, 1.7e308))
    assert np.isfinite(huge).all()
    assert max_err(huge, ref) <= 1e-15
    tiny = np.array([1.0, 1.0, 2.0])
    np.testing.assert_array_equal(pk.trmean(T, tiny * 5e-324), pk.trmean(T, tiny))
    np.testing.assert_array_equal(pk.qmean(pk.r2q(T), tiny * 5e-324), pk.qmean(pk.r2q(T), tiny))


def test_trmean_of_huge_translations_is_finite() -> None:
    T = pk.transl([[1.5e308, -1e308, 0.0], [1.7e308, -1.7e308, 1.0], [1.6e308, 1e308, 2.0]])
    Tm = pk.trmean(T, (1.0, 1.0, 2.0))
    ref = [float((Fraction(1.5e308) + Fraction(1.7e308) + 2 * Fraction(1.6e308)) / 4), 0.0, 1.25]
    ref[1] = float((Fraction(-1e308) + Fraction(-1.7e308) + 2 * Fraction(1e308)) / 4)
    np.testing.assert_allclose(Tm[:3, 3], ref, rtol=1e-15)
    np.testing.assert_array_equal(Tm[:3, :3], np.eye(3))


@given(st.integers(0, 2**32 - 1), st.integers(-1074, 1023), st.floats(0.5, 2.0))
def test_weights_scaled_by_any_positive_factor_give_the_same_mean(
    seed: int, e: int, f: float
) -> None:
    rng = np.random.default_rng(seed)
    T = poses(rng, 7)
    w = rng.integers(1, 50, 7).astype(float)  # integers: 2^e w is exact down to 5e-324 w
    ref = pk.trmean(T, w)
    with np.errstate(over="ignore"):
        two = np.ldexp(w, e)
    if np.isfinite(two).all():
        np.testing.assert_array_equal(pk.trmean(T, two), ref)
        np.testing.assert_array_equal(pk.qmean(pk.r2q(T), two), pk.qmean(pk.r2q(T), w))
    scaled = w * (f * 1e300)  # any factor: equal to rounding
    assert max_err(pk.trmean(T, scaled), ref) <= 1e-14


@pytest.mark.parametrize(
    ("call", "exc", "match"),
    [
        (lambda: pk.qmean(np.zeros((0, 4))), ValueError, "^q: expected at least one quaternion"),
        (lambda: pk.qmean(np.zeros((0, 4)), []), ValueError, "^q: .*empty batch"),
        (lambda: pk.qmean(np.ones((2, 0, 4)), axis=1), ValueError, "^q: .*empty batch"),
        (lambda: pk.trmean(np.zeros((0, 4, 4))), ValueError, "^T: expected at least one pose"),
        (lambda: pk.trmean(np.zeros((0, 3, 3)), []), ValueError, "^T: .*empty batch"),
        (lambda: pk.trmean(np.eye(4)[None], [-1.0]), ValueError, "^weights: .*negative"),
        (lambda: pk.trmean(np.eye(4)[None], [0.0]), ValueError, "^weights: .*not all zero"),
        (lambda: pk.qmean([[1, 0, 0, 0]], [np.nan]), ValueError, "^weights: .*NaN"),
        (lambda: pk.qmean([[1, 0, 0, 0]], [np.inf]), ValueError, "^weights: .*infinity"),
        (lambda: pk.qmean([[1, 0, 0, 0]], [1, 2]), ValueError, "^weights: expected a shape"),
        (lambda: pk.qmean([[1, 0, 0, 0]], ["a"]), TypeError, "^weights: .*strings"),
        (lambda: pk.trmean(np.eye(3)[None], [True]), TypeError, "^weights: .*booleans"),
        (lambda: pk.trmean(np.eye(3)[None], [BIG]), ValueError, "^weights: .*too large"),
    ],
)
def test_mean_errors_name_their_cause(call: Callable[[], object], exc: type, match: str) -> None:
    with pytest.raises(exc, match=match):
        call()


# -- angle differences -------------------------------------------------------------------

ANY_FLOAT = st.floats(allow_nan=False, allow_infinity=False)


@given(ANY_FLOAT, ANY_FLOAT, st.sampled_from(["rad", "deg"]))
def test_angdiff_is_the_exact_wrapped_difference_for_any_finite_angles(
    a: float, b: float, unit: str
) -> None:
    half = PI if unit == "rad" else 180.0
    d = pk.angdiff(a, b, unit=unit)
    assert -half < d <= half
    # a - b - d is a whole number of (float) periods, to the rounding of one subtraction
    period = Fraction(2.0 * half)
    exact = Fraction(a) - Fraction(b) - Fraction(float(d))
    k = round(exact / period)
    assert abs(float(exact - k * period)) <= 4 * math.ulp(2.0 * half)
    if -half < a - b <= half and abs(a) < 2.0 * half and abs(b) < 2.0 * half:
        assert d == a - b  # already in range: the difference itself, to rounding


def test_angdiff_examples_of_the_issue() -> None:
    assert math.isfinite(pk.angdiff(1e308, -1e308))
    assert pk.angdiff(1e308, 1e308) == 0.0
    assert pk.angdiff(1e-20, 0.0) == 1e-20
    assert pk.angdiff(1e308, -1e308, unit="deg") == float((2 * Fraction(1e308) + 180) % 360 - 180)
    batch = pk.angdiff(np.array([1e308, 1.0]), np.array([-1e308, 0.5]))
    assert batch[0] == pk.angdiff(1e308, -1e308)
    assert batch[1] == 0.5


# -- quaternion norms, inverses and units across magnitudes -------------------------------


@given(st.sampled_from([(0.5, 0.5, 0.5, 0.5), (1, 0, 0, 0), (0.6, 0, 0.8, 0)]), EXPONENTS)
def test_quaternion_norm_unit_and_inverse_at_every_magnitude(q0: tuple, e: int) -> None:
    u = np.array(q0, dtype=float)
    if u[0] == 0.6:
        e = max(e, -1000)  # 0.6 2^e is exact only above the subnormals
    q = np.ldexp(u, e)  # exact; |q| = 2^e
    with np.errstate(over="ignore"):
        ref = np.ldexp(u * [1, -1, -1, -1], -e)  # q⁻¹ = q* / |q|², exact
    for single in (True, False):
        x = q if single else q[None]
        assert float(np.ravel(pk.qnorm(x))[0]) == math.ldexp(1.0, e)
        assert max_err(pk.qunit(x), u if single else u[None]) <= 2e-16
        if np.isfinite(ref).all():
            inv = np.ravel(pk.qinv(x))
            np.testing.assert_array_equal(inv[u == 0.0], 0.0)  # zeros stay zero
            assert np.max(np.abs(inv - ref) / np.maximum(np.abs(ref), 1e-300)) <= 2.3e-16
        else:
            with pytest.raises(ValueError, match=r"^q: expected a quaternion whose inverse fits"):
                pk.qinv(x)


def test_qinv_of_the_issue() -> None:
    with pytest.raises(ValueError, match=r"^q: expected a quaternion whose inverse fits"):
        pk.qinv([5e-324, 0, 0, 0])
    np.testing.assert_array_equal(pk.qinv([1e-300, 0, 0, 0]), [1 / 1e-300, 0, 0, 0])
    np.testing.assert_array_equal(pk.qinv(np.array([[0, 0, 1e-300, 0]]))[0, [0, 1, 3]], 0.0)


# -- random poses ------------------------------------------------------------------------


@pytest.mark.parametrize("trange", [(-1e308, 1e308), (-1.7976931348623157e308, 1e308)])
def test_rand_tr_with_a_huge_trange(trange: tuple[float, float]) -> None:
    T = pk.rand_tr(3, (500,), trange=trange)
    t = T[..., :3, 3]
    assert np.isfinite(t).all()
    assert (t >= trange[0]).all()
    assert (t <= trange[1]).all()
    assert t.min() < 0.5 * trange[0]
    assert t.max() > 0.5 * trange[1]
    assert np.isfinite(pk.SE3.Rand(rng=1, trange=trange).A).all()


@pytest.mark.parametrize(
    ("rng", "exc", "match"),
    [
        (-1, ValueError, "^rng: expected a non-negative integer seed, got -1"),
        ("seed", TypeError, "^rng: expected a numpy.random.Generator"),
        (1.5, TypeError, "^rng: "),
        (True, TypeError, "^rng: "),
        (np.random.RandomState(0), TypeError, "^rng: "),
    ],
)
def test_bad_rng_arguments_name_rng(rng: object, exc: type, match: str) -> None:
    for f in (pk.rand_q, pk.rand_r, pk.rand_tr):
        with pytest.raises(exc, match=match):
            f(rng)


# -- points given as columns -------------------------------------------------------------


@pytest.mark.parametrize("shape", [(3, 5), (3, 1), (2, 3, 7)])
def test_points_given_as_columns_say_so(shape: tuple[int, ...]) -> None:
    P = np.ones(shape)
    with pytest.raises(ValueError, match=r"got shape .*; points are rows: pass points\.T$"):
        pk.homtrans(pk.transl(1, 2, 3), P)
    with pytest.raises(ValueError, match=r"got shape .*; points are rows: pass v\.T$"):
        pk.qvmul([1.0, 0.0, 0.0, 0.0], P)
    np.testing.assert_array_equal(pk.homtrans(pk.transl(1, 2, 3), P.swapaxes(-1, -2))[..., 0], 2)


# -- float32 in, float32 out -------------------------------------------------------------

F32 = np.float32
_R = pk.rotx(0.3) @ pk.roty(-0.2)
_T = pk.transl(1, 2, 3) @ pk.r2t(_R)
_Q = pk.r2q(_R)
_W = np.array([0.1, -0.2, 0.3])
_XI = np.array([1.0, -2.0, 0.5, 0.1, -0.2, 0.3])

#: Every public function of the modules below, called on float32 arrays (None: it takes
#: no floating array, only a seed and a shape).
FLOAT32_CALLS: dict[str, Callable[[Callable[[np.ndarray], np.ndarray]], object] | None] = {
    "trexp": lambda f: (pk.trexp(f(_W)), pk.trexp(f(_XI)), pk.trexp(f(pk.skew(_W)))),
    "trlog": lambda f: (pk.trlog(f(_R)), pk.trlog(f(_T), twist=True)),
    "tr2adjoint": lambda f: (pk.tr2adjoint(f(_T)), pk.tr2adjoint(f(_R))),
    "trjacl": lambda f: (pk.trjacl(f(_W)), pk.trjacl(f(_XI), inv=True)),
    "trjacr": lambda f: (pk.trjacr(f(_W), inv=True), pk.trjacr(f(_XI))),
    "screw2tw": lambda f: pk.screw2tw(f(_W), f(_W[::-1]), f(np.array(0.5))),
    "tw2screw": lambda f: pk.tw2screw(f(_XI)),
    "qmean": lambda f: (pk.qmean(f(np.stack((_Q, _Q)))), pk.qmean(f(_Q[None]), f(np.ones(1)))),
    "trmean": lambda f: (pk.trmean(f(np.stack((_T, _T)))), pk.trmean(f(_R[None]))),
    "angdist": lambda f: (pk.angdist(f(_R), f(_T)), pk.angdist(f(np.stack((_R, _R))), f(_R))),
    "angdiff": lambda f: (
        pk.angdiff(f(np.array(1.0)), f(np.array(2.0))),
        pk.angdiff(f(np.array(4.0))),
        pk.angdiff(f(np.array([350.0])), 10.0, unit="deg"),
    ),
    "qslerp": lambda f: pk.qslerp(f(_Q), f(pk.r2q(np.eye(3))), f(np.array(0.3))),
    "trinterp": lambda f: (pk.trinterp(f(_T), f(np.eye(4)), f(np.array(0.3))),),
    "q2r": lambda f: pk.q2r(f(_Q)),
    "q2tr": lambda f: pk.q2tr(f(_Q)),
    "q2xyzw": lambda f: pk.q2xyzw(f(_Q)),
    "xyzw2q": lambda f: pk.xyzw2q(f(_Q)),
    "qconj": lambda f: pk.qconj(f(_Q)),
    "qinv": lambda f: (pk.qinv(f(_Q)), pk.qinv(f(_Q * 1e-30))),
    "qnorm": lambda f: pk.qnorm(f(_Q)),
    "qqmul": lambda f: pk.qqmul(f(_Q), f(_Q)),
    "qunit": lambda f: pk.qunit(f(2 * _Q)),
    "qvmul": lambda f: pk.qvmul(f(_Q), f(_W)),
    "r2q": lambda f: pk.r2q(f(_R)),
    "angvec2r": lambda f: pk.angvec2r(f(np.array(0.3)), f(_W)),
    "angvec2tr": lambda f: pk.angvec2tr(f(np.array(0.3)), f(_W)),
    "tr2angvec": lambda f: pk.tr2angvec(f(_R)),
    "homtrans": lambda f: (pk.homtrans(f(_T), f(_W)), pk.homtrans(f(_R), f(_W[None]))),
    "rand_q": None,
    "rand_r": None,
    "rand_tr": None,
}
MODULES = (lie, average, interp, quaternions, angvec)


def _floats(out: object) -> list[np.floating | np.ndarray]:
    if isinstance(out, tuple):
        return [x for o in out for x in _floats(o)]
    return [out]  # type: ignore[list-item]


def test_the_float32_table_covers_every_public_function() -> None:
    names = {n for m in MODULES for n in m.__all__} | {"homtrans", "rand_q", "rand_r", "rand_tr"}
    assert names == set(FLOAT32_CALLS)


@pytest.mark.parametrize("name", sorted(n for n, c in FLOAT32_CALLS.items() if c is not None))
def test_float32_in_is_float32_out(name: str) -> None:
    call = FLOAT32_CALLS[name]
    assert call is not None
    out32 = _floats(call(lambda a: np.asarray(a, dtype=F32)))
    out64 = _floats(call(lambda a: np.asarray(a, dtype=np.float64)))
    for a, b in zip(out32, out64, strict=True):
        assert np.asarray(a).dtype == F32, name
        assert np.asarray(b).dtype == np.float64, name
        assert max_err(a, b) <= 1e-5 * max(1.0, float(np.max(np.abs(b)))), name


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: pk.q2r([10**400, 0.5, 0, 0]), "q"),
        (lambda: pk.rotx([10**400, 0.5]), "theta"),
        (lambda: pk.transl([10**400, 0.5, 1]), "t"),
        (lambda: pk.qqmul([1.0, 0, 0, 0], [np.float64(2.0), 10**400, 0, 0]), "q2"),
    ],
)
def test_a_huge_integer_among_floats_is_named(call: Callable[[], object], name: str) -> None:
    with pytest.raises(ValueError, match=f"^{name}: expected finite numbers, got an integer too"):
        call()
