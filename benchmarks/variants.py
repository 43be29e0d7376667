"""Building blocks for the variants of the cases: object-holding calls and result readers.

A *factory* is a zero-argument callable returning a constructor (``lambda: sm("SE3")``),
so that nothing is imported or looked up before the variant is prepared.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from .peers import resolve, rigid, rotation
from .registry import Inputs, Timed

Factory = Callable[[], Any]


def named(text: str, factory: Factory) -> Factory:
    """``factory``, labelled with the constructor call it stands for (for the report), a
    template with ``{}`` for the input: ``"Rotation.from_matrix({})"``."""
    factory.text = text  # type: ignore[attr-defined]
    return factory


def _built(factory: Factory, *keys: str) -> str:
    """What an object-holding variant builds beforehand: ``SO3(R)``, ``SO3(R1), SO3(R2)``."""
    text = getattr(factory, "text", getattr(factory, "__name__", "?") + "({})")
    return ", ".join(text.format(k) for k in keys)


def _labelled(prepare: Callable[[Inputs], Timed], setup: str) -> Callable[[Inputs], Timed]:
    prepare.setup = setup  # type: ignore[attr-defined]
    return prepare


def _arg(x: Inputs, key: Any) -> Any:
    return x[key] if isinstance(key, str) else key


def scipy_chain(
    method: str,
    key: str,
    *args: Any,
    out: str = "as_matrix",
    out_args: tuple[Any, ...] = (),
    out_kwargs: dict[str, Any] | None = None,
    **kwargs: Any,
) -> Callable[[Inputs], Timed]:
    """Time ``Rotation.<method>(*args, inputs[key], **kwargs).<out>(*out_args)`` whole."""

    def prepare(x: Inputs) -> Timed:
        make, value = getattr(rotation(), method), x[key]
        then = operator.methodcaller(out, *out_args, **(out_kwargs or {}))
        return lambda: then(make(*args, value, **kwargs))

    return prepare


def obj_method(
    factory: Factory, key: str, name: str, *arg_keys: Any, **kwargs: Any
) -> Callable[[Inputs], Timed]:
    """Build ``factory()(inputs[key])`` beforehand; time ``obj.<name>(*args, **kwargs)``."""

    def prepare(x: Inputs) -> Timed:
        obj = factory()(x[key])
        return partial(getattr(obj, name), *(_arg(x, k) for k in arg_keys), **kwargs)

    return _labelled(prepare, _built(factory, key))


def obj_attr(factory: Factory, key: str, name: str) -> Callable[[Inputs], Timed]:
    """Build ``factory()(inputs[key])`` beforehand; time reading its property ``name``."""

    def prepare(x: Inputs) -> Timed:
        return partial(operator.attrgetter(name), factory()(x[key]))

    return _labelled(prepare, _built(factory, key))


def obj_product(factory: Factory, k1: str, k2: str) -> Callable[[Inputs], Timed]:
    """Build ``a = factory()(inputs[k1])``, ``b`` likewise, beforehand; time ``a * b``."""

    def prepare(x: Inputs) -> Timed:
        make = factory()
        return partial(operator.mul, make(x[k1]), make(x[k2]))

    return _labelled(prepare, _built(factory, k1, k2))


def obj_times(
    factory: Factory, key: str, other: str, layout: Callable[[Any], Any] | None = None
) -> Callable[[Inputs], Timed]:
    """Build ``a = factory()(inputs[key])`` beforehand; time ``a * inputs[other]``.

    ``layout`` converts the right operand to the library's layout beforehand (e.g. points
    as columns).
    """

    def prepare(x: Inputs) -> Timed:
        b = x[other] if layout is None else layout(x[other])
        return partial(operator.mul, factory()(x[key]), b)

    return _labelled(prepare, _built(factory, key) + ("" if layout is None else f", {other}.T"))


rigid_from_matrix = named("RigidTransform.from_matrix({})", lambda: rigid().from_matrix)
rotation_from_matrix = named("Rotation.from_matrix({})", lambda: rotation().from_matrix)
rotation_from_quat = named(
    "Rotation.from_quat({}, scalar_first=True)",
    lambda: partial(rotation().from_quat, scalar_first=True),
)


def sm_class(name: str) -> Factory:
    return named(f"spatialmath.{name}({{}})", lambda: resolve(f"spatialmath:{name}"))


def sm_unchecked(name: str) -> Factory:
    """A spatialmath class constructed with ``check=False`` (setup only, not timed)."""
    return named(
        f"spatialmath.{name}({{}}, check=False)",
        lambda: partial(resolve(f"spatialmath:{name}"), check=False),
    )


def pk_class(name: str) -> Factory:
    return named(f"posekit.{name}({{}})", lambda: resolve(f"posekit:{name}"))


# -- readers: a result in posekit's convention ----------------------------------------


def sm_array(r: Any) -> np.ndarray:
    """spatialmath pose(s) to ``(..., n, n)`` (a multi-valued pose holds a list)."""
    return np.asarray(r.A)


def sm_vec(r: Any) -> np.ndarray:
    """spatialmath unit quaternion(s) to ``(..., 4)``."""
    return np.asarray(r.vec)


def reverse(a: Any) -> np.ndarray:
    """Angle triples in the opposite order (spatialmath's positional rpy)."""
    return np.asarray(a, dtype=float)[..., ::-1]


def columns_to_rows(a: Any) -> np.ndarray:
    """Points as columns ``(3, N)`` (spatialmath) to rows ``(N, 3)``."""
    return np.asarray(a, dtype=float).T


def flat(a: Any) -> np.ndarray:
    return np.asarray(a, dtype=float).ravel()


def as_matrix(r: Any) -> np.ndarray:
    return np.asarray(r.as_matrix())


def as_quat(r: Any) -> np.ndarray:
    return np.asarray(r.as_quat(scalar_first=True))


def euclidean(a: Any) -> np.ndarray:
    """Homogeneous points ``(..., 4)`` to ``(..., 3)``."""
    return np.asarray(a, dtype=float)[..., :3]


def swap_pair(r: Any) -> tuple[Any, Any]:
    """``(axis, angle)`` (transforms3d) to ``(angle, axis)``."""
    return r[1], r[0]
