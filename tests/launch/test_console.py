"""The mission's console (iauv_tools.launch.console): output that goes nowhere is dropped, never raised."""

from __future__ import annotations

import contextlib
import os
import sys

import pytest

from iauv_tools.launch.console import Console


def test_a_closed_pipe_silences_the_console_and_raises_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    read, write = os.pipe()
    os.close(read)
    stream = os.fdopen(write, "w")
    monkeypatch.setattr(sys, "stderr", stream)
    console = Console()
    console.say("first line")  # the pipe has no reader: EPIPE
    assert not console.open
    console.error("and an error")  # still nothing raised
    monkeypatch.undo()
    with contextlib.suppress(BrokenPipeError):
        stream.close()


def test_quiet_says_only_errors(capsys: pytest.CaptureFixture[str]) -> None:
    console = Console(quiet=True)
    console.say("progress")
    console.error("an error")
    assert capsys.readouterr().err == "an error\n"
