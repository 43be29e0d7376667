"""Single-pose conversion cases: microseconds per call.

Conversions take arrays and return arrays. For a class-based library the input is held in
the library's own container beforehand when that container stores the input
representation (spatialmath's ``SO3`` holds the matrix, so ``SO3(R).eul()`` times
``.eul()``), and the constructor is part of the timed call when it converts (scipy's
``Rotation`` holds a quaternion, so ``Rotation.from_matrix(R).as_euler(...)`` is timed
whole).
"""

from __future__ import annotations

import operator
from functools import partial
from typing import Any

import numpy as np

import posekit as pk

from . import floors_math as fm
from . import floors_numpy as fn
from . import inputs as ins
from .peers import axis_angle_split, bound, nq_array, nq_floats, resolve, rotation, rotvec_split
from .registry import Case, Inputs, Timed, Variant, rebuilds_rotation, same, same_quaternion
from .variants import (
    as_quat,
    obj_attr,
    obj_method,
    obj_product,
    reverse,
    rotation_from_quat,
    scipy_chain,
    sm_array,
    sm_class,
    sm_vec,
    swap_pair,
)

V = Variant
NQ_Q = "q = quaternion.from_float_array(q)"
NQ_QQ = "q1, q2 = quaternion.from_float_array(q1), from_float_array(q2)"
SMB = "spatialmath.base"
PR = "pytransform3d.rotations"


def _scipy_rotvec(x: Inputs) -> Timed:
    rot, rv = rotation(), x["theta"] * x["v"]
    return lambda: rot.from_rotvec(rv).as_matrix()


def _pt_axis_angle(x: Inputs) -> Timed:
    return partial(resolve(f"{PR}:matrix_from_axis_angle"), np.append(x["v"], x["theta"]))


def _nq_q2r(x: Inputs) -> Timed:
    return partial(resolve("quaternion:as_rotation_matrix"), nq_array(x["q"]))


def _nq_qq(x: Inputs) -> Timed:
    return partial(operator.mul, nq_array(x["q1"]), nq_array(x["q2"]))


def _rotx() -> Case:
    return Case(
        "rotx",
        "rotx(θ)",
        "single",
        "conversion",
        ins.make("theta"),
        same,
        (
            V("posekit", "rotx(θ)", bound("posekit:rotx", "theta")),
            V("math", "math.cos/sin, np.array", bound(fm.rotx, "theta")),
            V("numpy", "np.cos/sin into zeros", bound(fn.rotx, "theta")),
            V(SMB, "rotx(θ)", bound(f"{SMB}:rotx", "theta")),
            V("spatialmath", "SO3.Rx(θ)", bound("spatialmath:SO3.Rx", "theta"), sm_array),
            V(
                "scipy",
                "Rotation.from_euler('x', θ).as_matrix()",
                scipy_chain("from_euler", "theta", "x"),
            ),
            V(
                "pytransform3d",
                "active_matrix_from_angle(0, θ)",
                bound(f"{PR}:active_matrix_from_angle", 0, "theta"),
            ),
        ),
        ins.angle_edges,
    )


def _three_angles(name: str, seq: str, title: str) -> Case:
    """eul2r (ZYZ) or rpy2r (order xyz, = scipy 'XYZ'); spatialmath's rpy is positional."""
    zyz = seq == "ZYZ"
    abc = ("a", "b", "c") if zyz else ("c", "b", "a")
    sm_call = "Eul" if zyz else "RPY"
    sm_kw: dict[str, Any] = {} if zyz else {"order": "xyz"}
    axes = (2, 1, 2) if zyz else (0, 1, 2)
    floor_m, floor_n = (fm.eul2r, fn.eul2r) if zyz else (fm.rpy2r, fn.rpy2r)
    args = "φ, θ, ψ" if zyz else "r, p, y"
    sm_args = args if zyz else "y, p, r, order='xyz'"
    return Case(
        name,
        title,
        "single",
        "conversion",
        ins.make("angles"),
        same,
        (
            V("posekit", f"{name}({args})", bound(f"posekit:{name}", "a", "b", "c")),
            V("math", "math trig, np.array", bound(floor_m, "a", "b", "c")),
            V("numpy", "np trig on a (3,) array", bound(floor_n, "angles")),
            V(SMB, f"{name}({sm_args})", bound(f"{SMB}:{name}", *abc, **sm_kw)),
            V(
                "spatialmath",
                f"SO3.{sm_call}({sm_args})",
                bound(f"spatialmath:SO3.{sm_call}", *abc, **sm_kw),
                sm_array,
            ),
            V(
                "scipy",
                f"Rotation.from_euler('{seq}', angles).as_matrix()",
                scipy_chain("from_euler", "angles", seq),
            ),
            V(
                "transforms3d",
                f"euler2mat({args}, 'r{seq.lower()}')",
                bound("transforms3d.euler:euler2mat", "a", "b", "c", axes=f"r{seq.lower()}"),
            ),
            V(
                "pytransform3d",
                f"matrix_from_euler(angles, {', '.join(map(str, axes))}, False)",
                bound(f"{PR}:matrix_from_euler", "angles", *axes, False),
            ),
        ),
        ins.angle_edges,
    )


def _angvec2r() -> Case:
    return Case(
        "angvec2r",
        "angvec2r(θ, v)",
        "single",
        "conversion",
        ins.make("theta", "v"),
        same,
        (
            V("posekit", "angvec2r(θ, v)", bound("posekit:angvec2r", "theta", "v")),
            V("math", "math Rodrigues", bound(fm.angvec2r, "theta", "v")),
            V("numpy", "np Rodrigues", bound(fn.angvec2r, "theta", "v")),
            V(SMB, "angvec2r(θ, v)", bound(f"{SMB}:angvec2r", "theta", "v")),
            V(
                "spatialmath",
                "SO3.AngVec(θ, v)",
                bound("spatialmath:SO3.AngVec", "theta", "v"),
                sm_array,
            ),
            V("scipy", "Rotation.from_rotvec(θ v).as_matrix()", _scipy_rotvec),
            V(
                "transforms3d",
                "axangle2mat(v, θ)",
                bound("transforms3d.axangles:axangle2mat", "v", "theta"),
            ),
            V("pytransform3d", "matrix_from_axis_angle((*v, θ))", _pt_axis_angle),
        ),
        ins.angvec_edges,
    )


def _angles_of(name: str, seq: str, title: str) -> Case:
    """tr2eul (ZYZ) or tr2rpy (order xyz), checked by rebuilding R from the angles."""
    zyz = seq == "ZYZ"
    axes = (2, 1, 2) if zyz else (0, 1, 2)
    floor_m, floor_n = (fm.tr2eul, fn.tr2eul) if zyz else (fm.tr2rpy, fn.tr2rpy)
    sm_kw: dict[str, Any] = {} if zyz else {"order": "xyz"}
    sm_read = (lambda a: np.asarray(a, dtype=float)) if zyz else reverse
    tail = "" if zyz else "[::-1]"
    sm_name = "eul" if zyz else "rpy"
    kw = "" if zyz else "order='xyz'"
    return Case(
        name,
        title,
        "single",
        "conversion",
        ins.make("R"),
        rebuilds_rotation("R", pk.eul2r if zyz else pk.rpy2r),
        (
            V("posekit", f"{name}(R)", bound(f"posekit:{name}", "R")),
            V(
                "posekit.nocheck",
                f"{name}(R, check=False)",
                bound(f"posekit:{name}", "R", check=False),
            ),
            V("math", "tolist, math.atan2", bound(floor_m, "R")),
            V("numpy", "np.arctan2 on views", bound(floor_n, "R")),
            V(
                SMB,
                f"{name}(R{', ' + kw if kw else ''}){tail}",
                bound(f"{SMB}:{name}", "R", **sm_kw),
                sm_read,
            ),
            V(
                "spatialmath",
                f"SO3(R).{sm_name}({kw}){tail}",
                obj_method(sm_class("SO3"), "R", sm_name, **sm_kw),
                sm_read,
            ),
            V(
                "scipy",
                f"Rotation.from_matrix(R).as_euler('{seq}')",
                scipy_chain("from_matrix", "R", out="as_euler", out_args=(seq,)),
            ),
            V(
                "scipy.fast",
                f"Rotation.from_matrix(R, assume_valid=True).as_euler('{seq}')",
                scipy_chain("from_matrix", "R", out="as_euler", out_args=(seq,), assume_valid=True),
            ),
            V(
                "transforms3d",
                f"mat2euler(R, 'r{seq.lower()}')",
                bound("transforms3d.euler:mat2euler", "R", axes=f"r{seq.lower()}"),
                np.array,
            ),
            V(
                "pytransform3d",
                f"euler_from_matrix(R, {', '.join(map(str, axes))}, False)",
                bound(f"{PR}:euler_from_matrix", "R", *axes, False),
            ),
        ),
        ins.rotation_edges,
    )


def _tr2angvec() -> Case:
    return Case(
        "tr2angvec",
        "tr2angvec(R)",
        "single",
        "conversion",
        ins.make("R"),
        rebuilds_rotation("R", lambda g: pk.angvec2r(*g)),
        (
            V("posekit", "tr2angvec(R)", bound("posekit:tr2angvec", "R")),
            V(
                "posekit.nocheck",
                "tr2angvec(R, check=False)",
                bound("posekit:tr2angvec", "R", check=False),
            ),
            V("math", "math Shepperd, atan2", bound(fm.tr2angvec, "R")),
            V("numpy", "np Shepperd, arctan2", bound(fn.tr2angvec, "R")),
            V(SMB, "tr2angvec(R)", bound(f"{SMB}:tr2angvec", "R")),
            V("spatialmath", "SO3(R).angvec()", obj_method(sm_class("SO3"), "R", "angvec")),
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
                "transforms3d",
                "mat2axangle(R)",
                bound("transforms3d.axangles:mat2axangle", "R"),
                swap_pair,
            ),
            V(
                "pytransform3d",
                "axis_angle_from_matrix(R)",
                bound(f"{PR}:axis_angle_from_matrix", "R"),
                axis_angle_split,
            ),
            V(
                "pytransform3d.fast",
                "axis_angle_from_matrix(R, check=False)",
                bound(f"{PR}:axis_angle_from_matrix", "R", check=False),
                axis_angle_split,
            ),
        ),
        ins.rotation_edges,
    )


def _r2q() -> Case:
    return Case(
        "r2q",
        "r2q(R)",
        "single",
        "conversion",
        ins.make("R"),
        same_quaternion,
        (
            V("posekit", "r2q(R)", bound("posekit:r2q", "R")),
            V("posekit.nocheck", "r2q(R, check=False)", bound("posekit:r2q", "R", check=False)),
            V("math", "math Shepperd", bound(fm.r2q, "R")),
            V("numpy", "np Shepperd (np.choose)", bound(fn.r2q, "R")),
            V(SMB, "r2q(R)", bound(f"{SMB}:r2q", "R")),
            V(
                "spatialmath",
                "SO3(R).UnitQuaternion()",
                obj_method(sm_class("SO3"), "R", "UnitQuaternion"),
                sm_vec,
            ),
            V(
                "scipy",
                "Rotation.from_matrix(R).as_quat(scalar_first=True)",
                scipy_chain("from_matrix", "R", out="as_quat", out_kwargs={"scalar_first": True}),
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
            V("transforms3d", "mat2quat(R)", bound("transforms3d.quaternions:mat2quat", "R")),
            V(
                "pytransform3d",
                "quaternion_from_matrix(R)",
                bound(f"{PR}:quaternion_from_matrix", "R"),
            ),
            V(
                "quaternion",
                "from_rotation_matrix(R, nonorthogonal=False)",
                bound("quaternion:from_rotation_matrix", "R", nonorthogonal=False),
                nq_floats,
            ),
        ),
        ins.rotation_edges,
    )


def _q2r() -> Case:
    return Case(
        "q2r",
        "q2r(q)",
        "single",
        "conversion",
        ins.make("q"),
        same,
        (
            V("posekit", "q2r(q)", bound("posekit:q2r", "q")),
            V("math", "math entries", bound(fm.q2r, "q")),
            V("numpy", "np entries", bound(fn.q2r, "q")),
            V(SMB, "q2r(q)", bound(f"{SMB}:q2r", "q")),
            V(
                "spatialmath",
                "UnitQuaternion(q).R",
                obj_attr(sm_class("UnitQuaternion"), "q", "R"),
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
            V("transforms3d", "quat2mat(q)", bound("transforms3d.quaternions:quat2mat", "q")),
            V(
                "pytransform3d",
                "matrix_from_quaternion(q)",
                bound(f"{PR}:matrix_from_quaternion", "q"),
            ),
            V("quaternion", "as_rotation_matrix(q)", _nq_q2r, setup=NQ_Q),
        ),
        ins.quaternion_edges,
    )


def _qqmul() -> Case:
    return Case(
        "qqmul",
        "qqmul(q1, q2)",
        "single",
        "product",
        ins.make("q1", "q2"),
        same_quaternion,
        (
            V("posekit", "qqmul(q1, q2)", bound("posekit:qqmul", "q1", "q2")),
            V("math", "math Hamilton", bound(fm.qqmul, "q1", "q2")),
            V("numpy", "np Hamilton", bound(fn.qqmul, "q1", "q2")),
            V(SMB, "qqmul(q1, q2)", bound(f"{SMB}:qqmul", "q1", "q2")),
            V(
                "spatialmath",
                "UnitQuaternion * UnitQuaternion",
                obj_product(sm_class("UnitQuaternion"), "q1", "q2"),
                sm_vec,
            ),
            V(
                "scipy",
                "Rotation * Rotation",
                obj_product(rotation_from_quat, "q1", "q2"),
                as_quat,
            ),
            V(
                "transforms3d",
                "qmult(q1, q2)",
                bound("transforms3d.quaternions:qmult", "q1", "q2"),
            ),
            V(
                "pytransform3d",
                "concatenate_quaternions(q1, q2)",
                bound(f"{PR}:concatenate_quaternions", "q1", "q2"),
            ),
            V("quaternion", "quaternion * quaternion", _nq_qq, nq_floats, setup=NQ_QQ),
        ),
    )


def cases() -> list[Case]:
    """Every single-pose case, in table order."""
    from .cases_se3 import se3_cases
    from .cases_single_tools import cases as tool_cases

    return [
        _rotx(),
        _three_angles("eul2r", "ZYZ", "eul2r(φ, θ, ψ)"),
        _angles_of("tr2eul", "ZYZ", "tr2eul(R)"),
        _three_angles("rpy2r", "XYZ", "rpy2r(r, p, y), order xyz"),
        _angles_of("tr2rpy", "XYZ", "tr2rpy(R), order xyz"),
        _angvec2r(),
        _tr2angvec(),
        _r2q(),
        _q2r(),
        _qqmul(),
        *se3_cases(),
        *tool_cases(),
    ]
