"""
Gimbal lock
===========

A ZYZ gimbal, ``R = Rz(phi) Ry(theta) Rz(psi)``: the outer ring turns about z by phi, the
middle ring about y' by theta, the inner ring about z'' by psi. At theta = 0 the inner axis
z'' lines up with z: the two rings turn about the same axis and only ``phi + psi`` matters.
``tr2eul`` then returns ``phi = 0`` and puts the sum into psi, so that the matrix is
reproduced exactly.
"""

import matplotlib.pyplot as plt
import numpy as np

import posekit as pk
from posekit.plot import trplot


def ring(R, radius, plane):
    """Points (100, 3) of a circle in the plane of two axes of the frame R."""
    t = np.linspace(0, 2 * np.pi, 100)
    local = np.zeros((100, 3))
    local[:, plane[0]] = radius * np.cos(t)
    local[:, plane[1]] = radius * np.sin(t)
    return pk.homtrans(R, local)


def gimbal(ax, phi, theta, psi):
    """The three rings of a ZYZ gimbal and their pivot axes, angles in degrees."""
    R1 = pk.rotz(phi, unit="deg")
    R2 = R1 @ pk.roty(theta, unit="deg")
    R3 = R2 @ pk.rotz(psi, unit="deg")
    parts = [
        (R1, 1.0, (1, 2), 2, "C0", "outer: z"),
        (R2, 0.82, (1, 2), 1, "C1", "middle: y'"),
        (R3, 0.64, (0, 2), 2, "C2", "inner: z''"),
    ]
    for R, radius, plane, axis, colour, label in parts:
        ax.plot(*ring(R, radius, plane).T, color=colour, lw=2.5, label=label)
        pivot = 1.25 * np.outer([-1, 1], R[:, axis])
        ax.plot(*pivot.T, ":", color=colour, lw=1.5)
    trplot(R3, style="rgb", length=0.45, ax=ax, axislabels=False, width=1.2)
    for set_lim in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        set_lim(-1.25, 1.25)
    ax.set_box_aspect((1, 1, 1))
    ax.legend(loc="upper left", fontsize=8, title="ring: rotation axis", title_fontsize=8)


fig = plt.figure(figsize=(10, 5))
for k, theta in enumerate((40, 0)):
    ax = fig.add_subplot(1, 2, k + 1, projection="3d")
    gimbal(ax, 30, theta, 20)
    ax.view_init(elev=20, azim=5)
    if theta:
        ax.set_title(r"$\theta$ = 40$\degree$: three independent axes")
    else:
        ax.set_title(r"$\theta$ = 0: z and z'' aligned, only $\phi + \psi$ counts")
fig.suptitle(r"ZYZ Euler angles, $R = R_z(\phi)\,R_y(\theta)\,R_z(\psi)$: gimbal lock")

# %%
# What ``tr2eul`` returns at the lock: phi = 0 and psi = phi + psi = 50 degrees.
R = pk.eul2r(30, 0, 20, unit="deg")
print(pk.tr2eul(R, unit="deg"))
print(np.abs(pk.eul2r(pk.tr2eul(R)) - R).max())
