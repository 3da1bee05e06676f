"""Recorded trials in numpy: :func:`read_mcap` reads the MCAP that ``Simulation.run_trial(mcap=...)``
(or ``naopick trial --mcap``) writes.

The file's channels (``crates/nao-sim/src/record.rs``, schemas in ``crates/nao-sim/schemas/``):

- ``/camera/bottom`` — ``foxglove.RawImage``, YUYV (``yuv422_yuy2``) 320x240, 5 Hz;
- ``/tf`` — ``foxglove.FrameTransforms``, every control cycle: the robot's frames, the Nao floor
  frame and the cubes, each in the ``room`` frame;
- ``/state`` — ``naopick.State``, every control cycle: the state, the attempt, the IBVS error
  (pixels, while servoing), the commanded walk, the blob, the robot's estimates (walk odometry,
  the controller's cube position) and the simulator's truth (temperature, cube 0's centre);
- ``/events`` — ``naopick.Transition``, the state machine's transitions;
- ``/sim/events`` — ``naopick.SimEvent``, contacts, grasp checks and falls.
"""

from __future__ import annotations

import base64
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

FRAME_SHAPE = (240, 640)
"""A YUYV frame as numpy holds it: 240 rows of 320 pixels, 2 bytes a pixel."""


@dataclass
class Recording:
    """One recorded trial. Times are the simulated time in seconds since the trial began."""

    frames: np.ndarray
    """(N, 240, 640) uint8 YUYV camera frames."""
    frame_times: np.ndarray
    """(N,) float64 time of each frame, s."""
    tf_times: np.ndarray
    """(M,) float64 time of each ``/tf`` message (one a control cycle), s."""
    transforms: dict[str, np.ndarray]
    """Frame name -> (M, 4, 4) float64 pose in the room at ``tf_times`` (NaN where a message
    lacks the frame)."""
    frame_transforms: dict[str, np.ndarray]
    """Frame name -> (N, 4, 4): the pose at each camera frame (the last ``/tf`` at or before it)."""
    state_times: np.ndarray
    """(K,) float64 time of each ``/state`` message, s."""
    state: np.ndarray
    """(K,) str: the controller's state name at ``state_times``."""
    signals: dict[str, np.ndarray]
    """Every numeric field of ``/state`` as a (K,) float64 series (NaN where absent or null;
    nested fields as ``a.b``, arrays as ``a.0``, ...):
    ``attempt``, ``servo_error_px`` (the IBVS error, while servoing), ``temperature_c``,
    ``cube_x/y/z``, ``walk_vx``/``walk_vy``/``walk_vtheta`` (the commanded walk velocity,
    normalized to [-1, 1]), ``blob.x/y/w/h/area`` (the blob vision last found, NaN when none);
    the robot's own estimates (not the truth): ``odometry.x/y/theta`` (m, rad; the walk's planned
    odometry since the trial began, in the start Nao frame: the commanded walk without its slip)
    and ``cube_estimate.x/y`` (m; the cube on the floor in the Nao frame as the controller
    measures it from the tracked blob, in Walk and FinePosition, NaN elsewhere);
    and ``head_yaw``/``head_pitch`` (rad): the true head angles, derived from
    the recorded torso and bottom-camera frames (see :func:`head_angles`)."""
    transitions: list[dict] = field(default_factory=list)
    """The state machine's transitions: ``{"t", "from", "to", "attempt"}``."""
    events: list[dict] = field(default_factory=list)
    """The simulator's events (``/sim/events``): ``{"t", "kind", ...}``."""

    @property
    def final_state(self) -> str | None:
        """The controller's state at the end of the recording."""
        return str(self.state[-1]) if len(self.state) else None

    def __repr__(self) -> str:
        return (f"Recording({len(self.frames)} frames, {len(self.tf_times)} cycles, "
                f"{self.tf_times[-1] if len(self.tf_times) else 0:.1f} s, final state {self.final_state!r})")


def _pose(tr: dict) -> np.ndarray:
    """A foxglove Transform (translation + unit quaternion) as a 4x4 matrix."""
    t, q = tr["translation"], tr["rotation"]
    x, y, z, w = q["x"], q["y"], q["z"], q["w"]
    m = np.eye(4)
    m[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    m[:3, 3] = [t["x"], t["y"], t["z"]]
    return m


def _camera_tilt() -> float:
    """The bottom camera's fixed pitch in the head (from the bundled URDF), rad."""
    from . import _native

    m = np.asarray(_native.RobotModel.nao_v33().frame("CameraBottom_frame"))
    return math.atan2(-m[2, 0], math.hypot(m[0, 0], m[1, 0]))


def head_angles(torso: np.ndarray, camera: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(head_yaw, head_pitch), rad, from (M, 4, 4) room poses of ``torso`` and
    ``CameraBottom_frame``: the camera in the torso is Rz(yaw) Ry(pitch + tilt), with the
    camera's fixed tilt read from the URDF. These are the true angles (not the encoders')."""
    r = np.einsum("nji,njk->nik", torso[:, :3, :3], camera[:, :3, :3])  # torso^T camera
    yaw = np.arctan2(r[:, 1, 0], r[:, 0, 0])
    pitch = np.arctan2(-r[:, 2, 0], np.hypot(r[:, 0, 0], r[:, 1, 0])) - _camera_tilt()
    return yaw, pitch


def _number(v) -> float:
    if isinstance(v, bool):
        return float(v)
    if isinstance(v, (int, float)):
        return float(v)
    return math.nan


def _flatten(msg: dict, prefix: str = "") -> dict:
    """The numeric (or null) fields of a JSON message, nested objects as ``a.b`` and arrays of
    numbers as ``a.0``, ``a.1`` (``t`` and ``state`` left out at the top)."""
    out = {}
    for k, v in msg.items():
        if not prefix and k in ("t", "state"):
            continue
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flatten(v, key + "."))
        elif isinstance(v, list):
            out.update(_flatten({str(i): x for i, x in enumerate(v)}, key + "."))
        elif v is None or isinstance(v, (int, float)):
            out[key] = v
    return out


def read_mcap(path, frames: bool = True) -> Recording:
    """Reads a trial's MCAP (as ``Simulation.run_trial(mcap=path)`` writes it) into numpy;
    ``frames=False`` skips decoding the camera frames (``frames`` is then empty, ``frame_times``
    still lists them).

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` for a file that is not
    such a recording (not MCAP, or without the ``/state`` channel)."""
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    path = Path(path)
    want_frames = frames
    frames, frame_times = [], []
    tf_times, tf_msgs = [], []
    state_times, states, state_msgs = [], [], []
    transitions, events = [], []
    topics = set()
    with open(path, "rb") as f:
        try:
            reader = make_reader(f)
            for _schema, channel, message in reader.iter_messages(log_time_order=True):
                topics.add(channel.topic)
                t = message.log_time * 1e-9
                if channel.topic == "/camera/bottom":
                    frame_times.append(t)
                    if not want_frames:
                        continue
                msg = json.loads(message.data)
                if channel.topic == "/camera/bottom":
                    data = np.frombuffer(base64.b64decode(msg["data"]), dtype=np.uint8)
                    if data.size != FRAME_SHAPE[0] * FRAME_SHAPE[1]:
                        raise ValueError(f"{path}: a camera frame has {data.size} bytes, expected 153600")
                    frames.append(data.reshape(FRAME_SHAPE))
                elif channel.topic == "/tf":
                    tf_times.append(t)
                    tf_msgs.append(msg["transforms"])
                elif channel.topic == "/state":
                    state_times.append(t)
                    states.append(msg.get("state", ""))
                    state_msgs.append(msg)
                elif channel.topic == "/events":
                    transitions.append(msg)
                elif channel.topic == "/sim/events":
                    events.append(msg)
        except (McapError, EOFError, json.JSONDecodeError, KeyError) as e:
            raise ValueError(f"{path}: not a naopick trial recording ({type(e).__name__}: {e})") from e
    if "/state" not in topics:
        raise ValueError(f"{path}: not a naopick trial recording (no /state channel; channels: {sorted(topics)})")

    names = sorted({tr["child_frame_id"] for msg in tf_msgs for tr in msg})
    transforms = {n: np.full((len(tf_msgs), 4, 4), np.nan) for n in names}
    for k, msg in enumerate(tf_msgs):
        for tr in msg:
            transforms[tr["child_frame_id"]][k] = _pose(tr)
    tf_t = np.asarray(tf_times, dtype=np.float64)
    frame_t = np.asarray(frame_times, dtype=np.float64)
    # the /tf written in the same cycle as each frame (same log time), or the last before it
    idx = np.clip(np.searchsorted(tf_t, frame_t + 1e-9, side="right") - 1, 0, max(len(tf_t) - 1, 0))
    frame_transforms = {n: (a[idx] if len(tf_t) else np.zeros((0, 4, 4))) for n, a in transforms.items()}

    flat = [_flatten(m) for m in state_msgs]
    keys = sorted({k for m in flat for k in m})
    signals = {k: np.array([_number(m.get(k)) for m in flat], dtype=np.float64) for k in keys}
    state_t = np.asarray(state_times, dtype=np.float64)
    if "torso" in transforms and "CameraBottom_frame" in transforms and len(tf_t):
        yaw, pitch = head_angles(transforms["torso"], transforms["CameraBottom_frame"])
        # /tf and /state are written in the same cycles; sample in case they ever differ
        k = np.clip(np.searchsorted(tf_t, state_t + 1e-9, side="right") - 1, 0, len(tf_t) - 1)
        signals["head_yaw"], signals["head_pitch"] = yaw[k], pitch[k]

    return Recording(
        frames=np.stack(frames) if frames else np.zeros((0,) + FRAME_SHAPE, dtype=np.uint8),
        frame_times=frame_t,
        tf_times=tf_t,
        transforms=transforms,
        frame_transforms=frame_transforms,
        state_times=state_t,
        state=np.array(states, dtype=str),
        signals=signals,
        transitions=transitions,
        events=events,
    )
