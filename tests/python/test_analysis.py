"""The analysis tools: recorded trials in numpy (read_mcap) and the thesis's figures."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import naopick

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / "trial.mcap"
    sim = naopick.Simulation(11, robot_pose=(0.0, 0.0, 0.0), cube=(0.5, 0.0), physics="kinematic")
    result = sim.run_trial(mcap=str(path), time_limit=12.0)
    return path, result


def test_read_mcap_frames_transforms_signals_and_events(recorded):
    path, result = recorded
    rec = naopick.read_mcap(path)
    # camera frames: 5 Hz YUYV, the first at the first control cycle
    n = len(rec.frames)
    assert rec.frames.shape == (n, 240, 640) and rec.frames.dtype == np.uint8
    assert rec.frame_times.shape == (n,) and rec.frame_times.dtype == np.float64
    assert n == pytest.approx(result.duration_s / 0.2, abs=2)
    assert np.all(np.diff(rec.frame_times) == pytest.approx(0.2, abs=0.04))
    assert rec.frames.reshape(n, -1).std(axis=1).min() > 5, "frames hold the rendered room, not zeros"
    # the cube is in the first frame, where the search found it
    blob = naopick.find_saturated_blob(rec.frames[0], 120, 50)
    assert blob is not None or result.transitions[0][0] > rec.frame_times[0]
    # transforms: one /tf a control cycle, rigid poses in the room
    m = len(rec.tf_times)
    assert m > n and np.all(np.diff(rec.tf_times) >= 0)
    for name in ("torso", "CameraBottom_frame", "r_thumb_tip", "nao_floor", "cube0"):
        a = rec.transforms[name]
        assert a.shape == (m, 4, 4) and not np.isnan(a).any()
        r = a[:, :3, :3]
        assert np.allclose(np.einsum("nji,njk->nik", r, r), np.eye(3), atol=1e-6)
        assert rec.frame_transforms[name].shape == (n, 4, 4)
    # the torso stands ~0.3 m above the floor; the cube starts where it was put
    assert 0.2 < rec.transforms["torso"][0, 2, 3] < 0.45
    assert rec.transforms["cube0"][0, :2, 3] == pytest.approx([0.5, 0.0], abs=1e-3)
    # signals: one /state a cycle, the state names and the numeric series
    assert rec.state_times.shape == rec.state.shape == (m,)
    assert rec.state[0] == "Search"
    for key in ("attempt", "servo_error_px", "temperature_c", "cube_x", "head_yaw", "head_pitch",
                "walk_vx", "walk_vy", "walk_vtheta", "odometry.x", "odometry.y", "odometry.theta",
                "cube_estimate.x", "cube_estimate.y"):
        assert rec.signals[key].shape == (m,) and rec.signals[key].dtype == np.float64
    # the commanded walk: within its normalized range, and the robot walked towards the cube
    for key in ("walk_vx", "walk_vy", "walk_vtheta"):
        assert np.all(np.abs(rec.signals[key]) <= 1.0)
    assert rec.signals["walk_vx"].max() > 0.1
    # the tracked blob's box: inside the 320x240 image wherever vision found one
    bx, bw = rec.signals["blob.x"], rec.signals["blob.w"]
    found = ~np.isnan(bx)
    assert found.any()
    assert np.all(bx[found] + bw[found] <= 320) and np.all(rec.signals["blob.area"][found] > 0)
    assert set(np.unique(rec.signals["attempt"])) <= {1.0, 2.0, 3.0}
    # events: the transitions are the trial's, in order, and the final state is its last
    assert [(e["from"], e["to"]) for e in rec.transitions] == [(f, t) for _, f, t, _ in result.transitions]
    assert rec.final_state == result.transitions[-1][2]
    assert all(e["kind"] in ("contact", "grasp_check", "fell") for e in rec.events)


def test_head_angles_from_the_frames_are_the_joint_angles(tmp_path):
    # a robot exactly its model: a drawn robot's camera mounting error would enter the angles
    exact = tmp_path / "exact.toml"
    exact.write_text("[variation]\nenabled = false\n")
    sim = naopick.Simulation(3, robot_pose=(0.0, 0.0, 0.0), cube=[], sim_params=str(exact), physics="kinematic")
    for yaw, pitch in [(0.0, 0.0), (0.6, -0.3), (-1.0, 0.4)]:
        sim.set_head(yaw, pitch)
        sim.step(1.5)
        torso = np.asarray(sim.frame_in_room("torso"))[None]
        cam = np.asarray(sim.frame_in_room("CameraBottom_frame"))[None]
        y, p = naopick.recording.head_angles(torso, cam)
        q = sim.joint_angles
        assert y[0] == pytest.approx(q["HeadYaw"], abs=1e-6)
        assert p[0] == pytest.approx(q["HeadPitch"], abs=1e-6)


def test_read_mcap_rejects_what_is_not_a_recording(tmp_path):
    with pytest.raises(FileNotFoundError):
        naopick.read_mcap(tmp_path / "missing.mcap")
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file at all" * 10)
    with pytest.raises(ValueError, match="not a naopick trial recording"):
        naopick.read_mcap(bad)


def test_foxglove_layout_names_the_recorded_topics():
    layout = json.loads((ROOT / "docs" / "foxglove_layout.json").read_text())
    text = json.dumps(layout["configById"])
    for topic in ("/camera/bottom", "/tf", "/state.state", "/state.servo_error_px", "/events", "/sim/events",
                  "/state.odometry.x", "/state.cube_estimate.x"):
        assert topic in text
    # every panel the mosaic names is configured
    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])
    assert set(leaves(layout["layout"])) == set(layout["configById"])


def _png_pixels(path):
    import matplotlib.image

    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return (matplotlib.image.imread(str(path))[..., :3] * 255).round().astype(int)


def _count(img, hex_colour, tol=40):
    rgb = np.array([int(hex_colour[k:k + 2], 16) for k in (1, 3, 5)])
    return int((np.abs(img - rgb).sum(axis=2) <= tol).sum())


def test_figures_script_draws_every_figure(tmp_path):
    from naopick.figures import FIGURES
    from naopick.figures.__main__ import main

    assert main(["--out", str(tmp_path), "--trials", "1", "--seed", "2012", "--physics", "kinematic"]) == 0
    for name in FIGURES:
        img = _png_pixels(tmp_path / f"{name}.png")
        drawn = (np.abs(img - 255).sum(axis=2) > 30).sum()
        assert drawn > 0.01 * img.shape[0] * img.shape[1], f"{name}: almost blank"
        assert img.std() > 10, f"{name}: no contrast"
    red, blue = "#d62728", "#1f77b4"  # matplotlib's tab:red, tab:blue
    img = _png_pixels(tmp_path / "fig3_5.png")
    assert _count(img, red) > 100 and _count(img, blue) > 100, "virtual (red) and true (blue) thumbs"
    img = _png_pixels(tmp_path / "fig3_6.png")
    for robot, colour in ((2, "#ff7f0e"), (3, "#2ca02c"), (5, "#9467bd"), (8, "#7f7f7f")):  # tab10
        assert _count(img, colour, 20) > 50, f"robot {robot}'s errors are drawn in Fig. 3.6"
    img = _png_pixels(tmp_path / "fig4_7.png")
    assert _count(img, red) > 300 and _count(img, blue) > 300, "object (red) and target (blue) lines"
    img = _png_pixels(tmp_path / "fig4_9.png")
    assert _count(img, "#2ca02c") > 300, "the p2 walk (green) is drawn"
    img = _png_pixels(tmp_path / "fig4_10.png")
    assert _count(img, red) > 300 and _count(img, blue) > 100, "head positions and cubes"
    purple, cyan = "#9467bd", "#17becf"  # tab:purple, tab:cyan: the robot's estimate
    assert _count(img, purple) > 100, "the estimated path (walk odometry) is drawn"
    assert _count(img, cyan) > 20, "the controller's cube estimates are drawn"
    img = _png_pixels(tmp_path / "fig5_2.png")
    assert _count(img, red) + _count(img, blue) > 100, "bow-down positions are drawn"
    for name in ("table5_1", "table5_2", "table5_3", "table5_4"):
        assert _count(_png_pixels(tmp_path / f"{name}.png"), "#dbe6f4", 6) > 2000, f"{name}: the simulated column"
    with pytest.raises(SystemExit):
        main(["--out", str(tmp_path), "--trials", "0"])


def test_figures_script_draws_only_the_figures_asked_for(tmp_path):
    from naopick.figures import make_figures
    from naopick.figures.__main__ import main

    assert main(["--out", str(tmp_path), "--only", "fig4_8", "--physics", "kinematic"]) == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig4_8.png"]
    for bad in ("fig9_9", "", "fig4_8,nope"):
        with pytest.raises(SystemExit):
            main(["--out", str(tmp_path), "--only", bad])
    with pytest.raises(ValueError, match="only"):
        make_figures(tmp_path, only=["table9"])


def test_fig4_10_refuses_a_recording_without_the_estimate(recorded, tmp_path):
    from naopick.figures import draw, runs

    rec = naopick.read_mcap(recorded[0], frames=False)
    trial = runs.Trial(11, recorded[1], rec)
    draw.fig4_10([trial], tmp_path / "ok.png")
    for key in runs.ESTIMATE_SIGNALS:
        del rec.signals[key]
        with pytest.raises(ValueError, match="no controller estimate"):
            draw.fig4_10([trial], tmp_path / "no.png")


def test_the_recorded_estimates_are_the_robots_not_the_truth(recorded):
    from naopick.figures import runs

    rec = naopick.read_mcap(recorded[0], frames=False)
    seg = runs.walk_segment(rec)
    assert seg is not None, "the trial walks"
    p = runs.walk_paths(rec, seg)
    # the odometry starts at the true pose and follows the walk, but slip makes it differ
    walked = np.linalg.norm(p.true_nao[-1] - p.true_nao[0])
    assert walked > 0.05
    off = np.linalg.norm(p.estimated_nao - p.true_nao, axis=1)
    assert off[0] < 1e-9 and 1e-4 < off[-1] < 0.3 * walked, (off[-1], walked)
    # the controller sees the cube in most walk frames, within a few cm of where it is
    ok = ~np.isnan(p.estimated_cube).any(axis=1)
    assert ok.mean() > 0.5
    err = np.linalg.norm(p.estimated_cube[ok] - p.true_cube, axis=1)
    assert np.median(err) < 0.08 and err.min() > 0.0, np.median(err)
    # outside Walk and FinePosition there is no cube estimate
    search = rec.state == "Search"
    assert search.any() and np.isnan(rec.signals["cube_estimate.x"][search]).all()


def test_figures_attempts_come_from_the_recorded_grasps():
    from naopick.figures import runs

    trials = runs.record_experiment(1, 2012, params=str(naopick.params.asset("params_sim.toml")), physics="kinematic")
    # the recorded trial is the experiment's trial (same seed, same set-up)
    ref = naopick.run_experiment(1, 2012, params=str(naopick.params.asset("params_sim.toml")), physics="kinematic").trials
    assert [(t.result.success, t.result.attempts) for t in trials] == [(r.success, r.attempts) for r in ref]
    att = runs.attempts(trials)
    assert len(att) == sum(t.result.attempts for t in trials if t.result.attempts and
                           any(e["to"] == "BowDown" for e in t.rec.transitions))
    for a in att:
        # the cube lies where fine positioning put it: near p_o, ahead and slightly right
        assert 0.2 < a.p_up[0] < 0.5 and -0.2 < a.p_up[1] < 0.1
    assert any(a.caught for a in att) == any(t.result.success for t in trials)


def test_head_tracking_brings_the_cube_to_the_target_pixel():
    from naopick.figures import runs

    run = runs.head_tracking(2012, seconds=2.0, physics="kinematic")
    assert len(run.t) >= 25, "15 frames a second"
    start = np.hypot(*(run.px[0] - run.target))
    end = np.hypot(*(run.px[-5:] - run.target).T).max()
    assert start > 50 and end < 6, (start, end)


def test_the_package_carries_every_asset():
    # python/naopick/assets links each file of assets/ so that the wheel carries it
    bundled = ROOT / "python" / "naopick" / "assets"
    for f in sorted((ROOT / "assets").iterdir()):
        if f.is_file():
            assert (bundled / f.name).resolve() == f.resolve(), f"{f.name} is not linked into the package"
            # the imported package's copy (the installed wheel's, under scripts/test.sh)
            assert naopick.asset(f.name).read_bytes() == f.read_bytes(), f"{f.name} differs in the package"
    p = naopick.asset("params_sim.toml")
    assert p.is_file() and "extends" in p.read_text()
    assert naopick.run_experiment(1, 11, params=p, physics="kinematic").trials[0].duration_s > 0
    with pytest.raises(FileNotFoundError):
        naopick.asset("no_such_file.toml")


def test_virtual_thumb_is_off_by_the_encoders_only():
    from naopick.figures import runs

    nominal = runs.virtual_thumb(2012, robot="nominal", physics="kinematic")
    another = runs.virtual_thumb(2012, robot="another", physics="kinematic")
    assert len(nominal.true_xy) >= 12, "most of the grid is reachable"
    err = lambda r: np.hypot(*(r.virtual_xy - r.true_xy).T)  # noqa: E731
    # the nominal robot's encoders only add noise; another robot's offsets add a bias
    assert np.median(err(nominal)) < 0.004
    assert np.median(err(another)) > np.median(err(nominal)) and err(another).max() < 0.03


def test_virtual_thumb_over_several_robots():
    from naopick.figures import runs

    thumbs = runs.virtual_thumbs(2012, robots=3, physics="kinematic")
    assert [t.seed for t in thumbs] == [naopick.trial_seed(2012, k) for k in range(3)]
    assert all(len(t.true_xy) >= 12 for t in thumbs), "most of the grid is reachable on each robot"
    bias = np.array([t.error_mm.mean(axis=0) for t in thumbs])
    # each robot, drawn with the variation, has its own systematic offset (§3.3.2)...
    assert np.ptp(bias, axis=0).max() > 1.0, bias
    # ...of the size its joint offsets, links and thumb give, not a blunder
    assert all(np.hypot(*t.error_mm.T).max() < 15 for t in thumbs)
    with pytest.raises(ValueError):
        runs.virtual_thumbs(2012, robots=0)


def test_move_hand_and_sensed_frames_check_their_input():
    sim = naopick.Simulation(1, robot_pose=(0.0, 0.0, 0.0), cube=[], physics="kinematic")
    naopick.move_hand(sim, (0.15, -0.1, 0.0))
    sim.step(1.5)
    s = naopick.sensed_frames(sim)
    assert s["hand_target_reachable"] and np.asarray(s["torso_from_hand"]).shape == (4, 4)
    # the kinematic world's one joint temperature, at its start temperature after 1.5 s standing
    assert 25.0 < s["max_joint_temperature"] < 40.0 and s["right_hand_opening"] == pytest.approx(1.0, abs=0.05)
    tip = np.asarray(s["torso_from_hand"]) @ np.array([0.00295, -0.00305, -0.04205, 1.0])
    assert tip[:3] == pytest.approx([0.15, -0.1, 0.0], abs=0.03)
    naopick.move_hand(sim, (0.6, -0.1, 0.0))  # out of the arm's reach
    assert not naopick.sensed_frames(sim)["hand_target_reachable"]
    with pytest.raises(ValueError):
        naopick.move_hand(sim, (float("nan"), 0.0, 0.0))
    with pytest.raises(ValueError):
        naopick.move_hand(sim, (5.0, 0.0, 0.0))


def test_read_mcap_takes_every_numeric_state_field(tmp_path):
    # a recording whose /state carries more signals (nested, arrays, nulls) than today's
    from mcap.writer import Writer

    path = tmp_path / "synthetic.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        sid = w.register_schema("naopick.State", "jsonschema", b"{}")
        cid = w.register_channel("/state", "json", sid)
        for k in range(3):
            msg = {"t": k * 0.1, "state": "Walk", "attempt": 1, "walk_cmd": {"vx": 0.5 * k, "vtheta": None},
                   "blob": [10 + k, 20, 30, 40], "label": "ignored"}
            w.add_message(cid, log_time=k * 100_000_000, data=json.dumps(msg).encode(), publish_time=0)
        w.finish()
    rec = naopick.read_mcap(path)
    assert rec.state.tolist() == ["Walk"] * 3 and len(rec.frames) == 0 and rec.transforms == {}
    assert rec.state_times == pytest.approx([0.0, 0.1, 0.2])
    assert rec.signals["walk_cmd.vx"] == pytest.approx([0.0, 0.5, 1.0])
    assert np.isnan(rec.signals["walk_cmd.vtheta"]).all()
    assert rec.signals["blob.0"] == pytest.approx([10, 11, 12]) and "label" not in rec.signals


@pytest.fixture(scope="module")
def walked_twice(tmp_path_factory):
    """A recorded trial with two walks: trial 1 of the experiment 2012 with params_sim.toml as an
    independent trial walks once (3.9-10.8 s), and its transitions get a Walk -> Search -> Walk
    pair inserted in the middle of that walk, so the figures must draw two walks from the real
    recorded signals. (A real re-search is rare in nominal trials: none of the first 60 trials of
    seed 2012, with either parameter file, searched again after session 7's task costs; the
    scenarios `late-frames` and `cube-occluded-mid-walk` force one in Rust.)"""
    import dataclasses

    from naopick.figures import runs

    d = tmp_path_factory.mktemp("walks")
    trial = runs.record_trial(naopick.trial_seed(2012, 1), str(d), params=str(naopick.asset("params_sim.toml")),
                              time_limit=25.0, physics="kinematic")
    (start, end), = runs.walk_segments(trial.rec)
    mid = start + 0.5 * (end - start)
    tr = list(trial.rec.transitions)
    k = next(i for i, e in enumerate(tr) if e["from"] == "Walk")
    tr[k:k] = [{"attempt": 1, "from": "Walk", "t": mid, "to": "Search"},
               {"attempt": 1, "from": "Search", "t": mid + 0.5, "to": "Walk"}]
    return dataclasses.replace(trial, rec=dataclasses.replace(trial.rec, transitions=tr))


def test_walk_segments_are_every_walk_to_the_recordings_end():
    from types import SimpleNamespace

    from naopick.figures import runs

    tr = [{"t": 1.0, "from": "Search", "to": "Walk"}, {"t": 2.0, "from": "Walk", "to": "Search"},
          {"t": 3.0, "from": "Search", "to": "Walk"}]
    rec = SimpleNamespace(transitions=tr, state_times=np.arange(6.0))
    assert runs.walk_segments(rec) == [(1.0, 2.0), (3.0, 5.0)], "a walk going at the end ends there"
    assert runs.walk_segment(rec) == (1.0, 2.0)
    assert runs.walk_segments(SimpleNamespace(transitions=tr[:0], state_times=np.arange(3.0))) == []


def test_every_walk_of_a_trial_that_searched_again_is_drawn(walked_twice, tmp_path, monkeypatch):
    from naopick.figures import draw, runs

    rec = walked_twice.rec
    assert any(e["from"] == "Walk" and e["to"] == "Search" for e in rec.transitions), "it searched again"
    segs = runs.walk_segments(rec)
    assert [s for s, _ in segs] == [e["t"] for e in rec.transitions if e["to"] == "Walk"]
    assert [e for _, e in segs] == [e["t"] for e in rec.transitions if e["from"] == "Walk"]
    assert len(segs) == 2
    figs = []
    monkeypatch.setattr(draw, "_save", lambda fig, path: figs.append(fig) or path)
    # Fig. 4.10: an estimated path (dashed) for each walk, from the true pose at its start
    draw.fig4_10([walked_twice], tmp_path / "f.png")
    est = [ln for ln in figs[-1].axes[0].get_lines()
           if ln.get_linestyle() == "--" and ln.get_color() == draw.ESTIMATE_PATH]
    assert len(est) == 2
    for line, seg in zip(est, segs):
        assert np.allclose(line.get_xydata()[0], runs.walk_paths(rec, seg).true_nao[0])
    assert "2 simulated walks (1 trials)" in figs[-1].axes[0].get_title()
    # Fig. 4.9: both walks, the second after the first on the same time axis
    draw.fig4_9([((1.0, 0.0), walked_twice)], tmp_path / "g.png")
    pitch = figs[-1].axes[0].get_lines()
    assert len(pitch) == 2 and pitch[1].get_xdata()[0] > pitch[0].get_xdata()[-1]
    import matplotlib.pyplot as plt
    for f in figs:
        plt.close(f)


def test_the_tuned_tables_take_the_parameters_of_the_robots_physics():
    from naopick.figures import default_physics, tuned_params

    assert default_physics() == "dynamic" == naopick.Simulation(1, cube=[]).physics
    assert tuned_params().name == tuned_params("dynamic").name == "params.toml"
    assert tuned_params("kinematic").name == "params_sim.toml"
