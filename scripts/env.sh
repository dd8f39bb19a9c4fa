# Sourced by the scripts: a virtual environment in .venv with the package (built by maturin
# from this tree, release profile) and its test extra installed. Rebuilds only when needed.
VENV="${FRSMC_VENV:-.venv}"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
fi
PY="$VENV/bin/python"
stamp="$VENV/.frsmc-build-stamp"
tree_hash=$(cat pyproject.toml Cargo.toml Cargo.lock $(git ls-files -co --exclude-standard crates python) 2>/dev/null | sha1sum | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$tree_hash" ]; then
    echo "== building and installing frsmc into $VENV"
    "$PY" -m pip install --quiet ".[test,progress,dask]"
    echo "$tree_hash" > "$stamp"
fi
export PY
