"""Make the pictures of docs/gallery/: a frame, a chain of frames, gimbal lock, an animation.

Run from anywhere with the ``plot`` extra installed::

    python docs/make_gallery.py

It writes ``frame.png``, ``chain.png``, ``gimbal_lock.png`` and ``animation.gif`` next to
this script, in ``gallery/``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np
from matplotlib.figure import Figure

import posekit as pk
from posekit.plot import tranimate, trplot

OUT = Path(__file__).resolve().parent / "gallery"
DPI = 80


def axes3d(fig: Figure, *where: int) -> object:
    ax = fig.add_subplot(*where, projection="3d")
    for axis in "xyz":
        getattr(ax, f"set_{axis}label")(axis)
    return ax


def world(ax: object) -> None:
    trplot(np.eye(4), frame="0", style="line", color="0.55", ax=ax)


def frame() -> None:
    """One frame {A} = transl(1, 2, 0.5) rpy(20, 30, 40) deg, over the world frame {0}."""
    fig = Figure(figsize=(5, 5))
    ax = axes3d(fig, 1, 1, 1)
    world(ax)
    T = pk.transl(1, 2, 0.5) @ pk.rpy2tr(20, 30, 40, unit="deg")
    trplot(T, frame="A", style="rgb", ax=ax)
    ax.set_title(r"$^0T_A$ = transl(1, 2, 0.5) rpy(20, 30, 40)")
    fig.savefig(OUT / "frame.png", dpi=DPI)


def chain() -> None:
    """Frames composed left to right: 0T3 = 0T1 1T2 2T3."""
    links = np.stack(
        [
            pk.transl(1.2, 0, 0.3) @ pk.trotz(40, unit="deg"),
            pk.transl(1.0, 0, 0.5) @ pk.troty(-35, unit="deg"),
            pk.transl(0.9, 0, 0) @ pk.trotx(60, unit="deg"),
        ]
    )
    poses = [np.eye(4)]
    for link in links:
        poses.append(poses[-1] @ link)
    P = np.stack(poses)
    fig = Figure(figsize=(5.5, 5))
    ax = axes3d(fig, 1, 1, 1)
    ax.plot(*P[:, :3, 3].T, "--", color="0.5", lw=1)
    trplot(P, frame=["0", "1", "2", "3"], style="rgb", length=0.5, ax=ax)
    ax.set_title(r"$^0T_3 = {}^0T_1\; {}^1T_2\; {}^2T_3$")
    fig.savefig(OUT / "chain.png", dpi=DPI)


def ring(R: np.ndarray, radius: float, plane: tuple[int, int]) -> np.ndarray:
    """Points ``(100, 3)`` of a circle in the plane of two axes of the frame R."""
    t = np.linspace(0, 2 * np.pi, 100)
    local = np.zeros((100, 3))
    local[:, plane[0]] = radius * np.cos(t)
    local[:, plane[1]] = radius * np.sin(t)
    return pk.homtrans(R, local)


def gimbal(ax: object, phi: float, theta: float, psi: float) -> None:
    """The three rings of a ZYZ gimbal, R = Rz(phi) Ry(theta) Rz(psi), and their axes.

    The outer ring turns about z by phi and carries the pivot of the middle ring on y'; the
    middle ring turns about y' by theta and carries the pivot of the inner ring on z''; the
    inner ring turns about z'' by psi and holds the body.
    """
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


def gimbal_lock() -> None:
    """ZYZ gimbal at theta = 40 deg and at theta = 0, where z'' lines up with z."""
    fig = Figure(figsize=(10, 5))
    for k, theta in enumerate((40, 0)):
        ax = axes3d(fig, 1, 2, k + 1)
        gimbal(ax, 30, theta, 20)
        ax.view_init(elev=20, azim=5)
        if theta:
            ax.set_title(r"$\theta$ = 40$\degree$: three independent axes")
        else:
            ax.set_title(r"$\theta$ = 0: z and z'' aligned, only $\phi + \psi$ counts")
    fig.suptitle(r"ZYZ Euler angles, $R = R_z(\phi)\,R_y(\theta)\,R_z(\psi)$: gimbal lock")
    fig.savefig(OUT / "gimbal_lock.png", dpi=DPI)


def animation() -> None:
    """A frame moving from the identity to a pose: slerp for R, a line for t."""
    fig = Figure(figsize=(4, 4))
    ax = axes3d(fig, 1, 1, 1)
    world(ax)
    T = pk.transl(1.5, 1, 0.8) @ pk.rpy2tr(60, -30, 120, unit="deg")
    tranimate(
        T, nframes=36, fps=12, movie=OUT / "animation.gif", ax=ax, frame="B", style="rgb", dpi=DPI
    )


def main() -> None:
    OUT.mkdir(exist_ok=True)
    for make in (frame, chain, gimbal_lock, animation):
        make()
        print(f"made {make.__name__}")


if __name__ == "__main__":
    main()
