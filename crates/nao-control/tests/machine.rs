//! The pick-up state machine against a scripted fake robot: a flat floor with one blue cube,
//! rendered into YUYV frames by the same camera model the controller uses, a walk that moves
//! the cube relative to the robot, and a hand that holds the cube when scripted to.
//!
//! The machine runs as the trials run it: under its executive ([`Controller::tick`], one call
//! per 1/30 s tick, with the robot's latencies and the measured costs): the camera task takes
//! the frame (the fake renders it at that tick), the vision task processes it a tick later,
//! the laws task computes the head and walk commands, the IBVS task releases the servo every
//! 300 ms, and the state machine consumes them. The commands act at the end of their tick.

use nao_control::executive::{Clock, Controller, CostModel, Latency, CONTROL, IBVS, LAWS, TICKS_PER_SECOND};
use nao_control::machine::apply_command;
use nao_control::robot::{CameraFrame, CameraId, Motion, Robot, SensedState};
use nao_control::{ControlParams, FailureReason, PickUp, StateKind};
use nao_geom::camera::BOTTOM_CAMERA_V33;
use nao_geom::frames::{optical_from_camera, Camera, Hand, Isometry, Nao, Point3, RightLeg, Torso};
use nao_vision::frame::YUYV_BYTES;
use nao_vision::histogram::BINS;
use nao_vision::{Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};

/// One executive tick, s.
const DT: f64 = 1.0 / TICKS_PER_SECOND as f64;
const TORSO_HEIGHT: f64 = 0.33;

#[derive(Clone, Copy, Default)]
struct Script {
    /// No cube at all.
    empty_room: bool,
    /// The cube vanishes after this time.
    vanish_at: Option<f64>,
    /// The cube is hidden (not drawn) between these times.
    hidden: Option<(f64, f64)>,
    /// The cube moves ahead of the robot as it walks (pushed).
    pushed: bool,
    /// Fall when bowing down.
    fall_on_bow: bool,
    /// The close of this attempt holds the cube (1-based); None = never.
    hold_on_close: Option<u32>,
}

struct Fake {
    t: f64,
    seq: u64,
    /// When the current frame was taken (the camera task's tick).
    frame_t: f64,
    cube: Option<[f64; 2]>, // in the Nao frame
    head: (f64, f64),
    moving_until: f64,
    fallen: bool,
    holding: bool,
    sitting: bool,
    bowed: bool,
    closes: u32,
    thumb_target: Point3<Torso>,
    script: Script,
    frame: Vec<u8>,
    walk_cmd: (f64, f64, f64),
    transitions: Vec<(StateKind, StateKind, u32)>,
}

impl Fake {
    fn new(cube: [f64; 2], script: Script) -> Self {
        let mut f = Self {
            t: 0.0,
            seq: 0,
            frame_t: 0.0,
            cube: if script.empty_room { None } else { Some(cube) },
            head: (0.0, 0.0),
            moving_until: 0.0,
            fallen: false,
            holding: false,
            sitting: false,
            bowed: false,
            closes: 0,
            thumb_target: Point3::new(0.15, -0.1, -0.2),
            script,
            frame: vec![0; YUYV_BYTES],
            walk_cmd: (0.0, 0.0, 0.0),
            transitions: Vec::new(),
        };
        f.render();
        f
    }

    fn torso_from_camera(&self) -> Isometry<Camera, Torso> {
        let neck = Isometry::<Torso, Torso>::from_xyz_rpy([0.0, 0.0, 0.1265], [0.0, 0.0, self.head.0]);
        let pitch = Isometry::<Torso, Torso>::from_xyz_rpy([0.0, 0.0, 0.0], [0.0, self.head.1, 0.0]);
        let cam = Isometry::<Camera, Torso>::from_xyz_rpy([0.0488, 0.0, 0.02381], [0.0, 0.6981, 0.0]);
        neck * pitch * cam
    }
    /// Standing: upright at 0.33 m. Bowed (§5.4): torso lowered and pitched 1 rad forward.
    fn nao_from_torso(&self) -> Isometry<Torso, Nao> {
        if self.bowed {
            Isometry::from_xyz_rpy([0.05, 0.0, 0.20], [0.0, 1.0, 0.0])
        } else {
            Isometry::from_translation(0.0, 0.0, TORSO_HEIGHT)
        }
    }
    fn torso_from_right_leg(&self) -> Isometry<RightLeg, Torso> {
        self.nao_from_torso().inverse() * Isometry::<RightLeg, Nao>::from_translation(0.0, -0.05, 0.0)
    }
    fn torso_from_hand(&self) -> Isometry<Hand, Torso> {
        let thumb = ControlParams::default().grasp.thumb_in_hand;
        let t = self.thumb_target;
        Isometry::from_translation(t.x() - thumb[0], t.y() - thumb[1], t.z() - thumb[2])
    }

    fn project(&self, p: Point3<Nao>) -> Option<(f64, f64, f64)> {
        let in_cam = (self.nao_from_torso() * self.torso_from_camera()).inverse() * p;
        let opt = optical_from_camera() * in_cam;
        let px = BOTTOM_CAMERA_V33.project_in_domain(&opt).ok()?;
        Some((px.x, px.y, opt.z()))
    }

    fn render(&mut self) {
        for px in self.frame.chunks_exact_mut(4) {
            px.copy_from_slice(&[120, 128, 121, 128]);
        }
        let blob = |cx: f64, cy: f64, half: f64, frame: &mut Vec<u8>| {
            for y in (cy - half).max(0.0) as usize..((cy + half).clamp(0.0, 240.0)) as usize {
                for x in
                    ((cx - half).max(0.0) as usize & !1..((cx + half).clamp(0.0, 320.0)) as usize).step_by(2)
                {
                    let i = y * 640 + x * 2;
                    frame[i..i + 4].copy_from_slice(&[60, 210, 62, 110]);
                }
            }
        };
        if self.holding {
            let thumb = self.nao_from_torso() * self.thumb_target;
            if let Some((x, y, z)) = self.project(thumb) {
                blob(x, y, (0.03 * 380.0 / z).max(8.0), &mut self.frame);
            }
        } else if let (false, Some(c)) = (self.sitting, self.cube) {
            let hidden = self.script.hidden.is_some_and(|(a, b)| (a..b).contains(&self.t));
            if self.script.vanish_at.is_none_or(|t| self.t < t) && !hidden {
                if let Some((x, y, z)) = self.project(Point3::new(c[0], c[1], 0.03)) {
                    blob(x, y, (0.04 * 380.0 / z).max(6.0), &mut self.frame);
                }
            }
        }
    }

    /// The camera task: a frame of the scene as it is now.
    fn capture(&mut self) {
        self.seq += 1;
        self.frame_t = self.t;
        self.render();
    }

    /// One tick of the world: the walk moves the cube.
    fn advance(&mut self, tick: u64) {
        self.t = Clock::tick_s(tick);
        let (vx, vy, vt) = self.walk_cmd;
        if let Some(c) = self.cube.as_mut() {
            if self.script.pushed {
                // the cube is pushed ahead: it stays at the same distance
            } else {
                let (dx, dy, dth) = (vx * 0.0952 * DT, vy * 0.05 * DT, vt * 0.83 * DT);
                let (x, y) = (c[0] - dx, c[1] - dy);
                let (s, co) = dth.sin_cos();
                *c = [co * x + s * y, -s * x + co * y];
            }
        }
    }
}

impl Robot for Fake {
    fn time(&self) -> f64 {
        self.t
    }
    fn camera_frame(&self, camera: CameraId) -> Option<CameraFrame<'_>> {
        assert_eq!(camera, CameraId::Bottom);
        if self.seq == 0 {
            return None;
        }
        Some(CameraFrame {
            image: YuyvFrame::new(&self.frame).ok()?,
            timestamp: self.frame_t,
            sequence: self.seq,
        })
    }
    fn sensed(&self) -> SensedState {
        SensedState {
            head_yaw: self.head.0,
            head_pitch: self.head.1,
            torso_from_bottom_camera: self.torso_from_camera(),
            torso_from_hand: self.torso_from_hand(),
            torso_from_right_leg: self.torso_from_right_leg(),
            nao_from_torso: self.nao_from_torso(),
            moving: self.t < self.moving_until,
            fallen: self.fallen,
            last_hand_target_reachable: true,
            right_hand_opening: 1.0,
            max_joint_temperature: 0.0,
        }
    }
    fn set_head(&mut self, yaw: f64, pitch: f64) {
        self.head = (yaw.clamp(-2.0857, 2.0857), pitch.clamp(-0.672, 0.5149));
    }
    fn walk_velocity(&mut self, vx: f64, vy: f64, vtheta: f64) {
        self.walk_cmd = (vx, vy, vtheta);
    }
    fn walk_to(&mut self, dx: f64, dy: f64, dtheta: f64) {
        if let Some(c) = self.cube.as_mut() {
            let (x, y) = (c[0] - dx, c[1] - dy);
            let (s, co) = dtheta.sin_cos();
            *c = [co * x + s * y, -s * x + co * y];
        }
        self.moving_until = self.t + 0.5 + dtheta.abs();
    }
    fn move_hand_to(&mut self, target: Point3<Torso>) {
        self.thumb_target = target;
        self.moving_until = self.t + 0.2;
    }
    fn roll_hand(&mut self, _angle: f64) {}
    fn lift_support_arm(&mut self, _dz: f64) {}
    fn set_hand_open(&mut self, open: bool) {
        if !open {
            self.closes += 1;
            let thumb = self.nao_from_torso() * self.thumb_target;
            // Held when the thumb closes on the near side of the 4 cm cube within the hand's
            // opening (≤ 6 cm in front of its near face) and no more than 3 cm to the side.
            let near = self.cube.is_some_and(|c| {
                let gap = (c[0] - 0.02) - thumb.x();
                (-0.01..=0.06).contains(&gap) && (c[1] - thumb.y()).abs() <= 0.03
            });
            self.holding = near && self.script.hold_on_close == Some(self.closes);
            if std::env::var("FAKE_DEBUG").is_ok() {
                eprintln!("close {}: thumb {:?} cube {:?} near {near}", self.closes, thumb, self.cube);
            }
        } else {
            self.holding = false;
        }
    }
    fn play_motion(&mut self, motion: Motion) {
        self.moving_until = self.t + 2.0;
        self.sitting = motion == Motion::SitUp;
        self.bowed = motion == Motion::BowDown;
        if self.bowed {
            // the recorded bow-down motion ends with the head pitched up to look at the feet
            self.head = (0.0, -0.5);
        }
        if motion == Motion::BowDown && self.script.fall_on_bow {
            self.fallen = true;
        }
    }
}

/// A trial of the fake under the executive, for at most 20 min; the state it ended in, the
/// attempt, the fake and the controller (its counters).
fn run(cube: [f64; 2], script: Script) -> (StateKind, u32, Fake, Controller) {
    let mut robot = Fake::new(cube, script);
    let mut hue = [0.0f32; BINS];
    hue[0] = 1.0;
    let model = ObjectModel::from_counts(hue, hue, [[1.0; BINS]; BINS], Mode::Separable).unwrap();
    let mut tracker = Box::new(Tracker::new(model, TrackerParams::default()));
    let mut labeller = Box::new(Labeller::new());
    let machine = PickUp::new(ControlParams::default(), BOTTOM_CAMERA_V33, Mode::Separable, 0.0);
    let mut ctl = Controller::new(machine, Latency::ROBOT, CostModel::MEASURED).unwrap();
    for k in 0..20 * 60 * TICKS_PER_SECOND {
        robot.advance(k);
        if std::env::var("FAKE_DEBUG").is_ok() && k % 30 == 0 {
            let proj = robot.cube.and_then(|c| robot.project(Point3::new(c[0], c[1], 0.03)));
            eprintln!(
                "t {:.1} {:?} cube {:?} head {:?} walk {:?} proj {:?}",
                robot.t,
                ctl.machine().state(),
                robot.cube,
                robot.head,
                robot.walk_cmd,
                proj,
            );
        }
        let out = ctl.tick(&mut robot, &mut tracker, &mut labeller, Fake::capture);
        out.outputs.commands.iter().for_each(|c| apply_command(&mut robot, c));
        if let Some(t) = out.outputs.transition {
            robot.transitions.push((t.from, t.to, t.attempt));
        }
        if ctl.machine().finished() {
            break;
        }
    }
    let m = ctl.machine();
    assert!(m.finished(), "the machine must end (bounded states); stuck in {:?}", m.state());
    (m.state(), m.attempt(), robot, ctl)
}

fn visited(robot: &Fake, s: StateKind) -> bool {
    robot.transitions.iter().any(|(_, to, _)| *to == s)
}

#[test]
fn success_first_time() {
    let (state, attempt, robot, ctl) =
        run([0.9, 0.25], Script { hold_on_close: Some(1), ..Script::default() });
    assert_eq!(state, StateKind::Done, "{:?}", robot.transitions);
    assert_eq!(attempt, 1);
    for s in [
        StateKind::Specify,
        StateKind::Walk,
        StateKind::FinePosition,
        StateKind::BowDown,
        StateKind::Grasp,
        StateKind::SitUp,
        StateKind::Check,
    ] {
        assert!(visited(&robot, s), "never entered {s:?}: {:?}", robot.transitions);
    }
    // the hand closed near the cube: within 6 cm in the fake's criterion
    assert!(robot.holding);
    // every task ran as its own task of the executive, at its measured cost and on time
    let (ex, c) = (ctl.executive(), CostModel::MEASURED);
    assert_eq!(ex.stats(LAWS).worst_cycles, c.laws, "the laws ran on tracked blobs");
    assert_eq!(ex.stats(CONTROL).worst_cycles, c.control);
    assert_eq!(ex.stats(IBVS).worst_cycles, c.ibvs, "the servo was released by the executive");
    assert_eq!(ctl.overruns(), 0);
    assert!(
        ctl.frames() > 100 && ctl.ticks() >= 2 * ctl.frames(),
        "{} frames, {} ticks",
        ctl.frames(),
        ctl.ticks()
    );
}

#[test]
fn success_on_second_and_third_attempt() {
    for n in [2u32, 3] {
        let (state, attempt, robot, _) =
            run([0.8, -0.2], Script { hold_on_close: Some(n), ..Script::default() });
        assert_eq!(state, StateKind::Done, "attempt {n}: {:?}", robot.transitions);
        assert_eq!(attempt, n);
        assert!(visited(&robot, StateKind::StandUp));
    }
}

#[test]
fn each_failure_reason() {
    let cases = [
        (Script { empty_room: true, ..Script::default() }, FailureReason::RoomEmpty),
        (
            Script { vanish_at: Some(4.0), hold_on_close: Some(1), ..Script::default() },
            FailureReason::LostCubeWhileWalking,
        ),
        (Script { pushed: true, hold_on_close: Some(1), ..Script::default() }, FailureReason::PushedCubeAway),
        (Script { fall_on_bow: true, hold_on_close: Some(1), ..Script::default() }, FailureReason::Fell),
        (Script { hold_on_close: None, ..Script::default() }, FailureReason::HandCheckFailed),
    ];
    for (script, reason) in cases {
        let (state, attempt, robot, _) = run([1.0, 0.1], script);
        assert_eq!(state, StateKind::Failed(reason), "{:?}", robot.transitions);
        if reason == FailureReason::LostCubeWhileWalking {
            assert!(
                robot.transitions.contains(&(StateKind::Walk, StateKind::Search, 1)),
                "lost only after a search: {:?}",
                robot.transitions
            );
        }
        if reason == FailureReason::HandCheckFailed {
            assert_eq!(attempt, 3, "three attempts before giving up");
        }
    }
}

/// The cube hidden for 2 s while walking: the walk loses it, searches again (§5.1), finds it,
/// specifies it anew and picks it up.
#[test]
fn a_cube_lost_while_walking_is_searched_for_and_picked_up() {
    let (state, _, robot, _) =
        run([1.0, 0.1], Script { hidden: Some((4.0, 6.0)), hold_on_close: Some(1), ..Script::default() });
    assert_eq!(state, StateKind::Done, "{:?}", robot.transitions);
    let walk_search =
        robot.transitions.iter().position(|t| (t.0, t.1) == (StateKind::Walk, StateKind::Search));
    let walk_search = walk_search.expect("the walk lost the cube and searched");
    assert!(
        robot.transitions[walk_search..].iter().any(|t| (t.0, t.1) == (StateKind::Specify, StateKind::Walk)),
        "found and walked to again: {:?}",
        robot.transitions
    );
}
