"""``python -m focontrol``: the ``focontrol`` command (same as the console script)."""

from __future__ import annotations

from .cli.main import main

if __name__ == "__main__":
    raise SystemExit(main())
