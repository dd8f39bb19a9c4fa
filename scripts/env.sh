# Sourced by the scripts: a virtual environment in .venv with frsmc installed from the abi3
# wheel that `maturin build --release` makes from this tree. The wheel, not the tree, so that
# the tests and the docs see exactly what a user installs (a file left out of the wheel fails
# here, not on the user's machine). Rebuilds only when the tree changes (the stamp), and
# installs the extras the caller asks for:
#   FRSMC_EXTRAS  extras to install with the wheel (default below: what test.sh and docs.sh
#                 need; reproduce.sh asks for "plot" only)
#   FRSMC_VENV    the environment's folder (default .venv)
VENV="${FRSMC_VENV:-.venv}"
EXTRAS="${FRSMC_EXTRAS:-test,progress,docs,dask}"
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
fi
PY="$VENV/bin/python"
WHEELS="target/wheels-env"
stamp="$VENV/.frsmc-build-stamp"
# An editable install (`maturin develop`) imports from the tree: replace it with the wheel.
case "$("$PY" -c 'import frsmc; print(frsmc.__file__)' 2>/dev/null || true)" in
    */site-packages/frsmc/__init__.py) ;;
    *) rm -f "$stamp" ;;
esac
tree_hash=$(cat pyproject.toml Cargo.toml Cargo.lock $(git ls-files -co --exclude-standard crates python) 2>/dev/null | sha1sum | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(head -n1 "$stamp")" != "$tree_hash" ] || ! ls "$WHEELS"/frsmc-*.whl >/dev/null 2>&1; then
    echo "== building the frsmc wheel (maturin build --release) and installing it into $VENV"
    "$PY" -m pip install --quiet "maturin>=1.9,<2"
    rm -rf "$WHEELS"
    "$VENV/bin/maturin" build --release --quiet --interpreter "$PY" --out "$WHEELS"
    # --force-reinstall: same version number, new contents (and it replaces an editable
    # install left by `maturin develop`); --no-deps: the dependencies are installed below.
    "$PY" -m pip install --quiet --force-reinstall --no-deps "$WHEELS"/frsmc-*.whl
    echo "$tree_hash" > "$stamp"
fi
if ! grep -qxF "extras $EXTRAS" "$stamp"; then
    echo "== installing frsmc's extras [$EXTRAS] into $VENV"
    "$PY" -m pip install --quiet "$(ls "$WHEELS"/frsmc-*.whl)[$EXTRAS]"
    echo "extras $EXTRAS" >> "$stamp"
fi
export PY
