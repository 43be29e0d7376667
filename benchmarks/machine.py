"""What the numbers were measured on: CPU, versions, BLAS, the environment that slows NumPy."""

from __future__ import annotations

import os
import platform
import subprocess
import sys
from pathlib import Path

import numpy as np

from . import allocator
from .registry import LABELS, LIBS, distribution, unavailable, version

ROOT = Path(__file__).resolve().parent.parent
#: Environment variables that change NumPy's speed; recorded, never changed.
BLAS_ENV = (
    "OPENBLAS_CORETYPE",
    "OPENBLAS_L2_SIZE",
    "OPENBLAS_NUM_THREADS",
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
)


def cpu() -> str:
    """The CPU model and the number of logical CPUs."""
    name = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                name = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{name}, {os.cpu_count()} logical CPUs"


def _git(*args: str) -> str:
    try:
        done = subprocess.run(
            ["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=10, check=False
        )
    except (OSError, subprocess.SubprocessError):
        return ""
    return done.stdout.strip() if done.returncode == 0 else ""


def posekit_version() -> str:
    commit = _git("rev-parse", "--short", "HEAD")
    if not commit:
        return version("posekit")
    dirty = " with uncommitted changes" if _git("status", "--porcelain", "--", "src") else ""
    return f"{version('posekit')} (commit {commit}{dirty})"


def blas() -> str:
    """threadpoolctl's view of the BLAS NumPy loaded, or NumPy's build configuration."""
    try:
        from threadpoolctl import threadpool_info
    except ImportError:
        try:
            info = np.show_config(mode="dicts")
        except TypeError:  # NumPy < 1.26
            info = {}
        lib = (info or {}).get("Build Dependencies", {}).get("blas", {})
        name = f"{lib.get('name', '?')} {lib.get('version', '')}".strip()
        return f"{name} (threadpoolctl not installed: threads and core type not shown)"
    pools = [
        f"{p.get('internal_api')} {p.get('version')}, {p.get('architecture', '?')} kernels, "
        f"{p.get('num_threads')} threads"
        for p in threadpool_info()
    ]
    return "; ".join(pools) or "no BLAS thread pool found"


def hugepages() -> str:
    """The kernel's transparent huge page mode (large fresh arrays page-fault less with it)."""
    try:
        text = Path("/sys/kernel/mm/transparent_hugepage/enabled").read_text().strip()
    except OSError:
        return "?"
    return next((w[1:-1] for w in text.split() if w.startswith("[")), text)


def load() -> str:
    try:
        one, five, _ = os.getloadavg()
    except OSError:
        return "?"
    return f"{one:.2f} (1 min), {five:.2f} (5 min)"


def rows(libs: tuple[str, ...]) -> list[tuple[str, str]]:
    """The header table of the report: (what, value)."""
    out = [
        ("CPU", cpu()),
        ("system", platform.platform()),
        ("Python", sys.version.split()[0]),
        ("posekit", posekit_version()),
        ("numpy", np.__version__),
        ("BLAS", blas()),
        ("transparent huge pages", hugepages()),
        ("allocator", allocator.pin()),
        ("load average before", load()),
    ]
    for name in BLAS_ENV:
        out.append((name, os.environ.get(name, "(unset)")))
    seen = {"posekit", "numpy", ""}
    for lib in LIBS:
        dist = distribution(lib)
        if lib not in libs or dist in seen:
            continue
        seen.add(dist)
        why = unavailable(lib)
        out.append((dist, version(dist) if why is None else f"skipped: {why}"))
    return out


def skipped(libs: tuple[str, ...]) -> list[str]:
    """One line per requested library that cannot be imported."""
    return [
        f"{LABELS[lib]}: not available ({why}); its variants are skipped"
        for lib in libs
        if (why := unavailable(lib)) is not None
    ]
