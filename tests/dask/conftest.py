"""A real Dask LocalCluster for the Dask executor tests: two worker processes (one thread each, under
nannies that restart a killed worker), scheduler and workers on loopback only."""
from __future__ import annotations

from collections.abc import Iterator

import pytest


@pytest.fixture(scope="module")
def cluster(warm_engine) -> Iterator[object]:
    """LocalCluster(2 workers x 1 thread, processes) on 127.0.0.1, no dashboard; closed after the module.
    Created after warm_engine so its workers inherit the shared Numba cache root."""
    from distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None, protocol="tcp", silence_logs=40) as c:
        c.wait_for_workers(2, timeout=60)
        yield c
