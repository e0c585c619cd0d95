"""A two-worker LocalCluster shared by the sweep tests (loopback only, no dashboard)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest


@pytest.fixture(scope="session")
def cluster() -> Iterator[Any]:
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        host="127.0.0.1",
    ) as cl:
        yield cl


@pytest.fixture(scope="session")
def client(cluster: Any) -> Iterator[Any]:
    import distributed

    with distributed.Client(cluster) as c:
        yield c
