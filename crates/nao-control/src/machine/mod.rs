//! The pick-up state machine of §5 (Fig. 5.1) itself: its [`State`]s with their data, the one
//! entry function every transition goes through, the time bounds and the dispatch of a step.
//!
//! Search → Specify → Walk → FinePosition → (Cool →) BowDown → Grasp → SitUp → Check →
//! (StandUp → FinePosition …) → Done | Failed(reason); a walk that loses the cube searches
//! again (Walk → Search, at most `machine.walk_searches` times); a robot too hot to bow
//! (`machine.max_bow_temperature`) stands in Cool first.
//!
//! Every state has a time bound, so the machine can never hang. A cycle is a pure step,
//! [`PickUp::step`], from one [`CycleInputs`] (time, sensed state, frame, vision result) to
//! one [`CycleOutputs`] (commands, the [`Transition`] taken, [`Event`]s), so a state can be
//! run in a test with a hand-built context; [`PickUp::cycle`] is the adapter that gathers
//! the inputs from a [`Robot`](crate::robot::Robot) and applies the commands.
//!
//! The states live in one file per stage: [`search`] (Search, Specify), [`approach`] (Walk,
//! FinePosition, Cool), [`grasp`] (BowDown, Grasp), [`check`] (SitUp, Check, StandUp); the cycle's
//! types in [`context`], the state types ([`State`], [`StateKind`], [`Transition`],
//! [`FailureReason`]) in `states`, the robot adapter in `adapter`, the tests in `tests`.

mod adapter;
pub use adapter::apply_command;
pub mod approach;
pub mod check;
pub mod context;
mod explore;
pub mod grasp;
pub mod search;
mod states;
#[cfg(test)]
mod test_support;

pub use approach::{FineState, WalkState};
pub use context::{
    Bounded, Command, Commands, ControlError, CycleInputs, CycleOutputs, Event, Events, FrameInfo, Vision,
    VisionRequest,
};
pub use grasp::{GraspPhase, GraspState, ServoStep};
pub use search::SearchState;
pub use states::{FailureReason, State, StateKind, Transition};

use crate::ibvs::Servo;
use crate::params::ControlParams;
use crate::robot::{Motion, SensedState};
use nao_geom::camera::CameraModel;
use nao_vision::{Blob, Mode};

/// Where a state goes next: the state (with its fresh data) and how long the robot should
/// settle before the new state trusts its sensors and frames.
#[derive(Copy, Clone, Debug, PartialEq)]
struct Next {
    to: State,
    settle_s: f64,
}

impl From<State> for Next {
    fn from(to: State) -> Self {
        Next { to, settle_s: 0.0 }
    }
}

/// Settling time after a command before `moving` is trusted, s.
const COMMAND_LATENCY: f64 = 0.05;

/// A started command that takes time: wait until `until`, and while `busy`, until the robot
/// reports it finished.
#[derive(Copy, Clone, Debug, PartialEq)]
struct MotionWait {
    until: f64,
    busy: bool,
}

/// What every state shares: parameters, calibration, the state's clock and motion wait, the
/// frame counter, and what the machine remembers across states.
#[derive(Clone, Debug)]
struct Core {
    params: ControlParams,
    camera: CameraModel,
    /// When the current state was entered, s.
    entered: f64,
    /// The grasp attempt, 1-based.
    attempt: u32,
    wait: MotionWait,
    /// The last frame a state used (a frame counts as new only when it is newer in both
    /// sequence and capture time: [`FrameInfo::is_newer_than`]).
    last_frame: Option<FrameInfo>,
    /// Area of the blob the object model was specified from (0 before Specify), px.
    specified_area: u32,
    /// The cube in the Nao frame at the last fine-positioning look (StandUp looks back at it).
    last_cube: Option<[f64; 2]>,
    /// Searches started because the walk lost the cube (at most `machine.walk_searches`).
    walk_searches: u32,
}

impl Core {
    /// Starts a command that takes time: wait until the robot reports it finished.
    fn start_motion(&mut self, now: f64) {
        self.wait = MotionWait { until: now + COMMAND_LATENCY, busy: true };
    }

    /// True while a started motion is still running (no side effect; see [`Core::waiting`]).
    fn is_waiting(&self, now: f64, sensed: &SensedState) -> bool {
        now < self.wait.until || (self.wait.busy && sensed.moving)
    }

    /// True while a started motion is still running; once it has ended, forgets it.
    fn waiting(&mut self, now: f64, sensed: &SensedState) -> bool {
        if self.is_waiting(now, sensed) {
            return true;
        }
        self.wait.busy = false;
        false
    }

    /// Plays a recorded motion once on entering the state; true when it has finished.
    fn motion_done(&mut self, motion: Motion, ctx: &CycleInputs, out: &mut CycleOutputs) -> bool {
        if !self.wait.busy {
            out.command(Command::PlayMotion(motion));
            self.start_motion(ctx.time);
            return false;
        }
        !self.waiting(ctx.time, &ctx.sensed)
    }

    /// True when `frame` is a new observation: later, in sequence and capture time, than
    /// the last frame a state used (no side effect).
    fn is_new(&self, frame: Option<&FrameInfo>) -> bool {
        frame.is_some_and(|f| f.is_newer_than(self.last_frame.as_ref()))
    }

    /// This cycle's frame if it is a new observation ([`Core::is_new`]), marking it used.
    fn new_frame(&mut self, ctx: &CycleInputs) -> Option<FrameInfo> {
        let f = ctx.frame.filter(|f| self.is_new(Some(f)))?;
        self.last_frame = Some(f);
        Some(f)
    }

    /// A failed grasp attempt: stand up for the next, or fail after the last (§5.7).
    fn attempt_failed(&mut self) -> Next {
        if self.attempt >= self.params.machine.max_attempts {
            return State::Failed(FailureReason::HandCheckFailed).into();
        }
        self.attempt += 1;
        State::StandUp.into()
    }

    /// The time bound of a state, s.
    fn time_bound(&self, state: StateKind) -> f64 {
        let m = &self.params.machine;
        let g = &self.params.grasp;
        match state {
            StateKind::Search => m.search_timeout_s,
            StateKind::Walk => m.walk_timeout_s + 1.0,
            StateKind::FinePosition => 8.0 * (self.params.fine.max_iterations as f64 + 1.0),
            StateKind::Cool => m.cool_timeout_s,
            StateKind::Grasp => (g.max_steps as f64 + 4.0) * g.period_s + 6.0 * m.motion_timeout_s,
            _ => m.motion_timeout_s,
        }
    }
}

/// The pick-up machine: the current [`State`] with its data and what all states share
/// (fixed size; no allocation).
#[derive(Clone, Debug)]
pub struct PickUp {
    core: Core,
    mode: Mode,
    state: State,
    events: Events,
    last_error: Option<ControlError>,
    last_blob: Option<Blob>,
}

impl PickUp {
    /// A machine in the Search state. `camera` is the bottom camera's calibration; `mode` the
    /// object model's histogram mode (§4.2).
    pub fn new(params: ControlParams, camera: CameraModel, mode: Mode, now: f64) -> Self {
        Self {
            core: Core {
                params,
                camera,
                entered: now,
                attempt: 1,
                wait: MotionWait { until: now, busy: false },
                last_frame: None,
                specified_area: 0,
                last_cube: None,
                walk_searches: 0,
            },
            mode,
            state: State::Search(SearchState::new()),
            events: Events::default(),
            last_error: None,
            last_blob: None,
        }
    }

    /// The current state.
    pub fn state(&self) -> StateKind {
        self.state.kind()
    }
    /// The current state with its data.
    pub fn current(&self) -> &State {
        &self.state
    }
    /// Searches started so far because the walk lost the cube.
    pub fn walk_searches(&self) -> u32 {
        self.core.walk_searches
    }
    /// The current grasp attempt (1-based).
    pub fn attempt(&self) -> u32 {
        self.core.attempt
    }
    /// True in Done or Failed.
    pub fn finished(&self) -> bool {
        matches!(self.state, State::Done | State::Failed(_))
    }
    /// The servo's state during Grasp, once s* is fixed (for logs); `None` in other states.
    pub fn servo(&self) -> Option<&Servo> {
        match &self.state {
            State::Grasp(g) => g.servo(),
            _ => None,
        }
    }
    /// The controller's estimate of the cube on the floor in the Nao frame (x, y, m), from
    /// its own sensors: in Walk, the last frame's ([`WalkState::cube_in_nao`]); in
    /// FinePosition, the last look's ([`FineState::last_object`]); `None` in other states.
    pub fn cube_estimate(&self) -> Option<[f64; 2]> {
        match &self.state {
            State::Walk(w) => w.cube_in_nao(),
            State::FinePosition(f) => f.last_object(),
            _ => None,
        }
    }
    /// True while the grasp's servo loop runs: the state that uses the executive's IBVS
    /// releases ([`CycleInputs::ibvs`]).
    pub fn servoing(&self) -> bool {
        match &self.state {
            State::Grasp(g) => {
                matches!(g.phase(), GraspPhase::Servoing { step: ServoStep::Servo { .. }, .. })
            }
            _ => false,
        }
    }
    /// The events of the last step.
    pub fn events(&self) -> &Events {
        &self.events
    }
    /// The most recent control error of any step so far.
    pub fn last_error(&self) -> Option<ControlError> {
        self.last_error
    }
    /// The parameters in use.
    pub fn params(&self) -> &ControlParams {
        &self.core.params
    }

    /// The one entry function of every state: the new state's data comes with it (built by
    /// its constructor), and every state starts with no motion pending, its clock at `now`
    /// and a settle time of `next.settle_s`.
    fn enter(&mut self, next: Next, now: f64) -> Transition {
        let t =
            Transition { from: self.state.kind(), to: next.to.kind(), time: now, attempt: self.core.attempt };
        self.state = next.to;
        self.core.entered = now;
        self.core.wait = MotionWait { until: now + next.settle_s, busy: false };
        t
    }

    /// The vision work this step will need, from the same time, sensed state and frame the
    /// step will get. Run it on the frame and pass the result as [`CycleInputs::vision`].
    pub fn vision_request(
        &self,
        time: f64,
        sensed: &SensedState,
        frame: Option<&FrameInfo>,
    ) -> VisionRequest {
        if self.finished() || sensed.fallen || time - self.core.entered > self.core.time_bound(self.state()) {
            return VisionRequest::None;
        }
        let core = &self.core;
        match &self.state {
            State::Search(s) => s.vision_request(core, time, sensed, frame),
            State::Specify(_) if core.is_new(frame) => VisionRequest::Specify,
            State::Walk(_) if core.is_new(frame) => VisionRequest::Track,
            State::FinePosition(_) => approach::fine_vision_request(core, time, sensed, frame),
            State::Grasp(g) => g.vision_request(core, time, sensed, frame),
            State::Check if core.is_new(frame) => check::check_vision_request(core, sensed),
            _ => VisionRequest::None,
        }
    }

    /// The head and walk laws' task (eq. 4.1–4.3) on this cycle's vision: their outputs for
    /// the plausible tracked blob in Walk and FinePosition, the states that consume them
    /// ([`CycleInputs::laws`]); `None` in other states or without such a blob. Run it after
    /// the vision, from the same sensed state the step will get.
    pub fn run_laws(&self, vision: &Vision, sensed: &SensedState) -> Option<crate::laws::LawOutputs> {
        if self.finished() || sensed.fallen {
            return None;
        }
        match self.state {
            State::Walk(_) | State::FinePosition(_) => self.core.run_laws(vision, sensed),
            _ => None,
        }
    }

    /// One control cycle as a pure step: decide from `ctx`, return the commands, the
    /// transition taken and the events. `ctx.vision` must answer
    /// [`PickUp::vision_request`] for the same time, sensed state and frame.
    pub fn step(&mut self, ctx: &CycleInputs) -> CycleOutputs {
        let mut out = CycleOutputs::default();
        if !self.finished() {
            if let Some(next) = self.decide(ctx, &mut out) {
                out.transition = Some(self.enter(next, ctx.time));
            }
        }
        if let Some(e) = out.events.iter().filter_map(Event::error).last() {
            self.last_error = Some(e);
        }
        match ctx.vision {
            Vision::Tracked(b) | Vision::SaturatedBlob(Ok(b)) | Vision::Specified(Ok(b)) => {
                self.last_blob = b
            }
            _ => {}
        }
        self.events = out.events;
        out
    }

    /// The blob vision found in the last frame it searched, specified or tracked (None when it
    /// found none), for logs.
    pub fn last_blob(&self) -> Option<Blob> {
        self.last_blob
    }

    fn decide(&mut self, ctx: &CycleInputs, out: &mut CycleOutputs) -> Option<Next> {
        let now = ctx.time;
        if ctx.sensed.fallen {
            out.stop_walking();
            return Some(State::Failed(FailureReason::Fell).into());
        }
        let kind = self.state.kind();
        if now - self.core.entered > self.core.time_bound(kind) {
            out.stop_walking();
            let reason = if kind == StateKind::Walk {
                FailureReason::PushedCubeAway
            } else {
                FailureReason::Timeout(kind.name())
            };
            return Some(State::Failed(reason).into());
        }
        let core = &mut self.core;
        match &mut self.state {
            State::Search(s) => s.step(core, ctx, out),
            State::Specify(s) => search::specify(*s, core, ctx, out),
            State::Walk(w) => w.step(core, ctx, out),
            State::FinePosition(f) => f.step(core, ctx, out),
            State::Cool => approach::cool(core, ctx),
            State::BowDown => grasp::bow_down(core, ctx, out),
            State::Grasp(g) => g.step(core, ctx, out),
            State::SitUp => check::sit_up(core, ctx, out),
            State::Check => check::check(core, ctx, out),
            State::StandUp => check::stand_up(core, ctx, out),
            State::Done | State::Failed(_) => None,
        }
    }
}

#[cfg(test)]
mod tests;
