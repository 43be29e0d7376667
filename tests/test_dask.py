"""Dask arrays: core functions stay lazy, run blockwise over the batch, equal NumPy bit for bit.

See :mod:`posekit.core._dask` for the rules tested here.
"""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import posekit as pk

da = pytest.importorskip("dask.array")
dask = pytest.importorskip("dask")
from dask.callbacks import Callback  # noqa: E402

N = 200
CHUNK = 64


def _inputs() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(20261215)
    v3 = rng.normal(size=(N, 3))
    return {
        "R": pk.rand_r(rng, (N,)),
        "R2": pk.rand_r(rng, (N,)),
        "T": pk.rand_tr(rng, (N,)),
        "T2": pk.rand_tr(rng, (N,)),
        "q": pk.rand_q(rng, (N,)),
        "q2": pk.rand_q(rng, (N,)),
        "v3": v3,
        "w3": rng.normal(size=(N, 3)),
        "u3": v3 / np.linalg.norm(v3, axis=-1, keepdims=True),
        "v6": rng.normal(size=(N, 6)),
        "ang": rng.uniform(-4.0, 4.0, size=N),
        "ang2": rng.uniform(-4.0, 4.0, size=N),
        "ang3": rng.uniform(-3.0, 3.0, size=(N, 3)),
        "s": rng.uniform(0.0, 1.0, size=N),
    }


X = _inputs()
X["S"] = pk.skew(X["v3"])
X["Sa"] = pk.skewa(X["v6"])
X["q3"] = 3.0 * X["q"]
X["Rn"] = 1.01 * X["R"]
X["x0"], X["x1"], X["x2"] = X["ang3"][:, 0], X["ang3"][:, 1], X["ang3"][:, 2]

# (id, function, names of its array arguments, keyword arguments): every core function
# that takes poses, in each of its calling forms
CASES: list[tuple[str, Callable[..., Any], tuple[str, ...], dict[str, Any]]] = [
    ("rotx", pk.rotx, ("ang",), {}),
    ("roty-deg", lambda a: pk.roty(a, "deg"), ("ang",), {}),
    ("rotz", pk.rotz, ("ang",), {}),
    ("trotx", pk.trotx, ("ang",), {}),
    ("troty", pk.troty, ("ang",), {}),
    ("trotz", pk.trotz, ("ang",), {}),
    ("skew", pk.skew, ("v3",), {}),
    ("vex", pk.vex, ("S",), {}),
    ("skewa", pk.skewa, ("v6",), {}),
    ("vexa", pk.vexa, ("Sa",), {}),
    ("isrot", pk.isrot, ("Rn",), {}),
    ("ishom", pk.ishom, ("T",), {}),
    ("trnorm", pk.trnorm, ("Rn",), {}),
    ("trnorm-4x4", pk.trnorm, ("T",), {}),
    ("angvec2r", pk.angvec2r, ("ang", "v3"), {}),
    ("angvec2tr", pk.angvec2tr, ("ang", "v3"), {}),
    ("tr2angvec", pk.tr2angvec, ("R",), {}),
    ("tr2angvec-deg", pk.tr2angvec, ("T",), {"unit": "deg"}),
    ("angdist", pk.angdist, ("R", "R2"), {}),
    ("angdiff", pk.angdiff, ("ang", "ang2"), {}),
    ("eul2r", pk.eul2r, ("ang3",), {}),
    ("eul2r-3", pk.eul2r, ("x0", "x1", "x2"), {}),
    ("eul2tr", pk.eul2tr, ("ang3",), {"unit": "deg"}),
    ("tr2eul", pk.tr2eul, ("R",), {}),
    ("tr2eul-flip", pk.tr2eul, ("T",), {"flip": True}),
    ("euler2r", lambda a: pk.euler2r("XYX", a), ("ang3",), {}),
    ("euler2tr-3", lambda a, b, c: pk.euler2tr("ZXY", a, b, c), ("x0", "x1", "x2"), {}),
    ("tr2euler", lambda r: pk.tr2euler(r, "YZY"), ("R",), {}),
    ("rpy2r", pk.rpy2r, ("ang3",), {}),
    ("rpy2tr", pk.rpy2tr, ("ang3",), {"order": "zyx"}),
    ("rpy2r-3", pk.rpy2r, ("x0", "x1", "x2"), {}),
    ("tr2rpy", pk.tr2rpy, ("R",), {}),
    ("tr2rpy-zyx", pk.tr2rpy, ("T",), {"order": "zyx"}),
    ("qslerp", pk.qslerp, ("q", "q2", "s"), {}),
    ("qslerp-long", pk.qslerp, ("q", "q2", "s"), {"shortest": False}),
    ("trinterp", pk.trinterp, ("T", "T2", "s"), {}),
    ("trinterp-2", pk.trinterp, ("T", "s"), {}),
    ("trexp-3", pk.trexp, ("v3",), {}),
    ("trexp-6", pk.trexp, ("v6",), {}),
    ("trexp-so3", pk.trexp, ("S",), {}),
    ("trexp-se3", pk.trexp, ("Sa",), {}),
    ("trlog", pk.trlog, ("T",), {}),
    ("trlog-R", pk.trlog, ("R",), {}),
    ("trlog-twist", pk.trlog, ("T",), {"twist": True}),
    ("tr2adjoint", pk.tr2adjoint, ("T",), {}),
    ("trjacl", pk.trjacl, ("v3",), {}),
    ("trjacr-inv", pk.trjacr, ("v6",), {"inv": True}),
    ("screw2tw", pk.screw2tw, ("v3", "w3", "ang"), {}),
    ("tw2screw", pk.tw2screw, ("v6",), {}),
    ("q2r", pk.q2r, ("q3",), {}),
    ("q2tr", pk.q2tr, ("q",), {}),
    ("r2q", pk.r2q, ("R",), {}),
    ("r2q-nocheck", pk.r2q, ("Rn",), {"check": False}),
    ("qqmul", pk.qqmul, ("q", "q2"), {}),
    ("qconj", pk.qconj, ("q3",), {}),
    ("qnorm", pk.qnorm, ("q3",), {}),
    ("qunit", pk.qunit, ("q3",), {}),
    ("qinv", pk.qinv, ("q3",), {}),
    ("qvmul", pk.qvmul, ("q", "v3"), {}),
    ("q2xyzw", pk.q2xyzw, ("q",), {}),
    ("xyzw2q", pk.xyzw2q, ("q",), {}),
    ("transl", pk.transl, ("v3",), {}),
    ("transl-T", pk.transl, ("T",), {}),
    ("transl-3", pk.transl, ("x0", "x1", "x2"), {}),
    ("r2t", pk.r2t, ("R",), {}),
    ("t2r", pk.t2r, ("T",), {}),
    ("rt2tr", pk.rt2tr, ("R", "v3"), {}),
    ("tr2rt", pk.tr2rt, ("T",), {}),
    ("trinv", pk.trinv, ("T",), {}),
    ("homtrans", pk.homtrans, ("T", "v3"), {}),
    ("oa2r", pk.oa2r, ("v3", "w3"), {}),
    ("oa2tr", pk.oa2tr, ("v3", "w3"), {}),
]


def lazy(a: np.ndarray, batch_chunk: int = CHUNK) -> Any:
    """``a`` as a dask array chunked along the batch and across its pose dimensions too,
    so that every call has to rechunk those."""
    chunks = (batch_chunk, *(max(1, n // 2) for n in a.shape[1:]))
    return da.from_array(a, chunks=chunks)


def same(got: Any, want: Any) -> None:
    """Bit-identical results (tuples entry by entry), dtype and shape included."""
    if isinstance(want, tuple):
        assert isinstance(got, tuple)
        assert len(got) == len(want)
        for g, w in zip(got, want, strict=True):
            same(g, w)
        return
    want = np.asarray(want)
    got = np.asarray(got)
    assert got.dtype == want.dtype
    assert got.shape == want.shape
    assert np.array_equal(got, want, equal_nan=True)


class Counter(Callback):  # type: ignore[misc]
    """Counts the tasks dask runs."""

    def __init__(self) -> None:
        super().__init__()
        self.tasks = 0

    def _pretask(self, key: Any, dsk: Any, state: Any) -> None:
        self.tasks += 1


def is_lazy(x: Any) -> bool:
    if isinstance(x, tuple):
        return all(is_lazy(e) for e in x)
    return isinstance(x, da.Array)


@pytest.mark.parametrize(("fn", "names", "kw"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_equals_numpy_and_stays_lazy(fn: Any, names: tuple[str, ...], kw: dict[str, Any]) -> None:
    args = [X[n] for n in names]
    want = fn(*args, **kw)
    with Counter() as c:
        got = fn(*(lazy(a) for a in args), **kw)
    assert c.tasks == 0, "a task ran before compute()"
    assert is_lazy(got)
    outs = got if isinstance(got, tuple) else (got,)
    wants = want if isinstance(want, tuple) else (want,)
    for g, w in zip(outs, wants, strict=True):
        # shape, dtype and chunks declared without computing: batch chunks kept,
        # pose dimensions in one chunk
        assert g.shape == np.shape(w)
        assert g.dtype == np.asarray(w).dtype
        assert g.chunks[0] == (CHUNK, CHUNK, CHUNK, N - 3 * CHUNK)
        assert all(len(c) == 1 for c in g.chunks[1:])
    with Counter() as c:
        computed = dask.compute(*outs, scheduler="sync")
    assert c.tasks > 0
    same(tuple(computed) if isinstance(got, tuple) else computed[0], want)


def test_float32_stays_float32() -> None:
    q = X["q"].astype(np.float32)
    got = pk.q2r(lazy(q))
    assert got.dtype == np.float32
    same(got.compute(), pk.q2r(q))
    same(pk.r2q(lazy(pk.q2r(q))).compute(), pk.r2q(pk.q2r(q)))


def test_broadcasting_with_numpy_and_single_poses() -> None:
    q, q2 = X["q"], X["q2"]
    same(pk.qqmul(lazy(q), q2).compute(), pk.qqmul(q, q2))  # a NumPy batch, split to match
    same(pk.qqmul(q2[0], lazy(q)).compute(), pk.qqmul(q2[0], q))  # one NumPy pose
    same(pk.qqmul(lazy(q), da.from_array(q2[0])).compute(), pk.qqmul(q, q2[0]))  # dask pose
    same(pk.qqmul(lazy(q), lazy(q2, 50)).compute(), pk.qqmul(q, q2))  # other chunks
    same(pk.homtrans(lazy(X["T"]), [1.0, 2.0, 3.0]).compute(), pk.homtrans(X["T"], [1, 2, 3]))
    same(pk.qslerp(lazy(q), lazy(q2), 0.25).compute(), pk.qslerp(q, q2, 0.25))
    # a batch of several dimensions, chunked along each
    R = X["R"].reshape(8, 25, 3, 3)
    got = pk.trlog(pk.r2t(da.from_array(R, chunks=(3, 10, 3, 3))))
    assert got.chunks[:2] == ((3, 3, 2), (10, 10, 5))
    same(got.compute(), pk.trlog(pk.r2t(R)))
    # a single pose as a dask array
    same(pk.q2r(da.from_array(X["q"][0])).compute(), pk.q2r(X["q"][0]))


def test_value_checks_raise_at_compute_time_naming_the_argument() -> None:
    bad = X["R"].copy()
    bad[70] *= 2.0  # in the second chunk, index 6 there: the message names 70
    out = pk.r2q(lazy(bad))  # nothing raised yet
    with pytest.raises(
        ValueError, match=r"^R: expected a rotation matrix.*\(at batch index \(70,\)\)$"
    ):
        out.compute(scheduler="sync")
    q = X["q"].copy()
    q[3] = np.nan
    with pytest.raises(ValueError, match=r"^q2: expected finite numbers"):
        pk.qqmul(lazy(X["q2"]), lazy(q)).compute(scheduler="sync")
    z = X["q"].copy()
    z[5] = 0.0
    with pytest.raises(ValueError, match=r"^q: .*zero"):
        pk.q2r(lazy(z)).compute(scheduler="sync")


def test_static_checks_raise_at_once() -> None:
    with pytest.raises(ValueError, match=r"R: expected shape \(\.\.\., 3, 3\)"):
        pk.r2q(da.zeros((10, 3, 4), chunks=5))
    with pytest.raises(TypeError, match="q: expected real numbers, got booleans"):
        pk.q2r(da.zeros((10, 4), dtype=bool, chunks=5))
    with pytest.raises(ValueError, match="unit: expected 'rad' or 'deg'"):
        pk.rotx(lazy(X["ang"]), "grad")
    with pytest.raises(ValueError, match="seq"):
        pk.tr2euler(lazy(X["R"]), "ABC")
    with pytest.raises(TypeError, match="v: pass dask arrays positionally to angvec2r"):
        pk.angvec2r(lazy(X["ang"]), v=lazy(X["v3"]))
    # keyword arguments the function passes on positionally are fine
    got = pk.qslerp(X["q"], X["q2"], s=lazy(X["s"]))
    same(got.compute(), pk.qslerp(X["q"], X["q2"], X["s"]))


def test_refusals() -> None:
    with pytest.raises(TypeError, match=r"R: this function does not take a dask array"):
        pk.SO3(lazy(X["R"]))
    xps = pytest.importorskip("array_api_strict")
    with pytest.raises(TypeError, match="a mix of dask and array_api_strict"):
        pk.qqmul(lazy(X["q"]), xps.asarray(X["q"]))
    assert pk.isrot(da.zeros((4, 3), chunks=2)) is False  # as on NumPy: a plain False


def test_local_cluster_matches_numpy(local_client: Any) -> None:
    client = local_client
    R, q = X["R"], X["q"]
    futures = client.compute(
        [pk.r2q(lazy(R)), pk.q2r(lazy(q)), pk.tr2rpy(lazy(R)), pk.trexp(lazy(X["v6"]))]
    )
    got = client.gather(futures)
    with pytest.raises(ValueError, match=r"^R: expected a rotation matrix"):
        client.compute(pk.r2q(lazy(2.0 * R))).result()
    same(got[0], pk.r2q(R))
    same(got[1], pk.q2r(q))
    same(got[2], pk.tr2rpy(R))
    same(got[3], pk.trexp(X["v6"]))


def test_import_posekit_does_not_import_dask() -> None:
    code = (
        "import sys, numpy, posekit as pk; pk.r2q(numpy.eye(3)); pk.qqmul([1, 0, 0, 0], "
        "[0, 1, 0, 0]); print(','.join(m for m in sys.modules if m.split('.')[0] in "
        "('dask', 'distributed') or m == 'posekit.core._dask'))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
    code = "import sys, posekit; print('posekit.core._dask' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
