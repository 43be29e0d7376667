"""Late binding of the libraries: nothing is imported until a variant is prepared.

``bound("spatialmath.base:rotx", "theta")`` is a variant's ``prepare``: at preparation it
imports the module, looks the function up and binds it to the case's inputs with
:func:`functools.partial`, so the timed call carries no Python wrapper of ours. A missing
peer is then reported once (by ``registry.unavailable``) and never imported again.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

from .registry import Inputs, Timed


def resolve(path: str | Callable[..., Any]) -> Any:
    """``"module:attr.attr"`` to the object it names (a callable is returned as is)."""
    if not isinstance(path, str):
        return path
    module, _, attrs = path.partition(":")
    obj: Any = importlib.import_module(module)
    for name in attrs.split("."):
        obj = getattr(obj, name)
    return obj


def bound(path: str | Callable[..., Any], *keys: Any, **kwargs: Any) -> Callable[[Inputs], Timed]:
    """A ``prepare`` binding the function at ``path`` to ``inputs[key]`` for each key.

    A key that is not a string is passed as it is (an axis index, a sequence string).
    """

    def prepare(x: Inputs) -> Timed:
        return partial(resolve(path), *(x[k] if isinstance(k, str) else k for k in keys), **kwargs)

    return prepare


def rotation() -> Any:
    """scipy's ``Rotation``."""
    return resolve("scipy.spatial.transform:Rotation")


def rigid() -> Any:
    """scipy's ``RigidTransform`` (scipy >= 1.16)."""
    return resolve("scipy.spatial.transform:RigidTransform")


def sm(name: str) -> Any:
    """A spatialmath class (``SO3``, ``SE3``, ``UnitQuaternion``)."""
    return resolve(f"spatialmath:{name}")


def nq_array(q: np.ndarray) -> Any:
    """posekit quaternions ``(..., 4)`` as a numpy-quaternion array (same scalar-first order)."""
    return resolve("quaternion:from_float_array")(q)


def nq_floats(q: Any) -> np.ndarray:
    """A numpy-quaternion array back to floats ``(..., 4)``."""
    return np.asarray(resolve("quaternion:as_float_array")(q))


def xyzw(q: np.ndarray) -> np.ndarray:
    """Scalar-first to scalar-last, for scipy's ``from_quat`` without ``scalar_first``."""
    return np.ascontiguousarray(q[..., [1, 2, 3, 0]])


def v_first(x: Any) -> np.ndarray:
    """Exponential coordinates ``(ω, v)`` (scipy, pytransform3d) to posekit's ``(v, ω)``."""
    a = np.asarray(x, dtype=float)
    return np.concatenate((a[..., 3:], a[..., :3]), axis=-1)


def w_first(x: np.ndarray) -> np.ndarray:
    """posekit's twist ``(v, ω)`` to ``(ω, v)``."""
    return np.ascontiguousarray(np.concatenate((x[..., 3:], x[..., :3]), axis=-1))


def axis_angle_split(a: Any) -> tuple[Any, np.ndarray]:
    """pytransform3d's ``(x, y, z, θ)`` to posekit's ``(θ, axis)``."""
    a = np.asarray(a, dtype=float)
    return a[..., 3], a[..., :3]


def rotvec_split(rv: np.ndarray) -> tuple[Any, np.ndarray]:
    """A rotation vector to ``(θ, axis)``, the axis zero at θ = 0 (user code, timed)."""
    theta = np.linalg.norm(rv, axis=-1)
    k = np.where(theta > 0.0, 1.0, 0.0) / np.where(theta > 0.0, theta, 1.0)
    return theta, rv * k[..., None]
