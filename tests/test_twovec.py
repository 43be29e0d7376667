"""Two vectors (``posekit.core.twovec``): ``oa2r(o, a) = [n o' â]`` per CONVENTIONS / ERRATA 5."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given

import posekit as pk
from strategies import unit_vectors

EPS = float(np.finfo(np.float64).eps)
#: Orthonormality of a result, and agreement with the reference for well-separated o, a.
ATOL = 2e-15


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(31337)


def unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def oa_reference(o: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``â = a/|a|``, ``n = unit(o × â)``, ``o' = â × n``, ``R = [n o' â]`` (columns)."""
    ah = unit(np.asarray(a, dtype=float))
    n = unit(np.cross(o, ah))
    return np.stack([n, np.cross(ah, n), ah], axis=-1)


def orthonormality(R: np.ndarray) -> float:
    return float(np.max(np.abs(np.swapaxes(R, -1, -2) @ R - np.eye(3))))


def nearly_parallel(rng: np.random.Generator, n: int, sine: float) -> tuple[np.ndarray, ...]:
    """Pairs (o, a) with o at angle ``asin(sine)`` from a, random lengths."""
    a = rng.normal(size=(n, 3))
    p = rng.normal(size=(n, 3))
    p = unit(p - np.sum(p * a, axis=-1, keepdims=True) / np.sum(a * a, axis=-1, keepdims=True) * a)
    o = (math.sqrt(1 - sine * sine) * unit(a) + sine * p) * rng.uniform(0.5, 3.0, size=(n, 1))
    return o, a


def test_reference_values() -> None:
    np.testing.assert_array_equal(pk.oa2r([0, 1, 0], [0, 0, 1]), np.eye(3))
    np.testing.assert_array_equal(pk.oa2r([0, 1, 0], [1, 0, 0]), [[0, 0, 1], [0, 1, 0], [-1, 0, 0]])
    np.testing.assert_array_equal(pk.oa2r([1, 0, 0], [0, 0, 1]), [[0, 1, 0], [-1, 0, 0], [0, 0, 1]])
    np.testing.assert_array_equal(pk.oa2r([0, 5, 0], [0, 0, 0.5]), np.eye(3))


def test_columns_per_conventions(rng: np.random.Generator) -> None:
    o = rng.normal(size=(500, 3))
    a = rng.normal(size=(500, 3))
    R = pk.oa2r(o, a)
    ref = oa_reference(o, a)
    sines = np.linalg.norm(np.cross(unit(o), unit(a)), axis=-1)
    keep = sines > 0.1
    np.testing.assert_allclose(R[keep], ref[keep], rtol=0, atol=ATOL)
    np.testing.assert_allclose(R[..., 2], unit(a), rtol=0, atol=2 * EPS)


def test_o_need_not_be_perpendicular(rng: np.random.Generator) -> None:
    """o' (the y column) is the normalised component of o perpendicular to a."""
    o = rng.normal(size=(200, 3))
    a = rng.normal(size=(200, 3))
    ah = unit(a)
    o_perp = unit(o - np.sum(o * ah, axis=-1, keepdims=True) * ah)
    R = pk.oa2r(o, a)
    keep = np.linalg.norm(np.cross(unit(o), ah), axis=-1) > 0.1
    np.testing.assert_allclose(R[keep][..., 1], o_perp[keep], rtol=0, atol=ATOL)
    np.testing.assert_allclose(R[keep][..., 0], np.cross(o_perp, ah)[keep], rtol=0, atol=ATOL)
    for k in (-3.0, 0.5, 10.0):
        np.testing.assert_allclose(pk.oa2r(o + k * a, a)[keep], R[keep], rtol=0, atol=1e-14)


def test_scaling_o_and_a(rng: np.random.Generator) -> None:
    o = rng.normal(size=(50, 3))
    a = rng.normal(size=(50, 3))
    R = pk.oa2r(o, a)
    np.testing.assert_allclose(pk.oa2r(7.0 * o, 0.01 * a), R, rtol=0, atol=1e-14)
    flip = np.diag([-1.0, -1.0, 1.0])
    np.testing.assert_allclose(pk.oa2r(-o, a), R @ flip, rtol=0, atol=1e-14)


@pytest.mark.parametrize("sine", [0.5, 1e-3, 1e-6, 1e-9])
def test_result_is_a_rotation_even_nearly_parallel(sine: float, rng: np.random.Generator) -> None:
    """Every accepted (o, a) gives a rotation to rounding, however close to parallel."""
    o, a = nearly_parallel(rng, 500, sine)
    R = pk.oa2r(o, a)
    assert orthonormality(R) <= ATOL
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=0, atol=ATOL)
    np.testing.assert_allclose(R[..., 2], unit(a), rtol=0, atol=2 * EPS)
    assert orthonormality(pk.oa2r(o[0], a[0])) <= ATOL


@pytest.mark.parametrize("scale", [1e-200, 1e-160, 1e160, 1e200])
def test_vectors_of_any_representable_length(scale: float) -> None:
    o = np.array([0.0, 0.6, 0.8])
    a = np.array([0.0, 0.0, 3.0])
    np.testing.assert_allclose(pk.oa2r(scale * o, a), np.eye(3), rtol=0, atol=ATOL)
    np.testing.assert_allclose(pk.oa2r(o, scale * a), np.eye(3), rtol=0, atol=ATOL)
    np.testing.assert_allclose(pk.oa2r(scale * o, scale * a), np.eye(3), rtol=0, atol=ATOL)


@given(unit_vectors(), unit_vectors())
def test_property_frame(o: np.ndarray, a: np.ndarray) -> None:
    """R is a rotation, its z axis is â and o lies in its y-z plane on the +y side."""
    sine = float(np.linalg.norm(np.cross(o, a)))
    assume(sine > 1e-6)
    R = pk.oa2r(o, a)
    assert orthonormality(R) <= ATOL
    np.testing.assert_allclose(np.linalg.det(R), 1.0, rtol=0, atol=ATOL)
    np.testing.assert_allclose(R[:, 2], a, rtol=0, atol=2 * EPS)
    local = R.T @ o
    assert abs(local[0]) <= 4 * EPS
    assert local[1] > 0.0
    np.testing.assert_allclose(local[1], sine, rtol=0, atol=4 * EPS)


@pytest.mark.parametrize(
    ("oshape", "ashape", "out"),
    [
        ((5, 3), (3,), (5,)),
        ((3,), (5, 3), (5,)),
        ((2, 1, 3), (1, 4, 3), (2, 4)),
        ((5, 3), (5, 3), (5,)),
        ((1, 3), (3,), (1,)),
    ],
)
def test_broadcasting_and_batch_equals_loop(
    oshape: tuple[int, ...],
    ashape: tuple[int, ...],
    out: tuple[int, ...],
    rng: np.random.Generator,
) -> None:
    o = rng.normal(size=oshape)
    a = rng.normal(size=ashape)
    R = pk.oa2r(o, a)
    T = pk.oa2tr(o, a)
    assert R.shape == (*out, 3, 3)
    assert T.shape == (*out, 4, 4)
    ob = np.broadcast_to(o, (*out, 3))
    ab = np.broadcast_to(a, (*out, 3))
    for idx in np.ndindex(*out):
        np.testing.assert_allclose(R[idx], pk.oa2r(ob[idx], ab[idx]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(T[idx], pk.oa2tr(ob[idx], ab[idx]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(R[idx], oa_reference(ob[idx], ab[idx]), rtol=0, atol=1e-13)


def test_oa2tr(rng: np.random.Generator) -> None:
    o = rng.normal(size=(6, 3))
    a = rng.normal(size=(6, 3))
    T = pk.oa2tr(o, a)
    np.testing.assert_array_equal(T[:, :3, :3], pk.oa2r(o, a))
    np.testing.assert_array_equal(T[:, :3, 3], 0.0)
    np.testing.assert_array_equal(T[:, 3], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (6, 4)))
    np.testing.assert_array_equal(
        pk.oa2tr([0, 1, 0], [1, 0, 0]),
        [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0], [0, 0, 0, 1]],
    )


def test_input_forms_and_dtype() -> None:
    ref = pk.oa2r(np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0]))
    for o, a in [
        ([0, 1, 0], [1, 0, 0]),
        ((0, 1, 0), (1, 0, 0)),
        (np.array([0, 1, 0]), np.array([1, 0, 0])),
        ((0.0, 2, 0), [3, 0.0, 0]),
    ]:
        R = pk.oa2r(o, a)
        assert R.dtype == np.float64
        np.testing.assert_array_equal(R, ref)
    f32 = pk.oa2r(np.array([0, 1, 0], np.float32), np.array([[1, 0, 0]], np.float32))
    assert f32.dtype == np.float32
    np.testing.assert_allclose(f32[0], ref, rtol=0, atol=1e-7)


def test_empty_batch() -> None:
    assert pk.oa2r(np.zeros((0, 3)), [0, 0, 1]).shape == (0, 3, 3)
    assert pk.oa2tr(np.zeros((0, 3)), [0, 0, 1]).shape == (0, 4, 4)
