"""Independent references, curated edge cases and hypothesis strategies shared by the tests.

Everything here is built from closed forms written out by hand (or, in the tests, scipy);
nothing is computed with posekit, so that the tests compare posekit against an independent
implementation.

Quaternions in this module are scalar first, ``[w, x, y, z]``; scipy's are scalar last.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

PI = math.pi
EPS = float(np.finfo(np.float64).eps)

# -- closed-form references ---------------------------------------------------------------


def Rx(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def Ry(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def Rz(t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


ELEMENTARY = {"x": Rx, "y": Ry, "z": Rz}


def hom(R: np.ndarray, t: object = (0.0, 0.0, 0.0)) -> np.ndarray:
    """``[[R, t], [0, 1]]`` for a single R."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = t
    return T


def hand_skew(v: object) -> np.ndarray:
    x, y, z = (float(c) for c in np.asarray(v, dtype=float))
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def zyz(phi: float, theta: float, psi: float) -> np.ndarray:
    """``Rz(φ) Ry(θ) Rz(ψ)``."""
    return Rz(phi) @ Ry(theta) @ Rz(psi)


def rpy_xyz(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rx(r) Ry(p) Rz(y)``, posekit's default roll-pitch-yaw order."""
    return Rx(roll) @ Ry(pitch) @ Rz(yaw)


def rpy_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rz(y) Ry(p) Rx(r)``, the vehicle order."""
    return Rz(yaw) @ Ry(pitch) @ Rx(roll)


def euler_matrix(seq: str, a: float, b: float, c: float) -> np.ndarray:
    """scipy's rule: ``"ABC"`` is ``R_A(a) R_B(b) R_C(c)``; ``"abc"`` is ``R_C(c) R_B(b) R_A(a)``.

    Built as a product of the hand-written elementary matrices above.
    """
    f, g, h = (ELEMENTARY[ch] for ch in seq.lower())
    if seq.isupper():
        return f(a) @ g(b) @ h(c)
    return h(c) @ g(b) @ f(a)


def quat_matrix(q: object) -> np.ndarray:
    """Rotation matrix of a scalar-first quaternion, normalised first."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rodrigues(theta: float, axis: object) -> np.ndarray:
    """``I + sin θ K + (1 - cos θ) K²`` with ``K = [n]x``, ``1 - cos θ = 2 sin²(θ/2)``."""
    n = np.asarray(axis, dtype=float)
    K = hand_skew(n / np.linalg.norm(n))
    return np.eye(3) + math.sin(theta) * K + 2.0 * math.sin(theta / 2) ** 2 * (K @ K)


def half_turn(axis: object) -> np.ndarray:
    """The rotation by exactly π about ``axis``: ``2 n nᵀ - I``."""
    n = np.asarray(axis, dtype=float)
    n = n / np.linalg.norm(n)
    return 2.0 * np.outer(n, n) - np.eye(3)


def wrap(a: float) -> float:
    """Map an angle into (-π, π]."""
    a = math.remainder(a, 2 * PI)
    return PI if a <= -PI else a


def max_err(a: object, b: object) -> float:
    return float(np.max(np.abs(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))))


def orthonormality(R: np.ndarray) -> float:
    return max_err(np.swapaxes(R, -1, -2) @ R, np.eye(3))


# -- the sequences -----------------------------------------------------------------------

PROPER = ("XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ")
TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
INTRINSIC = PROPER + TAIT_BRYAN
EXTRINSIC = tuple(s.lower() for s in INTRINSIC)
SEQUENCES = INTRINSIC + EXTRINSIC


def is_proper(seq: str) -> bool:
    return seq[0].lower() == seq[2].lower()


def lock_middles(seq: str) -> tuple[float, ...]:
    """Middle angles at which ``seq`` is exactly at gimbal lock (to the rounding of π)."""
    return (0.0, PI) if is_proper(seq) else (PI / 2, -PI / 2)


# -- curated adversarial cases (Sophus / manif style) ------------------------------------

SMALL_ANGLES = (1e-12, 1e-9, 1e-6)
NEAR_PI_ANGLES = (PI - 1e-12, PI - 1e-9, PI - 1e-6)
SPECIAL_ANGLES = (0.0, *SMALL_ANGLES, *NEAR_PI_ANGLES, PI)
ZYZ_SINGULAR_THETAS = (0.0, PI)
ZYZ_NEAR_SINGULAR_THETAS = (1e-12, PI - 1e-12)
LOCK_PITCHES = (PI / 2, -PI / 2)
NEAR_LOCK_PITCHES = (PI / 2 - 1e-12, PI / 2 + 1e-12, -PI / 2 - 1e-12, -PI / 2 + 1e-12)

_rng = np.random.default_rng(20240611)
RANDOM_AXES = tuple(v / np.linalg.norm(v) for v in _rng.normal(size=(3, 3)))
COORDINATE_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
DIAGONAL_AXES = {"xy": (1.0, 1.0, 0.0), "xyz": (1.0, 1.0, 1.0), "y-z": (0.0, 1.0, -1.0)}
OUTER = ((0.7, -2.1), (-3.0, 2.9), (PI, PI))


def _curated() -> dict[str, np.ndarray]:
    cases = {"identity": np.eye(3)}
    for theta in SPECIAL_ANGLES[1:]:
        for k, n in enumerate(RANDOM_AXES):
            cases[f"angle={theta!r},axis{k}"] = rodrigues(theta, n)
        for name, n in COORDINATE_AXES.items():
            cases[f"angle={theta!r},{name}"] = rodrigues(theta, n)
    for k, n in enumerate(RANDOM_AXES):
        cases[f"halfturn,axis{k}"] = half_turn(n)
    for name, n in {**COORDINATE_AXES, **DIAGONAL_AXES}.items():
        cases[f"halfturn,{name}"] = half_turn(n)
    for theta in ZYZ_SINGULAR_THETAS + ZYZ_NEAR_SINGULAR_THETAS:
        for phi, psi in OUTER:
            cases[f"zyz({phi!r},{theta!r},{psi!r})"] = zyz(phi, theta, psi)
    for pitch in LOCK_PITCHES + NEAR_LOCK_PITCHES:
        for roll, yaw in OUTER:
            cases[f"rpy_xyz({roll!r},{pitch!r},{yaw!r})"] = rpy_xyz(roll, pitch, yaw)
            cases[f"rpy_zyx({roll!r},{pitch!r},{yaw!r})"] = rpy_zyx(roll, pitch, yaw)
    return cases


#: Named adversarial rotations, for ``pytest.mark.parametrize``.
CURATED = _curated()
CURATED_NAMES = tuple(CURATED)

# -- hypothesis strategies ---------------------------------------------------------------


def angles(bound: float = PI) -> st.SearchStrategy[float]:
    return st.floats(min_value=-bound, max_value=bound, allow_nan=False, allow_infinity=False)


def _vectors(n: int) -> st.SearchStrategy[np.ndarray]:
    coord = st.floats(min_value=-1.0, max_value=1.0, allow_nan=False, allow_subnormal=False)
    return (
        st.tuples(*([coord] * n))
        .map(lambda v: np.array(v, dtype=float))
        .filter(lambda v: np.linalg.norm(v) > 0.1)
        .map(lambda v: v / np.linalg.norm(v))
    )


def unit_vectors() -> st.SearchStrategy[np.ndarray]:
    return _vectors(3)


def unit_quaternions() -> st.SearchStrategy[np.ndarray]:
    """Unit quaternions, scalar first."""
    return _vectors(4)


def rotations() -> st.SearchStrategy[np.ndarray]:
    """Random rotation matrices, from unit quaternions by the closed-form formula."""
    return unit_quaternions().map(quat_matrix)


def adversarial_rotations() -> st.SearchStrategy[np.ndarray]:
    """Rotations at and next to every singularity of the angle representations."""
    return st.one_of(
        st.sampled_from([CURATED[k] for k in CURATED_NAMES]),
        st.builds(rodrigues, st.sampled_from(SPECIAL_ANGLES), unit_vectors()),
        unit_vectors().map(half_turn),
        st.builds(zyz, angles(), st.sampled_from(ZYZ_SINGULAR_THETAS), angles()),
        st.builds(zyz, angles(), st.sampled_from(ZYZ_NEAR_SINGULAR_THETAS), angles()),
        st.builds(rpy_xyz, angles(), st.sampled_from(LOCK_PITCHES + NEAR_LOCK_PITCHES), angles()),
        st.builds(rpy_zyx, angles(), st.sampled_from(LOCK_PITCHES + NEAR_LOCK_PITCHES), angles()),
        euler_lock_rotations(),
    )


def euler_lock_rotations() -> st.SearchStrategy[np.ndarray]:
    """Rotations at, and 1e-12 from, gimbal lock of every one of the 24 sequences."""

    def at_lock(seq: str) -> st.SearchStrategy[np.ndarray]:
        middles = [m + d for m in lock_middles(seq) for d in (0.0, -1e-12, 1e-12)]
        return st.builds(
            lambda a, b, c: euler_matrix(seq, a, b, c), angles(), st.sampled_from(middles), angles()
        )

    return st.sampled_from(SEQUENCES).flatmap(at_lock)


def any_rotations() -> st.SearchStrategy[np.ndarray]:
    return st.one_of(rotations(), adversarial_rotations())


def translations(bound: float = 10.0) -> st.SearchStrategy[np.ndarray]:
    coord = st.floats(min_value=-bound, max_value=bound, allow_nan=False)
    return st.tuples(coord, coord, coord).map(lambda v: np.array(v, dtype=float))


def transforms() -> st.SearchStrategy[np.ndarray]:
    return st.builds(hom, any_rotations(), translations())


# -- round-trip tolerance ----------------------------------------------------------------

#: R -> angles -> R for a rotation that is orthonormal to rounding: the angles come from
#: atan2 of well-conditioned entries and the rebuilt matrix has a few ulp of rounding;
#: measured up to 1.5e-15 for quaternion-built inputs (themselves ~1.7e-15 off orthonormal).
ROUNDTRIP_ATOL = 2e-15


def middle_sine(R: np.ndarray, seq: str) -> float:
    """The magnitude that vanishes at gimbal lock of ``seq``: |sin b| (proper Euler) or
    |cos b| (Tait-Bryan) of the middle angle b, read from R as the larger of the norms of
    the two off-axis entries of the relevant row and column."""
    s = seq if seq.isupper() else seq[::-1].upper()
    i, k = "XYZ".index(s[0]), "XYZ".index(s[2])
    axis = i if i == k else k
    row = i
    col_entries = [R[r, axis] for r in range(3) if r != i]
    row_entries = [R[row, c] for c in range(3) if c != axis]
    return max(math.hypot(*col_entries), math.hypot(*row_entries))


def roundtrip_bound(R: np.ndarray, seq: str) -> float:
    """Bound on ``max |angles2r(r2angles(R)) - R|``.

    Within about 1e-14 of gimbal lock (posekit's threshold is 10 eps on the vanishing
    sine), the first angle is set to 0 rather than read, which moves the two entries that
    carry it, of size ``s`` (:func:`middle_sine`), by up to ``2 s``.
    """
    s = middle_sine(R, seq)
    return ROUNDTRIP_ATOL + (2.0 * s if s < 1e-14 else 0.0)
