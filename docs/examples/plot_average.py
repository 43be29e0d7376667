"""
Averaging noisy orientations
============================

Two hundred noisy measurements of one orientation: the true rotation times a random
rotation of about 10 degrees. ``qmean`` (the chordal L2 mean, blind to the sign of each
quaternion) recovers the orientation; the plot shows the angle of each measurement and of
the mean from the truth, with ``angdist``.
"""

import matplotlib.pyplot as plt
import numpy as np

import posekit as pk

rng = np.random.default_rng(7)
R_true = pk.rpy2r(20, -35, 60, unit="deg")
noise = pk.angvec2r(rng.normal(0, np.radians(10), 200), rng.normal(size=(200, 3)))
R_meas = R_true @ noise  # (200, 3, 3)
q = pk.r2q(R_meas)
q[::2] *= -1  # the sign of a quaternion carries no information: qmean ignores it

R_mean = pk.q2r(pk.qmean(q))
err = np.degrees(pk.angdist(R_meas, R_true))
err_mean = np.degrees(pk.angdist(R_mean, R_true))
print(f"measurements: median {np.median(err):.2f} deg; mean rotation: {err_mean:.2f} deg")

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.hist(err, bins=30, color="C0", alpha=0.7, label="each measurement")
ax.axvline(err_mean, color="C3", lw=2, label=f"qmean: {err_mean:.2f} deg")
ax.set_xlabel("angle from the true orientation (deg)")
ax.set_ylabel("count")
ax.legend()
fig.tight_layout()
