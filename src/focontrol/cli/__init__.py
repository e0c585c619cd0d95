"""focontrol.cli: the ``focontrol`` command (``focontrol demo`` and the other sub-commands)."""

from __future__ import annotations

__all__: list[str] = []
