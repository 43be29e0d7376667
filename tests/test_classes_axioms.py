"""Group axioms and batch behaviour, written once and run over every class and batch shape.

In the spirit of jaxlie's ``@general_group_test``: each test takes a pose class and a batch
shape and draws its samples from a seeded generator. ``Quaternion`` is not a group under
``*`` (zero has no inverse) but it is an associative algebra; its axioms run over non-zero
random quaternions.
"""

from __future__ import annotations

import copy
import pickle
import zlib
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import posekit as pk
from posekit import SE3, SO3, Quaternion, UnitQuaternion

GROUPS = (SO3, SE3, UnitQuaternion)
CLASSES = (*GROUPS, Quaternion)
SHAPES = ((), (1,), (5,), (2, 3))
BATCHES = SHAPES[1:]
ATOL = 1e-12


def sample(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> Any:
    """Random elements of ``cls`` with batch shape ``shape``."""
    if cls is Quaternion:
        return Quaternion(rng.normal(size=(*shape, 4)) * 2.0)
    return cls.Rand(shape, rng=rng)


def general_group_test(f: Callable[..., None]) -> Callable[..., None]:
    """Run ``f(cls, shape, rng)`` over the three groups and every batch shape."""
    f = pytest.mark.parametrize("shape", SHAPES, ids=str)(f)
    return pytest.mark.parametrize("cls", GROUPS, ids=lambda c: c.__name__)(f)


def every_class_test(f: Callable[..., None]) -> Callable[..., None]:
    """Run ``f(cls, shape, rng)`` over all four classes and every batch shape."""
    f = pytest.mark.parametrize("shape", SHAPES, ids=str)(f)
    return pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)(f)


def every_batch_test(f: Callable[..., None]) -> Callable[..., None]:
    """Run ``f(cls, shape, rng)`` over all four classes and the non-empty batch shapes."""
    f = pytest.mark.parametrize("shape", BATCHES, ids=str)(f)
    return pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)(f)


each_class = pytest.mark.parametrize("cls", CLASSES, ids=lambda c: c.__name__)


@pytest.fixture
def rng(request: pytest.FixtureRequest) -> np.random.Generator:
    return np.random.default_rng(zlib.crc32(request.node.name.encode()))


def all_true(x: object) -> bool:
    return bool(np.all(x))


# -- the axioms ------------------------------------------------------------------------------


@every_class_test
def test_associativity(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a, b, c = (sample(cls, shape, rng) for _ in range(3))
    assert all_true(((a * b) * c).isclose(a * (b * c), atol=1e-11))


@every_class_test
def test_identity_is_neutral_exactly(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a = sample(cls, shape, rng)
    e = cls.identity(shape)
    assert e.shape == shape
    assert all_true(a * e == a)
    assert all_true(e * a == a)
    assert all_true(a * cls() == a)


@every_class_test
def test_inverse(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a = sample(cls, shape, rng)
    e = cls.identity(shape)
    assert all_true((a * a.inv()).isclose(e, atol=ATOL))
    assert all_true((a.inv() * a).isclose(e, atol=ATOL))
    assert all_true(a.inv().inv().isclose(a, atol=ATOL))


@every_class_test
def test_inverse_of_a_product(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    assert all_true((a * b).inv().isclose(b.inv() * a.inv(), atol=ATOL))


@general_group_test
def test_matmul_is_the_same_composition(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    assert all_true((a @ b) == (a * b))


@general_group_test
def test_action_is_compatible_with_composition(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    p = rng.normal(size=(*shape, 3))
    np.testing.assert_allclose((a * b) * p, a * (b * p), atol=1e-12)
    np.testing.assert_allclose(a.inv() * (a * p), p, atol=1e-12)
    np.testing.assert_allclose(cls.identity(shape) * p, p, atol=0)


@general_group_test
def test_results_stay_in_the_group(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    for x in (a * b, a.inv(), a * b.inv() * a):
        assert type(x) is cls
        assert x.shape == shape
        assert all_true(type(x)(x.A).isclose(x, atol=0))  # passes the constructor's check


# -- agreement with the core -----------------------------------------------------------------


@every_class_test
def test_composition_is_the_core_product(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    product = np.matmul if cls in (SO3, SE3) else pk.qqmul
    np.testing.assert_array_equal((a * b).A, product(a.A, b.A))


@general_group_test
def test_inverse_and_action_are_the_core_functions(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a = sample(cls, shape, rng)
    p = rng.normal(size=(*shape, 3))
    if cls is SE3:
        np.testing.assert_array_equal(a.inv().A, pk.trinv(a.A))
    elif cls is SO3:
        np.testing.assert_array_equal(a.inv().A, np.swapaxes(a.A, -1, -2))
    else:
        np.testing.assert_array_equal(a.inv().A, pk.qconj(a.A))
    action = pk.qvmul if cls is UnitQuaternion else pk.homtrans
    np.testing.assert_array_equal(a * p, action(a.A, p))


@general_group_test
def test_every_rotation_class_has_the_same_rotation(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    np.testing.assert_allclose((a * b).R, a.R @ b.R, atol=1e-12)
    np.testing.assert_allclose(a.inv().R, np.swapaxes(a.R, -1, -2), atol=1e-12)


# -- batches ------------------------------------------------------------------------------


@every_batch_test
def test_batch_is_a_loop_of_single_operations(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    ab, inv = a * b, a.inv()
    for i in np.ndindex(shape):
        assert ab[i] == a[i] * b[i]
        assert inv[i] == a[i].inv()


@every_class_test
def test_one_times_n_broadcasts(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    one, many = sample(cls, (), rng), sample(cls, shape, rng)
    assert (one * many).shape == shape
    assert (many * one).shape == shape
    for i in np.ndindex(shape):
        assert (one * many)[i] == one * many[i]


@each_class
def test_incompatible_batch_shapes_are_an_error(cls: type, rng: np.random.Generator) -> None:
    a, b = sample(cls, (4,), rng), sample(cls, (3,), rng)
    with pytest.raises(ValueError, match=r"batch shapes \(4,\) and \(3,\) do not broadcast"):
        a * b
    with pytest.raises(ValueError, match=r"batch shapes \(4,\) and \(3,\) do not broadcast"):
        a == b  # noqa: B015


@every_class_test
def test_container_protocol(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a = sample(cls, shape, rng)
    assert a.shape == shape
    assert a.A.shape == (*shape, *cls._trail)
    if not shape:
        with pytest.raises(TypeError, match=f"len\\(\\) of a single {cls.__name__}"):
            len(a)
        with pytest.raises(TypeError, match=f"iteration over a single {cls.__name__}"):
            iter(a)
        with pytest.raises(IndexError, match=r"does not apply to a .* of batch shape \(\)"):
            a[0]
        assert a[()] == a
        return
    assert len(a) == shape[0]
    items = list(a)
    assert len(items) == shape[0]
    assert all(type(x) is cls and x.shape == shape[1:] for x in items)
    assert all(all_true(x == a[k]) for k, x in enumerate(items))
    assert a[-1:].shape == (1, *shape[1:])
    mask = np.zeros(shape, dtype=bool)
    mask.flat[0] = True
    assert a[mask].shape == (1,)
    assert a[mask][0] == a[(0,) * len(shape)]
    assert a[None].shape == (1, *shape)
    with pytest.raises(IndexError, match="does not apply"):
        a[(0,) * (len(shape) + 1)]


@every_class_test
def test_concatenate(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a, b = sample(cls, shape, rng), sample(cls, shape, rng)
    both = cls.concatenate([a, b])
    n = shape[0] if shape else 1
    assert both.shape == (2 * n, *shape[1:])
    assert all_true(both[:n] == (a if shape else a[None]))
    assert all_true(both[n:] == (b if shape else b[None]))


# -- immutability, copies, pickling, repr ---------------------------------------------------


@every_class_test
def test_immutable(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    source = sample(cls, shape, rng).A.copy()
    a = cls(source)
    source[...] = 0.0  # the object owns its own copy
    assert all_true(a == cls(a.A))
    assert not a.A.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        a.A[...] = 1.0
    with pytest.raises(AttributeError):
        a.extra = 1  # type: ignore[attr-defined]
    assert not hasattr(a, "__dict__")
    assert not (a * a).A.flags.writeable
    assert not a.inv().A.flags.writeable


@every_class_test
def test_pickle_and_copy(cls: type, shape: tuple[int, ...], rng: np.random.Generator) -> None:
    a = sample(cls, shape, rng)
    b = pickle.loads(pickle.dumps(a))
    assert type(b) is cls
    assert all_true(b == a)
    assert not b.A.flags.writeable
    assert copy.copy(a) is a
    assert copy.deepcopy(a) is a


@every_class_test
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_repr_round_trips_exactly(
    cls: type, shape: tuple[int, ...], dtype: type, rng: np.random.Generator
) -> None:
    a = cls(sample(cls, shape, rng).A.astype(dtype))
    namespace = {"array": np.array, "float32": np.float32, cls.__name__: cls}
    b = eval(repr(a), namespace)
    assert type(b) is cls
    assert b.A.dtype == dtype
    np.testing.assert_array_equal(b.A, a.A)


@every_class_test
def test_str_prints_one_line_per_pose_of_a_batch(
    cls: type, shape: tuple[int, ...], rng: np.random.Generator
) -> None:
    a = sample(cls, shape, rng)
    text = str(a)
    html = a._repr_html_()
    assert html.startswith(f"<pre>{cls.__name__}")
    assert "<<" not in html
    if not shape:
        assert "[0]" not in text
        return
    lines = text.split("\n")
    assert len(lines) == int(np.prod(shape))
    for i, line in zip(np.ndindex(shape), lines, strict=True):
        one = pk.trprint(a[i].A, file=None) if cls in (SO3, SE3) else str(a[i])
        assert line == f"[{', '.join(map(str, i))}]: {one}"
