//! Why a trial loses the cube: runs trials and, when the machine loses the cube (Walk →
//! Search, or a "lost cube during walking" failure, which fine positioning also reports), prints
//! the last seconds before it: the state, the tracked blob (centre, area), where the cube truly
//! projects in the bottom camera (None: out of view), the head's target against its angle, the
//! torso's true roll and pitch, the cube relative to the robot (Nao frame) and its speed, and
//! the walk command.
//!
//! `cargo run --release -p nao-sim --example walk_lost -- [--physics dynamic|kinematic]
//! [--params FILE] [--sim-params FILE] [--every S] [--window S] [--transitions] [--trace T0 T1] SEED...` (defaults dynamic, the default control
//! parameters, a line every 0.2 s over the last 3 s). A summary line per trial (`SUMMARY`)
//! gives the result, each loss's classification (see [`classify`]) and, per walk, its duration,
//! the most frames in a row it had without the cube, the head's largest lag behind its target
//! and the torso's largest roll or pitch; `--transitions` also
//! prints every state transition with the robot's pose and the cube in the Nao frame.
//! `--trace T0 T1` prints every control step in [T0, T1]: the blob, the cube's true pixel,
//! the head's target and angle, the torso's yaw, the bottom camera's optical axis in the room
//! (yaw, elevation) and how far it moved since the last step (one frame, 67 ms).
//!
//! **Session 13, dynamic seeds 1–20, `assets/params_sim.toml`** (1581472): 4 walks of about 50
//! ended with the cube out of view (seed 4 walk 3, seeds 7, 16, 17 walk 1); the walks never fell
//! (all 3 falls were in StandUp). Three of the four (seeds 4, 7, 17) follow one pattern, in the
//! kinematic world too: after Specify the controller does not step for 1.8 s (the executive's
//! model-building work), then eq. 4.1 corrects the whole pixel error in one frame — the camera
//! axis moved 0.20–0.32 rad (60–100 px) between two frames — the tracker's window loses the
//! cube and the head swings ±0.15–0.3 rad a frame after floor blobs. The kinematic robot turns
//! its torso with the command at once and recovered on seed 17; the rigid one first turned
//! 1.2 s after the command (seeds 7, 16). Seed 16 was lost while turning in place: the torso's
//! yaw, the feet's mean yaw, moves only while a foot swings, at up to 1.75 rad/s (0.07–0.12 rad
//! a frame; 0.7 rad/s on average), and the blob drifted 20–36 px off the cube until lost.
//!
//! **Session 14** (0f40ab4 + the bounded head step, `nao-control` `HeadParams::max_step_widths`):
//! the frame after the stall is a fresh one (the robot stood still during it), so the stall
//! only delays the jump; the jump itself is eq. 4.1's whole change. Each walk's SUMMARY entry
//! now also gives the time from its start to its first command (`first`: 1.87 s in every walk
//! of seeds 1–20, both worlds: the model build, 225.6 M counted instructions = 0.90 G Geode
//! cycles) and `off N/M`: of the first M ≤ 15 frames from that command, the N whose blob lay
//! more than 20 px off the cube's true pixel (or the cube out of view). Seeds 1–20,
//! `params_sim.toml`: dynamic 92/477 without the bound, 12/461 with it; kinematic 42/308 and
//! 10/297. `--sim-params FILE` loads the simulator parameters (e.g. `assets/sim_flat.toml`).
mod common;

use nalgebra::Vector3;
use nao_control::{PickUp, StateKind, Transition};
use nao_sim::trial::{run_trial_in, world_of, Observer, RobotKind, TrialSetup};
use nao_sim::world::{SimParams, World};
use std::collections::VecDeque;

/// One observed control step.
#[derive(Clone, Debug)]
struct Sample {
    t: f64,
    state: &'static str,
    blob: Option<((f64, f64), u32)>,
    truth_px: Option<(f64, f64)>,
    head_target: (f64, f64),
    head: (f64, f64),
    roll_pitch: (f64, f64),
    cube_rel: (f64, f64),
    cube_speed: f64,
    command: [f64; 3],
    /// The bottom camera's optical axis in the room: (yaw, elevation), rad.
    camera_axis: (f64, f64),
    /// The torso's yaw in the room, rad.
    torso_yaw: f64,
}

struct Watch {
    history: VecDeque<Sample>,
    window: f64,
    every: f64,
    losses: Vec<String>,
    yaw_joint: usize,
    pitch_joint: usize,
    transitions: bool,
    /// Per walk: its duration (s), the most consecutive frames without the cube, the largest
    /// head lag (|target − angle| of yaw or pitch, rad), the largest torso roll or pitch (rad)
    /// and the time from its start to its first command (a head target or walk command other
    /// than at the start, s; `None` if it never commanded).
    walks: Vec<Walk>,
    /// `--trace T0 T1`: print every sample in that time span.
    trace: Option<(f64, f64)>,
    last_axis: Option<(f64, f64)>,
}

/// One walk's figures (see [`Watch::walks`]).
struct Walk {
    /// The start time until the walk ends, then its duration, s.
    duration: f64,
    lost: u32,
    lag: f64,
    tilt: f64,
    /// The head target and walk command at the start.
    start: ((f64, f64), [f64; 3]),
    first_command: Option<f64>,
    /// Of the first [`EARLY`] frames from the first command on: those whose tracked blob was
    /// off the cube (none, or its centre more than [`OFF_PX`] from the cube's true pixel, or
    /// the cube out of view), and how many were seen.
    early_off: u32,
    early_seen: u32,
}

/// Frames (1 s) after a walk's first command over which [`Walk::early_off`] counts.
const EARLY: u32 = 15;
/// A tracked blob farther than this from the cube's true pixel is off the cube, px.
const OFF_PX: f64 = 20.0;

fn sample(w: &World, m: &PickUp, yaw_joint: usize, pitch_joint: usize) -> Sample {
    let p = w.robot_pose();
    let c = w.cube_position(0).unwrap_or_else(Vector3::zeros);
    let (dx, dy) = (c.x - p[0], c.y - p[1]);
    let (s, co) = p[2].sin_cos();
    let torso = w.torso_in_room();
    let (roll, pitch, torso_yaw) = torso.rotation.euler_angles();
    let camera_axis = w.frame_in_room("CameraBottom_frame").map_or((0.0, 0.0), |c| {
        let a = c.rotation * Vector3::x();
        (a.y.atan2(a.x), a.z.atan2(a.xy().norm()))
    });
    let q = w.joint_angles();
    let tg = w.body().targets();
    Sample {
        t: w.time(),
        state: m.state().name(),
        blob: m.last_blob().map(|b| (b.center, b.area)),
        truth_px: w.project_room_point(c),
        head_target: (tg[yaw_joint], tg[pitch_joint]),
        head: (q[yaw_joint], q[pitch_joint]),
        roll_pitch: (roll, pitch),
        cube_rel: (co * dx + s * dy, -s * dx + co * dy),
        cube_speed: w.cube_velocity(0).map_or(0.0, |v| v.xy().norm()),
        command: w.walk_command(),
        camera_axis,
        torso_yaw,
    }
}

/// The loss's cause from the history: `kicked` when the cube moved faster than 5 cm/s in the
/// window (a foot or hand pushed it), `out-of-view` when the cube's true projection left the
/// image while the head lagged its target, `in-view-not-tracked` when the cube was in view but
/// the tracker lost it, `never-seen` when neither saw it in the window.
fn classify(h: &VecDeque<Sample>) -> String {
    let kicked = h.iter().map(|s| s.cube_speed).fold(0.0, f64::max);
    let last = h.back();
    let in_view_at_end = last.is_some_and(|s| s.truth_px.is_some());
    let first_out = h.iter().position(|s| s.truth_px.is_none());
    let lag = h
        .iter()
        .map(|s| (s.head_target.0 - s.head.0).abs().max((s.head_target.1 - s.head.1).abs()))
        .fold(0.0, f64::max);
    let tilt = h.iter().map(|s| s.roll_pitch.0.abs().max(s.roll_pitch.1.abs())).fold(0.0, f64::max);
    let cause = if kicked > 0.05 {
        "kicked"
    } else if !in_view_at_end {
        "out-of-view"
    } else {
        "in-view-not-tracked"
    };
    let rel = last.map_or((0.0, 0.0), |s| s.cube_rel);
    format!(
        "{cause} (cube speed max {kicked:.3} m/s, first out of view at {}, head lag max {lag:.3} rad, tilt max {tilt:.3} rad, cube at ({:.3}, {:.3}) m)",
        first_out.map_or("never".into(), |i| format!("{:.2} s", h[i].t)),
        rel.0,
        rel.1
    )
}

impl Observer for Watch {
    fn cycle(&mut self, w: &World, m: &PickUp, tr: Option<&Transition>) {
        let s = sample(w, m, self.yaw_joint, self.pitch_joint);
        if tr.is_some_and(|t| t.to == StateKind::Walk) {
            self.walks.push(Walk {
                duration: w.time(),
                lost: 0,
                lag: 0.0,
                tilt: 0.0,
                start: (s.head_target, s.command),
                first_command: None,
                early_off: 0,
                early_seen: 0,
            });
        }
        if let (nao_control::machine::State::Walk(ws), Some(last)) = (m.current(), self.walks.last_mut()) {
            last.lost = last.lost.max(ws.lost_frames());
            let lag = (s.head_target.0 - s.head.0).abs().max((s.head_target.1 - s.head.1).abs());
            last.lag = last.lag.max(lag);
            last.tilt = last.tilt.max(s.roll_pitch.0.abs().max(s.roll_pitch.1.abs()));
            if last.first_command.is_none() && (s.head_target, s.command) != last.start {
                last.first_command = Some(w.time() - last.duration);
            }
            if last.first_command.is_some() && last.early_seen < EARLY {
                last.early_seen += 1;
                let on = match (s.blob, s.truth_px) {
                    (Some(((bx, by), _)), Some((tx, ty))) => (bx - tx).hypot(by - ty) <= OFF_PX,
                    _ => false,
                };
                last.early_off += u32::from(!on);
            }
        }
        if tr.is_some_and(|t| t.from == StateKind::Walk) {
            if let Some(last) = self.walks.last_mut() {
                last.duration = w.time() - last.duration;
            }
        }
        if let Some((t0, t1)) = self.trace {
            if s.t >= t0 && s.t <= t1 {
                let (cy, ce) = self.last_axis.unwrap_or(s.camera_axis);
                println!(
                    "TRACE t {:6.2} {:<12} blob {:?} true {:?} head tgt ({:+.3},{:+.3}) is ({:+.3},{:+.3}) torso yaw {:+.3} camera axis ({:+.3},{:+.3}) moved ({:+.3},{:+.3}) rad cmd ({:+.2},{:+.2},{:+.2})",
                    s.t, s.state, s.blob, s.truth_px.map(|(x, y)| (x.round(), y.round())), s.head_target.0,
                    s.head_target.1, s.head.0, s.head.1, s.torso_yaw, s.camera_axis.0, s.camera_axis.1,
                    s.camera_axis.0 - cy, s.camera_axis.1 - ce, s.command[0], s.command[1], s.command[2]
                );
            }
        }
        self.last_axis = Some(s.camera_axis);
        self.history.push_back(s);
        while self.history.front().is_some_and(|f| w.time() - f.t > self.window) {
            self.history.pop_front();
        }
        let Some(tr) = tr else { return };
        if self.transitions {
            let s = self.history.back().cloned();
            if let Some(s) = s {
                let p = w.robot_pose();
                println!(
                    "  [{:6.2}] {} -> {} robot ({:+.3},{:+.3},{:+.2}) cube in Nao ({:+.3},{:+.3}) blob {:?} true px {:?} head ({:+.3},{:+.3})",
                    tr.time, tr.from.name(), tr.to.name(), p[0], p[1], p[2], s.cube_rel.0, s.cube_rel.1,
                    s.blob.map(|b| b.0), s.truth_px, s.head.0, s.head.1
                );
            }
        }
        let lost = matches!((tr.from, tr.to), (StateKind::Walk, StateKind::Search))
            || matches!(tr.to, StateKind::Failed(nao_control::FailureReason::LostCubeWhileWalking));
        if !lost {
            return;
        }
        println!("LOSS at {:.2} s, attempt {}, {} -> {}", tr.time, tr.attempt, tr.from.name(), tr.to.name());
        let mut next = f64::NEG_INFINITY;
        for s in &self.history {
            if s.t < next {
                continue;
            }
            next = s.t + self.every;
            let f = |o: Option<(f64, f64)>| {
                o.map_or("      none     ".into(), |(x, y)| format!("({x:6.1},{y:6.1})"))
            };
            println!(
                "  t {:6.2} {:<12} blob {} a {:5} true {} head tgt ({:+.3},{:+.3}) is ({:+.3},{:+.3}) rp ({:+.3},{:+.3}) cube ({:+.3},{:+.3}) v {:.3} cmd ({:+.2},{:+.2},{:+.2})",
                s.t,
                s.state,
                f(s.blob.map(|b| b.0)),
                s.blob.map_or(0, |b| b.1),
                f(s.truth_px),
                s.head_target.0,
                s.head_target.1,
                s.head.0,
                s.head.1,
                s.roll_pitch.0,
                s.roll_pitch.1,
                s.cube_rel.0,
                s.cube_rel.1,
                s.cube_speed,
                s.command[0],
                s.command[1],
                s.command[2]
            );
        }
        let c = classify(&self.history);
        println!("  => {} {c}", tr.from.name());
        self.losses.push(format!("{}@{:.1}s:{}", tr.from.name(), tr.time, c.split(' ').next().unwrap_or("")));
    }
}

fn main() {
    let (mut every, mut window) = (0.2, 3.0);
    let mut transitions = false;
    let mut trace = None;
    let mut sim = SimParams::kinematic();
    let common::args::ProbeArgs { physics, params, seeds } = common::args::ProbeArgs::parse(|flag, args| {
        match flag {
            "--transitions" => transitions = true,
            "--trace" => {
                let mut t = || args.next().and_then(|v| v.parse::<f64>().ok()).expect("--trace T0 T1");
                trace = Some((t(), t()));
            }
            "--sim-params" => {
                let f = args.next().expect("--sim-params FILE");
                sim = SimParams::load(std::path::Path::new(&f)).expect("simulator parameters");
            }
            "--every" => every = args.next().and_then(|v| v.parse().ok()).expect("--every S"),
            "--window" => window = args.next().and_then(|v| v.parse().ok()).expect("--window S"),
            _ => return false,
        }
        true
    });
    let sim = SimParams { physics, ..sim };
    for seed in seeds {
        let setup = TrialSetup::random(seed, RobotKind::Nominal);
        let mut w = world_of(&setup, &sim).expect("world");
        let model = nao_sim::model::RobotModel::nao_v33();
        let mut watch = Watch {
            history: VecDeque::new(),
            window,
            every,
            losses: Vec::new(),
            yaw_joint: model.joint("HeadYaw").expect("HeadYaw"),
            pitch_joint: model.joint("HeadPitch").expect("HeadPitch"),
            transitions,
            walks: Vec::new(),
            trace,
            last_axis: None,
        };
        let r = run_trial_in(&mut w, &params, Some(&mut watch), setup.time_limit);
        println!(
            "SUMMARY seed {seed} success {} attempts {} reason {:?} duration {:.1} losses [{}] walks (duration, most frames without the cube, head lag, torso tilt, first command, frames off the cube in the first second from it) {:?}",
            r.success,
            r.attempts,
            r.failure_reason.map(|f| f.name()),
            r.duration_s,
            watch.losses.join(", "),
            watch
                .walks
                .iter()
                .map(|k| format!(
                    "{:.1} s {} fr lag {:.3} tilt {:.3} first {} off {}/{}",
                    k.duration,
                    k.lost,
                    k.lag,
                    k.tilt,
                    k.first_command.map_or("never".into(), |f| format!("{f:.2} s")),
                    k.early_off,
                    k.early_seen
                ))
                .collect::<Vec<_>>()
        );
    }
}
