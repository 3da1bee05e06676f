//! The adapter between the pure step and a [`Robot`]: gathers a cycle's inputs from the robot
//! and the vision stages, runs [`PickUp::step`], applies the commands.

use super::context::{Command, CycleInputs, FrameInfo, Vision, VisionRequest};
use super::{PickUp, State, Transition};
use crate::robot::{CameraId, Robot};
use nao_vision::{find_saturated_blob, hand_check, BBox, Labeller, Tracker};

impl PickUp {
    /// One control cycle on a robot: read it, run the vision the state asks for
    /// ([`PickUp::vision_request`]) and the laws on its result ([`PickUp::run_laws`]), step ([`PickUp::step`]), apply the commands in order.
    /// `ibvs`: the IBVS task is released in this cycle ([`CycleInputs::ibvs`]). Returns the
    /// transition taken, if any; the step's events are in [`PickUp::events`]. The trials
    /// run the machine under its executive instead ([`crate::executive::Controller`]).
    pub fn cycle<R: Robot>(
        &mut self,
        robot: &mut R,
        tracker: &mut Tracker,
        labeller: &mut Labeller,
        ibvs: bool,
    ) -> Option<Transition> {
        if self.finished() {
            return None;
        }
        let time = robot.time();
        let sensed = robot.sensed();
        let (frame, vision) = {
            let image = robot.camera_frame(CameraId::Bottom);
            let frame = image.map(|f| FrameInfo { timestamp: f.timestamp, sequence: f.sequence });
            let request = self.vision_request(time, &sensed, frame.as_ref());
            let vision = match image {
                Some(f) => self.run_vision(request, &f.image, tracker, labeller),
                None => Vision::None,
            };
            (frame, vision)
        };
        let laws = self.run_laws(&vision, &sensed);
        let out = self.step(&CycleInputs { time, sensed, frame, vision, ibvs, laws });
        for c in out.commands.iter() {
            apply_command(robot, c);
        }
        out.transition
    }

    /// Runs the vision a state asked for ([`PickUp::vision_request`]) on a frame.
    pub fn run_vision(
        &self,
        request: VisionRequest,
        image: &nao_vision::YuyvFrame<'_>,
        tracker: &mut Tracker,
        labeller: &mut Labeller,
    ) -> Vision {
        let search = &self.core.params.search;
        let blob = |labeller: &mut Labeller| {
            find_saturated_blob(image, BBox::FULL, search.min_saturation, search.min_area, labeller)
        };
        match request {
            VisionRequest::None => Vision::None,
            VisionRequest::SaturatedBlob => Vision::SaturatedBlob(blob(labeller)),
            VisionRequest::Specify => Vision::Specified(match blob(labeller) {
                Ok(Some(b)) => tracker.specify(image, b.bbox, self.mode).map(|()| Some(b)),
                other => other,
            }),
            VisionRequest::Track => {
                let blob = tracker.track(image);
                let min_peak = if self.looks_at_rest() { self.core.params.track.min_peak_at_rest } else { 0 };
                Vision::Tracked(blob.filter(|_| tracker.last_peak() >= min_peak))
            }
            VisionRequest::HandCheck(region) => {
                let hc = &self.core.params.hand_check;
                Vision::HandCheck(hand_check(image, region, hc.min_saturation, hc.min_area, labeller))
            }
        }
    }

    /// Whether the state's tracked frames are taken with the camera at rest, where
    /// `track.min_peak_at_rest` applies: fine positioning looks only once no step runs and the head has
    /// settled, the grasp's target look is taken bowed. The walk's frames are exposed while the
    /// robot steps and the head turns, and a smeared cube in view can peak low: in kinematic
    /// scenario `cube-ahead` at 3.03 s, the head pitching 0.14 rad a frame, a frame peaked at
    /// 22 of 255 with its 2 px blob on the cube's smear (between where the cube was at the
    /// exposure's start and end). The walk keeps the thesis's rule (§4.3.1).
    fn looks_at_rest(&self) -> bool {
        !matches!(self.current(), State::Walk(_))
    }
}

/// Applies one command to the robot.
pub fn apply_command<R: Robot>(robot: &mut R, c: &Command) {
    match *c {
        Command::SetHead { yaw, pitch } => robot.set_head(yaw, pitch),
        Command::WalkVelocity { vx, vy, vtheta } => robot.walk_velocity(vx, vy, vtheta),
        Command::WalkTo { dx, dy, dtheta } => robot.walk_to(dx, dy, dtheta),
        Command::MoveHandTo(p) => robot.move_hand_to(p),
        Command::RollHand(a) => robot.roll_hand(a),
        Command::LiftSupportArm(dz) => robot.lift_support_arm(dz),
        Command::SetHandOpen(open) => robot.set_hand_open(open),
        Command::PlayMotion(m) => robot.play_motion(m),
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::super::test_support::machine_in;
    use super::super::{FineState, WalkState};
    use super::*;
    use nao_vision::histogram::{Mode, BINS};
    use nao_vision::{ObjectModel, TrackerParams, YuyvFrame};
    use std::boxed::Box;

    /// A black frame with a 40 × 40 px square of one colour (Y, U, V) in it.
    fn uniform(y: u8, u: u8, v: u8) -> std::vec::Vec<u8> {
        use nao_vision::frame::WIDTH;
        let mut f = [0, 128, 0, 128].repeat(nao_vision::frame::PIXELS / 2);
        for row in 100..140 {
            for pair in 80..100 {
                let i = 2 * (row * WIDTH + 2 * pair);
                f[i..i + 4].copy_from_slice(&[y, u, y, v]);
            }
        }
        f
    }

    /// A tracked frame (a coloured square) whose maximum back projection is below `track.min_peak_at_rest` (the object out
    /// of view: the maximum is the background's best match) gives no blob in the states that
    /// look at rest (fine positioning here); at or above it, with it 0 (the thesis's
    /// rule), or in the walk (smeared frames), the tracker's blob is kept.
    #[test]
    fn a_frame_peaking_below_min_peak_tracks_no_blob() {
        let mut hue = [0.0f32; BINS];
        let mut sat = [0.0f32; BINS];
        for b in 0..BINS {
            hue[b] = (b % 7) as f32;
            sat[b] = (b % 5 + 1) as f32;
        }
        let model = ObjectModel::from_counts(hue, sat, [[1.0; BINS]; BINS], Mode::Separable).unwrap();
        let mut tracker = Box::new(Tracker::new(model, TrackerParams::default()));
        let mut labeller = Box::new(Labeller::new());
        let mut on = crate::ControlParams::default();
        on.track.min_peak_at_rest = 128;
        let mut m = machine_in(State::FinePosition(FineState::new()), 0.0);
        m.core.params = on;
        let mut walking = machine_in(State::Walk(WalkState::new()), 0.0);
        walking.core.params = on;
        let min = m.params().track.min_peak_at_rest;
        let (mut below, mut above) = (0, 0);
        for y in (16..=235u8).step_by(40) {
            for u in (16..=240u8).step_by(16) {
                for v in (16..=240u8).step_by(16) {
                    let bytes = uniform(y, u, v);
                    let f = YuyvFrame::new(&bytes).unwrap();
                    let Vision::Tracked(got) =
                        m.run_vision(VisionRequest::Track, &f, &mut tracker, &mut labeller)
                    else {
                        panic!("a Track request gives Tracked")
                    };
                    let peak = tracker.last_peak();
                    if peak == 0 {
                        continue;
                    }
                    let raw = tracker.track(&f);
                    if raw.is_none() {
                        continue;
                    }
                    if peak < min {
                        below += 1;
                        let in_walk =
                            walking.run_vision(VisionRequest::Track, &f, &mut tracker, &mut labeller);
                        assert_eq!(in_walk, Vision::Tracked(raw), "the walk keeps the blob, peak {peak}");
                        assert_eq!(got, None, "peak {peak} < {min} at ({y}, {u}, {v})");
                    } else {
                        above += 1;
                        assert_eq!(got, raw, "peak {peak} >= {min} at ({y}, {u}, {v})");
                    }
                }
            }
        }
        assert!(below > 0 && above > 0, "{below} frames below and {above} above: both cases must occur");
        // min_peak_at_rest 0: the thesis's rule, every blob kept
        let mut p = crate::ControlParams::default();
        p.track.min_peak_at_rest = 0;
        m.core.params = p;
        for y in (16..=235u8).step_by(40) {
            let bytes = uniform(y, 128, 200);
            let f = YuyvFrame::new(&bytes).unwrap();
            let got = m.run_vision(VisionRequest::Track, &f, &mut tracker, &mut labeller);
            assert_eq!(got, Vision::Tracked(tracker.track(&f)));
        }
    }
}
