"""
Slerp between two orientations
==============================

``trinterp(T0, T1, s)`` moves the rotation along the great circle of unit quaternions
(slerp: constant angular speed about one fixed axis) and the translation along a line. Left:
eleven poses at ``s = 0, 0.1, ..., 1``. The angle to the start grows linearly with ``s``.
Below, the same path animated with ``tranimate``.
"""

import matplotlib.pyplot as plt
import numpy as np

import posekit as pk
from posekit.plot import tranimate, trplot

T0 = np.eye(4)
T1 = pk.transl(1.5, 1, 0.8) @ pk.rpy2tr(60, -30, 120, unit="deg")
s = np.linspace(0, 1, 11)
path = pk.trinterp(T0, T1, s)  # (11, 4, 4)

fig = plt.figure(figsize=(10, 4.5))
ax = fig.add_subplot(1, 2, 1, projection="3d")
trplot(path, style="rgb", length=0.35, ax=ax, axislabels=False)
ax.plot(*path[:, :3, 3].T, "--", color="0.5", lw=1)
ax.set_title("trinterp(I, T, s), s = 0 ... 1")
ax2 = fig.add_subplot(1, 2, 2)
ax2.plot(s, np.degrees(pk.angdist(path[:, :3, :3], T0[:3, :3])), "o-")
ax2.set_xlabel("s")
ax2.set_ylabel("angle from the start (deg)")
ax2.set_title("slerp: the angle grows linearly")
fig.tight_layout()

# %%
# The animation: ``tranimate`` returns a matplotlib ``FuncAnimation`` (``movie=...``
# also writes it to a ``.gif``).
fig3 = plt.figure(figsize=(4, 4))
ax3 = fig3.add_subplot(projection="3d")
trplot(np.eye(4), frame="0", style="line", color="0.55", ax=ax3)
anim = tranimate(T1, nframes=36, fps=12, ax=ax3, frame="B", style="rgb")
