#!/usr/bin/env bash
# Builds the documentation site into target/docs/html (open target/docs/html/index.html),
# with every warning an error (-W --keep-going, nitpicky references), the gallery scripts
# run, and a check that every name of frsmc.__all__ has its page. scripts/test.sh runs it.
# Usage: bash scripts/docs.sh [extra sphinx-build options]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

out=target/docs
# Generated sources are made anew, so a name removed from __all__ cannot leave a stale page.
rm -rf docs/api/generated docs/gallery docs/sg_execution_times.rst
echo "== docs: sphinx-build -W --keep-going (html into $out/html)"
MPLBACKEND=Agg "$PY" -m sphinx -E -W --keep-going -q -b html -d "$out/doctrees" "$@" docs "$out/html"

"$PY" - "$out/html" <<'PY'
import inspect
import sys
from pathlib import Path

import frsmc

html = Path(sys.argv[1]) / "api" / "generated"
# __version__ is a string (named on the API page), not a documented object
names = [n for n in frsmc.__all__ if n != "__version__"]
missing = [n for n in names if not (html / f"frsmc.{n}.html").is_file()]
for mod in (getattr(frsmc, n) for n in names if inspect.ismodule(getattr(frsmc, n))):
    missing += [
        f"{mod.__name__}.{n}"
        for n in getattr(mod, "__all__", ())
        if not (html / f"{mod.__name__}.{n}.html").is_file()
    ]
if missing:
    sys.exit(f"docs: no API page for {missing}")
print(f"docs: {len(names)} public names documented; open {html.parent.parent}/index.html")
PY
