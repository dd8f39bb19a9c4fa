#!/usr/bin/env bash
# Sets up everything and runs every check and test: Rust format, lints and tests, the Python
# package's wheel built from this tree and installed into .venv, ruff, the stub check,
# pytest against the installed wheel, and the documentation site (warnings as errors).
# Usage: bash scripts/test.sh        (the README's test command; .ci/run calls it)
set -euo pipefail
cd "$(dirname "$0")/.."
# The wheel with the core's test profile: it shares the compiled core with the Rust tests
# below (one optimised build instead of two, one of them fat-LTO). scripts/reproduce.sh
# builds the release wheel a user installs.
export FRSMC_PROFILE="${FRSMC_PROFILE:-fasttest}"
source scripts/env.sh

echo "== rust: fmt, clippy, tests"
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
cargo test -p frsmc-core --profile fasttest
# the law that flies: no_std (its own test reads cargo's features), the controller file, the
# C ABI from C under the sanitizers, the committed header against cbindgen, and SIL over UDP
cargo test -p frsmc-law -p frsmc-law-ffi -p frsmc-sil --profile fasttest
# the criterion benches once each, as a smoke run (no timing in CI)
cargo test -p frsmc-core --profile fasttest --benches

echo "== python: lint"
"$PY" -m ruff check python tests benches scripts docs/conf.py examples/gallery
"$PY" -m ruff format --check python tests benches scripts docs/conf.py examples/gallery
"$PY" -m mypy  # the package, configured in pyproject.toml [tool.mypy]

echo "== python: stubs of the native module"
"$PY" -m mypy.stubtest frsmc._frsmc --allowlist .ci/stubtest-allowlist.txt

echo "== python: tests"
set +e
"$PY" -m pytest -q -p no:cacheprovider "$@"
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
    echo "pytest collected no tests: that is a failure here" >&2
    exit 1
fi

# after the tests, so that a docs failure does not hide a test failure (or the reverse)
docs_rc=0
bash scripts/docs.sh || docs_rc=$?
if [ "$rc" -eq 0 ] && [ "$docs_rc" -ne 0 ]; then
    rc=$docs_rc
fi
exit "$rc"
