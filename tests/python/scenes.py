"""Seeded synthetic scenes for the Python tests: an unsaturated textured floor, a white wall
band, saturated cubes of several colours, sensor noise; converted to YUYV like the camera
(BT.601 limited range, chroma averaged over each pixel pair)."""

import numpy as np

COLOURS = {
    "blue": (30, 60, 200),
    "red": (200, 30, 35),
    "green": (35, 160, 50),
    "yellow": (215, 190, 30),
}


def rgb_to_yuyv(rgb: np.ndarray) -> np.ndarray:
    """(240, 320, 3) float/uint8 RGB -> (240, 640) uint8 YUYV."""
    rgb = rgb.astype(np.float64)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    y = 16 + (65.481 * r + 128.553 * g + 24.966 * b) / 255
    u = 128 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255
    v = 128 + (112.0 * r - 93.786 * g - 18.214 * b) / 255
    u = (u[:, 0::2] + u[:, 1::2]) / 2
    v = (v[:, 0::2] + v[:, 1::2]) / 2
    out = np.empty((240, 160, 4))
    out[..., 0] = y[:, 0::2]
    out[..., 1] = u
    out[..., 2] = y[:, 1::2]
    out[..., 3] = v
    return np.clip(np.round(out), 0, 255).astype(np.uint8).reshape(240, 640)


def scene(seed: int, n_cubes: int = 1):
    """A seeded scene; returns (yuyv, list of cube rectangles (x, y, w, h))."""
    rng = np.random.default_rng(seed)
    floor = rng.uniform([110, 100, 90], [160, 140, 130])
    yy, xx = np.mgrid[0:240, 0:320]
    img = floor[None, None, :] + 6 * (np.sin(xx * 0.3) * np.cos(yy * 0.2))[..., None]
    wall = int(rng.integers(0, 60))
    img[:wall] = (235, 235, 232)
    rects = []
    names = list(COLOURS)
    for _ in range(n_cubes):
        w, h = int(rng.integers(12, 80)), int(rng.integers(12, 70))
        x = int(rng.integers(0, 320 - w))
        y = int(rng.integers(wall, max(wall + 1, 240 - h)))
        colour = np.array(COLOURS[names[int(rng.integers(0, 4))]], float)
        top = max(2, h // 3)
        img[y:y + top, x:x + w] = colour * rng.uniform(1.0, 1.15)
        img[y + top:y + h, x:x + w] = colour * rng.uniform(0.65, 0.9)
        rects.append((x, y, w, h))
    img = img + rng.normal(0, 3, img.shape)
    return rgb_to_yuyv(np.clip(img, 0, 255)), rects


def random_frame(seed: int) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, (240, 640), dtype=np.uint8)
