"""Where a campaign's runs execute: a Dask cluster, local or remote.

- Local (default): a `LocalCluster` of worker processes, one thread and one mission each, whose
  scheduler, workers and dashboard bind 127.0.0.1 only.
- Remote (`--scheduler ADDRESS`): a running `dask scheduler` with `dask worker`s on machines that have
  the project set up (README, "Campaigns on a cluster"). `tls://` with Dask's own security settings
  (CA, certificate, key); plain `tcp://` off this machine is refused unless `--insecure`.

A worker that dies has its run handed to another worker once (Dask's `allowed-failures`, set to 1 for
the local cluster; a remote scheduler is started with DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=1);
a second death makes the run an error row.
"""

from __future__ import annotations

import ipaddress
import socket
from dataclasses import dataclass
from urllib.parse import urlparse

import dask
from distributed import Client, LocalCluster
from distributed.security import Security

ALLOWED_FAILURES = 1  # a run whose worker died is retried once


class EngineError(RuntimeError):
    """A cluster that cannot be used, with one line saying why."""


@dataclass(frozen=True)
class TlsFiles:
    ca: str
    certificate: str
    key: str


def _is_loopback(host: str) -> bool:
    try:
        return all(ipaddress.ip_address(info[4][0]).is_loopback for info in socket.getaddrinfo(host, None))
    except (socket.gaierror, ValueError):
        return False


def check_address(address: str, insecure: bool, tls: TlsFiles | None) -> None:
    parsed = urlparse(address)
    if parsed.scheme not in ("tcp", "tls") or not parsed.hostname or not parsed.port:
        raise EngineError(f"--scheduler {address}: expected tcp://HOST:PORT or tls://HOST:PORT")
    if parsed.scheme == "tls" and tls is None:
        raise EngineError(f"--scheduler {address}: tls:// needs --tls-ca, --tls-cert and --tls-key")
    if parsed.scheme == "tcp" and not _is_loopback(parsed.hostname) and not insecure:
        raise EngineError(
            f"--scheduler {address}: plain TCP to another machine sends missions and results unencrypted "
            "and lets anyone who reaches the port run code; use tls:// (README, 'Campaigns on a cluster') "
            "or say --insecure"
        )


def local_cluster(workers: int) -> tuple[Client, LocalCluster]:
    with dask.config.set({"distributed.scheduler.allowed-failures": ALLOWED_FAILURES}):
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
            memory_limit=0,
            silence_logs=40,
        )
    return Client(cluster), cluster


def remote_client(address: str, insecure: bool, tls: TlsFiles | None, timeout: float = 10.0) -> Client:
    check_address(address, insecure, tls)
    security = None
    if tls is not None:
        security = Security(
            tls_ca_file=tls.ca, tls_client_cert=tls.certificate, tls_client_key=tls.key, require_encryption=True
        )
    try:
        return Client(address, security=security, timeout=f"{timeout}s")
    except (OSError, TimeoutError) as error:
        raise EngineError(f"--scheduler {address}: unreachable ({error})") from None
