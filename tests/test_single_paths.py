"""Single-pose fast paths give what the NumPy array path gives, bit for bit, and refuse what
it refuses with the same message.

A single float64 input takes a fast path on Python floats; the same input as a batch of
one takes the array path (kernels off), whose single result is compared byte for byte,
for random and adversarial inputs: the identity, tiny and near-pi angles, 2 pi k (where the
inverse Jacobians are singular), huge and subnormal vectors, parallel vectors, matrices
just inside and outside their tolerances, NaN and infinite entries. An error must be the
same exception with the same message, bar the batch index the array path adds.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import posekit as pk

PI = np.pi
NAN, INF = float("nan"), float("inf")


@pytest.fixture(autouse=True)
def _numpy_path(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("POSEKIT_KERNELS", "off")


def _rotvecs() -> list[list[float]]:
    rng = np.random.default_rng(3)
    fixed = [
        [0.0, 0.0, 0.0],
        [1e-12, 0.0, 0.0],
        [0.0, 0.0, PI - 1e-12],
        [0.0, PI, 0.0],
        [0.0, 2 * PI, 0.0],
        [0.0, 2 * PI + 1e-9, 0.0],
        [0.0, 0.0, 4 * PI],
        [1e-3, 1e-3, 1e-3],
        [1e-8, 2e-8, 0.0],
        [1e-200, 0.0, 0.0],
        [5e-324, 0.0, 0.0],
        [1e100, 1e100, 0.0],
        [1e154, 1e154, 1e154],
        [1e200, 0.0, 0.0],
    ]
    return fixed + rng.normal(size=(8, 3)).tolist()


def _skew_matrices() -> list[np.ndarray]:
    S = pk.skew([0.1, -2.0, 3.0])
    out = [S, S * 1e20, S * 1e-20, np.zeros((3, 3)), S.T.copy(), np.asfortranarray(S)]
    for i, j, e in [(0, 1, 1e-11), (0, 1, 1e-9), (1, 1, 2e-10), (2, 2, 1e-11), (1, 0, NAN)]:
        m = S.copy()
        m[i, j] += e
        out.append(m)
    return out


def _se3_matrices() -> list[np.ndarray]:
    X = pk.skewa([1.0, 2.0, 3.0, 0.1, -2.0, 3.0])
    out = [X, np.zeros((4, 4))]
    for i, j, e in [(3, 0, 1e-300), (3, 3, -0.0), (0, 1, 1e-11), (0, 1, 1e-9), (0, 3, INF)]:
        m = X.copy()
        m[i, j] += e
        out.append(m)
    return out


def _rotations() -> list[np.ndarray]:
    R = pk.rpy2r(0.1, 0.2, 0.3)
    out = [np.eye(3), R, R * (1 + 1e-7), R * (1 + 3e-6), R @ np.diag([1.0, 1.0, -1.0])]
    out += [pk.rotx(PI), pk.roty(PI / 2), pk.angvec2r(PI - 1e-12, [1.0, 2.0, 3.0])]
    bad = R.copy()
    bad[0, 1] = NAN
    return [*out, bad, np.zeros((3, 3))]


def _transforms() -> list[np.ndarray]:
    T = pk.transl(1.0, 2.0, 3.0) @ pk.r2t(pk.rpy2r(0.1, 0.2, 0.3))
    out = [np.eye(4), T, pk.r2t(pk.rotx(PI))]
    for i, j, e in [(3, 0, NAN), (3, 2, 1e-7), (3, 2, 1e-5), (0, 3, INF), (1, 3, NAN)]:
        m = T.copy()
        m[i, j] += e
        out.append(m)
    return out


def _vectors() -> list[list[float]]:
    return [
        [1.0, 2.0, 3.0],
        [0.0, 0.0, 2.0],
        [1e-11, 0.0, 1.0],
        [1e-9, 0.0, -1.0],
        [1e-300, 1e-300, 0.0],
        [1e300, 1e300, 0.0],
        [0.0, 0.0, 0.0],
        [NAN, 0.0, 1.0],
    ]


def _twists() -> list[list[float]]:
    w = _rotvecs()
    return [[1.0, -2.0, 3.0, *v] for v in w] + [[1e300, 0.0, 0.0, *v] for v in w[:5]]


def _quaternions() -> list[list[float]]:
    q = pk.r2q(pk.rpy2r(0.1, 0.2, 0.3)).tolist()
    near = [[1.0 + e, 0.0, 0.0, 0.0] for e in (1e-9, 1.9e-6, 2.1e-6, -1e-5, 0.1)]
    return [q, [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0], *near]


#: name -> (function of one input, the inputs)
CASES = {
    "skew": (pk.skew, _rotvecs()),
    "skewa": (pk.skewa, _twists()),
    "vex": (pk.vex, _skew_matrices() + _rotations()),
    "vexa": (pk.vexa, _se3_matrices() + _transforms()),
    "trexp-vector": (pk.trexp, _rotvecs()),
    "trexp-twist": (pk.trexp, _twists()),
    "trexp-so3": (pk.trexp, _skew_matrices()),
    "trexp-se3": (pk.trexp, _se3_matrices()),
    "trlog-R": (pk.trlog, _rotations()),
    "trlog-T": (pk.trlog, _transforms()),
    "trlog-T-twist": (lambda T: pk.trlog(T, twist=True), _transforms()),
    "trjacl": (pk.trjacl, _rotvecs() + _twists()),
    "trjacr": (pk.trjacr, _rotvecs() + _twists()),
    "trjacl-inv": (lambda x: pk.trjacl(x, inv=True), _rotvecs() + _twists()),
    "trjacr-inv": (lambda x: pk.trjacr(x, inv=True), _rotvecs() + _twists()),
    "oa2r": (lambda o: pk.oa2r(o, [0.0, 0.0, 1.0]), _vectors()),
    "oa2tr": (lambda a: pk.oa2tr([0.0, 1.0, 0.0], a), _vectors()),
    "tr2eul": (pk.tr2eul, _rotations() + _transforms()),
    "tr2rpy": (pk.tr2rpy, _rotations()),
    "tr2rpy-unchecked": (lambda R: pk.tr2rpy(R, check=False), _rotations()),
    "r2q": (pk.r2q, _rotations() + _transforms()),
    "r2q-unchecked": (lambda R: pk.r2q(R, check=False), _rotations()),
    "tr2angvec": (lambda R: _angvec(*pk.tr2angvec(R)), _rotations()),
    "UnitQuaternion": (lambda q: pk.UnitQuaternion(q).A, _quaternions()),
    "UnitQuaternion-atol": (lambda q: pk.UnitQuaternion(q, atol=1e-3).A, _quaternions()),
    "SE3": (lambda T: pk.SE3(T).A, _transforms()),
    "SE3-atol": (lambda T: pk.SE3(T, atol=1e-6).A, _transforms()),
    "SO3": (lambda R: pk.SO3(R).A, _rotations()),
}


def _angvec(theta: object, n: np.ndarray) -> np.ndarray:
    return np.concatenate([np.asarray(theta)[..., None], n], axis=-1)


IDS = [(name, i) for name, (_, xs) in CASES.items() for i in range(len(xs))]


INDEX = r" ?\(at batch index \([^)]*\)\)|index \([^)]*\)"


def _outcome(f, x):
    try:
        return np.asarray(f(x)), None
    except (TypeError, ValueError) as e:
        # the array path names the batch index too: indices are left out of the comparison
        return None, (type(e), re.sub(INDEX, "", str(e)))


@pytest.mark.parametrize(("name", "i"), IDS, ids=[f"{n}-{i}" for n, i in IDS])
def test_single_is_the_array_path(name: str, i: int) -> None:
    f, xs = CASES[name]
    x = np.array(xs[i], dtype=np.float64)
    got, err = _outcome(f, x)
    with np.errstate(all="ignore"):
        want, want_err = _outcome(lambda b: f(b)[0], x[None])
    assert err == want_err
    if got is not None:
        assert got.shape == want.shape
        assert got.tobytes() == want.tobytes(), f"{got} != {want}"


@pytest.mark.parametrize("T", _transforms(), ids=range(len(_transforms())))
@pytest.mark.parametrize("atol", [None, 1e-3, 0.5, 1e-12])
def test_ishom_single_is_the_array_path(T: np.ndarray, atol: float | None) -> None:
    assert pk.ishom(T, atol) is bool(pk.ishom(T[None], atol)[0])


def _slerp_inputs() -> list[tuple[list[float], list[float], float]]:
    qs = _quaternions()[:4] + np.random.default_rng(5).normal(size=(3, 4)).tolist()
    qs.append([np.cos(1e-9), np.sin(1e-9), 0.0, 0.0])
    return [(a, b, t) for a in qs[:4] for b in qs for t in (0.0, 0.3, 1.0, -0.5)]


@pytest.mark.parametrize("case", _slerp_inputs(), ids=range(len(_slerp_inputs())))
def test_qslerp_single_is_the_array_path(case: tuple[list[float], list[float], float]) -> None:
    a, b, t = case
    got, err = _outcome(lambda x: pk.qslerp(x[0], x[1], t), np.array([a, b]))
    want, want_err = _outcome(lambda x: pk.qslerp(x[None, 0], x[None, 1], t)[0], np.array([a, b]))
    assert err == want_err
    if got is not None:
        assert got.tobytes() == want.tobytes(), f"{got} != {want}"
