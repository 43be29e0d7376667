"""SE3: construction, parts, layouts, interop, text, plots and every documented error."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import scipy.spatial.transform
from matplotlib import animation
from matplotlib.figure import Figure
from scipy.spatial.transform import RigidTransform

import posekit as pk
from posekit import SE3, SO3, UnitQuaternion

RNG = np.random.default_rng(20240615)


def new_ax() -> object:
    return Figure(figsize=(2, 2)).add_subplot(projection="3d")


def test_the_books_example() -> None:
    T = SE3.Rx(0.3) * SE3.Trans(1, 2, 3)
    np.testing.assert_array_equal(T.A, pk.trotx(0.3) @ pk.transl(1, 2, 3))
    assert np.array_equal((SE3.Rx(0.3) @ SE3.Trans([1, 2, 3])).A, T.A)


# -- construction ------------------------------------------------------------------------------


def test_translations_are_the_core_ones() -> None:
    x = RNG.normal(size=5)
    np.testing.assert_array_equal(SE3.Tx(x).A, pk.transl(x, 0, 0))
    np.testing.assert_array_equal(SE3.Ty(x).A, pk.transl(0, x, 0))
    np.testing.assert_array_equal(SE3.Tz(x).A, pk.transl(0, 0, x))
    t = RNG.normal(size=(2, 3, 3))
    np.testing.assert_array_equal(SE3.Trans(t).A, pk.transl(t))
    np.testing.assert_array_equal(SE3.Trans(1, 2, 3).A, pk.transl(1, 2, 3))
    np.testing.assert_array_equal(SE3.Trans(t).t, t)
    np.testing.assert_array_equal(SE3.Tx(x).x, x)
    np.testing.assert_array_equal(SE3.Ty(x).y, x)
    np.testing.assert_array_equal(SE3.Tz(x).z, x)


def test_from_rotation_and_translation() -> None:
    R, q = SO3.Rand(5, rng=1), UnitQuaternion.Rand(5, rng=2)
    t = RNG.normal(size=(5, 3))
    np.testing.assert_array_equal(SE3(R, t).A, pk.rt2tr(R.A, t))
    np.testing.assert_array_equal(SE3(R.A, t).A, pk.rt2tr(R.A, t))
    np.testing.assert_array_equal(SE3(q, t).A, pk.rt2tr(pk.q2r(q.A), t))
    np.testing.assert_array_equal(SE3(R).A, pk.r2t(R.A))
    np.testing.assert_array_equal(SE3(q).A, pk.q2tr(q.A))
    assert SE3(SO3.Rz(0.3), t).shape == (5,)  # one rotation, five translations
    assert SE3(R, [1, 2, 3]).shape == (5,)


def test_round_trips_through_parts_and_layouts() -> None:
    T = SE3.Rand((2, 3), rng=3, trange=(-5, 5))
    assert np.all(SE3(T.SO3(), T.t) == T)
    assert np.all(SE3(T.R, T.t) == T)
    assert np.all(SE3.from_3x4(T.to_3x4()) == T)
    t, q = T.to_tq()
    np.testing.assert_array_equal(t, T.t)
    np.testing.assert_array_equal(q, pk.r2q(T.A))
    assert np.all(SE3.from_tq(t, q).isclose(T, atol=1e-14))
    assert np.all(SE3(T.UnitQuaternion(), T.t).isclose(T, atol=1e-14))
    np.testing.assert_array_equal(T.to_3x4(), T.A[..., :3, :])


def test_parts() -> None:
    T = SE3.Trans(1, 2, 3) * SE3.RPY(0.1, 0.2, 0.3)
    np.testing.assert_array_equal(T.t, [1.0, 2.0, 3.0])
    assert (T.x, T.y, T.z) == (1.0, 2.0, 3.0)
    assert isinstance(T.x, np.float64)
    np.testing.assert_array_equal(T.R, pk.rpy2r(0.1, 0.2, 0.3))
    np.testing.assert_array_equal(np.stack((T.n, T.o, T.a), axis=-1), T.R)
    assert T.SO3() == SO3.RPY(0.1, 0.2, 0.3)
    assert T.UnitQuaternion() == UnitQuaternion.RPY(0.1, 0.2, 0.3)
    np.testing.assert_array_equal(T.rpy(), pk.tr2rpy(T.A))
    np.testing.assert_array_equal(T.eul(), pk.tr2eul(T.A))
    with pytest.raises(ValueError, match="read-only"):
        T.t[0] = 5.0


def test_inverse_is_the_closed_form() -> None:
    T = SE3.Rand(6, rng=4, trange=(-3, 3))
    np.testing.assert_array_equal(T.inv().A, pk.trinv(T.A))
    np.testing.assert_allclose(T.inv().A, np.linalg.inv(T.A), atol=1e-13)


def test_points() -> None:
    T = SE3.Rand(rng=5)
    p = RNG.normal(size=(10, 3))
    np.testing.assert_array_equal(T * p, pk.homtrans(T.A, p))
    np.testing.assert_allclose(T * p, p @ T.R.T + T.t, atol=1e-14)
    Ts = SE3.Rand(10, rng=6)
    np.testing.assert_allclose(Ts * p, np.stack([Ts[i] * p[i] for i in range(10)]), atol=1e-15)
    assert (Ts * p[:, None, :]).shape == (10, 10, 3)  # every pose on every point
    np.testing.assert_array_equal(T * [1, 2, 3], pk.homtrans(T.A, [1.0, 2.0, 3.0]))


def test_norm_keeps_the_translation() -> None:
    M = pk.transl(1, 2, 3) @ pk.trotx(0.4)
    M[:3, :3] *= 1.0 + 1e-7
    T = SE3(M, check=False).norm()
    np.testing.assert_array_equal(T.A, pk.trnorm(M))
    assert T.isclose(SE3.Trans(1, 2, 3) * SE3.Rx(0.4), atol=1e-12)


def test_check_false_is_one_copy() -> None:
    M = np.full((4, 4), 7.0)
    T = SE3(M, check=False)
    np.testing.assert_array_equal(T.A, M)
    assert not np.shares_memory(T.A, M)
    assert SE3(np.stack([M, M]), check=False).shape == (2,)


# -- text --------------------------------------------------------------------------------


def test_repr_and_str_of_a_single_pose() -> None:
    T = SE3.Trans(1, 2, 3)
    assert repr(T) == (
        "SE3(array([[1.0, 0.0, 0.0, 1.0],\n"
        "           [0.0, 1.0, 0.0, 2.0],\n"
        "           [0.0, 0.0, 1.0, 3.0],\n"
        "           [0.0, 0.0, 0.0, 1.0]]))"
    )
    assert str(T) == ("[[1. 0. 0. 1.]\n [0. 1. 0. 2.]\n [0. 0. 1. 3.]\n [0. 0. 0. 1.]]")
    assert repr(SE3.identity(0)) == "SE3.identity((0,))"
    assert str(SE3.identity((0, 2))) == "SE3.identity((0, 2))"


def test_str_of_a_batch_is_trprint_per_pose() -> None:
    T = SE3.Trans([[1, 2, 3], [4, 5, 6]]) * SE3.Rz(np.pi / 2)
    assert str(T) == "\n".join(
        f"[{i}]: {line}" for i, line in enumerate(pk.trprint(T.A, file=None).split("\n"))
    )
    with np.printoptions(threshold=4, edgeitems=2):
        lines = str(SE3.Tx(np.arange(10.0))).split("\n")
    assert len(lines) == 5
    assert lines[2] == "..."
    assert lines[3].startswith("[8]: t = (8, 0, 0)")


# -- interop -----------------------------------------------------------------------------


@pytest.mark.parametrize("shape", [(), (4,), (2, 3)])
def test_scipy_rigid_transform(shape: tuple[int, ...]) -> None:
    T = SE3.Rand(shape, rng=7, trange=(-2, 2))
    tf = T.to_scipy()
    assert isinstance(tf, RigidTransform)
    np.testing.assert_allclose(tf.as_matrix(), T.A, atol=1e-15)
    np.testing.assert_allclose(tf.translation, T.t, atol=0)
    assert np.all(SE3.from_scipy(tf).isclose(T, atol=1e-15))


def test_scipy_without_rigid_transform_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    tf = SE3().to_scipy()
    monkeypatch.delattr(scipy.spatial.transform, "RigidTransform")
    with pytest.raises(ImportError, match=r"needs scipy\.spatial\.transform\.RigidTransform"):
        SE3().to_scipy()
    with pytest.raises(ImportError, match=r"scipy >= 1\.16"):
        SE3.from_scipy(tf)


# -- plots -------------------------------------------------------------------------------


def test_plot_delegates_to_trplot() -> None:
    T = SE3.Rand(3, rng=8)
    drawn = T.plot(ax=new_ax(), frame="A", style="line")
    expected = pk.homtrans(T.A, np.array([1.0, 0.0, 0.0]))
    shafts = np.asarray(drawn.axes[0]._segments3d)  # x-axis shafts: origin -> tip
    np.testing.assert_allclose(shafts[:, 1], expected, atol=1e-12)
    assert [t.get_text() for t in drawn.frame_labels] == ["$\\{A0\\}$", "$\\{A1\\}$", "$\\{A2\\}$"]
    assert SO3.Rx(0.3).plot(ax=new_ax()).ax is not None
    assert UnitQuaternion.Rx(0.3).plot(ax=new_ax()).ax is not None


def test_animate_delegates_to_tranimate() -> None:
    anim = SE3.Trans(1, 2, 3).animate(nframes=2, ax=new_ax())
    assert isinstance(anim, animation.FuncAnimation)
    assert "<script" in anim._repr_html_()


# -- documented errors -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "kwargs", "error", "match"),
    [
        ((np.eye(2),), {}, ValueError, r"T: expected shape \(\.\.\., 4, 4\), got shape \(2, 2\)"),
        ((2 * np.eye(4),), {}, ValueError, r"bottom row \[0\.0, 0\.0, 0\.0, 2\.0\] \(max error 1"),
        ((pk.r2t(np.diag([1.0, 1.0, -1.0])),), {}, ValueError, "det R = -1 .a reflection"),
        (
            (pk.r2t(1.1 * np.eye(3)),),
            {},
            ValueError,
            r"T: expected a rigid transform with a rotation part .* = 0\.21",
        ),
        ((np.full((4, 4), np.inf),), {}, ValueError, "T: expected finite numbers"),
        ((pk.Quaternion(),), {}, TypeError, r"T: expected an array .* got a Quaternion"),
        ((SE3(), [1, 2, 3]), {}, TypeError, r"R: expected an array of shape .* got a SE3"),
        ((np.eye(4), [1, 2, 3]), {}, ValueError, r"R: expected shape \(\.\.\., 3, 3\)"),
        ((2 * np.eye(3), [1, 2, 3]), {}, ValueError, r"R: expected a rotation matrix"),
        ((SO3(), [1, 2]), {}, ValueError, r"t: expected shape \(\.\.\., 3\), got shape \(2,\)"),
        (
            (SO3.Rx([0.1, 0.2]), np.zeros((3, 3))),
            {},
            ValueError,
            r"R and t: batch shapes \(2,\) and \(3,\) do not broadcast",
        ),
    ],
)
def test_constructor_errors(args: tuple, kwargs: dict, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        SE3(*args, **kwargs)


def test_the_error_names_the_bad_pose_of_a_batch() -> None:
    M = np.stack([np.eye(4)] * 3)
    M[1, 3, 0] = 0.5
    with pytest.raises(ValueError, match=r"bottom row .* \(at batch index \(1,\)\)"):
        SE3(M)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: SE3.Trans(np.eye(4)), ValueError, r"t: expected shape \(\.\.\., 3\)"),
        (lambda: SE3.Trans(1, 2), TypeError, "expected three coordinates .x, y, z. or one"),
        (lambda: SE3.Tx("a"), TypeError, "x: expected real numbers"),
        (lambda: SE3.from_tq([0, 0, 0], [2, 0, 0, 0]), ValueError, r"\|q\| = 2"),
        (lambda: SE3.from_tq([0, 0, 0], [0, 0, 0, 0]), ValueError, "got a zero one"),
        (lambda: SE3.from_tq([0, 0], [1, 0, 0, 0]), ValueError, r"t: expected shape \(\.\.\., 3\)"),
        (lambda: SE3.from_3x4(np.eye(4)), ValueError, r"M: expected shape \(\.\.\., 3, 4\)"),
        (
            lambda: SE3.from_3x4(2 * np.eye(4)[:3]),
            ValueError,
            r"M: expected rows \[R \| t\] with a rotation R",
        ),
        (lambda: SE3.from_scipy(SO3().to_scipy()), TypeError, "transform: expected a scipy"),
        (lambda: SE3.Rand(trange=(1, 0)), ValueError, "trange: expected .low, high."),
        (lambda: SE3.Rand(rng="seed"), TypeError, "rng: expected a numpy.random.Generator"),
        (lambda: SE3() * SO3(), TypeError, r"SE3 \* SO3: only poses of the same class"),
        (lambda: SE3() @ UnitQuaternion(), TypeError, "SE3 @ UnitQuaternion: only poses"),
        (lambda: SE3() * 2, TypeError, r"SE3 \* int: poses do not scale by numbers"),
        (lambda: [1, 2, 3] * SE3(), TypeError, r"list \* SE3: points go on the right"),
        (lambda: SE3() * np.ones((2, 4)), ValueError, r"points: expected shape \(\.\.\., 3\)"),
    ],
)
def test_other_errors(call: object, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        call()  # type: ignore[operator]


def test_check_false_skips_validation_and_from_layouts_can_skip_it_too() -> None:
    assert SE3(2 * np.eye(4), check=False).A[3, 3] == 2.0
    assert SE3.from_3x4(2 * np.eye(4)[:3], check=False).A[0, 0] == 2.0
    assert SE3.from_tq([0, 0, 0], [2, 0, 0, 0], check=False).A[0, 0] == 1.0  # q2r normalises
