//! Search (§5.1) and Specify (§4.2): the search pattern's looks and body turns, and building
//! the object model from the first saturated blob found.

use super::context::{Command, ControlError, CycleInputs, CycleOutputs, FrameInfo, Vision, VisionRequest};
use super::{Core, FailureReason, Next, State, WalkState};
use crate::laws::{SearchPattern, SearchStep};
use crate::robot::SensedState;

/// The search's data: where the pattern is, and the pose being looked at.
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct SearchState {
    pattern: SearchPattern,
    /// The (clamped) head pose of the pending look, until its frame has been examined.
    look: Option<(f64, f64)>,
}

/// Head angles within this of the commanded look count as arrived, rad.
const ARRIVED: f64 = 0.03;

impl SearchState {
    /// A search from the first pose of the first sweep.
    pub fn new() -> Self {
        Self::default()
    }

    /// The search pattern's progress.
    pub fn pattern(&self) -> &SearchPattern {
        &self.pattern
    }

    /// The look is due when the head has settled and arrived at the pose, on a frame captured
    /// after the settle time.
    fn look_due(look: (f64, f64), core: &Core, sensed: &SensedState, frame: &FrameInfo) -> bool {
        // look only once the head has arrived (a long head move outlasts the settle time)
        let arrived =
            (sensed.head_yaw - look.0).abs() < ARRIVED && (sensed.head_pitch - look.1).abs() < ARRIVED;
        frame.timestamp >= core.wait.until && arrived
    }

    pub(super) fn vision_request(
        &self,
        core: &Core,
        now: f64,
        sensed: &SensedState,
        frame: Option<&FrameInfo>,
    ) -> VisionRequest {
        match (self.look, frame) {
            (Some(look), Some(f))
                if !core.is_waiting(now, sensed)
                    && core.is_new(frame)
                    && Self::look_due(look, core, sensed, f) =>
            {
                VisionRequest::SaturatedBlob
            }
            _ => VisionRequest::None,
        }
    }

    pub(super) fn step(
        &mut self,
        core: &mut Core,
        ctx: &CycleInputs,
        out: &mut CycleOutputs,
    ) -> Option<Next> {
        let now = ctx.time;
        if core.waiting(now, &ctx.sensed) {
            return None;
        }
        let p = core.params.search;
        if let Some(look) = self.look {
            let frame = core.new_frame(ctx)?;
            if !Self::look_due(look, core, &ctx.sensed, &frame) {
                return None;
            }
            self.look = None;
            match ctx.vision {
                Vision::SaturatedBlob(Ok(Some(_))) => return Some(State::Specify(*self).into()),
                // a vision error is reported and counts as nothing seen: the search goes on
                Vision::SaturatedBlob(Err(e)) => out.error(ControlError::Vision(e)),
                _ => {}
            }
        }
        match self.pattern.next(&p) {
            SearchStep::Look { yaw, pitch } => {
                out.command(Command::SetHead { yaw, pitch });
                let h = &core.params.head;
                self.look = Some((
                    yaw.clamp(h.yaw_limits[0], h.yaw_limits[1]),
                    pitch.clamp(h.pitch_limits[0], h.pitch_limits[1]),
                ));
                core.wait.busy = false;
                core.wait.until = now + p.settle_s;
                None
            }
            SearchStep::Turn(angle) => {
                out.command(Command::WalkTo { dx: 0.0, dy: 0.0, dtheta: angle });
                core.start_motion(now);
                None
            }
            // a search after the walk lost the cube that finds none: the cube is lost (Table 5.2)
            SearchStep::Exhausted if core.walk_searches > 0 => {
                Some(State::Failed(FailureReason::LostCubeWhileWalking).into())
            }
            SearchStep::Exhausted => Some(State::Failed(FailureReason::RoomEmpty).into()),
        }
    }
}

/// Specify (§4.2): with the object model built from the blob → Walk; with no blob (it vanished
/// between looking and specifying) or a vision error → back to the search, where it left off.
pub(super) fn specify(
    search: SearchState,
    core: &mut Core,
    ctx: &CycleInputs,
    out: &mut CycleOutputs,
) -> Option<Next> {
    core.new_frame(ctx)?;
    match ctx.vision {
        Vision::Specified(Ok(Some(blob))) => {
            core.specified_area = blob.area;
            Some(State::Walk(WalkState::new()).into())
        }
        Vision::Specified(Err(e)) => {
            out.error(ControlError::Vision(e));
            Some(State::Search(search).into())
        }
        _ => Some(State::Search(search).into()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{blob_at, inputs, machine_in, standing};
    use super::super::{Command, State, StateKind, Vision};
    use super::*;

    #[test]
    fn a_look_waits_for_the_head_then_a_blob_leads_to_specify() {
        let mut m = machine_in(State::Search(SearchState::new()), 0.0);
        // first step: the first pose of §5.1, (yaw, pitch) = (−1.047, −0.4363)
        let out = m.step(&inputs(0.0, standing(0.0, 0.0), 1, Vision::None));
        assert_eq!(out.commands.get(0), Some(&Command::SetHead { yaw: -1.047, pitch: -0.4363 }));
        assert_eq!(out.transition, None);
        // the head has not arrived: the frame is not looked at
        let sensed = standing(0.0, 0.0);
        assert_eq!(
            m.vision_request(0.4, &sensed, Some(&FrameInfo { timestamp: 0.4, sequence: 2 })),
            VisionRequest::None
        );
        let out = m.step(&inputs(0.4, sensed, 2, Vision::None));
        assert!(out.commands.is_empty() && out.transition.is_none());
        // arrived: the frame is looked at, and a blob is found
        let sensed = standing(-1.047, -0.4363);
        let frame = FrameInfo { timestamp: 0.5, sequence: 3 };
        assert_eq!(m.vision_request(0.5, &sensed, Some(&frame)), VisionRequest::SaturatedBlob);
        let out =
            m.step(&inputs(0.5, sensed, 3, Vision::SaturatedBlob(Ok(Some(blob_at(100.0, 100.0, 900))))));
        assert_eq!(out.transition.map(|t| t.to), Some(StateKind::Specify));
    }

    #[test]
    fn a_vision_error_is_reported_and_the_search_goes_on() {
        let mut m = machine_in(State::Search(SearchState::new()), 0.0);
        m.step(&inputs(0.0, standing(0.0, 0.0), 1, Vision::None));
        let err = nao_vision::VisionError::InvalidBbox;
        let out = m.step(&inputs(0.5, standing(-1.047, -0.4363), 2, Vision::SaturatedBlob(Err(err))));
        assert_eq!(out.events.get(0), Some(&super::super::Event::Error(ControlError::Vision(err))));
        // the next pose: same pitch, next yaw
        assert_eq!(out.commands.get(0), Some(&Command::SetHead { yaw: -0.524, pitch: -0.4363 }));
        assert_eq!(m.last_error(), Some(ControlError::Vision(err)));
    }

    #[test]
    fn specify_without_a_blob_resumes_the_search_where_it_was() {
        let mut pattern_state = SearchState::new();
        let p = crate::params::ControlParams::default().search;
        for _ in 0..7 {
            pattern_state.pattern.next(&p);
        }
        let mut m = machine_in(State::Specify(pattern_state), 0.0);
        let out = m.step(&inputs(0.1, standing(0.0, 0.0), 1, Vision::Specified(Ok(None))));
        assert_eq!(out.transition.map(|t| t.to), Some(StateKind::Search));
        assert_eq!(m.current(), &State::Search(pattern_state));
    }
}
