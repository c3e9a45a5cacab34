"""The mission's console output: a progress line and a summary on stderr that never stop a mission.

A console that goes away (a closed pipe, a terminal that hung up) silences the output and nothing else.
"""

from __future__ import annotations

import sys


class Console:
    def __init__(self, quiet: bool = False) -> None:
        self.quiet = quiet
        self.open = True

    def _write(self, text: str) -> None:
        if not self.open:
            return
        try:
            print(text, file=sys.stderr, flush=True)
        except (BrokenPipeError, OSError):
            self.open = False

    def say(self, text: str) -> None:
        """Progress and results (not with --quiet)."""
        if not self.quiet:
            self._write(f"[mission] {text}")

    def error(self, text: str) -> None:
        """An error, also with --quiet."""
        self._write(text)
