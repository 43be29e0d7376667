"""The pose classes on every array library: SO3, SE3, Quaternion, UnitQuaternion and Twist3
holding torch tensors, JAX arrays (eager and under ``jax.jit``, as pytrees through
``jit``, ``vmap`` and ``grad``) and array-api-strict arrays give posekit's NumPy values in
the input's kind of array and dtype; constructors validate eagerly and follow the NaN rule
under tracing; torch autograd flows through the classes (checked against central
differences in float64, at a generic point and at the identity)."""

from __future__ import annotations

import pickle
import subprocess
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import posekit as pk
from posekit import SE3, SO3, Quaternion, Twist3, UnitQuaternion

RNG = np.random.default_rng(20261215)
N = 4


def _twists() -> np.ndarray:
    xi = RNG.normal(size=(N, 6))
    xi[0] = 0.0  # the identity
    xi[1, 3:] = [np.pi, 0.0, 0.0]  # a half turn
    return xi


XI, XI2 = _twists(), RNG.normal(size=(N, 6))
W = XI[:, 3:]
POINTS = RNG.normal(size=(N, 3))
Q2 = pk.r2q(pk.trexp(RNG.normal(size=(N, 3))))

#: The NumPy inputs of :func:`_ops`, by name.
INPUTS = {
    "T": pk.trexp(XI),
    "T2": pk.trexp(XI2),
    "R": pk.trexp(W),
    "R2": pk.trexp(XI2[:, 3:]),
    "q": pk.r2q(pk.trexp(W)),
    "q2": Q2,
    "xi": XI,
    "w": W,
    "p": POINTS,
    "s": np.linspace(0.0, 1.0, N),
}


class Lib:
    """One array library at one dtype; ``jit`` runs the calls under ``jax.jit``."""

    def __init__(self, name: str, xp: Any, dtype: Any, jit: bool = False) -> None:
        self.name, self.xp, self.dtype, self.jit = name, xp, dtype, jit
        self.f32 = "32" in str(dtype)

    def __repr__(self) -> str:
        return self.name

    def asarray(self, a: Any) -> Any:
        a = np.asarray(a, dtype=np.float32 if self.f32 else np.float64)
        return a if self.name == "numpy" else self.xp.asarray(a, dtype=self.dtype)

    def run(self, f: Callable[..., Any], *args: Any) -> Any:
        if not self.jit:
            return f(*args)
        import jax

        return jax.jit(f)(*args)

    def numpy(self, x: Any) -> np.ndarray:
        """``x`` as NumPy, after checking it is this library's array and of its dtype."""
        if self.name == "numpy":
            assert isinstance(x, (np.ndarray, np.generic, bool, float)), type(x)
            return np.asarray(x)
        assert not isinstance(x, (np.ndarray, np.generic, bool, float)), type(x)
        from array_api_compat import array_namespace

        assert array_namespace(x) is array_namespace(self.asarray(0.0)), type(x)
        if self.name.startswith("torch"):
            return x.detach().numpy()
        return np.asarray(x)


def _make(name: str) -> Lib:
    if name == "numpy":
        return Lib(name, np, np.float64)
    pytest.importorskip("array_api_compat", reason="array-api-compat not installed")
    if name == "array-api-strict":
        xp = pytest.importorskip("array_api_strict", reason="array-api-strict not installed")
        return Lib(name, xp, xp.float64)
    if name.startswith("jax"):
        jax = pytest.importorskip("jax", reason="jax not installed")
        jax.config.update("jax_enable_x64", True)
        import jax.numpy as jnp

        return Lib(name, jnp, jnp.float32 if "32" in name else jnp.float64, jit="jit" in name)
    torch = pytest.importorskip("torch", reason="torch not installed")
    return Lib(name, torch, torch.float32 if name.endswith("32") else torch.float64)


@pytest.fixture(params=["numpy", "array-api-strict", "torch-f32", "torch-f64", "jax", "jax-jit"])
def lib(request: pytest.FixtureRequest) -> Lib:
    """The array library under test (see :class:`Lib`)."""
    return _make(request.param)


@pytest.fixture(params=["numpy", "array-api-strict", "torch-f32", "torch-f64", "jax"])
def eager(request: pytest.FixtureRequest) -> Lib:
    """An array library with eager arrays (values known: text, value checks that raise)."""
    return _make(request.param)


def _ops(a: dict[str, Any]) -> dict[str, Any]:
    """Every class operation under test, on the arrays ``a`` (one library): their arrays."""
    T, T2, R, R2 = SE3(a["T"]), SE3(a["T2"]), SO3(a["R"]), SO3(a["R2"])
    q, q2 = UnitQuaternion(a["q"]), UnitQuaternion(a["q2"])
    Q, Q2_ = Quaternion(a["q"]), Quaternion(a["q2"])
    tw = Twist3(a["xi"])
    out = {
        "SE3*": (T * T2).A,
        "SE3@": (T @ T2).A,
        "SE3.inv": T.inv().A,
        "SE3.log": T.log(),
        "SE3.log-twist": T.log(twist=True),
        "SE3.Exp": SE3.Exp(a["xi"]).A,
        "SE3.interp": T.interp(T2, 0.3).A,
        "SE3.interp-s": T.interp(T2, a["s"]).A,
        "SE3.interp-1": T.interp(0.25).A,
        "SE3*p": T * a["p"],
        "SE3.SO3": T.SO3().A,
        "SE3.UQ": T.UnitQuaternion().A,
        "SE3.t": T.t,
        "SE3.R": T.R,
        "SE3(R,t)": SE3(R, a["p"]).A,
        "SE3(R)": SE3(R).A,
        "SE3(q)": SE3(q).A,
        "SE3[1]": T[1].A,
        "SE3[1:]": T[1:].A,
        "SE3.concat": SE3.concatenate([T[0], T[1:]]).A,
        "SE3==": T == T,
        "SE3!=": T != T2,
        "SE3.isclose": T.isclose(T * SE3.Exp(a["xi"] * 0.0)),
        "SO3*": (R * R2).A,
        "SO3.inv": R.inv().A,
        "SO3.log": R.log(twist=True),
        "SO3.Exp": SO3.Exp(a["w"]).A,
        "SO3.interp": R.interp(R2, 0.7).A,
        "SO3*p": R * a["p"],
        "SO3.UQ": R.UnitQuaternion().A,
        "SO3.rpy": R.rpy(),
        "SO3.eul": R2.eul(),
        "SO3(q)": SO3(q).A,
        "UQ*": (q * q2).A,
        "UQ.inv": q.inv().A,
        "UQ.interp": q.interp(q2, 0.4).A,
        "UQ*p": q * a["p"],
        "UQ.angle": q.angle(q2),
        "UQ.canonical": (-q).canonical().A,
        "UQ(R)": UnitQuaternion(a["R"]).A,
        "UQ==": q == -q,
        "Q*": (Q * Q2_).A,
        "Q+": (Q + Q2_).A,
        "Q-": (Q - 2.0 * Q2_).A,
        "Q.conj": Q.conj().A,
        "Twist3.exp": tw.exp().A,
        "Twist3.S": Twist3(tw.v, tw.w).S,
        "Twist3(SE3)": Twist3(T2).S,
        "Twist3.jacl": tw.jacl(),
        "SE3.from_tq": SE3.from_tq(T.t, q.A).A,
        "SE3.to_3x4": T.to_3x4(),
        "SE3.from_3x4": SE3.from_3x4(T2.to_3x4()).A,
        "SE3.x": T.x,
        "UQ.s": q.s,
        "UQ.dot": q.dot(q2),
        "UQ(s,v)": UnitQuaternion(q.s, q.v).A,
        "SE3.Ad": T.Ad(),
        "SE3.norm": T.norm().A,
        "SO3.angle": R.angle(R2),
        "SO3.angvec": R2.angvec()[1],
        "SO3.mean": R2.mean().A,
    }
    return out


def test_operations_match_numpy(lib: Lib) -> None:
    """Each operation gives posekit's NumPy values, in the library's arrays and dtype."""
    expected = _ops(INPUTS)
    got = lib.run(_ops, {k: lib.asarray(v) for k, v in INPUTS.items()})
    tol = 2e-5 if lib.f32 else 1e-12
    assert got.keys() == expected.keys()
    for k, e in expected.items():
        g = lib.numpy(got[k])
        if e.dtype == bool or np.asarray(e).dtype == bool:
            assert np.array_equal(g, e), k
            continue
        assert g.dtype == (np.float32 if lib.f32 else np.float64), (k, g.dtype)
        assert g.shape == np.shape(e), (k, g.shape)
        assert np.allclose(g, e, rtol=0.0, atol=tol), (k, np.abs(g - e).max())


def test_batch_equals_loop_and_iteration(lib: Lib) -> None:
    """A batch operation equals the operation on each pose; iteration gives the poses."""
    T = SE3(lib.asarray(INPUTS["T"]))
    T2 = SE3(lib.asarray(INPUTS["T2"]))
    batch = lib.numpy((T * T2).log(twist=True))
    one = [lib.numpy((a * b).log(twist=True)) for a, b in zip(T, T2, strict=True)]
    assert np.allclose(batch, np.stack(one), atol=2e-5 if lib.f32 else 1e-13)
    assert len(T) == N
    assert [p.shape for p in T] == [()] * N


def test_text_and_pickle(eager: Lib) -> None:
    """``str`` is NumPy's text of the values; ``repr`` shows the library's array; pickling
    keeps the library."""
    lib = eager
    R = SO3(lib.asarray(INPUTS["R"][2]))
    assert str(R) == str(SO3(lib.numpy(R.A)))
    q = UnitQuaternion(lib.asarray(INPUTS["q"]))
    assert str(q) == str(UnitQuaternion(lib.numpy(q.A)))
    assert str(q).startswith("[0]: 1 << 0, 0, 0 >>")
    if lib.name != "numpy":
        assert repr(R).startswith("SO3(")
        assert repr(R.A) in repr(R)
        bad = SO3(lib.asarray(2.0 * np.eye(3)), check=False)
        assert repr(bad).endswith(", check=False)")
    back = pickle.loads(pickle.dumps(R))
    assert type(back.A) is type(R.A)
    assert bool(back == R)


def test_traced_text() -> None:
    """Under ``jax.jit`` ``str`` falls back to the repr (the values are unknown)."""
    _make("jax")
    import jax
    import jax.numpy as jnp

    seen: list[str] = []

    def f(a: Any) -> Any:
        R = SO3(a)
        seen.append(str(R))
        return R.A

    jax.jit(f)(jnp.eye(3))
    assert seen[0].startswith("SO3(")
    assert "Tracer" in seen[0]


@pytest.mark.parametrize(
    ("build", "good", "bad", "match"),
    [
        (SO3, np.eye(3), 2.0 * np.eye(3), r"R: expected a rotation matrix"),
        (SO3, np.eye(3), np.diag([1.0, 1.0, -1.0]), r"R: expected a rotation matrix"),
        (SO3, np.eye(3), np.full((3, 3), np.nan), r"R: expected finite numbers"),
        (
            SE3,
            np.eye(4),
            np.vstack([np.eye(4)[:3], [0.0, 0.0, 0.5, 1.0]]),
            r"bottom row \(0, 0, 0, 1\)",
        ),
        (SE3, np.eye(4), np.diag([2.0, 1.0, 1.0, 1.0]), r"T: expected a rigid transform"),
        (UnitQuaternion, np.eye(4)[0], 2.0 * np.eye(4)[0], r"q: expected a unit quaternion"),
        (UnitQuaternion, np.eye(4)[0], np.zeros(4), r"q: expected a unit quaternion, got a zero"),
        (UnitQuaternion, np.eye(3), 2.0 * np.eye(3), r"R: expected a rotation matrix"),
        (Quaternion, np.zeros(4), np.array([np.inf, 0.0, 0.0, 0.0]), r"q: expected finite"),
        (Twist3, np.zeros(6), np.array([0.0] * 5 + [np.nan]), r"S: expected finite numbers"),
        (Twist3, np.zeros((4, 4)), np.eye(4), r"S: expected an se\(3\) matrix"),
    ],
)
def test_constructors_refuse_eagerly(
    eager: Lib, build: Any, good: np.ndarray, bad: np.ndarray, match: str
) -> None:
    """Eager arrays: a value that is not of the class raises ValueError (with the batch
    index in a batch); ``check=False`` skips the check. (Traced: test_constructors_traced.)"""
    lib = eager
    with pytest.raises(ValueError, match=match):
        build(lib.asarray(bad))
    build(lib.asarray(good))
    index = "" if lib.name == "numpy" and build in (Quaternion, Twist3) else r".*\(1,"
    with pytest.raises(ValueError, match=match + index):
        build(lib.asarray(np.stack([good, bad])))
    if build in (SO3, SE3, UnitQuaternion) and np.isfinite(bad).all():
        assert build(lib.asarray(bad), check=False).shape == ()


@pytest.mark.parametrize(
    ("build", "bad"),
    [
        (SO3, 2.0 * np.eye(3)),
        (SE3, np.vstack([np.eye(4)[:3], [0.0, 0.0, 0.5, 1.0]])),
        (UnitQuaternion, np.array([2.0, 0.0, 0.0, 0.0])),
        (Quaternion, np.array([np.nan, 0.0, 0.0, 0.0])),
        (Twist3, np.array([0.0] * 5 + [np.inf])),
    ],
)
def test_constructors_traced(build: Any, bad: np.ndarray) -> None:
    """Under ``jax.jit``: NaN in the refused poses only, nothing raised; shapes still raise."""
    lib = _make("jax-jit")
    good = np.asarray(build().A)
    out = np.asarray(lib.run(lambda a: build(a).A, lib.asarray(np.stack([good, bad]))))
    assert np.array_equal(out[0], good)
    assert np.isnan(out[1]).all()
    with pytest.raises(ValueError, match="expected shape"):
        lib.run(lambda a: build(a).A, lib.asarray(np.zeros((2, 5))))


def test_shape_errors(lib: Lib) -> None:
    """Wrong shapes are a ValueError on every library, traced or not."""
    for build, name in ((SO3, "R"), (SE3, "T"), (UnitQuaternion, "q"), (Twist3, "S")):
        with pytest.raises(ValueError, match=f"{name}: expected shape"):
            lib.run(lambda a, build=build: build(a).A, lib.asarray(np.zeros((2, 5))))


def test_mixing_libraries_is_a_type_error() -> None:
    """A NumPy pose with a torch pose, or torch points: TypeError naming both."""
    torch = _make("torch-f64").xp
    A, B = SE3(pk.trexp(XI[2])), SE3(torch.asarray(pk.trexp(XI[3])))
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        A * B
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        B * A
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        B.isclose(A)
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        SE3.concatenate([A, B])
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        A * torch.zeros(3, dtype=torch.float64)


def test_torch_objects_own_their_tensor_and_keep_the_graph() -> None:
    """A torch tensor is cloned at construction (later writes to it do not show) but not
    detached: a gradient flows back to the caller's tensor."""
    torch = _make("torch-f64").xp
    t = torch.asarray(pk.rotx(0.3)).requires_grad_(True)
    R = SO3(t)
    assert R.A.requires_grad
    assert R.A.data_ptr() != t.data_ptr()
    (R * torch.ones(3, dtype=torch.float64)).sum().backward()
    assert t.grad is not None
    assert torch.allclose(t.grad, torch.ones(3, 3, dtype=torch.float64))
    plain = torch.asarray(pk.rotx(0.3))
    R2 = SO3(plain)
    with torch.no_grad():
        plain[0, 0] = 5.0
    assert float(R2.A[0, 0]) == 1.0
    assert not SE3(torch.asarray(pk.transl(1.0, 2.0, 3.0))).A.requires_grad


def test_numpy_objects_stay_read_only() -> None:
    """The NumPy path is unchanged: read-only arrays, bools for one pose."""
    T = SE3.Exp(XI[2])
    assert not T.A.flags.writeable
    assert not (T * T).A.flags.writeable
    assert (T == T) is True
    assert T.isclose(T) is True


# -- JAX: pytrees through jit, vmap and grad ----------------------------------------------


def test_import_does_not_import_jax() -> None:
    """``import posekit`` imports neither jax nor torch."""
    code = "import sys, posekit; print('jax' in sys.modules, 'torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "False False", out.stderr


_ORDER_CODE = """
import sys
if sys.argv[1] == "jax-first":
    import jax
import posekit as pk
before = pk.SO3.Rx(0.3)  # NumPy-backed, and made before jax in the other order
if sys.argv[1] != "jax-first":
    import jax
leaves, _ = jax.tree_util.tree_flatten(pk.SE3())
assert len(leaves) == 1 and leaves[0].shape == (4, 4), leaves
assert len(jax.tree_util.tree_leaves(before)) == 1
print(type(jax.jit(lambda T: T.inv())(pk.SE3.Tx(1.0))).__name__)
print(type(jax.jit(lambda R: R * R)(before)).__name__)
"""


@pytest.mark.parametrize("order", ["jax-first", "posekit-first"])
def test_pytrees_registered_in_either_import_order(order: str) -> None:
    """Whether jax is imported before or after posekit, NumPy-built objects (made before
    or after ``import jax``) are pytrees and cross ``jax.jit``, no JAX array wrapped yet."""
    pytest.importorskip("jax", reason="jax not installed")
    cmd = [sys.executable, "-c", _ORDER_CODE, order]
    out = subprocess.run(cmd, capture_output=True, text=True)
    assert out.stdout.split() == ["SE3", "SO3"], out.stderr


def test_import_hook_leaves_other_imports_alone() -> None:
    """Until jax is imported the hook sits in ``sys.meta_path`` and answers nothing else;
    it leaves once jax is imported, and a missing jax is still a ``ModuleNotFoundError``."""
    from posekit import _pose

    assert _pose._HOOK.find_spec("numpy") is None
    code = (
        "import sys, posekit._pose as p\n"
        "print(p._HOOK in sys.meta_path)\n"
        "sys.path = [x for x in sys.path if 'packages' not in x]  # no jax to find\n"
        "try:\n    import jax\nexcept ModuleNotFoundError:\n    print('missing')\n"
        "print(p._HOOK in sys.meta_path, p._PYTREES['done'])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.split() == ["True", "missing", "False", "False"], out.stderr


@pytest.mark.parametrize("cls", [SO3, SE3, Quaternion, UnitQuaternion, Twist3])
def test_every_class_is_a_pytree(cls: Any) -> None:
    """One leaf, the array; ``tree_map`` rebuilds an object of the class."""
    _make("jax")
    import jax
    import jax.numpy as jnp

    obj = cls(jnp.asarray(cls().A))
    leaves, tree = jax.tree_util.tree_flatten(obj)
    assert len(leaves) == 1
    assert leaves[0] is obj.A
    back = jax.tree_util.tree_unflatten(tree, [leaves[0] * 1.0])
    assert type(back) is cls
    assert bool(back == obj)


def test_jit_vmap_grad() -> None:
    """SE3 objects cross ``jit``; ``vmap`` maps methods over the batch; ``grad`` of a loss
    of ``SE3.Exp(xi) * p`` equals central differences and the closed form at 0."""
    _make("jax")
    import jax
    import jax.numpy as jnp

    T, T2 = SE3(jnp.asarray(INPUTS["T"])), SE3(jnp.asarray(INPUTS["T2"]))
    out = jax.jit(lambda a, b: (a * b.inv()).log(twist=True))(T, T2)
    assert np.allclose(out, (SE3(INPUTS["T"]) * SE3(INPUTS["T2"]).inv()).log(twist=True))
    mapped = jax.vmap(lambda a, b: (a * b).A)(T, T2)
    assert np.allclose(mapped, (SE3(INPUTS["T"]) * SE3(INPUTS["T2"])).A, atol=1e-14)
    p = jnp.asarray(POINTS[0])

    def loss(xi: Any) -> Any:
        return jnp.sum(jnp.sin(SE3.Exp(xi) * p))

    for x in (XI[0], XI[2], XI[1]):
        g = np.asarray(jax.jit(jax.grad(loss))(jnp.asarray(x)))
        fd = _central(lambda v: float(loss(jnp.asarray(v))), x)
        assert np.isfinite(g).all(), x
        assert np.allclose(g, fd, atol=1e-7), (x, g, fd)
    # at xi = 0: d(R p + t)/d(v, w) = [I, -[p]x]
    J = jax.jacfwd(lambda xi: SE3.Exp(xi) * p)(jnp.zeros(6))
    assert np.allclose(J, np.hstack([np.eye(3), -pk.skew(POINTS[0])]), atol=1e-15)
    # grad with respect to an object: a pytree of the same class
    g = jax.grad(lambda T: jnp.sum(T * p))(SE3(jnp.asarray(INPUTS["T"][2])))
    assert type(g) is SE3
    assert np.allclose(g.A[:3, 3], 1.0)


def _central(f: Callable[[np.ndarray], float], x: np.ndarray, h: float = 1e-6) -> np.ndarray:
    out = np.empty(len(x))
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = h
        out[k] = (f(x + e) - f(x - e)) / (2 * h)
    return out


# -- torch autograd through the classes -----------------------------------------------------


def _torch_cases(torch: Any) -> dict[str, Callable[..., Any]]:
    t = torch.asarray
    xi2, w2, p = t(XI2[2]), t(XI2[3, 3:]), t(POINTS[:2])
    return {
        "Exp*points": lambda xi: SE3.Exp(xi) * p,
        "Exp*Exp.log": lambda xi: (SE3.Exp(xi) * SE3.Exp(xi2)).log(twist=True),
        "Exp.inv": lambda xi: SE3.Exp(xi).inv().A,
        "Exp.log": lambda xi: SE3.Exp(xi).log(twist=True),
        "interp": lambda xi: SE3.Exp(xi).interp(SE3.Exp(xi2), 0.3).A,
        "SO3.interp": lambda xi: SO3.Exp(xi[3:]).interp(SO3.Exp(w2), 0.6).A,
        "SO3.log": lambda xi: (SO3.Exp(xi[3:]) * SO3.Exp(w2)).log(twist=True),
        "UQ*UQ": lambda xi: (SO3.Exp(xi[3:]).UnitQuaternion() * SO3.Exp(w2).UnitQuaternion()).A,
        "UQ.interp": lambda xi: (
            SO3.Exp(xi[3:]).UnitQuaternion().interp(SO3.Exp(w2).UnitQuaternion(), 0.25).A
        ),
        "UQ*points": lambda xi: SO3.Exp(xi[3:]).UnitQuaternion() * p,
        "SE3(T)*points": lambda xi: SE3(SE3.Exp(xi).A) * p,
        "Twist3.exp": lambda xi: Twist3(xi).exp().A,
    }


@pytest.mark.parametrize("point", ["generic", "identity"])
@pytest.mark.parametrize(
    "case",
    [
        "Exp*points",
        "Exp*Exp.log",
        "Exp.inv",
        "Exp.log",
        "interp",
        "SO3.interp",
        "SO3.log",
        "UQ*UQ",
        "UQ.interp",
        "UQ*points",
        "SE3(T)*points",
        "Twist3.exp",
    ],
)
def test_torch_gradients_match_central_differences(case: str, point: str) -> None:
    """``requires_grad`` tensors flow through ``*``, ``inv``, ``log``, ``Exp``, ``interp``
    and ``* points``: torch's gradcheck (central differences, float64) passes."""
    torch = _make("torch-f64").xp
    f = _torch_cases(torch)[case]
    x0 = XI[2] if point == "generic" else np.zeros(6)
    if point == "identity" and case == "Exp.log":
        x0 = np.array([0.1, -0.2, 0.3, 0.0, 0.0, 0.0])  # log at the identity rotation
    x = torch.asarray(x0).requires_grad_(True)
    out = f(x)
    assert out.requires_grad
    assert out.dtype == torch.float64
    assert torch.autograd.gradcheck(f, (x,), eps=1e-6, atol=1e-6, rtol=1e-4)


def test_torch_float32_gradients_are_finite() -> None:
    """float32 tensors: finite gradients at the identity and at a generic point."""
    torch = _make("torch-f32").xp
    p = torch.ones(3)
    for x0 in (np.zeros(6), XI[2]):
        x = torch.asarray(x0, dtype=torch.float32).requires_grad_(True)
        y = (SE3.Exp(x) * SE3.Exp(x)).log(twist=True).sum() + (SE3.Exp(x) * p).sum()
        y.backward()
        assert x.grad is not None
        assert x.grad.dtype == torch.float32
        assert bool(torch.isfinite(x.grad).all())


# -- constructors from angles follow their argument's library ------------------------------


def _built(a: Any, v: Any, o: Any, t: Any) -> dict[str, Any]:
    """Every angle- or vector-taking constructor, from arrays of one library."""
    return {
        "SO3.Rx": SO3.Rx(a).A,
        "SO3.Ry-deg": SO3.Ry(a, unit="deg").A,
        "SO3.Rz": SO3.Rz(a).A,
        "SO3.RPY": SO3.RPY(a, 0.2, a).A,
        "SO3.RPY-zyx": SO3.RPY(t, order="zyx").A,
        "SO3.Eul": SO3.Eul(a, a, 0.1).A,
        "SO3.Euler": SO3.Euler("zxz", t).A,
        "SO3.AngVec": SO3.AngVec(a, v).A,
        "SO3.OA": SO3.OA(o, v).A,
        "SE3.Rx": SE3.Rx(a).A,
        "SE3.RPY": SE3.RPY(t).A,
        "SE3.OA": SE3.OA(o, v).A,
        "SE3.Tx": SE3.Tx(a).A,
        "SE3.Ty": SE3.Ty(a).A,
        "SE3.Tz": SE3.Tz(a).A,
        "SE3.Trans(x,y,z)": SE3.Trans(a, 1.0, a).A,
        "SE3.Trans(t)": SE3.Trans(t).A,
        "UQ.Rx": UnitQuaternion.Rx(a).A,
        "UQ.RPY": UnitQuaternion.RPY(t).A,
        "UQ.AngVec": UnitQuaternion.AngVec(a, v).A,
        "UQ.OA": UnitQuaternion.OA(o, v).A,
    }


def test_angle_constructors_follow_the_argument(lib: Lib) -> None:
    """``SO3.Rx(angle)``, ``SE3.Trans(t)``, ``UnitQuaternion.OA(o, a)`` ... hold the
    argument's kind of array and dtype (under ``jax.jit`` too), with NumPy's values."""
    args = (np.array(0.3), np.array([0.3, -1.0, 2.0]), np.array([0.0, 1.0, 0.5]), POINTS[1])
    expected = _built(*args)
    got = lib.run(_built, *(lib.asarray(x) for x in args))
    tol = 2e-6 if lib.f32 else 1e-14
    for k, e in expected.items():
        g = lib.numpy(got[k])
        assert g.dtype == (np.float32 if lib.f32 else np.float64), (k, g.dtype)
        assert np.allclose(g, e, atol=tol, rtol=0.0), k


def test_angle_constructors_carry_gradients() -> None:
    """``SO3.Rx(torch.tensor(0.3, requires_grad=True))`` keeps the graph: the gradient of
    a rotated point is the closed form; ``SE3.Trans(t)`` passes ``t``'s gradient on."""
    torch = _make("torch-f64").xp
    a = torch.tensor(0.3, dtype=torch.float64, requires_grad=True)
    p = torch.tensor([0.0, 1.0, 2.0], dtype=torch.float64)
    (SO3.Rx(a) * p)[2].backward()  # z' = sin(a) y + cos(a) z
    assert a.grad is not None
    assert np.isclose(float(a.grad), np.cos(0.3) - 2.0 * np.sin(0.3), rtol=1e-15)
    t = torch.tensor([1.0, 2.0, 3.0], dtype=torch.float64, requires_grad=True)
    (SE3.Trans(t) * p).sum().backward()
    assert t.grad is not None
    assert torch.equal(t.grad, torch.ones(3, dtype=torch.float64))
    with pytest.raises(ValueError, match=r"t: expected shape \(\.\.\., 3\), got shape \(4, 4\)"):
        SE3.Trans(torch.eye(4, dtype=torch.float64))


@pytest.mark.parametrize("cls", [SO3, SE3, Quaternion, UnitQuaternion, Twist3])
def test_identity_like(lib: Lib, cls: Any) -> None:
    """``identity(shape, like=x)`` is the NumPy identity in ``x``'s library and dtype (an
    array or a pose object; under ``jax.jit`` too)."""
    ref = lib.asarray(np.zeros(2))
    got = lib.run(lambda x: cls.identity((2, 1), like=x).A, ref)
    assert np.array_equal(lib.numpy(got), cls.identity((2, 1)).A)
    assert np.array_equal(lib.numpy(cls.identity(like=SO3(lib.asarray(np.eye(3)))).A), cls().A)


@pytest.mark.parametrize("cls", [SO3, SE3, UnitQuaternion])
def test_rand_like(eager: Lib, cls: Any) -> None:
    """``Rand(shape, rng=..., like=x)``: the same draws as on NumPy, in ``x``'s library."""
    got = cls.Rand(3, rng=5, like=eager.asarray(np.zeros(1))).A
    tol = 1e-7 if eager.f32 else 0.0
    assert np.allclose(eager.numpy(got), cls.Rand(3, rng=5).A, atol=tol, rtol=0.0)


@pytest.mark.parametrize("bad", [np.zeros(2, dtype=int), 3.0, "x", [0.0]])
def test_like_refuses_what_is_not_a_float_array(bad: Any) -> None:
    with pytest.raises(TypeError, match="like: expected an array of real floating dtype, got"):
        SO3.identity(like=bad)
    with pytest.raises(TypeError, match="like: expected an array of real floating dtype"):
        SE3.Rand(like=bad)


def test_from_xyzw_and_twist_exp_keep_the_library() -> None:
    """UnitQuaternion.from_xyzw and Twist3.exp(theta) on torch: torch out, gradients
    through theta, the NumPy result's values; a NumPy twist with torch angles is the
    mixing TypeError."""
    torch = pytest.importorskip("torch", reason="torch is not installed")
    pytest.importorskip("array_api_compat", reason="array-api-compat is not installed")
    q = np.array([0.1, 0.2, 0.3, 0.9])
    q /= np.linalg.norm(q)
    u = UnitQuaternion.from_xyzw(torch.from_numpy(q))
    assert type(u.A) is torch.Tensor
    np.testing.assert_allclose(u.A.numpy(), UnitQuaternion.from_xyzw(q).A, rtol=0, atol=1e-15)
    s = np.array([1.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    theta = torch.tensor([0.1, 0.5], dtype=torch.float64, requires_grad=True)
    T = Twist3(torch.from_numpy(s)).exp(theta)
    assert type(T.A) is torch.Tensor
    want = Twist3(s).exp(np.array([0.1, 0.5])).A
    np.testing.assert_allclose(T.A.detach().numpy(), want, rtol=0, atol=1e-15)
    (g,) = torch.autograd.grad(T.A[..., 0, 3].sum(), theta)
    np.testing.assert_allclose(g.numpy(), np.cos([0.1, 0.5]), rtol=0, atol=1e-14)  # d sin/dθ
    with pytest.raises(TypeError, match="mix of numpy and torch"):
        Twist3(s).exp(theta)
