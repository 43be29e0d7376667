"""Inputs of the cases: generic random poses for timing, special ones for checking.

Timing uses generic inputs (seeded, away from every singularity) so that no library's
special-case branch is what gets measured. The correctness check adds the inputs where
formulas break down: the identity, 180 degrees, just short of it, tiny angles and gimbal
lock.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

import posekit as pk

from .registry import Edge, Inputs

PI = math.pi
_AXIS = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)


def _unit_rows(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    v = rng.normal(size=(*shape, 3))
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _angles(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    a = rng.uniform(-PI, PI, size=(*shape, 3))
    a[..., 1] = rng.uniform(0.2, PI - 0.2, size=shape)
    return a


def _twists(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    w = _unit_rows(rng, shape) * rng.uniform(0.1, PI - 0.1, size=(*shape, 1))
    return np.concatenate((rng.normal(size=(*shape, 3)), w), axis=-1)


_GENERATORS: dict[str, Callable[[np.random.Generator, tuple[int, ...]], Any]] = {
    "theta": lambda rng, s: rng.uniform(0.1, PI - 0.1, size=s),
    "angles": _angles,
    "R": lambda rng, s: pk.rand_r(rng, s),
    "T": lambda rng, s: pk.rand_tr(rng, s),
    "T1": lambda rng, s: pk.rand_tr(rng, s),
    "T2": lambda rng, s: pk.rand_tr(rng, s),
    "R1": lambda rng, s: pk.rand_r(rng, s),
    "R2": lambda rng, s: pk.rand_r(rng, s),
    "Tone": lambda rng, s: pk.rand_tr(rng),
    "q": lambda rng, s: pk.rand_q(rng, s),
    "q1": lambda rng, s: pk.rand_q(rng, s),
    "q2": lambda rng, s: pk.rand_q(rng, s),
    "p": lambda rng, s: rng.normal(size=(*s, 3)),
    "v": _unit_rows,
    "xi": _twists,
    "s": lambda rng, s: 0.3,
    "w": lambda rng, s: _unit_rows(rng, s) * rng.uniform(0.1, PI - 0.1, size=(*s, 1)),
    "S": lambda rng, s: pk.skew(_unit_rows(rng, s) * rng.uniform(0.1, PI - 0.1, size=(*s, 1))),
    "o": lambda rng, s: rng.normal(size=(*s, 3)),
    "a": lambda rng, s: rng.normal(size=(*s, 3)),
}


def make(*keys: str) -> Callable[[np.random.Generator, int], Inputs]:
    """A case's ``make``: the named inputs, single (``n == 0``) or N of each."""

    def build(rng: np.random.Generator, n: int) -> Inputs:
        shape = (n,) if n else ()
        x: Inputs = {}
        for key in keys:
            value = _GENERATORS[key](rng, shape)
            if isinstance(value, np.ndarray) and value.ndim == 0:
                value = float(value)
            x[key] = value
        if "angles" in x and not n:
            x["a"], x["b"], x["c"] = (float(v) for v in x["angles"])
        return x

    return build


# -- special inputs --------------------------------------------------------------------


def special_rotations() -> list[tuple[str, np.ndarray]]:
    """Rotations where naive formulas lose accuracy or divide by zero."""
    return [
        ("identity", np.eye(3)),
        ("180° about x", pk.rotx(PI)),
        ("180° about (1,2,3)", pk.angvec2r(PI, _AXIS)),
        ("180°-1e-7 about (1,2,3)", pk.angvec2r(PI - 1e-7, _AXIS)),
        ("1e-9 rad about (1,2,3)", pk.angvec2r(1e-9, _AXIS)),
        ("ZYZ lock θ=0", pk.eul2r(0.3, 0.0, 0.2)),
        ("ZYZ lock θ=π", pk.eul2r(0.3, PI, 0.2)),
        ("pitch +π/2", pk.rpy2r(0.3, PI / 2, 0.2)),
        ("pitch -π/2", pk.rpy2r(0.3, -PI / 2, 0.2)),
    ]


def rotation_edges() -> list[Edge]:
    return [Edge(label, {"R": R}) for label, R in special_rotations()]


def transform_edges() -> list[Edge]:
    t = np.array([1.0, -2.0, 0.5])
    return [Edge(label, {"T": pk.rt2tr(R, t)}) for label, R in special_rotations()]


def quaternion_edges() -> list[Edge]:
    qs = [
        ("identity", [1.0, 0.0, 0.0, 0.0]),
        ("180° about x", [0.0, 1.0, 0.0, 0.0]),
        ("180° about (0.6,0,0.8)", [0.0, 0.6, 0.0, 0.8]),
    ]
    return [Edge(label, {"q": np.array(q)}) for label, q in qs]


def angle_edges() -> list[Edge]:
    return [
        Edge(label, {"theta": t, "angles": np.array(a), "a": a[0], "b": a[1], "c": a[2]})
        for label, t, a in (
            ("zero", 0.0, (0.0, 0.0, 0.0)),
            ("π, lock", PI, (0.3, PI, 0.2)),
            ("π/2", PI / 2, (0.3, PI / 2, 0.2)),
        )
    ]


def angvec_edges() -> list[Edge]:
    return [
        Edge(label, {"theta": t, "v": _AXIS.copy()})
        for label, t in (("θ=0", 0.0), ("θ=π", PI), ("θ=1e-9", 1e-9))
    ]


def twist_edges() -> list[Edge]:
    v = np.array([1.0, -2.0, 0.5])
    return [
        Edge(label, {"xi": np.concatenate((v, w))})
        for label, w in (
            ("ω=0 (pure translation)", np.zeros(3)),
            ("|ω|=1e-9", 1e-9 * _AXIS),
            ("|ω|=π", PI * _AXIS),
            ("|ω|=π-1e-7", (PI - 1e-7) * _AXIS),
        )
    ]


def interp_edges() -> list[Edge]:
    T0 = pk.rt2tr(pk.angvec2r(1.0, _AXIS), [1.0, 2.0, 3.0])
    T1 = pk.rt2tr(pk.angvec2r(1.0 + 1e-9, _AXIS), [1.0, 2.0, 3.0])
    return [
        Edge("T0 = T1", {"T1": T0, "T2": T0.copy(), "s": 0.3}),
        Edge("T0, T1 1e-9 rad apart", {"T1": T0, "T2": T1, "s": 0.3}),
    ]


def bad_transform_edges() -> list[Edge]:
    T = pk.rt2tr(pk.rotx(0.3), [1.0, 2.0, 3.0])
    return [
        Edge("1.01·R", {"T": pk.rt2tr(1.01 * pk.rotx(0.3), [1.0, 2.0, 3.0])}, True),
        Edge("a reflection", {"T": T @ np.diag([1.0, 1.0, -1.0, 1.0])}, True),
    ]


def stacked(edges: Iterable[Edge], generic: Inputs) -> list[Edge]:
    """Batch form of single-pose edges: each special input stacked with a generic one."""
    out = []
    for e in edges:
        x = {}
        for key, value in e.inputs.items():
            if key in generic and key not in ("s",):
                x[key] = np.stack((np.asarray(value, dtype=float), np.asarray(generic[key])))
        out.append(Edge(e.label, x, e.raises))
    return out


def batch_edges(
    single: Callable[[], list[Edge]], make_single: Callable[[np.random.Generator, int], Inputs]
) -> Callable[[], list[Edge]]:
    """The batch edges of a batch case whose inputs have the single edges' keys."""

    def edges() -> list[Edge]:
        generic = make_single(np.random.default_rng(1), 0)
        return stacked(single(), generic)

    return edges
