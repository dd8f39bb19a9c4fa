#!/usr/bin/env bash
# Sets up the package in .venv (the wheel built from this tree, with numpy and matplotlib
# only: the "plot" extra, no test tools) and reproduces the paper: figures, root loci,
# comparison, report.json / report.md with every claim of the paper checked.
# Usage: bash scripts/reproduce.sh [--out DIR] [--format png|pdf] [--force]
set -euo pipefail
cd "$(dirname "$0")/.."
FRSMC_EXTRAS="${FRSMC_EXTRAS:-plot}"
export FRSMC_PROFILE="${FRSMC_PROFILE:-release}"
source scripts/env.sh
if [ "$#" -eq 0 ]; then
    # the script's own folder, replaced on every run (frsmc reproduce itself refuses to
    # replace files without --force)
    set -- --out out/reproduce --force
fi
"$VENV/bin/frsmc" reproduce "$@"
