#!/usr/bin/env bash
# Runs every test of naopick: Rust (unit, integration, property, doc), the no-alloc link
# proof, and the Python tests against OpenCV. Needs only Rust and Python 3: it creates the
# virtualenv .venv and installs what the Python tests need into it.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Gates: format, clippy, docs =="
cargo fmt --all --check
cargo clippy --workspace --all-targets --release -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

echo "== Rust tests (release) =="
cargo test --workspace --release

echo "== no_std / no-alloc proof: link the core crates with no global allocator =="
cargo build --manifest-path crates/nostd-check/Cargo.toml --release

echo "== Python environment (.venv) =="
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
.venv/bin/python -m pip install --quiet -r tests/python/requirements.txt
VIRTUAL_ENV="$PWD/.venv" PATH="$PWD/.venv/bin:$PATH" .venv/bin/maturin develop --release --quiet

echo "== Python tests =="
.venv/bin/python -m pytest -q tests/python
