"""Random inputs through every public function: a result or a ValueError/TypeError, never a
crash, a hang or a NaN out (hypothesis, derandomized so every run draws the same cases)."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import naopick

SETTINGS = settings(max_examples=60, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])
ERRORS = (ValueError, TypeError, OverflowError)

floats = st.floats(allow_nan=True, allow_infinity=True, width=64)
shapes = st.tuples(st.integers(0, 5), st.integers(0, 5))
arrays = hnp.arrays(dtype=st.sampled_from([np.float64, np.float32, np.int32, np.uint8]),
                    shape=hnp.array_shapes(min_dims=0, max_dims=3, max_side=6), elements=None)


def finite_or_none(value):
    arr = np.asarray(value, dtype=float)
    assert np.isfinite(arr).all(), f"non-finite output {value!r}"


@SETTINGS
@given(arrays)
def test_camera_methods_take_any_array(points):
    cam = naopick.Camera.bottom()
    for method in (cam.project, cam.distort_points, cam.undistort_points, cam.pixel_to_angles):
        try:
            finite_or_none(method(points))
        except ERRORS:
            pass


@SETTINGS
@given(st.lists(floats, min_size=0, max_size=7))
def test_camera_constructor_and_control_laws(values):
    v = (values + [0.0] * 7)[:7]
    try:
        cam = naopick.Camera(v[0], v[1], v[2], v[3], dist=tuple(v[2:7]))
        finite_or_none(cam.K)
    except ERRORS:
        pass
    try:
        finite_or_none(naopick.walk_velocity(v[0], v[1]))
    except ERRORS:
        pass
    try:
        finite_or_none(naopick.head_control((v[0], v[1]), target_px=(v[2], v[3])))
    except ERRORS:
        pass
    try:
        finite_or_none(naopick.ibvs_step((v[0], v[1]), (v[2], v[3]), np.eye(2) * v[4], gain=v[5]))
    except ERRORS:
        pass


@SETTINGS
@given(arrays, arrays)
def test_interaction_estimate_takes_any_arrays(dv, ds):
    try:
        finite_or_none(naopick.estimate_interaction_inverse(dv, ds))
    except ERRORS:
        pass


frames = st.one_of(
    hnp.arrays(np.uint8, st.sampled_from([(240, 640), (240, 320, 2), (240, 639), (10, 10), (240, 640, 1)])),
    hnp.arrays(st.sampled_from([np.float64, np.int16]), st.just((240, 640))),
)


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(frames, st.tuples(st.integers(-5, 400), st.integers(-5, 300), st.integers(-5, 400), st.integers(-5, 300)),
       st.integers(-3, 300), st.integers(-3, 100_000))
def test_vision_functions_take_any_frame_and_box(frame, bbox, min_sat, min_area):
    try:
        naopick.yuyv_to_hsy(frame)
    except ERRORS:
        pass
    try:
        naopick.find_saturated_blob(frame, min_sat, min_area)
    except ERRORS:
        pass
    try:
        tracker = naopick.Tracker.from_patch(frame, bbox)
        blob = tracker.track(frame)
        if blob is not None:
            finite_or_none(blob.center + blob.centroid)
    except ERRORS:
        pass


@settings(max_examples=15, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(st.tuples(floats, floats, floats), st.one_of(st.none(), st.tuples(floats, floats)),
       st.sampled_from(["nominal", "another", "other"]), st.sampled_from(["kinematic", "dynamic", "x"]))
def test_simulation_takes_any_scene_or_says_why_not(pose, cube, robot, physics):
    try:
        sim = naopick.Simulation(1, robot=robot, robot_pose=pose, cube=cube, physics=physics)
    except ERRORS:
        return
    sim.step(0.05)
    truth = sim.truth()
    finite_or_none(truth["torso_position"] + truth["com"])
    for bad in (math.nan, -1.0, 1e9):
        with pytest.raises(ERRORS):
            sim.step(bad)
