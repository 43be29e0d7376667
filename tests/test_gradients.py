"""Gradients of the core functions at every singular point, on JAX and PyTorch (issue 11).

Every case is a map from a flat float64 vector to a flat output, at one point, with the
distance ``rho`` of that point from the nearest singularity (1 for a generic point).
Functions of a rotation or a transform are differentiated in the tangent space,
``δ ↦ f(R0 Exp(δ))`` at ``δ = 0``: on the autodiff side the curve is
``R0 (I + [δ] + [δ]²/2)`` (the same first derivative at 0, and nothing that is itself
under test), on the NumPy finite-difference side ``R0 trexp(±h e_i)`` (exact rotations).

Checks, for every case and every framework mode (JAX x64 jacrev, jacfwd, ``jit(jacrev)``;
PyTorch float64 autograd): the Jacobian is finite, all modes agree, and it equals central
differences. The step is ``h = c·rho`` with ``c = (eps/rho)^(1/3)``, which balances the
truncation error (relative ``c²``, for a function whose natural scale is ``rho``) against
the rounding error (the input's entries carry an absolute error eps, which such a function
amplifies by ``1/rho``: relative ``eps/(rho c)``); the tolerance is 20 times that balanced
error, relative to the largest Jacobian entry. The exponential and the logarithm are also
compared with the analytic Jacobians ``trjacr`` at 1e-9 relative. Where a map is not
differentiable, the gradient is the one-sided choice its docstring's "Gradients" note
states, and the tests below check that choice. PyTorch float32: the same cases finite.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import posekit as pk

torch = pytest.importorskip("torch", reason="torch not installed")
jax = pytest.importorskip("jax", reason="jax not installed")
pytest.importorskip("array_api_compat", reason="array-api-compat not installed")
jax.config.update("jax_enable_x64", True)
import jax.numpy as jnp  # noqa: E402

EPS = float(np.finfo(np.float64).eps)
AXES = {"x": np.array([1.0, 0.0, 0.0]), "g": np.array([0.48, -0.6, 0.64])}
AXES["g"] = AXES["g"] / np.linalg.norm(AXES["g"])
# (angle, distance to the nearest singularity: 0 or π)
ANGLES = {
    "0": (0.0, 0.0),
    "1e-12": (1e-12, 1e-12),
    "1e-9": (1e-9, 1e-9),
    "1e-6": (1e-6, 1e-6),
    "0.7": (0.7, 1.0),
    "pi-1e-9": (np.pi - 1e-9, 1e-9),
    "pi": (np.pi, 0.0),
}
ROTS = {f"{a}@{n}": (ANGLES[a][0] * AXES[n], ANGLES[a][1]) for a in ANGLES for n in AXES}


def _asarray(lib: str, a: Any, like: Any) -> Any:
    if lib == "torch":
        return torch.as_tensor(np.asarray(a), dtype=like.dtype)
    if lib == "jax":
        return jnp.asarray(np.asarray(a), dtype=like.dtype)
    return np.asarray(a, dtype=np.float64)


def _lib(x: Any) -> str:
    if isinstance(x, np.ndarray):
        return "numpy"
    return "torch" if isinstance(x, torch.Tensor) else "jax"


def _curve(R0: np.ndarray, d: Any) -> Any:
    """``R0 Exp(d)`` to first order (autodiff) or exactly (NumPy)."""
    lib = _lib(d)
    if lib == "numpy":
        return R0 @ pk.trexp(d)
    s = pk.skew(d) if R0.shape[-1] == 3 else pk.skewa(d)
    eye = _asarray(lib, np.eye(R0.shape[-1]), d)
    return _asarray(lib, R0, d) @ (eye + s + s @ s / 2.0)


class Case:
    """``f`` on a flat vector near ``x0``; ``R0`` set for a tangent-space case."""

    def __init__(
        self,
        f: Callable[[Any], Any],
        x0: Any,
        rho: float,
        R0: np.ndarray | None = None,
        homogeneous: bool = False,
    ) -> None:
        self.x0, self.rho, self.R0 = np.asarray(x0, dtype=np.float64), rho, R0
        # a homogeneous map of a vector of length rho (qunit, qinv, ...): its input's
        # rounding is relative, eps rho, so it is conditioned as at rho = 1
        self.homogeneous = homogeneous
        self._f = f

    def __call__(self, x: Any) -> Any:
        arg = x if self.R0 is None else _curve(self.R0, x)
        y = self._f(arg)
        return y.reshape(-1) if hasattr(y, "reshape") else y

    def numpy(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self(x), dtype=np.float64).reshape(-1)

    def fd(self) -> tuple[np.ndarray, float]:
        """Central differences and their tolerance, relative to the largest entry."""
        size = self.rho if self.rho > 0 else 1.0
        rho = 1.0 if self.homogeneous else size
        c = min((EPS / rho) ** (1.0 / 3.0), 0.1)
        h = c * size
        cols = []
        for i in range(self.x0.size):
            e = np.zeros_like(self.x0)
            e[i] = h
            cols.append((self.numpy(self.x0 + e) - self.numpy(self.x0 - e)) / (2 * h))
        return np.stack(cols, axis=-1), 20.0 * max(c * c, EPS / (rho * c))


@functools.cache
def jacobians(name: str, dtype: str = "float64") -> dict[str, np.ndarray]:
    """The Jacobian of case ``name`` at its point in every mode, as NumPy: PyTorch autograd
    always, and for the cases of :data:`JAX` JAX's jacrev, jacfwd and ``jit(jacrev)``."""
    case = CASES[name]
    out: dict[str, np.ndarray] = {}
    t = torch.tensor(case.x0, dtype=getattr(torch, dtype))
    out["torch"] = torch.autograd.functional.jacobian(case, t).detach().numpy()
    if dtype != "float64" or name not in JAX:
        return out
    x = jnp.asarray(case.x0)
    out["jax.jacrev"] = np.asarray(jax.jacrev(case)(x))
    out["jax.jacfwd"] = np.asarray(jax.jacfwd(case)(x))
    out["jax.jit(jacrev)"] = np.asarray(jax.jit(jax.jacrev(case))(x))
    return out


def _q(w: np.ndarray) -> np.ndarray:
    return np.asarray(pk.r2q(pk.trexp(w)))


def _t(lib: str, a: Any, like: Any) -> Any:
    return _asarray(lib, a, like)


def _rot_cases() -> dict[str, Case]:
    """Functions of a rotation (tangent space) and of a rotation vector, at every ROT."""
    f_r: dict[str, Callable[[Any], Any]] = {
        "r2q": lambda R: pk.r2q(R, check=False),
        "trlog": lambda R: pk.trlog(R, twist=True, check=False),
        "tr2angvec.theta": lambda R: pk.tr2angvec(R, check=False)[0],
        "tr2angvec.axis": lambda R: pk.tr2angvec(R, check=False)[1],
        "tr2eul": lambda R: pk.tr2eul(R, check=False),
        "tr2rpy.xyz": lambda R: pk.tr2rpy(R, check=False),
        "tr2rpy.zyx": lambda R: pk.tr2rpy(R, order="zyx", check=False),
        "trnorm": pk.trnorm,
        "angdist": lambda R: pk.angdist(R, _t(_lib(R), pk.rotz(0.2), R)),
        "q2r(r2q)": lambda R: pk.q2r(pk.r2q(R, check=False)),
        "trinterp(I,R,0.3)": lambda R: pk.trinterp(_t(_lib(R), np.eye(3), R), R, 0.3),
    }
    f_w: dict[str, Callable[[Any], Any]] = {
        "trexp": pk.trexp,
        "trjacl": pk.trjacl,
        "trjacr": pk.trjacr,
        "trjacl.inv": lambda w: pk.trjacl(w, inv=True),
        "trjacr.inv": lambda w: pk.trjacr(w, inv=True),
        "angvec2r(1,w)": lambda w: pk.angvec2r(1.0, w),
    }
    cases = {}
    for pn, (w, rho) in ROTS.items():
        R0 = np.asarray(pk.trexp(w))
        for fn, f in f_r.items():
            # the axis of a zero rotation and θ = |ω| at 0 are not differentiable
            cases[f"{fn} @ {pn}"] = Case(f, np.zeros(3), rho, R0)
        for fn, f in f_w.items():
            if fn.startswith("angvec2r") and not w.any():
                continue  # refused: a zero axis with a non-zero angle
            # exp and the Jacobians are smooth functions of ω (singular only at |ω| = 2π);
            # angvec2r normalizes its axis: natural scale |ω|
            rho = min(1.0, float(np.linalg.norm(w))) if fn.startswith("angvec2r") else 1.0
            cases[f"{fn} @ {pn}"] = Case(f, w, rho)
    return cases


def _euler_cases() -> dict[str, Case]:
    """The 24 sequences at their singular middle angles and within 1e-12 of them."""
    cases = {}
    for first in "XYZ":
        for mid in "XYZ":
            for last in "XYZ":
                if mid in (first, last):
                    continue
                seq = first + mid + last
                locks = (0.0, np.pi) if first == last else (np.pi / 2, -np.pi / 2)
                for m in locks:
                    for off in (1e-12, -1e-12):
                        for s in (seq, seq.lower()):
                            R0 = np.asarray(pk.euler2r(s, 0.3, m + off, -0.4))
                            cases[f"tr2euler {s} {m:+.4f}{off:+g}"] = Case(
                                lambda R, s=s: pk.tr2euler(R, s, check=False),
                                np.zeros(3),
                                1e-12,
                                R0,
                            )
    return cases


def _se3_cases() -> dict[str, Case]:
    cases = {}
    for pn in ("0@g", "1e-9@g", "0.7@g", "pi-1e-9@g", "pi@x", "pi@g"):
        w, rho = ROTS[pn]
        xi = np.concatenate([[0.3, -0.1, 0.2], w])
        T0 = np.asarray(pk.trexp(xi))
        cases[f"trexp6 @ {pn}"] = Case(pk.trexp, xi, 1.0)
        cases[f"trjacr6 @ {pn}"] = Case(pk.trjacr, xi, 1.0)
        cases[f"trjacl6.inv @ {pn}"] = Case(lambda x: pk.trjacl(x, inv=True), xi, 1.0)
        cases[f"trlog6 @ {pn}"] = Case(
            lambda T: pk.trlog(T, twist=True, check=False), np.zeros(6), rho, T0
        )
        cases[f"trnorm4 @ {pn}"] = Case(pk.trnorm, np.zeros(6), 1.0, T0)
        cases[f"trinv @ {pn}"] = Case(pk.trinv, np.zeros(6), 1.0, T0)
        cases[f"tr2adjoint @ {pn}"] = Case(pk.tr2adjoint, np.zeros(6), 1.0, T0)
    return cases


def _quat_cases() -> dict[str, Case]:
    q = _q(np.array([0.4, -0.3, 0.2]))
    p = _q(np.array([-0.1, 0.5, 0.3]))
    cases: dict[str, Case] = {}
    for scale, rho in ((1.0, 1.0), (1e-6, 1e-6), (1e-12, 1e-12), (1e-150, 1e-150)):
        for fn, f in (("qunit", pk.qunit), ("qinv", pk.qinv), ("qnorm", pk.qnorm)):
            cases[f"{fn} @ |q|={scale:g}"] = Case(f, scale * q, rho, homogeneous=True)
        cases[f"angvec2r(0.5,v) @ |v|={scale:g}"] = Case(
            lambda v: pk.angvec2r(0.5, v), scale * AXES["g"], rho, homogeneous=True
        )
    # Shepperd's four branches tie (trace = r11 = r22 = r33 = 0): smooth on rotations
    tie = np.asarray(pk.trexp(2 * np.pi / 3 * np.ones(3) / np.sqrt(3)))
    cases["r2q @ Shepperd tie"] = Case(lambda R: pk.r2q(R, check=False), np.zeros(3), 1.0, tie)
    cases["qqmul"] = Case(lambda x: pk.qqmul(x[:4], x[4:]), np.concatenate([q, p]), 1.0)
    cases["qconj"] = Case(pk.qconj, q, 1.0)
    cases["q2r"] = Case(pk.q2r, q, 1.0)
    cases["qvmul"] = Case(lambda x: pk.qvmul(x[:4], x[4:]), np.concatenate([q, [1, 2, 3]]), 1.0)
    for s in (0.0, 0.3, 1.0):
        for sign in (1.0, -1.0):
            # slerp(q0, q1) with q1 = ±q0: the two arguments differentiated separately
            cases[f"qslerp(q, {sign:+g}q, {s})"] = Case(
                lambda x, s=s: pk.qslerp(x[:4], x[4:], s), np.concatenate([q, sign * q]), 1.0
            )
        cases[f"qslerp(q, p, {s})"] = Case(
            lambda x, s=s: pk.qslerp(x[:4], x[4:], s), np.concatenate([q, p]), 1.0
        )
    cases["oa2r"] = Case(lambda x: pk.oa2r(x[:3], x[3:]), np.array([0, 1, 0.1, 0.1, 0, 1]), 1.0)
    cases["eul2r"] = Case(lambda x: pk.eul2r(x), np.array([0.3, 0.0, -0.4]), 1.0)
    cases["rpy2r"] = Case(lambda x: pk.rpy2r(x), np.array([0.3, np.pi / 2, -0.4]), 1.0)
    cases["euler2r ZXZ"] = Case(lambda x: pk.euler2r("ZXZ", x), np.array([0.3, 0, -0.4]), 1.0)
    return cases


CASES = {**_rot_cases(), **_euler_cases(), **_se3_cases(), **_quat_cases()}
# JAX (eager and jit, forward and reverse) on every function at the hardest points: each
# case costs about a second of tracing, so not on all of them (PyTorch runs every case).
_JAX_POINTS = ("@ 0@g", "@ 1e-12@g", "@ pi-1e-9@g", "@ pi@x", "@ pi@g", "1e-12", "0.3)")
_JAX_EULER = ("tr2euler ZYX", "tr2euler zyx", "tr2euler ZYZ", "tr2euler xyx")
JAX = {
    n
    for n in CASES
    if (n.endswith(_JAX_POINTS) and not n.startswith("tr2euler")) or n.startswith(_JAX_EULER)
}
# Points where the map is not differentiable (one-sided choices, tested below instead).
_AT_0 = ("tr2angvec", "tr2eul")
_AT_PI = ("trlog", "r2q", "tr2angvec", "tr2eul", "trinterp")
NOT_DIFFERENTIABLE = {
    name
    for name in CASES
    if (name.startswith(_AT_0) and name.endswith(("@ 0@x", "@ 0@g")))
    or (name.startswith(_AT_PI) and name.endswith(("@ pi@x", "@ pi@g")))
} | {
    "angdist @ pi@x",  # rotx(π) is π away from rotz(0.2): the distance is at its maximum
    "tr2rpy.xyz @ pi@x",  # roll = π: the (-π, π] wrap
    "tr2rpy.zyx @ pi@x",
}
# qinv's gradient has 1/|q|⁴, which overflowed below |q| ~ 1e-77 (float64) and ~1e-10
# (float32) before qinv rescaled there: no case is expected to fail now.
_OVERFLOW: dict[str, str] = {}


def _params(names: Any, dtype: str) -> list[Any]:
    xfail = pytest.mark.xfail(strict=True, reason="qinv's gradient overflows near |q| = 0")
    return [pytest.param(n, marks=xfail) if _OVERFLOW.get(n) == dtype else n for n in sorted(names)]


@pytest.mark.parametrize("name", _params(CASES, "float64"))
def test_finite_and_modes_agree(name: str) -> None:
    jacs = jacobians(name)
    ref = jacs["torch"]
    # the modes round differently; a Jacobian near a singularity (rho) is conditioned ~1/rho
    case = CASES[name]
    rho = 1.0 if case.homogeneous else min(1.0, case.rho or 1.0)
    scale = max(1.0, float(np.abs(ref).max())) / rho**0.5
    for mode, j in jacs.items():
        assert np.isfinite(j).all(), (mode, j)
        np.testing.assert_allclose(j, ref, rtol=0, atol=1e-12 * scale, err_msg=mode)


@pytest.mark.parametrize("name", _params(set(CASES) - NOT_DIFFERENTIABLE, "float64"))
def test_equals_central_differences(name: str) -> None:
    case = CASES[name]
    fd, rtol = case.fd()
    j = jacobians(name)["torch"]
    scale = max(1.0, float(np.abs(fd).max()))
    np.testing.assert_allclose(j, fd, atol=rtol * scale)


# |q| = 1e-150 underflows to 0 in float32, where qunit refuses: not a float32 case
@pytest.mark.parametrize("name", _params([n for n in CASES if "1e-150" not in n], "float32"))
def test_float32_finite(name: str) -> None:
    j = jacobians(name, "float32")["torch"]
    assert np.isfinite(j).all(), j


# -- the analytic Jacobians of exp and log, and the documented one-sided choices ----------


def _both(case: Case) -> list[np.ndarray]:
    x = jnp.asarray(case.x0)
    t = torch.autograd.functional.jacobian(case, torch.tensor(case.x0)).numpy()
    return [t, np.asarray(jax.jit(jax.jacrev(case))(x))]


@pytest.mark.parametrize("pn", ROTS)
def test_exp_log_equal_analytic_jacobians(pn: str) -> None:
    """d Exp(ω)/dω_i = Exp(ω) [J_r(ω) e_i]x, and d Log(R Exp(δ))/dδ = J_r(Log R)⁻¹ (at π
    the latter is the documented one-sided choice, the branch of the returned ω)."""
    w = ROTS[pn][0]
    R = np.asarray(pk.trexp(w))
    ref = np.stack([(R @ pk.skew(pk.trjacr(w) @ e)).reshape(-1) for e in np.eye(3)], -1)
    for j in _both(Case(pk.trexp, w, 1.0)):
        np.testing.assert_allclose(j, ref, rtol=0, atol=1e-12)
    w_out = np.asarray(pk.trlog(R, twist=True))
    for j in _both(Case(lambda R: pk.trlog(R, twist=True, check=False), np.zeros(3), 1.0, R)):
        np.testing.assert_allclose(j, pk.trjacr(w_out, inv=True), rtol=0, atol=1e-9)


@pytest.mark.parametrize("pn", ["0@g", "1e-9@g", "0.7@g", "pi-1e-9@g", "pi@x", "pi@g"])
def test_se3_log_equals_analytic_jacobian(pn: str) -> None:
    xi = np.concatenate([[0.3, -0.1, 0.2], ROTS[pn][0]])
    T = np.asarray(pk.trexp(xi))
    xi_out = np.asarray(pk.trlog(T, twist=True))
    case = Case(lambda T: pk.trlog(T, twist=True, check=False), np.zeros(6), 1.0, T)
    for j in _both(case):
        np.testing.assert_allclose(j, pk.trjacr(xi_out, inv=True), rtol=0, atol=1e-9)


_LOCKS = [
    (s, m)
    for f in "XYZ"
    for mid in "XYZ"
    for last in "XYZ"
    if mid not in (f, last)
    for s in (f + mid + last, (f + mid + last).lower())
    for m in ((0.0, np.pi) if f == last else (np.pi / 2, -np.pi / 2))
]


@pytest.mark.parametrize(("seq", "mid"), _LOCKS)
def test_euler_gradient_at_gimbal_lock(seq: str, mid: float) -> None:
    """At the lock: the gradients of a (held at 0) and of the middle angle are 0, and that
    of c is a unit vector (c is the free angle about the locked axis): |J| = 1."""
    R0 = np.asarray(pk.euler2r(seq, 0.3, mid, -0.4))
    case = Case(lambda R: pk.tr2euler(R, seq, check=False), np.zeros(3), 1.0, R0)
    jacs = _both(case) if seq in ("ZYX", "zyz") else [jacobians_torch(case)]
    for j in jacs:
        np.testing.assert_array_equal(j[:2], 0.0)
        np.testing.assert_allclose(np.linalg.norm(j[2]), 1.0, atol=1e-14)


def jacobians_torch(case: Case) -> np.ndarray:
    return torch.autograd.functional.jacobian(case, torch.tensor(case.x0)).numpy()


@pytest.mark.parametrize("pn", ["pi@x", "pi@g"])
def test_r2q_gradient_at_180_degrees(pn: str) -> None:
    """At s = 0 the sign rule s >= 0 switches; the gradient is that of the returned q's
    branch: dq/dδ_i = q ⊗ (0, e_i) / 2."""
    R0 = np.asarray(pk.trexp(ROTS[pn][0]))
    q = np.asarray(pk.r2q(R0))
    ref = np.stack([pk.qqmul(q, np.concatenate([[0.0], e])) / 2 for e in np.eye(3)], -1)
    for j in _both(Case(lambda R: pk.r2q(R, check=False), np.zeros(3), 1.0, R0)):
        np.testing.assert_allclose(j, ref, rtol=0, atol=1e-15)


def test_angvec_gradient_at_identity() -> None:
    """θ = |ω| and the axis are not differentiable at the identity: both gradients are 0."""
    for f in (lambda R: pk.tr2angvec(R, check=False)[0], lambda R: pk.tr2angvec(R)[1]):
        for j in _both(Case(f, np.zeros(3), 1.0, np.eye(3))):
            np.testing.assert_array_equal(j, 0.0)
