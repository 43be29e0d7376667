"""The columns of ``python -m benchmarks --backends``: each library's calls, layouts mapped.

An *operation* takes and returns arrays in posekit's convention: a rotation matrix
``(..., 3, 3)``, a quaternion ``[s, x, y, z]`` ``(..., 4)``, a rotation vector ``(..., 3)``,
roll-pitch-yaw ``(r, p, y)`` with ``R = Rz(y) Ry(p) Rx(r)`` (posekit's ``order="zyx"``).
Each library's :class:`Op` has ``pre`` (posekit's layout to the library's, not timed),
``call`` (what is timed: the library's fastest equivalent call) and ``post`` (its result
back to posekit's layout, not timed). Composed (``op.full``) they are what the accuracy and
gradient measures differentiate, so ``pre`` and ``post`` use only indexing and stacking.

Nothing is imported until a library's ops are asked for (late binding): a missing library
is reported once, by :func:`missing`, with the reason.
"""

from __future__ import annotations

import importlib
import importlib.metadata
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

SPEED_OPS = ("m2q", "q2m", "qmul", "exp", "log")
ACCURACY_OPS = ("m2q", "q2m", "exp", "log", "rpy")
OP_TITLES = {
    "m2q": "matrix → quaternion",
    "q2m": "quaternion → matrix",
    "qmul": "quaternion product",
    "exp": "exp: rotation vector → matrix",
    "log": "log: matrix → rotation vector",
    "rpy": "matrix → roll-pitch-yaw (ZYX)",
}
#: The inputs of each operation (keys of the inputs dict).
ARGS = {"m2q": ("R",), "q2m": ("q",), "qmul": ("q", "q2"), "exp": ("rv",), "log": ("R",)}
ARGS["rpy"] = ("R",)


def _same(*a: Any) -> tuple[Any, ...]:
    return a


def _ident(r: Any) -> Any:
    return r


@dataclass(frozen=True)
class Op:
    """One library's way of doing one operation (see the module docstring)."""

    call: Callable[..., Any]
    text: str
    pre: Callable[..., tuple[Any, ...]] = _same
    post: Callable[[Any], Any] = _ident

    def full(self, *args: Any) -> Any:
        return self.post(self.call(*self.pre(*args)))


@dataclass(frozen=True)
class Lib:
    """A column: its framework (``torch``, ``jax``, ``numpy``), module, distribution, ops."""

    key: str
    label: str
    framework: str
    module: str
    dist: str
    ops: Callable[[], dict[str, Op]]
    jit: bool = False  # JAX: the timed call is ``jax.jit`` of the op
    timed: bool = True  # False: in the accuracy tables only
    accuracy: bool = True  # False: in the speed tables only (a variant of another column)
    note: str = ""
    extra: tuple[str, ...] = field(default=())  # more modules it needs


def xyzw(q: Any) -> Any:
    return q[..., [1, 2, 3, 0]]


def wxyz(q: Any) -> Any:
    return q[..., [3, 0, 1, 2]]


def reverse3(a: Any) -> Any:
    return a[..., [2, 1, 0]]


# -- the libraries' ops (imports inside: late binding) --------------------------------


def _posekit() -> dict[str, Op]:
    import posekit as pk

    return {
        "m2q": Op(pk.r2q, "r2q(R)"),
        "q2m": Op(pk.q2r, "q2r(q)"),
        "qmul": Op(pk.qqmul, "qqmul(q1, q2)"),
        "exp": Op(pk.trexp, "trexp(rv)"),
        "log": Op(partial(pk.trlog, twist=True), "trlog(R, twist=True)"),
        "rpy": Op(partial(pk.tr2rpy, order="zyx"), "tr2rpy(R, order='zyx')"),
    }


def _posekit_unchecked() -> dict[str, Op]:
    """posekit trusting its input, as the peers do: the readers with ``check=False``
    (matrix → quaternion, log); the other three operations have no check."""
    import posekit as pk

    ops = _posekit()
    ops["m2q"] = Op(partial(pk.r2q, check=False), "r2q(R, check=False)")
    ops["log"] = Op(partial(pk.trlog, twist=True, check=False), "trlog(R, twist=True, check=False)")
    return ops


def _posekit_generic() -> dict[str, Op]:
    """posekit's generic path on plain CPU tensors: the one a tensor that requires a
    gradient takes (the gradient itself is not recorded here, as in every column), which
    plain tensors leave for the NumPy path (``posekit.core._torch_cpu``)."""
    return {k: Op(_generic_path(op.call), op.text, op.pre, op.post) for k, op in _posekit().items()}


def _generic_path(f: Callable[..., Any]) -> Callable[..., Any]:
    def call(*args: Any) -> Any:
        from posekit.core import _torch_cpu

        _torch_cpu.ENABLED = False
        try:
            return f(*args)
        finally:
            _torch_cpu.ENABLED = True

    return call


def _roma() -> dict[str, Op]:
    import roma

    return {
        "m2q": Op(roma.rotmat_to_unitquat, "rotmat_to_unitquat(R) (xyzw)", post=wxyz),
        "q2m": Op(roma.unitquat_to_rotmat, "unitquat_to_rotmat(q) (xyzw)", pre=_xyzw1),
        "qmul": Op(roma.quat_product, "quat_product(q1, q2) (xyzw)", pre=_xyzw2, post=wxyz),
        "exp": Op(roma.rotvec_to_rotmat, "rotvec_to_rotmat(rv)"),
        "log": Op(roma.rotmat_to_rotvec, "rotmat_to_rotvec(R)"),
        "rpy": Op(partial(roma.rotmat_to_euler, "ZYX"), "rotmat_to_euler('ZYX', R)", post=reverse3),
    }


def _xyzw1(q: Any) -> tuple[Any]:
    return (xyzw(q),)


def _xyzw2(q1: Any, q2: Any) -> tuple[Any, Any]:
    return xyzw(q1), xyzw(q2)


def _kornia() -> dict[str, Op]:
    import kornia.geometry.conversions as kc
    from kornia.geometry.quaternion import Quaternion

    def rpy(q: Any) -> Any:
        import torch

        r, p, y = kc.euler_from_quaternion(q[..., 0], q[..., 1], q[..., 2], q[..., 3])
        return torch.stack((r, p, y), dim=-1)

    return {
        "m2q": Op(kc.rotation_matrix_to_quaternion, "rotation_matrix_to_quaternion(R) (wxyz)"),
        "q2m": Op(kc.quaternion_to_rotation_matrix, "quaternion_to_rotation_matrix(q) (wxyz)"),
        "qmul": Op(
            lambda a, b: (a * b).data,
            "Quaternion(q1) * Quaternion(q2) (wxyz; objects built beforehand)",
            pre=lambda a, b: (Quaternion(a), Quaternion(b)),
        ),
        "exp": Op(kc.axis_angle_to_rotation_matrix, "axis_angle_to_rotation_matrix(rv)"),
        "log": Op(kc.rotation_matrix_to_axis_angle, "rotation_matrix_to_axis_angle(R)"),
        "rpy": Op(
            lambda R: rpy(kc.rotation_matrix_to_quaternion(R)),
            "euler_from_quaternion(*rotation_matrix_to_quaternion(R)) (no matrix → Euler)",
        ),
    }


def _pypose() -> dict[str, Op]:
    import pypose as pp

    def tensor(r: Any) -> Any:
        return r.tensor() if hasattr(r, "tensor") else r

    return {
        "m2q": Op(lambda R: pp.mat2SO3(R).tensor(), "mat2SO3(R) (xyzw)", post=wxyz),
        "q2m": Op(
            lambda s: s.matrix(),
            "SO3(q).matrix() (xyzw; SO3 built beforehand)",
            pre=lambda q: (pp.SO3(xyzw(q)),),
            post=tensor,
        ),
        "qmul": Op(
            lambda a, b: (a * b).tensor(),
            "SO3(q1) * SO3(q2) (xyzw; objects built beforehand)",
            pre=lambda a, b: (pp.SO3(xyzw(a)), pp.SO3(xyzw(b))),
            post=wxyz,
        ),
        "exp": Op(
            lambda s: s.Exp().matrix(),
            "so3(rv).Exp().matrix() (so3 built beforehand)",
            pre=lambda rv: (pp.so3(rv),),
            post=tensor,
        ),
        "log": Op(lambda R: pp.mat2SO3(R).Log().tensor(), "mat2SO3(R).Log()"),
        "rpy": Op(lambda R: pp.mat2SO3(R).euler(), "mat2SO3(R).euler()", post=tensor),
    }


def _scipy(assume_valid: bool = True) -> dict[str, Op]:
    from scipy.spatial.transform import Rotation

    def m(R: Any) -> Any:
        return Rotation.from_matrix(R, assume_valid=assume_valid)

    fm = "Rotation.from_matrix(R, assume_valid=True)" if assume_valid else "Rotation.from_matrix(R)"

    def q(v: Any) -> Any:
        return Rotation.from_quat(v, scalar_first=True)

    return {
        "m2q": Op(
            lambda R: m(R).as_quat(scalar_first=True),
            f"{fm}.as_quat(scalar_first=True)",
        ),
        "q2m": Op(
            lambda v: q(v).as_matrix(), "Rotation.from_quat(q, scalar_first=True).as_matrix()"
        ),
        "qmul": Op(
            lambda a, b: (q(a) * q(b)).as_quat(scalar_first=True),
            "(from_quat(q1) * from_quat(q2)).as_quat(), scalar first",
        ),
        "exp": Op(
            lambda rv: Rotation.from_rotvec(rv).as_matrix(), "Rotation.from_rotvec(rv).as_matrix()"
        ),
        "log": Op(lambda R: m(R).as_rotvec(), f"{fm}.as_rotvec()"),
        "rpy": Op(
            lambda R: m(R).as_euler("ZYX"),
            f"{fm}.as_euler('ZYX')",
            post=reverse3,
        ),
    }


def _jaxlie() -> dict[str, Op]:
    import jax.numpy as jnp
    from jaxlie import SO3

    def rpy(R: Any) -> Any:
        a = SO3.from_matrix(R).as_rpy_radians()
        return jnp.stack((a.roll, a.pitch, a.yaw), axis=-1)

    return {
        "m2q": Op(lambda R: SO3.from_matrix(R).wxyz, "SO3.from_matrix(R).wxyz"),
        "q2m": Op(lambda q: SO3(q).as_matrix(), "SO3(q).as_matrix()"),
        "qmul": Op(lambda a, b: (SO3(a) @ SO3(b)).wxyz, "(SO3(q1) @ SO3(q2)).wxyz"),
        "exp": Op(lambda rv: SO3.exp(rv).as_matrix(), "SO3.exp(rv).as_matrix()"),
        "log": Op(lambda R: SO3.from_matrix(R).log(), "SO3.from_matrix(R).log()"),
        "rpy": Op(rpy, "SO3.from_matrix(R).as_rpy_radians()"),
    }


_NO_P3D = (
    "pytorch3d has no wheel for this platform in the package index (`pip download "
    "pytorch3d` finds no version), and its transforms are not vendored"
)

LIBS = (
    Lib(
        "posekit.torch",
        "posekit on torch",
        "torch",
        "posekit",
        "posekit",
        _posekit,
        note="plain CPU tensors (no gradient required) run on posekit's NumPy path, with its "
        "compiled kernels where numba is installed (the numba row above), one thread",
    ),
    Lib(
        "posekit.torch.nocheck",
        "posekit on torch, check=False",
        "torch",
        "posekit",
        "posekit",
        _posekit_unchecked,
        accuracy=False,
    ),
    Lib(
        "posekit.torch.generic",
        "posekit on torch, autograd path",
        "torch",
        "posekit",
        "posekit",
        _posekit_generic,
        accuracy=False,
        note="the generic path, which tensors that require a gradient take (plain CPU "
        "tensors take the NumPy path); timed without recording a gradient, as every column",
    ),
    Lib("roma", "roma", "torch", "roma", "roma", _roma),
    Lib("kornia", "kornia", "torch", "kornia", "kornia", _kornia),
    Lib("pypose", "pypose", "torch", "pypose", "pypose", _pypose),
    Lib(
        "scipy.torch",
        "scipy on torch",
        "torch",
        "scipy",
        "scipy",
        _scipy,
        note="SCIPY_ARRAY_API=1, set before scipy is imported",
    ),
    Lib(
        "scipy.torch.default",
        "scipy on torch, from_matrix default",
        "torch",
        "scipy",
        "scipy",
        partial(_scipy, False),
        timed=False,
        note="accuracy only: Rotation.from_matrix(R) without assume_valid (it orthogonalises)",
    ),
    Lib("pytorch3d", "pytorch3d", "torch", "pytorch3d.transforms", "pytorch3d", dict, note=_NO_P3D),
    Lib("posekit.jax", "posekit on JAX (jit)", "jax", "posekit", "posekit", _posekit, jit=True),
    Lib(
        "posekit.jax.nocheck",
        "posekit on JAX (jit), check=False",
        "jax",
        "posekit",
        "posekit",
        _posekit_unchecked,
        jit=True,
        accuracy=False,
    ),
    Lib("jaxlie", "jaxlie (jit)", "jax", "jaxlie", "jaxlie", _jaxlie, jit=True),
    Lib(
        "scipy.jax",
        "scipy on JAX",
        "jax",
        "scipy",
        "scipy",
        _scipy,
        note="SCIPY_ARRAY_API=1; eager (a Rotation cannot cross a jit boundary)",
    ),
    Lib(
        "scipy.jax.default",
        "scipy on JAX, from_matrix default",
        "jax",
        "scipy",
        "scipy",
        partial(_scipy, False),
        timed=False,
        note="accuracy only: Rotation.from_matrix(R) without assume_valid (it orthogonalises)",
    ),
    Lib("posekit.numpy", "posekit on NumPy", "numpy", "posekit", "posekit", _posekit),
)
BY_KEY = {lib.key: lib for lib in LIBS}
#: The frameworks, one measuring process each (posekit on NumPy runs in the torch one).
FRAMEWORKS = ("torch", "jax")
#: The posekit column every other column of a framework is compared with.
POSEKIT = {"torch": "posekit.torch", "jax": "posekit.jax", "numpy": "posekit.numpy"}
FRAMEWORK_MODULE = {"torch": "torch", "jax": "jax", "numpy": "numpy"}

_MISSING: dict[str, str | None] = {}


def missing(lib: Lib) -> str | None:
    """None if the library and its framework import, else why not (cached)."""
    if lib.key not in _MISSING:
        why: str | None = None
        for name in (FRAMEWORK_MODULE[lib.framework], lib.module, *lib.extra):
            try:
                importlib.import_module(name)
            except Exception as exc:  # any failure to import means: skip this column
                why = f"{type(exc).__name__}: {exc}"
                break
        if why is not None and lib.key == "pytorch3d":
            why = f"{why} ({_NO_P3D})"
        _MISSING[lib.key] = why
    return _MISSING[lib.key]


def version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"
