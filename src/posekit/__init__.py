"""posekit: the pose of rigid bodies in 3D.

Rotations SO(3) and rigid motions SE(3) in every representation of the "Pose in 3D"
chapter of Corke's *Robotics, Vision and Control*, with the toolbox's names, batched over
leading dimensions and exact at every singularity. See ``docs/conventions.md``.
"""

__version__ = "0.2.0.dev0"

from .core.angvec import angvec2r, angvec2tr, tr2angvec
from .core.average import angdiff, angdist, qmean, trmean
from .core.euler import eul2r, eul2tr, euler2r, euler2tr, tr2eul, tr2euler
from .core.interp import qslerp, trinterp
from .core.lie import screw2tw, tr2adjoint, trexp, trjacl, trjacr, trlog, tw2screw
from .core.quaternions import (
    q2r,
    q2tr,
    q2xyzw,
    qconj,
    qinv,
    qnorm,
    qqmul,
    qunit,
    qvmul,
    r2q,
    xyzw2q,
)
from .core.random import rand_q, rand_r, rand_tr
from .core.rotations import isrot, rotx, roty, rotz, skew, skewa, trnorm, vex, vexa
from .core.rpy import rpy2r, rpy2tr, tr2rpy
from .core.transforms import (
    homtrans,
    ishom,
    r2t,
    rt2tr,
    t2r,
    tr2rt,
    transl,
    trinv,
    trotx,
    troty,
    trotz,
)
from .core.twovec import oa2r, oa2tr
from .plot import tranimate, trplot
from .printing import trprint
from .quaternion import Quaternion, UnitQuaternion
from .se3 import SE3
from .so3 import SO3
from .twist import Twist3

__all__ = [
    "SE3",
    "SO3",
    "Quaternion",
    "Twist3",
    "UnitQuaternion",
    "angdiff",
    "angdist",
    "angvec2r",
    "angvec2tr",
    "eul2r",
    "eul2tr",
    "euler2r",
    "euler2tr",
    "homtrans",
    "ishom",
    "isrot",
    "oa2r",
    "oa2tr",
    "q2r",
    "q2tr",
    "q2xyzw",
    "qconj",
    "qinv",
    "qmean",
    "qnorm",
    "qqmul",
    "qslerp",
    "qunit",
    "qvmul",
    "r2q",
    "r2t",
    "rand_q",
    "rand_r",
    "rand_tr",
    "rotx",
    "roty",
    "rotz",
    "rpy2r",
    "rpy2tr",
    "rt2tr",
    "screw2tw",
    "skew",
    "skewa",
    "t2r",
    "tr2adjoint",
    "tr2angvec",
    "tr2eul",
    "tr2euler",
    "tr2rpy",
    "tr2rt",
    "tranimate",
    "transl",
    "trexp",
    "trinterp",
    "trinv",
    "trjacl",
    "trjacr",
    "trlog",
    "trmean",
    "trnorm",
    "trotx",
    "troty",
    "trotz",
    "trplot",
    "trprint",
    "tw2screw",
    "vex",
    "vexa",
    "xyzw2q",
]
