"""nao-vision through naopick against opencv-python-headless."""

import cv2
import numpy as np
import pytest

import naopick
from scenes import random_frame, scene

SEEDS = range(40)


def cv_hsv(frame):
    rgb = cv2.cvtColor(frame.reshape(240, 320, 2), cv2.COLOR_YUV2RGB_YUYV)
    return cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)


def own_luma(frame):
    f = frame.reshape(240, 160, 4)
    y = np.empty((240, 320), np.uint8)
    y[:, 0::2] = f[..., 0]
    y[:, 1::2] = f[..., 2]
    return y


@pytest.mark.parametrize("seed", SEEDS)
def test_hsy_matches_opencv(seed):
    for frame in (scene(seed, 1 + seed % 3)[0], random_frame(seed)):
        hsy = naopick.yuyv_to_hsy(frame)
        hsv = cv_hsv(frame)
        dh = np.abs(hsy[..., 0].astype(int) - hsv[..., 0].astype(int))
        dh = np.minimum(dh, 180 - dh)
        ds = np.abs(hsy[..., 1].astype(int) - hsv[..., 1].astype(int))
        ok = (dh <= 1) & (ds <= 1)
        assert ok.mean() >= 0.999
        # In fact the chain is bit-exact:
        assert (hsy[..., :2] == hsv[..., :2]).all()
        assert (hsy[..., 2] == own_luma(frame)).all()
    # The (240, 320, 2) layout is accepted too.
    assert (naopick.yuyv_to_hsy(frame.reshape(240, 320, 2)) == hsy).all()


def cv_model(hsv, bbox):
    x, y, w, h = bbox
    patch = hsv[y:y + h, x:x + w]
    hh = cv2.calcHist([patch], [0], None, [32], [0, 180])
    hs = cv2.calcHist([patch], [1], None, [32], [0, 256])
    hj = cv2.calcHist([patch], [0, 1], None, [32, 32], [0, 180, 0, 256])
    return (cv2.normalize(hh, None, 0, 255, cv2.NORM_MINMAX).ravel(),
            cv2.normalize(hs, None, 0, 255, cv2.NORM_MINMAX).ravel(),
            cv2.normalize(hj, None, 0, 255, cv2.NORM_MINMAX))


def cv_back_projection(hsv, hists, mode):
    hh, hs, hj = hists
    if mode == "joint":
        return cv2.calcBackProject([hsv], [0, 1], hj, [0, 180, 0, 256], 1)
    bh = cv2.calcBackProject([hsv], [0], hh.reshape(32, 1), [0, 180], 1)
    bs = cv2.calcBackProject([hsv], [1], hs.reshape(32, 1), [0, 256], 1)
    return np.round(bh.astype(np.float64) * bs / 255).astype(np.uint8)


def cv_largest(mask, min_area=1):
    n, labels, stats, cents = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    if n <= 1:
        return None
    areas = stats[1:, cv2.CC_STAT_AREA]
    i = int(np.argmax(areas)) + 1
    if stats[i, cv2.CC_STAT_AREA] < min_area:
        return None
    return tuple(int(v) for v in stats[i, :4]), int(stats[i, 4]), tuple(cents[i]), areas


@pytest.mark.parametrize("mode", ["separable", "joint"])
@pytest.mark.parametrize("seed", SEEDS)
def test_histograms_back_projection_and_track_match_opencv(seed, mode):
    frame0, rects = scene(seed, 1 + seed % 3)
    hsv0 = cv_hsv(frame0)
    bbox = rects[0]
    tr = naopick.Tracker.from_patch(frame0, bbox, mode=mode)
    hists = cv_model(hsv0, bbox)
    np.testing.assert_allclose(tr.hist_hue, hists[0], atol=1e-3)
    np.testing.assert_allclose(tr.hist_sat, hists[1], atol=1e-3)
    np.testing.assert_allclose(tr.hist_joint, hists[2], atol=1e-3)
    assert tr.hist_hue.dtype == np.float32 and tr.hist_joint.shape == (32, 32)
    for frame in (scene(seed + 1000, 2)[0], frame0, random_frame(seed)):
        hsv = cv_hsv(frame)
        ref = cv_back_projection(hsv, hists, mode)
        bp = tr.back_project(frame)
        assert bp.dtype == np.uint8 and bp.shape == (240, 320)
        assert (bp == ref).all(), f"{(bp != ref).sum()} pixels differ"
        blob = tr.track(frame)
        if ref.max() == 0:
            assert blob is None
            continue
        expect = cv_largest(ref == ref.max())
        (bb, area, cent, areas) = expect
        assert blob is not None
        assert blob.area == area
        if (areas == area).sum() == 1:  # ties may pick another blob of equal area
            assert blob.bbox == bb
            np.testing.assert_allclose(blob.centroid, cent, atol=1e-9)
            x, y, w, h = bb
            assert blob.center == (x + w / 2, y + h / 2)


@pytest.mark.parametrize("seed", SEEDS)
def test_find_saturated_blob_matches_opencv(seed):
    for frame in (scene(seed, 3)[0], random_frame(seed)):
        hsv = cv_hsv(frame)
        for min_sat, min_area in ((120, 500), (60, 1), (200, 50)):
            blob = naopick.find_saturated_blob(frame, min_sat, min_area)
            expect = cv_largest(hsv[..., 1] >= min_sat, min_area)
            if expect is None:
                assert blob is None
                continue
            bb, area, cent, areas = expect
            assert blob is not None and blob.area == area
            if (areas == area).sum() == 1:
                assert blob.bbox == bb
                np.testing.assert_allclose(blob.centroid, cent, atol=1e-9)


def test_bad_frames_and_boxes_raise():
    frame, rects = scene(0)
    with pytest.raises(ValueError, match="shape"):
        naopick.yuyv_to_hsy(np.zeros((240, 320), np.uint8))
    with pytest.raises(TypeError, match="uint8"):
        naopick.yuyv_to_hsy(np.zeros((240, 640), np.float32))
    with pytest.raises(TypeError):
        naopick.yuyv_to_hsy([1, 2, 3])
    with pytest.raises(ValueError, match="bbox"):
        naopick.Tracker.from_patch(frame, (300, 0, 40, 10))
    with pytest.raises(ValueError, match="bbox"):
        naopick.Tracker.from_patch(frame, (10, 10, 0, 10))
    with pytest.raises(ValueError, match="bbox"):
        naopick.Tracker.from_patch(frame, (-1, 10, 5, 10))
    with pytest.raises(ValueError, match="mode"):
        naopick.Tracker.from_patch(frame, rects[0], mode="other")
    tr = naopick.Tracker.from_patch(frame, rects[0])
    with pytest.raises(ValueError, match="shape"):
        tr.track(np.zeros((120, 640), np.uint8))
    with pytest.raises(ValueError):
        naopick.find_saturated_blob(frame, 300)


def test_empty_frame_has_no_object():
    frame, rects = scene(3)
    tr = naopick.Tracker.from_patch(frame, rects[0])
    grey = np.full((240, 640), 128, np.uint8)
    grey[:, 0::2] = 120
    # a uniform grey frame back-projects to one value everywhere, OpenCV's
    bp = tr.back_project(grey)
    hists = (tr.hist_hue, tr.hist_sat, tr.hist_joint)
    assert np.array_equal(bp, cv_back_projection(cv_hsv(grey), hists, "separable"))
    assert (bp == bp[0, 0]).all()
    # the blue cube's model gives grey nothing: no object (a frame whose maximum is 0)
    assert bp.max() == 0
    assert tr.track(grey) is None
    assert naopick.find_saturated_blob(grey, 50, 1) is None


def test_strided_and_readonly_frames_give_the_same_answers():
    # a contiguous frame is borrowed, a strided or Fortran-ordered one copied: same results
    frame, rects = scene(5, 2)
    tracker = naopick.Tracker.from_patch(frame, rects[0])
    expected = tracker.track(frame)
    wide = np.zeros((240, 1280), np.uint8)
    wide[:, ::2] = frame
    strided = wide[:, ::2]
    assert not strided.flags["C_CONTIGUOUS"]
    fortran = np.asfortranarray(frame)
    readonly = frame.copy()
    readonly.flags.writeable = False
    for f in (strided, fortran, readonly, frame.reshape(240, 320, 2)):
        got = tracker.track(f)
        assert (got.bbox, got.area) == (expected.bbox, expected.area)
        assert np.array_equal(naopick.yuyv_to_hsy(f), naopick.yuyv_to_hsy(frame))
    # the frame is not changed by being read
    before = frame.copy()
    tracker.track(frame)
    assert np.array_equal(frame, before)
