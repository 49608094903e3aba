"""The live view: an episode served to Foxglove over a WebSocket on localhost
(``sim.view.live``, the ``[view]`` extra). This package's top level imports nothing
optional, so a command checks its ``--view`` value before foxglove is imported."""
from __future__ import annotations

from mpf.configio import ConfigError

DEFAULT_PORT = 8765
"""Foxglove's usual WebSocket port."""


def view_port(text: str) -> int:
    """``--view PORT`` as an int in 0-65535 (0: any free port), or a one-line ConfigError."""
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not 0 <= port <= 65535:
        raise ConfigError("--view", "", f"{text!r} is not a port; need an integer 0-65535 (0: any free port)")
    return port


def view_watcher(text: str | None):
    """The live view's maker (``sim.view.live.watcher``) for ``--view`` value ``text``,
    checked before foxglove is imported; None without --view (nothing imported)."""
    if text is None:
        return None
    port = view_port(text)
    from sim.view.live import watcher

    return watcher(port)
