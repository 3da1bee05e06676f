#!/usr/bin/env bash
# The main job: the simulated pick-up experiment (§5.7). Extra arguments go to `naopick`
# (e.g. `experiment --trials 50 --robot another`, `render --out scene.png`, `params`).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -p nao-sim --bin naopick -- "$@"
