"""The notes' and the toolbox's lines run as written, and a ported script keeps its meaning:
``Quaternion(R)``, UnitQuaternion as a Quaternion, ``SE3(R)``, lists of poses, scipy and
``(s, v)`` inputs, ``interp`` steps, one-line text, and the errors that name what to do."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import posekit as pk
import posekit.quaternion as quaternion_module
from posekit import SE3, SO3, Quaternion, Twist3, UnitQuaternion

RNG = np.random.default_rng(20251215)
NS = {
    "array": np.array,
    "float32": np.float32,
    "nan": np.nan,
    "inf": np.inf,
    "SO3": SO3,
    "SE3": SE3,
    "Quaternion": Quaternion,
    "UnitQuaternion": UnitQuaternion,
    "Twist3": Twist3,
}

# -- the notes: q = Quaternion(R); q.R, q.norm, q.plot(), q.inv() ------------------------------


@pytest.mark.parametrize(
    "make",
    [
        lambda R: R,
        lambda R: R.tolist(),
        lambda R: SO3(R),
        lambda R: SE3(SO3(R), [1.0, 2.0, 3.0]),
        lambda R: Rotation.from_matrix(R),
    ],
    ids=["array", "list", "SO3", "SE3", "scipy"],
)
def test_quaternion_of_a_rotation_as_the_notes_write_it(make: object) -> None:
    R = pk.rand_r(3, (2,))
    q = Quaternion(make(R))  # type: ignore[operator]
    assert type(q) is Quaternion
    np.testing.assert_allclose(q.vec, pk.r2q(R), atol=1e-15)
    np.testing.assert_allclose(q.R, R, atol=1e-15)
    np.testing.assert_allclose(q.norm(), 1.0, atol=1e-15)
    assert np.all(q.inv().isclose(q.conj(), atol=1e-15))
    assert np.all(UnitQuaternion(q) == q.unit())


def test_quaternion_of_one_rotation_and_its_plot() -> None:
    from matplotlib.figure import Figure

    R = pk.rotz(0.3)
    q = Quaternion(R)
    assert q.shape == ()
    np.testing.assert_allclose(q.R, R, atol=1e-16)
    ax = Figure().add_subplot(projection="3d")
    assert len(q.plot(ax=ax, frame="A").frame_labels) == 1


def test_a_quaternion_off_the_unit_sphere_has_no_rotation() -> None:
    q = Quaternion([2.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"q\.R: expected a unit quaternion .* got \|q\| = 2"):
        q.R  # noqa: B018
    with pytest.raises(ValueError, match=r"q\.R: expected a unit quaternion"):
        q.plot()
    np.testing.assert_array_equal(q.unit().R, np.eye(3))


def test_quaternion_of_a_matrix_is_validated_unless_told_not_to() -> None:
    with pytest.raises(ValueError, match="R: expected a rotation matrix"):
        Quaternion(2 * np.eye(3))
    with pytest.raises(ValueError, match="R: expected finite numbers"):
        Quaternion(np.full((3, 3), np.nan))
    np.testing.assert_array_equal(Quaternion(np.diag([1.0, 1.0, 1.0001]), check=False).s, 1.0)
    # a 4x4 array stays what it always was: four quaternions (an SE3 object converts)
    assert Quaternion(np.eye(4)).shape == (4,)


def test_quaternion_and_unit_quaternion_from_scalar_and_vector() -> None:
    s, v = math.cos(0.15), [0.0, 0.0, math.sin(0.15)]
    assert UnitQuaternion(s, v) == UnitQuaternion.Rz(0.3)
    np.testing.assert_array_equal(Quaternion(1, [2, 3, 4]).vec, [1, 2, 3, 4])
    both = Quaternion([1.0, 2.0], [0.0, 0.0, 1.0])
    np.testing.assert_array_equal(both.vec, [[1, 0, 0, 1], [2, 0, 0, 1]])
    with pytest.raises(ValueError, match=r"q: expected a unit quaternion .* \|q\| = 1\.41421"):
        UnitQuaternion(1.0, [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"s and v: batch shapes \(2,\) and \(3,\)"):
        Quaternion([1.0, 2.0], np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"v: expected shape \(\.\.\., 3\)"):
        Quaternion(1.0, [1.0, 2.0])


# -- UnitQuaternion is a Quaternion ------------------------------------------------------------


def test_unit_quaternion_is_a_quaternion_that_stays_on_the_sphere() -> None:
    u, w = UnitQuaternion.Rand(3, rng=1), UnitQuaternion.Rand(3, rng=2)
    q = Quaternion(RNG.normal(size=(3, 4)))
    assert isinstance(u, Quaternion)
    np.testing.assert_allclose(u.norm(), 1.0, atol=1e-15)
    for stays in (u * w, u @ w, -u, u.conj(), u.inv(), u.unit()):
        assert type(stays) is UnitQuaternion
    for leaves in (u + w, u - w, 2 * u, u * 2.0, u * np.float32(0.5), u * q, q * u, q + u, u - q):
        assert type(leaves) is Quaternion
    np.testing.assert_array_equal((u + w).vec, u.vec + w.vec)
    np.testing.assert_array_equal((u - q).vec, u.vec - q.vec)
    np.testing.assert_array_equal((3 * u).vec, 3 * u.vec)
    np.testing.assert_array_equal((u * q).vec, pk.qqmul(u.vec, q.vec))
    np.testing.assert_array_equal((q * u).vec, pk.qqmul(q.vec, u.vec))
    np.testing.assert_array_equal(u.conj().vec, pk.qconj(u.vec))
    np.testing.assert_array_equal((-u).vec, -u.vec)


def test_unit_quaternion_to_so3_and_se3() -> None:
    u = UnitQuaternion.Rand((2, 3), rng=4)
    R = u.SO3()
    assert type(R) is SO3
    assert R.shape == (2, 3)
    np.testing.assert_array_equal(R.A, pk.q2r(u.vec))
    T = u.SE3()
    assert type(T) is SE3
    np.testing.assert_array_equal(T.A, pk.q2tr(u.vec))


def test_angle_comes_from_the_quaternions_exactly(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_matrices(q: object) -> None:
        raise AssertionError("angle went through rotation matrices")

    monkeypatch.setattr(quaternion_module, "q2r", no_matrices)
    for theta in (0.0, 1e-300, 1e-12, 1e-6, 0.3, 2.0, math.pi - 1e-6, math.pi - 1e-12, math.pi):
        a = UnitQuaternion([math.cos(0.1), 0.0, math.sin(0.1), 0.0])
        b = a * UnitQuaternion([math.cos(theta / 2), math.sin(theta / 2), 0.0, 0.0])
        got = float(a.angle(b))
        assert got == pytest.approx(theta, rel=1e-14, abs=1e-15), theta
        assert float(a.angle(-b)) == got  # blind to the sign of either quaternion
    tiny = UnitQuaternion([1.0, 1e-200, 0.0, 0.0], check=False)
    assert float(UnitQuaternion().angle(tiny)) == 2e-200
    assert float(UnitQuaternion().angle(UnitQuaternion.Rx(90, unit="deg"), unit="deg")) == (
        pytest.approx(90.0, rel=1e-15)
    )


def test_equality_and_closeness_across_the_two_classes() -> None:
    u = UnitQuaternion.Rx(0.3)
    q = Quaternion(u.vec)
    assert q == u
    assert u == q
    assert (q != u) is False
    assert (-u) == u  # one rotation
    assert Quaternion(-u) != u
    assert u != Quaternion(-u)
    assert q.isclose(u)
    assert u.isclose(q)
    assert not Quaternion(-u).isclose(u)
    assert not u.isclose(Quaternion(-u))
    assert (-u).isclose(u)
    assert (u == SO3()) is False
    with pytest.raises(TypeError, match="other: expected Quaternion, got SO3"):
        q.isclose(SO3())


def test_concatenate_and_repr_with_the_subclass() -> None:
    u, q = UnitQuaternion.Rand(2, rng=5), Quaternion([1.0, 2.0, 3.0, 4.0])
    both = Quaternion.concatenate([q, u])
    assert type(both) is Quaternion
    assert both.shape == (3,)
    np.testing.assert_array_equal(both.vec[1:], u.vec)
    assert type(UnitQuaternion.concatenate([u, u])) is UnitQuaternion
    with pytest.raises(TypeError, match=r"items\[1\]: expected UnitQuaternion, got Quaternion"):
        UnitQuaternion.concatenate([u, q])
    for x in (u, q, Quaternion(u), UnitQuaternion()):
        y = eval(repr(x), NS)
        assert type(y) is type(x)
        assert np.all(y == x)
    assert repr(Quaternion(u)).startswith("Quaternion(array(")


# -- porting a toolbox script ------------------------------------------------------------------


@pytest.mark.parametrize(
    "start",
    [SO3.Rx(0.2), SE3.Trans(1, 2, 3) * SE3.Ry(0.4), UnitQuaternion.Rz(0.5)],
    ids=lambda p: type(p).__name__,
)
def test_interp_takes_a_number_of_poses_as_n_not_as_s(start: object) -> None:
    cls = type(start)
    end = cls.Rz(1.0)  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match=r"integer 5; .* pass n=5 or s=np\.linspace\(0, 1, 5\)"):
        start.interp(end, 5)  # type: ignore[attr-defined]
    with pytest.raises(ValueError, match=r"s: expected a fraction"):
        start.interp(end, np.int64(2))  # type: ignore[attr-defined]
    steps = start.interp(end, n=5)  # type: ignore[attr-defined]
    assert steps.shape == (5,)
    assert np.all(steps == start.interp(end, np.linspace(0, 1, 5)))  # type: ignore[attr-defined]
    assert steps[0].isclose(start)
    assert steps[-1].isclose(end)
    assert start.interp(n=3).shape == (3,)  # type: ignore[attr-defined]
    assert start.interp(n=3)[2].isclose(start)  # type: ignore[attr-defined]
    assert start.interp(end, 1) == start.interp(end, 1.0)  # type: ignore[attr-defined]
    # a float outside [0, 1] extrapolates along the geodesic, as documented
    twice = start.interp(end, 2.0)  # type: ignore[attr-defined]
    gap = float(start.angle(end))  # type: ignore[attr-defined]
    assert float(start.angle(twice)) == pytest.approx(2 * gap, rel=1e-12)  # type: ignore[attr-defined]
    assert float(end.angle(twice)) == pytest.approx(gap, rel=1e-12)
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="n: expected a positive integer"):
            start.interp(end, n=bad)  # type: ignore[attr-defined]
    with pytest.raises(TypeError, match="n: expected s or n, got both"):
        start.interp(end, 0.5, n=3)  # type: ignore[attr-defined]
    with pytest.raises(TypeError, match="s: missing"):
        start.interp(end)  # type: ignore[attr-defined]


def test_se3_of_a_rotation_is_the_pure_rotation() -> None:
    R = pk.rand_r(6, (2,))
    expected = pk.r2t(R)
    for arg in (R, R.tolist(), SO3(R), UnitQuaternion(R)):
        np.testing.assert_allclose(SE3(arg).A, expected, atol=1e-15)  # type: ignore[arg-type]
    np.testing.assert_array_equal(SE3(R[0]).A, expected[0])
    with pytest.raises(ValueError, match="R: expected a rotation matrix"):
        SE3(2 * np.eye(3))
    assert SE3(2 * np.eye(3), check=False).A[0, 0] == 2.0


def test_lists_of_poses_are_batches() -> None:
    Ts = [SE3.Rand(rng=k) for k in range(3)]
    for arg in (Ts, tuple(Ts), [T.A for T in Ts], [Ts[0], Ts[1].A, Ts[2]]):
        T = SE3(arg)  # type: ignore[arg-type]
        assert T.shape == (3,)
        np.testing.assert_array_equal(T.A, np.stack([x.A for x in Ts]))
    Rs = [SO3.Rand(rng=k) for k in range(2)]
    assert np.all(SO3(Rs) == SO3.concatenate(Rs))
    np.testing.assert_array_equal(SO3([R.A for R in Rs]).A, np.stack([R.A for R in Rs]))
    qs = [UnitQuaternion.Rand(rng=k) for k in range(4)]
    assert np.all(UnitQuaternion(qs) == UnitQuaternion.concatenate(qs))
    assert Quaternion(qs).shape == (4,)
    T = SE3([SO3.Rx(0.1), SO3.Ry(0.2)], [[1, 2, 3], [4, 5, 6]])
    np.testing.assert_array_equal(
        T.A, pk.rt2tr(np.stack([pk.rotx(0.1), pk.roty(0.2)]), [[1, 2, 3], [4, 5, 6]])
    )
    with pytest.raises(TypeError, match="SE3: expected a list of SE3 objects or arrays, got SO3"):
        SE3([SE3(), SO3()])
    with pytest.raises(TypeError, match=r"SO3: expected a list of SO3 .* got SE3 at index 1"):
        SO3([SO3(), SE3()])
    with pytest.raises(ValueError, match="SO3: the items of the list do not have one shape"):
        SO3([SO3(), SO3.Rx([0.1, 0.2])])
    with pytest.raises(ValueError, match="R: expected a rotation matrix"):
        SO3([SO3(), 2 * np.eye(3)])


def test_scipy_rotations_convert_in_the_constructors() -> None:
    r = Rotation.from_rotvec([[0.1, 0.2, 0.3], [0.0, 0.0, 1.0]])
    assert np.all(SO3(r).isclose(SO3.from_scipy(r)))
    assert np.all(UnitQuaternion(r).isclose(UnitQuaternion.from_scipy(r)))
    assert SO3(r[0]).shape == ()


@pytest.mark.parametrize(
    "pose",
    [SO3.Rx(0.3), SE3.Trans(1, 2, 3), UnitQuaternion.Ry(0.2)],
    ids=lambda p: type(p).__name__,
)
def test_points_given_as_columns_say_to_transpose(pose: object) -> None:
    P = RNG.normal(size=(3, 5))
    for arg in (P, P.tolist()):
        with pytest.raises(ValueError, match=r"got shape \(3, 5\); points are rows: pass P\.T"):
            pose * arg  # type: ignore[operator]
    np.testing.assert_allclose(pose * P.T, (pose * P.T[:, None, :])[:, 0])  # type: ignore[operator]
    with pytest.raises(ValueError, match=r"expected shape \(\.\.\., 3\)") as info:
        pose * np.zeros((4, 5))  # type: ignore[operator]
    assert "P.T" not in str(info.value)


# -- text --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("pose", "matrix", "orient"),
    [
        (SO3.RPY(0.1, 0.2, 0.3), pk.rpy2r(0.1, 0.2, 0.3), "rpy/xyz"),
        (
            SE3.Trans(1, 2, 3) * SE3.Rz([0.0, 0.5]),
            pk.transl(1, 2, 3) @ pk.trotz([0.0, 0.5]),
            "rpy/xyz",
        ),
        (UnitQuaternion.Rx(0.4), pk.rotx(0.4), "quat"),
    ],
    ids=["SO3", "SE3", "UnitQuaternion"],
)
def test_printline_strline_and_print(
    pose: object, matrix: np.ndarray, orient: str, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = pk.trprint(matrix, orient, file=None)
    assert pose.strline() == expected  # type: ignore[attr-defined]
    kw = {"orient": "eul", "unit": "deg", "fmt": "{:.2f}", "label": "X"}
    assert pose.strline(**kw) == pk.trprint(matrix, file=None, **kw)  # type: ignore[attr-defined]
    assert pose.printline() is None  # type: ignore[attr-defined]
    assert capsys.readouterr().out == expected + "\n"
    buf = io.StringIO()
    pose.printline(orient="angvec", file=buf)  # type: ignore[attr-defined]
    assert buf.getvalue() == pk.trprint(matrix, "angvec", file=None) + "\n"
    assert pose.printline(file=None) == expected  # type: ignore[attr-defined]
    pose.print()  # type: ignore[attr-defined]
    assert capsys.readouterr().out == str(pose) + "\n"
    pose.print("P")  # type: ignore[attr-defined]
    sep = "\n" if "\n" in str(pose) else " "
    assert capsys.readouterr().out == f"P ={sep}{pose}\n"
    buf = io.StringIO()
    pose.print(file=buf)  # type: ignore[attr-defined]
    assert buf.getvalue() == str(pose) + "\n"
    with pytest.raises(ValueError, match="orient: expected one of"):
        pose.strline(orient="xyz")  # type: ignore[attr-defined]
    with pytest.raises(TypeError, match="label: expected a string"):
        pose.print(3)  # type: ignore[attr-defined]


def test_print_on_every_class(capsys: pytest.CaptureFixture[str]) -> None:
    for x in (Quaternion([1, 2, 3, 4]), Twist3([1, 2, 3, 4, 5, 6])):
        x.print("x")
        assert capsys.readouterr().out == f"x = {x}\n"


# -- issue 10: overflow, check=, from_3x4, repr ------------------------------------------------

BIG = 10**400


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: Quaternion([1, 2, 3, 4]) * BIG, "scale"),
        (lambda: BIG * Quaternion([1, 2, 3, 4]), "scale"),
        (lambda: UnitQuaternion() * BIG, "scale"),
        (lambda: Twist3([1, 0, 0, 0, 0, 1]).exp(BIG), "theta"),
        (lambda: UnitQuaternion() * [BIG, 0, 0], "points"),
        (lambda: UnitQuaternion() * (0, BIG, 0), "points"),
        (lambda: SE3() * [BIG, 0, 0], "points"),
        (lambda: SO3() * [0, 0, BIG], "points"),
    ],
)
def test_integers_too_large_for_a_float(call: object, name: str) -> None:
    with pytest.raises(
        ValueError, match=f"{name}: expected (a )?finite numbers?, got an integer too large"
    ):
        call()  # type: ignore[operator]


@pytest.mark.parametrize(
    "call",
    [
        lambda c: SO3(np.eye(3), check=c),
        lambda c: SO3([[1, 0, 0], [0, 1, 0], [0, 0, 1]], check=c),
        lambda c: SE3(np.eye(4), check=c),
        lambda c: SE3(SO3(), [1, 2, 3], check=c),
        lambda c: SE3.from_tq([0, 0, 0], [1, 0, 0, 0], check=c),
        lambda c: SE3.from_3x4(np.eye(4)[:3], check=c),
        lambda c: UnitQuaternion([1, 0, 0, 0], check=c),
        lambda c: UnitQuaternion.from_xyzw([0, 0, 0, 1], check=c),
        lambda c: Quaternion([1, 0, 0, 0], check=c),
    ],
)
def test_check_takes_only_a_bool(call: object) -> None:
    for bad in (1, 0, "yes", None, 1.0):
        with pytest.raises(TypeError, match=r"check: expected True or False, got"):
            call(bad)  # type: ignore[operator]
    for good in (True, False, np.True_, np.False_):
        call(good)  # type: ignore[operator]


def test_from_3x4_names_m() -> None:
    M = np.eye(4)[:3].copy()
    M[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"M: expected finite numbers, got NaN or infinity at"):
        SE3.from_3x4(M)
    M[1, 3] = 0.0
    M[0, 0] = np.nan
    with pytest.raises(ValueError, match=r"^M: expected finite"):
        SE3.from_3x4(M)
    # check=False skips validation, as the constructor does: NaN kept, no other name blamed
    T = SE3.from_3x4(M, check=False)
    assert np.isnan(T.A[0, 0])
    assert T.A[3].tolist() == [0, 0, 0, 1]
    with pytest.raises(ValueError, match=r"M: expected a rigid transform|M: expected rows"):
        SE3.from_3x4(2 * np.eye(4)[:3])


@pytest.mark.parametrize(
    "make",
    [
        lambda: SO3(2 * np.eye(3), check=False),
        lambda: SO3(np.full((2, 3, 3), np.nan), check=False),
        lambda: SO3((1.01 * np.eye(3)).astype(np.float32), check=False),
        lambda: SE3(pk.transl(1, 2, 3) * 2.0, check=False),
        lambda: SE3(np.full((4, 4), np.inf), check=False),
        lambda: UnitQuaternion([2.0, 0.0, 0.0, 0.0], check=False),
        lambda: UnitQuaternion([[0.0, 0.0, 0.0, 0.0]], check=False),
        lambda: Quaternion([np.nan, 0.0, 1.0, 2.0], check=False),
        lambda: SE3.from_3x4(np.ones((3, 4)), check=False),
    ],
)
def test_repr_of_unchecked_data_evaluates_back(make: object) -> None:
    obj = make()  # type: ignore[operator]
    text = repr(obj)
    assert text.endswith(", check=False)")
    back = eval(text, NS)
    assert type(back) is type(obj)
    np.testing.assert_array_equal(back.A, obj.A)  # type: ignore[attr-defined]
    assert back.A.dtype == obj.A.dtype  # type: ignore[attr-defined]


def test_repr_of_valid_data_has_no_check_option() -> None:
    for obj in (SO3.Rx(0.3), SE3.Rand(rng=1), UnitQuaternion.Rand(rng=2), Quaternion([1, 2, 3, 4])):
        assert "check" not in repr(obj)
        assert np.all(eval(repr(obj), NS) == obj)
