#!/usr/bin/env bash
# Instructions of one run of each controller task on representative 320x240 frames of a
# simulated trial, counted by valgrind's callgrind (exact and repeatable, unlike timings), and
# what they cost on the Nao V3.3's 500 MHz AMD Geode LX.
#
# crates/nao-sim/examples/task_cost.rs runs a trial, keeps representative inputs of each task
# and runs every task N times inside its own `measure_*` function; callgrind counts only inside
# those functions (--toggle-collect) and dumps after each (--dump-after), so each dump is one
# task's N runs. Prints one line per task, `NAME: N instructions`, then the Geode figures;
# the last line is the utilisation at 15 frames/s: `geode: U %`.
#
# The conversion (the same constants as crates/nao-control/src/budget.rs, which documents
# their sources): every counted x86-64 instruction is 2 instructions of the 32-bit Geode (no
# SSE2: 64-bit SWAR and f64 SSE2 maths take two 32-bit/x87 instructions), at 2.0 cycles per
# instruction (single-issue in-order core, taken branches, multi-cycle x87, the frame streaming
# through a 128 KB L2). The worst-case control cycle of a frame: a frame taken, the worst vision
# request, an IBVS step, the worst state-machine step and two executive ticks.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v valgrind >/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update && apt-get install -y valgrind
  else
    echo "valgrind is missing: run this script as root, or apt-get install -y valgrind" >&2
    exit 1
  fi
fi
cargo build --release -p nao-sim --example task_cost >&2
bin=target/release/examples/task_cost
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
tasks="track blob specify hand_check laws ibvs machine_search machine_specify machine_walk
  machine_fineposition machine_grasp machine_check executive camera"
dumps=()
for t in $tasks; do dumps+=("--dump-after=task_cost::measure_$t"); done
valgrind --tool=callgrind --collect-atstart=no --toggle-collect='task_cost::measure_*' "${dumps[@]}" \
  --callgrind-out-file="$dir/cg" "$bin" "$@" >"$dir/stdout" 2>"$dir/stderr"
echo "# $(cat "$dir/stdout")"
n=$(sed -n 's/.*N = \([0-9]*\).*/\1/p' "$dir/stdout")
declare -A count
for f in "$dir"/cg.*; do
  name=$(sed -n 's/^desc: Trigger: --dump-after=task_cost::measure_//p' "$f")
  total=$(sed -n 's/^summary: //p' "$f")
  count[$name]=$(( total / n ))
done
get() { echo "${count[$1]:-0}"; }
machine=0
for t in $tasks; do
  case $t in machine_*) [ "$(get "$t")" -gt "$machine" ] && machine=$(get "$t") ;; esac
done
vision=0
# Specify's model build is a one-off outside the schedule, not part of a periodic cycle
for t in track blob hand_check; do [ "$(get $t)" -gt "$vision" ] && vision=$(get $t); done
for t in track blob specify hand_check laws ibvs; do echo "$t: $(get $t) instructions"; done
for t in $tasks; do case $t in machine_*) echo "  $t: $(get "$t") instructions" ;; esac; done
echo "machine: $machine instructions"
echo "executive: $(get executive) instructions"
echo "camera: $(get camera) instructions"
cycle=$(( $(get camera) + vision + $(get ibvs) + machine + 2 * $(get executive) ))
echo "cycle: $cycle instructions"
# Geode LX: 2 Geode instructions per x86-64 one, CPI 2.0, 500 MHz, 15 frames/s
geode() { echo $(( $1 * 2 * 20 / 10 )); }
pct() { echo "scale=1; 100 * $(geode "$1") * 15 / 500000000" | bc -l; }
echo "specify (one-off, outside the schedule): $(geode "$(get specify)") geode cycles =" \
  "$(echo "scale=2; $(geode "$(get specify)") / 500000000" | bc -l) s"
track_cycle=$(( $(get camera) + $(get track) + $(get ibvs) + machine + 2 * $(get executive) ))
echo "tracking cycle (Walk, FinePosition, Grasp): $track_cycle instructions, $(pct $track_cycle) % of the geode at 15 frames/s"
echo "geode cycles per worst-case frame (x2 for 32-bit code, CPI 2.0): $(geode $cycle)"
# The vision on a 32-bit build, for the x2 above: crates/nao-vision/count32 (the same harness for
# both targets) on benches/compare_opencv.py's scene, built for x86-64 and for i586 with LLVM's
# "geode" CPU (32-bit, x87, no SSE/SSE2, no cmov). Needs `rustup target add
# i586-unknown-linux-gnu`, a 32-bit C library (apt-get install gcc-multilib) and numpy (the
# scene; the venv's python if there is one); skipped without the target.
if rustup target list --installed 2>/dev/null | grep -qx i586-unknown-linux-gnu; then
  c32=crates/nao-vision/count32/Cargo.toml
  frames=$(mktemp -d)
  trap 'rm -rf "$dir" "$frames"' EXIT
  py=python3; [ -x .venv/bin/python ] && py=.venv/bin/python
  "$py" - "$frames" <<'PY' >&2 || true
import sys; sys.path.insert(0, "tests/python")
from scenes import scene
f0, rects = scene(7, 2); open(sys.argv[1] + "/m.yuyv", "wb").write(f0.tobytes())
open(sys.argv[1] + "/f.yuyv", "wb").write(scene(1007, 2)[0].tobytes())
open(sys.argv[1] + "/box", "w").write(" ".join(map(str, rects[0])))
PY
  if [ -s "$frames/box" ] &&
    cargo build --release --manifest-path $c32 --target-dir target/count32 >&2 &&
    RUSTFLAGS="-C target-cpu=geode" cargo build --release --manifest-path $c32 \
      --target i586-unknown-linux-gnu --target-dir target/count32 >&2; then
    export NAOPICK_FRAMES="$frames/m.yuyv $(cat "$frames/box") $frames/f.yuyv"
    collected() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
    per_frame() { echo $(( ($(collected "$1" "$2" 11) - $(collected "$1" "$2" 1)) / 10 )); }
    for t in track blob; do
      n64=$(per_frame target/count32/release/vision-count32 $t)
      n32=$(per_frame target/count32/i586-unknown-linux-gnu/release/vision-count32 $t)
      echo "$t (compare_opencv scene): $n64 instructions x86-64, $n32 instructions 32-bit geode build" \
        "($(echo "scale=2; $n32 / $n64" | bc -l) Geode instructions per x86-64 one; the conversion takes 2)"
    done
  fi
fi
echo "geode: $(pct $cycle) %"
