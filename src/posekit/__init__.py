"""posekit: the pose of rigid bodies in 3D."""

from .core.euler import eul2r, eul2tr, euler2r, euler2tr, tr2eul, tr2euler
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

__all__ = [
    "eul2r",
    "eul2tr",
    "euler2r",
    "euler2tr",
    "homtrans",
    "ishom",
    "isrot",
    "r2t",
    "rotx",
    "roty",
    "rotz",
    "rpy2r",
    "rpy2tr",
    "rt2tr",
    "skew",
    "skewa",
    "t2r",
    "tr2eul",
    "tr2euler",
    "tr2rpy",
    "tr2rt",
    "transl",
    "trinv",
    "trnorm",
    "trotx",
    "troty",
    "trotz",
    "vex",
    "vexa",
]
