"""focontrol.ident: placeholder for FO system identification (not implemented yet)."""

from __future__ import annotations

__all__: list[str] = []
