"""
A chain of frames
=================

Frames composed left to right along the chain, ``0T3 = 0T1 1T2 2T3``: each link is a
translation followed by a rotation about one axis, and the pose of each frame in {0} is the
running product of the links (``numpy.cumprod`` does not exist for matrices; a short loop
over three links is the clearest).
"""

import matplotlib.pyplot as plt
import numpy as np

import posekit as pk
from posekit.plot import trplot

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
pk.trprint(P[-1], label="0T3", unit="deg")

fig = plt.figure(figsize=(5.5, 5))
ax = fig.add_subplot(projection="3d")
ax.plot(*P[:, :3, 3].T, "--", color="0.5", lw=1)
trplot(P, frame=["0", "1", "2", "3"], style="rgb", length=0.5, ax=ax)
ax.set_title(r"$^0T_3 = {}^0T_1\; {}^1T_2\; {}^2T_3$")
for axis in "xyz":
    getattr(ax, f"set_{axis}label")(axis)

# %%
# The inverse in closed form undoes the chain: ``trinv(0T3) 0T3 = I``.
print(np.allclose(pk.trinv(P[-1]) @ P[-1], np.eye(4)))
