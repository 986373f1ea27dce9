"""The connection timeouts of studies.cluster (no network: distributed's Client is replaced)."""
from __future__ import annotations

import socket
import warnings

import dask
import distributed
import pytest

from studies import cluster


def test_a_client_of_a_local_cluster_by_address_takes_its_long_timeout(monkeypatch):
    # what the Client would connect with: the TCP timeout in force while it is made
    monkeypatch.setattr(distributed, "Client", lambda address, timeout: dask.config.get("distributed.comm.timeouts.tcp"))
    monkeypatch.setattr(cluster, "_LOCAL_ADDRESSES", {"tcp://127.0.0.1:40001"})
    assert cluster._connect_client("tcp://127.0.0.1:40001", 1.0) == cluster.LOCAL_TCP_TIMEOUT == "3600s"
    # a scheduler this process did not start keeps distributed's own setting
    assert cluster._connect_client("tcp://127.0.0.1:40002", 1.0) == dask.config.get("distributed.comm.timeouts.tcp")
    assert dask.config.get("distributed.comm.timeouts.tcp") != "3600s"


@pytest.mark.dask
def test_a_second_local_cluster_neither_clashes_nor_warns():
    # 8787, the scheduler's default HTTP port, held as a cluster already running would hold it
    held = socket.socket()
    try:
        held.bind(("127.0.0.1", 8787))
    except OSError:
        pass        # taken already: the clash is there anyway
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            local = cluster.start_local_cluster(1)
            try:
                assert local.scheduler_address in cluster._LOCAL_ADDRESSES
                # the HTTP server on the loopback only, on a port of its own
                assert local.scheduler.http_server.address == "127.0.0.1" and local.scheduler.http_server.port != 8787
            finally:
                local.close()
    finally:
        held.close()
    assert not [w for w in caught if "8787" in str(w.message)], [str(w.message) for w in caught]
