"""ruff (pinned in the lock) over every Python file of the repository."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from iauv_tools.environment import REPO

pytestmark = pytest.mark.process

RUFF = Path(sys.executable).parent / "ruff"


def test_ruff_check_passes() -> None:
    result = subprocess.run([str(RUFF), "check", "--no-cache", "."], cwd=REPO, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout[-5000:]


def test_ruff_format_is_respected() -> None:
    result = subprocess.run(
        [str(RUFF), "format", "--check", "--no-cache", "."], cwd=REPO, capture_output=True, text=True
    )
    assert result.returncode == 0, result.stdout[-5000:]
