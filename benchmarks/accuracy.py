"""``python -m benchmarks --accuracy``: float64 errors of posekit and its peers at
adversarial rotations, written to ``docs/accuracy.md``.

Operations, each a function of the float64 matrix R of a point (accuracy_points.py):
R → quaternion → R, R → angle and axis (the angle's error and the axis's, against the
exact generator), R → ZYZ Euler angles → R, R → roll-pitch-yaw → R in both orders, and
R → log → exp. A round trip is judged against R itself; each library uses its own pair of
functions. Cells are the largest absolute error over the entries (over the random
rotations, the largest over all of them).
"""

from __future__ import annotations

import decimal
import importlib
import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from decimal import Decimal
from typing import Any

import numpy as np

import posekit as pk

from . import accuracy_points as ap
from .peers import resolve
from .registry import version


def _module(name: str) -> Any:
    return importlib.import_module(name)


#: An error above this is shown as **wrong** (the harness's correctness tolerance).
WRONG = 1e-9
RANDOM = 1000

Op = Callable[[np.ndarray], Any]


def _scipy(assume_valid: bool) -> dict[str, Op]:
    def rot(R: np.ndarray) -> Any:
        return resolve("scipy.spatial.transform:Rotation").from_matrix(R, assume_valid=assume_valid)

    def cls() -> Any:
        return resolve("scipy.spatial.transform:Rotation")

    def angvec(R: np.ndarray) -> tuple[float, np.ndarray]:
        rv = rot(R).as_rotvec()
        theta = float(np.linalg.norm(rv))
        return theta, rv / theta if theta > 0 else rv

    def euler(seq: str) -> Op:
        return lambda R: cls().from_euler(seq, rot(R).as_euler(seq)).as_matrix()

    return {
        "quat": lambda R: (
            cls().from_quat(rot(R).as_quat(scalar_first=True), scalar_first=True).as_matrix()
        ),
        "angvec": angvec,
        "zyz": euler("ZYZ"),
        "xyz": euler("XYZ"),
        "zyx": euler("ZYX"),
        "logexp": lambda R: cls().from_rotvec(rot(R).as_rotvec()).as_matrix(),
    }


def _posekit() -> dict[str, Op]:
    return {
        "quat": lambda R: pk.q2r(pk.r2q(R)),
        "angvec": lambda R: pk.tr2angvec(R),
        "zyz": lambda R: pk.eul2r(pk.tr2eul(R)),
        "xyz": lambda R: pk.rpy2r(pk.tr2rpy(R, order="xyz"), order="xyz"),
        "zyx": lambda R: pk.rpy2r(pk.tr2rpy(R, order="zyx"), order="zyx"),
        "logexp": lambda R: pk.trexp(pk.trlog(R)),
    }


def _spatialmath() -> dict[str, Op]:
    b = resolve("spatialmath:base")
    return {
        "quat": lambda R: b.q2r(b.r2q(R)),
        "angvec": lambda R: b.tr2angvec(R),
        "zyz": lambda R: b.eul2r(b.tr2eul(R)),
        "xyz": lambda R: b.rpy2r(b.tr2rpy(R, order="xyz"), order="xyz"),
        "zyx": lambda R: b.rpy2r(b.tr2rpy(R, order="zyx"), order="zyx"),
        "logexp": lambda R: b.trexp(b.trlog(R)),
    }


def _transforms3d() -> dict[str, Op]:
    q, ax, eu = (_module(f"transforms3d.{m}") for m in ("quaternions", "axangles", "euler"))

    def euler(axes: str) -> Op:
        return lambda R: eu.euler2mat(*eu.mat2euler(R, axes), axes)

    return {
        "quat": lambda R: q.quat2mat(q.mat2quat(R)),
        "angvec": lambda R: tuple(reversed(ax.mat2axangle(R))),
        "zyz": euler("rzyz"),
        "xyz": euler("rxyz"),
        "zyx": euler("rzyx"),
    }


def _pytransform3d() -> dict[str, Op]:
    pr = _module("pytransform3d.rotations")

    def euler(i: int, j: int, k: int) -> Op:
        return lambda R: pr.matrix_from_euler(
            pr.euler_from_matrix(R, i, j, k, False), i, j, k, False
        )

    def angvec(R: np.ndarray) -> tuple[float, np.ndarray]:
        a = pr.axis_angle_from_matrix(R)
        return float(a[3]), np.asarray(a[:3])

    return {
        "quat": lambda R: pr.matrix_from_quaternion(pr.quaternion_from_matrix(R)),
        "angvec": angvec,
        "zyz": euler(2, 1, 2),
        "xyz": euler(0, 1, 2),
        "zyx": euler(2, 1, 0),
        "logexp": lambda R: pr.matrix_from_compact_axis_angle(pr.compact_axis_angle_from_matrix(R)),
    }


def _numpy_quaternion() -> dict[str, Op]:
    nq = _module("quaternion")

    def angvec(R: np.ndarray) -> tuple[float, np.ndarray]:
        rv = nq.as_rotation_vector(nq.from_rotation_matrix(R))
        theta = float(np.linalg.norm(rv))
        return theta, rv / theta if theta > 0 else rv

    return {
        "quat": lambda R: nq.as_rotation_matrix(nq.from_rotation_matrix(R)),
        "angvec": angvec,
        "zyz": lambda R: nq.as_rotation_matrix(
            nq.from_euler_angles(nq.as_euler_angles(nq.from_rotation_matrix(R)))
        ),
        "logexp": lambda R: nq.as_rotation_matrix(
            nq.from_rotation_vector(nq.as_rotation_vector(nq.from_rotation_matrix(R)))
        ),
    }


@dataclass(frozen=True)
class Library:
    """A column of the tables: its label, the module that must import, its operations."""

    label: str
    module: str
    calls: str
    ops: Callable[[], dict[str, Op]]


LIBRARIES = (
    Library(
        "posekit",
        "posekit",
        "r2q/q2r, tr2angvec, tr2eul/eul2r, tr2rpy/rpy2r, trlog/trexp",
        _posekit,
    ),
    Library(
        "scipy",
        "scipy.spatial.transform",
        "Rotation.from_matrix(R) → as_quat, as_rotvec, as_euler; back with from_quat, "
        "from_rotvec, from_euler ('ZYZ', 'XYZ', 'ZYX')",
        lambda: _scipy(False),
    ),
    Library(
        "scipy assume_valid",
        "scipy.spatial.transform",
        "the same from Rotation.from_matrix(R, assume_valid=True)",
        lambda: _scipy(True),
    ),
    Library(
        "spatialmath.base",
        "spatialmath.base",
        "r2q/q2r, tr2angvec, tr2eul/eul2r, tr2rpy/rpy2r (order 'xyz', 'zyx'), trlog/trexp",
        _spatialmath,
    ),
    Library(
        "transforms3d",
        "transforms3d",
        "mat2quat/quat2mat, mat2axangle, mat2euler/euler2mat ('rzyz', 'rxyz', 'rzyx'); no log",
        _transforms3d,
    ),
    Library(
        "pytransform3d",
        "pytransform3d",
        "quaternion_from_matrix/matrix_from_quaternion, axis_angle_from_matrix, "
        "euler_from_matrix/matrix_from_euler (2,1,2 / 0,1,2 / 2,1,0, intrinsic), "
        "compact_axis_angle_from_matrix/matrix_from_compact_axis_angle",
        _pytransform3d,
    ),
    Library(
        "numpy-quaternion",
        "quaternion",
        "from_rotation_matrix/as_rotation_matrix, as_rotation_vector/from_rotation_vector, "
        "as_euler_angles/from_euler_angles (ZYZ); no roll-pitch-yaw",
        _numpy_quaternion,
    ),
)

#: Tables: (key, title, operation, measure).
TABLES = (
    ("quat", "R → quaternion → R", "quat", "round trip"),
    ("angle", "R → angle and axis: angle error (rad)", "angvec", "angle"),
    ("axis", "R → angle and axis: axis error", "angvec", "axis"),
    ("zyz", "R → ZYZ Euler angles → R", "zyz", "round trip"),
    ("xyz", "R → roll, pitch, yaw (order xyz: Rx Ry Rz) → R", "xyz", "round trip"),
    ("zyx", "R → roll, pitch, yaw (order zyx: Rz Ry Rx) → R", "zyx", "round trip"),
    ("logexp", "R → log → exp → R", "logexp", "round trip"),
)


def _canonical(theta: Any) -> tuple[Decimal, float]:
    """A returned angle, exactly, as the equivalent angle in [0, π], and the sign that
    the axis takes with it: (2π − θ, −n) and (−θ, −n) are the rotation (θ, n)."""
    t, sign = Decimal(float(theta)), 1.0
    with decimal.localcontext(ap.CONTEXT):
        if t > ap.PI:
            t, sign = 2 * ap.PI - t, -1.0
        if t < 0:
            t, sign = -t, -sign
    return t, sign


def _angle_error(got: Any, angle: Decimal) -> float:
    return abs(float(_canonical(got)[0] - angle))


def _axis_error(theta: Any, got: Any, p: ap.Point) -> float:
    """Axis error; the axis's sign is free only at exactly π."""
    g = np.asarray(got, dtype=float).ravel() * _canonical(theta)[1]
    if g.shape != (3,) or p.axis is None:
        return math.inf
    exact = np.array([float(a) for a in p.axis])
    err = float(np.abs(g - exact).max())
    return min(err, float(np.abs(g + exact).max())) if p.angle == ap.PI else err


def error(op: Op, measure: str, p: ap.Point) -> float | None:
    """The error of one operation at one point; None where it does not apply."""
    if measure in ("angle", "axis") and (p.angle is None or (measure == "axis" and p.axis is None)):
        return None
    got = op(p.R.copy())
    if measure == "round trip":
        g = np.asarray(got, dtype=float)
        return float(np.abs(g - p.R).max()) if g.shape == (3, 3) else math.inf
    theta, axis = got
    if measure == "angle":
        return _angle_error(theta, p.angle)  # type: ignore[arg-type]
    return _axis_error(theta, axis, p)


@dataclass
class Cell:
    value: float | None = None  # None: not applicable at this point
    status: str = "ok"  # ok | n/a | error
    detail: str = ""

    def text(self) -> str:
        if self.status != "ok":
            return self.status
        if self.value is None:
            return "—"
        v = self.value
        shown = "nan" if math.isnan(v) else ("0" if v == 0 else f"{v:.1e}")
        return f"**wrong** ({shown})" if not v <= WRONG else shown


def _measure(op: Op | None, measure: str, points: Sequence[ap.Point]) -> Cell:
    """The largest error of ``op`` over ``points``."""
    if op is None:
        return Cell(status="n/a")
    worst: float | None = None
    for p in points:
        try:
            e = error(op, measure, p)
        except Exception as exc:  # a peer that raises on a valid rotation
            return Cell(status="error", detail=f"{p.label}: {type(exc).__name__}: {exc}")
        if e is not None:
            e = math.inf if math.isnan(e) else e
            worst = e if worst is None else max(worst, e)
    return Cell(worst)


@dataclass
class Accuracy:
    """What ``measure_all`` found: rows (point labels), columns, and cells per table."""

    rows: list[str]
    columns: list[Library]
    skipped: list[str]
    cells: dict[str, list[list[Cell]]]  # table key -> row -> column
    n_random: int


def measure_all(n_random: int = RANDOM, libs: Sequence[str] | None = None) -> Accuracy:
    """Every table at every point, for the libraries that import (``libs``: labels)."""
    groups = [[p] for p in ap.adversarial()]
    rows = [g[0].label for g in groups]
    if n_random:
        groups.append(ap.random_points(n_random))
        rows.append(f"random (max over {n_random:,}, seeded)")
    columns, skipped, ops = [], [], []
    for lib in LIBRARIES:
        if libs is not None and lib.label not in libs:
            continue
        why = _imports(lib.module)
        if why is not None:
            skipped.append(f"{lib.label}: not available ({why})")
            continue
        columns.append(lib)
        ops.append(lib.ops())
    cells: dict[str, list[list[Cell]]] = {}
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        for key, _, op, measure in TABLES:
            cells[key] = [[_measure(o.get(op), measure, g) for o in ops] for g in groups]
    return Accuracy(rows, columns, skipped, cells, n_random)


def _imports(module: str) -> str | None:
    try:
        __import__(module)
    except Exception as exc:
        return f"{type(exc).__name__}: {exc}"
    return None


def posekit_worst(acc: Accuracy) -> float:
    """posekit's largest error over every table and point."""
    i = [c.label for c in acc.columns].index("posekit")
    vals = [row[i].value for t in acc.cells.values() for row in t if row[i].value is not None]
    return max(vals)


def markdown(acc: Accuracy, command: str, date: str) -> str:
    """The report: command, how to read it, the libraries, one table per operation."""
    dists = {"posekit": "posekit", "scipy": "scipy", "spatialmath.base": "spatialmath-python"}
    dists |= {"transforms3d": "transforms3d", "pytransform3d": "pytransform3d"}
    dists |= {"numpy-quaternion": "numpy-quaternion", "scipy assume_valid": "scipy"}
    out = [
        "# Accuracy at adversarial rotations: posekit and its peers",
        "",
        f"Generated by `{command}` on {date}; do not edit by hand (run it again).",
        "",
        READING.format(wrong=WRONG),
        "",
        "| column | version | functions |",
        "|---|---|---|",
        *(f"| {c.label} | {_version(dists[c.label])} | {c.calls} |" for c in acc.columns),
        "",
        *([f"- {s}" for s in acc.skipped] + [""] if acc.skipped else []),
    ]
    out += _summary(acc)
    notes: list[str] = []
    for key, title, _, _ in TABLES:
        out += [f"## {title}", "", "| point | " + " | ".join(c.label for c in acc.columns) + " |"]
        out.append("|---|" + "---|" * len(acc.columns))
        for label, row in zip(acc.rows, acc.cells[key], strict=True):
            if all(c.value is None and c.status != "error" for c in row):
                continue  # the measure applies at no point of this row
            texts = []
            for c in row:
                t = c.text()
                if c.detail:
                    notes.append(c.detail)
                    t += f" [{len(notes)}]"
                texts.append(t)
            out.append(f"| {label} | " + " | ".join(texts) + " |")
        out.append("")
    if notes:
        out += ["## Notes", "", *(f"{i + 1}. {t}" for i, t in enumerate(notes)), ""]
    return "\n".join(out)


def _version(dist: str) -> str:
    from .machine import posekit_version

    return posekit_version() if dist == "posekit" else version(dist)


def _summary(acc: Accuracy) -> list[str]:
    """Per library: its largest error, and the cells it gets wrong or cannot compute."""
    out = [
        "## Summary",
        "",
        "| library | largest error | cells above 1e-14 | cells **wrong** | cells *error* |",
        "|---|---|---|---|---|",
    ]
    for i, c in enumerate(acc.columns):
        cells = [row[i] for t in acc.cells.values() for row in t]
        vals = [x.value for x in cells if x.value is not None]
        worst = f"{max(vals):.1e}" if vals else "—"
        above = sum(v > 1e-14 for v in vals)
        wrong = sum(not v <= WRONG for v in vals)
        errors = sum(x.status == "error" for x in cells)
        out.append(f"| {c.label} | {worst} | {above} | {wrong} | {errors} |")
    return [*out, ""]


READING = """\
Every library reads the same float64 matrices. Each is built from an exact generator (an
angle and an axis by Rodrigues' formula, or three Euler or roll-pitch-yaw angles) in
60-digit decimal arithmetic, independently of posekit and of every peer, and rounded once
to float64. A round trip (R → quaternion → R, R → angles → R, R → log → exp → R, each
library with its own pair of functions) is judged against that matrix; the angle and the
axis against the generator's (an angle returned as 2π − θ or −θ, with the axis reversed,
is the same rotation and counts as θ; the angle's difference is taken in decimal; the
axis's sign is free only at exactly π). Cells: the largest
absolute error over the entries, in float64 (about 1.1e-16 is one rounding of an entry
near 1); **wrong** marks an error above {wrong:g}; *error*: the library raised on a valid
rotation (see the notes); *n/a*: the library has no such operation; —: the measure does not
apply (the axis of the identity). Generic angles of the Euler and roll-pitch-yaw points:
0.7 and −1.2 rad; the generic axis is (1, 2, 3)/√14."""
