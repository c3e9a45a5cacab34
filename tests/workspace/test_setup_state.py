"""An interrupted set-up is detected and redone, never used: the stage logic of
iauv_tools.environment on a scratch directory, with the slow commands (venv, pip, colcon) recorded
instead of run."""

from __future__ import annotations

from pathlib import Path

import pytest

from iauv_tools import environment


class Commands:
    """Stands in for run_checked: records each command, fails on the one named `fail_on`."""

    def __init__(self, fail_on: str | None = None) -> None:
        self.fail_on = fail_on
        self.calls: list[str] = []

    def __call__(self, command: list[str], **_: object) -> None:
        text = " ".join(command)
        self.calls.append(text)
        if self.fail_on and self.fail_on in text:
            raise environment.SetupError(f"interrupted during {self.fail_on}")
        if " -m venv " in f" {text} ":
            python = Path(command[-1]) / "bin" / "python"
            python.parent.mkdir(parents=True, exist_ok=True)
            python.write_text("")


@pytest.fixture
def scratch(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    venv = tmp_path / ".venv"
    lock = tmp_path / "lock.txt"
    lock.write_text("numpy==2.1.3\n")
    workspace = tmp_path / "ros_ws"
    (workspace / "src" / "pkg").mkdir(parents=True)
    (workspace / "src" / "pkg" / "a.py").write_text("x = 1\n")
    for name, value in {
        "REPO": tmp_path,
        "VENV": venv,
        "VENV_STAMP": venv / "iauv-venv-stamp.json",
        "LOCK_FILE": lock,
        "WORKSPACE": workspace,
        "SOURCES": workspace / "src",
        "BUILD": workspace / "build",
        "INSTALL": workspace / "install",
        "LOG": workspace / "log",
        "BUILD_STAMP": workspace / "install" / "iauv-build-stamp.json",
        "BUILD_MARKER": workspace / ".build-in-progress",
    }.items():
        monkeypatch.setattr(environment, name, value)
    monkeypatch.setattr(environment, "fix_cmake_exports", lambda: 0)
    return tmp_path


def test_a_venv_without_its_stamp_is_rebuilt_from_scratch(scratch: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    leftover = scratch / ".venv" / "half-installed-package"
    leftover.parent.mkdir()
    leftover.write_text("")
    commands = Commands()
    monkeypatch.setattr(environment, "run_checked", commands)
    environment.ensure_venv()
    assert not leftover.exists()
    assert any(" -m venv " in c for c in commands.calls) and any("pip install" in c for c in commands.calls)
    assert environment.read_json(environment.VENV_STAMP) == environment.expected_venv_stamp()


def test_an_interrupted_install_leaves_no_stamp_and_the_next_call_redoes_it(
    scratch: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(environment, "run_checked", Commands(fail_on="pip install"))
    with pytest.raises(environment.SetupError):
        environment.ensure_venv()
    assert not environment.VENV_STAMP.exists()
    again = Commands()
    monkeypatch.setattr(environment, "run_checked", again)
    environment.ensure_venv()
    assert any("pip install" in c for c in again.calls)
    assert environment.VENV_STAMP.exists()


def test_an_up_to_date_venv_is_reused(scratch: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(environment, "run_checked", Commands())
    environment.ensure_venv()
    untouched = Commands()
    monkeypatch.setattr(environment, "run_checked", untouched)
    environment.ensure_venv()
    assert untouched.calls == []


def test_a_changed_lock_file_reinstalls(scratch: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(environment, "run_checked", Commands())
    environment.ensure_venv()
    environment.LOCK_FILE.write_text("numpy==2.2.0\n")
    again = Commands()
    monkeypatch.setattr(environment, "run_checked", again)
    environment.ensure_venv()
    assert any("pip install" in c for c in again.calls)


def test_an_interrupted_build_is_redone_from_clean(scratch: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(environment, "run_checked", Commands(fail_on="colcon"))
    with pytest.raises(environment.SetupError):
        environment.ensure_workspace()
    assert environment.BUILD_MARKER.exists() and not environment.BUILD_STAMP.exists()
    stale = environment.INSTALL / "lib" / "stale.so"
    stale.parent.mkdir(parents=True)
    stale.write_text("")
    builds = Commands()

    def build(command: list[str], **options: object) -> None:
        builds(command, **options)
        environment.INSTALL.mkdir(parents=True, exist_ok=True)

    monkeypatch.setattr(environment, "run_checked", build)
    environment.ensure_workspace()
    assert not stale.exists(), "a half-done install tree was used"
    assert not environment.BUILD_MARKER.exists() and environment.BUILD_STAMP.exists()
    assert len(builds.calls) == 1


def test_a_changed_source_rebuilds_and_an_unchanged_one_does_not(
    scratch: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def build(command: list[str], **_: object) -> None:
        calls.append(command)
        environment.INSTALL.mkdir(parents=True, exist_ok=True)

    calls: list[list[str]] = []
    monkeypatch.setattr(environment, "run_checked", build)
    environment.ensure_workspace()
    environment.ensure_workspace()
    assert len(calls) == 1
    (environment.SOURCES / "pkg" / "a.py").write_text("x = 2\n")
    environment.ensure_workspace()
    assert len(calls) == 2
