//! SitUp, Check and StandUp (§5.5–5.6): sitting up to look at the hand, the hand check in
//! the hand's image region, and standing up for the next attempt (§5.7).

use super::context::{Command, ControlError, CycleInputs, CycleOutputs, Vision, VisionRequest};
use super::{Core, FineState, Next, State};
use crate::robot::{Motion, SensedState};
use nao_geom::camera::CameraModel;
use nao_geom::thumb::{hand_view, HandView};
use nao_vision::{BBox, Blob};

use crate::params::HandCheckParams;

/// What the check expects of a cube held at the hand (§5.5): the region around the thumb
/// tip's pixel, and the least area and largest centroid offset of the cube's blob, all scaled
/// by the apparent size of a cube at the thumb tip's depth.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct HandExpectation {
    /// The hand's image region.
    pub region: BBox,
    /// The thumb tip's pixel.
    pub thumb: [f64; 2],
    /// The least blob area, px.
    pub min_area: f64,
    /// The largest distance of the blob's centroid from the thumb tip's pixel, px (∞: none).
    pub max_offset: f64,
}

impl HandExpectation {
    /// The expectation of `params` for the hand seen as `view`.
    pub fn new(
        camera: &CameraModel,
        view: &HandView,
        params: &HandCheckParams,
    ) -> Result<Self, ControlError> {
        let edge = view.apparent_size(camera, params.cube_size);
        let half = if params.region_cube_sizes > 0.0 {
            params.region_cube_sizes * edge
        } else {
            params.region_half_size as f64
        };
        let r = view.region(camera, half).map_err(ControlError::ThumbProjection)?;
        let region = BBox::new(r.x, r.y, r.w, r.h).validate().map_err(ControlError::Vision)?;
        let max_offset =
            if params.max_centroid_offset > 0.0 { params.max_centroid_offset * edge } else { f64::INFINITY };
        Ok(Self {
            region,
            thumb: [view.thumb.x, view.thumb.y],
            min_area: (params.min_area as f64).max(params.min_face_fraction * edge * edge),
            max_offset,
        })
    }

    /// True when `blob` (the largest saturated blob in the region) is a held cube: large
    /// enough for a cube at the hand, and centred near the thumb tip.
    pub fn holds(&self, blob: &Blob) -> bool {
        let (dx, dy) = (blob.centroid.0 - self.thumb[0], blob.centroid.1 - self.thumb[1]);
        blob.area as f64 >= self.min_area && libm::sqrt(dx * dx + dy * dy) <= self.max_offset
    }
}

impl Core {
    /// The check's expectation for the sensed hand (see [`HandExpectation`]).
    fn hand_expectation(&self, sensed: &SensedState) -> Result<HandExpectation, ControlError> {
        let view =
            hand_view(&self.camera, &sensed.torso_from_bottom_camera, &sensed.torso_from_hand, &self.thumb())
                .map_err(ControlError::ThumbProjection)?;
        HandExpectation::new(&self.camera, &view, &self.params.hand_check)
    }
}

/// SitUp (§5.5): the recorded motion, then the check.
pub(super) fn sit_up(core: &mut Core, ctx: &CycleInputs, out: &mut CycleOutputs) -> Option<Next> {
    core.motion_done(Motion::SitUp, ctx, out).then(|| State::Check.into())
}

/// The hand check's region, when it can be projected (else the step reports why).
pub(super) fn check_vision_request(core: &Core, sensed: &SensedState) -> VisionRequest {
    core.hand_expectation(sensed).map_or(VisionRequest::None, |e| VisionRequest::HandCheck(e.region))
}

/// Check (§5.5): a cube in the hand's region → Done; else the attempt failed. The vision's
/// blob (at least `hand_check.min_area`) must also look like a cube held at the hand
/// ([`HandExpectation::holds`]), not one lying on the floor behind it, and — with
/// `hand_check.min_hand_opening` > 0 — the hand's position sensor must show fingers stopped
/// on something ([`hand_closed_on_something`]). A region that cannot be projected, or a
/// failed hand check, is reported and counts as an empty hand.
pub(super) fn check(core: &mut Core, ctx: &CycleInputs, out: &mut CycleOutputs) -> Option<Next> {
    core.new_frame(ctx)?;
    let seen = match core.hand_expectation(&ctx.sensed) {
        Err(e) => {
            out.error(e);
            false
        }
        Ok(expect) => match ctx.vision {
            Vision::HandCheck(Ok(c)) => c.held && c.blob.is_some_and(|b| expect.holds(&b)),
            Vision::HandCheck(Err(e)) => {
                out.error(ControlError::Vision(e));
                false
            }
            _ => false,
        },
    };
    let held = seen && hand_closed_on_something(&core.params.hand_check, &ctx.sensed);
    Some(if held { State::Done.into() } else { core.attempt_failed() })
}

/// True unless `hand_check.min_hand_opening` is set (> 0) and the closed hand's sensed opening
/// is below it: the fingers went to their closed stop, so no cube is between them.
pub(super) fn hand_closed_on_something(params: &HandCheckParams, sensed: &SensedState) -> bool {
    params.min_hand_opening <= 0.0 || sensed.right_hand_opening >= params.min_hand_opening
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
    use crate::params::ControlParams;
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

    use super::super::test_support::blob_at;
    use nao_geom::camera::{Pixel, BOTTOM_CAMERA_V33};
    use nao_vision::HandCheck;

    /// The kneeling sit-up's view of the thumb (measured in the kinematic world, seed 31337's
    /// trial 36: the thumb tip 0.197 m deep at pixel (212, 74)).
    fn kneeling_view() -> HandView {
        HandView { thumb: Pixel { x: 212.0, y: 74.0 }, depth: 0.197 }
    }

    fn floor_and_held_blobs() -> (Blob, [Blob; 2]) {
        let with_centroid = |mut b: Blob, c: (f64, f64)| {
            b.centroid = c;
            b
        };
        // measured in that world: the held cube's blob (area 6140, centroid (215, 49)); a
        // missed cube on the floor below the hand, its part inside the region (372 px at
        // (160, 124); 603 px at (183, 124))
        let held = with_centroid(blob_at(221.0, 58.0, 6140), (215.4, 49.5));
        let floor = [
            with_centroid(blob_at(163.5, 122.5, 372), (160.5, 123.8)),
            with_centroid(blob_at(187.5, 121.0, 603), (183.1, 124.1)),
        ];
        (held, floor)
    }

    #[test]
    fn the_expectation_scales_with_the_thumbs_depth() {
        let p = ControlParams::default().hand_check;
        let cam = BOTTOM_CAMERA_V33;
        let near = HandExpectation::new(&cam, &kneeling_view(), &p).unwrap();
        // a cube 0.197 m deep: 380 · 0.05 / 0.197 = 96 px; 0.6 of it each side of the thumb
        let edge = cam.intrinsics.fx * p.cube_size / 0.197;
        assert!((near.region.w as f64 - 2.0 * 0.6 * edge).abs() <= 2.0, "{:?}", near.region);
        assert!((near.min_area - 0.2 * edge * edge).abs() < 1e-6);
        let far = HandExpectation::new(&cam, &HandView { depth: 0.394, ..kneeling_view() }, &p).unwrap();
        assert!((far.min_area - near.min_area / 4.0).abs() < 1e-6);
        assert!((far.max_offset - near.max_offset / 2.0).abs() < 1e-9);
        // the thesis's check: the fixed box and min_area alone
        let thesis =
            HandCheckParams { region_cube_sizes: 0.0, min_face_fraction: 0.0, max_centroid_offset: 0.0, ..p };
        let t = HandExpectation::new(&cam, &kneeling_view(), &thesis).unwrap();
        assert_eq!((t.region.w, t.region.h, t.min_area, t.max_offset), (120, 120, 150.0, f64::INFINITY));
        let bad = HandView { depth: f64::NAN, ..kneeling_view() };
        assert!(HandExpectation::new(&cam, &bad, &p).is_err());
    }

    #[test]
    fn a_held_cube_passes_and_a_cube_on_the_floor_below_the_hand_does_not() {
        let p = ControlParams::default().hand_check;
        let e = HandExpectation::new(&BOTTOM_CAMERA_V33, &kneeling_view(), &p).unwrap();
        let (held, floor) = floor_and_held_blobs();
        assert!(e.holds(&held));
        for b in floor {
            assert!(!e.holds(&b), "{b:?} {e:?}");
        }
        // the rigid-body kneel's missed cube (seed 4): lying on the floor beyond the hand,
        // large enough (2322 px), but centred 0.55 edges from the thumb tip
        let mut beyond = blob_at(184.0, 39.5, 2322);
        beyond.centroid = (176.4, 33.0);
        assert!(!e.holds(&beyond));
        // a blob as large as the held one, but centred one cube edge below the thumb tip
        let mut low = held;
        low.centroid = (212.0, 74.0 + 96.0);
        assert!(!e.holds(&low));
    }

    #[test]
    fn check_rejects_a_large_enough_blob_away_from_the_hand() {
        let sensed = standing(0.0, 0.0);
        let m = machine_in(State::Check, 0.0);
        let e = m.core.hand_expectation(&sensed).unwrap();
        let at = |dx: f64, dy: f64| blob_at(e.thumb[0] + dx, e.thumb[1] + dy, e.min_area as u32 + 1);
        let judge = |b: Blob| {
            let mut m = machine_in(State::Check, 0.0);
            let v = Vision::HandCheck(Ok(HandCheck { held: true, blob: Some(b) }));
            m.step(&inputs(0.1, sensed, 1, v)).transition.map(|t| t.to)
        };
        assert_eq!(judge(at(0.0, 5.0)), Some(StateKind::Done));
        assert_eq!(judge(at(0.0, e.max_offset + 5.0)), Some(StateKind::StandUp));
        let mut small = at(0.0, 5.0);
        small.area -= 2;
        assert_eq!(judge(small), Some(StateKind::StandUp));
    }

    #[test]
    fn a_hand_closed_to_its_stop_holds_nothing_whatever_the_image() {
        let mut sensed = standing(0.0, 0.0);
        let m = machine_in(State::Check, 0.0);
        let e = m.core.hand_expectation(&sensed).unwrap();
        // a blob the image tests take for a held cube
        let blob = blob_at(e.thumb[0], e.thumb[1] + 5.0, e.min_area as u32 + 1);
        let judge = |sensed: SensedState, min_hand_opening: f64| {
            let mut m = machine_in(State::Check, 0.0);
            m.core.params.hand_check.min_hand_opening = min_hand_opening;
            let v = Vision::HandCheck(Ok(HandCheck { held: true, blob: Some(blob) }));
            m.step(&inputs(0.1, sensed, 1, v)).transition.map(|t| t.to)
        };
        // the fingers on a cube (the rigid hand stops at ≈ 0.36), and closed on nothing
        sensed.right_hand_opening = 0.36;
        assert_eq!(judge(sensed, 0.1), Some(StateKind::Done));
        sensed.right_hand_opening = 0.0;
        assert_eq!(judge(sensed, 0.1), Some(StateKind::StandUp));
        // 0: the image alone (the thesis's check and the kinematic world's)
        assert_eq!(judge(sensed, 0.0), Some(StateKind::Done));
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
