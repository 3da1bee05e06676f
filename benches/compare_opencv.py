"""Times naopick's Tracker.track() against the equivalent single-threaded OpenCV chain
(cvtColor x2 + calcBackProject + threshold + connectedComponentsWithStats) and against a copy
of the frame (the memory floor), in one run, interleaved round by round so the machine's
noise hits all three alike. Prints medians and the median of the per-round ratios.

    .venv/bin/python benches/compare_opencv.py
"""

import os
import sys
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


def interleaved_medians(fns, rounds=100, inner=5):
    """Median seconds per call of each function, measured in interleaved rounds (each round
    times every function for `inner` calls), so machine noise hits all of them alike; and,
    for each function, the median over rounds of its time divided by the first one's."""
    times = [[] for _ in fns]
    for _ in range(rounds):
        for k, fn in enumerate(fns):
            t = time.perf_counter()
            for _ in range(inner):
                fn()
            times[k].append((time.perf_counter() - t) / inner)
    med = [float(np.median(t)) for t in times]
    ratios = [float(np.median(np.array(times[0]) / np.array(t))) for t in times]
    return med, ratios


def main():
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
    (t_cv, t_track_py, t_copy), (_, r_py, r_copy) = interleaved_medians(
        [opencv_chain, lambda: tracker.track(frame), lambda: np.copyto(buf, frame)]
    )
    t_track = tracker.time_track(frame, 300)
    print(f"frame copy (memory floor)      {t_copy * 1e6:9.1f} us")
    print(f"OpenCV chain (1 thread)        {t_cv * 1e6:9.1f} us")
    print(f"naopick track() via Python     {t_track_py * 1e6:9.1f} us   ({r_py:5.1f}x faster than OpenCV, median of per-round ratios)")
    print(f"naopick track() in Rust        {t_track * 1e6:9.1f} us   ({t_cv / t_track:5.1f}x faster than OpenCV, {t_track / t_copy:5.1f}x the copy)")


if __name__ == "__main__":
    main()
