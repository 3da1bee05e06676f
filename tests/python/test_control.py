"""Control laws through naopick, against the thesis's formulas."""

import numpy as np
import pytest

import naopick

L_INV = np.array([[-0.001291, 0.0004441], [-0.0003545, -0.0007072]])


@pytest.mark.parametrize("yaw", np.linspace(-2.0857, 2.0857, 13))
@pytest.mark.parametrize("pitch", np.linspace(-0.672, 0.5149, 9))
def test_walk_velocity_formula(yaw, pitch):
    vx, vt = naopick.walk_velocity(yaw, pitch)
    et = np.clip(0.8 * yaw ** 3, -1, 1)
    ex = np.clip((1 - np.exp(-5.0 * (-pitch + 0.43))) * (1 - abs(et)), -1, 1)
    assert vt == pytest.approx(et, abs=1e-12)
    assert vx == pytest.approx(ex, abs=1e-12)


def test_walk_velocity_spot_values():
    assert naopick.walk_velocity(0.0, 0.43)[0] == pytest.approx(0.0, abs=1e-12)
    assert naopick.walk_velocity(0.3, 0.0)[1] > 0 > naopick.walk_velocity(-0.3, 0.0)[1]
    with pytest.raises(ValueError):
        naopick.walk_velocity(float("nan"), 0.0)


def test_head_control_is_gain_times_angle_difference():
    cam = naopick.Camera.bottom()
    for obj in [(250.0, 150.0), (20.0, 30.0), (160.0, 80.0)]:
        d = naopick.head_control(obj)
        a = cam.pixel_to_angles(np.array([obj, (160.0, 80.0)]))
        np.testing.assert_allclose(d, (0.9 * (a[0, 0] - a[1, 0]), 0.4 * (a[0, 1] - a[1, 1])), atol=1e-12)
    d = naopick.head_control((250.0, 150.0), target_px=(100.0, 100.0), camera=naopick.Camera.top())
    assert d[0] < 0 and d[1] > 0


def test_interaction_inverse_recovers_known_matrix():
    L = np.linalg.inv(L_INV)
    dv = np.array([[0.01, 0.0, 0.02, -0.01, 0.005, 0.01], [0.0, 0.01, 0.01, 0.02, -0.01, 0.003]])
    ds = L @ dv
    np.testing.assert_allclose(naopick.estimate_interaction_inverse(dv[:, :2], ds[:, :2]), L_INV, atol=1e-12)
    np.testing.assert_allclose(naopick.estimate_interaction_inverse(dv, ds), dv @ np.linalg.pinv(ds), atol=1e-12)
    with pytest.raises(ValueError, match="ill-conditioned"):
        naopick.estimate_interaction_inverse([[0.01, 0.02], [0.0, 0.0]], [[3.0, 6.0], [1.0, 2.0]])
    with pytest.raises(ValueError, match="shape"):
        naopick.estimate_interaction_inverse(np.zeros((3, 2)), np.zeros((3, 2)))


def test_ibvs_step_formula():
    s, t = np.array([200.0, 100.0]), np.array([160.0, 180.0])
    v = naopick.ibvs_step(s, t, L_INV)
    np.testing.assert_allclose(v, -0.25 * L_INV @ (s - t), atol=1e-15)
    np.testing.assert_allclose(naopick.ibvs_step(s, t, L_INV, gain=1.0), -L_INV @ (s - t), atol=1e-15)
    with pytest.raises(ValueError):
        naopick.ibvs_step(s, t, np.zeros((3, 2)))
    # the core refuses a step that overflows (finite inputs, inf out) or a non-finite input
    big = np.finfo(float).max / 2
    with pytest.raises(ValueError, match="overflows"):
        naopick.ibvs_step((big, -big), (-big, big), np.full((2, 2), big), gain=1.0)
    with pytest.raises(ValueError, match="non-finite"):
        naopick.ibvs_step((np.nan, 0.0), t, L_INV)
