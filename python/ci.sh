#!/usr/bin/env bash
# The Python package's check, from scratch: a fresh virtual environment, the build
# dependencies and test dependencies from PyPI, the extension built by maturin, the CLI
# built by cargo (the tests compare with its outputs), then pytest.
#   bash python/ci.sh            (from the repository root or anywhere)
# Environment: VENV (default python/.venv), CARGO_TARGET_DIR (as cargo), PYTHON (python3).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
venv="${VENV:-$here/.venv}"
"${PYTHON:-python3}" -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet "maturin>=1.5,<2" numpy pandas "dask[distributed]" pytest matplotlib
# the CLI the tests compare with (the root crate, its own Cargo.lock)
(cd "$root" && cargo build --release --locked --bin gearopt)
export GEAROPT_CLI="${CARGO_TARGET_DIR:-$root/target}/release/gearopt"
# the extension, installed into the venv (python/Cargo.lock)
(cd "$here" && VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" maturin develop --release --locked --quiet)
cd "$here" && "$venv/bin/python" -m pytest -q tests
