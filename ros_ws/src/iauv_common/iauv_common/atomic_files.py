"""Result files written so that a reader, a crash or a full disk never leaves half a file. Pure."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any


def write_text_atomically(path: Path, text: str) -> None:
    """Write `text` to a sibling file, then rename it over `path` (atomic on POSIX); a failed write
    (OSError, e.g. a full disk) leaves `path` as it was and removes the partial file."""
    partial = path.with_name(path.name + ".partial")
    try:
        partial.write_text(text)
        os.replace(partial, path)
    except OSError:
        partial.unlink(missing_ok=True)
        raise


def write_json_atomically(path: Path, data: Any) -> None:
    write_text_atomically(path, json.dumps(data, indent=2))
