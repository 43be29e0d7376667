"""The vocabulary of the harness: libraries, variants, cases and how results are checked.

A *case* is one operation (``r2q`` on one matrix, ``r2q`` on N matrices, ...). It makes its
inputs, and lists one *variant* per library that has the operation. A variant turns the
inputs into the library's own layout (not timed) and returns the zero-argument call that is
timed; its ``read`` turns the call's result into posekit's convention (not timed) so that
the case's ``error`` function can compare it with posekit's result, or rebuild the input
from it, before anything is timed.
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import posekit as pk

Inputs = dict[str, Any]
Timed = Callable[[], Any]

#: Absolute tolerance of every correctness check (results in posekit's convention).
ATOL = 1e-9

#: Table columns, in order: posekit, the two floors, then the peers.
LIBS = (
    "posekit",
    "posekit.numpy",
    "posekit.nocheck",
    "math",
    "numpy",
    "copy",
    "spatialmath.base",
    "spatialmath",
    "scipy",
    "scipy.fast",
    "transforms3d",
    "pytransform3d",
    "pytransform3d.fast",
    "quaternion",
)
LABELS = {
    "posekit": "posekit",
    "posekit.numpy": "posekit NumPy path",
    "posekit.nocheck": "posekit check=False",
    "math": "math floor",
    "numpy": "NumPy floor",
    "copy": "copy floor",
    "spatialmath.base": "spatialmath.base",
    "spatialmath": "spatialmath classes",
    "scipy": "scipy default",
    "scipy.fast": "scipy fast path",
    "transforms3d": "transforms3d",
    "pytransform3d": "pytransform3d default",
    "pytransform3d.fast": "pytransform3d fast path",
    "quaternion": "numpy-quaternion",
}
#: Columns that are references, not peers: the three floors (the copy floor of a batch:
#: reading its input once and writing its output once, benchmarks/floors_copy.py),
#: posekit itself without the
#: validity check of the functions that read a rotation (what the check costs), and
#: posekit's NumPy path (``POSEKIT_KERNELS=off``: what the compiled kernels gain; the
#: posekit column takes them when numba is installed).
FLOORS = ("math", "numpy", "copy", "posekit.nocheck", "posekit.numpy")
PEERS = tuple(lib for lib in LIBS if lib != "posekit" and lib not in FLOORS)
#: A peer's *fast path* column (its fastest equivalent call: input trusted or only checked,
#: as posekit's, objects prepared where they store the input) and its default column.
FAST = {"scipy.fast": "scipy", "pytransform3d.fast": "pytransform3d"}

#: The module each library needs, and the distribution that carries its version.
_MODULE = {
    "posekit": ("posekit", "posekit"),
    "posekit.nocheck": ("posekit", "posekit"),
    "posekit.numpy": ("posekit", "posekit"),
    "math": ("math", ""),
    "numpy": ("numpy", "numpy"),
    "copy": ("numpy", "numpy"),
    "spatialmath.base": ("spatialmath.base", "spatialmath-python"),
    "spatialmath": ("spatialmath", "spatialmath-python"),
    "scipy": ("scipy.spatial.transform", "scipy"),
    "scipy.fast": ("scipy.spatial.transform", "scipy"),
    "transforms3d": ("transforms3d", "transforms3d"),
    "pytransform3d": ("pytransform3d.rotations", "pytransform3d"),
    "pytransform3d.fast": ("pytransform3d.rotations", "pytransform3d"),
    "quaternion": ("quaternion", "numpy-quaternion"),
}
_AVAILABLE: dict[str, str | None] = {}


def unavailable(lib: str) -> str | None:
    """None if ``lib`` imports, else the reason it does not (cached)."""
    if lib not in _AVAILABLE:
        try:
            importlib.import_module(_MODULE[lib][0])
            _AVAILABLE[lib] = None
        except Exception as exc:  # any failure to import means: skip this peer
            _AVAILABLE[lib] = f"{type(exc).__name__}: {exc}"
    return _AVAILABLE[lib]


def distribution(lib: str) -> str:
    """The PyPI distribution of a library, '' for the standard library."""
    return _MODULE[lib][1]


def version(dist: str) -> str:
    """Installed version of a distribution, or 'not installed'."""
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


@dataclass(frozen=True)
class Variant:
    """One library's way of doing a case's operation.

    ``prepare(inputs)`` returns the timed call; ``read(result)`` converts its result to
    posekit's convention. ``needs`` names a posekit attribute (e.g. ``"SE3"``) without
    which the variant is "not available" (it runs as soon as the attribute exists).
    ``call`` is what is timed; ``setup`` what ``prepare`` does beforehand, untimed, when
    that is more than passing the inputs (an object built, a layout changed). A variant
    with ``checked`` False (the copy floor, whose values mean nothing) is timed unchecked.
    """

    lib: str
    call: str
    prepare: Callable[[Inputs], Timed]
    read: Callable[[Any], Any] = field(default=lambda r: r)
    needs: str = ""
    setup: str = ""
    checked: bool = True

    @property
    def before(self) -> str:
        """What is done beforehand, untimed: ``setup``, or what the prepare helper records."""
        return self.setup or str(getattr(self.prepare, "setup", ""))

    def missing(self) -> str | None:
        """Why this variant cannot run here, or None."""
        if self.needs and getattr(pk, self.needs, None) is None:
            return f"posekit.{self.needs} does not exist yet"
        return unavailable(self.lib)


def numpy_path(v: Variant) -> Variant:
    """The posekit variant ``v`` on posekit's NumPy path: its call with
    ``POSEKIT_KERNELS=off`` (the switch costs a microsecond per call)."""
    import os

    def prepare(x: Inputs) -> Timed:
        timed = v.prepare(x)

        def call() -> Any:
            old = os.environ.get("POSEKIT_KERNELS")
            os.environ["POSEKIT_KERNELS"] = "off"
            try:
                return timed()
            finally:
                if old is None:
                    del os.environ["POSEKIT_KERNELS"]
                else:
                    os.environ["POSEKIT_KERNELS"] = old

        return call

    prepare.setup = getattr(v.prepare, "setup", "")  # type: ignore[attr-defined]
    return Variant("posekit.numpy", v.call + ", POSEKIT_KERNELS=off", prepare, v.read, v.needs)


@dataclass(frozen=True)
class Edge:
    """A special input for the correctness check: a value check or an expected error."""

    label: str
    inputs: Inputs
    raises: bool = False


@dataclass(frozen=True)
class Case:
    """One operation, its inputs, its correctness check and its variants.

    ``kind`` is ``"single"`` (one pose, microseconds per call) or ``"batch"`` (N poses,
    nanoseconds per element; ``make(rng, n)`` makes N of everything). ``error(inputs,
    reference, got)`` returns the largest deviation of ``got`` (already read into posekit's
    convention) from the correct result, at most ``atol`` for a correct variant;
    ``reference`` is posekit's (or the NumPy floor's) result on the same inputs. ``group``
    selects the targets that apply (see targets.py).
    """

    name: str
    title: str
    kind: str
    group: str
    make: Callable[[np.random.Generator, int], Inputs]
    error: Callable[[Inputs, Any, Any], float]
    variants: tuple[Variant, ...]
    edges: Callable[[], list[Edge]] = field(default=lambda: [])
    atol: float = ATOL  # the largest error a correct variant may have (float32: more)

    @property
    def ident(self) -> str:
        """``kind/name``, what ``--only`` matches."""
        return f"{self.kind}/{self.name}"


# -- correctness measures -------------------------------------------------------------


def _arrays(x: Any) -> list[np.ndarray]:
    if isinstance(x, tuple | list):
        return [np.asarray(v, dtype=float) for v in x]
    return [np.asarray(x, dtype=float)]


def max_abs(a: Any, b: Any) -> float:
    """Largest absolute difference between two arrays (or tuples of arrays) of one shape."""
    xs, ys = _arrays(a), _arrays(b)
    if len(xs) != len(ys):
        return float("inf")
    worst = 0.0
    for x, y in zip(xs, ys, strict=True):
        if x.shape != y.shape:
            return float("inf")
        if x.size:
            d = np.abs(x - y)
            worst = max(worst, float(np.max(np.where(np.isnan(d), np.inf, d))))
    return worst


def same(_: Inputs, ref: Any, got: Any) -> float:
    """The result must equal posekit's."""
    return max_abs(ref, got)


def same_quaternion(_: Inputs, ref: Any, got: Any) -> float:
    """The result must equal posekit's quaternion up to sign (q and -q are one rotation)."""
    r, g = np.asarray(ref, dtype=float), np.asarray(got, dtype=float)
    if r.shape != g.shape:
        return float("inf")
    d = np.minimum(np.abs(r - g).max(axis=-1), np.abs(r + g).max(axis=-1))
    return float(np.max(np.where(np.isnan(d), np.inf, d)))


def rebuilds(key: str, build: Callable[[Any], Any]) -> Callable[[Inputs, Any, Any], float]:
    """The result must rebuild ``inputs[key]`` through posekit's ``build`` (any valid branch)."""

    def error(x: Inputs, _: Any, got: Any) -> float:
        want = np.asarray(x[key])
        try:
            return max_abs(want, build(got))
        except (ValueError, TypeError):
            return float("inf")

    return error


def rebuilds_rotation(key: str, build: Callable[[Any], Any]) -> Callable[..., float]:
    """Like :func:`rebuilds`, comparing the rotation part of ``inputs[key]`` only."""

    def error(x: Inputs, _: Any, got: Any) -> float:
        want = np.asarray(x[key])[..., :3, :3]
        try:
            return max_abs(want, build(got))
        except (ValueError, TypeError):
            return float("inf")

    return error


def to_array(obj: Any) -> np.ndarray:
    """The array held by a posekit class instance (``np.asarray``, or a known attribute)."""
    if isinstance(obj, np.ndarray):
        return obj
    if hasattr(type(obj), "__array__"):
        return np.asarray(obj)
    for attr in ("A", "matrix", "array", "data"):
        value = getattr(obj, attr, None)
        if isinstance(value, np.ndarray):
            return value
    return np.asarray(obj)
