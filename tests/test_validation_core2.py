"""Every documented error of the quaternion, angle-axis, two-vector and printing functions.

Each message must name the argument and say what was expected and what was given; batched
errors name the batch index of the first offending element.
"""

from __future__ import annotations

import re
from collections.abc import Callable

import numpy as np
import pytest

import posekit as pk

ZERO_Q = re.escape("q: expected a non-zero quaternion, got one of norm 0")
ZERO_AXIS = re.escape("v: expected a non-zero axis for a non-zero angle, got a zero vector")
PARALLEL = re.escape("o and a: expected non-parallel vectors")
I4 = np.eye(4)
Q1 = [1.0, 0.0, 0.0, 0.0]


def at(index: tuple[int, ...]) -> str:
    return re.escape(f" (at batch index {index})")


def nearly_parallel(sine: float) -> tuple[np.ndarray, np.ndarray]:
    a = np.array([0.3, -0.5, 0.8])
    a /= np.linalg.norm(a)
    p = np.cross(a, [1.0, 0.0, 0.0])
    p /= np.linalg.norm(p)
    return 2.0 * (np.sqrt(1 - sine * sine) * a + sine * p), a


def check(f: Callable[[], object], exc: type[Exception], match: str) -> None:
    with pytest.raises(exc, match=match):
        f()


# -- zero quaternions ----------------------------------------------------------------------

ZERO_QUATERNION_CASES = {
    "q2r": lambda q: pk.q2r(q),
    "q2tr": lambda q: pk.q2tr(q),
    "qinv": lambda q: pk.qinv(q),
    "qunit": lambda q: pk.qunit(q),
    "qvmul": lambda q: pk.qvmul(q, [1.0, 2.0, 3.0]),
}


@pytest.mark.parametrize("name", ZERO_QUATERNION_CASES)
@pytest.mark.parametrize(
    "q", [[0, 0, 0, 0], (0.0, 0.0, 0.0, 0.0), np.zeros(4), np.zeros(4, np.float32)]
)
def test_zero_quaternion_single(name: str, q: object) -> None:
    check(lambda: ZERO_QUATERNION_CASES[name](q), ValueError, "^" + ZERO_Q + "$")


@pytest.mark.parametrize("name", ZERO_QUATERNION_CASES)
def test_zero_quaternion_in_a_batch(name: str) -> None:
    f = ZERO_QUATERNION_CASES[name]
    check(lambda: f([Q1, [0, 0, 0, 0], Q1]), ValueError, ZERO_Q + at((1,)))
    q = np.ones((2, 3, 4))
    q[1, 2] = 0.0
    q[1, 0] = -0.0
    check(lambda: f(q), ValueError, ZERO_Q + at((1, 0)))


def test_zero_quaternion_in_a_broadcast_qvmul() -> None:
    check(lambda: pk.qvmul([[1, 0, 0, 0], [0, 0, 0, 0]], np.ones((4, 1, 3))), ValueError, ZERO_Q)


# -- angle and axis ------------------------------------------------------------------------


@pytest.mark.parametrize("f", [pk.angvec2r, pk.angvec2tr])
def test_zero_axis_with_non_zero_angle(f: Callable[..., object]) -> None:
    check(lambda: f(0.1, [0, 0, 0]), ValueError, "^" + ZERO_AXIS + "$")
    check(lambda: f(-1e-300, np.zeros(3)), ValueError, "^" + ZERO_AXIS + "$")
    check(lambda: f(1, (0, 0, 0), unit="deg"), ValueError, ZERO_AXIS)
    check(lambda: f([0.0, 0.1], [0, 0, 0]), ValueError, ZERO_AXIS + at((1,)))
    check(lambda: f(0.1, [[0, 0, 1], [0, 0, 0]]), ValueError, ZERO_AXIS + at((1,)))
    check(lambda: f(np.array([0.0, 0.2]), np.zeros((2, 3))), ValueError, ZERO_AXIS + at((1,)))


# -- two vectors ---------------------------------------------------------------------------


@pytest.mark.parametrize("f", [pk.oa2r, pk.oa2tr])
def test_zero_o_or_a(f: Callable[..., object]) -> None:
    zero_o = re.escape("o: expected a non-zero vector, got a zero vector")
    zero_a = re.escape("a: expected a non-zero vector, got a zero vector")
    check(lambda: f([0, 0, 0], [0, 0, 1]), ValueError, "^" + zero_o + "$")
    check(lambda: f([0, 1, 0], (0.0, 0.0, 0.0)), ValueError, "^" + zero_a + "$")
    check(lambda: f([[0, 1, 0], [0, 0, 0]], [0, 0, 1]), ValueError, zero_o + at((1,)))
    check(lambda: f([0, 1, 0], [[0, 0, 1], [0, 0, 0]]), ValueError, zero_a + at((1,)))


@pytest.mark.parametrize("f", [pk.oa2r, pk.oa2tr])
@pytest.mark.parametrize("sine", [0.0, 1e-15, 1e-12, 1e-11])
def test_parallel_o_and_a(f: Callable[..., object], sine: float) -> None:
    o, a = nearly_parallel(sine)
    check(lambda: f(o, a), ValueError, PARALLEL + ".*1e-10 rad$")
    check(lambda: f(-o, a), ValueError, PARALLEL)
    check(
        lambda: f(np.stack([[0.0, 1.0, 0.0], o]), np.stack([[0, 0, 1], a])),
        ValueError,
        PARALLEL + ".*" + at((1,)),
    )


def test_exactly_parallel_integer_vectors() -> None:
    check(lambda: pk.oa2r([0, 0, 2], [0, 0, 1]), ValueError, PARALLEL)
    check(lambda: pk.oa2r([1, 2, 3], [-2, -4, -6]), ValueError, PARALLEL)


@pytest.mark.parametrize("sine", [1e-9, 1e-6])
def test_nearly_parallel_above_the_tolerance_is_accepted(sine: float) -> None:
    o, a = nearly_parallel(sine)
    assert pk.oa2r(o, a).shape == (3, 3)


# -- shapes --------------------------------------------------------------------------------


def shape_msg(name: str, expected: str, got: str) -> str:
    return "^" + re.escape(f"{name}: expected shape {expected}, got shape {got}") + "$"


Q_FUNCS: dict[str, Callable[[object], object]] = {
    "q2r": pk.q2r,
    "q2tr": pk.q2tr,
    "qconj": pk.qconj,
    "qinv": pk.qinv,
    "qnorm": pk.qnorm,
    "qunit": pk.qunit,
    "q2xyzw": pk.q2xyzw,
    "xyzw2q": pk.xyzw2q,
    "qvmul": lambda q: pk.qvmul(q, [1, 2, 3]),
}


@pytest.mark.parametrize("name", Q_FUNCS)
@pytest.mark.parametrize(
    ("q", "got"),
    [([1, 0, 0], "(3,)"), (np.ones((2, 5)), "(2, 5)"), (1.0, "()"), (np.ones((4, 1)), "(4, 1)")],
)
def test_quaternion_wrong_trailing_shape(name: str, q: object, got: str) -> None:
    check(lambda: Q_FUNCS[name](q), ValueError, shape_msg("q", "(..., 4)", got))


def test_qqmul_wrong_shapes_name_the_argument() -> None:
    check(lambda: pk.qqmul([1, 0, 0], Q1), ValueError, shape_msg("q1", "(..., 4)", "(3,)"))
    check(lambda: pk.qqmul(Q1, np.ones(5)), ValueError, shape_msg("q2", "(..., 4)", "(5,)"))


def test_vector_wrong_trailing_shape() -> None:
    check(lambda: pk.qvmul(Q1, [1, 0, 0, 0]), ValueError, shape_msg("v", "(..., 3)", "(4,)"))
    cols = shape_msg("v", "(..., 3)", "(3, 2); points are rows: pass v.T")
    check(lambda: pk.qvmul(Q1, np.ones((3, 2))), ValueError, cols)
    check(lambda: pk.angvec2r(0.1, [0, 0, 1, 0]), ValueError, shape_msg("v", "(..., 3)", "(4,)"))
    check(lambda: pk.angvec2tr(0.1, [0, 1]), ValueError, shape_msg("v", "(..., 3)", "(2,)"))
    check(lambda: pk.oa2r([0, 1], [0, 0, 1]), ValueError, shape_msg("o", "(..., 3)", "(2,)"))
    check(lambda: pk.oa2tr([0, 1, 0], np.ones(4)), ValueError, shape_msg("a", "(..., 3)", "(4,)"))


@pytest.mark.parametrize("f", [pk.r2q, pk.tr2angvec])
@pytest.mark.parametrize(
    ("R", "got"), [(np.eye(2), "(2, 2)"), (np.ones((3, 4)), "(3, 4)"), (np.ones(9), "(9,)")]
)
def test_matrix_wrong_shape(f: Callable[[object], object], R: object, got: str) -> None:
    check(lambda: f(R), ValueError, shape_msg("R", "(..., 3, 3) or (..., 4, 4)", got))


def test_trprint_wrong_shape() -> None:
    msg = "T: expected shape (..., 4, 4) or (..., 3, 3), got shape "
    check(lambda: pk.trprint(np.eye(2), file=None), ValueError, re.escape(msg + "(2, 2)"))
    check(lambda: pk.trprint(np.ones(3), file=None), ValueError, re.escape(msg + "(3,)"))
    check(lambda: pk.trprint(np.ones((3, 4)), file=None), ValueError, re.escape(msg + "(3, 4)"))


# -- non-numeric, NaN and infinity ---------------------------------------------------------

NON_NUMERIC = [
    ("abcd", "strings"),
    (["1", 0, 0, 0], "strings"),
    ([True, False, False, False], "booleans"),
    ([1j, 0, 0, 0], "complex numbers"),
    (None, "NoneType"),
    ([[1, 0, 0, 0], [1, 0]], "cannot read"),
]


@pytest.mark.parametrize("name", Q_FUNCS)
@pytest.mark.parametrize(("q", "what"), NON_NUMERIC)
def test_quaternion_non_numeric(name: str, q: object, what: str) -> None:
    check(lambda: Q_FUNCS[name](q), TypeError, r"^q: expected real numbers, got .*" + what)


def test_other_arguments_non_numeric() -> None:
    real = r"expected real numbers, got "
    check(lambda: pk.qqmul(Q1, "abcd"), TypeError, "^q2: " + real + "strings")
    check(lambda: pk.qqmul([True] * 4, Q1), TypeError, "^q1: " + real + "booleans")
    check(lambda: pk.qvmul(Q1, ["x", "y", "z"]), TypeError, "^v: " + real + "strings")
    check(lambda: pk.r2q("R"), TypeError, "^R: " + real + "strings")
    check(lambda: pk.r2q(np.eye(3, dtype=bool)), TypeError, "^R: " + real + "booleans")
    check(lambda: pk.tr2angvec(np.eye(3) * 1j), TypeError, "^R: " + real + "complex")
    check(lambda: pk.angvec2r("a", [0, 0, 1]), TypeError, "^theta: " + real + "strings")
    check(lambda: pk.angvec2r(0.1, "abc"), TypeError, "^v: " + real + "strings")
    check(lambda: pk.angvec2r(True, [0, 0, 1]), TypeError, "^theta: " + real + "booleans")
    check(lambda: pk.oa2r("abc", [0, 0, 1]), TypeError, "^o: " + real + "strings")
    check(lambda: pk.oa2tr([0, 1, 0], [None, 0, 1]), TypeError, "^a: " + real)
    check(lambda: pk.trprint("T", file=None), TypeError, "^T: " + real + "strings")


FINITE = re.escape("expected finite numbers, got NaN or infinity")


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite(bad: float) -> None:
    q = [1.0, 0.0, bad, 0.0]
    for name, f in Q_FUNCS.items():
        check(lambda f=f: f(q), ValueError, "^q: " + FINITE + re.escape(" at index (2,)"))
        check(lambda f=f: f([Q1, q]), ValueError, "^q: " + FINITE + re.escape(" at index (1, 2)"))
        assert name
    check(lambda: pk.qqmul(Q1, q), ValueError, "^q2: " + FINITE)
    check(lambda: pk.qvmul(Q1, [1.0, bad, 0.0]), ValueError, "^v: " + FINITE)
    R = np.eye(3)
    R[1, 2] = bad
    check(lambda: pk.r2q(R), ValueError, "^R: " + FINITE + re.escape(" at index (1, 2)"))
    check(lambda: pk.tr2angvec(R), ValueError, "^R: " + FINITE)
    check(lambda: pk.tr2angvec(np.stack([np.eye(3), R])), ValueError, "^R: " + FINITE)
    check(lambda: pk.angvec2r(bad, [0, 0, 1]), ValueError, "^theta: " + FINITE)
    check(lambda: pk.angvec2tr([0.0, bad], [0, 0, 1]), ValueError, "^theta: " + FINITE)
    check(lambda: pk.angvec2r(0.1, [0, bad, 1]), ValueError, "^v: " + FINITE)
    check(lambda: pk.oa2r([0, bad, 0], [0, 0, 1]), ValueError, "^o: " + FINITE)
    check(lambda: pk.oa2tr([0, 1, 0], [0, 0, bad]), ValueError, "^a: " + FINITE)
    T = np.eye(4)
    T[0, 3] = bad
    check(
        lambda: pk.trprint(T, file=None),
        ValueError,
        "^T: " + FINITE + re.escape(" at index (0, 3)"),
    )


# -- batches that do not broadcast ---------------------------------------------------------


@pytest.mark.parametrize(
    ("f", "x", "y", "names", "shapes"),
    [
        (pk.qqmul, np.ones((2, 4)), np.ones((3, 4)), ("q1", "q2"), ("(2,)", "(3,)")),
        (pk.qvmul, np.ones((2, 4)), np.ones((3, 3)), ("q", "v"), ("(2,)", "(3,)")),
        (pk.qvmul, np.ones((2, 1, 4)), np.ones((3, 3, 3)), ("q", "v"), ("(2, 1)", "(3, 3)")),
        (pk.angvec2r, [1.0, 2.0], np.ones((3, 3)), ("theta", "v"), ("(2,)", "(3,)")),
        (pk.angvec2tr, np.ones((2, 2)), np.ones((3, 3)), ("theta", "v"), ("(2, 2)", "(3,)")),
        (pk.oa2r, np.ones((2, 3)), np.ones((3, 3)), ("o", "a"), ("(2,)", "(3,)")),
        (pk.oa2tr, np.ones((4, 2, 3)), np.ones((3, 3)), ("o", "a"), ("(4, 2)", "(3,)")),
    ],
    ids=["qqmul", "qvmul", "qvmul-2d", "angvec2r", "angvec2tr", "oa2r", "oa2tr"],
)
def test_batches_that_do_not_broadcast(
    f: Callable[[object, object], object],
    x: object,
    y: object,
    names: tuple[str, str],
    shapes: tuple[str, str],
) -> None:
    expected = f"{names[0]} and {names[1]}: batch shapes {shapes[0]} and {shapes[1]}"
    check(lambda: f(x, y), ValueError, "^" + re.escape(expected + " do not broadcast") + "$")


# -- units, orient and fmt -----------------------------------------------------------------

UNIT_MSG = "^unit: expected 'rad' or 'deg', got "


@pytest.mark.parametrize("unit", ["grad", "degrees", "RAD", "", None, 1])
def test_unknown_unit(unit: object) -> None:
    expected = UNIT_MSG + re.escape(repr(unit)) + "$"
    check(lambda: pk.angvec2r(1.0, [0, 0, 1], unit=unit), ValueError, expected)  # type: ignore[arg-type]
    check(lambda: pk.angvec2tr(1.0, [0, 0, 1], unit=unit), ValueError, expected)  # type: ignore[arg-type]
    check(lambda: pk.tr2angvec(np.eye(3), unit=unit), ValueError, expected)  # type: ignore[arg-type]
    check(lambda: pk.trprint(I4, unit=unit, file=None), ValueError, expected)  # type: ignore[arg-type]


@pytest.mark.parametrize("orient", ["xyz", "rpy", "RPY/XYZ", "euler", "quaternion", "", None])
def test_unknown_orient(orient: object) -> None:
    expected = (
        "^orient: expected one of 'rpy/xyz', 'rpy/zyx', 'eul', 'angvec', 'quat', got "
        + re.escape(repr(orient))
        + "$"
    )
    check(lambda: pk.trprint(I4, orient=orient, file=None), ValueError, expected)  # type: ignore[arg-type]


@pytest.mark.parametrize("fmt", ["{:d}", "{}{}", "{x}", "{:.4q}", "{", "{0[1]}", "{0.foo}"])
def test_bad_fmt(fmt: str) -> None:
    expected = "^" + re.escape(f"fmt: expected a format string such as '{{:.4g}}', got {fmt!r}")
    check(lambda: pk.trprint(I4, fmt=fmt, file=None), ValueError, expected)


@pytest.mark.parametrize("fmt", [4, None, b"{:.4g}"])
def test_fmt_not_a_string(fmt: object) -> None:
    expected = "^" + re.escape(f"fmt: expected a format string such as '{{:.4g}}', got {fmt!r}")
    check(lambda: pk.trprint(I4, fmt=fmt, file=None), TypeError, expected)  # type: ignore[arg-type]
