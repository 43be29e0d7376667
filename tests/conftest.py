"""Test configuration: hypothesis profiles, and a ``dask.distributed`` client on loopback.

``HYPOTHESIS_PROFILE=ci`` (set by ``.ci/run``) selects a derandomized profile that prints the
reproduction blob of a failure; the default profile draws fresh examples on every run.
"""

import os
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import settings

settings.register_profile("default", deadline=None, max_examples=100)
settings.register_profile("ci", deadline=None, max_examples=100, derandomize=True, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


@pytest.fixture
def local_client() -> Iterator[Any]:
    """A ``distributed.Client`` on a ``LocalCluster`` of two single-thread workers in this
    process, bound to 127.0.0.1 only (skipped without distributed)."""
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=False,
            protocol="tcp",
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield client
