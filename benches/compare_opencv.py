"""Times naopick's Tracker.track() against the equivalent single-threaded OpenCV chain
(cvtColor x2 + calcBackProject + threshold + connectedComponentsWithStats) and against a copy
of the frame (the memory floor), in one run, interleaved round by round so the machine's
noise hits all alike. Prints medians and the median of the per-round ratios.

In the same rounds it times `track()` natively in two builds of benches/track32 (built here
with cargo if missing): the x86-64 build (the first pass's 64-bit SWAR indices) and the
32-bit scalar build the Nao's Geode LX would run (i586-unknown-linux-gnu with
-C target-cpu=geode: no SSE/SSE2, x87, no cmov; `two_cells_32`), run on this host. Both track
the same frame with the same model and must find the binding's blob. The 32-bit build is
skipped (with a note) without `rustup target add i586-unknown-linux-gnu` and a 32-bit libc.

    .venv/bin/python benches/compare_opencv.py [--rounds N] [--runs K]

`--rounds N` (default 100) interleaved rounds per run; `--runs K` (default 1) repeats the whole
measurement K times in one invocation (the binaries built once) and ends with one summary line
per run: the load average, the OpenCV median, and the 32-bit build's interleaved median with
the median and the lower quartile of its per-round ratios, and its warm time and ratio. The
per-round ratio (OpenCV's time over the build's, both from the same round) is what is robust
to the host's noise: a slow phase of the machine slows both. The comparison itself (the
frame, the model, the OpenCV chain, 5 calls a round) is the same whatever N and K.
"""

import argparse

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# single-threaded everything: no BLAS worker threads spinning on the other core
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests" / "python"))
import naopick  # noqa: E402
from scenes import scene  # noqa: E402

cv2.setNumThreads(1)


REPO = Path(__file__).resolve().parent.parent
TRACK32 = REPO / "benches" / "track32" / "Cargo.toml"
TARGET_DIR = REPO / "target" / "track32"


def timed(fn):
    """A measure: seconds per call of `fn` over `inner` calls, by this process's clock."""

    def measure(inner):
        t = time.perf_counter()
        for _ in range(inner):
            fn()
        return (time.perf_counter() - t) / inner

    return measure


def interleaved_medians(measures, rounds=100, inner=5):
    """Median seconds per call of each measure (`measure(inner)` returns seconds per call),
    measured in interleaved rounds (each round runs every measure once), so machine noise hits
    all of them alike; and, for each, the median and the lower quartile over rounds of the
    first one's time divided by its own."""
    times = [[] for _ in measures]
    for _ in range(rounds):
        for k, measure in enumerate(measures):
            times[k].append(measure(inner))
    med = [float(np.median(t)) for t in times]
    per_round = [np.array(times[0]) / np.array(t) for t in times]
    ratios = [float(np.median(r)) for r in per_round]
    lower = [float(np.percentile(r, 25)) for r in per_round]
    return med, ratios, lower


def native_build(geode):
    """Builds benches/track32 (x86-64, or i586 for the Geode); the binary, or None with the
    reason printed."""
    cmd = ["cargo", "build", "--release", "--quiet", "--manifest-path", str(TRACK32), "--target-dir", str(TARGET_DIR)]
    env = dict(os.environ)
    exe = TARGET_DIR / "release" / "track-time"
    if geode:
        cmd += ["--target", "i586-unknown-linux-gnu"]
        env["RUSTFLAGS"] = "-C target-cpu=geode"
        exe = TARGET_DIR / "i586-unknown-linux-gnu" / "release" / "track-time"
    r = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        print(f"note: benches/track32 {'i586' if geode else 'x86-64'} build failed, skipped:\n{r.stderr[-600:]}")
        return None
    return exe


def native_measure(exe, model_frame, rect, frame, workdir, expected_area):
    """A measure served by a running benches/track32 binary: it times `inner` calls of
    `track()` itself. Checks its blob's area against the binding's."""
    (workdir / "model.yuyv").write_bytes(model_frame.tobytes())
    (workdir / "frame.yuyv").write_bytes(frame.tobytes())
    args = [str(exe), str(workdir / "model.yuyv"), *map(str, rect), str(workdir / "frame.yuyv")]
    p = subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    header = p.stdout.readline().split()
    area, bits = int(header[1]), int(header[3])
    if area != expected_area:
        raise SystemExit(f"{exe}: tracked area {area}, the binding's {expected_area}")

    def measure(inner, warm=False):
        p.stdin.write(f"{'warm ' if warm else ''}{inner}\n")
        p.stdin.flush()
        return float(p.stdout.readline())

    return measure, bits, p


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=100, help="interleaved rounds per run (default 100)")
    parser.add_argument("--runs", type=int, default=1, help="whole measurements in one invocation (default 1)")
    args = parser.parse_args()
    if args.rounds < 1 or args.runs < 1:
        parser.error("--rounds and --runs must be at least 1")
    frame0, rects = scene(7, 2)
    frame = scene(1007, 2)[0]
    tracker = naopick.Tracker.from_patch(frame0, rects[0])
    hsv0 = cv2.cvtColor(cv2.cvtColor(frame0.reshape(240, 320, 2), cv2.COLOR_YUV2RGB_YUYV), cv2.COLOR_RGB2HSV)
    x, y, w, h = rects[0]
    patch = hsv0[y:y + h, x:x + w]
    hh = cv2.normalize(cv2.calcHist([patch], [0], None, [32], [0, 180]), None, 0, 255, cv2.NORM_MINMAX)
    hs = cv2.normalize(cv2.calcHist([patch], [1], None, [32], [0, 256]), None, 0, 255, cv2.NORM_MINMAX)
    yuyv = frame.reshape(240, 320, 2)

    def opencv_chain():
        hsv = cv2.cvtColor(cv2.cvtColor(yuyv, cv2.COLOR_YUV2RGB_YUYV), cv2.COLOR_RGB2HSV)
        bh = cv2.calcBackProject([hsv], [0], hh, [0, 180], 1)
        bs = cv2.calcBackProject([hsv], [1], hs, [0, 256], 1)
        bp = cv2.multiply(bh, bs, scale=1 / 255)
        _, mask = cv2.threshold(bp, int(bp.max()) - 1, 255, cv2.THRESH_BINARY)
        return cv2.connectedComponentsWithStats(mask, connectivity=8)

    buf = np.empty_like(frame)
    expected = tracker.track(frame)
    expected_area = expected.area if expected is not None else 0
    measures = [timed(opencv_chain), timed(lambda: tracker.track(frame)), timed(lambda: np.copyto(buf, frame))]
    natives = []
    summary = []
    with tempfile.TemporaryDirectory() as tmp:
        for geode in (False, True):
            exe = native_build(geode)
            if exe is not None:
                measure, bits, proc = native_measure(exe, frame0, rects[0], frame, Path(tmp), expected_area)
                natives.append((bits, proc, measure))
        for run in range(args.runs):
            load = os.getloadavg()[0]
            med, ratios, lower = interleaved_medians(measures + [m for _, _, m in natives], rounds=args.rounds)
            warm = [measure(300, warm=True) for _, _, measure in natives]
            t_cv, t_track_py, t_copy = med[:3]
            t_track = tracker.time_track(frame, 300)
            if args.runs > 1:
                print(f"-- run {run + 1} of {args.runs}, load average {load:.1f}, {args.rounds} rounds")
            print(f"frame copy (memory floor)      {t_copy * 1e6:9.1f} us")
            print(f"OpenCV chain (1 thread)        {t_cv * 1e6:9.1f} us")
            print(f"naopick track() via Python     {t_track_py * 1e6:9.1f} us   ({ratios[1]:5.1f}x faster than OpenCV, median of per-round ratios)")
            print(f"naopick track() in Rust        {t_track * 1e6:9.1f} us   ({t_cv / t_track:5.1f}x faster than OpenCV, {t_track / t_copy:5.1f}x the copy)")
            for k, (bits, _, _) in enumerate(natives):
                label = "x86-64 build (64-bit SWAR)" if bits == 64 else "32-bit geode build (scalar)"
                t = med[3 + k]
                print(f"track() native, {label}, interleaved {t * 1e6:7.1f} us   ({ratios[3 + k]:5.1f}x faster than OpenCV, median of per-round ratios; lower quartile {lower[3 + k]:5.1f}x)")
                print(f"track() native, {label}, warm        {warm[k] * 1e6:7.1f} us   ({t_cv / warm[k]:5.1f}x faster than OpenCV)")
                if bits == 32:
                    summary.append(f"run {run + 1}: load {load:4.1f}, OpenCV {t_cv * 1e6:7.1f} us, 32-bit interleaved {t * 1e6:5.1f} us "
                                   f"({ratios[3 + k]:4.1f}x, lower quartile {lower[3 + k]:4.1f}x), warm {warm[k] * 1e6:5.1f} us ({t_cv / warm[k]:4.1f}x)")
            if len(natives) == 2:
                print(f"32-bit / 64-bit time: interleaved {med[4] / med[3]:.2f}, warm {warm[1] / warm[0]:.2f}")
        for _, proc, _ in natives:
            proc.stdin.close()
            proc.wait()
    if args.runs > 1 and summary:
        print("summary (32-bit geode build against the OpenCV chain):")
        for line in summary:
            print("  " + line)


if __name__ == "__main__":
    main()
