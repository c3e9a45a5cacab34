"""Where campaigns run (iauv_tools.campaign.engine): nothing off this machine in the clear unless
asked, and an unreachable scheduler is one clear line."""

from __future__ import annotations

import pytest

from iauv_tools.campaign.engine import EngineError, TlsFiles, check_address, remote_client


@pytest.mark.parametrize(
    ("address", "insecure", "tls", "message"),
    [
        ("tcp://10.1.2.3:8786", False, None, "plain TCP to another machine"),
        ("http://127.0.0.1:8786", False, None, "expected tcp://HOST:PORT or tls://HOST:PORT"),
        ("tcp://127.0.0.1", False, None, "expected tcp://HOST:PORT"),
        ("tls://cluster.example:8786", False, None, "tls:// needs --tls-ca"),
    ],
)
def test_a_scheduler_address_that_would_expose_the_campaign_is_refused(
    address: str, insecure: bool, tls: TlsFiles | None, message: str
) -> None:
    with pytest.raises(EngineError, match=message):
        check_address(address, insecure, tls)


def test_loopback_and_an_explicit_insecure_are_accepted() -> None:
    check_address("tcp://127.0.0.1:8786", False, None)
    check_address("tcp://localhost:8786", False, None)
    check_address("tcp://10.1.2.3:8786", True, None)
    check_address("tls://cluster.example:8786", False, TlsFiles("ca.pem", "cert.pem", "key.pem"))


def test_an_unreachable_scheduler_is_one_line() -> None:
    with pytest.raises(EngineError, match=r"--scheduler tcp://127.0.0.1:9: unreachable"):
        remote_client("tcp://127.0.0.1:9", False, None, timeout=2.0)
