"""The Fast DDS profile of every process scripts/iauv starts (config/fastdds.xml): a reader process that
stalls keeps what was sent to it for longer than the stack's command writers stay alive by liveliness.

Fast DDS's shared-memory transport takes a port whose reader has not serviced it for its health-check
timeout (1 s by default) for dead and regenerates it, dropping what was queued: a stack stopped for 1.5 s
on a loaded machine lost a lockstep tick that way, and nothing answered it (a watchdog in each process
that has the port open checks it about once a timeout; a reader found waiting with the same counter at
two checks is taken for dead). tests/e2e/test_reproducibility.py is the behaviour: beside three more CPU
burners it failed in 2 of 5 runs with the default and passed in 11 of 11 with the profile's 10 s.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree

import pytest
from iauv_common.ros.qos import COMMAND_LIVELINESS_LEASE

from iauv_tools.environment import REPO, runtime_env

PROFILE = REPO / "config" / "fastdds.xml"
NAMESPACE = {"p": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}


def test_every_process_scripts_iauv_starts_uses_the_profile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("FASTRTPS_DEFAULT_PROFILES_FILE", raising=False)
    assert runtime_env()["FASTRTPS_DEFAULT_PROFILES_FILE"] == str(PROFILE)


def test_the_shared_memory_health_check_outlasts_the_command_writers_liveliness_lease() -> None:
    shared_memory = [
        d
        for d in ElementTree.parse(PROFILE).getroot().iterfind(".//p:transport_descriptor", NAMESPACE)
        if d.findtext("p:type", namespaces=NAMESPACE) == "SHM"
    ]
    assert len(shared_memory) == 1
    timeout = int(shared_memory[0].findtext("p:healthy_check_timeout_ms", namespaces=NAMESPACE)) * 1e-3  # [s]
    # a stall the stack's liveliness tolerates, with a watchdog's check period to spare on each side
    assert timeout >= 2 * COMMAND_LIVELINESS_LEASE
