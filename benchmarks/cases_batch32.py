"""Float32 batch cases: the issue-12 conversions (``targets.COPY_CASES``) on float32
inputs, for posekit (its kernels and its NumPy path), its copy floor and scipy.

scipy computes in float64 whatever it is given (its result is float64); posekit keeps
float32. A correct result is within 1e-5 of the float64 reference (float32 rounding).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

import numpy as np

from .registry import Case, Inputs
from .targets import COPY_CASES, F32

#: The columns kept for float32 (the floors and peers of float64 that take float32).
_KEPT = ("posekit", "posekit.numpy", "posekit.nocheck", "copy", "scipy", "scipy.fast")
#: The largest error of a correct float32 result.
ATOL32 = 1e-5


def _float32(make: Callable[[np.random.Generator, int], Inputs]) -> Callable[..., Inputs]:
    def make32(rng: np.random.Generator, n: int) -> Inputs:
        x = make(rng, n)
        return {
            k: v.astype(np.float32) if isinstance(v, np.ndarray) and v.dtype == np.float64 else v
            for k, v in x.items()
        }

    return make32


def float32_cases(float64: Sequence[Case]) -> list[Case]:
    """The float32 twins of the float64 batch cases in ``COPY_CASES``."""
    return [
        replace(
            c,
            name=c.name + F32,
            title=f"{c.title}, float32",
            make=_float32(c.make),
            variants=tuple(v for v in c.variants if v.lib in _KEPT),
            edges=lambda: [],
            atol=ATOL32,
        )
        for c in float64
        if c.name in COPY_CASES
    ]
