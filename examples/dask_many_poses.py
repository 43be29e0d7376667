"""Convert 1e8 poses with Dask, memory bounded by the chunk size.

Random quaternions are drawn chunk by chunk (never held whole), converted to rotation
matrices and back (``q2r`` then ``r2q``, posekit's NumPy path on each chunk), and
compared with the unit quaternions they came from; only the largest error is kept. The
peak resident memory stays near a few chunks' worth whatever the number of poses::

    PYTHONPATH=src python examples/dask_many_poses.py            # 1e8 poses, chunk 1e6
    PYTHONPATH=src python examples/dask_many_poses.py -n 1e7
    PYTHONPATH=src python examples/dask_many_poses.py --cluster  # a LocalCluster on 127.0.0.1

It prints the number of poses, the chunk, the workers, the time, the largest round-trip
error and the peak RSS of this process (on a cluster with processes, the workers' own
memory is not counted; run without ``--cluster`` to measure). Not part of the gallery: too
slow for the documentation build (tens of seconds at 1e8 on one core).
"""

from __future__ import annotations

import argparse
import resource
import sys
import time

import dask
import dask.array as da

import posekit as pk


def round_trip_error(n: int, chunk: int, seed: int = 0) -> da.Array:
    """The largest ``|r2q(q2r(q)) - q|`` over ``n`` random unit quaternions (s >= 0), lazy."""
    q = da.random.default_rng(seed).standard_normal(size=(n, 4), chunks=(chunk, 4))
    u = pk.qunit(q)
    u = da.where(u[:, :1] < 0.0, -u, u)  # r2q gives s >= 0
    back = pk.r2q(pk.q2r(u))
    return abs(back - u).max()


def peak_rss_mb() -> float:
    """Peak resident memory of this process, in MB (ru_maxrss is KiB on Linux)."""
    kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return kib / 1024.0 if sys.platform != "darwin" else kib / 2**20


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-n", type=float, default=1e8, help="number of poses (default 1e8)")
    p.add_argument("--chunk", type=float, default=1e6, help="poses per chunk (default 1e6)")
    p.add_argument("--workers", type=int, default=1, help="threads or cluster workers")
    p.add_argument("--cluster", action="store_true", help="run on a distributed.LocalCluster")
    a = p.parse_args()
    n, chunk = int(a.n), int(a.chunk)
    err = round_trip_error(n, chunk)  # lazy: nothing computed yet
    t0 = time.perf_counter()
    if a.cluster:
        from distributed import Client, LocalCluster

        with (
            LocalCluster(
                n_workers=a.workers,
                threads_per_worker=1,
                host="127.0.0.1",
                dashboard_address=None,
            ) as cluster,
            Client(cluster),
        ):
            value = float(err.compute())
    else:
        with dask.config.set(scheduler="threads", num_workers=a.workers):
            value = float(err.compute())
    dt = time.perf_counter() - t0
    print(
        f"poses {n:.0e}  chunk {chunk:.0e}  workers {a.workers}  time {dt:.1f} s  "
        f"({1e9 * dt / n:.0f} ns/pose)  max |r2q(q2r(q)) - q| {value:.2e}  "
        f"peak RSS {peak_rss_mb():.0f} MB"
    )


if __name__ == "__main__":
    main()
