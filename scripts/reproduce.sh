#!/usr/bin/env bash
# Sets up the package in .venv (the wheel built from this tree, with numpy and matplotlib
# only: the "plot" extra, no test tools) and reproduces the paper: figures, root loci,
# comparison, report.json / report.md with every claim of the paper checked.
# Usage: bash scripts/reproduce.sh [--out DIR] [--format png|pdf]
set -euo pipefail
cd "$(dirname "$0")/.."
FRSMC_EXTRAS="${FRSMC_EXTRAS:-plot}"
export FRSMC_PROFILE="${FRSMC_PROFILE:-release}"
source scripts/env.sh
if [ "$#" -eq 0 ]; then
    set -- --out out/reproduce
fi
"$VENV/bin/frsmc" reproduce "$@"
