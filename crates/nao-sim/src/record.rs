//! MCAP recording of a trial, readable by the `mcap` tools and Foxglove: camera frames as
//! `foxglove.RawImage` (`yuv422_yuy2`, the Nao's YUYV byte order), the robot's frames as
//! `foxglove.FrameTransforms`, and the controller's state and transitions as JSON whose numeric
//! fields plot directly (among them the robot's own estimates, not the truth: the walk's
//! planned odometry and the controller's cube position in the Nao frame). Messages are JSON-encoded (bytes as base64, as Foxglove expects for
//! JSON); the file is zstd-compressed. The recorder is an [`Observer`] of the trial loop —
//! logging never lives in the core crates.

use crate::trial::Observer;
use crate::world::{SimEvent, World};
use base64::Engine;
use nao_control::{PickUp, Transition};
use serde_json::json;
use std::collections::BTreeMap;
use std::io::BufWriter;

const RAW_IMAGE_SCHEMA: &str = include_str!("../schemas/foxglove.RawImage.json");
const FRAME_TRANSFORMS_SCHEMA: &str = include_str!("../schemas/foxglove.FrameTransforms.json");
const STATE_SCHEMA: &str = include_str!("../schemas/naopick.State.json");
const EVENT_SCHEMA: &str = include_str!("../schemas/naopick.Transition.json");
const SIM_EVENT_SCHEMA: &str = include_str!("../schemas/naopick.SimEvent.json");

/// Records a trial to an MCAP file.
pub struct McapRecorder {
    writer: mcap::Writer<BufWriter<std::fs::File>>,
    image: u16,
    tf: u16,
    state: u16,
    events: u16,
    sim_events: u16,
    /// How many of the world's events are written.
    sim_events_written: usize,
    seq: u32,
    last_image: f64,
    /// Seconds between recorded camera frames (default 0.2: 5 Hz keeps files small).
    pub image_period: f64,
    error: Option<String>,
}

fn stamp(t: f64) -> serde_json::Value {
    let sec = t.max(0.0).floor();
    json!({"sec": sec as u64, "nsec": ((t.max(0.0) - sec) * 1e9) as u64})
}

impl McapRecorder {
    /// Creates the file and its channels.
    pub fn create(path: &std::path::Path) -> Result<Self, String> {
        let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("")
            .create(BufWriter::new(file))
            .map_err(|e| e.to_string())?;
        let meta = BTreeMap::new();
        let mut channel = |schema: &str, name: &str, topic: &str| -> Result<u16, String> {
            let id = writer.add_schema(name, "jsonschema", schema.as_bytes()).map_err(|e| e.to_string())?;
            writer.add_channel(id, topic, "json", &meta).map_err(|e| e.to_string())
        };
        let image = channel(RAW_IMAGE_SCHEMA, "foxglove.RawImage", "/camera/bottom")?;
        let tf = channel(FRAME_TRANSFORMS_SCHEMA, "foxglove.FrameTransforms", "/tf")?;
        let state = channel(STATE_SCHEMA, "naopick.State", "/state")?;
        let events = channel(EVENT_SCHEMA, "naopick.Transition", "/events")?;
        let sim_events = channel(SIM_EVENT_SCHEMA, "naopick.SimEvent", "/sim/events")?;
        Ok(Self {
            writer,
            image,
            tf,
            state,
            events,
            sim_events,
            sim_events_written: 0,
            seq: 0,
            last_image: f64::NEG_INFINITY,
            image_period: 0.2,
            error: None,
        })
    }

    fn write(&mut self, channel: u16, t: f64, value: &serde_json::Value) {
        if self.error.is_some() {
            return;
        }
        self.seq += 1;
        let ns = (t.max(0.0) * 1e9) as u64;
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: self.seq,
            log_time: ns,
            publish_time: ns,
        };
        let data = value.to_string();
        if let Err(e) = self.writer.write_to_known_channel(&header, data.as_bytes()) {
            self.error = Some(e.to_string());
        }
    }

    /// Writes the summary and closes the file; reports the first write error, if any.
    pub fn finish(mut self) -> Result<(), String> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.writer.finish().map(|_| ()).map_err(|e| e.to_string())
    }
}

impl Observer for McapRecorder {
    fn cycle(&mut self, world: &World, machine: &PickUp, transition: Option<&Transition>) {
        let t = world.time();
        if t - self.last_image >= self.image_period - 1e-9 {
            self.last_image = t;
            let data = base64::engine::general_purpose::STANDARD.encode(world.frame());
            let msg = json!({"timestamp": stamp(t), "frame_id": "CameraBottom_frame", "width": 320, "height": 240,
                             "encoding": "yuv422_yuy2", "step": 640, "data": data});
            self.write(self.image, t, &msg);
        }
        let mut transforms = Vec::new();
        let p = world.robot_pose();
        let q = nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.0, p[2]);
        transforms.push(json!({"timestamp": stamp(t), "parent_frame_id": "room", "child_frame_id": "nao_floor",
            "translation": {"x": p[0], "y": p[1], "z": 0.0}, "rotation": {"x": q.i, "y": q.j, "z": q.k, "w": q.w}}));
        for name in
            ["torso", "CameraBottom_frame", "CameraTop_frame", "r_gripper", "r_thumb_tip", "l_sole", "r_sole"]
        {
            if let Some(iso) = world.frame_in_room(name) {
                let (v, r) = (iso.translation.vector, iso.rotation);
                transforms.push(json!({"timestamp": stamp(t), "parent_frame_id": "room", "child_frame_id": name,
                    "translation": {"x": v.x, "y": v.y, "z": v.z}, "rotation": {"x": r.i, "y": r.j, "z": r.k, "w": r.w}}));
            }
        }
        for (i, pose) in world.cube_poses().iter().enumerate() {
            let (v, r) = (pose.translation.vector, pose.rotation);
            transforms.push(json!({"timestamp": stamp(t), "parent_frame_id": "room",
                "child_frame_id": format!("cube{i}"),
                "translation": {"x": v.x, "y": v.y, "z": v.z},
                "rotation": {"x": r.i, "y": r.j, "z": r.k, "w": r.w}}));
        }
        self.write(self.tf, t, &json!({ "transforms": transforms }));
        let cube = world.cube_position(0).unwrap_or_default();
        let err = machine.servo().map(|s| s.last_error).filter(|e| e.is_finite());
        let [vx, vy, vtheta] = world.walk_command();
        let bbox = machine
            .last_blob()
            .map(|b| json!({"x": b.bbox.x, "y": b.bbox.y, "w": b.bbox.w, "h": b.bbox.h, "area": b.area}));
        let [ox, oy, otheta] = world.odometry();
        let estimate = machine.cube_estimate().map(|c| json!({"x": c[0], "y": c[1]}));
        self.write(
            self.state,
            t,
            &json!({"t": t, "state": machine.state().name(), "attempt": machine.attempt(), "servo_error_px": err,
                    "temperature_c": world.temperature(), "cube_x": cube.x, "cube_y": cube.y, "cube_z": cube.z,
                    "walk_vx": vx, "walk_vy": vy, "walk_vtheta": vtheta, "blob": bbox,
                    "odometry": {"x": ox, "y": oy, "theta": otheta}, "cube_estimate": estimate}),
        );
        let new_events: Vec<serde_json::Value> =
            world.events().iter().skip(self.sim_events_written).map(sim_event_json).collect();
        self.sim_events_written += new_events.len();
        for e in &new_events {
            self.write(self.sim_events, t, e);
        }
        if let Some(tr) = transition {
            self.write(self.events, t, &json!({"t": tr.time, "from": format!("{:?}", tr.from), "to": format!("{:?}", tr.to), "attempt": tr.attempt}));
        }
    }
}

/// The suffix of an MCAP while it is being written.
pub const PART_SUFFIX: &str = ".part";

/// Removes a partial file when dropped, unless disarmed (so a panic unwinding through a
/// recording removes what it left).
struct PartFile {
    path: std::path::PathBuf,
    armed: bool,
}

impl Drop for PartFile {
    fn drop(&mut self) {
        if self.armed {
            // best effort: a file that cannot be removed is removed by the next ResultsDir::open
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Records `run` into the MCAP `path` so that `path` only ever holds a finished file: the
/// recording goes to `path` + [`PART_SUFFIX`] and is renamed to `path` once its summary is
/// written. When the recording fails, or `run` panics, the partial file is removed (and the
/// panic goes on).
pub fn record_to<R>(path: &std::path::Path, run: impl FnOnce(&mut McapRecorder) -> R) -> Result<R, String> {
    let mut part_name = path.as_os_str().to_owned();
    part_name.push(PART_SUFFIX);
    let mut part = PartFile { path: part_name.into(), armed: true };
    let mut rec = McapRecorder::create(&part.path)?;
    let out = run(&mut rec);
    rec.finish().map_err(|e| format!("{}: {e}", part.path.display()))?;
    std::fs::rename(&part.path, path).map_err(|e| format!("{}: {e}", path.display()))?;
    part.armed = false;
    Ok(out)
}

/// A simulator event as the `/sim/events` channel's JSON (`naopick.SimEvent`).
fn sim_event_json(e: &SimEvent) -> serde_json::Value {
    match e {
        SimEvent::Contact { t, cube, links, velocity } => json!({"t": t, "kind": "contact", "cube": cube,
            "links": links, "velocity": {"x": velocity[0], "y": velocity[1], "z": velocity[2]}}),
        SimEvent::Grasp { t, check } => json!({"t": t, "kind": "grasp_check", "cube": check.cube,
            "caught": check.caught,
            "in_hand": {"x": check.in_hand.x, "y": check.in_hand.y, "z": check.in_hand.z}}),
        SimEvent::Fell { t, temperature } => json!({"t": t, "kind": "fell", "temperature_c": temperature}),
    }
}

/// One `/state` message read back from a recording.
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
pub struct StateSample {
    /// Simulated time, s.
    pub t: f64,
    /// The machine's state name.
    pub state: String,
    /// The grasp attempt.
    pub attempt: u32,
}

/// What [`read_log`] reads back from a trial's MCAP.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrialLog {
    /// The `/state` messages, in file order.
    pub states: Vec<StateSample>,
    /// The number of `/events` messages (state transitions).
    pub transitions: usize,
    /// The number of `/camera/bottom` messages.
    pub images: usize,
}

/// A recording that could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReadError {
    /// Not a valid MCAP (or cut short).
    #[error("not a readable MCAP: {0}")]
    Mcap(String),
    /// A message on a known topic is not what the recorder writes.
    #[error("{topic}: message {index}: {why}")]
    Message {
        /// The topic.
        topic: String,
        /// Its index in the file.
        index: usize,
        /// What is wrong.
        why: String,
    },
}

/// The largest decompressed chunk [`read_log`] accepts, bytes (the recorder's chunks are far
/// smaller; a forged size must not make it allocate gigabytes).
pub const MAX_CHUNK_BYTES: u64 = 64 << 20;

/// The MCAP attachment record's opcode.
const OP_ATTACHMENT: u8 = 0x09;

/// Every top-level attachment record well-formed: mcap 0.26 slices an attachment's body
/// before checking its length and panics on a short one (found by the `mcap` fuzz target in
/// CI, kept in `fuzz/regressions/mcap`). The recorder writes no attachments; the other records
/// are left to the mcap crate. The walk stops at the first record it cannot frame.
fn check_attachments(bytes: &[u8]) -> Result<(), ReadError> {
    let bad = |why: &str| Err(ReadError::Mcap(format!("malformed attachment record: {why}")));
    let mut rest = bytes.get(8..).unwrap_or_default();
    while rest.len() >= 9 {
        let len = u64::from_le_bytes(rest[1..9].try_into().unwrap_or_default());
        if len > (rest.len() - 9) as u64 {
            return Ok(());
        }
        let body = &rest[9..9 + len as usize];
        if rest[0] == OP_ATTACHMENT {
            // log_time, create_time (u64 each), name and media type (u32 length + bytes),
            // data length (u64), data, crc (u32)
            let mut at = 16usize;
            for _ in 0..2 {
                let Some(n) = body.get(at..at + 4) else { return bad("cut short in its strings") };
                at += 4 + u32::from_le_bytes(n.try_into().unwrap_or_default()) as usize;
            }
            let Some(d) = body.get(at..at + 8) else { return bad("cut short before its data") };
            let data = u64::from_le_bytes(d.try_into().unwrap_or_default());
            let room = (body.len() as u64).saturating_sub(at as u64 + 8);
            if data.saturating_add(4) > room {
                return bad("its data and crc overrun the record");
            }
        }
        rest = &rest[9 + len as usize..];
    }
    Ok(())
}

/// A chunk's size within [`MAX_CHUNK_BYTES`], its content decompressible to that size, and
/// the records in it (opcode, u64 length, content) each within the content.
fn check_chunk(header: &mcap::records::ChunkHeader, data: &[u8]) -> Result<(), ReadError> {
    let bad = |why: String| Err(ReadError::Mcap(why));
    if header.uncompressed_size > MAX_CHUNK_BYTES {
        return bad(format!(
            "a chunk of {} bytes decompressed (at most {MAX_CHUNK_BYTES})",
            header.uncompressed_size
        ));
    }
    let content = match header.compression.as_str() {
        "" => std::borrow::Cow::Borrowed(data),
        "zstd" => match zstd::bulk::decompress(data, header.uncompressed_size as usize) {
            Ok(c) => std::borrow::Cow::Owned(c),
            Err(e) => return bad(format!("a chunk does not decompress: {e}")),
        },
        other => return bad(format!("chunk compression {other:?} is not supported")),
    };
    if content.len() as u64 != header.uncompressed_size {
        return bad("a chunk's size is not its header's".into());
    }
    let mut rest = &content[..];
    while !rest.is_empty() {
        let Some(len) = rest.get(1..9).map(|b| u64::from_le_bytes(b.try_into().unwrap_or_default())) else {
            return bad("a record cut short in a chunk".into());
        };
        if len > (rest.len() - 9) as u64 {
            return bad(format!("a record of {len} bytes in a chunk of {} bytes", content.len()));
        }
        rest = &rest[9 + len as usize..];
    }
    Ok(())
}

/// Reads a trial's recording back: its states, transitions and images (other topics are
/// skipped). A file that is not an MCAP, is cut short, or holds a `/state` message that is not
/// the recorder's JSON is an error.
pub fn read_log(bytes: &[u8]) -> Result<TrialLog, ReadError> {
    // Check every chunk before the mcap crate decompresses it: its size within bounds, and
    // every record inside it within the chunk (mcap 0.26 allocates what a record's length
    // field says, found by the `mcap` fuzz target: a forged length is an abort, not an error).
    let mcap_err = |e: mcap::McapError| ReadError::Mcap(e.to_string());
    check_attachments(bytes)?;
    for record in mcap::read::LinearReader::new(bytes).map_err(mcap_err)? {
        if let mcap::records::Record::Chunk { header, data } = record.map_err(mcap_err)? {
            check_chunk(&header, &data)?;
        }
    }
    let mut log = TrialLog::default();
    let stream = mcap::MessageStream::new(bytes).map_err(|e| ReadError::Mcap(e.to_string()))?;
    for (index, m) in stream.enumerate() {
        let m = m.map_err(|e| ReadError::Mcap(e.to_string()))?;
        match m.channel.topic.as_str() {
            "/state" => {
                let s: StateSample = serde_json::from_slice(&m.data).map_err(|e| ReadError::Message {
                    topic: "/state".into(),
                    index,
                    why: e.to_string(),
                })?;
                log.states.push(s);
            }
            "/events" => log.transitions += 1,
            "/camera/bottom" => log.images += 1,
            _ => {}
        }
    }
    Ok(log)
}
