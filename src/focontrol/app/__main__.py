"""``python -m focontrol.app``: serve the designer (same as ``focontrol app``)."""

from __future__ import annotations

import sys

from ..cli.main import main

if __name__ == "__main__":
    sys.exit(main(["app", *sys.argv[1:]]))
