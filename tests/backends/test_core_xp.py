"""Every public core function that has a generic path, on every array library of the
``xp`` fixture: the same values as posekit on NumPy (to a few ulp), in the input's kind
of array, dtype and device; batch == loop; round trips; value checks (eager raises, jit
puts NaN); mixing libraries; a gradient smoke test."""

from __future__ import annotations

import inspect
import subprocess
import sys
from typing import Any

import numpy as np
import pytest

import posekit as pk

RNG = np.random.default_rng(11)
N = 5


def _rotations(n: int = N) -> np.ndarray:
    w = RNG.normal(size=(n, 3))
    w[0] = 0.0  # the identity
    w[1] = [np.pi, 0.0, 0.0]  # 180 degrees
    return pk.trexp(w)


def _quats(n: int = N) -> np.ndarray:
    q = RNG.normal(size=(n, 4))
    q[0] = [1.0, 0.0, 0.0, 0.0]
    return q


def _transforms(n: int = N) -> np.ndarray:
    return pk.trexp(RNG.normal(size=(n, 6)))


#: function name -> (function, NumPy inputs, keyword arguments)
CASES: dict[str, tuple[Any, tuple[np.ndarray, ...], dict[str, Any]]] = {
    "rotx": (pk.rotx, (RNG.normal(size=N),), {}),
    "roty": (pk.roty, (RNG.normal(size=N),), {}),
    "rotz-deg": (pk.rotz, (RNG.normal(size=N) * 90,), {"unit": "deg"}),
    "skew": (pk.skew, (RNG.normal(size=(N, 3)),), {}),
    "vex": (pk.vex, (pk.skew(RNG.normal(size=(N, 3))),), {}),
    "q2r": (pk.q2r, (_quats(),), {}),
    "q2tr": (pk.q2tr, (_quats(),), {}),
    "r2q": (pk.r2q, (_rotations(),), {}),
    "r2q-T": (pk.r2q, (_transforms(),), {}),
    "qqmul": (pk.qqmul, (_quats(), _quats()), {}),
    "qqmul-broadcast": (pk.qqmul, (_quats(1)[0], _quats()), {}),
    "qconj": (pk.qconj, (_quats(),), {}),
    "qnorm": (pk.qnorm, (_quats(),), {}),
    "qunit": (pk.qunit, (_quats(),), {}),
    "qinv": (pk.qinv, (_quats(),), {}),
    "qvmul": (pk.qvmul, (_quats(), RNG.normal(size=(N, 3))), {}),
    "q2xyzw": (pk.q2xyzw, (_quats(),), {}),
    "xyzw2q": (pk.xyzw2q, (_quats(),), {}),
    "trexp-w": (pk.trexp, (np.vstack([np.zeros(3), RNG.normal(size=(N, 3))]),), {}),
    "trexp-xi": (pk.trexp, (np.vstack([np.zeros(6), RNG.normal(size=(N, 6))]),), {}),
    "trexp-skew": (pk.trexp, (pk.skew(RNG.normal(size=(N, 3))),), {}),
    "trexp-se3": (pk.trexp, (pk.skewa(RNG.normal(size=(N, 6))),), {}),
    "trlog-R": (pk.trlog, (_rotations(),), {}),
    "trlog-R-twist": (pk.trlog, (_rotations(),), {"twist": True}),
    "trlog-T": (pk.trlog, (_transforms(),), {}),
    "trlog-T-twist": (pk.trlog, (_transforms(),), {"twist": True}),
    "trotx": (pk.trotx, (RNG.normal(size=N),), {}),
    "troty": (pk.troty, (RNG.normal(size=N),), {}),
    "trotz": (pk.trotz, (RNG.normal(size=N),), {}),
    "transl-t": (pk.transl, (RNG.normal(size=(N, 3)),), {}),
    "transl-xyz": (pk.transl, tuple(RNG.normal(size=(3, N))), {}),
    "transl-T": (pk.transl, (_transforms(),), {}),
    "r2t": (pk.r2t, (_rotations(),), {}),
    "t2r": (pk.t2r, (_transforms(),), {}),
    "rt2tr": (pk.rt2tr, (_rotations(), RNG.normal(size=(N, 3))), {}),
    "trinv": (pk.trinv, (_transforms(),), {}),
    "homtrans": (pk.homtrans, (_transforms(), RNG.normal(size=(N, 3))), {}),
    "homtrans-one-T": (pk.homtrans, (_transforms(1)[0], RNG.normal(size=(N, 3))), {}),
    "homtrans-R": (pk.homtrans, (_rotations(), RNG.normal(size=(N, 3))), {}),
    "angvec2r": (pk.angvec2r, (RNG.normal(size=N), RNG.normal(size=(N, 3))), {}),
    "angvec2tr-deg": (
        pk.angvec2tr,
        (RNG.normal(size=N) * 90, RNG.normal(size=(N, 3))),
        {"unit": "deg"},
    ),
    "angvec2r-zero": (pk.angvec2r, (np.zeros(N), np.zeros((N, 3))), {}),
    "oa2r": (pk.oa2r, (RNG.normal(size=(N, 3)), RNG.normal(size=(N, 3))), {}),
    "oa2tr": (pk.oa2tr, (RNG.normal(size=(N, 3)), RNG.normal(size=(N, 3))), {}),
    "eul2r": (pk.eul2r, (RNG.normal(size=(N, 3)),), {}),
    "eul2r-abc": (pk.eul2r, tuple(RNG.normal(size=(3, N))), {}),
    "eul2tr-deg": (pk.eul2tr, (RNG.normal(size=(N, 3)) * 60,), {"unit": "deg"}),
    "tr2eul": (pk.tr2eul, (_rotations(),), {}),
    "tr2eul-flip": (pk.tr2eul, (_rotations(),), {"flip": True}),
    "tr2eul-lock": (pk.tr2eul, (pk.eul2r(RNG.normal(size=(N, 3)) * [1, 0, 1]),), {}),
    "rpy2r": (pk.rpy2r, (RNG.normal(size=(N, 3)),), {}),
    "rpy2r-zyx": (pk.rpy2r, (RNG.normal(size=(N, 3)),), {"order": "zyx"}),
    "rpy2tr-deg": (pk.rpy2tr, (RNG.normal(size=(N, 3)) * 60,), {"unit": "deg"}),
    "tr2rpy": (pk.tr2rpy, (_rotations(),), {}),
    "tr2rpy-zyx": (pk.tr2rpy, (_rotations(),), {"order": "zyx"}),
    "tr2rpy-lock": (
        pk.tr2rpy,
        (pk.rpy2r(RNG.normal(size=(N, 3)) * [1, 0, 1] + [0, 1.5707963267948966, 0]),),
        {},
    ),
    **{
        f"euler2r-{seq}": (pk.euler2r, (seq, RNG.normal(size=(N, 3))), {})
        for seq in ("XYZ", "zyx", "ZXZ", "yxy", "XZY", "zxz")
    },
    "euler2tr": (pk.euler2tr, ("ZYX", RNG.normal(size=(N, 3))), {}),
    **{
        f"tr2euler-{seq}": (pk.tr2euler, (_rotations(), seq), {})
        for seq in (
            "XYZ",
            "XZY",
            "YXZ",
            "YZX",
            "ZXY",
            "ZYX",
            "XYX",
            "XZX",
            "YXY",
            "YZY",
            "ZXZ",
            "ZYZ",
            "xyz",
            "xzy",
            "yxz",
            "yzx",
            "zxy",
            "zyx",
            "xyx",
            "xzx",
            "yxy",
            "yzy",
            "zxz",
            "zyz",
        )
    },
    "qslerp": (pk.qslerp, (_quats(), _quats(), RNG.uniform(size=N)), {}),
    "qslerp-same": (
        pk.qslerp,
        (_quats()[[0, 0, 2, 2, 4]], _quats()[[0, 0, 2, 2, 4]] * 1, RNG.uniform(size=N)),
        {},
    ),
    "qslerp-longest": (pk.qslerp, (_quats(), _quats(), RNG.uniform(size=N)), {"shortest": False}),
    "trinterp": (
        pk.trinterp,
        (_transforms(), _transforms(), np.array([0.0, 1.0, 0.3, 0.5, 0.9])),
        {},
    ),
    "trinterp-R": (pk.trinterp, (_rotations(), _rotations(), RNG.uniform(size=N)), {}),
    "trinterp-from-I": (pk.trinterp, (_transforms(), RNG.uniform(size=N)), {}),
    "skewa": (pk.skewa, (RNG.normal(size=(N, 6)),), {}),
    "vexa": (pk.vexa, (pk.skewa(RNG.normal(size=(N, 6))),), {}),
    "angdist": (pk.angdist, (_rotations(), _rotations()), {}),
    "angdist-same": (
        pk.angdist,
        (_rotations()[[0, 1, 1, 2, 3]], _rotations()[[0, 1, 1, 2, 3]] * 1),
        {},
    ),
    "angdist-T-deg": (pk.angdist, (_transforms(), _rotations()), {"unit": "deg"}),
    "angdiff": (pk.angdiff, (RNG.normal(size=N) * 10, RNG.normal(size=N) * 10), {}),
    "angdiff-deg": (pk.angdiff, (RNG.normal(size=N) * 500,), {"unit": "deg"}),
    "tr2adjoint": (pk.tr2adjoint, (_transforms(),), {}),
    "tr2adjoint-R": (pk.tr2adjoint, (_rotations(),), {}),
    **{
        f"{f.__name__}-{n}{'-inv' if inv else ''}": (
            f,
            (np.vstack([np.zeros(n), np.full(n, 1e-9), RNG.normal(size=(N, n))]),),
            {"inv": inv},
        )
        for f in (pk.trjacl, pk.trjacr)
        for n in (3, 6)
        for inv in (False, True)
    },
    "screw2tw": (
        pk.screw2tw,
        (RNG.normal(size=(N, 3)), RNG.normal(size=(N, 3)), RNG.normal(size=N)),
        {},
    ),
    "screw2tw-inf": (
        pk.screw2tw,
        (RNG.normal(size=(N, 3)), RNG.normal(size=(N, 3)), np.array([np.inf, 0, 1, np.inf, 2])),
        {},
    ),
    "trnorm": (pk.trnorm, (_rotations() + 1e-3 * RNG.normal(size=(N, 3, 3)),), {}),
    "trnorm-T": (pk.trnorm, (_transforms() + 1e-3 * RNG.normal(size=(N, 4, 4)),), {}),
    "qmean": (pk.qmean, (_quats(),), {}),
    "qmean-weights": (pk.qmean, (_quats(), RNG.uniform(size=N)), {}),
    "qmean-axis": (pk.qmean, (RNG.normal(size=(2, N, 4)),), {"axis": 1}),
    "trmean": (pk.trmean, (_transforms(),), {}),
    "trmean-R-weights": (pk.trmean, (_rotations(), RNG.uniform(size=N)), {}),
}

#: functions returning a tuple of arrays
TUPLES: dict[str, tuple[Any, tuple[np.ndarray, ...], dict[str, Any]]] = {
    "tr2rt": (pk.tr2rt, (_transforms(),), {}),
    "tr2angvec": (pk.tr2angvec, (_rotations(),), {}),
    "tr2angvec-deg": (pk.tr2angvec, (_rotations(),), {"unit": "deg"}),
    "tw2screw": (
        pk.tw2screw,
        (np.vstack([[1.0, 2.0, 3.0, 0, 0, 0], RNG.normal(size=(N, 6))]),),
        {},
    ),
}


def _np(a: Any, xp: Any) -> Any:
    return a if isinstance(a, str) else a.astype(xp.np_dtype)


def _xp(a: Any, xp: Any) -> Any:
    return a if isinstance(a, str) else xp.asarray(a)


def _tol(xp: Any) -> dict[str, float]:
    return (
        {"rtol": 1e-5, "atol": 2e-6}
        if xp.np_dtype == np.float32
        else {"rtol": 1e-15, "atol": 1e-14}
    )


@pytest.mark.parametrize("case", CASES)
def test_same_as_numpy(xp: Any, case: str) -> None:
    """The backend's result, in its own kind of array, equals posekit's NumPy result."""
    f, args, kw = CASES[case]
    ref = f(*(_np(a, xp) for a in args), **kw)
    got = xp.numpy(xp.call(f, *(_xp(a, xp) for a in args), **kw))
    assert got.shape == np.shape(ref)
    np.testing.assert_allclose(got, ref, **_tol(xp))


@pytest.mark.parametrize("case", TUPLES)
def test_tuples_same_as_numpy(xp: Any, case: str) -> None:
    f, args, kw = TUPLES[case]
    refs = f(*(a.astype(xp.np_dtype) for a in args), **kw)
    gots = xp.call(f, *(xp.asarray(a) for a in args), **kw)
    assert len(gots) == len(refs)
    for got, ref in zip(gots, refs, strict=True):
        np.testing.assert_allclose(xp.numpy(got), ref, **_tol(xp))


@pytest.mark.parametrize("case", ["q2r", "r2q", "qqmul", "trexp-xi", "trlog-T-twist", "rotx"])
def test_batch_equals_loop(xp: Any, case: str) -> None:
    f, args, kw = CASES[case]
    whole = xp.numpy(xp.call(f, *(xp.asarray(a) for a in args), **kw))
    for i in range(N):
        one = xp.numpy(xp.call(f, *(xp.asarray(a[i]) for a in args), **kw))
        if xp.name.startswith("jax"):  # XLA may fuse a batch and one pose differently (FMA)
            np.testing.assert_allclose(one, whole[i], rtol=0, atol=1e-15)
        else:
            np.testing.assert_array_equal(one, whole[i])


def test_qmean_of_one_rotation_is_itself(xp: Any) -> None:
    """As on NumPy (tests/test_average.py): eigh's eigenvector carries a few eps, the power
    step after it about one."""
    q = pk.rand_q(np.random.default_rng(12), (40,))
    q = np.where(q[:, :1] < 0.0, -q, q).astype(xp.np_dtype)
    eps = float(np.finfo(xp.np_dtype).eps)
    for one in q:
        got = xp.numpy(xp.call(pk.qmean, xp.asarray(one[None])))
        np.testing.assert_allclose(got, one, atol=2 * eps, rtol=0)


def test_round_trips(xp: Any) -> None:
    R = xp.asarray(_rotations())
    tol = 1e-5 if xp.np_dtype == np.float32 else 1e-14
    np.testing.assert_allclose(xp.numpy(xp.call(pk.q2r, xp.call(pk.r2q, R))), xp.numpy(R), atol=tol)
    w = xp.asarray(RNG.uniform(-1.0, 1.0, size=(N, 6)))  # |ω| < π: log(exp(ξ)) = ξ
    back = xp.call(pk.trlog, xp.call(pk.trexp, w), twist=True)
    np.testing.assert_allclose(xp.numpy(back), xp.numpy(w), atol=10 * tol)


def test_isrot(xp: Any) -> None:
    R = _not_rotation()
    R[2] *= 1.01
    got = xp.call(pk.isrot, xp.asarray(R))
    assert not isinstance(got, np.ndarray) or xp.name == "numpy"
    np.testing.assert_array_equal(np.asarray(got), pk.isrot(R))
    assert not bool(xp.call(pk.isrot, xp.asarray(np.eye(4))))


def test_ishom(xp: Any) -> None:
    T = _transforms(4)
    T[1, 3, 0] = 0.1  # a bad bottom row
    T[2, :3, :3] = np.diag([1.0, 1.0, -1.0])  # a reflection
    np.testing.assert_array_equal(np.asarray(xp.call(pk.ishom, xp.asarray(T))), pk.ishom(T))
    assert not bool(xp.call(pk.ishom, xp.asarray(np.eye(3))))


def _not_rotation() -> np.ndarray:
    R = _rotations(4)
    R[1] = np.diag([1.0, 1.0, -1.0])  # a reflection
    return R


@pytest.mark.parametrize("f", [pk.r2q, pk.trlog])
def test_value_checks(xp: Any, f: Any) -> None:
    """Eager: a non-rotation is a ValueError with its batch index; under jit: NaN in that
    pose only; check=False: no test."""
    R = xp.asarray(_not_rotation())
    if not xp.jit:
        with pytest.raises(
            ValueError, match=r"[RT]: expected a rotation matrix.*batch index \(1,\)"
        ):
            f(R)
    else:
        out = xp.numpy(xp.call(f, R))
        assert np.isnan(out[1]).all()
        assert np.isfinite(out[[0, 2, 3]]).all()
    assert np.isfinite(xp.numpy(xp.call(f, R, check=False))).all()


def test_nonfinite_and_shapes(xp: Any) -> None:
    q = _quats()
    q[2, 1] = np.nan
    if xp.jit:
        out = xp.numpy(xp.call(pk.q2r, xp.asarray(q)))
        assert np.isnan(out[2]).all()
        assert np.isfinite(out[[0, 1, 3, 4]]).all()
    else:
        with pytest.raises(ValueError, match=r"q: expected finite numbers.*\(2"):
            pk.q2r(xp.asarray(q))
    with pytest.raises(ValueError, match=r"q: expected shape \(\.\.\., 4\), got shape \(5, 3\)"):
        xp.call(pk.q2r, xp.asarray(_quats()[:, :3]))
    with pytest.raises(ValueError, match=r"x: expected shape \(\.\.\., 3\), \(\.\.\., 6\)"):
        xp.call(pk.trexp, xp.asarray(_quats()))


@pytest.mark.parametrize("f", [pk.qunit, pk.q2r, pk.q2tr])
def test_zero_quaternion(xp: Any, f: Any) -> None:
    """Under jit NaN in every output entry of that pose only (q2r: by the arithmetic
    alone, 2 / |q|² in every entry; q2tr: by the refusal mask)."""
    q = _quats()
    q[3] = 0.0
    if xp.jit:
        out = xp.numpy(xp.call(f, xp.asarray(q)))
        assert np.isnan(out[3]).all()
        assert np.isfinite(np.delete(out, 3, axis=0)).all()
    else:
        with pytest.raises(ValueError, match=r"q: expected a non-zero quaternion.*\(3,\)"):
            f(xp.asarray(q))


def test_mixing_libraries_is_a_type_error() -> None:
    torch = pytest.importorskip("torch")
    jnp = pytest.importorskip("jax.numpy")
    pytest.importorskip("array_api_compat")
    q = np.array([1.0, 0.0, 0.0, 0.0])
    with pytest.raises(TypeError, match="mix of jax and torch"):
        pk.qqmul(torch.asarray(q), jnp.asarray(q))
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        pk.qqmul(q, torch.asarray(q))
    # Python numbers and sequences beside an array take its library
    assert isinstance(pk.qqmul([1.0, 0.0, 0.0, 0.0], torch.asarray(q)), torch.Tensor)


def _keywords(f: Any, args: tuple[Any, ...], first: int) -> tuple[tuple[Any, ...], dict[str, Any]]:
    """``args`` from position ``first`` on as keyword arguments of ``f``."""
    names = list(inspect.signature(f).parameters)
    return args[:first], dict(zip(names[first:], args[first:], strict=False))


#: cases whose arguments can go by keyword (no ``*angles``), with the first position that
#: can: 0 (all by keyword) and, with two or more arguments, 1 (the first positional)
_KEYWORD_CASES = [
    (case, first)
    for case, (f, args, _) in {**CASES, **TUPLES}.items()
    if not any(p.kind is p.VAR_POSITIONAL for p in inspect.signature(f).parameters.values())
    for first in range(min(2, len(args)))
]


@pytest.mark.parametrize(("case", "first"), _KEYWORD_CASES)
def test_arrays_by_keyword_keep_their_library(xp: Any, case: str, first: int) -> None:
    """Arrays passed as keyword arguments take their library's path too (not a silent
    conversion to NumPy): the same values, in the input's kind of array."""
    f, args, kw = {**CASES, **TUPLES}[case]
    ref = f(*(_np(a, xp) for a in args), **kw)
    pos, named = _keywords(f, tuple(_xp(a, xp) for a in args), first)
    got = xp.call(f, *pos, **named, **kw)
    for g, r in zip(*((got, ref) if case in TUPLES else ((got,), (ref,))), strict=True):
        np.testing.assert_allclose(xp.numpy(g), r, **_tol(xp))


def test_mixing_libraries_by_keyword_is_a_type_error() -> None:
    torch = pytest.importorskip("torch")
    pytest.importorskip("array_api_compat")
    v, t = np.array([0.0, 0.0, 1.0]), torch.asarray([0.0, 0.0, 1.0])
    for call in (
        lambda: pk.angvec2r(theta=torch.asarray(0.3), v=v),
        lambda: pk.angvec2r(np.array(0.3), v=t),
        lambda: pk.qqmul(q1=np.array([1.0, 0, 0, 0]), q2=torch.asarray([1.0, 0, 0, 0])),
    ):
        with pytest.raises(TypeError, match="mix of numpy and torch"):
            call()


def test_an_adapter_never_converts_another_librarys_array() -> None:
    """Where no wrapper takes the call elsewhere, an array of another library given to the
    NumPy path is a TypeError naming the argument, not an np.asarray copy."""
    torch = pytest.importorskip("torch")
    xps = pytest.importorskip("array_api_strict")
    from posekit._checks import as_real, as_shaped

    for a in (torch.asarray([1.0, 2.0, 3.0]), xps.asarray([1.0, 2.0, 3.0])):
        with pytest.raises(TypeError, match=r"v: expected a NumPy array or array_like, got"):
            as_real(a, "v")
        with pytest.raises(TypeError, match=r"v: expected a NumPy array or array_like, got"):
            as_shaped(a, "v", (3,))


def test_readers_that_only_check_or_display_still_read_other_libraries() -> None:
    """Printing, plotting and the finite-pitch check of UnitRevolute read a CPU tensor
    (they return no array of it), as before the NumPy path ran first."""
    torch = pytest.importorskip("torch")
    pytest.importorskip("array_api_compat")
    T = pk.transl(1.0, 2.0, 3.0) @ pk.trotx(0.3)
    assert pk.trprint(torch.asarray(T), file=None) == pk.trprint(T, file=None)
    a, q = torch.asarray([0.0, 0.0, 1.0]), torch.asarray([1.0, 0.0, 0.0])
    tw = pk.Twist3.UnitRevolute(a, q, pitch=torch.asarray(0.5))
    assert isinstance(tw.S, torch.Tensor)
    np.testing.assert_array_equal(tw.S.numpy(), pk.Twist3.UnitRevolute(a.numpy(), q.numpy(), 0.5).S)
    with pytest.raises(ValueError, match="pitch: expected finite numbers"):
        pk.Twist3.UnitRevolute(a, q, pitch=torch.asarray(np.nan))


class _Subclass(np.ndarray):
    """An ndarray subclass that keeps NumPy's hooks: read as its data."""


_NUMPY_SINGLE = {
    "single-eul2r": lambda: pk.eul2r(0.1, 0.2, 0.3),
    "single-rpy2r": lambda: pk.rpy2r(np.array([0.1, 0.2, 0.3])),
    "single-homtrans": lambda: pk.homtrans(pk.transl(1, 2, 3), [1.0, 2.0, 3.0]),
    "single-trinv": lambda: pk.trinv(pk.transl(1, 2, 3)),
    "single-rotx": lambda: pk.rotx(np.float32(0.3)),
    "single-transl": lambda: pk.transl(1, 2, 3),
    "single-r2q": lambda: pk.r2q(np.eye(3).tolist()),
    "single-q2r": lambda: pk.q2r((1, 0, 0, 0)),
    "single-qqmul": lambda: pk.qqmul(np.array([1.0, 0, 0, 0]), [1, 0, 0, 0]),
    "single-tr2eul": lambda: pk.tr2eul(np.eye(3, dtype=np.float32)),
    "single-tr2rpy": lambda: pk.tr2rpy(np.eye(3).view(_Subclass)),
    "single-trexp": lambda: pk.trexp([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]),
    "single-trlog": lambda: pk.trlog(pk.transl(1, 2, 3)),
    "single-angvec2r": lambda: pk.angvec2r(np.float64(0.3), np.array([0.0, 0.0, 2.0])),
    "single-angvec2r-kw": lambda: pk.angvec2r(theta=0.3, v=[0.0, 0.0, 2.0]),
    "single-tr2angvec": lambda: pk.tr2angvec(np.eye(4)),
    "single-eul2r-0d": lambda: pk.eul2r(np.array(0.1), np.float32(0.2), 3),
}


@pytest.mark.parametrize("case", [*CASES, *TUPLES, *_NUMPY_SINGLE])
def test_numpy_path_never_asks_for_another_library(
    case: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """NumPy arrays, NumPy scalars, ndarray subclasses, numbers and sequences never reach
    the dispatch to other libraries (:func:`posekit.core._ops.foreign`)."""
    import posekit.core._ops as ops

    expected = {}
    for key, call in _numpy_calls(case):
        expected[key] = call()

    def refuse(args: Any) -> Any:
        raise AssertionError(f"foreign() called on the NumPy path: {[type(a) for a in args]}")

    monkeypatch.setattr(ops, "foreign", refuse)
    for key, call in _numpy_calls(case):
        got = call()
        for g, r in zip(
            *((got, expected[key]) if isinstance(got, tuple) else ((got,), (expected[key],))),
            strict=True,
        ):
            np.testing.assert_array_equal(g, r)


def _numpy_calls(case: str) -> list[tuple[str, Any]]:
    if case in _NUMPY_SINGLE:
        return [("single", _NUMPY_SINGLE[case])]
    f, args, kw = {**CASES, **TUPLES}[case]
    lists = tuple(a if isinstance(a, str) else a.tolist() for a in args)
    return [("arrays", lambda: f(*args, **kw)), ("lists", lambda: f(*lists, **kw))]


def test_no_backend_imported_by_numpy_use() -> None:
    code = (
        "import sys, numpy as np, posekit as pk; pk.r2q(np.eye(3)); pk.trexp(np.ones((9, 6))); "
        "pk.qqmul([1, 0, 0, 0], np.ones((3, 4))); "
        "bad = [m for m in ('torch', 'jax', 'cupy', 'dask', 'array_api_compat', "
        "'array_api_strict') if m in sys.modules]; assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


# -- gradients: a smoke test (the full gradient suite comes later) ----------------------

_POINTS = {
    "generic": np.array([0.3, -0.2, 0.5]),
    "identity": np.zeros(3),
    "near-identity": np.array([1e-9, 0.0, 0.0]),
    "pi": np.array([np.pi, 0.0, 0.0]),
}


def _chains(pk_: Any) -> dict[str, Any]:
    return {
        "trexp": lambda w: pk_.trexp(w),
        "trlog(trexp)": lambda w: pk_.trlog(pk_.trexp(w), twist=True),
        "q2r(r2q(trexp))": lambda w: pk_.q2r(pk_.r2q(pk_.trexp(w))),
    }


@pytest.mark.parametrize("point", _POINTS)
def test_torch_gradients_finite(point: str) -> None:
    torch = pytest.importorskip("torch")
    pytest.importorskip("array_api_compat")
    for name, f in _chains(pk).items():
        w = torch.tensor(_POINTS[point], dtype=torch.float64, requires_grad=True)
        (g,) = torch.autograd.grad(f(w).sum(), w)
        assert torch.isfinite(g).all(), (name, g)
    w = torch.tensor(_POINTS[point], dtype=torch.float64, requires_grad=True)
    if point != "pi":  # log(exp(w)) = w away from pi: the Jacobian is the identity
        (jac,) = [torch.autograd.functional.jacobian(_chains(pk)["trlog(trexp)"], w)]
        np.testing.assert_allclose(jac.numpy(), np.eye(3), atol=1e-12)


@pytest.mark.parametrize("point", _POINTS)
def test_jax_gradients_finite(point: str) -> None:
    jax = pytest.importorskip("jax")
    pytest.importorskip("array_api_compat")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    for name, f in _chains(pk).items():
        w = jnp.asarray(_POINTS[point])
        grad = jax.grad(lambda v, f=f: f(v).sum())
        for g in (grad(w), jax.jit(grad)(w)):
            assert bool(jnp.isfinite(g).all()), (name, g)
    if point != "pi":
        jac = jax.jacfwd(_chains(pk)["trlog(trexp)"])(jnp.asarray(_POINTS[point]))
        np.testing.assert_allclose(np.asarray(jac), np.eye(3), atol=1e-12)


def test_a_missing_array_api_compat_is_named_with_the_install_command() -> None:
    pytest.importorskip("torch")
    code = (
        "import sys; sys.modules['array_api_compat'] = None; import torch, posekit as pk\n"
        "try:\n    pk.rotx(torch.tensor([0.1]))\nexcept ImportError as e:\n    print(e)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert "posekit needs array-api-compat for torch arrays" in out.stdout
    assert "posekit[torch]" in out.stdout


def _extreme_quats(xp: Any) -> np.ndarray:
    """Quaternions whose |q|² overflows or underflows, beside ordinary ones (float64
    backends; float32's range is covered by the scale of its own extremes)."""
    big, tiny = (1e200, 1e-170) if xp.np_dtype == np.float64 else (1e30, 1e-25)
    return np.array(
        [[big, 2 * big, 0.0, 3 * big], [tiny, 0.0, 2 * tiny, 0.0], [0.5, 0.5, 0.5, 0.5]]
    )


@pytest.mark.parametrize("f", [pk.q2r, pk.qunit, pk.qinv, pk.q2tr])
def test_quaternions_beyond_the_squared_range(xp: Any, f: Any) -> None:
    """|q|² overflowing or underflowing is rescaled, as on NumPy: not a rotation of I
    (2/inf = 0), nor a refusal as zero."""
    q = _extreme_quats(xp)
    want = f(q.astype(xp.np_dtype))
    got = xp.numpy(xp.call(f, xp.asarray(q)))
    np.testing.assert_allclose(got, want, rtol=4 * np.finfo(xp.np_dtype).eps, atol=0)


def test_qvmul_beyond_the_squared_range(xp: Any) -> None:
    q = _extreme_quats(xp)
    v = np.ones((3, 3))
    want = pk.qvmul(q.astype(xp.np_dtype), v.astype(xp.np_dtype))
    got = xp.numpy(xp.call(pk.qvmul, xp.asarray(q), xp.asarray(v)))
    np.testing.assert_allclose(got, want, rtol=0, atol=8 * np.finfo(xp.np_dtype).eps)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("f", [pk.trexp, pk.q2r, pk.r2q, pk.qqmul])
def test_nonfinite_refused_everywhere(xp: Any, f: Any, bad: float) -> None:
    """NaN and infinity in any entry: 'expected finite numbers' with the batch index
    (eagerly), NaN in that pose only (under jit), whichever test finds it first."""
    x = {pk.trexp: _quats(5)[:, :3], pk.q2r: _quats(5), pk.qqmul: _quats(5)}.get(f)
    x = _rotations(5) if x is None else x.copy()
    x.reshape(5, -1)[3, 1] = bad
    args = (x, _quats(5)) if f is pk.qqmul else (x,)
    if xp.jit:
        out = xp.numpy(xp.call(f, *(xp.asarray(a) for a in args)))
        assert np.isnan(out[3]).all()
        assert np.isfinite(np.delete(out, 3, axis=0)).all()
    else:
        with pytest.raises(ValueError, match=r"expected finite numbers.*index \(3,"):
            f(*(xp.asarray(a) for a in args))


def test_trexp_overflowing_norm_is_refused(xp: Any) -> None:
    """|ω|² beyond the float range is rescaled on every library, as on NumPy (a
    rotation); only |ω| itself beyond it is refused (NaN under jit)."""
    big = 1e200 if xp.np_dtype == np.float64 else 1e30
    top = 1.5e308 if xp.np_dtype == np.float64 else 3e38
    w = np.zeros((4, 3))
    w[1, 0] = big
    w[2, :2] = top  # |ω| = 1.41 top: beyond the range
    if xp.jit:
        out = xp.numpy(xp.call(pk.trexp, xp.asarray(w)))
        assert np.isnan(out[2]).all()
        np.testing.assert_allclose(out[:2], pk.trexp(w[:2]), atol=1e-15)
        np.testing.assert_allclose(out[3], np.eye(3), atol=0)
    else:
        got = xp.numpy(pk.trexp(xp.asarray(w[:2])))
        want = pk.trexp(w[:2].astype(xp.np_dtype))
        np.testing.assert_allclose(got, want, atol=4 * np.finfo(xp.np_dtype).eps)
        with pytest.raises(ValueError, match=r"x: expected a rotation vector whose norm"):
            pk.trexp(xp.asarray(w))


@pytest.mark.parametrize("f", [pk.r2q, pk.trlog])
def test_unchecked_nonfinite_under_tracing_goes_through_the_arithmetic(xp: Any, f: Any) -> None:
    """check=False under jit skips the NaN test too (docs/conventions.md): a NaN entry
    reaches that pose's outputs through the arithmetic, the other poses stay finite;
    eagerly it is refused all the same."""
    R = _rotations(4)
    R[2, 0, 1] = np.nan
    if xp.jit:
        out = xp.numpy(xp.call(f, xp.asarray(R), check=False))
        assert np.isnan(out[2]).any()
        assert np.isfinite(out[[0, 1, 3]]).all()
    else:
        with pytest.raises(ValueError, match=r"[RT]: expected finite numbers"):
            f(xp.asarray(R), check=False)
