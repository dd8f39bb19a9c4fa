# Sourced by the scripts: a virtual environment in .venv with frsmc installed from the abi3
# wheel that `maturin build --release` makes from this tree. The wheel, not the tree, so that
# the tests and the docs see exactly what a user installs (a file left out of the wheel fails
# here, not on the user's machine). Rebuilds only when the tree changes (the stamp), and
# installs the extras the caller asks for:
#   FRSMC_EXTRAS  extras to install with the wheel (default below: what test.sh and docs.sh
#                 need; reproduce.sh asks for "plot" only)
#   FRSMC_VENV    the environment's folder (default .venv)
#   FRSMC_PROFILE the cargo profile of the wheel: "release" (fat LTO, what a user installs;
#                 reproduce.sh) or "fasttest" (test.sh: optimised, no LTO, sharing the core's
#                 compiled code with `cargo test --profile fasttest`; the same numbers to the
#                 bit, since neither profile lets LLVM reassociate or fuse floating point).
#                 Unset (docs.sh): any wheel of this tree will do, release if none is built.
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
built_profile=$(sed -n 's/^profile //p' "$stamp" 2>/dev/null || true)
profile="${FRSMC_PROFILE:-${built_profile:-release}}"
if [ ! -f "$stamp" ] || [ "$(head -n1 "$stamp")" != "$tree_hash" ] || [ "$built_profile" != "$profile" ] \
    || ! ls "$WHEELS"/frsmc-*.whl >/dev/null 2>&1; then
    echo "== building the frsmc wheel (maturin build --profile $profile) and installing it into $VENV"
    "$PY" -m pip install --quiet "maturin>=1.9,<2"
    rm -rf "$WHEELS"
    "$VENV/bin/maturin" build --profile "$profile" --quiet --interpreter "$PY" --out "$WHEELS"
    # --force-reinstall: same version number, new contents (and it replaces an editable
    # install left by `maturin develop`); --no-deps: the dependencies are installed below.
    "$PY" -m pip install --quiet --force-reinstall --no-deps "$WHEELS"/frsmc-*.whl
    printf '%s\nprofile %s\n' "$tree_hash" "$profile" > "$stamp"
fi
if ! grep -qxF "extras $EXTRAS" "$stamp"; then
    echo "== installing frsmc's extras [$EXTRAS] into $VENV"
    "$PY" -m pip install --quiet "$(ls "$WHEELS"/frsmc-*.whl)[$EXTRAS]"
    echo "extras $EXTRAS" >> "$stamp"
fi
export PY
