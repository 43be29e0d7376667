"""Single-pose cases beyond the conversions: the toolbox's other everyday calls.

``skew(v)``, ``oa2r(o, a)``, ``trexp(S)`` of an so(3) matrix, the left Jacobian
``trjacl(ω)``, ``qslerp(q1, q2, s)`` and the ``UnitQuaternion(q)`` constructor (which
checks the norm), each against the peers that have the same operation in the same
convention. Microseconds per call.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from . import inputs as ins
from .peers import bound, resolve
from .registry import Case, Inputs, Timed, Variant, same, same_quaternion, to_array

V = Variant
SMB = "spatialmath.base"
PR = "pytransform3d.rotations"


def _pr_slerp(x: Inputs) -> Timed:
    f = resolve(f"{PR}:quaternion_slerp")
    return partial(f, x["q1"], x["q2"], x["s"], shortest_path=True)


def _sm_unit_quaternion(x: Inputs) -> Timed:
    return partial(resolve("spatialmath:UnitQuaternion"), x["q"])


def _quaternion_array(r: object) -> np.ndarray:
    return np.asarray(getattr(r, "A", r), dtype=float)


def cases() -> list[Case]:
    """The cases of this module, in table order."""
    return [
        Case(
            "skew",
            "skew(v)",
            "single",
            "other",
            ins.make("v"),
            same,
            (
                V("posekit", "skew(v)", bound("posekit:skew", "v")),
                V(SMB, "skew(v)", bound(f"{SMB}:skew", "v")),
                V(
                    "pytransform3d",
                    "cross_product_matrix(v)",
                    bound(f"{PR}:cross_product_matrix", "v"),
                ),
            ),
        ),
        Case(
            "oa2r",
            "oa2r(o, a)",
            "single",
            "other",
            ins.make("o", "a"),
            same,
            (
                V("posekit", "oa2r(o, a)", bound("posekit:oa2r", "o", "a")),
                V(SMB, "oa2r(o, a)", bound(f"{SMB}:oa2r", "o", "a")),
            ),
        ),
        Case(
            "trexp_so3",
            "trexp(S), S in so(3)",
            "single",
            "other",
            ins.make("S"),
            same,
            (
                V("posekit", "trexp(S)", bound("posekit:trexp", "S")),
                V(SMB, "trexp(S)", bound(f"{SMB}:trexp", "S")),
            ),
        ),
        Case(
            "trjacl",
            "trjacl(ω), SO(3)",
            "single",
            "other",
            ins.make("w"),
            same,
            (
                V("posekit", "trjacl(ω)", bound("posekit:trjacl", "w")),
                V("pytransform3d", "left_jacobian_SO3(ω)", bound(f"{PR}:left_jacobian_SO3", "w")),
            ),
        ),
        Case(
            "qslerp",
            "qslerp(q1, q2, s)",
            "single",
            "other",
            ins.make("q1", "q2", "s"),
            same_quaternion,
            (
                V("posekit", "qslerp(q1, q2, s)", bound("posekit:qslerp", "q1", "q2", "s")),
                V(
                    SMB,
                    "qslerp(q1, q2, s, shortest=True)",
                    bound(f"{SMB}:qslerp", "q1", "q2", "s", shortest=True),
                ),
                V("pytransform3d", "quaternion_slerp(q1, q2, s, shortest_path=True)", _pr_slerp),
            ),
        ),
        Case(
            "unit_quaternion",
            "UnitQuaternion(q)",
            "single",
            "other",
            ins.make("q"),
            same_quaternion,
            (
                V("posekit", "UnitQuaternion(q)", bound("posekit:UnitQuaternion", "q"), to_array),
                V("spatialmath", "UnitQuaternion(q)", _sm_unit_quaternion, _quaternion_array),
            ),
        ),
    ]
