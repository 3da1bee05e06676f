"""Parameter sweeps (naopick.sweep): grids, records in the `naopick experiment --out` form,
resuming, summaries; the Ray run itself is skipped when ray is not installed."""

import json

import numpy as np
import pytest

import naopick
from naopick import sweeps as S

GRID = {"walk.c_theta": [0.6, 0.8], "grasp.target_offset_px": [[3, 40], [3, -5]]}
RECORD_KEYS = {"trial", "seed", "robot", "robot_seed", "params_hash", "robot_pose", "cube", "cube_yaw",
               "success", "attempts", "failure_reason", "duration_s", "transitions", "control_errors",
               "ticks", "frames", "overruns", "plane_error_deg", "thumb_error_mm", "session",
               "session_trial", "start_temperature_c", "end_temperatures", "interaction_inverse", "fell_in",
               "error"}
"""The fields of a ``naopick experiment --out`` record (``TrialRecord``)."""
KIN = 'physics = "kinematic"\n'
"""The kinematic world's simulator parameters (fast; the default is the rigid-body robot)."""
KIN_FILE = str(naopick.params.asset("sim_kinematic.toml"))
# the sweeps' base: the thesis's own values (the bindings' default is the robot's params.toml)
THESIS = str(naopick.params.asset("params_thesis.toml"))


def test_grid_combinations_and_bad_grids():
    combos = S.combinations(GRID)
    assert combos == [{"walk.c_theta": a, "grasp.target_offset_px": b}
                      for a in (0.6, 0.8) for b in ([3, 40], [3, -5])]
    assert S.combinations([{"walk.c_x": 4.0}, {}]) == [{"walk.c_x": 4.0}, {}]
    with pytest.raises(ValueError, match="unknown parameter 'walk.cx'"):
        S.combinations({"walk.cx": [1.0]})
    with pytest.raises(ValueError, match="shape"):
        S.combinations({"grasp.target_offset_px": [3.0]})
    with pytest.raises(ValueError, match="non-empty list"):
        S.combinations({"walk.c_x": []})
    with pytest.raises(TypeError):
        S.combinations("walk.c_x=1")
    with pytest.raises(TypeError):
        S.combinations([["walk.c_x", 1.0]])
    with pytest.raises(ValueError, match="trials"):
        S.sweep(GRID, 0, 1, "unused")


def _same(rec, t):
    """A sweep record and an experiment's TrialResult of the same trial agree."""
    assert (rec["success"], rec["attempts"], rec["failure_reason"]) == (t.success, t.attempts, t.failure_reason)
    assert rec["duration_s"] == pytest.approx(t.duration_s)


def test_a_combination_is_the_experiment_with_those_parameters_in_sessions(tmp_path):
    # the base parameters with the thesis's own values are the thesis's experiment
    text = S.params_text({"walk.c_theta": 0.8, "grasp.target_offset_px": [3, 40]})
    p = tmp_path / "p.toml"
    p.write_text(text)
    assert naopick.params_hash(str(p)) == naopick.params_hash(THESIS)
    # session 0 of a 2-trial experiment in §5.7's sessions of 5: both trials, on one robot
    recs = S.run_session(text, KIN, 0, 11, 2, "nominal")
    assert [set(r) for r in recs] == [RECORD_KEYS] * 2
    assert [(r["trial"], r["session"], r["session_trial"]) for r in recs] == [(0, 0, 0), (1, 0, 1)]
    assert recs[0]["robot_seed"] == recs[1]["robot_seed"] == naopick.trial_seed(11, 0)
    assert recs[1]["seed"] == naopick.trial_seed(11, 1)
    assert recs[1]["start_temperature_c"] > recs[0]["start_temperature_c"], "trial 1 starts warm"
    ref = naopick.run_experiment(2, 11, params=THESIS, physics="kinematic").trials
    for rec, t in zip(recs, ref):
        _same(rec, t)
    # resumed after trial 0: only trial 1 runs, from trial 0's recorded end temperatures
    assert S.run_session(text, KIN, 0, 11, 2, "nominal", done=[recs[0]]) == [recs[1]]
    # sessions of one trial are independent trials
    alone = S.run_session(text, KIN, 1, 11, 2, "nominal", session_length=1)
    assert len(alone) == 1 and alone[0]["session"] == 1
    _same(alone[0], naopick.run_experiment(2, 11, params=THESIS, session_length=1, physics="kinematic").trials[1])
    # bad input is a ValueError
    for bad in [dict(session=1), dict(session_length=0), dict(rest_s=-1.0), dict(done=[{"trial": 0}]),
                dict(done=[alone[0]])]:
        kw = dict(session=0, seed=11, trials=2, robot="nominal")
        kw.update(bad)
        with pytest.raises(ValueError):
            S.run_session(text, KIN, **kw)
    with pytest.raises(ValueError, match="session_length"):
        S.sweep(GRID, 2, 1, tmp_path / "unused", session_length=0)


def test_wilson_interval():
    assert S.wilson(0, 0) == (0.0, 1.0)
    lo, hi = S.wilson(61, 70)
    assert lo == pytest.approx(0.7734, abs=1e-4) and hi == pytest.approx(0.9309, abs=1e-4)
    # no successes: the upper end is z^2 / (n + z^2)
    assert S.wilson(0, 10) == (0.0, pytest.approx(S.Z95 ** 2 / (10 + S.Z95 ** 2)))
    lo, hi = S.wilson(2, 2)
    assert hi == 1.0 and 0.3 < lo < 0.35


def _fill(out, combos, trials, seed):
    """What a finished sweep leaves: the records, run session by session without Ray."""
    texts = [S.params_text(c) for c in combos]
    lines = []
    for k, text in enumerate(texts):
        for s in range(S.session_count(trials, 5)):
            for rec in S.run_session(text, KIN, s, seed, trials, "nominal"):
                rec["combo"], rec["overrides"] = k, combos[k]
                lines.append(json.dumps(rec))
    return lines


def test_a_finished_sweep_resumes_without_running_anything_and_summarises(tmp_path, monkeypatch):
    grid = [{"grasp.target_offset_px": [3, 40]}, {"grasp.target_offset_px": [3, -5]}]
    out = tmp_path / "sw"
    # write the spec by starting a sweep that must not run (no ray needed: all trials are there)
    lines = _fill(out, S.combinations(grid), 2, 5)
    out.mkdir()
    (out / "trials.jsonl").write_text("\n".join(lines) + "\n" + lines[0][:40])  # + a cut-off line
    import builtins
    real_import = builtins.__import__

    def no_ray(name, *a, **k):
        if name == "ray":
            raise AssertionError("a finished sweep must not start Ray")
        return real_import(name, *a, **k)
    monkeypatch.setattr(builtins, "__import__", no_ray)
    res = S.sweep(grid, 2, 5, out, sim_params=KIN_FILE)
    monkeypatch.undo()
    assert res.complete and len(res.records) == 4
    assert (out / "trials.jsonl").read_text().count("\n") == 4, "the cut-off line is dropped"
    for row, k in zip(res.rows, range(2)):
        recs = [json.loads(x) for x in lines if json.loads(x)["combo"] == k]
        assert row["trials"] == 2 and row["successes"] == sum(r["success"] for r in recs)
        assert row["ci95"] == S.wilson(row["successes"], 2)
    table = res.table()
    assert "grasp.target_offset_px=[3,40]" in table and "95% CI" in table
    png = res.plot(tmp_path / "sweep.png")
    import matplotlib.image
    img = matplotlib.image.imread(str(png))[..., :3]
    assert img.std() > 0.05 and (np.abs(img - [0x45 / 255, 0x75 / 255, 0xb4 / 255]).sum(axis=2) < 0.03).sum() > 500
    # another sweep into the same folder is refused: more trials, or another protocol
    with pytest.raises(ValueError, match="holds another sweep"):
        S.sweep(grid, 3, 5, out, sim_params=KIN_FILE)
    with pytest.raises(ValueError, match="sessions of 1"):
        S.sweep(grid, 2, 5, out, session_length=1, sim_params=KIN_FILE)


def test_sweep_on_a_local_ray_cluster_streams_and_resumes(tmp_path):
    ray = pytest.importorskip("ray", reason="ray is not installed (pip install 'naopick[cluster]')")
    out = tmp_path / "sw"
    seen = []
    res = S.sweep(GRID, 2, 11, out, num_cpus=2, progress=lambda d, n: seen.append((d, n)), sim_params=KIN_FILE)
    assert not ray.is_initialized(), "the local cluster the sweep started is shut down"
    assert res.complete and len(res.records) == 8 and seen[-1] == (8, 8)
    lines = (out / "trials.jsonl").read_text().splitlines()
    assert len(lines) == 8
    for line in lines:
        rec = json.loads(line)
        assert set(rec) == RECORD_KEYS | {"combo", "overrides"}
        assert rec["overrides"] == res.combos[rec["combo"]]
    # §5.7's protocol: each combination's two trials are one session on one robot, warming
    for k in range(4):
        mine = sorted((r for r in res.records if r["combo"] == k), key=lambda r: r["trial"])
        assert [(r["session"], r["session_trial"]) for r in mine] == [(0, 0), (0, 1)]
        assert mine[1]["robot_seed"] == mine[0]["robot_seed"]
        assert mine[1]["start_temperature_c"] > mine[0]["start_temperature_c"]
    # the thesis's own values (c_theta 0.8, offset (3, 40)) are the thesis's experiment, in sessions
    k = res.combos.index({"walk.c_theta": 0.8, "grasp.target_offset_px": [3, 40]})
    ref = naopick.run_experiment(2, 11, params=THESIS, physics="kinematic").trials
    mine = sorted((r for r in res.records if r["combo"] == k), key=lambda r: r["trial"])
    for rec, t in zip(mine, ref):
        _same(rec, t)
    # interrupted: three trials lost (a session's lines come together, so the last session
    # written is lost and the one before loses its second trial), one cut off mid-line; the
    # rerun runs only those three, the cut session from its first trial's recorded temperatures
    (out / "trials.jsonl").write_text("\n".join(lines[:5]) + "\n" + lines[5][:30])
    kept = [json.loads(x) for x in lines[:5]]
    assert any(r["session_trial"] == 0 and not any(o["combo"] == r["combo"] and o["trial"] == 1 for o in kept)
               for r in kept), "a session cut after its first trial"
    seen.clear()
    again = S.sweep(GRID, 2, 11, out, num_cpus=2, progress=lambda d, n: seen.append((d, n)), sim_params=KIN_FILE)
    assert [d for d, _ in seen] == [6, 7, 8]
    key = lambda r: (r["combo"], r["trial"], r["success"], r["attempts"], r["duration_s"],  # noqa: E731
                     r["start_temperature_c"], json.dumps(r["end_temperatures"]))
    assert sorted(map(key, again.records)) == sorted(map(key, res.records))


def test_without_ray_a_sweep_that_has_work_says_what_to_install(tmp_path, monkeypatch):
    import builtins
    real_import = builtins.__import__

    def no_ray(name, *a, **k):
        if name == "ray":
            raise ImportError("No module named 'ray'")
        return real_import(name, *a, **k)
    monkeypatch.setattr(builtins, "__import__", no_ray)
    with pytest.raises(ImportError, match=r"naopick\[cluster\]"):
        S.sweep({"walk.c_x": [5.0]}, 1, 3, tmp_path / "sw")


def test_written_parameters_keep_an_infinite_bound_and_refuse_nan(tmp_path):
    # head.max_step = inf (params.toml: no fixed bound on the head's step) is written as TOML's
    # inf; NaN is refused
    p = naopick.params.write_params({"head.max_step": float("inf")}, tmp_path / "p.toml")
    assert "max_step = inf" in p.read_text()
    with pytest.raises(ValueError, match="numbers"):
        naopick.params.write_params({"head.max_step": float("nan")}, tmp_path / "q.toml")


def test_the_default_parameters_are_the_robots_file_not_the_thesiss():
    # no params: assets/params.toml (the thesis's values but five, marked CHANGED in the file)
    robot = str(naopick.params.asset("params.toml"))
    assert naopick.params_hash() == naopick.params_hash(robot) != naopick.params_hash(THESIS)
    changed = {k for k, v in naopick.params.defaults(robot).items() if naopick.params.defaults(THESIS)[k] != v}
    assert changed == {"grasp.target_offset_px", "grasp.start_xy", "grasp.raise_after_close",
                       "hand_check.min_hand_opening", "machine.max_bow_temperature"}
