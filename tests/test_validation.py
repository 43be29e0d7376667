"""Every documented error of rotations, transforms, euler and rpy, naming the argument."""

import numpy as np
import pytest

import posekit as pk

NAN, INF = float("nan"), float("inf")
R0 = pk.rotx(0.3)
T0 = pk.transl(1.0, 2.0, 3.0) @ pk.trotz(0.4)

ELEMENTARY = [pk.rotx, pk.roty, pk.rotz, pk.trotx, pk.troty, pk.trotz]
ELEMENTARY_IDS = ["rotx", "roty", "rotz", "trotx", "troty", "trotz"]


# -- element types: not real numbers ------------------------------------------------------

NOT_REAL = [
    ("a", "strings"),
    (["a"], "strings"),
    (b"a", "bytes"),
    (1j, "complex numbers"),
    (np.array([1.0 + 0j]), "complex numbers"),
    (True, "booleans"),
    (np.array([True, False]), "booleans"),
    (None, "dtype object"),
    (object(), "dtype object"),
    ([[1.0], [1.0, 2.0]], "cannot read"),
]
NOT_REAL_IDS = ["str", "str-list", "bytes", "complex", "complex-array", "bool", "bool-array",
                "none", "object", "ragged"]  # fmt: skip


@pytest.mark.parametrize("f", ELEMENTARY, ids=ELEMENTARY_IDS)
@pytest.mark.parametrize(("value", "what"), NOT_REAL, ids=NOT_REAL_IDS)
def test_elementary_rejects_non_real(f, value, what):
    with pytest.raises(TypeError, match=rf"^theta: expected real numbers, got .*{what}"):
        f(value)


@pytest.mark.parametrize(
    ("f", "name"),
    [
        (lambda v: pk.eul2r(v, 0.0, 0.0), "phi"),
        (lambda v: pk.eul2r(0.0, v, 0.0), "theta"),
        (lambda v: pk.eul2r(0.0, 0.0, v), "psi"),
        (lambda v: pk.rpy2r(v, 0.0, 0.0), "roll"),
        (lambda v: pk.rpy2r(0.0, v, 0.0, order="zyx"), "pitch"),
        (lambda v: pk.rpy2r(0.0, 0.0, v), "yaw"),
        (lambda v: pk.euler2r("ZYX", v, 0.0, 0.0), "a"),
        (lambda v: pk.euler2r("zxz", 0.0, v, 0.0), "b"),
        (lambda v: pk.euler2tr("XYZ", 0.0, 0.0, v), "c"),
        (lambda v: pk.transl(v, 0.0, 0.0), "x"),
        (lambda v: pk.transl(0.0, v, 0.0), "y"),
        (lambda v: pk.transl(0.0, 0.0, v), "z"),
        (pk.skew, "v"),
        (pk.vex, "S"),
        (pk.skewa, "x"),
        (pk.vexa, "X"),
        (pk.trnorm, "R"),
        (pk.tr2eul, "R"),
        (pk.tr2rpy, "R"),
        (lambda v: pk.tr2euler(v, "ZYX"), "R"),
        (pk.r2t, "R"),
        (pk.t2r, "T"),
        (pk.tr2rt, "T"),
        (pk.trinv, "T"),
        (lambda v: pk.homtrans(v, [0.0, 0.0, 0.0]), "T"),
        (lambda v: pk.homtrans(T0, v), "points"),
        (lambda v: pk.rt2tr(v, [0.0, 0.0, 0.0]), "R"),
        (lambda v: pk.rt2tr(R0, v), "t"),
    ],
    ids=lambda x: x if isinstance(x, str) else "",
)
@pytest.mark.parametrize(("value", "what"), NOT_REAL[:8], ids=NOT_REAL_IDS[:8])
def test_every_function_rejects_non_real(f, name, value, what):
    with pytest.raises(TypeError, match=rf"^{name}: expected real numbers, got .*{what}"):
        f(value)


def test_angle_array_of_strings_is_named_angles():
    with pytest.raises(TypeError, match=r"^angles: expected real numbers, got strings"):
        pk.eul2r(["a", "b", "c"])


# -- NaN and infinity ---------------------------------------------------------------------


@pytest.mark.parametrize("f", ELEMENTARY, ids=ELEMENTARY_IDS)
@pytest.mark.parametrize("value", [NAN, INF, -INF, np.float32("nan"), np.array([0.0, NAN]), [INF]])
def test_elementary_rejects_non_finite(f, value):
    with pytest.raises(ValueError, match=r"^theta: expected (a )?finite number"):
        f(value)


@pytest.mark.parametrize("f", ELEMENTARY, ids=ELEMENTARY_IDS)
def test_elementary_rejects_non_finite_in_degrees(f):
    with pytest.raises(ValueError, match=r"^theta: expected (a )?finite number"):
        f(INF, unit="deg")


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: pk.eul2r(NAN, 0, 0), "phi"),
        (lambda: pk.eul2r(0, INF, 0), "theta"),
        (lambda: pk.eul2r(0.0, 0.0, np.array([0.0, NAN])), "psi"),
        (lambda: pk.eul2r([0.0, NAN, 0.0]), "angles"),
        (lambda: pk.eul2r(np.array([0.0, NAN, 0.0])), "angles"),
        (lambda: pk.eul2tr(NAN, 0, 0), "phi"),
        (lambda: pk.rpy2r(NAN, 0, 0), "roll"),
        (lambda: pk.rpy2r(0, -INF, 0), "pitch"),
        (lambda: pk.rpy2tr(0, 0, NAN, order="zyx"), "yaw"),
        (lambda: pk.rpy2r(np.array([INF, 0.0, 0.0])), "angles"),
        (lambda: pk.euler2r("XYZ", NAN, 0, 0), "a"),
        (lambda: pk.euler2r("xyx", 0, NAN, 0), "b"),
        (lambda: pk.euler2tr("ZXY", 0, 0, INF), "c"),
        (lambda: pk.transl(1, INF, 0), "y"),
        (lambda: pk.transl(NAN, 0, 0), "x"),
        (lambda: pk.transl(0.0, 0.0, np.array([NAN])), "z"),
        (lambda: pk.transl([0.0, NAN, 0.0]), "t"),
        (lambda: pk.skew([NAN, 0.0, 0.0]), "v"),
        (lambda: pk.skewa([0.0] * 5 + [INF]), "x"),
    ],
)
def test_angles_and_vectors_reject_non_finite(call, name):
    with pytest.raises(ValueError, match=rf"^{name}: expected finite numbers"):
        call()


def _with(M, idx, value):
    M = np.array(M, dtype=float)
    M[idx] = value
    return M


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: pk.tr2eul(_with(R0, (1, 2), NAN)), "R"),
        (lambda: pk.tr2eul(_with(R0, (0, 0), INF), flip=True), "R"),
        (lambda: pk.tr2eul(_with(np.stack([R0, R0]), (1, 2, 2), NAN)), "R"),
        (lambda: pk.tr2eul(_with(T0, (0, 1), NAN)), "R"),
        (lambda: pk.tr2rpy(_with(R0, (2, 0), NAN)), "R"),
        (lambda: pk.tr2euler(_with(R0, (2, 1), -INF), "yzy"), "R"),
        (lambda: pk.trnorm(_with(R0, (0, 1), NAN)), "R"),
        (lambda: pk.trnorm(_with(T0, (0, 3), NAN)), "R"),
        (lambda: pk.vex(_with(np.zeros((3, 3)), (0, 1), NAN)), "S"),
        (lambda: pk.vexa(_with(np.zeros((4, 4)), (0, 3), NAN)), "X"),
        (lambda: pk.trinv(_with(T0, (0, 3), NAN)), "T"),
        (lambda: pk.trinv(_with(T0, (3, 3), INF)), "T"),
        (lambda: pk.trinv(_with(np.stack([T0, T0]), (1, 0, 0), NAN)), "T"),
        (lambda: pk.transl(_with(T0, (0, 3), NAN)), "t"),
        (lambda: pk.t2r(_with(T0, (0, 3), NAN)), "T"),
        (lambda: pk.tr2rt(_with(T0, (1, 1), NAN)), "T"),
        (lambda: pk.r2t(_with(R0, (1, 1), NAN)), "R"),
        (lambda: pk.rt2tr(R0, [0.0, NAN, 0.0]), "t"),
        (lambda: pk.homtrans(_with(T0, (0, 3), NAN), [1.0, 2.0, 3.0]), "T"),
        (lambda: pk.homtrans(T0, [1.0, NAN, 3.0]), "points"),
    ],
)
def test_matrices_reject_non_finite(call, name):
    with pytest.raises(ValueError, match=rf"^{name}: expected finite numbers, got NaN or infinity"):
        call()


@pytest.mark.parametrize(
    "f",
    [pk.tr2eul, pk.tr2rpy, lambda T: pk.tr2euler(T, "ZYX"), lambda T: pk.tr2euler(T, "xzx")],
    ids=["tr2eul", "tr2rpy", "tr2euler-ZYX", "tr2euler-xzx"],
)
@pytest.mark.parametrize("batched", [False, True], ids=["single", "batched"])
def test_angles_of_transform_reject_non_finite_outside_rotation(f, batched):
    # A 4x4 transform with a NaN or infinite entry in its translation or bottom row is a
    # NaN input like any other: it must raise, for a single transform as for a stack.
    for idx in [(0, 3), (2, 3), (3, 0), (3, 3)]:
        for value in (NAN, INF):
            T = _with(T0, idx, value)
            with pytest.raises(ValueError, match=r"^R: expected finite numbers"):
                f(T[None] if batched else T)


# -- shapes -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: pk.skew(np.zeros(4)), r"^v: expected shape \(\.\.\., 3\), got shape \(4,\)$"),
        (lambda: pk.skew(1.0), r"^v: expected shape \(\.\.\., 3\), got shape \(\)$"),
        (lambda: pk.skew(np.zeros((3, 2))), r"^v: .*got shape \(3, 2\)$"),
        (
            lambda: pk.vex(np.zeros((3, 4))),
            r"^S: expected shape \(\.\.\., 3, 3\), got shape \(3, 4\)",
        ),
        (lambda: pk.vex(np.zeros(3)), r"^S: expected shape \(\.\.\., 3, 3\), got shape \(3,\)"),
        (lambda: pk.skewa(np.zeros(3)), r"^x: expected shape \(\.\.\., 6\), got shape \(3,\)"),
        (
            lambda: pk.vexa(np.zeros((3, 3))),
            r"^X: expected shape \(\.\.\., 4, 4\), got shape \(3, 3\)",
        ),
        (
            lambda: pk.trnorm(np.zeros(3)),
            r"^R: expected shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\), got shape \(3,\)",
        ),
        (lambda: pk.trnorm(np.zeros((2, 3))), r"^R: .*got shape \(2, 3\)"),
        (
            lambda: pk.transl(np.zeros(2)),
            r"^t: expected shape \(\.\.\., 3\) or \(\.\.\., 4, 4\), got shape \(2,\)",
        ),
        (lambda: pk.transl(np.zeros((3, 4))), r"^t: .*got shape \(3, 4\)"),
        (
            lambda: pk.r2t(np.zeros((4, 4))),
            r"^R: expected shape \(\.\.\., 3, 3\), got shape \(4, 4\)",
        ),
        (
            lambda: pk.t2r(np.zeros((3, 3))),
            r"^T: expected shape \(\.\.\., 4, 4\), got shape \(3, 3\)",
        ),
        (
            lambda: pk.tr2rt(np.zeros((3, 4))),
            r"^T: expected shape \(\.\.\., 4, 4\), got shape \(3, 4\)",
        ),
        (lambda: pk.rt2tr(np.zeros((3, 4)), np.zeros(3)), r"^R: expected shape \(\.\.\., 3, 3\)"),
        (lambda: pk.rt2tr(R0, np.zeros(4)), r"^t: expected shape \(\.\.\., 3\), got shape \(4,\)"),
        (
            lambda: pk.trinv(np.zeros((3, 3))),
            r"^T: expected shape \(\.\.\., 4, 4\), got shape \(3, 3\)",
        ),
        (lambda: pk.trinv(np.zeros(16)), r"^T: .*got shape \(16,\)"),
        (
            lambda: pk.homtrans(np.zeros((3, 4)), np.zeros(3)),
            r"^T: expected shape \(\.\.\., 4, 4\) or \(\.\.\., 3, 3\), got shape \(3, 4\)",
        ),
        (
            lambda: pk.homtrans(T0, np.zeros(4)),
            r"^points: expected shape \(\.\.\., 3\), got shape \(4,\)",
        ),
        (lambda: pk.homtrans(R0, np.zeros((5, 2))), r"^points: .*got shape \(5, 2\)"),
        (
            lambda: pk.tr2eul(np.zeros((3, 4))),
            r"^R: expected shape \(\.\.\., 3, 3\) or \(\.\.\., 4, 4\), got shape \(3, 4\)",
        ),
        (lambda: pk.tr2eul(np.zeros(9)), r"^R: .*got shape \(9,\)"),
        (lambda: pk.tr2rpy(np.zeros((2, 3, 4))), r"^R: .*got shape \(2, 3, 4\)"),
        (lambda: pk.tr2euler(np.zeros((4, 3)), "XYZ"), r"^R: .*got shape \(4, 3\)"),
        (lambda: pk.eul2r(np.zeros(4)), r"^angles: expected shape \(\.\.\., 3\), got shape \(4,\)"),
        (lambda: pk.eul2r(np.zeros((3, 2))), r"^angles: .*got shape \(3, 2\)"),
        (lambda: pk.rpy2r([0.1, 0.2]), r"^angles: .*got shape \(2,\)"),
        (lambda: pk.euler2r("ZYX", np.zeros(2)), r"^angles: .*got shape \(2,\)"),
    ],
)
def test_wrong_trailing_shape(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: pk.eul2r(np.zeros(2), np.zeros(3), 0.0),
            r"^phi, theta, psi: shapes do not broadcast: phi \(2,\), theta \(3,\), psi \(\)",
        ),
        (
            lambda: pk.rpy2r(np.zeros((2, 1)), np.zeros(3), np.zeros(4)),
            r"^roll, pitch, yaw: shapes do not broadcast",
        ),
        (
            lambda: pk.euler2r("zyz", 0.0, np.zeros(2), np.zeros(5)),
            r"^a, b, c: shapes do not broadcast",
        ),
        (lambda: pk.transl(np.zeros(2), np.zeros(3), 0.0), r"^x, y, z: shapes do not broadcast"),
        (
            lambda: pk.rt2tr(np.zeros((2, 3, 3)), np.zeros((3, 3))),
            r"^R and t: batch shapes \(2,\) and \(3,\) do not broadcast",
        ),
        (
            lambda: pk.homtrans(np.zeros((2, 4, 4)), np.zeros((3, 3))),
            r"^T and points: batch shapes \(2,\) and \(3,\) do not broadcast",
        ),
        (
            lambda: pk.homtrans(np.zeros((4, 3, 3)), np.zeros((2, 3))),
            r"^T and points: batch shapes \(4,\) and \(2,\)",
        ),
    ],
)
def test_batch_shapes_do_not_broadcast(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# -- number of angle arguments ------------------------------------------------------------


@pytest.mark.parametrize(
    ("f", "names", "what"),
    [
        (pk.eul2r, "phi, theta, psi", "angles"),
        (pk.eul2tr, "phi, theta, psi", "angles"),
        (pk.rpy2r, "roll, pitch, yaw", "angles"),
        (pk.rpy2tr, "roll, pitch, yaw", "angles"),
        (lambda *a: pk.euler2r("XYZ", *a), "a, b, c", "angles"),
        (lambda *a: pk.euler2tr("zyz", *a), "a, b, c", "angles"),
        (pk.transl, "x, y, z", "coordinates"),
    ],
)
@pytest.mark.parametrize("n", [0, 2, 4])
def test_wrong_number_of_angles(f, names, what, n):
    """The message names the arguments and what they are: transl's are not angles."""
    with pytest.raises(
        TypeError,
        match=rf"^{names}: expected three {what} \({names}\) or one .*got {n} positional",
    ):
        f(*[0.1] * n)


def test_unit_cannot_be_positional():
    with pytest.raises(TypeError, match="got 4 positional arguments"):
        pk.eul2r(10, 20, 30, "deg")


# -- unit, order and seq ------------------------------------------------------------------

BAD_UNITS = ["grad", "degrees", "DEG", "Rad", "", None, 1.0]


@pytest.mark.parametrize("unit", BAD_UNITS)
@pytest.mark.parametrize(
    "call",
    [
        lambda u: pk.rotx(0.1, unit=u),
        lambda u: pk.roty(np.zeros(2), unit=u),
        lambda u: pk.trotz(1, unit=u),
        lambda u: pk.eul2r(0.1, 0.2, 0.3, unit=u),
        lambda u: pk.eul2tr([0.1, 0.2, 0.3], unit=u),
        lambda u: pk.tr2eul(R0, unit=u),
        lambda u: pk.rpy2r(0.1, 0.2, 0.3, unit=u),
        lambda u: pk.rpy2tr(0.1, 0.2, 0.3, unit=u),
        lambda u: pk.tr2rpy(R0, unit=u),
        lambda u: pk.euler2r("ZYX", 0.1, 0.2, 0.3, unit=u),
        lambda u: pk.euler2tr("zyx", 0.1, 0.2, 0.3, unit=u),
        lambda u: pk.tr2euler(R0, "ZYX", unit=u),
    ],
)
def test_bad_unit(call, unit):
    with pytest.raises(ValueError, match=r"^unit: expected 'rad' or 'deg', got "):
        call(unit)


@pytest.mark.parametrize("order", ["xzy", "XYZ", "ZYX", "yxz", "vehicle", "", None, 3])
@pytest.mark.parametrize(
    "call",
    [
        lambda o: pk.rpy2r(0.1, 0.2, 0.3, order=o),
        lambda o: pk.rpy2tr([0.1, 0.2, 0.3], order=o),
        lambda o: pk.tr2rpy(R0, order=o),
    ],
)
def test_bad_order(call, order):
    with pytest.raises(ValueError, match=r"^order: expected one of 'xyz', 'zyx', got "):
        call(order)


BAD_SEQS = ["XYz", "xyZ", "XXY", "XYY", "zzx", "abc", "XY", "XYZX", "", "X Y", "XYW", 123, None,
            ("X", "Y", "Z"), b"XYZ"]  # fmt: skip


@pytest.mark.parametrize("seq", BAD_SEQS, ids=repr)
@pytest.mark.parametrize(
    "call",
    [
        lambda s: pk.euler2r(s, 0.1, 0.2, 0.3),
        lambda s: pk.euler2tr(s, [0.1, 0.2, 0.3]),
        lambda s: pk.tr2euler(R0, s),
    ],
)
def test_bad_seq(call, seq):
    with pytest.raises(ValueError, match=r"^seq: expected "):
        call(seq)


# -- tolerances and rank ------------------------------------------------------------------


@pytest.mark.parametrize("atol", [-1e-10, NAN])
def test_bad_atol(atol):
    with pytest.raises(ValueError, match=r"^atol: expected a non-negative number"):
        pk.isrot(R0, atol=atol)
    with pytest.raises(ValueError, match=r"^atol: expected a non-negative number"):
        pk.ishom(T0, atol=atol)


def test_trnorm_rank():
    with pytest.raises(ValueError, match=r"^R: a matrix has rank below 2"):
        pk.trnorm(np.outer([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]))


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: pk.rotx(10**400), "theta"),
        (lambda: pk.trotz(10**400, unit="deg"), "theta"),
        (lambda: pk.eul2r(10**400, 0, 0), "phi"),
        (lambda: pk.rpy2r(0, 10**400, 0), "pitch"),
        (lambda: pk.transl(10**400, 0, 0), "x"),
        (lambda: pk.angvec2r(10**400, [1, 0, 0]), "theta"),
        (lambda: pk.trinterp(np.eye(4), 10**400), "s"),
    ],
)
def test_integers_beyond_float_range_are_a_value_error(call, name):
    with pytest.raises(
        ValueError, match=rf"{name}: expected (a )?finite number.*integer too large"
    ):
        call()
