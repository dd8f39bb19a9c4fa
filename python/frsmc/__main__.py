"""``python -m frsmc``: the ``frsmc`` command line (:mod:`frsmc.cli`)."""

from __future__ import annotations

from .cli import main

raise SystemExit(main())
