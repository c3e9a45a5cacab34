"""Regenerate requirements/lock.txt from requirements/requirements.in.

Usage: `python3 scripts/iauv_tools/lock.py` (with python3.11). It resolves requirements.in in a
throw-away virtualenv and writes the exact version of every distribution that holds a dist-info
(wheels that only bundle egg-info metadata of ROS packages are covered by their wheel). scripts/iauv
installs the lock with --no-deps, so nothing else is ever resolved on a user's machine.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

REQUIREMENTS = Path(__file__).resolve().parents[2] / "requirements"
HEADER = [
    "# Generated from requirements.in by `python3 scripts/iauv_tools/lock.py` (see DEVELOPERS.md).",
    "# Exact versions of every distribution; scripts/iauv installs them with --no-deps.",
]
FREEZE = """
import importlib.metadata as md, pathlib
rows = {}
for dist in md.distributions():
    if pathlib.Path(str(dist._path)).name.endswith('.dist-info') and dist.metadata['Name'].lower() != 'pip':
        rows[dist.metadata['Name'].lower()] = f"{dist.metadata['Name']}=={dist.version}"
print("\\n".join(sorted(rows.values(), key=str.lower)))
"""


def main() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        python = Path(tmp) / "bin" / "python"
        subprocess.run([sys.executable, "-m", "venv", tmp], check=True)
        subprocess.run(
            [str(python), "-m", "pip", "install", "--quiet", "-r", str(REQUIREMENTS / "requirements.in")], check=True
        )
        frozen = subprocess.run([str(python), "-c", FREEZE], check=True, capture_output=True, text=True).stdout
    (REQUIREMENTS / "lock.txt").write_text("\n".join(HEADER) + "\n" + frozen)
    print(f"wrote {REQUIREMENTS / 'lock.txt'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
