"""Quaternion and UnitQuaternion: algebra, rotations, double cover, interop and errors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import posekit as pk
from posekit import SE3, SO3, Quaternion, UnitQuaternion

RNG = np.random.default_rng(20240616)
qi, qj, qk, one = (Quaternion(np.eye(4)[k]) for k in (1, 2, 3, 0))


def quats(*shape: int) -> Quaternion:
    return Quaternion(RNG.normal(size=(*shape, 4)))


# -- Quaternion --------------------------------------------------------------------------------


def test_hamiltons_rules() -> None:
    minus_one = -one
    assert qi * qi == minus_one
    assert qj * qj == minus_one
    assert qk * qk == minus_one
    assert qi * qj * qk == minus_one
    assert (qi * qj, qj * qk, qk * qi) == (qk, qi, qj)
    assert qj * qi == -qk


def test_ring_operations_are_elementwise_and_the_core_product() -> None:
    a, b, c = quats(5), quats(5), quats(5)
    np.testing.assert_array_equal((a + b).vec, a.vec + b.vec)
    np.testing.assert_array_equal((a - b).vec, a.vec - b.vec)
    np.testing.assert_array_equal((-a).vec, -a.vec)
    np.testing.assert_array_equal((a * b).vec, pk.qqmul(a.vec, b.vec))
    np.testing.assert_array_equal((2.5 * a).vec, 2.5 * a.vec)
    np.testing.assert_array_equal((a * np.float32(2)).vec, 2 * a.vec)
    assert np.all((a * (b + c)).isclose(a * b + a * c, atol=1e-12))
    np.testing.assert_allclose((a * b).norm(), a.norm() * b.norm(), rtol=1e-14)


def test_conj_inv_norm_unit_are_the_core_functions() -> None:
    a = quats(2, 3)
    np.testing.assert_array_equal(a.conj().vec, pk.qconj(a.vec))
    np.testing.assert_array_equal(a.inv().vec, pk.qinv(a.vec))
    np.testing.assert_array_equal(a.norm(), pk.qnorm(a.vec))
    u = a.unit()
    assert type(u) is UnitQuaternion
    np.testing.assert_array_equal(u.vec, pk.qunit(a.vec))
    assert float(Quaternion([1, 1, 1, 1]).norm()) == 2.0


def test_parts_and_scalar_last_layout() -> None:
    q = Quaternion([1, 2, 3, 4])
    assert q.s == 1.0
    assert isinstance(q.s, np.float64)
    np.testing.assert_array_equal(q.v, [2, 3, 4])
    np.testing.assert_array_equal(q.vec, [1, 2, 3, 4])
    np.testing.assert_array_equal(q.A, q.vec)
    np.testing.assert_array_equal(q.to_xyzw(), pk.q2xyzw(q.vec))
    assert Quaternion.from_xyzw(q.to_xyzw()) == q
    a = quats(3)
    np.testing.assert_array_equal(a.s, a.vec[:, 0])
    assert Quaternion() == one


def test_constructing_from_objects_of_the_same_kind() -> None:
    u = UnitQuaternion.Rand(3, rng=2)
    q = Quaternion(u)
    assert type(q) is Quaternion
    np.testing.assert_array_equal(q.vec, u.vec)
    assert np.all(Quaternion(q) == q)
    assert np.all(UnitQuaternion(u) == u)


def test_mixing_with_unit_quaternions_gives_quaternions() -> None:
    q, u = quats(4), UnitQuaternion.Rand(4, rng=1)
    for x in (u * q, q * u):
        assert type(x) is Quaternion
    np.testing.assert_array_equal((u * q).vec, pk.qqmul(u.vec, q.vec))
    np.testing.assert_array_equal((q * u).vec, pk.qqmul(q.vec, u.vec))


def test_quaternion_str() -> None:
    assert str(Quaternion([1, -2, 0.5, 4])) == "1 < -2, 0.5, 4 >"
    assert str(Quaternion([[1, 0, 0, 0], [0, 1, 0, 0]])) == "[0]: 1 < 0, 0, 0 >\n[1]: 0 < 1, 0, 0 >"


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: Quaternion([1, 2, 3]), ValueError, r"q: expected shape \(\.\.\., 4\)"),
        (lambda: Quaternion([np.nan, 0, 0, 0]), ValueError, "q: expected finite numbers"),
        (lambda: Quaternion(pk.Twist3()), TypeError, "q: expected an array of shape .* Twist3"),
        (lambda: one * "a", TypeError, r"Quaternion \* str: expected a Quaternion"),
        (lambda: one * np.ones(4), TypeError, r"Quaternion \* ndarray: expected a Quaternion"),
        (lambda: one * True, TypeError, r"Quaternion \* bool"),
        (lambda: one * 1j, TypeError, r"Quaternion \* complex"),
        (lambda: "a" * one, TypeError, r"str \* Quaternion: expected a real number"),
        (lambda: one * math.inf, ValueError, "scale: expected a finite number"),
        (lambda: one + 1.0, TypeError, "unsupported operand"),
        (lambda: one - SO3(), TypeError, "unsupported operand"),
        (lambda: Quaternion([0, 0, 0, 0]).inv(), ValueError, "expected a non-zero quaternion"),
        (lambda: Quaternion([0, 0, 0, 0]).unit(), ValueError, "expected a non-zero quaternion"),
        (lambda: quats(4) + quats(3), ValueError, r"Quaternion \+ Quaternion: batch shapes \(4,\)"),
        (lambda: quats(4) * quats(3), ValueError, r"batch shapes \(4,\) and \(3,\)"),
        (lambda: one @ one, TypeError, "unsupported operand"),
    ],
)
def test_quaternion_errors(call: object, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        call()  # type: ignore[operator]


# -- UnitQuaternion ----------------------------------------------------------------------------


def test_from_arrays_and_rotation_matrices() -> None:
    q = pk.qunit(RNG.normal(size=(3, 4)))
    np.testing.assert_array_equal(UnitQuaternion(q).vec, q)  # taken as given, not renormalised
    R = pk.rand_r(2, (2, 3))
    np.testing.assert_array_equal(UnitQuaternion(R).vec, pk.r2q(R))
    assert UnitQuaternion() == UnitQuaternion([1, 0, 0, 0])
    assert UnitQuaternion(q.astype(np.float32)).vec.dtype == np.float32


def test_rotation_and_conversions() -> None:
    q = UnitQuaternion.Rand((2, 3), rng=3)
    np.testing.assert_array_equal(q.R, pk.q2r(q.vec))
    np.testing.assert_array_equal(SO3(q).A, pk.q2r(q.vec))
    np.testing.assert_array_equal(SE3(q).A, pk.q2tr(q.vec))
    assert np.all(SO3(q).UnitQuaternion().isclose(q, atol=1e-15))
    np.testing.assert_array_equal(q.eul(), pk.tr2eul(pk.q2r(q.vec)))
    np.testing.assert_array_equal(q.rpy("zyx"), pk.tr2rpy(pk.q2r(q.vec), "zyx"))
    np.testing.assert_array_equal(q.euler("ZXY"), pk.tr2euler(pk.q2r(q.vec), "ZXY"))
    v = RNG.normal(size=(2, 3, 3))
    np.testing.assert_array_equal(q * v, pk.qvmul(q.vec, v))
    np.testing.assert_allclose(q * v, (q.R @ v[..., None])[..., 0], atol=1e-14)
    np.testing.assert_array_equal(q.inv().vec, pk.qconj(q.vec))


def test_double_cover() -> None:
    q = UnitQuaternion.Rand(6, rng=4)
    minus = UnitQuaternion(-q.vec)
    assert np.all(q == minus)
    assert np.all(q.isclose(minus))
    assert not np.any(q != minus)
    np.testing.assert_allclose(q.angle(minus), 0.0, atol=1e-7)
    np.testing.assert_allclose(q.dot(minus), -1.0, atol=1e-15)
    c = minus.canonical()
    assert np.all(c.s >= 0.0)
    assert np.all(c == q)
    np.testing.assert_array_equal(np.abs(c.vec), np.abs(q.vec))
    assert np.all(c.canonical().vec == c.vec)


def test_dot_and_angle() -> None:
    a, b = UnitQuaternion.Rand(5, rng=5), UnitQuaternion.Rand(5, rng=6)
    np.testing.assert_allclose(a.dot(b), np.sum(a.vec * b.vec, axis=-1), atol=1e-15)
    np.testing.assert_allclose(a.angle(b), pk.angdist(a.R, b.R), rtol=0, atol=2e-15)
    np.testing.assert_allclose(a.angle(b, unit="deg"), np.degrees(pk.angdist(a.R, b.R)))
    one = UnitQuaternion.Rx(0.1)
    assert abs(float(one.angle(UnitQuaternion.Rx(0.4))) - 0.3) < 1e-15
    assert one.angle(b).shape == (5,)


def test_scalar_last_and_scipy() -> None:
    q = UnitQuaternion.Rand((2, 3), rng=7)
    np.testing.assert_array_equal(q.to_xyzw(), pk.q2xyzw(q.vec))
    assert np.all(UnitQuaternion.from_xyzw(q.to_xyzw()) == q)
    r = q.to_scipy()
    assert isinstance(r, Rotation)
    np.testing.assert_allclose(r.as_matrix(), q.R, atol=1e-15)
    assert np.all(UnitQuaternion.from_scipy(r).isclose(q, atol=1e-15))
    np.testing.assert_allclose(r.as_quat(scalar_first=True), q.vec, atol=0)


def test_unit_quaternion_str() -> None:
    assert str(UnitQuaternion()) == "1 << 0, 0, 0 >>"
    assert (
        str(UnitQuaternion.Rx([0.0, math.pi / 2])).split("\n")[1]
        == "[1]: 0.7071 << 0.7071, 0, 0 >>"
    )
    assert "&lt;&lt;" in UnitQuaternion()._repr_html_()


@pytest.mark.parametrize(
    ("args", "kwargs", "error", "match"),
    [
        (([0, 0, 0, 0],), {}, ValueError, "q: expected a unit quaternion, got a zero one"),
        (([1, 1, 0, 0],), {}, ValueError, r"\|q\| = 1\.41421; normalise explicitly"),
        (([1 + 1e-5, 0, 0, 0],), {}, ValueError, r"\| \|q\| - 1 \| <= 2e-06"),
        (
            ([1, 0, 0],),
            {},
            ValueError,
            r"shape \(\.\.\., 4\) .* or \(\.\.\., 3, 3\) .*shape \(3,\)",
        ),
        (
            ([[1, 0, 0, 0], [0, 2, 0, 0]],),
            {},
            ValueError,
            r"q: expected a unit quaternion .* \(at batch index \(1,\)\)",
        ),
        ((2 * np.eye(3),), {}, ValueError, "R: expected a rotation matrix"),
        ((np.diag([1.0, -1.0, 1.0]),), {}, ValueError, "det R = -1"),
        (([np.nan, 0, 0, 0],), {}, ValueError, "q: expected finite numbers"),
        ((SO3(),), {}, TypeError, r"got a SO3; convert with R\.UnitQuaternion\(\)"),
        ((Quaternion([2, 0, 0, 0]),), {}, ValueError, r"\|q\| = 2; normalise explicitly"),
        (("q",), {}, TypeError, "q: expected real numbers"),
        (([1, 0, 0, 0],), {"atol": -1.0}, ValueError, "atol: expected a non-negative number"),
    ],
)
def test_unit_quaternion_constructor_errors(
    args: tuple, kwargs: dict, error: type, match: str
) -> None:
    with pytest.raises(error, match=match):
        UnitQuaternion(*args, **kwargs)


def test_check_and_atol() -> None:
    near = [1 + 1e-8, 0, 0, 0]
    assert UnitQuaternion(near, atol=1e-6).s == 1 + 1e-8
    assert UnitQuaternion([2.0, 0, 0, 0], check=False).s == 2.0
    assert UnitQuaternion(2 * np.eye(3), check=False).shape == ()
    with pytest.raises(ValueError, match="got a zero one"):
        UnitQuaternion.from_xyzw([0, 0, 0, 0])
    assert UnitQuaternion.from_xyzw([0, 0, 0, 2], check=False).s == 2.0


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: UnitQuaternion() * "a", TypeError, r"UnitQuaternion \* str: expected a Unit"),
        (lambda: "a" * UnitQuaternion(), TypeError, r"str \* UnitQuaternion: expected a real"),
        (lambda: UnitQuaternion() * SO3(), TypeError, "only poses of the same class compose"),
        (lambda: UnitQuaternion() @ one, TypeError, "UnitQuaternion @ Quaternion: only poses"),
        (lambda: UnitQuaternion() @ [1, 2, 3], TypeError, "@ composes poses"),
        (lambda: np.ones(3) * UnitQuaternion(), TypeError, "points go on the right"),
        (lambda: UnitQuaternion() + SO3(), TypeError, "unsupported operand"),
        (lambda: UnitQuaternion() * [1, 2], ValueError, r"points: expected shape \(\.\.\., 3\)"),
        (lambda: UnitQuaternion().angle(one), TypeError, "other: expected UnitQuaternion, got"),
        (lambda: UnitQuaternion().dot(SO3()), TypeError, "other: expected UnitQuaternion"),
        (
            lambda: UnitQuaternion.Rand(4, rng=0).angle(UnitQuaternion.Rand(3, rng=0)),
            ValueError,
            r"angle: batch shapes \(4,\) and \(3,\) do not broadcast",
        ),
        (lambda: UnitQuaternion.from_scipy([0, 0, 0, 1]), TypeError, "rotation: expected a scipy"),
        (lambda: UnitQuaternion.AngVec(1.0, [0, 0, 0]), ValueError, "v: expected a non-zero axis"),
    ],
)
def test_unit_quaternion_operation_errors(call: object, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        call()  # type: ignore[operator]
