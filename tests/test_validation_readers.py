"""Readers of rotations refuse what is not one; the validity tolerance; predicates answer.

The readers (r2q, tr2eul, tr2rpy, tr2euler, tr2angvec, trlog and trprint, which prints
through them) raise a ValueError naming the argument, the size of the violation and the
batch index for a reflection or a matrix off orthonormal by more than ``atol``;
``check=False`` skips the test. The predicates isrot and ishom answer False for anything
that is not a stack of matrices of numbers.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import posekit as pk
from posekit import SO3, UnitQuaternion
from posekit._checks import poses
from posekit.core._ops import BLOCK
from strategies import adversarial_rotations, hom, rotations


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20251215)


R0 = pk.rotx(0.3) @ pk.roty(-1.1) @ pk.rotz(2.0)
T0 = pk.transl(1.0, -2.0, 0.5) @ pk.r2t(R0)

READERS: dict[str, tuple[Callable[..., Any], str]] = {
    "r2q": (pk.r2q, "R"),
    "tr2eul": (pk.tr2eul, "R"),
    "tr2eul-flip": (lambda R, **k: pk.tr2eul(R, flip=True, **k), "R"),
    "tr2eul-deg": (lambda R, **k: pk.tr2eul(R, unit="deg", **k), "R"),
    "tr2rpy": (pk.tr2rpy, "R"),
    "tr2rpy-zyx": (lambda R, **k: pk.tr2rpy(R, order="zyx", **k), "R"),
    "tr2euler": (lambda R, **k: pk.tr2euler(R, "ZYX", **k), "R"),
    "tr2euler-zxz": (lambda R, **k: pk.tr2euler(R, "zxz", **k), "R"),
    "tr2angvec": (pk.tr2angvec, "R"),
    "tr2angvec-deg": (lambda R, **k: pk.tr2angvec(R, unit="deg", **k), "R"),
    "trlog": (pk.trlog, "T"),
    "trlog-twist": (lambda R, **k: pk.trlog(R, twist=True, **k), "T"),
    "trprint": (lambda R, **k: pk.trprint(R, file=None, **k), "T"),
}

# (matrix, max |RᵀR - I|, det R) in the message's format
NOT_ROTATIONS = {
    "reflection": (np.diag([1.0, 1.0, -1.0]), "0", "-1"),
    "swap": (np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), "0", "-1"),
    "ones": (np.ones((3, 3)), "3", "0"),
    "zeros": (np.zeros((3, 3)), "1", "0"),
    "scaled": (2.0 * R0, "3", "8"),
    "stretched": (R0 @ np.diag([1.0, 1.0, 1.001]), "0.002", "1.001"),
}


def _message(name: str, err: str, det: str, where: str = "") -> str:
    head = re.escape(f"{name}: expected a ")
    return (
        rf"^{head}.*\(\|RᵀR - I\| <= [0-9.e-]+ elementwise, det R > 0\), got max "
        rf"\|RᵀR - I\| = {re.escape(err)} and det R = {re.escape(det)}.*{re.escape(where)}$"
    )


def _as(form: str, R: np.ndarray) -> object:
    if form == "float32":
        return R.astype(np.float32)
    if form == "list":
        return R.tolist()
    if form == "4x4":
        return hom(R, (1.0, 2.0, 3.0))
    return R


@pytest.mark.parametrize("reader", READERS)
def test_readers_refuse_a_single_non_rotation(reader: str) -> None:
    f, name = READERS[reader]
    for R, err, det in NOT_ROTATIONS.values():
        for form in ("float64", "float32", "list", "4x4"):
            with pytest.raises(ValueError, match=_message(name, err, det)):
                f(_as(form, R))


@pytest.mark.parametrize("reader", READERS)
def test_reflection_message_says_reflection(reader: str) -> None:
    f, _ = READERS[reader]
    with pytest.raises(ValueError, match=r"\(a reflection, not a rotation\)$"):
        f(np.diag([-1.0, 1.0, 1.0]))
    with pytest.raises(ValueError, match=r"^\w: expected a rigid transform with a rotation part"):
        f(hom(np.diag([-1.0, 1.0, 1.0])))


@pytest.mark.parametrize("reader", READERS)
@pytest.mark.parametrize(
    ("shape", "index"),
    [((5,), (3,)), ((2, 3), (1, 2)), ((2 * BLOCK + 5,), (2 * BLOCK + 3,)), ((BLOCK + 1,), (0,))],
)
def test_readers_name_the_batch_index(
    reader: str, shape: tuple[int, ...], index: tuple[int, ...], rng: np.random.Generator
) -> None:
    """Also on the blocked path (more than 2 BLOCK poses), where the check runs per block."""
    f, name = READERS[reader]
    R = pk.rand_r(rng, shape)
    R[index] = np.diag([1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match=_message(name, "0", "-1", f" (at batch index {index})")):
        f(R)


@pytest.mark.parametrize("reader", READERS)
def test_check_false_skips_the_test(reader: str) -> None:
    f, _ = READERS[reader]
    for bad, (R, _, _) in NOT_ROTATIONS.items():
        if bad == "zeros" and reader.startswith(("r2q", "tr2angvec", "trlog")):
            continue  # Shepperd's method divides by |K column| = 0: no number to return
        f(R, check=False)
        f(np.stack([R0, R]), check=False)


def test_check_false_keeps_the_old_results() -> None:
    """What the readers returned before the check: r2q(diag(1, 1, -1)) = (1, 0, 0, 0)."""
    np.testing.assert_array_equal(pk.r2q(np.diag([1.0, 1.0, -1.0]), check=False), [1, 0, 0, 0])
    np.testing.assert_array_equal(pk.trlog(np.ones((3, 3)), check=False), np.zeros((3, 3)))


@pytest.mark.parametrize("reader", READERS)
def test_check_does_not_change_the_result(reader: str, rng: np.random.Generator) -> None:
    f, _ = READERS[reader]
    for R in (R0, T0, pk.rand_r(rng, 7), pk.rand_tr(rng, (2, 3)), pk.rand_r(rng, 2 * BLOCK + 1)):
        a, b = f(R), f(R, check=False)
        if isinstance(a, str):
            assert a == b
        elif isinstance(a, tuple):
            for x, y in zip(a, b, strict=True):
                np.testing.assert_array_equal(x, y)
        else:
            np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("reader", READERS)
def test_readers_atol(reader: str) -> None:
    f, name = READERS[reader]
    R = R0 @ np.diag([1.0, 1.0, 1.0 + 5e-4])  # |RᵀR - I| = 1e-3
    for x in (R, R.astype(np.float32), np.stack([R0, R])):
        with pytest.raises(ValueError, match=rf"^{name}: expected .* got max \|RᵀR - I\| = 0\.001"):
            f(x)
        f(x, atol=2e-3)
        f(x, atol=np.float64(2e-3))
        f(x, atol=1)
        with pytest.raises(ValueError, match=rf"^{name}: .*<= 0\.0005 elementwise"):
            f(x, atol=5e-4)


@pytest.mark.parametrize("reader", READERS)
def test_check_must_be_a_bool(reader: str) -> None:
    f, _ = READERS[reader]
    for R in (R0, T0, np.stack([R0, R0])):
        for check in ("yes", 1, 0, None, 1.0, np.array([True])):
            with pytest.raises(TypeError, match=r"^check: expected True or False, got "):
                f(R, check=check)
        f(R, check=np.True_)
        f(R, check=np.False_)


@pytest.mark.parametrize("twist", [False, True])
def test_trlog_refuses_a_bad_bottom_row(twist: bool) -> None:
    T = T0.copy()
    T[3, 0] = 1e-3
    for check in (True, np.True_):
        with pytest.raises(ValueError, match=r"^T: expected a rigid transform with bottom row "):
            pk.trlog(T, twist, check=check)
    msg = r"got \(0\.001, 0, 0, 1\) \(at batch index \(1,\)\)$"
    with pytest.raises(ValueError, match=msg):
        pk.trlog(np.stack([T0, T]), twist)
    pk.trlog(T, twist, atol=1e-2)
    np.testing.assert_array_equal(pk.trlog(T, twist, check=False), pk.trlog(T0, twist))


def test_trprint_refuses_a_bad_bottom_row() -> None:
    T = T0.copy()
    T[3, 3] = 2.0
    with pytest.raises(ValueError, match=r"^T: expected a rigid transform with bottom row"):
        pk.trprint(T, file=None)
    assert pk.trprint(T, file=None, check=False) == pk.trprint(T0, file=None)


# -- the tolerance: printouts pass, what is not a rotation does not -------------------------

ALL_READERS = [f for f, _ in READERS.values()]


def _accepted_everywhere(R: np.ndarray) -> None:
    assert np.all(pk.isrot(R))
    for f in ALL_READERS:
        f(R[..., :50, :, :] if f is ALL_READERS[-1] and R.ndim > 2 else R)  # trprint: a few
    SO3(R)
    UnitQuaternion(R)


@given(rotations())
def test_six_decimal_printouts_are_rotations(R: np.ndarray) -> None:
    _accepted_everywhere(np.round(R, 6))


@given(adversarial_rotations())
def test_six_decimal_printouts_of_adversarial_rotations(R: np.ndarray) -> None:
    _accepted_everywhere(np.round(R, 6))


def test_many_six_digit_printouts_are_rotations() -> None:
    """At 1e-6 a quarter of these would be refused: rounding to 6 decimals moves RᵀR by up to
    2 sqrt(3) 5e-7."""
    R = pk.rand_r(20251215, 20_000)
    for printed in (np.round(R, 6), np.array([float(f"{x:.5e}") for x in R.ravel()])):
        printed = printed.reshape(R.shape)
        err, _ = poses.rotation_error(printed)
        assert float(err.max()) > 1.5e-6  # near the worst case
        assert float(np.mean(err > 1e-6)) > 0.15
        _accepted_everywhere(printed)


def test_kitti_style_pose_lines_are_transforms() -> None:
    """12 numbers a line, ``%e`` (7 significant digits), as KITTI's ground-truth files."""
    T = pk.rand_tr(7, 500, trange=(-100.0, 100.0))
    text = "\n".join(" ".join(f"{x:e}" for x in row) for row in T[:, :3, :].reshape(-1, 12))
    assert text.startswith(" ".join(f"{x:e}" for x in T[0, :3, :].ravel()))
    rows = np.loadtxt(text.splitlines()).reshape(-1, 3, 4)
    read = np.zeros((len(rows), 4, 4))
    read[:, :3, :] = rows
    read[:, 3, 3] = 1.0
    assert np.all(pk.ishom(read))
    for f in ALL_READERS:
        f(read)
    line = "1.000000e+00 9.043680e-12 2.326809e-11 1.110223e-16 9.043683e-12 1.000000e+00 "
    line += "2.392370e-10 2.220446e-16 2.326810e-11 2.392370e-10 9.999999e-01 -2.220446e-16"
    first = np.vstack([np.array(line.split(), dtype=float).reshape(3, 4), [0, 0, 0, 1]])
    np.testing.assert_allclose(pk.trlog(first, twist=True), 0.0, atol=1e-6)


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_a_matrix_1e3_off_is_refused(dtype: type, rng: np.random.Generator) -> None:
    R = pk.rand_r(rng, 100)
    S = rng.normal(size=(100, 3, 3))
    off = (R @ (np.eye(3) + 5e-4 * (S + np.swapaxes(S, -1, -2)) / 2)).astype(dtype)
    err, _ = poses.rotation_error(off)
    assert float(err.min()) > 1e-4
    assert not np.any(pk.isrot(off))
    for f, name in READERS.values():
        with pytest.raises(ValueError, match=rf"^{name}: expected "):
            f(off)
    with pytest.raises(ValueError, match=r"^R: expected a rotation matrix"):
        SO3(off)


def test_default_tolerances() -> None:
    rot = poses
    assert rot.default_atol(np.zeros(3), None) == 2e-6
    assert rot.default_atol(np.zeros(3, np.float32), None) == 1e-4
    assert rot.close_atol(np.zeros(3), None) == 1e-10
    assert rot.close_atol(np.zeros(3, np.float32), None) == 1e-5
    assert rot.default_atol(np.zeros(3), 0.5) == rot.close_atol(np.zeros(3), 0.5) == 0.5
    a = SO3.Rx(0.3)
    assert a.isclose(SO3.Rx(0.3 + 1e-11))
    assert not a.isclose(SO3.Rx(0.3 + 1e-9))


# -- predicates answer ----------------------------------------------------------------------

NOT_MATRICES = {
    "vector": [1.0, 2.0, 3.0],
    "scalar": 1.0,
    "3x4": np.zeros((3, 4)),
    "2x3x2": np.zeros((2, 3, 2)),
    "string": "R",
    "strings": [["a"] * 3] * 3,
    "none": None,
    "object": object(),
    "ragged": [[1.0], [1.0, 2.0]],
    "complex": np.eye(3) + 0j,
    "bool": np.eye(3, dtype=bool),
    "masked": np.ma.masked_array(np.eye(3), mask=np.eye(3)),
    "huge int": [[10**400, 0, 0], [0, 1, 0], [0, 0, 1]],
}


@pytest.mark.parametrize("x", NOT_MATRICES.values(), ids=NOT_MATRICES.keys())
def test_predicates_answer_false_for_non_matrices(x: object) -> None:
    assert pk.isrot(x) is False
    assert pk.ishom(x) is False
    assert pk.ishom(np.eye(3)) is False
    assert pk.isrot(np.eye(4)) is False


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_predicates_answer_false_for_non_finite(value: float) -> None:
    R, T = R0.copy(), T0.copy()
    R[1, 2] = T[0, 3] = value
    assert pk.isrot(R) is False
    assert pk.ishom(T) is False
    np.testing.assert_array_equal(pk.isrot(np.stack([R0, R])), [True, False])
    np.testing.assert_array_equal(pk.isrot(np.stack([R0, R]).astype(np.float32)), [True, False])
    np.testing.assert_array_equal(pk.ishom(np.stack([T, T0])), [False, True])


@pytest.mark.parametrize("x", [R0, T0, "R", np.zeros(3)], ids=["R", "T", "string", "vector"])
@pytest.mark.parametrize(
    ("atol", "error"),
    [("x", TypeError), (np.array([1e-6]), TypeError), (-1.0, ValueError), (np.nan, ValueError)],
)
def test_predicates_still_refuse_a_bad_atol(x: object, atol: object, error: type) -> None:
    with pytest.raises(error, match=r"^atol: expected a non-negative number"):
        pk.isrot(x, atol=atol)
    with pytest.raises(error, match=r"^atol: expected a non-negative number"):
        pk.ishom(x, atol=atol)


def test_conversions_stay_strict() -> None:
    with pytest.raises(ValueError, match=r"^R: expected shape"):
        pk.r2q(np.zeros(3))
    with pytest.raises(TypeError, match=r"^R: expected real numbers"):
        pk.tr2eul("R")


# -- functions built on the readers -------------------------------------------------------

BUILT_ON: dict[str, tuple[Callable[[np.ndarray], Any], str]] = {
    "trinterp-T": (lambda T: pk.trinterp(T, 0.5), "T"),
    "trinterp-T-batch": (lambda T: pk.trinterp(T, [0.2, 0.5]), "T"),
    "trinterp-T0": (lambda T: pk.trinterp(T, np.eye(len(T)), 0.5), "T0"),
    "trinterp-T1": (lambda T: pk.trinterp(np.eye(len(T)), T, 0.5), "T1"),
    "trinterp-T1-batch": (lambda T: pk.trinterp(np.eye(len(T)), T, [0.0, 1.0]), "T1"),
    "trmean": (lambda T: pk.trmean(np.stack([np.eye(len(T)), T])), "T"),
    "angdist-A": (lambda T: pk.angdist(T, np.eye(len(T))), "A"),
    "angdist-B": (lambda T: pk.angdist(np.eye(3), T), "B"),
}


@pytest.mark.parametrize("name", BUILT_ON)
def test_functions_built_on_readers_refuse_non_rotations(name: str) -> None:
    """Interpolation, averages and distances name their own argument (also on trinterp's
    single-pose fast path, and at s = 0 and 1, which return an input)."""
    f, arg = BUILT_ON[name]
    for R, err, det in NOT_ROTATIONS.values():
        for x in (R, hom(R)):
            with pytest.raises(ValueError, match=_message(arg, err, det)):
                f(x)
    f(np.round(R0, 6))
    f(np.round(T0, 6))


@pytest.mark.parametrize("name", [k for k in BUILT_ON if not k.startswith("angdist")])
def test_functions_built_on_readers_refuse_a_bad_bottom_row(name: str) -> None:
    f, arg = BUILT_ON[name]
    T = T0.copy()
    T[3, 1] = 1e-3
    with pytest.raises(ValueError, match=rf"^{arg}: expected a rigid transform with bottom row"):
        f(T)


@given(
    rotations(),
    st.floats(-10.0, -1.0),
    st.integers(0, 2**32 - 1),
    st.sampled_from([np.float64, np.float32]),
)
def test_readers_refuse_exactly_what_isrot_refuses(
    R: np.ndarray, log_eps: float, seed: int, dtype: type
) -> None:
    """One test everywhere: a perturbed rotation is read iff isrot says it is one (also
    near the tolerance, and with the sign flipped: a reflection)."""
    noise = np.random.default_rng(seed).normal(size=(3, 3))
    for M in (R + 10.0**log_eps * noise, -(R + 10.0**log_eps * noise)):
        M = M.astype(dtype)
        ok = pk.isrot(M)
        assert ok == bool(pk.isrot(M[None])[0])
        for f, name in READERS.values():
            if ok:
                f(M)
                f(M[None])
            else:
                with pytest.raises(ValueError, match=rf"^{name}: expected "):
                    f(M)
                with pytest.raises(ValueError, match=r"\(at batch index \(0,\)\)$"):
                    f(M[None])
