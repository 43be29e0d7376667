"""
A trajectory of a thousand frames
=================================

One batched call per step, no Python loop over poses: a thousand poses along a helix, each
turning about its own z axis and tilting, built as ``transl(t) rpy2tr(angles)`` with arrays
of shape ``(1000, 3)``, and drawn by one ``trplot`` call.
"""

import matplotlib.pyplot as plt
import numpy as np

import posekit as pk
from posekit.plot import trplot

n = 1000
u = np.linspace(0, 4 * np.pi, n)
t = np.stack([np.cos(u), np.sin(u), u / (4 * np.pi)], axis=-1)  # (1000, 3)
angles = np.stack([0.3 * np.sin(3 * u), 0.2 * np.cos(2 * u), u + np.pi / 2], axis=-1)

T = pk.transl(t) @ pk.rpy2tr(angles)  # (1000, 4, 4)
q = pk.r2q(T[:, :3, :3])  # (1000, 4)
back = pk.q2tr(q)
print(T.shape, q.shape, f"round trip error {np.abs(back[:, :3, :3] - T[:, :3, :3]).max():.1e}")

fig = plt.figure(figsize=(6, 6))
ax = fig.add_subplot(projection="3d")
trplot(T[::10], style="rgb", length=0.15, ax=ax, axislabels=False, width=0.8)
ax.plot(*t.T, color="0.6", lw=0.8)
ax.set_title("1000 poses; every tenth frame drawn")
