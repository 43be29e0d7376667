"""qmean and trmean of dask batches: lazy, two stages, NumPy's result to rounding.

See :func:`posekit.core._dask.mean`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import posekit as pk

da = pytest.importorskip("dask.array")
dask = pytest.importorskip("dask")
from dask.callbacks import Callback  # noqa: E402

SHAPE = (6, 40)
CHUNKS = (4, 7)


class Tasks(Callback):  # type: ignore[misc]
    """Counts the tasks dask runs and the largest result one of them gives."""

    def __init__(self) -> None:
        super().__init__()
        self.tasks, self.largest = 0, 0

    def _posttask(self, key: Any, result: Any, dsk: Any, state: Any, worker: Any) -> None:
        self.tasks += 1
        self.largest = max(self.largest, int(getattr(result, "nbytes", 0)))


def _clustered(rng: np.random.Generator, shape: tuple[int, ...], spread: float) -> np.ndarray:
    """Rotations about a common one: a well-conditioned mean (a wide eigenvalue gap)."""
    return pk.trexp(spread * rng.normal(size=(*shape, 3))) @ pk.rpy2r(0.3, -1.2, 2.5)


def _data(seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    R = _clustered(rng, SHAPE, 0.4)
    T = pk.rt2tr(R, rng.normal(size=(*SHAPE, 3)))
    q = pk.r2q(R) * rng.choice([-2.0, 0.5], size=(*SHAPE, 1))  # signs and norms mixed
    return {"R": R, "T": T, "q": q, "w": rng.uniform(0.0, 3.0, size=SHAPE)}


def _chunked(a: np.ndarray) -> Any:
    return da.from_array(a, chunks=(*CHUNKS, *a.shape[2:]))


def close(got: Any, want: np.ndarray, rtol: float) -> None:
    got = np.asarray(got)
    assert got.dtype == want.dtype
    assert got.shape == want.shape
    scale = max(1.0, float(np.abs(want).max()))
    assert float(np.abs(got - want).max()) <= rtol * scale


@pytest.mark.parametrize("axis", [None, 0, 1, -1])
@pytest.mark.parametrize("weighted", ["none", "dask", "numpy", "row"])
@pytest.mark.parametrize(("f", "name"), [(pk.qmean, "q"), (pk.trmean, "R"), (pk.trmean, "T")])
def test_equals_numpy_to_rounding_and_stays_lazy(
    f: Any, name: str, weighted: str, axis: Any
) -> None:
    d = _data()
    w = {"none": None, "dask": d["w"], "numpy": d["w"], "row": d["w"][0]}[weighted]
    lazy_w = _chunked(w) if weighted == "dask" else w
    want = f(d[name], w, axis)
    with Tasks() as c:
        got = f(_chunked(d[name]), lazy_w, axis)
    assert c.tasks == 0, "a task ran before compute()"
    assert isinstance(got, da.Array)
    assert got.shape == want.shape
    assert got.dtype == want.dtype
    with Tasks() as c:
        value = got.compute(scheduler="sync")
    # no task gives a result of a quarter of the batch (24 blocks): the sums are per block
    assert 0 < c.largest <= d[name].nbytes / 4
    close(value, want, 4e-16 * 8)


def test_numpy_poses_with_dask_weights() -> None:
    d = _data(6)
    got = pk.trmean(d["T"], _chunked(d["w"]), 1)
    assert isinstance(got, da.Array)
    assert got.chunks[0] == da.zeros(SHAPE, chunks=CHUNKS).chunks[0]  # the weights' chunks
    close(got.compute(), pk.trmean(d["T"], d["w"], 1), 4e-16 * 8)
    close(pk.qmean(d["q"], _chunked(d["w"])).compute(), pk.qmean(d["q"], d["w"]), 4e-16 * 8)


def test_float32_stays_float32() -> None:
    d = _data(2)
    for f, name in ((pk.qmean, "q"), (pk.trmean, "T")):
        a = d[name].astype(np.float32)
        got = f(_chunked(a), _chunked(d["w"]))
        assert got.dtype == np.float32
        close(got.compute(), f(a, d["w"]), 4e-7 * 8)


def test_extreme_weights_and_translations() -> None:
    # weights near the float range and subnormal, in different blocks; translations
    # near 1e308 in some blocks only: scaled by powers of two per block, then combined
    d = _data(3)
    w = d["w"].copy()
    w[:, :20] *= 1e300
    w[:, 20:] *= 5e-320
    T = d["T"].copy()
    T[:2, :8, :3, 3] *= 1e306
    for axis in (None, 0, 1):
        want = pk.trmean(T, w, axis)
        assert np.isfinite(want).all()
        close(pk.trmean(_chunked(T), _chunked(w), axis).compute(), want, 4e-16 * 8)
    want = pk.qmean(d["q"], 1e-310 * d["w"])
    close(pk.qmean(_chunked(d["q"]), _chunked(1e-310 * d["w"])).compute(), want, 4e-16 * 8)


def test_static_checks_raise_at_once() -> None:
    d = _data()
    q = _chunked(d["q"])
    with pytest.raises(ValueError, match=r"q: expected at least one quaternion to average"):
        pk.qmean(da.zeros((0, 4), chunks=2))
    with pytest.raises(ValueError, match=r"T: expected at least one pose to average"):
        pk.trmean(_chunked(d["T"])[:, :0], None, 1)
    with pytest.raises(ValueError, match=r"q: expected shape \(\.\.\., 4\)"):
        pk.qmean(da.zeros((10, 3), chunks=5))
    with pytest.raises(TypeError, match="q: expected real numbers, got booleans"):
        pk.qmean(da.zeros((10, 4), dtype=bool, chunks=5))
    with pytest.raises(ValueError, match=r"axis: expected a batch axis in \[-2, 2\), got 2"):
        pk.qmean(q, None, 2)
    with pytest.raises(ValueError, match="weights: expected a shape that broadcasts"):
        pk.qmean(q, _chunked(d["w"])[:, :3])
    with pytest.raises(ValueError, match="weights: expected a shape that broadcasts"):
        pk.qmean(q, np.ones(3))
    with pytest.raises(TypeError, match="weights: expected real numbers"):
        pk.qmean(q, da.ones(SHAPE, dtype=bool, chunks=CHUNKS))
    # NumPy weights are checked at once, with the NumPy path's messages
    w = d["w"].copy()
    w[2, 30] = -1.0
    with pytest.raises(ValueError, match=r"weights: expected non-negative .*\(at batch index"):
        pk.qmean(q, w)
    with pytest.raises(ValueError, match="weights: expected weights that are not all zero"):
        pk.trmean(_chunked(d["T"]), np.zeros(SHAPE[1]))
    with pytest.raises(ValueError, match=r"T: expected shape \(\.\.\., 3, 3\) or"):
        pk.trmean(da.zeros((10, 3, 4), chunks=5))


def _raised(out: Any) -> str:
    with pytest.raises(ValueError, match=r"\w+: ") as info:
        out.compute(scheduler="sync")
    return str(info.value)


def _numpy_raised(f: Any, *args: Any) -> str:
    with pytest.raises(ValueError, match=r"\w+: ") as info:
        f(*args)
    return str(info.value)


def test_value_checks_raise_at_compute_time_with_numpy_messages() -> None:
    d = _data(4)
    T = d["T"].copy()
    T[5, 30, :3, :3] *= 1.5  # not a rotation, in the third chunk along each dimension
    assert _raised(pk.trmean(_chunked(T))) == _numpy_raised(pk.trmean, T)
    q = d["q"].copy()
    q[5, 30] = 0.0
    assert "(at batch index (5, 30))" in _numpy_raised(pk.qmean, q)
    assert _raised(pk.qmean(_chunked(q))) == _numpy_raised(pk.qmean, q)
    q[5, 30] = np.nan
    assert _raised(pk.qmean(_chunked(q))) == _numpy_raised(pk.qmean, q)
    w = d["w"].copy()
    w[5, 30] = -1.0  # dask weights: checked in their block
    assert _raised(pk.qmean(_chunked(d["q"]), _chunked(w))) == _numpy_raised(pk.qmean, d["q"], w)
    w[5, 30] = np.inf
    got = _raised(pk.qmean(_chunked(d["q"]), _chunked(w)))
    assert got == _numpy_raised(pk.qmean, d["q"], w)
    w = d["w"].copy()
    w[:, 33] = 0.0  # all zero along the first axis at 33: the finish refuses it
    got = _raised(pk.trmean(_chunked(d["T"]), _chunked(w), 0))
    assert got == _numpy_raised(pk.trmean, d["T"], w, 0)
    assert got.endswith("(at batch index (33,))")


def test_a_tie_is_refused_as_on_numpy() -> None:
    R = np.stack([np.eye(3), pk.rotx(np.pi)] * 10)
    got = _raised(pk.trmean(da.from_array(R, chunks=(3, 3, 3))))
    assert got == _numpy_raised(pk.trmean, R)
    assert got.startswith("q: the mean is not unique")


def test_local_cluster_matches_numpy(local_client: Any) -> None:
    d = _data(5)
    client = local_client
    futures = client.compute(
        [
            pk.qmean(_chunked(d["q"]), _chunked(d["w"])),
            pk.trmean(_chunked(d["T"]), None, 1),
        ]
    )
    got = client.gather(futures)
    T = d["T"].copy()
    T[4, 9, 0, 0] = 9.0
    with pytest.raises(
        ValueError, match=r"^T: expected a rigid transform.*\(at batch index \(4, 9\)\)$"
    ):
        client.compute(pk.trmean(_chunked(T))).result()
    close(got[0], pk.qmean(d["q"], d["w"]), 4e-16 * 8)
    close(got[1], pk.trmean(d["T"], None, 1), 4e-16 * 8)


def test_a_billion_poses_build_a_graph_without_the_batch() -> None:
    """The static checks run on one pose: building the mean of 10⁹ lazy quaternions (32
    GB) allocates a few MB; a block of 10⁶ poses is then what a task holds."""
    import tracemalloc

    q = da.zeros((10**9, 4), chunks=(10**6, 4)) + da.from_array(np.array([1.0, 0.0, 0.0, 0.0]))
    T = da.broadcast_to(da.from_array(np.eye(4)), (10**9, 4, 4)).rechunk((10**6, 4, 4))
    tracemalloc.start()
    try:
        m, t = pk.qmean(q), pk.trmean(T, q[:, 0])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 50e6
    assert m.shape == (4,)
    assert t.shape == (4, 4)
    one = pk.qmean(q[: 3 * 10**6 + 5])  # four blocks, computed
    np.testing.assert_array_equal(one.compute(scheduler="sync"), [1.0, 0.0, 0.0, 0.0])
