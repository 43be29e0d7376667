"""The generic path (:mod:`posekit.core._generic`) is imported with the first array of
another library, and not before (``import posekit`` and NumPy calls never pay for it)."""

from __future__ import annotations

import subprocess
import sys

import pytest

CODE = """
import sys, numpy as np, posekit as pk
import array_api_strict as xp
R = pk.rpy2r(0.1, 0.2, 0.3)
pk.r2q(R); pk.SE3.Rx(0.2) * pk.SE3.Ry(0.1)
before = "posekit.core._generic" in sys.modules
q = pk.r2q(xp.asarray(R))
np.testing.assert_allclose(np.asarray(q), pk.r2q(R), atol=1e-15)
print(before, "posekit.core._generic" in sys.modules)
"""


def test_generic_path_is_imported_with_the_first_foreign_array() -> None:
    pytest.importorskip("array_api_strict")
    pytest.importorskip("array_api_compat")
    out = subprocess.run([sys.executable, "-c", CODE], capture_output=True, text=True)
    assert out.stdout.strip() == "False True", out.stderr
