"""Result files are replaced whole or not at all (iauv_common.atomic_files)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from iauv_common.atomic_files import write_json_atomically, write_text_atomically


def test_a_file_is_replaced_whole(tmp_path: Path) -> None:
    path = tmp_path / "mission.json"
    write_json_atomically(path, {"phase": "RUNNING"})
    write_json_atomically(path, {"phase": "COMPLETED"})
    assert json.loads(path.read_text()) == {"phase": "COMPLETED"}
    assert [p.name for p in tmp_path.iterdir()] == ["mission.json"]


def test_a_failed_write_leaves_the_old_file_and_no_partial_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "metrics.json"
    write_text_atomically(path, "old")

    def full_disk(self: Path, text: str) -> int:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full_disk)
    with pytest.raises(OSError):
        write_text_atomically(path, "new")
    monkeypatch.undo()
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json"]
