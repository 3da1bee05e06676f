//! SitUp, Check and StandUp (§5.5–5.6): sitting up to look at the hand, the hand check in
//! the hand's image region, and standing up for the next attempt (§5.7).

use super::context::{Command, ControlError, CycleInputs, CycleOutputs, Vision, VisionRequest};
use super::{Core, FineState, Next, State};
use crate::robot::{Motion, SensedState};
use nao_geom::thumb::hand_region_pixels;
use nao_vision::BBox;

impl Core {
    /// The hand's image region: the projected thumb tip ± `hand_check.region_half_size`.
    fn hand_region(&self, sensed: &SensedState) -> Result<BBox, ControlError> {
        let r = hand_region_pixels(
            &self.camera,
            &sensed.torso_from_bottom_camera,
            &sensed.torso_from_hand,
            &self.thumb(),
            self.params.hand_check.region_half_size,
        )
        .map_err(ControlError::ThumbProjection)?;
        BBox::new(r.x, r.y, r.w, r.h).validate().map_err(ControlError::Vision)
    }
}

/// SitUp (§5.5): the recorded motion, then the check.
pub(super) fn sit_up(core: &mut Core, ctx: &CycleInputs, out: &mut CycleOutputs) -> Option<Next> {
    core.motion_done(Motion::SitUp, ctx, out).then(|| State::Check.into())
}

/// The hand check's region, when it can be projected (else the step reports why).
pub(super) fn check_vision_request(core: &Core, sensed: &SensedState) -> VisionRequest {
    core.hand_region(sensed).map_or(VisionRequest::None, VisionRequest::HandCheck)
}

/// Check (§5.5): a cube in the hand's region → Done; else the attempt failed. A region that
/// cannot be projected, or a failed hand check, is reported and counts as an empty hand.
pub(super) fn check(core: &mut Core, ctx: &CycleInputs, out: &mut CycleOutputs) -> Option<Next> {
    core.new_frame(ctx)?;
    let held = match core.hand_region(&ctx.sensed) {
        Err(e) => {
            out.error(e);
            false
        }
        Ok(_) => match ctx.vision {
            Vision::HandCheck(Ok(c)) => c.held,
            Vision::HandCheck(Err(e)) => {
                out.error(ControlError::Vision(e));
                false
            }
            _ => false,
        },
    };
    Some(if held { State::Done.into() } else { core.attempt_failed() })
}

/// StandUp (§5.6): open the hand, stand up, look back at where the cube was measured last
/// (the recorded motions move the head), then fine-position again after the search's settle
/// time.
pub(super) fn stand_up(core: &mut Core, ctx: &CycleInputs, out: &mut CycleOutputs) -> Option<Next> {
    if !core.wait.busy {
        out.command(Command::SetHandOpen(true));
    }
    if !core.motion_done(Motion::StandUp, ctx, out) {
        return None;
    }
    let yaw = core.last_cube.map_or(0.0, |o| libm::atan2(o[1], o[0]));
    out.command(Command::SetHead { yaw, pitch: core.params.fine.head_pitch });
    Some(Next { to: State::FinePosition(FineState::new()), settle_s: core.params.search.settle_s })
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{inputs, machine_in, standing};
    use super::super::{Event, StateKind};
    use super::*;
    use nao_geom::frames::Isometry;

    #[test]
    fn a_thumb_behind_the_camera_is_an_empty_hand_with_an_event() {
        let mut m = machine_in(State::Check, 0.0);
        let mut sensed = standing(0.0, 0.0);
        // the hand 1 m behind the torso, behind the camera
        sensed.torso_from_hand = Isometry::from_translation(-1.0, 0.0, 0.0);
        assert_eq!(
            m.vision_request(0.1, &sensed, Some(&super::super::FrameInfo { timestamp: 0.1, sequence: 1 })),
            VisionRequest::None
        );
        let out = m.step(&inputs(0.1, sensed, 1, Vision::None));
        assert_eq!(out.transition.map(|t| (t.to, t.attempt)), Some((StateKind::StandUp, 2)));
        assert!(
            matches!(out.events.get(0), Some(Event::Error(ControlError::ThumbProjection(_)))),
            "{:?}",
            out.events
        );
    }

    #[test]
    fn stand_up_opens_the_hand_plays_the_motion_and_looks_back() {
        let mut m = machine_in(State::StandUp, 0.0);
        m.core.last_cube = Some([0.35, 0.35]);
        let sensed = standing(0.0, 0.0);
        let out = m.step(&inputs(0.1, sensed, 1, Vision::None));
        assert_eq!(out.commands.get(0), Some(&Command::SetHandOpen(true)));
        assert_eq!(out.commands.get(1), Some(&Command::PlayMotion(Motion::StandUp)));
        let mut moving = sensed;
        moving.moving = true;
        assert!(m.step(&inputs(1.0, moving, 2, Vision::None)).commands.is_empty());
        let out = m.step(&inputs(2.0, sensed, 3, Vision::None));
        assert_eq!(
            out.commands.get(0),
            Some(&Command::SetHead { yaw: core::f64::consts::FRAC_PI_4, pitch: 0.5 })
        );
        assert_eq!(out.transition.map(|t| t.to), Some(StateKind::FinePosition));
    }
}
