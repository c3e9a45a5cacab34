"""Whether a port can be served, asked before anything starts."""

from __future__ import annotations

import errno
import socket


def port_problem(host: str, port: int) -> str | None:
    """Why `host:port` cannot be served, or None."""
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as probe:
        try:
            probe.bind((host, port))
        except OSError as error:
            if error.errno == errno.EADDRINUSE:
                return f"port {port} on {host} is in use (another live view? choose another PORT)"
            return f"cannot listen on {host}:{port}: {error.strerror}"
    return None
