#!/usr/bin/env bash
# The main job: the simulated pick-up experiment (§5.7), 10 seeded trials with the simulator's
# parameters (assets/params_sim.toml: the thesis values but one, see the file). Extra arguments
# go to `naopick` instead (e.g. `experiment --trials 50 --robot another`,
# `experiment --params assets/params.toml` for the thesis values, `trial --seed 3 --mcap t.mcap`,
# `render --out scene.png`, `params`).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "$#" -eq 0 ]; then
  set -- experiment --trials 10 --params assets/params_sim.toml
fi
cargo run --release -p nao-sim --bin naopick -- "$@"
