#!/usr/bin/env bash
# Builds the Python package in a fresh virtual environment (packages from PyPI) and runs its
# tests, python/tests, against this checkout's `seismic` binary. Needs Python 3.9+ with venv,
# and the Rust toolchain.
set -euo pipefail
cd "$(dirname "$0")/.."
venv="$(mktemp -d)/venv"
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet maturin pytest numpy pandas matplotlib
# The workspace's own target folder: the extension reuses the dependencies the tests built
# (pip builds in a temporary copy otherwise, from scratch).
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$PWD/target}"
"$venv/bin/python" -m pip install --quiet ./python
# The binary the Python results are checked against: SEISMIC_BIN where the caller built it
# (CI: the test command's own build), else built here.
if [ -z "${SEISMIC_BIN:-}" ]; then
    cargo build --release --quiet --bin seismic
    export SEISMIC_BIN="$CARGO_TARGET_DIR/release/seismic"
fi
MPLBACKEND=Agg "$venv/bin/python" -m pytest -p no:cacheprovider python/tests
