#!/usr/bin/env bash
# Build the Python package's wheel (maturin, release), install it in a fresh virtual environment and
# run its tests. Part of the README's test command. The venv lives in target/python-venv.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=target/python-venv
rm -rf "$VENV" target/wheels
python3 -m venv "$VENV"
"$VENV/bin/pip" install -q --disable-pip-version-check "maturin>=1.5,<2" pytest numpy
"$VENV/bin/maturin" build --release -q -m python/Cargo.toml -o target/wheels
"$VENV/bin/pip" install -q --disable-pip-version-check target/wheels/graspless-*.whl
# Run from outside the source tree, so `import graspless` is the installed wheel.
cd target && "python-venv/bin/python" -m pytest -q ../python/tests
