"""Batch cases: N poses at once, nanoseconds per element and peak extra memory.

The same conventions as the single-pose cases: inputs held beforehand in the container
that stores them (spatialmath's lists of matrices, scipy's ``Rotation`` for products,
numpy-quaternion arrays), conversions through a constructor timed whole.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from functools import partial
from typing import Any

import numpy as np

import posekit as pk

from . import floors_copy
from . import floors_numpy as fn
from . import inputs as ins
from .peers import (
    axis_angle_split,
    bound,
    nq_array,
    nq_floats,
    resolve,
    rotation,
    rotvec_split,
)
from .registry import (
    Case,
    Edge,
    Inputs,
    Timed,
    Variant,
    numpy_path,
    rebuilds_rotation,
    same,
    same_quaternion,
)
from .variants import (
    as_quat,
    named,
    obj_attr,
    obj_method,
    obj_product,
    reverse,
    rotation_from_quat,
    scipy_chain,
    sm_array,
    sm_unchecked,
    sm_vec,
)

V = Variant
PBR = "pytransform3d.batch_rotations"
PTR = "pytransform3d.trajectories"
PT = "pytransform3d.transformations"
NQ_Q = "q = quaternion.from_float_array(q)"
NQ_QQ = "q1, q2 = quaternion.from_float_array(q1), from_float_array(q2)"
SO3 = sm_unchecked("SO3")
SE3 = sm_unchecked("SE3")


def batch_case(
    name: str,
    title: str,
    keys: tuple[str, ...],
    error: Callable[[Inputs, Any, Any], float],
    variants: list[Variant],
    edges: Callable[[], list[Edge]] | None = None,
) -> Case:
    """A batch case on the inputs ``keys``; ``edges`` are single-pose special inputs."""
    make = ins.make(*keys)
    mine = [numpy_path(v) for v in variants if v.lib == "posekit"][:1]
    copy = [floors_copy.variant(v) for v in variants if v.lib == "posekit"][:1]
    return Case(
        name,
        title,
        "batch",
        "batch",
        make,
        error,
        (*variants[:1], *mine, *variants[1:], *copy),
        ins.batch_edges(edges, make) if edges is not None else (lambda: []),
    )


def _scipy_rotx(x: Inputs) -> Timed:
    rot, t = rotation(), x["theta"][:, None]
    return lambda: rot.from_euler("x", t).as_matrix()


def _sm_uq_factory() -> object:
    """spatialmath's UnitQuaternion of N quaternions (it takes a list of them, not (N, 4))."""
    uq = resolve("spatialmath:UnitQuaternion")
    return lambda q: uq(list(q), check=False)


_sm_uq = named("spatialmath.UnitQuaternion(list({}), check=False)", _sm_uq_factory)


def _sm_r2q(x: Inputs) -> Timed:
    uq = resolve("spatialmath:UnitQuaternion")
    return partial(uq, resolve("spatialmath:SO3")(x["R"], check=False))


def _rotvec(x: Inputs) -> np.ndarray:
    return x["theta"][..., None] * x["v"]


def _scipy_rotvec(x: Inputs) -> Timed:
    rot, rv = rotation(), _rotvec(x)
    return lambda: rot.from_rotvec(rv).as_matrix()


def _pt_rotvec(x: Inputs) -> Timed:
    return partial(resolve(f"{PBR}:matrices_from_compact_axis_angles"), _rotvec(x))


def _sm_rpy(x: Inputs) -> Timed:
    return partial(
        resolve("spatialmath:SO3.RPY"), np.ascontiguousarray(x["angles"][..., ::-1]), order="xyz"
    )


def _angle_cases() -> list[Case]:
    return [
        batch_case(
            "rotx",
            "rotx(θ)",
            ("theta",),
            same,
            [
                V("posekit", "rotx(θ)", bound("posekit:rotx", "theta")),
                V("numpy", "np.cos/sin into zeros", bound(fn.rotx, "theta")),
                V("spatialmath", "SO3.Rx(θ)", bound("spatialmath:SO3.Rx", "theta"), sm_array),
                V(
                    "scipy",
                    "Rotation.from_euler('x', θ[:, None]).as_matrix()",
                    _scipy_rotx,
                ),
                V(
                    "pytransform3d",
                    "active_matrices_from_angles(0, θ)",
                    bound(f"{PBR}:active_matrices_from_angles", 0, "theta"),
                ),
            ],
            ins.angle_edges,
        ),
        batch_case(
            "eul2r",
            "eul2r(angles)",
            ("angles",),
            same,
            [
                V("posekit", "eul2r(angles)", bound("posekit:eul2r", "angles")),
                V("numpy", "np trig, entries", bound(fn.eul2r, "angles")),
                V(
                    "spatialmath",
                    "SO3.Eul(angles)",
                    bound("spatialmath:SO3.Eul", "angles"),
                    sm_array,
                ),
                V(
                    "scipy",
                    "Rotation.from_euler('ZYZ', angles).as_matrix()",
                    scipy_chain("from_euler", "angles", "ZYZ"),
                ),
                V(
                    "pytransform3d",
                    "active_matrices_from_intrinsic_euler_angles(2, 1, 2, e)",
                    bound(f"{PBR}:active_matrices_from_intrinsic_euler_angles", 2, 1, 2, "angles"),
                ),
            ],
            ins.angle_edges,
        ),
        batch_case(
            "tr2eul",
            "tr2eul(R)",
            ("R",),
            rebuilds_rotation("R", pk.eul2r),
            [
                V("posekit", "tr2eul(R)", bound("posekit:tr2eul", "R")),
                V(
                    "posekit.nocheck",
                    "tr2eul(R, check=False)",
                    bound("posekit:tr2eul", "R", check=False),
                ),
                V("numpy", "np.arctan2 on views", bound(fn.tr2eul, "R")),
                V("spatialmath", "SO3(R).eul()", obj_method(SO3, "R", "eul")),
                V(
                    "scipy",
                    "Rotation.from_matrix(R).as_euler('ZYZ')",
                    scipy_chain("from_matrix", "R", out="as_euler", out_args=("ZYZ",)),
                ),
                V(
                    "scipy.fast",
                    "Rotation.from_matrix(R, assume_valid=True).as_euler('ZYZ')",
                    scipy_chain(
                        "from_matrix", "R", out="as_euler", out_args=("ZYZ",), assume_valid=True
                    ),
                ),
            ],
            ins.rotation_edges,
        ),
        batch_case(
            "rpy2r",
            "rpy2r(angles), order xyz",
            ("angles",),
            same,
            [
                V("posekit", "rpy2r(angles)", bound("posekit:rpy2r", "angles")),
                V("numpy", "np trig, entries", bound(fn.rpy2r, "angles")),
                V("spatialmath", "SO3.RPY(angles[:, ::-1], order='xyz')", _sm_rpy, sm_array),
                V(
                    "scipy",
                    "Rotation.from_euler('XYZ', angles).as_matrix()",
                    scipy_chain("from_euler", "angles", "XYZ"),
                ),
                V(
                    "pytransform3d",
                    "active_matrices_from_intrinsic_euler_angles(0, 1, 2, e)",
                    bound(f"{PBR}:active_matrices_from_intrinsic_euler_angles", 0, 1, 2, "angles"),
                ),
            ],
            ins.angle_edges,
        ),
        batch_case(
            "tr2rpy",
            "tr2rpy(R), order xyz",
            ("R",),
            rebuilds_rotation("R", pk.rpy2r),
            [
                V("posekit", "tr2rpy(R)", bound("posekit:tr2rpy", "R")),
                V(
                    "posekit.nocheck",
                    "tr2rpy(R, check=False)",
                    bound("posekit:tr2rpy", "R", check=False),
                ),
                V("numpy", "np.arctan2 on views", bound(fn.tr2rpy, "R")),
                V(
                    "spatialmath",
                    "SO3(R).rpy(order='xyz')[:, ::-1]",
                    obj_method(SO3, "R", "rpy", order="xyz"),
                    reverse,
                ),
                V(
                    "scipy",
                    "Rotation.from_matrix(R).as_euler('XYZ')",
                    scipy_chain("from_matrix", "R", out="as_euler", out_args=("XYZ",)),
                ),
                V(
                    "scipy.fast",
                    "Rotation.from_matrix(R, assume_valid=True).as_euler('XYZ')",
                    scipy_chain(
                        "from_matrix", "R", out="as_euler", out_args=("XYZ",), assume_valid=True
                    ),
                ),
            ],
            ins.rotation_edges,
        ),
        batch_case(
            "angvec2r",
            "angvec2r(θ, v)",
            ("theta", "v"),
            same,
            [
                V("posekit", "angvec2r(θ, v)", bound("posekit:angvec2r", "theta", "v")),
                V("numpy", "np Rodrigues", bound(fn.angvec2r, "theta", "v")),
                V("scipy", "Rotation.from_rotvec(θ v).as_matrix()", _scipy_rotvec),
                V("pytransform3d", "matrices_from_compact_axis_angles(θ v)", _pt_rotvec),
            ],
            ins.angvec_edges,
        ),
        batch_case(
            "tr2angvec",
            "tr2angvec(R)",
            ("R",),
            rebuilds_rotation("R", lambda g: pk.angvec2r(*g)),
            [
                V("posekit", "tr2angvec(R)", bound("posekit:tr2angvec", "R")),
                V(
                    "posekit.nocheck",
                    "tr2angvec(R, check=False)",
                    bound("posekit:tr2angvec", "R", check=False),
                ),
                V("numpy", "np Shepperd, arctan2", bound(fn.tr2angvec, "R")),
                V("spatialmath", "SO3(R).angvec()", obj_method(SO3, "R", "angvec")),
                V(
                    "scipy",
                    "Rotation.from_matrix(R).as_rotvec()",
                    scipy_chain("from_matrix", "R", out="as_rotvec"),
                    rotvec_split,
                ),
                V(
                    "scipy.fast",
                    "Rotation.from_matrix(R, assume_valid=True).as_rotvec()",
                    scipy_chain("from_matrix", "R", out="as_rotvec", assume_valid=True),
                    rotvec_split,
                ),
                V(
                    "pytransform3d",
                    "axis_angles_from_matrices(R)",
                    bound(f"{PBR}:axis_angles_from_matrices", "R"),
                    axis_angle_split,
                ),
            ],
            ins.rotation_edges,
        ),
    ]


def _nq_q2r(x: Inputs) -> Timed:
    return partial(resolve("quaternion:as_rotation_matrix"), nq_array(x["q"]))


def _nq_qq(x: Inputs) -> Timed:
    return partial(operator.mul, nq_array(x["q1"]), nq_array(x["q2"]))


def _quaternion_cases() -> list[Case]:
    return [
        batch_case(
            "r2q",
            "r2q(R)",
            ("R",),
            same_quaternion,
            [
                V("posekit", "r2q(R)", bound("posekit:r2q", "R")),
                V(
                    "posekit.nocheck",
                    "r2q(R, check=False)",
                    bound("posekit:r2q", "R", check=False),
                ),
                V("numpy", "np Shepperd (np.choose)", bound(fn.r2q, "R")),
                V(
                    "spatialmath",
                    "UnitQuaternion(SO3(R))",
                    _sm_r2q,
                    sm_vec,
                ),
                V(
                    "scipy",
                    "Rotation.from_matrix(R).as_quat(scalar_first=True)",
                    scipy_chain(
                        "from_matrix", "R", out="as_quat", out_kwargs={"scalar_first": True}
                    ),
                ),
                V(
                    "scipy.fast",
                    "Rotation.from_matrix(R, assume_valid=True).as_quat(scalar_first=True)",
                    scipy_chain(
                        "from_matrix",
                        "R",
                        out="as_quat",
                        out_kwargs={"scalar_first": True},
                        assume_valid=True,
                    ),
                ),
                V(
                    "pytransform3d",
                    "quaternions_from_matrices(R)",
                    bound(f"{PBR}:quaternions_from_matrices", "R"),
                ),
                V(
                    "quaternion",
                    "from_rotation_matrix(R, nonorthogonal=False)",
                    bound("quaternion:from_rotation_matrix", "R", nonorthogonal=False),
                    nq_floats,
                ),
            ],
            ins.rotation_edges,
        ),
        batch_case(
            "q2r",
            "q2r(q)",
            ("q",),
            same,
            [
                V("posekit", "q2r(q)", bound("posekit:q2r", "q")),
                V("numpy", "np entries", bound(fn.q2r, "q")),
                V(
                    "spatialmath",
                    "UnitQuaternion(q).R",
                    obj_attr(_sm_uq, "q", "R"),
                ),
                V(
                    "scipy",
                    "Rotation.from_quat(q, scalar_first=True).as_matrix()",
                    scipy_chain("from_quat", "q", scalar_first=True),
                ),
                V(
                    "scipy.fast",
                    "Rotation.as_matrix()",
                    obj_method(rotation_from_quat, "q", "as_matrix"),
                ),
                V(
                    "pytransform3d",
                    "matrices_from_quaternions(q)",
                    bound(f"{PBR}:matrices_from_quaternions", "q"),
                ),
                V("quaternion", "as_rotation_matrix(q)", _nq_q2r, setup=NQ_Q),
            ],
            ins.quaternion_edges,
        ),
        batch_case(
            "qqmul",
            "qqmul(q1, q2)",
            ("q1", "q2"),
            same_quaternion,
            [
                V("posekit", "qqmul(q1, q2)", bound("posekit:qqmul", "q1", "q2")),
                V("numpy", "np Hamilton", bound(fn.qqmul, "q1", "q2")),
                V(
                    "spatialmath",
                    "UnitQuaternion * UnitQuaternion",
                    obj_product(_sm_uq, "q1", "q2"),
                    sm_vec,
                ),
                V(
                    "scipy",
                    "Rotation * Rotation",
                    obj_product(rotation_from_quat, "q1", "q2"),
                    as_quat,
                ),
                V(
                    "pytransform3d",
                    "batch_concatenate_quaternions(q1, q2)",
                    bound(f"{PBR}:batch_concatenate_quaternions", "q1", "q2"),
                ),
                V("quaternion", "quaternion * quaternion", _nq_qq, nq_floats, setup=NQ_QQ),
            ],
        ),
    ]


def cases() -> list[Case]:
    """Every batch case, in table order."""
    from .cases_batch32 import float32_cases
    from .cases_batch_se3 import compose_cases, point_cases, se3_cases

    float64 = [
        *_angle_cases(),
        *_quaternion_cases(),
        *compose_cases(),
        *point_cases(),
        *se3_cases(),
    ]
    return [*float64, *float32_cases(float64)]


#: The two conversions of the scaling sweep.
SWEEP = ("r2q", "q2r")
