"""
A coordinate frame
==================

The pose ``0T_A = transl(1, 2, 0.5) rpy2tr(20, 30, 40, unit="deg")`` drawn over the world
frame {0}: the columns of its rotation are the axes of {A} expressed in {0}, drawn from its
origin ``t``.
"""

import matplotlib.pyplot as plt
import numpy as np

import posekit as pk
from posekit.plot import trplot

T = pk.transl(1, 2, 0.5) @ pk.rpy2tr(20, 30, 40, unit="deg")
pk.trprint(T, unit="deg")

fig = plt.figure(figsize=(5, 5))
ax = fig.add_subplot(projection="3d")
trplot(np.eye(4), frame="0", style="line", color="0.55", ax=ax)
trplot(T, frame="A", style="rgb", ax=ax)
ax.set_title(r"$^0T_A$ = transl(1, 2, 0.5) rpy(20, 30, 40)")
for axis in "xyz":
    getattr(ax, f"set_{axis}label")(axis)
