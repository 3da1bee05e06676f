"""naopick.Camera against OpenCV (projectPoints, undistortPoints) and the spec's conventions."""

import cv2
import numpy as np
import pytest

import naopick


def random_points(rng, n):
    # Points in front of the camera inside the lens's field of view (normalized radius < 0.6).
    z = rng.uniform(0.2, 3.0, n)
    r = rng.uniform(0, 0.6, n)
    a = rng.uniform(0, 2 * np.pi, n)
    return np.stack([r * np.cos(a) * z, r * np.sin(a) * z, z], axis=1)


@pytest.mark.parametrize("cam", [naopick.Camera.bottom(), naopick.Camera.top(),
                                 naopick.Camera(360.0, 362.0, 158.0, 121.0, (0.2, -0.5, 0.001, -0.002, 0.05))])
def test_project_matches_cv2(cam):
    rng = np.random.default_rng(1)
    pts = random_points(rng, 2000)
    ours = cam.project(pts)
    ref, _ = cv2.projectPoints(pts.reshape(-1, 1, 3), np.zeros(3), np.zeros(3), cam.K, cam.dist)
    assert np.abs(ours - ref.reshape(-1, 2)).max() < 1e-6


@pytest.mark.parametrize("cam", [naopick.Camera.bottom(), naopick.Camera.top()])
def test_undistort_matches_cv2_to_convergence(cam):
    rng = np.random.default_rng(2)
    px = rng.uniform([0, 0], [320, 240], (3000, 2))
    ours = cam.undistort_points(px)
    crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 200, 1e-12)
    undistort_iter = getattr(cv2, "undistortPointsIter", None)  # OpenCV 4 name; OpenCV 5 takes criteria directly
    if undistort_iter is not None:
        ref = undistort_iter(px.reshape(-1, 1, 2), cam.K, cam.dist, None, cam.K, crit)
    else:
        ref = cv2.undistortPoints(px.reshape(-1, 1, 2), cam.K, cam.dist, None, None, cam.K, crit)
    ref = ref.reshape(-1, 2)
    assert np.abs(ours - ref).max() < 0.01
    # and it really inverts the forward model
    assert np.abs(cam.distort_points(ours) - px).max() < 0.01


def test_calibration_values_of_table_2_1():
    cam = naopick.Camera.bottom()
    np.testing.assert_allclose(cam.K, [[379.74162, 0, 151.62371], [0, 380.32080, 114.28645], [0, 0, 1]])
    np.testing.assert_allclose(cam.dist, [0.31431, -1.10508, -0.00016, -0.00092, 0.0])


def test_pixel_to_angles_formula_and_signs():
    cam = naopick.Camera.bottom()
    px = np.array([[10.0, 200.0], [300.0, 20.0], [151.62371, 114.28645]])
    ang = cam.pixel_to_angles(px)
    ideal = cam.undistort_points(px)
    x = (ideal[:, 0] - cam.K[0, 2]) / cam.K[0, 0]
    y = (ideal[:, 1] - cam.K[1, 2]) / cam.K[1, 1]
    np.testing.assert_allclose(ang[:, 0], np.arctan(-x), atol=1e-12)
    np.testing.assert_allclose(ang[:, 1], np.arctan2(y, np.sqrt(1 + x * x)), atol=1e-12)
    assert ang[0, 0] > 0 and ang[0, 1] > 0  # left and below: yaw > 0, pitch > 0
    assert ang[1, 0] < 0 and ang[1, 1] < 0
    np.testing.assert_allclose(ang[2], [0, 0], atol=1e-12)


def test_bad_input_raises_typed_errors():
    cam = naopick.Camera.bottom()
    with pytest.raises(ValueError, match="shape"):
        cam.project(np.zeros((4, 2)))
    with pytest.raises(TypeError, match="float"):
        cam.project(np.zeros((4, 3), dtype=np.int64))
    with pytest.raises(ValueError, match="non-finite"):
        cam.project(np.array([[0.0, np.nan, 1.0]]))
    with pytest.raises(ValueError, match="behind"):
        cam.project(np.array([[0.0, 0.0, -1.0]]))
    with pytest.raises(ValueError, match="fx"):
        naopick.Camera(0.0, 380.0, 160.0, 120.0)
    with pytest.raises(ValueError, match="fy"):
        naopick.Camera(380.0, -1.0, 160.0, 120.0)
    with pytest.raises(ValueError):
        naopick.Camera(float("nan"), 380.0, 160.0, 120.0)
    with pytest.raises(ValueError, match="non-finite"):
        cam.undistort_points(np.array([[np.inf, 3.0]]))
