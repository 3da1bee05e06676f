#!/usr/bin/env bash
# The main job. Until the simulator lands (issues 5, 6), this runs the geometry/vision demo:
# the thesis's camera geometry and the tracker on a synthetic frame.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release -p nao-sim --bin naopick -- "$@"
