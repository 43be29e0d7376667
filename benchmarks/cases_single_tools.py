"""Single-pose cases beyond the conversions: the toolbox's other everyday calls.

``skew(v)``, ``oa2r(o, a)``, ``trexp(S)`` of an so(3) matrix, the left Jacobian
``trjacl(ω)``, ``qslerp(q1, q2, s)`` and the ``UnitQuaternion(q)`` constructor (which
checks the norm), each against the peers that have the same operation in the same
convention. Microseconds per call.
"""

from __future__ import annotations

from typing import Any

from . import inputs as ins
from .peers import bound
from .registry import Case, Variant, same, same_quaternion, to_array
from .variants import sm_array

V = Variant
SMB = "spatialmath.base"
PR = "pytransform3d.rotations"


def _case(name: str, title: str, keys: tuple[str, ...], error: Any, *variants: V) -> Case:
    """A single-pose case of the group without a math floor."""
    return Case(name, title, "single", "other", ins.make(*keys), error, variants)


def cases() -> list[Case]:
    """The cases of this module, in table order."""
    q12s = ("q1", "q2", "s")
    return [
        _case(
            "skew",
            "skew(v)",
            ("v",),
            same,
            V("posekit", "skew(v)", bound("posekit:skew", "v")),
            V(SMB, "skew(v)", bound(f"{SMB}:skew", "v")),
            V("pytransform3d", "cross_product_matrix(v)", bound(f"{PR}:cross_product_matrix", "v")),
        ),
        _case(
            "oa2r",
            "oa2r(o, a)",
            ("o", "a"),
            same,
            V("posekit", "oa2r(o, a)", bound("posekit:oa2r", "o", "a")),
            V(SMB, "oa2r(o, a)", bound(f"{SMB}:oa2r", "o", "a")),
        ),
        _case(
            "trexp_so3",
            "trexp(S), S in so(3)",
            ("S",),
            same,
            V("posekit", "trexp(S)", bound("posekit:trexp", "S")),
            V(SMB, "trexp(S)", bound(f"{SMB}:trexp", "S")),
        ),
        _case(
            "trjacl",
            "trjacl(ω), SO(3)",
            ("w",),
            same,
            V("posekit", "trjacl(ω)", bound("posekit:trjacl", "w")),
            V("pytransform3d", "left_jacobian_SO3(ω)", bound(f"{PR}:left_jacobian_SO3", "w")),
        ),
        _case(
            "qslerp",
            "qslerp(q1, q2, s)",
            q12s,
            same_quaternion,
            V("posekit", "qslerp(q1, q2, s)", bound("posekit:qslerp", *q12s)),
            V(
                SMB,
                "qslerp(q1, q2, s, shortest=True)",
                bound(f"{SMB}:qslerp", *q12s, shortest=True),
            ),
            V(
                "pytransform3d",
                "quaternion_slerp(q1, q2, s, shortest_path=True)",
                bound(f"{PR}:quaternion_slerp", *q12s, shortest_path=True),
            ),
        ),
        _case(
            "unit_quaternion",
            "UnitQuaternion(q)",
            ("q",),
            same_quaternion,
            V("posekit", "UnitQuaternion(q)", bound("posekit:UnitQuaternion", "q"), to_array),
            V(
                "spatialmath",
                "UnitQuaternion(q)",
                bound("spatialmath:UnitQuaternion", "q"),
                sm_array,
            ),
        ),
    ]
