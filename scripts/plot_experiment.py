"""Runs the seeded pick-up experiment and draws it: where the cubes started relative to the
robot and how each trial ended, the outcome counts next to the thesis's Table 5.3/5.4, and the
trial durations.

    .venv/bin/python scripts/plot_experiment.py --trials 50 --seed 2012 \
        --params assets/params_sim.toml --out experiment.png

(./scripts/test.sh makes the .venv with naopick and matplotlib.)
"""

import argparse
import math
import sys
from collections import Counter

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import naopick  # noqa: E402

# Table 5.3/5.4 of the thesis (after tuning): 44 of 50, on attempts 1/2/3 = 36/7/1.
THESIS = {"attempt 1": 36, "attempt 2": 7, "attempt 3": 1, "failed": 6}


def cube_in_robot_frame(seed, robot):
    """The cube's start (x forward, y left) in the robot's start Nao frame, m."""
    sim = naopick.Simulation(seed=seed, robot=robot)
    x, y, th = sim.robot_pose
    cx, cy, _ = sim.cubes[0]
    dx, dy = cx - x, cy - y
    return math.cos(th) * dx + math.sin(th) * dy, -math.sin(th) * dx + math.cos(th) * dy


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--trials", type=int, default=50)
    ap.add_argument("--seed", type=int, default=2012)
    ap.add_argument("--robot", default="nominal", choices=["nominal", "another"])
    ap.add_argument("--params", default=None, help="control parameters (TOML); default: the thesis's")
    ap.add_argument("--physics", default=None, choices=["kinematic", "dynamic"],
                    help="the robot's physics; default: the simulator parameters' (the rigid-body robot)")
    ap.add_argument("--sim-params", default=None, help="simulator parameters (TOML); default: assets/sim.toml's")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out", default="experiment.png")
    args = ap.parse_args(argv)
    if args.trials < 1:
        ap.error("--trials must be >= 1")

    result = naopick.run_experiment(args.trials, args.seed, args.robot, args.threads, args.params,
                                    sim_params=args.sim_params, physics=args.physics)
    trials = result.trials
    starts = [cube_in_robot_frame(naopick.trial_seed(args.seed, i), args.robot) for i in range(len(trials))]
    print(result.table())

    fig, (ax_map, ax_bar, ax_time) = plt.subplots(1, 3, figsize=(16, 5.2))
    fig.suptitle(f"naopick experiment: {args.trials} trials, seed {args.seed}, robot {args.robot}, "
                 f"params {args.params or 'thesis'}, {args.physics or 'default'} physics — {result.success_rate:.0%} picked up")

    # where the cubes started, and how each trial ended
    greens = {1: "#1a9850", 2: "#91cf60", 3: "#d9ef8b"}
    reasons = sorted({t.failure_reason for t in trials if not t.success})
    marks = dict(zip(reasons, ["x", "s", "^", "v", "D", "P", "*"] * 3))
    for attempt, colour in greens.items():
        pts = [p for p, t in zip(starts, trials) if t.success and t.attempts == attempt]
        if pts:
            ax_map.scatter([-p[1] for p in pts], [p[0] for p in pts], c=colour, edgecolors="k", s=60, label=f"picked up, attempt {attempt}")
    for reason in reasons:
        pts = [p for p, t in zip(starts, trials) if not t.success and t.failure_reason == reason]
        ax_map.scatter([-p[1] for p in pts], [p[0] for p in pts], c="#d73027", marker=marks[reason], s=60, label=f"failed: {reason}")
    ax_map.scatter([0], [0], c="k", marker=(3, 0, 0), s=200, label="robot (facing up)")
    ax_map.set_xlabel("right of the robot, m")
    ax_map.set_ylabel("ahead of the robot, m")
    ax_map.set_aspect("equal")
    ax_map.grid(alpha=0.3)
    ax_map.set_title("cube start in the robot's start frame")
    ax_map.legend(fontsize=7, loc="best")

    # outcome counts next to the thesis (scaled to the same number of trials)
    counts = Counter("failed" if not t.success else f"attempt {t.attempts}" for t in trials)
    labels = list(THESIS)
    scale = len(trials) / 50
    xs = range(len(labels))
    ax_bar.bar([x - 0.2 for x in xs], [counts.get(k, 0) for k in labels], 0.4, label="simulated", color="#4575b4")
    ax_bar.bar([x + 0.2 for x in xs], [THESIS[k] * scale for k in labels], 0.4, label="thesis Table 5.3/5.4", color="#bbbbbb")
    ax_bar.set_xticks(list(xs), labels)
    ax_bar.set_ylabel("trials")
    ax_bar.set_title("outcome")
    ax_bar.legend()
    failed = Counter(t.failure_reason for t in trials if not t.success)
    if failed:
        ax_bar.text(0.02, 0.97, "\n".join(f"{n} × {r}" for r, n in failed.most_common()), transform=ax_bar.transAxes,
                    va="top", fontsize=8, family="monospace")

    # durations
    ok = [t.duration_s for t in trials if t.success]
    bad = [t.duration_s for t in trials if not t.success]
    every = ok + bad
    lo, hi = min(every), max(every)
    bins = [lo + (hi - lo + 1e-9) * k / 15 for k in range(16)]  # shared by both histograms
    if ok:
        ax_time.hist(ok, bins=bins, alpha=0.7, label="picked up", color="#1a9850")
    if bad:
        ax_time.hist(bad, bins=bins, alpha=0.7, label="failed", color="#d73027")
    ax_time.set_xlabel("simulated duration, s")
    ax_time.set_ylabel("trials")
    ax_time.set_title("trial duration")
    ax_time.legend()

    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
