"""Single-pose SE(3) cases: products, inverses, points, construction, log/exp, interpolation.

Class variants build their objects beforehand and time the operation; the posekit classes
(``posekit.SE3``) and ``trlog``/``trexp`` are looked up when the case runs, so these cases
report "not available" until the names exist and run as soon as they do.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from functools import partial

import numpy as np

from . import floors_math as fm
from . import floors_numpy as fn
from . import inputs as ins
from .peers import bound, resolve, rigid, v_first, w_first
from .registry import Case, Inputs, Timed, Variant, rebuilds, same, to_array
from .variants import (
    as_matrix,
    euclidean,
    flat,
    obj_method,
    obj_product,
    obj_times,
    pk_class,
    rigid_from_matrix,
    sm_array,
    sm_class,
)

V = Variant
SMB = "spatialmath.base"
PT = "pytransform3d.transformations"
PK_SE3 = pk_class("SE3")
SM_SE3 = sm_class("SE3")


def _pt_concat(x: Inputs) -> Timed:
    # pytransform3d's concat(A2B, B2C) is B2C @ A2B
    return partial(resolve(f"{PT}:concat"), x["T2"], x["T1"])


def _pt_concat_fast(x: Inputs) -> Timed:
    return partial(resolve(f"{PT}:concat"), x["T2"], x["T1"], check=False)


def _pt_point(x: Inputs) -> Timed:
    return partial(resolve(f"{PT}:transform"), x["T"], np.append(x["p"], 1.0))


def _scipy_exp(x: Inputs) -> Timed:
    return partial(rigid().from_exp_coords, w_first(x["xi"]))


def _pt_exp(x: Inputs) -> Timed:
    f = resolve(f"{PT}:transform_from_exponential_coordinates")
    return partial(f, w_first(x["xi"]))


def _pt_exp_fast(x: Inputs) -> Timed:
    f = resolve(f"{PT}:transform_from_exponential_coordinates")
    return partial(f, w_first(x["xi"]), check=False)


def _pt_interp(x: Inputs) -> Timed:
    pq = resolve(f"{PT}:pq_from_transform")
    return partial(resolve(f"{PT}:pq_slerp"), pq(x["T1"]), pq(x["T2"]), x["s"])


def _pt_from_pq(r: object) -> np.ndarray:
    return np.asarray(resolve(f"{PT}:transform_from_pq")(r))


def _sm_interp(x: Inputs) -> Timed:
    se3 = resolve("spatialmath:SE3")
    return partial(se3(x["T1"]).interp, se3(x["T2"]), x["s"])


def _compose() -> list[Case]:
    two = ins.make("T1", "T2")
    return [
        Case(
            "compose_fn",
            "T1 @ T2 (arrays)",
            "single",
            "product",
            two,
            same,
            (
                V("posekit", "T1 @ T2", lambda x: partial(operator.matmul, x["T1"], x["T2"])),
                V("math", "tolist, 36 products, np.array", bound(fm.compose, "T1", "T2")),
                V("pytransform3d", "concat(T2, T1)", _pt_concat),
                V(
                    "pytransform3d.fast",
                    "concat(T2, T1, check=False)",
                    _pt_concat_fast,
                ),
            ),
        ),
        Case(
            "compose_cls",
            "SE3 * SE3",
            "single",
            "se3_product",
            two,
            same,
            (
                V("posekit", "SE3 * SE3", obj_product(PK_SE3, "T1", "T2"), to_array, needs="SE3"),
                V("numpy", "T1 @ T2", bound(fn.compose, "T1", "T2")),
                V("spatialmath", "SE3 * SE3", obj_product(SM_SE3, "T1", "T2"), sm_array),
                V(
                    "scipy",
                    "RigidTransform * RigidTransform",
                    obj_product(rigid_from_matrix, "T1", "T2"),
                    as_matrix,
                ),
            ),
        ),
    ]


def _inverse_and_points() -> list[Case]:
    one = ins.make("T")
    pose_point = ins.make("T", "p")
    return [
        Case(
            "trinv_fn",
            "trinv(T)",
            "single",
            "other",
            one,
            same,
            (
                V("posekit", "trinv(T)", bound("posekit:trinv", "T")),
                V("math", "tolist, closed form", bound(fm.trinv, "T")),
                V("numpy", "closed form on views", bound(fn.trinv, "T")),
                V(SMB, "trinv(T)", bound(f"{SMB}:trinv", "T")),
                V("pytransform3d", "invert_transform(T)", bound(f"{PT}:invert_transform", "T")),
                V(
                    "pytransform3d.fast",
                    "invert_transform(T, check=False)",
                    bound(f"{PT}:invert_transform", "T", check=False),
                ),
            ),
        ),
        Case(
            "trinv_cls",
            "SE3.inv()",
            "single",
            "other",
            one,
            same,
            (
                V("posekit", "SE3(T).inv()", obj_method(PK_SE3, "T", "inv"), to_array, needs="SE3"),
                V("numpy", "closed form on views", bound(fn.trinv, "T")),
                V("spatialmath", "SE3(T).inv()", obj_method(SM_SE3, "T", "inv"), sm_array),
                V(
                    "scipy",
                    "RigidTransform.inv()",
                    obj_method(rigid_from_matrix, "T", "inv"),
                    as_matrix,
                ),
            ),
        ),
        Case(
            "point_fn",
            "homtrans(T, p), one point",
            "single",
            "other",
            pose_point,
            same,
            (
                V("posekit", "homtrans(T, p)", bound("posekit:homtrans", "T", "p")),
                V("math", "tolist, 9 products", bound(fm.homtrans, "T", "p")),
                V("numpy", "p @ R.T + t", bound(fn.homtrans, "T", "p")),
                V(SMB, "homtrans(T, p)", bound(f"{SMB}:homtrans", "T", "p"), flat),
                V("pytransform3d", "transform(T, (*p, 1))", _pt_point, euclidean),
            ),
        ),
        Case(
            "point_cls",
            "SE3 * p, one point",
            "single",
            "other",
            pose_point,
            same,
            (
                V("posekit", "SE3(T) * p", obj_times(PK_SE3, "T", "p"), needs="SE3"),
                V("numpy", "p @ R.T + t", bound(fn.homtrans, "T", "p")),
                V("spatialmath", "SE3(T) * p", obj_times(SM_SE3, "T", "p"), flat),
                V(
                    "scipy",
                    "RigidTransform.apply(p)",
                    obj_method(rigid_from_matrix, "T", "apply", "p"),
                ),
            ),
        ),
    ]


def _construct() -> list[Case]:
    one = ins.make("T")
    return [
        Case(
            "se3_check",
            "SE3(T), checked",
            "single",
            "other",
            one,
            same,
            (
                V("posekit", "SE3(T)", bound("posekit:SE3", "T"), to_array, needs="SE3"),
                V("numpy", "|RᵀR - I|, det, last row", bound(fn.check_se3, "T")),
                V("spatialmath", "SE3(T)", bound("spatialmath:SE3", "T"), sm_array),
                V("scipy", "RigidTransform.from_matrix(T)", _rigid_from("T"), as_matrix),
                V("scipy.fast", RT_TRUSTED, _rigid_trusted, as_matrix),
                V("pytransform3d", "check_transform(T)", bound(f"{PT}:check_transform", "T")),
            ),
            ins.bad_transform_edges,
        ),
        Case(
            "se3_nocheck",
            "SE3(T, check=False)",
            "single",
            "other",
            one,
            same,
            (
                V(
                    "posekit",
                    "SE3(T, check=False)",
                    bound("posekit:SE3", "T", check=False),
                    to_array,
                    needs="SE3",
                ),
                V(
                    "spatialmath",
                    "SE3(T, check=False)",
                    bound("spatialmath:SE3", "T", check=False),
                    sm_array,
                ),
                V("scipy.fast", RT_TRUSTED, _rigid_trusted, as_matrix),
            ),
        ),
    ]


def _rigid_from(key: str) -> Callable[[Inputs], Timed]:
    def prepare(x: Inputs) -> Timed:
        return partial(rigid().from_matrix, x[key])

    return prepare


RT_TRUSTED = "RigidTransform(T, normalize=False, copy=False)"


def _rigid_trusted(x: Inputs) -> Timed:
    return partial(rigid(), x["T"], normalize=False, copy=False)


def _lie() -> list[Case]:
    return [
        Case(
            "trlog",
            "trlog(T) as a twist (v, ω)",
            "single",
            "conversion",
            ins.make("T"),
            rebuilds("T", fn.trexp),
            (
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
                V("math", "math Shepperd, V⁻¹ t", bound(fm.trlog, "T")),
                V("numpy", "np Shepperd, V⁻¹ t", bound(fn.trlog, "T")),
                V(SMB, "trlog(T, twist=True)", bound(f"{SMB}:trlog", "T", twist=True)),
                V(
                    "spatialmath",
                    "SE3(T).log(twist=True)",
                    obj_method(SM_SE3, "T", "log", twist=True),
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
                    "exponential_coordinates_from_transform(T)",
                    bound(f"{PT}:exponential_coordinates_from_transform", "T"),
                    v_first,
                ),
                V(
                    "pytransform3d.fast",
                    "exponential_coordinates_from_transform(T, check=False)",
                    bound(f"{PT}:exponential_coordinates_from_transform", "T", check=False),
                    v_first,
                ),
            ),
            ins.transform_edges,
        ),
        Case(
            "trexp",
            "trexp(twist (v, ω))",
            "single",
            "conversion",
            ins.make("xi"),
            same,
            (
                V("posekit", "trexp(xi)", bound("posekit:trexp", "xi"), needs="trexp"),
                V("math", "math Rodrigues, V v", bound(fm.trexp, "xi")),
                V("numpy", "np Rodrigues, V v", bound(fn.trexp, "xi")),
                V(SMB, "trexp(xi)", bound(f"{SMB}:trexp", "xi")),
                V("spatialmath", "SE3.Exp(xi)", bound("spatialmath:SE3.Exp", "xi"), sm_array),
                V("scipy", "RigidTransform.from_exp_coords((ω, v))", _scipy_exp, as_matrix),
                V("pytransform3d", "transform_from_exponential_coordinates((ω, v))", _pt_exp),
                V(
                    "pytransform3d.fast",
                    "transform_from_exponential_coordinates((ω, v), check=False)",
                    _pt_exp_fast,
                ),
            ),
            ins.twist_edges,
        ),
        Case(
            "trinterp",
            "trinterp(T0, T1, s)",
            "single",
            "other",
            ins.make("T1", "T2", "s"),
            same,
            (
                V(
                    "posekit",
                    "trinterp(T0, T1, s)",
                    bound("posekit:trinterp", "T1", "T2", "s"),
                    needs="trinterp",
                ),
                V("math", "math Shepperd, slerp, q2r", bound(fm.trinterp, "T1", "T2", "s")),
                V("numpy", "np Shepperd, slerp, q2r", bound(fn.trinterp, "T1", "T2", "s")),
                V(SMB, "trinterp(T0, T1, s)", bound(f"{SMB}:trinterp", "T1", "T2", "s")),
                V("spatialmath", "SE3(T0).interp(SE3(T1), s)", _sm_interp, sm_array),
                V("pytransform3d", "pq_slerp(pq0, pq1, s)", _pt_interp, _pt_from_pq),
            ),
            ins.interp_edges,
        ),
    ]


def se3_cases() -> list[Case]:
    """The single-pose SE(3) cases, in table order."""
    return [*_compose(), *_inverse_and_points(), *_construct(), *_lie()]
