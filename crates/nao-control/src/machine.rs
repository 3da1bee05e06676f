//! The pick-up state machine of §5 (Fig. 5.1): Search → Specify → Walk → FinePosition →
//! BowDown → Grasp → SitUp → Check → (StandUp → FinePosition …) → Done | Failed(reason).
//!
//! Every state has a time bound, so the machine can never hang; every transition is
//! returned by [`PickUp::cycle`] as a [`Transition`] the caller can log.

use crate::ibvs::{estimate_interaction_inverse, Servo, ServoOutcome};
use crate::laws::{apply_head, head_control, walk_velocity, SearchPattern, SearchStep, StopCriterion};
use crate::params::ControlParams;
use crate::robot::{CameraId, Motion, Robot, SensedState};
use nao_geom::camera::{CameraModel, Pixel};
use nao_geom::frames::{Hand, Point3, RightLeg, Torso};
use nao_geom::object::{arm_roll, object_position_in_nao};
use nao_geom::plane::{desired_plane, Plane};
use nao_geom::thumb::{virtual_thumb, virtual_thumb_pixel};
use nao_vision::{find_saturated_blob, hand_check, BBox, Blob, Labeller, Mode, Tracker};

/// Why a pick-up failed (Table 5.2, plus the bounds this implementation adds).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum FailureReason {
    /// No saturated blob in any search pose of any sweep (§5.1).
    RoomEmpty,
    /// The tracker lost the cube while walking (§5.7).
    LostCubeWhileWalking,
    /// The walk did not end (the thesis's symptom of a pushed cube), or the cube's measured
    /// position jumped away during fine positioning.
    PushedCubeAway,
    /// The robot fell.
    Fell,
    /// After the last attempt the hand check found no cube in the hand.
    HandCheckFailed,
    /// Fine positioning did not reach `p_o` within its step bound.
    FinePositionFailed,
    /// A state exceeded its time bound (payload: the state's name).
    Timeout(&'static str),
}

/// The states, without their data.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum StateKind {
    /// Looking for a saturated blob (§5.1).
    Search,
    /// Building the object model (§4.2).
    Specify,
    /// Walking with head tracking (§4.3).
    Walk,
    /// Stepping to `p_o` (§5.3).
    FinePosition,
    /// Bowing down (§5.4).
    BowDown,
    /// Visual servoing and closing the hand (§5.5).
    Grasp,
    /// Sitting up to look at the hand (§5.5).
    SitUp,
    /// Checking the hand (§5.5).
    Check,
    /// Standing up for another attempt (§5.6).
    StandUp,
    /// The cube is in the hand.
    Done,
    /// Gave up.
    Failed(FailureReason),
}

impl StateKind {
    /// The state's name, for logs.
    pub fn name(&self) -> &'static str {
        match self {
            StateKind::Search => "Search",
            StateKind::Specify => "Specify",
            StateKind::Walk => "Walk",
            StateKind::FinePosition => "FinePosition",
            StateKind::BowDown => "BowDown",
            StateKind::Grasp => "Grasp",
            StateKind::SitUp => "SitUp",
            StateKind::Check => "Check",
            StateKind::StandUp => "StandUp",
            StateKind::Done => "Done",
            StateKind::Failed(_) => "Failed",
        }
    }
}

impl FailureReason {
    /// A short name, as in Table 5.2.
    pub fn name(&self) -> &'static str {
        match self {
            FailureReason::RoomEmpty => "room is empty",
            FailureReason::LostCubeWhileWalking => "lost cube during walking",
            FailureReason::PushedCubeAway => "Nao pushed the cube away",
            FailureReason::Fell => "Nao fell",
            FailureReason::HandCheckFailed => "hand is empty",
            FailureReason::FinePositionFailed => "fine positioning failed",
            FailureReason::Timeout(_) => "state timed out",
        }
    }
}

/// One transition, for logs.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Transition {
    /// State left.
    pub from: StateKind,
    /// State entered.
    pub to: StateKind,
    /// Robot time, s.
    pub time: f64,
    /// Grasp attempt (1-based) at the time of the transition.
    pub attempt: u32,
}

/// Steps inside the grasp state.
#[derive(Copy, Clone, Debug, PartialEq)]
enum GraspPhase {
    /// Find the cube in the bowed view and fix s*.
    Target,
    /// Hand to the start of the motion plane.
    Start,
    /// Exploration move k (0, 1) to estimate L̂⁻¹ (eq. 2.29).
    Explore(u8),
    /// The servo loop.
    Servo,
    /// Roll by −Φ, lift the support arm.
    Level,
    /// Move along the normal.
    Approach,
    /// Close the hand.
    Close,
}

/// The working data of the machine (fixed size; no allocation).
pub struct PickUp {
    params: ControlParams,
    camera: CameraModel,
    mode: Mode,
    state: StateKind,
    entered: f64,
    attempt: u32,
    wait_until: f64,
    busy: bool,
    last_seq: u64,
    search: SearchPattern,
    looking: bool,
    look_at: (f64, f64),
    specified_area: u32,
    stop: StopCriterion,
    lost: u32,
    fine_iterations: u32,
    last_object: Option<[f64; 2]>,
    commanded_step: [f64; 2],
    grasp: GraspPhase,
    servo: Option<Servo>,
    l_inv: [[f64; 2]; 2],
    explore_s: [[f64; 2]; 3],
    explore_p: [[f64; 2]; 3],
    next_servo: f64,
}

/// Settling time after a command before `moving` is trusted, s.
const COMMAND_LATENCY: f64 = 0.05;

impl PickUp {
    /// A machine in the Search state. `camera` is the bottom camera's calibration.
    pub fn new(params: ControlParams, camera: CameraModel, mode: Mode, now: f64) -> Self {
        let l_inv = params.grasp.interaction_inverse;
        Self {
            params,
            camera,
            mode,
            state: StateKind::Search,
            entered: now,
            attempt: 1,
            wait_until: now,
            busy: false,
            last_seq: u64::MAX,
            search: SearchPattern::default(),
            looking: false,
            look_at: (0.0, 0.0),
            specified_area: 0,
            stop: StopCriterion::default(),
            lost: 0,
            fine_iterations: 0,
            last_object: None,
            commanded_step: [0.0; 2],
            grasp: GraspPhase::Target,
            servo: None,
            l_inv,
            explore_s: [[0.0; 2]; 3],
            explore_p: [[0.0; 2]; 3],
            next_servo: now,
        }
    }

    /// The current state.
    pub fn state(&self) -> StateKind {
        self.state
    }
    /// The current grasp attempt (1-based).
    pub fn attempt(&self) -> u32 {
        self.attempt
    }
    /// True in Done or Failed.
    pub fn finished(&self) -> bool {
        matches!(self.state, StateKind::Done | StateKind::Failed(_))
    }
    /// The servo's state during Grasp (for logs).
    pub fn servo(&self) -> Option<&Servo> {
        self.servo.as_ref()
    }

    fn go(&mut self, to: StateKind, now: f64) -> Option<Transition> {
        let t = Transition { from: self.state, to, time: now, attempt: self.attempt };
        self.state = to;
        self.entered = now;
        self.busy = false;
        self.wait_until = now;
        Some(t)
    }

    fn time_bound(&self) -> f64 {
        let m = &self.params.machine;
        let g = &self.params.grasp;
        match self.state {
            StateKind::Search => m.search_timeout_s,
            StateKind::Walk => m.walk_timeout_s + 1.0,
            StateKind::FinePosition => 8.0 * (self.params.fine.max_iterations as f64 + 1.0),
            StateKind::Grasp => (g.max_steps as f64 + 4.0) * g.period_s + 6.0 * m.motion_timeout_s,
            _ => m.motion_timeout_s,
        }
    }

    /// Issues a command that takes time: wait until the robot reports it finished.
    fn start_motion(&mut self, now: f64) {
        self.busy = true;
        self.wait_until = now + COMMAND_LATENCY;
    }

    /// Plays a recorded motion once on entering the state; true when it has finished.
    fn motion_done<R: Robot>(
        &mut self,
        robot: &mut R,
        motion: Motion,
        now: f64,
        sensed: &SensedState,
    ) -> bool {
        if !self.busy {
            robot.play_motion(motion);
            self.start_motion(now);
            return false;
        }
        !self.waiting(now, sensed)
    }

    /// True while a started motion is still running.
    fn waiting(&mut self, now: f64, sensed: &SensedState) -> bool {
        if now < self.wait_until {
            return true;
        }
        if self.busy && sensed.moving {
            return true;
        }
        self.busy = false;
        false
    }

    /// One control cycle: read the robot, decide, command. Returns the transition taken, if any.
    pub fn cycle<R: Robot>(
        &mut self,
        robot: &mut R,
        tracker: &mut Tracker,
        labeller: &mut Labeller,
    ) -> Option<Transition> {
        if self.finished() {
            return None;
        }
        let now = robot.time();
        let sensed = robot.sensed();
        if sensed.fallen {
            robot.walk_velocity(0.0, 0.0, 0.0);
            return self.go(StateKind::Failed(FailureReason::Fell), now);
        }
        if now - self.entered > self.time_bound() {
            robot.walk_velocity(0.0, 0.0, 0.0);
            let reason = if self.state == StateKind::Walk {
                FailureReason::PushedCubeAway
            } else {
                FailureReason::Timeout(self.state.name())
            };
            return self.go(StateKind::Failed(reason), now);
        }
        match self.state {
            StateKind::Search => self.search(robot, labeller, now, &sensed),
            StateKind::Specify => self.specify(robot, tracker, labeller, now),
            StateKind::Walk => self.walk(robot, tracker, now, &sensed),
            StateKind::FinePosition => self.fine_position(robot, tracker, now, &sensed),
            StateKind::BowDown => {
                if !self.motion_done(robot, Motion::BowDown, now, &sensed) {
                    return None;
                }
                self.grasp = GraspPhase::Target;
                self.servo = None;
                self.lost = 0;
                self.go(StateKind::Grasp, now)
            }
            StateKind::Grasp => self.grasp(robot, tracker, now, &sensed),
            StateKind::SitUp => {
                if !self.motion_done(robot, Motion::SitUp, now, &sensed) {
                    return None;
                }
                self.go(StateKind::Check, now)
            }
            StateKind::Check => self.check(robot, labeller, now, &sensed),
            StateKind::StandUp => {
                if !self.busy {
                    robot.set_hand_open(true);
                }
                if !self.motion_done(robot, Motion::StandUp, now, &sensed) {
                    return None;
                }
                // Look back at where the cube was measured last (the recorded motions move the head).
                let yaw = self.last_object.map_or(0.0, |o| libm::atan2(o[1], o[0]));
                robot.set_head(yaw, self.params.fine.head_pitch);
                self.fine_iterations = 0;
                self.last_object = None;
                self.looking = false;
                self.lost = 0;
                let t = self.go(StateKind::FinePosition, now);
                self.wait_until = now + self.params.search.settle_s;
                t
            }
            StateKind::Done | StateKind::Failed(_) => None,
        }
    }

    fn new_frame<'r, R: Robot>(&mut self, robot: &'r R) -> Option<crate::robot::CameraFrame<'r>> {
        let f = robot.camera_frame(CameraId::Bottom)?;
        if f.sequence == self.last_seq {
            return None;
        }
        self.last_seq = f.sequence;
        Some(f)
    }

    fn search<R: Robot>(
        &mut self,
        robot: &mut R,
        labeller: &mut Labeller,
        now: f64,
        sensed: &SensedState,
    ) -> Option<Transition> {
        if self.waiting(now, sensed) {
            return None;
        }
        let p = self.params.search;
        if self.looking {
            let Some(frame) = self.new_frame(robot) else { return None };
            // look only once the head has arrived (a long head move outlasts the settle time)
            let arrived = (sensed.head_yaw - self.look_at.0).abs() < 0.03
                && (sensed.head_pitch - self.look_at.1).abs() < 0.03;
            if frame.timestamp < self.wait_until || !arrived {
                return None;
            }
            self.looking = false;
            if let Ok(Some(_)) =
                find_saturated_blob(&frame.image, BBox::FULL, p.min_saturation, p.min_area, labeller)
            {
                return self.go(StateKind::Specify, now);
            }
        }
        match self.search.next(&p) {
            SearchStep::Look { yaw, pitch } => {
                robot.set_head(yaw, pitch);
                let (lo_y, hi_y) = (self.params.head.yaw_limits[0], self.params.head.yaw_limits[1]);
                let (lo_p, hi_p) = (self.params.head.pitch_limits[0], self.params.head.pitch_limits[1]);
                self.look_at = (yaw.clamp(lo_y, hi_y), pitch.clamp(lo_p, hi_p));
                self.looking = true;
                self.busy = false;
                self.wait_until = now + p.settle_s;
                None
            }
            SearchStep::Turn(angle) => {
                robot.walk_to(0.0, 0.0, angle);
                self.start_motion(now);
                None
            }
            SearchStep::Exhausted => self.go(StateKind::Failed(FailureReason::RoomEmpty), now),
        }
    }

    fn specify<R: Robot>(
        &mut self,
        robot: &mut R,
        tracker: &mut Tracker,
        labeller: &mut Labeller,
        now: f64,
    ) -> Option<Transition> {
        let p = self.params.search;
        let Some(frame) = self.new_frame(robot) else { return None };
        match find_saturated_blob(&frame.image, BBox::FULL, p.min_saturation, p.min_area, labeller) {
            Ok(Some(blob)) if tracker.specify(&frame.image, blob.bbox, self.mode).is_ok() => {
                self.specified_area = blob.area;
                self.stop.reset();
                self.lost = 0;
                self.go(StateKind::Walk, now)
            }
            // The blob vanished between looking and specifying: search on.
            _ => self.go(StateKind::Search, now),
        }
    }

    /// The tracked blob, unless it is implausible for the specified object: a blob covering more
    /// than a third of the image, or more than 12 times the specified area, is the background
    /// winning the back projection (the thesis's "lost cube" failure, §5.7), not the cube.
    fn plausible(&self, blob: Option<Blob>) -> Option<Blob> {
        let b = blob?;
        let too_big =
            b.area > 76_800 / 3 || (self.specified_area > 0 && b.area > 12 * self.specified_area.max(200));
        (!too_big).then_some(b)
    }

    /// Head tracking (eq. 4.1) on a tracked blob; returns the new head angles.
    fn track_head<R: Robot>(&self, robot: &mut R, blob: &Blob, sensed: &SensedState) -> (f64, f64) {
        let center = Pixel::new(blob.center.0, blob.center.1);
        let delta = head_control(&self.camera, center, &self.params.head).unwrap_or((0.0, 0.0));
        let (yaw, pitch) = apply_head(sensed.head_yaw, sensed.head_pitch, delta, &self.params.head);
        robot.set_head(yaw, pitch);
        (yaw, pitch)
    }

    fn walk<R: Robot>(
        &mut self,
        robot: &mut R,
        tracker: &mut Tracker,
        now: f64,
        sensed: &SensedState,
    ) -> Option<Transition> {
        let Some(frame) = self.new_frame(robot) else { return None };
        match self.plausible(tracker.track(&frame.image)) {
            Some(blob) => {
                self.lost = 0;
                let (yaw, pitch) = self.track_head(robot, &blob, sensed);
                let (vx, vt) = walk_velocity(yaw, pitch, &self.params.walk);
                if self.stop.update(vx, vt, &self.params.walk) {
                    robot.walk_velocity(0.0, 0.0, 0.0);
                    self.fine_iterations = 0;
                    self.last_object = None;
                    self.looking = false;
                    return self.go(StateKind::FinePosition, now);
                }
                robot.walk_velocity(vx, 0.0, vt);
                None
            }
            None => {
                self.lost += 1;
                robot.walk_velocity(0.0, 0.0, 0.0);
                if self.lost >= self.params.machine.lost_frames {
                    return self.go(StateKind::Failed(FailureReason::LostCubeWhileWalking), now);
                }
                None
            }
        }
    }

    fn object_in_nao(&self, blob: &Blob, sensed: &SensedState) -> Option<[f64; 2]> {
        let floor = desired_plane(&sensed.torso_from_right_leg, 0.0).ok()?;
        let p = object_position_in_nao(
            &self.camera,
            Pixel::new(blob.center.0, blob.center.1),
            &floor,
            &sensed.torso_from_bottom_camera,
            &sensed.nao_from_torso,
        )
        .ok()?;
        Some([p.x(), p.y()])
    }

    fn fine_position<R: Robot>(
        &mut self,
        robot: &mut R,
        tracker: &mut Tracker,
        now: f64,
        sensed: &SensedState,
    ) -> Option<Transition> {
        if self.waiting(now, sensed) {
            return None;
        }
        let Some(frame) = self.new_frame(robot) else { return None };
        if frame.timestamp < self.wait_until {
            return None;
        }
        let Some(blob) = self.plausible(tracker.track(&frame.image)) else {
            self.lost += 1;
            if self.lost >= self.params.machine.lost_frames {
                return self.go(StateKind::Failed(FailureReason::LostCubeWhileWalking), now);
            }
            return None;
        };
        self.lost = 0;
        // Keep the cube in view; measure only once the head has settled on it.
        let center = Pixel::new(blob.center.0, blob.center.1);
        let delta = head_control(&self.camera, center, &self.params.head).unwrap_or((0.0, 0.0));
        // what the head can still do: at a joint limit the remaining change is zero
        let (yaw, pitch) = apply_head(sensed.head_yaw, sensed.head_pitch, delta, &self.params.head);
        let possible = (yaw - sensed.head_yaw, pitch - sensed.head_pitch);
        if libm::hypot(possible.0, possible.1) > 0.02 {
            self.track_head(robot, &blob, sensed);
            self.wait_until = now + 0.1;
            return None;
        }
        let Some(obj) = self.object_in_nao(&blob, sensed) else { return None };
        if let Some(last) = self.last_object {
            let expect = [last[0] - self.commanded_step[0], last[1] - self.commanded_step[1]];
            if libm::hypot(obj[0] - expect[0], obj[1] - expect[1]) > self.params.machine.pushed_jump {
                return self.go(StateKind::Failed(FailureReason::PushedCubeAway), now);
            }
        }
        self.last_object = Some(obj);
        let f = self.params.fine;
        let e = [obj[0] - f.target[0], obj[1] - f.target[1]];
        if libm::hypot(e[0], e[1]) <= f.tolerance {
            return self.go(StateKind::BowDown, now);
        }
        if self.fine_iterations >= f.max_iterations {
            return self.go(StateKind::Failed(FailureReason::FinePositionFailed), now);
        }
        self.fine_iterations += 1;
        let n = libm::hypot(e[0], e[1]);
        let scale = if n > f.max_step { f.max_step / n } else { 1.0 };
        self.commanded_step = [e[0] * scale, e[1] * scale];
        robot.walk_to(self.commanded_step[0], self.commanded_step[1], 0.0);
        self.start_motion(now);
        None
    }

    fn motion_plane(&self, sensed: &SensedState) -> Option<Plane<Torso>> {
        desired_plane(&sensed.torso_from_right_leg, self.params.grasp.motion_plane_height).ok()
    }

    fn thumb(&self) -> Point3<Hand> {
        let t = self.params.grasp.thumb_in_hand;
        Point3::new(t[0], t[1], t[2])
    }

    /// The virtual thumb's pixel (eq. 3.4–3.10): the feature s.
    fn feature(&self, sensed: &SensedState) -> Option<[f64; 2]> {
        let floor = desired_plane(&sensed.torso_from_right_leg, 0.0).ok()?;
        let o = virtual_thumb(&sensed.torso_from_hand, &self.thumb(), &floor).ok()?;
        let px = virtual_thumb_pixel(&self.camera, &sensed.torso_from_bottom_camera, &o).ok()?;
        Some([px.x, px.y])
    }

    /// Eq. 3.16, generalized: the point of the motion plane at in-plane coordinates (x, y).
    /// The thesis takes (x, y) in the torso frame and solves the plane equation for z, which is
    /// ill-posed once the torso leans far forward (the plane's normal then lies along the
    /// torso's x axis). Here (x, y) are coordinates along the right sole's x and y axes, which
    /// span planes parallel to the desired plane (§3.2); for an upright torso the two agree.
    fn on_plane(&self, xy: [f64; 2], sensed: &SensedState) -> Option<Point3<Torso>> {
        if !(xy[0].is_finite() && xy[1].is_finite()) {
            return None;
        }
        let p = Point3::<RightLeg>::new(xy[0], xy[1], self.params.grasp.motion_plane_height);
        Some(sensed.torso_from_right_leg * p)
    }

    fn attempt_failed(&mut self, now: f64) -> Option<Transition> {
        if self.attempt >= self.params.machine.max_attempts {
            return self.go(StateKind::Failed(FailureReason::HandCheckFailed), now);
        }
        self.attempt += 1;
        self.go(StateKind::StandUp, now)
    }

    fn grasp<R: Robot>(
        &mut self,
        robot: &mut R,
        tracker: &mut Tracker,
        now: f64,
        sensed: &SensedState,
    ) -> Option<Transition> {
        if self.waiting(now, sensed) {
            return None;
        }
        let g = self.params.grasp;
        let Some(plane) = self.motion_plane(sensed) else { return self.attempt_failed(now) };
        match self.grasp {
            GraspPhase::Target => {
                let Some(frame) = self.new_frame(robot) else { return None };
                match tracker.track(&frame.image) {
                    Some(b) => {
                        // §5.5 (with the thesis's typo corrected): bottom centre of the bbox + offset.
                        let target = [
                            b.bbox.x as f64 + b.bbox.w as f64 / 2.0 + g.target_offset_px[0],
                            (b.bbox.y + b.bbox.h) as f64 + g.target_offset_px[1],
                        ];
                        self.servo = Some(Servo::new(target, g.start_xy));
                        robot.set_hand_open(true);
                        self.grasp = GraspPhase::Start;
                        None
                    }
                    None => {
                        self.lost += 1;
                        if self.lost >= self.params.machine.lost_frames {
                            return self.attempt_failed(now);
                        }
                        None
                    }
                }
            }
            GraspPhase::Start => {
                let Some(p) = self.on_plane(g.start_xy, sensed) else { return self.attempt_failed(now) };
                robot.move_hand_to(p);
                self.start_motion(now);
                self.grasp = GraspPhase::Explore(0);
                None
            }
            GraspPhase::Explore(k) => {
                // Record the feature at the current hand position, then make the next move.
                let Some(s) = self.feature(sensed) else { return self.attempt_failed(now) };
                let moves = [[0.0, 0.0], [0.02, 0.0], [0.0, 0.02]];
                let k = k as usize;
                self.explore_s[k] = s;
                self.explore_p[k] = [g.start_xy[0] + moves[k][0], g.start_xy[1] + moves[k][1]];
                if k < 2 {
                    let next = [g.start_xy[0] + moves[k + 1][0], g.start_xy[1] + moves[k + 1][1]];
                    let Some(p) = self.on_plane(next, sensed) else { return self.attempt_failed(now) };
                    robot.move_hand_to(p);
                    self.start_motion(now);
                    self.grasp = GraspPhase::Explore(k as u8 + 1);
                    return None;
                }
                // Eq. 2.29 from the two moves, as velocities held for one period.
                let dv = [1, 2].map(|i| {
                    [
                        (self.explore_p[i][0] - self.explore_p[0][0]) / g.period_s,
                        (self.explore_p[i][1] - self.explore_p[0][1]) / g.period_s,
                    ]
                });
                let ds = [1, 2].map(|i| {
                    [self.explore_s[i][0] - self.explore_s[0][0], self.explore_s[i][1] - self.explore_s[0][1]]
                });
                self.l_inv = estimate_interaction_inverse(&dv, &ds).unwrap_or(g.interaction_inverse);
                if let Some(servo) = self.servo.as_mut() {
                    servo.position = self.explore_p[2];
                }
                self.grasp = GraspPhase::Servo;
                self.next_servo = now;
                None
            }
            GraspPhase::Servo => {
                if now < self.next_servo {
                    return None;
                }
                self.next_servo = now + g.period_s;
                let Some(s) = self.feature(sensed) else { return self.attempt_failed(now) };
                let l_inv = self.l_inv;
                let Some(servo) = self.servo.as_mut() else { return self.attempt_failed(now) };
                match servo.step(s, &l_inv, g.lambda, g.period_s, g.error_threshold_px, g.max_steps) {
                    ServoOutcome::Move(xy) => {
                        if !sensed.last_hand_target_reachable {
                            return self.attempt_failed(now);
                        }
                        let Some(p) = self.on_plane(xy, sensed) else { return self.attempt_failed(now) };
                        robot.move_hand_to(p);
                        None
                    }
                    ServoOutcome::Converged => {
                        self.grasp = GraspPhase::Level;
                        None
                    }
                    ServoOutcome::GaveUp => self.attempt_failed(now),
                }
            }
            GraspPhase::Level => {
                let floor = desired_plane(&sensed.torso_from_right_leg, 0.0).ok();
                if let Some(phi) = floor.and_then(|f| arm_roll(&f, &sensed.torso_from_hand).ok()) {
                    robot.roll_hand(-phi);
                }
                robot.lift_support_arm(g.support_arm_lift);
                self.start_motion(now);
                self.grasp = GraspPhase::Approach;
                None
            }
            GraspPhase::Approach => {
                let thumb = sensed.torso_from_hand * self.thumb();
                let n = plane.normal();
                robot.move_hand_to(thumb - n.scale(g.approach));
                self.start_motion(now);
                self.grasp = GraspPhase::Close;
                None
            }
            GraspPhase::Close => {
                robot.set_hand_open(false);
                self.start_motion(now);
                self.wait_until = now + 0.5;
                self.go(StateKind::SitUp, now)
            }
        }
    }

    fn check<R: Robot>(
        &mut self,
        robot: &mut R,
        labeller: &mut Labeller,
        now: f64,
        sensed: &SensedState,
    ) -> Option<Transition> {
        let Some(frame) = self.new_frame(robot) else { return None };
        let hc = self.params.hand_check;
        // The hand's image region: the projected thumb tip ± the configured half size.
        let thumb = sensed.torso_from_hand * self.thumb();
        let in_cam = sensed.torso_from_bottom_camera.inverse() * thumb;
        let center = self.camera.project(&(nao_geom::frames::optical_from_camera() * in_cam)).ok();
        let region = center.and_then(|c| {
            let h = hc.region_half_size as f64;
            let x0 = (c.x - h).clamp(0.0, 319.0) as u16;
            let y0 = (c.y - h).clamp(0.0, 239.0) as u16;
            let x1 = (c.x + h).clamp(1.0, 320.0) as u16;
            let y1 = (c.y + h).clamp(1.0, 240.0) as u16;
            BBox::new(x0, y0, x1.saturating_sub(x0), y1.saturating_sub(y0)).validate().ok()
        });
        let held = region
            .and_then(|r| hand_check(&frame.image, r, hc.min_saturation, hc.min_area, labeller).ok())
            .is_some_and(|c| c.held);
        if held {
            self.go(StateKind::Done, now)
        } else {
            self.attempt_failed(now)
        }
    }
}
