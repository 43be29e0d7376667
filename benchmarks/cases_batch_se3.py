"""Batch SE(3) cases: products of N poses, points, inverses, log and exp."""

from __future__ import annotations

from functools import partial

import numpy as np

import posekit as pk

from . import floors_numpy as fn
from . import inputs as ins
from .cases_batch import PT, PTR, SE3, SO3, V, batch_case
from .peers import bound, nq_array, resolve, rigid, v_first, w_first
from .registry import Case, Inputs, Timed, rebuilds, same, to_array
from .variants import (
    as_matrix,
    columns_to_rows,
    euclidean,
    obj_method,
    obj_product,
    obj_times,
    pk_class,
    rigid_from_matrix,
    rotation_from_matrix,
    sm_array,
)


def _pt_concat(x: Inputs) -> Timed:
    # concat_many_to_many(A2B, B2C) is B2C @ A2B, elementwise
    return partial(resolve(f"{PTR}:concat_many_to_many"), x["T2"], x["T1"])


def compose_cases() -> list[Case]:
    return [
        batch_case(
            "compose_so3",
            "SO3 * SO3, N x N",
            ("R1", "R2"),
            same,
            [
                V(
                    "posekit",
                    "SO3(R1) * SO3(R2)",
                    obj_product(pk_class("SO3"), "R1", "R2"),
                    to_array,
                    needs="SO3",
                ),
                V("numpy", "R1 @ R2", bound(np.matmul, "R1", "R2")),
                V("spatialmath", "SO3 * SO3", obj_product(SO3, "R1", "R2"), sm_array),
                V(
                    "scipy",
                    "Rotation * Rotation",
                    obj_product(rotation_from_matrix, "R1", "R2"),
                    as_matrix,
                ),
            ],
        ),
        batch_case(
            "compose_se3",
            "SE3 * SE3, N x N",
            ("T1", "T2"),
            same,
            [
                V(
                    "posekit",
                    "SE3(T1) * SE3(T2)",
                    obj_product(pk_class("SE3"), "T1", "T2"),
                    to_array,
                    needs="SE3",
                ),
                V("numpy", "T1 @ T2", bound(np.matmul, "T1", "T2")),
                V("spatialmath", "SE3 * SE3", obj_product(SE3, "T1", "T2"), sm_array),
                V(
                    "scipy",
                    "RigidTransform * RigidTransform",
                    obj_product(rigid_from_matrix, "T1", "T2"),
                    as_matrix,
                ),
                V("pytransform3d", "concat_many_to_many(T2, T1)", _pt_concat),
            ],
        ),
    ]


def _nq_points(x: Inputs) -> Timed:
    rotate = resolve("quaternion:rotate_vectors")
    q, t, P = nq_array(pk.r2q(x["Tone"])), x["Tone"][:3, 3].copy(), x["p"]
    return lambda: rotate(q, P) + t


def _pt_points(x: Inputs) -> Timed:
    ph = resolve(f"{PT}:vectors_to_points")(x["p"])
    return partial(resolve(f"{PT}:transform"), x["Tone"], ph)


def _smb_points(x: Inputs) -> Timed:
    return partial(resolve("spatialmath.base:homtrans"), x["Tone"], x["p"].T)


def point_cases() -> list[Case]:
    cols = np.transpose
    return [
        batch_case(
            "points_1xN",
            "homtrans(T, P): one pose, N points",
            ("Tone", "p"),
            same,
            [
                V("posekit", "homtrans(T, P)", bound("posekit:homtrans", "Tone", "p")),
                V("numpy", "P @ R.T + t", bound(fn.homtrans, "Tone", "p")),
                V("spatialmath.base", "homtrans(T, P.T).T", _smb_points, columns_to_rows),
                V(
                    "spatialmath",
                    "SE3(T) * P.T",
                    obj_times(SE3, "Tone", "p", cols),
                    columns_to_rows,
                ),
                V(
                    "scipy",
                    "RigidTransform.apply(P)",
                    obj_method(rigid_from_matrix, "Tone", "apply", "p"),
                ),
                V("pytransform3d", "transform(T, vectors_to_points(P))", _pt_points, euclidean),
                V("quaternion", "rotate_vectors(q, P) + t", _nq_points),
            ],
        ),
        batch_case(
            "points_NxN",
            "homtrans(T, P): N poses, N points",
            ("T", "p"),
            same,
            [
                V("posekit", "homtrans(T, P)", bound("posekit:homtrans", "T", "p")),
                V("numpy", "einsum('nij,nj->ni') + t", bound(fn.homtrans, "T", "p")),
                V("spatialmath", "SE3(T) * P.T", obj_times(SE3, "T", "p", cols), columns_to_rows),
                V(
                    "scipy",
                    "RigidTransform.apply(P)",
                    obj_method(rigid_from_matrix, "T", "apply", "p"),
                ),
            ],
        ),
        batch_case(
            "points_cls",
            "SE3 * P: N poses, N points (class)",
            ("T", "p"),
            same,
            [
                V(
                    "posekit",
                    "SE3(T) * P",
                    obj_times(pk_class("SE3"), "T", "p"),
                    to_array,
                    needs="SE3",
                ),
                V("numpy", "einsum('nij,nj->ni') + t", bound(fn.homtrans, "T", "p")),
                V(
                    "scipy",
                    "RigidTransform.apply(P)",
                    obj_method(rigid_from_matrix, "T", "apply", "p"),
                ),
            ],
        ),
    ]


def _scipy_exp(x: Inputs) -> Timed:
    return partial(rigid().from_exp_coords, w_first(x["xi"]))


def _pt_exp(x: Inputs) -> Timed:
    f = resolve(f"{PTR}:transforms_from_exponential_coordinates")
    return partial(f, w_first(x["xi"]))


def se3_cases() -> list[Case]:
    return [
        batch_case(
            "trinv",
            "trinv(T)",
            ("T",),
            same,
            [
                V("posekit", "trinv(T)", bound("posekit:trinv", "T")),
                V("numpy", "closed form on views", bound(fn.trinv, "T")),
                V("spatialmath", "SE3(T).inv()", obj_method(SE3, "T", "inv"), sm_array),
                V(
                    "scipy",
                    "RigidTransform.inv()",
                    obj_method(rigid_from_matrix, "T", "inv"),
                    as_matrix,
                ),
                V("pytransform3d", "invert_transforms(T)", bound(f"{PTR}:invert_transforms", "T")),
            ],
        ),
        batch_case(
            "trinv_cls",
            "SE3.inv() (class)",
            ("T",),
            same,
            [
                V(
                    "posekit",
                    "SE3(T).inv()",
                    obj_method(pk_class("SE3"), "T", "inv"),
                    to_array,
                    needs="SE3",
                ),
                V("numpy", "closed form on views", bound(fn.trinv, "T")),
                V(
                    "scipy",
                    "RigidTransform.inv()",
                    obj_method(rigid_from_matrix, "T", "inv"),
                    as_matrix,
                ),
            ],
        ),
        batch_case(
            "trlog",
            "trlog(T) as twists",
            ("T",),
            rebuilds("T", fn.trexp),
            [
                V(
                    "posekit",
                    "trlog(T, twist=True)",
                    bound("posekit:trlog", "T", twist=True),
                    needs="trlog",
                ),
                V(
                    "posekit.nocheck",
                    "trlog(T, twist=True, check=False)",
                    bound("posekit:trlog", "T", twist=True, check=False),
                    needs="trlog",
                ),
                V("numpy", "np Shepperd, V⁻¹ t", bound(fn.trlog, "T")),
                V(
                    "spatialmath",
                    "SE3(T).log(twist=True)",
                    obj_method(SE3, "T", "log", twist=True),
                    np.asarray,
                ),
                V(
                    "scipy",
                    "RigidTransform.as_exp_coords()",
                    obj_method(rigid_from_matrix, "T", "as_exp_coords"),
                    v_first,
                ),
                V(
                    "pytransform3d",
                    "exponential_coordinates_from_transforms(T)",
                    bound(f"{PTR}:exponential_coordinates_from_transforms", "T"),
                    v_first,
                ),
            ],
            ins.transform_edges,
        ),
        batch_case(
            "trexp",
            "trexp(twists)",
            ("xi",),
            same,
            [
                V("posekit", "trexp(xi)", bound("posekit:trexp", "xi"), needs="trexp"),
                V("numpy", "np Rodrigues, V v", bound(fn.trexp, "xi")),
                V("spatialmath", "SE3.Exp(xi)", bound("spatialmath:SE3.Exp", "xi"), sm_array),
                V("scipy", "RigidTransform.from_exp_coords((ω, v))", _scipy_exp, as_matrix),
                V("pytransform3d", "transforms_from_exponential_coordinates((ω, v))", _pt_exp),
            ],
            ins.twist_edges,
        ),
    ]
