//! Walk (§4.3) and FinePosition (§5.3): head tracking of the tracked blob and the walk
//! velocity, from the laws task's outputs ([`CycleInputs::laws`]), the walk's stop rule, and
//! the corrective steps to `p_o` measured on the floor.

use super::context::{Command, ControlError, CycleInputs, CycleOutputs, FrameInfo, Vision, VisionRequest};
use super::{Core, FailureReason, Next, SearchState, State};
use crate::laws::{head_and_walk, LawOutputs, StopCriterion};
use crate::robot::SensedState;
use nao_geom::camera::Pixel;
use nao_geom::object::object_position_in_nao;
use nao_geom::plane::desired_plane;
use nao_vision::Blob;

/// The walk's data: the stop rule's run (§4.3.4), the frames without the cube and where the
/// last frame put the cube.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct WalkState {
    stop: StopCriterion,
    lost_frames: u32,
    cube_in_nao: Option<[f64; 2]>,
}

/// Fine positioning's data (§5.3.2).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct FineState {
    /// Corrective steps taken.
    iterations: u32,
    /// The cube in the Nao frame at the last look.
    last_object: Option<[f64; 2]>,
    /// The last corrective step, m.
    commanded_step: [f64; 2],
    lost_frames: u32,
}

/// Pixels of the image: a blob covering more than a third of it is the background.
const IMAGE_PIXELS: u32 = 76_800;
/// The head counts as settled on the cube when it could still move less than this, rad.
const HEAD_SETTLED: f64 = 0.02;
/// Time given the head to follow before the next fine-positioning look, s.
const HEAD_FOLLOW_S: f64 = 0.1;

impl Core {
    /// The tracked blob, unless it is implausible for the specified object: a blob covering more
    /// than a third of the image, or more than 12 times the specified area, is the background
    /// winning the back projection (the thesis's "lost cube" failure, §5.7), not the cube.
    fn plausible(&self, vision: &Vision) -> Option<Blob> {
        let Vision::Tracked(Some(b)) = *vision else { return None };
        let too_big = b.area > IMAGE_PIXELS / 3
            || (self.specified_area > 0 && b.area > 12 * self.specified_area.max(200));
        (!too_big).then_some(b)
    }

    /// This cycle's plausible tracked blob and the laws task's outputs for it (head tracking,
    /// eq. 4.1, and the walk velocity, eq. 4.2–4.3), if the task ran on it. The laws task runs
    /// only on a plausible blob ([`Core::run_laws`]), so its outputs for the tracked blob are
    /// its verdict and the check is not made again; without them (no blob, an implausible
    /// one, the task dropped) the blob is checked here.
    fn tracked(&self, ctx: &CycleInputs) -> Option<(Blob, Option<LawOutputs>)> {
        if let (Vision::Tracked(Some(b)), Some(laws)) = (ctx.vision, ctx.laws) {
            if laws.blob_center == b.center {
                return Some((b, Some(laws)));
            }
        }
        self.plausible(&ctx.vision).map(|b| (b, None))
    }

    /// `laws`, with a failure of eq. 4.1 reported (the head holds).
    fn report_laws(laws: Option<LawOutputs>, out: &mut CycleOutputs) -> Option<LawOutputs> {
        if let Some(e) = laws?.head_error {
            out.error(ControlError::HeadControl(e));
        }
        laws
    }

    /// The laws task on this cycle's vision: the head and walk laws for the plausible tracked
    /// blob, from the sensed head angles ([`head_and_walk`], its step bounded by the width of
    /// the object as specified, the square root of the specified blob's area); `None` without
    /// one.
    pub(super) fn run_laws(&self, vision: &Vision, sensed: &SensedState) -> Option<LawOutputs> {
        let blob = self.plausible(vision)?;
        let p = &self.params;
        let width = (self.specified_area > 0).then(|| libm::sqrt(self.specified_area as f64));
        Some(head_and_walk(
            &self.camera,
            blob.center,
            width,
            (sensed.head_yaw, sensed.head_pitch),
            &p.head,
            &p.walk,
        ))
    }

    /// The cube's position on the floor in the Nao frame (§5.3.1).
    fn object_in_nao(&self, blob: &Blob, sensed: &SensedState) -> Result<[f64; 2], ControlError> {
        let floor =
            desired_plane(&sensed.torso_from_right_leg, 0.0).map_err(ControlError::FloorIntersection)?;
        let p = object_position_in_nao(
            &self.camera,
            Pixel::new(blob.center.0, blob.center.1),
            &floor,
            &sensed.torso_from_bottom_camera,
            &sensed.nao_from_torso,
        )
        .map_err(ControlError::FloorIntersection)?;
        Ok([p.x(), p.y()])
    }

    /// One more walk or fine-positioning frame without the cube; after `machine.lost_frames`
    /// of them the cube is lost: the machine searches again (§5.1, from its first pose) while
    /// it has `machine.walk_searches` left, and fails as "lost cube during walking" after that.
    ///
    /// Fine positioning is the walk's last part (§5.3), and after a failed grasp "the whole
    /// pick up procedure has to be repeated" (ch. 5): a grasp that knocked the cube beyond the
    /// fine-positioning look (the head at `fine.head_pitch` towards where it was) must find it
    /// again. Measured on the rigid-body robot (`examples/walk_lost.rs`, seeds 1–20, both
    /// parameter files): every "lost cube during walking" (9 and 13 of 20) was this case, the
    /// cube knocked 0.09–0.72 m by the grasp; none was lost during a walk.
    fn lost_walking(&mut self, lost_frames: &mut u32) -> Option<Next> {
        *lost_frames += 1;
        if *lost_frames < self.params.machine.lost_frames {
            return None;
        }
        if self.walk_searches < self.params.machine.walk_searches {
            self.walk_searches += 1;
            return Some(State::Search(SearchState::new()).into());
        }
        Some(State::Failed(FailureReason::LostCubeWhileWalking).into())
    }
}

impl WalkState {
    /// A walk with the stop rule's run at zero and the cube in view.
    pub fn new() -> Self {
        Self::default()
    }
    /// The stop rule's state.
    pub fn stop(&self) -> &StopCriterion {
        &self.stop
    }
    /// Consecutive frames without a plausible blob.
    pub fn lost_frames(&self) -> u32 {
        self.lost_frames
    }
    /// The controller's estimate of the cube on the floor in the Nao frame (x, y, m) from the
    /// last frame: the tracked blob's centre projected on the floor through the sensed head
    /// and legs (§5.3.1, as fine positioning measures it). `None` when that frame had no
    /// plausible blob or its ray missed the floor (the walk does not use it to steer: §4.3
    /// steers by the head angles alone; it is kept for analysis, Fig. 4.10).
    pub fn cube_in_nao(&self) -> Option<[f64; 2]> {
        self.cube_in_nao
    }

    pub(super) fn step(
        &mut self,
        core: &mut Core,
        ctx: &CycleInputs,
        out: &mut CycleOutputs,
    ) -> Option<Next> {
        core.new_frame(ctx)?;
        let Some((blob, laws)) = core.tracked(ctx) else {
            self.cube_in_nao = None;
            out.stop_walking();
            return core.lost_walking(&mut self.lost_frames);
        };
        self.lost_frames = 0;
        self.cube_in_nao = core.object_in_nao(&blob, &ctx.sensed).ok();
        let laws = Core::report_laws(laws, out)?;
        let (yaw, pitch) = laws.head;
        out.command(Command::SetHead { yaw, pitch });
        let (vx, vt) = laws.walk;
        if self.stop.update(vx, vt, &core.params.walk) {
            out.stop_walking();
            return Some(State::FinePosition(FineState::new()).into());
        }
        out.command(Command::WalkVelocity { vx, vy: 0.0, vtheta: vt });
        None
    }
}

/// Fine positioning looks once no step is running, on a frame captured after the settle time.
/// "No step" includes the walk's own: the walk that ended before fine positioning, and any
/// corrective step, report `moving` until their last step is down (on the rigid-body robot
/// the walking engine's planned steps outlast the command by its 0.8 s preview), and a look
/// taken while the feet still step measures the cube from a moving robot.
fn fine_look_due(core: &Core, now: f64, sensed: &SensedState, frame: Option<&FrameInfo>) -> bool {
    !core.is_waiting(now, sensed)
        && !sensed.moving
        && core.is_new(frame)
        && frame.is_some_and(|f| f.timestamp >= core.wait.until)
}

pub(super) fn fine_vision_request(
    core: &Core,
    now: f64,
    sensed: &SensedState,
    frame: Option<&FrameInfo>,
) -> VisionRequest {
    if fine_look_due(core, now, sensed, frame) {
        VisionRequest::Track
    } else {
        VisionRequest::None
    }
}

impl FineState {
    /// Fine positioning from no step and no previous look.
    pub fn new() -> Self {
        Self::default()
    }
    /// Corrective steps taken.
    pub fn iterations(&self) -> u32 {
        self.iterations
    }
    /// The cube in the Nao frame at the last look, m.
    pub fn last_object(&self) -> Option<[f64; 2]> {
        self.last_object
    }

    pub(super) fn step(
        &mut self,
        core: &mut Core,
        ctx: &CycleInputs,
        out: &mut CycleOutputs,
    ) -> Option<Next> {
        let (now, sensed) = (ctx.time, &ctx.sensed);
        if core.waiting(now, sensed) || sensed.moving {
            return None;
        }
        let frame = core.new_frame(ctx)?;
        if frame.timestamp < core.wait.until {
            return None;
        }
        let Some((blob, laws)) = core.tracked(ctx) else {
            return core.lost_walking(&mut self.lost_frames);
        };
        self.lost_frames = 0;
        // Keep the cube in view; measure only once the head has settled on it: at a joint
        // limit the remaining change is zero.
        let laws = Core::report_laws(laws, out)?;
        let (yaw, pitch) = laws.head;
        if libm::hypot(yaw - sensed.head_yaw, pitch - sensed.head_pitch) > HEAD_SETTLED {
            out.command(Command::SetHead { yaw, pitch });
            core.wait.until = now + HEAD_FOLLOW_S;
            return None;
        }
        let obj = match core.object_in_nao(&blob, sensed) {
            Ok(o) => o,
            Err(e) => {
                out.error(e);
                return None;
            }
        };
        if let Some(last) = self.last_object {
            let expect = [last[0] - self.commanded_step[0], last[1] - self.commanded_step[1]];
            if libm::hypot(obj[0] - expect[0], obj[1] - expect[1]) > core.params.machine.pushed_jump {
                return Some(State::Failed(FailureReason::PushedCubeAway).into());
            }
        }
        self.last_object = Some(obj);
        core.last_cube = Some(obj);
        let f = core.params.fine;
        let e = [obj[0] - f.target[0], obj[1] - f.target[1]];
        let n = libm::hypot(e[0], e[1]);
        if n <= f.tolerance {
            return Some(core.bow_when_cool(sensed).into());
        }
        if self.iterations >= f.max_iterations {
            return Some(State::Failed(FailureReason::FinePositionFailed).into());
        }
        self.iterations += 1;
        let scale = if n > f.max_step { f.max_step / n } else { 1.0 };
        self.commanded_step = [e[0] * scale, e[1] * scale];
        out.command(Command::WalkTo { dx: self.commanded_step[0], dy: self.commanded_step[1], dtheta: 0.0 });
        core.start_motion(now);
        None
    }
}

impl Core {
    /// At `p_o`: bow, or stand in Cool first while the hottest joint is above
    /// `machine.max_bow_temperature` (0: never).
    fn bow_when_cool(&self, sensed: &SensedState) -> State {
        if too_hot_to_bow(self.params.machine.max_bow_temperature, sensed) {
            State::Cool
        } else {
            State::BowDown
        }
    }
}

/// True when the check is on (`limit` > 0) and the hottest joint is above `limit`, °C.
fn too_hot_to_bow(limit: f64, sensed: &SensedState) -> bool {
    limit > 0.0 && sensed.max_joint_temperature > limit
}

/// Cool (§5.7's remedy for its fall): stand still at `p_o` until the hottest joint has cooled
/// to `machine.max_bow_temperature`, then bow. Standing, the arms hang without load, so the
/// support arm that carries the bow cools towards the room.
pub(super) fn cool(core: &mut Core, ctx: &CycleInputs) -> Option<Next> {
    (!too_hot_to_bow(core.params.machine.max_bow_temperature, &ctx.sensed)).then(|| State::BowDown.into())
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{blob_at, inputs, machine_in, standing, step_with_laws};
    use super::super::{Command, Event, PickUp, StateKind};
    use super::*;

    /// Walk with a hand-built blob at the head's target pixel (so the head holds) and the head
    /// pitched down 0.4 rad: v_x = 1 − exp(−5 (−0.4 + 0.43)) ≈ 0.139 < 0.21 and v_Θ = 0, so
    /// every step qualifies for the stop rule, which stops the walk on the 10th (§4.3.4).
    #[test]
    fn walk_stops_on_the_stop_rules_tenth_step() {
        let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
        let sensed = standing(0.0, 0.4);
        let blob = blob_at(160.0, 80.0, 900);
        let vx = 1.0 - libm::exp(-5.0 * (-0.4 + 0.43));
        for i in 1..=9u64 {
            let out = step_with_laws(&mut m, inputs(i as f64 / 15.0, sensed, i, Vision::Tracked(Some(blob))));
            assert_eq!(out.transition, None, "step {i}");
            let cmds: [Option<&Command>; 3] = [out.commands.get(0), out.commands.get(1), out.commands.get(2)];
            assert_eq!(cmds[0], Some(&Command::SetHead { yaw: 0.0, pitch: 0.4 }), "step {i}");
            let Some(&Command::WalkVelocity { vx: v, vy, vtheta }) = cmds[1] else {
                panic!("step {i}: {cmds:?}")
            };
            assert!((v - vx).abs() < 1e-12 && vy == 0.0 && vtheta == 0.0);
            assert_eq!(cmds[2], None);
        }
        let out = step_with_laws(&mut m, inputs(10.0 / 15.0, sensed, 10, Vision::Tracked(Some(blob))));
        assert_eq!(out.transition.map(|t| (t.from, t.to)), Some((StateKind::Walk, StateKind::FinePosition)));
        assert_eq!(out.commands.get(1), Some(&Command::WalkVelocity { vx: 0.0, vy: 0.0, vtheta: 0.0 }));
        assert_eq!(m.current(), &State::FinePosition(FineState::new()));
    }

    /// The walk commands the head and the walk only from the laws task's outputs for the
    /// blob it acts on: without them (the task did not run) or with another blob's, it
    /// commands nothing and its stop rule does not count the frame; it runs no law itself.
    #[test]
    fn walk_and_fine_positioning_act_on_the_laws_tasks_outputs_only() {
        let sensed = standing(0.0, 0.4);
        let blob = blob_at(200.0, 100.0, 900);
        let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
        let mut i = inputs(0.1, sensed, 1, Vision::Tracked(Some(blob)));
        let laws = m.run_laws(&i.vision, &sensed).expect("a plausible blob in Walk");
        let out = m.step(&i);
        assert!(out.commands.is_empty() && out.transition.is_none(), "{out:?}");
        let State::Walk(w) = m.current() else { panic!() };
        assert_eq!((w.stop().count(), w.lost_frames()), (0, 0), "seen, but no law output to act on");
        // another blob's outputs are not used either
        i = inputs(0.2, sensed, 2, Vision::Tracked(Some(blob)));
        i.laws = Some(LawOutputs { blob_center: (10.0, 10.0), ..laws });
        assert!(m.step(&i).commands.is_empty());
        // the outputs for this blob: exactly what the laws task computed is commanded
        i = inputs(0.3, sensed, 3, Vision::Tracked(Some(blob)));
        i.laws = Some(LawOutputs { head: (0.3, 0.1), walk: (0.5, -0.25), ..laws });
        let out = m.step(&i);
        assert_eq!(out.commands.get(0), Some(&Command::SetHead { yaw: 0.3, pitch: 0.1 }));
        assert_eq!(out.commands.get(1), Some(&Command::WalkVelocity { vx: 0.5, vy: 0.0, vtheta: -0.25 }));
        // fine positioning: no laws, no head command and no step
        let mut f = machine_in(State::FinePosition(FineState::new()), 0.0);
        let out = f.step(&inputs(0.5, sensed, 1, Vision::Tracked(Some(blob))));
        assert!(out.commands.is_empty() && out.transition.is_none(), "{out:?}");
        // the laws run only in the states that consume them
        let s = machine_in(State::Search(SearchState::new()), 0.0);
        assert_eq!(s.run_laws(&Vision::Tracked(Some(blob)), &sensed), None);
        assert_eq!(m.run_laws(&Vision::Tracked(None), &sensed), None);
    }

    /// The plausibility of the tracked blob is decided once a frame: the laws task's outputs
    /// for the tracked blob are its verdict (the step does not check again), and without them
    /// the step checks. Here a blob covering half the image (implausible) is acted on only
    /// when outputs for it are given, which the laws task itself never gives.
    #[test]
    fn the_laws_tasks_outputs_are_the_plausibility_verdict() {
        let sensed = standing(0.0, 0.4);
        let big = blob_at(160.0, 120.0, IMAGE_PIXELS / 2);
        let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
        assert_eq!(m.run_laws(&Vision::Tracked(Some(big)), &sensed), None, "the laws task rejects it");
        let out = m.step(&inputs(0.1, sensed, 1, Vision::Tracked(Some(big))));
        assert!(!out.commands.iter().any(|c| matches!(c, Command::SetHead { .. })), "{out:?}");
        let State::Walk(w) = m.current() else { panic!() };
        assert_eq!(w.lost_frames(), 1, "checked by the step without the laws' outputs");
        let good = blob_at(200.0, 100.0, 900);
        let laws = m.run_laws(&Vision::Tracked(Some(good)), &sensed).expect("a plausible blob");
        let mut i = inputs(0.2, sensed, 2, Vision::Tracked(Some(big)));
        i.laws = Some(LawOutputs { blob_center: big.center, ..laws });
        let out = m.step(&i);
        assert!(out.commands.iter().any(|c| matches!(c, Command::SetHead { .. })), "{out:?}");
        let State::Walk(w) = m.current() else { panic!() };
        assert_eq!(w.lost_frames(), 0, "the laws' outputs for it are the verdict");
    }

    /// `lost_frames` walk frames without the cube: the machine searches again (once, with the
    /// default `walk_searches` = 1) from the search's first pose; the next walk that loses it
    /// fails the trial.
    #[test]
    fn walk_ignores_a_frame_it_has_seen_and_searches_again_when_it_loses_the_cube() {
        let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
        let sensed = standing(0.0, 0.0);
        let lost = crate::params::ControlParams::default().machine.lost_frames as u64;
        for i in 1..lost {
            let out = m.step(&inputs(i as f64 / 15.0, sensed, i, Vision::Tracked(None)));
            assert_eq!(out.transition, None);
            assert_eq!(out.commands.get(0), Some(&Command::WalkVelocity { vx: 0.0, vy: 0.0, vtheta: 0.0 }));
            // the same frame again: nothing this cycle
            assert!(m
                .step(&inputs(i as f64 / 15.0 + 0.01, sensed, i, Vision::Tracked(None)))
                .commands
                .is_empty());
        }
        let out = m.step(&inputs(2.0, sensed, lost, Vision::Tracked(None)));
        assert_eq!(out.transition.map(|t| (t.from, t.to)), Some((StateKind::Walk, StateKind::Search)));
        assert_eq!(m.current(), &State::Search(SearchState::new()));
        assert_eq!(m.walk_searches(), 1);
        // found again (a later walk): the second loss fails the trial
        let mut m2 = m.clone();
        m2.enter(State::Walk(WalkState::new()).into(), 3.0);
        let mut last = None;
        for i in 1..=lost {
            last = m2.step(&inputs(3.0 + i as f64 / 15.0, sensed, 100 + i, Vision::Tracked(None))).transition;
        }
        assert_eq!(last.map(|t| t.to), Some(StateKind::Failed(FailureReason::LostCubeWhileWalking)));
        // with no searches allowed, the first loss fails (the thesis's Table 5.2 count)
        let mut p = crate::params::ControlParams::default();
        p.machine.walk_searches = 0;
        let mut m3 = PickUp::new(p, nao_geom::camera::BOTTOM_CAMERA_V33, nao_vision::Mode::Separable, 0.0);
        m3.enter(State::Walk(WalkState::new()).into(), 0.0);
        for i in 1..=lost {
            last = m3.step(&inputs(i as f64 / 15.0, sensed, i, Vision::Tracked(None))).transition;
        }
        assert_eq!(last.map(|t| t.to), Some(StateKind::Failed(FailureReason::LostCubeWhileWalking)));
    }

    /// Fine positioning that sees no cube for `lost_frames` frames (a failed grasp knocked it
    /// beyond the look) searches again while a walk search is left, and fails as "lost cube
    /// during walking" once it is used (before: it always failed).
    #[test]
    fn fine_positioning_searches_again_when_it_loses_the_cube() {
        let lost = crate::params::ControlParams::default().machine.lost_frames as u64;
        let sensed = standing(0.0, 0.5);
        let run = |m: &mut PickUp, t0: f64, seq0: u64| {
            let mut last = None;
            for i in 1..=lost {
                let out = m.step(&inputs(t0 + i as f64 / 15.0, sensed, seq0 + i, Vision::Tracked(None)));
                last = out.transition.or(last);
            }
            last.map(|t| t.to)
        };
        let mut m = machine_in(State::FinePosition(FineState::new()), 0.0);
        assert_eq!(run(&mut m, 0.0, 0), Some(StateKind::Search));
        assert_eq!(m.walk_searches(), 1);
        m.enter(State::FinePosition(FineState::new()).into(), 5.0);
        assert_eq!(run(&mut m, 5.0, 100), Some(StateKind::Failed(FailureReason::LostCubeWhileWalking)));
    }

    /// A duplicated delivery (the last frame's time stamp under a new sequence number) and a
    /// late one (an older time stamp) are not new observations: the walk neither steps nor
    /// counts them as frames without the cube; the next frame captured later is.
    #[test]
    fn walk_ignores_duplicated_and_late_frames() {
        let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
        let sensed = standing(0.0, 0.0);
        let at = |timestamp: f64, sequence: u64| {
            let mut i = inputs(timestamp + 0.01, sensed, sequence, Vision::Tracked(None));
            i.frame = Some(FrameInfo { timestamp, sequence });
            i
        };
        assert!(!m.step(&at(1.0, 5)).commands.is_empty(), "a new frame: the walk stops, the cube is missed");
        let lost = |m: &PickUp| match m.current() {
            State::Walk(w) => w.lost_frames(),
            other => panic!("{other:?}"),
        };
        assert_eq!(lost(&m), 1);
        let sensed_frame = |t, seq| Some(FrameInfo { timestamp: t, sequence: seq });
        for (t, seq) in [(1.0, 6), (0.9, 7), (0.5, 8), (1.2, 4), (f64::NAN, 9)] {
            assert_eq!(
                m.vision_request(t + 0.01, &sensed, sensed_frame(t, seq).as_ref()),
                VisionRequest::None
            );
            let out = m.step(&at(t, seq));
            assert!(out.commands.is_empty() && out.transition.is_none(), "({t}, {seq}): {out:?}");
        }
        assert_eq!(lost(&m), 1, "no duplicated or late frame counted");
        assert_eq!(m.vision_request(1.1, &sensed, sensed_frame(1.07, 10).as_ref()), VisionRequest::Track);
        m.step(&at(1.07, 10));
        assert_eq!(lost(&m), 2);
    }

    /// While the robot reports moving (the walk's last planned steps after its stop, or a
    /// corrective step's), fine positioning asks for no look and does nothing; once the robot
    /// stands still it looks at the next frame and steps towards `p_o`.
    #[test]
    fn fine_positioning_waits_while_the_robot_still_walks() {
        let mut m = machine_in(State::FinePosition(FineState::new()), 0.0);
        let mut sensed = standing(0.0, 0.5);
        sensed.moving = true;
        let blob = blob_at(160.0, 80.0, 900);
        let frame = |t: f64, sequence| Some(FrameInfo { timestamp: t, sequence });
        assert_eq!(m.vision_request(0.5, &sensed, frame(0.5, 1).as_ref()), VisionRequest::None);
        let out = step_with_laws(&mut m, inputs(0.5, sensed, 1, Vision::Tracked(Some(blob))));
        assert!(out.commands.is_empty() && out.transition.is_none(), "{out:?}");
        sensed.moving = false;
        assert_eq!(m.vision_request(0.6, &sensed, frame(0.6, 2).as_ref()), VisionRequest::Track);
        let out = step_with_laws(&mut m, inputs(0.6, sensed, 2, Vision::Tracked(Some(blob))));
        assert!(
            matches!(out.commands.get(0), Some(Command::WalkTo { .. })),
            "still: a corrective step, {out:?}"
        );
    }

    #[test]
    fn a_floor_intersection_failure_is_an_event_and_nothing_this_cycle() {
        let mut m = machine_in(State::FinePosition(FineState::new()), 0.0);
        // the head at the target already (blob at the target pixel), looking up: the ray
        // through the image's upper part never meets the floor
        let sensed = standing(0.0, -0.672);
        let out =
            step_with_laws(&mut m, inputs(0.5, sensed, 1, Vision::Tracked(Some(blob_at(160.0, 80.0, 900)))));
        assert_eq!(out.transition, None);
        assert!(out.commands.is_empty());
        assert!(
            matches!(out.events.get(0), Some(Event::Error(ControlError::FloorIntersection(_)))),
            "{:?}",
            out.events
        );
    }

    /// §5.7's remedy for its fall: at `p_o`, a robot whose hottest joint reads above
    /// `machine.max_bow_temperature` stands in Cool — no command, no vision — until it has
    /// cooled to it, then bows; with the check off (0, the thesis's controller) or a robot
    /// cool enough it bows at once; one that does not cool within `machine.cool_timeout_s`
    /// fails on Cool's time bound.
    #[test]
    fn a_hot_robot_cools_before_it_bows() {
        let at_p_o = |limit: f64, temperature: f64| {
            let mut m = machine_in(State::FinePosition(FineState::new()), 0.0);
            m.core.params.fine.tolerance = 10.0; // the first look is at p_o
            m.core.params.machine.max_bow_temperature = limit;
            let mut sensed = standing(0.0, 0.5);
            sensed.max_joint_temperature = temperature;
            let blob = blob_at(160.0, 80.0, 900);
            let out = step_with_laws(&mut m, inputs(0.5, sensed, 1, Vision::Tracked(Some(blob))));
            (m, out.transition.map(|t| t.to))
        };
        assert_eq!(at_p_o(0.0, 95.0).1, Some(StateKind::BowDown), "no check: the thesis's");
        assert_eq!(at_p_o(65.0, 65.0).1, Some(StateKind::BowDown), "at the limit");
        let (mut m, to) = at_p_o(65.0, 70.0);
        assert_eq!(to, Some(StateKind::Cool));
        let mut sensed = standing(0.0, 0.5);
        for (i, temperature) in [70.0, 68.0, 65.5].into_iter().enumerate() {
            sensed.max_joint_temperature = temperature;
            let t = 1.0 + i as f64;
            let frame = Some(FrameInfo { timestamp: t, sequence: 2 + i as u64 });
            assert_eq!(m.vision_request(t, &sensed, frame.as_ref()), VisionRequest::None);
            let out = m.step(&inputs(t, sensed, 2 + i as u64, Vision::None));
            assert!(out.commands.is_empty() && out.transition.is_none(), "{temperature} °C: {out:?}");
        }
        sensed.max_joint_temperature = 64.9;
        let out = m.step(&inputs(5.0, sensed, 9, Vision::None));
        assert_eq!(out.transition.map(|t| t.to), Some(StateKind::BowDown));
        // a robot that does not cool: Cool's time bound
        let (mut m, _) = at_p_o(65.0, 70.0);
        sensed.max_joint_temperature = 70.0;
        let late = 0.5 + m.params().machine.cool_timeout_s + 0.1;
        let out = m.step(&inputs(late, sensed, 3, Vision::None));
        assert_eq!(out.transition.map(|t| t.to), Some(StateKind::Failed(FailureReason::Timeout("Cool"))));
    }
}
