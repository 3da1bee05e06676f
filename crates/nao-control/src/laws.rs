//! Head tracking (eq. 4.1), the walk velocity law (eq. 4.2–4.3), the stop rule (§4.3.4) and
//! the search pattern (§5.1). [`head_and_walk`] is the executive's laws task: both laws for
//! one tracked blob, whose [`LawOutputs`] the state machine consumes.

use crate::params::{HeadParams, SearchParams, WalkParams};
use nao_geom::camera::{CameraModel, Pixel};
use nao_geom::GeomError;

/// Eq. 4.1: `u = (o_a − t_a) ⊙ h_c`, the head angle change (d_yaw, d_pitch) that moves the
/// object pixel towards the target pixel; angles from [`CameraModel::pixel_to_angles`].
pub fn head_control(
    camera: &CameraModel,
    object_px: Pixel,
    params: &HeadParams,
) -> Result<(f64, f64), GeomError> {
    let (oy, op) = camera.pixel_to_angles(object_px)?;
    let (ty, tp) = camera.pixel_to_angles(Pixel::new(params.target_px[0], params.target_px[1]))?;
    Ok(((oy - ty) * params.gain_yaw, (op - tp) * params.gain_pitch))
}

/// A head change no longer than `max_step` rad (its length in (yaw, pitch)): a longer one
/// is scaled down to it, its direction kept ([`HeadParams::max_step`], ours; an infinite bound
/// keeps every change). A non-finite change, or a NaN or non-positive bound, gives no change.
pub fn bound_step(delta: (f64, f64), max_step: f64) -> (f64, f64) {
    let n = libm::hypot(delta.0, delta.1);
    if !n.is_finite() || !(max_step > 0.0) {
        return (0.0, 0.0);
    }
    if n <= max_step {
        return delta;
    }
    let k = max_step / n;
    (delta.0 * k, delta.1 * k)
}

/// The bound on one law step's head change, rad: the smaller of [`HeadParams::max_step`] and
/// [`HeadParams::max_step_widths`] widths of the object, `object_width_px` wide as specified,
/// at the image centre (`width / fx` rad). Without a width (nothing specified yet, or not a
/// positive one) only `max_step` bounds it.
pub fn step_bound(camera: &CameraModel, object_width_px: Option<f64>, params: &HeadParams) -> f64 {
    let by_width = match object_width_px {
        Some(w) if w > 0.0 && camera.intrinsics.fx > 0.0 => params.max_step_widths * w / camera.intrinsics.fx,
        _ => f64::INFINITY,
    };
    // NaN (a NaN width) leaves the fixed bound
    if by_width < params.max_step {
        by_width
    } else {
        params.max_step
    }
}

/// Applies a head change and clamps to the joint limits (§4.3.3).
pub fn apply_head(yaw: f64, pitch: f64, delta: (f64, f64), params: &HeadParams) -> (f64, f64) {
    (
        (yaw + delta.0).clamp(params.yaw_limits[0], params.yaw_limits[1]),
        (pitch + delta.1).clamp(params.pitch_limits[0], params.pitch_limits[1]),
    )
}

/// Eq. 4.2–4.3: `(v_x, v_Θ)` from the head angles, both clamped to [−1, 1].
/// `v_Θ = c_Θ · yaw³`; `v_x = (1 − exp(−c_x · (−pitch + c_MD))) · (1 − |v_Θ|)`.
pub fn walk_velocity(head_yaw: f64, head_pitch: f64, params: &WalkParams) -> (f64, f64) {
    if !head_yaw.is_finite() || !head_pitch.is_finite() {
        return (0.0, 0.0);
    }
    let vt = (params.c_theta * head_yaw * head_yaw * head_yaw).clamp(-1.0, 1.0);
    // the ramp is clamped before the product: far beyond the pitch limits it is -inf, and
    // -inf · 0 (a saturated turn) would be NaN; within the limits it lies in (-0.6, 1)
    let ramp = (1.0 - libm::exp(-params.c_x * (-head_pitch + params.c_md))).clamp(-1.0, 1.0);
    let vx = (ramp * (1.0 - vt.abs())).clamp(-1.0, 1.0);
    (vx, vt)
}

/// What the head and walk laws computed for one tracked blob: the laws task's outputs, which
/// the state machine consumes ([`crate::machine::CycleInputs::laws`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct LawOutputs {
    /// The blob's centre the laws were computed for, px (the machine uses the outputs only
    /// for the blob it acts on).
    pub blob_center: (f64, f64),
    /// The head angles to command (yaw, pitch), rad: the sensed ones moved by eq. 4.1 and
    /// clamped to the joint limits (§4.3.3); the sensed ones, clamped, when eq. 4.1 failed.
    pub head: (f64, f64),
    /// Why eq. 4.1 failed (the head then holds), if it did.
    pub head_error: Option<GeomError>,
    /// `(v_x, v_Θ)` of eq. 4.2–4.3 at the commanded head angles.
    pub walk: (f64, f64),
}

/// The laws task: head tracking (eq. 4.1, [`head_control`], bounded by [`bound_step`] to
/// [`step_bound`] for an object `object_width_px` wide, and applied by [`apply_head`])
/// towards the blob centred on `blob_center` from the sensed head angles, and the walk
/// velocity ([`walk_velocity`]) at the commanded angles.
pub fn head_and_walk(
    camera: &CameraModel,
    blob_center: (f64, f64),
    object_width_px: Option<f64>,
    sensed_head: (f64, f64),
    head: &HeadParams,
    walk: &WalkParams,
) -> LawOutputs {
    let (delta, head_error) = match head_control(camera, Pixel::new(blob_center.0, blob_center.1), head) {
        Ok(d) => (bound_step(d, step_bound(camera, object_width_px, head)), None),
        Err(e) => ((0.0, 0.0), Some(e)),
    };
    let (yaw, pitch) = apply_head(sensed_head.0, sensed_head.1, delta, head);
    LawOutputs { blob_center, head: (yaw, pitch), head_error, walk: walk_velocity(yaw, pitch, walk) }
}

/// §4.3.4: stop when |v_Θ| < 0.02 and v_x < 0.21 for 10 consecutive steps.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct StopCriterion {
    count: u32,
}

impl StopCriterion {
    /// Feeds one step; returns true on the step that completes the run of qualifying steps.
    pub fn update(&mut self, vx: f64, vtheta: f64, params: &WalkParams) -> bool {
        if vtheta.abs() < params.stop_theta && vx < params.stop_x {
            self.count = self.count.saturating_add(1);
        } else {
            self.count = 0;
        }
        self.count >= params.stop_steps
    }
    /// Consecutive qualifying steps so far.
    pub fn count(&self) -> u32 {
        self.count
    }
    /// Starts over.
    pub fn reset(&mut self) {
        self.count = 0;
    }
}

/// What the search does next (§5.1).
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum SearchStep {
    /// Look with the head at (yaw, pitch).
    Look {
        /// Head yaw.
        yaw: f64,
        /// Head pitch.
        pitch: f64,
    },
    /// Turn the body by this angle (rad, positive left).
    Turn(f64),
    /// All poses of all sweeps seen: the room is empty.
    Exhausted,
}

/// The search pattern: every (pitch, yaw) pose, then a body rotation, for each of the sweeps.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub struct SearchPattern {
    sweep: usize,
    pose: usize,
}

impl SearchPattern {
    /// The next step, advancing the pattern.
    pub fn next(&mut self, params: &SearchParams) -> SearchStep {
        let poses = params.pitches.len() * params.yaws.len();
        if self.sweep >= params.body_rotations.len() {
            return SearchStep::Exhausted;
        }
        if self.pose < poses {
            let (pi, yi) = (self.pose / params.yaws.len(), self.pose % params.yaws.len());
            self.pose += 1;
            return SearchStep::Look { yaw: params.yaws[yi], pitch: params.pitches[pi] };
        }
        let turn = params.body_rotations[self.sweep];
        self.sweep += 1;
        self.pose = 0;
        if self.sweep >= params.body_rotations.len() || turn == 0.0 {
            // The last sweep's rotation (0 in §5.1) ends the search.
            self.sweep = params.body_rotations.len();
            return SearchStep::Exhausted;
        }
        SearchStep::Turn(turn)
    }
}

#[cfg(test)]
#[path = "laws_blur.rs"]
mod blur;

#[cfg(test)]
mod tests {
    use super::*;

    /// A large error, as on the first walk frame after Specify (the cube found at the image's
    /// left edge, the head at the search's yaw 1.047, the cube 40 px wide as specified): eq.
    /// 4.1 asks about 0.3 rad at once; the laws task commands exactly the bound in eq. 4.1's
    /// direction, and the walk law runs at the bounded angles. A small error is corrected in
    /// full, and without bounds the law is the thesis's.
    #[test]
    fn a_large_error_gives_a_step_bounded_in_eq_4_1s_direction() {
        let p = ControlParams::default();
        let cam = BOTTOM_CAMERA_V33;
        let sensed = (1.047, 0.0);
        let width = Some(40.0);
        let bound = step_bound(&cam, width, &p.head);
        assert!(bound.is_finite() && bound > 0.0, "{bound}");
        let full = head_control(&cam, Pixel::new(20.0, 139.0), &p.head).unwrap();
        let n = libm::hypot(full.0, full.1);
        assert!(n > 3.0 * bound, "eq. 4.1 asks {n} rad, the bound is {bound}");
        let l = head_and_walk(&cam, (20.0, 139.0), width, sensed, &p.head, &p.walk);
        let step = (l.head.0 - sensed.0, l.head.1 - sensed.1);
        assert!((libm::hypot(step.0, step.1) - bound).abs() < 1e-12, "{step:?}");
        let cross = step.0 * full.1 - step.1 * full.0;
        assert!(cross.abs() < 1e-12 && step.0 * full.0 > 0.0, "{step:?} along {full:?}");
        assert_eq!(l.walk, walk_velocity(l.head.0, l.head.1, &p.walk));
        // within the bound: eq. 4.1's whole change
        let near = head_and_walk(&cam, (163.0, 81.0), width, sensed, &p.head, &p.walk);
        let d = head_control(&cam, Pixel::new(163.0, 81.0), &p.head).unwrap();
        assert!(libm::hypot(d.0, d.1) < bound);
        assert_eq!(near.head, apply_head(sensed.0, sensed.1, d, &p.head));
        // no bounds: the thesis's law
        let mut thesis = p.head;
        (thesis.max_step, thesis.max_step_widths) = (f64::INFINITY, f64::INFINITY);
        let t = head_and_walk(&cam, (20.0, 139.0), width, sensed, &thesis, &p.walk);
        assert_eq!(t.head, apply_head(sensed.0, sensed.1, full, &thesis));
    }

    /// The bound is the smaller of the fixed one and the width's; without a (valid) width it
    /// is the fixed one.
    #[test]
    fn the_step_bound_is_the_smaller_of_the_fixed_and_the_widths() {
        let cam = BOTTOM_CAMERA_V33;
        let mut h = ControlParams::default().head;
        (h.max_step, h.max_step_widths) = (0.08, 0.5);
        let w = 0.5 * 40.0 / cam.intrinsics.fx;
        assert!((step_bound(&cam, Some(40.0), &h) - w).abs() < 1e-15);
        assert_eq!(step_bound(&cam, Some(400.0), &h), 0.08);
        for width in [None, Some(0.0), Some(-3.0), Some(f64::NAN)] {
            assert_eq!(step_bound(&cam, width, &h), 0.08, "{width:?}");
        }
    }

    #[test]
    fn bound_step_keeps_short_changes_and_refuses_bad_input() {
        assert_eq!(bound_step((0.03, -0.04), 0.1), (0.03, -0.04));
        let (y, p) = bound_step((0.3, -0.4), 0.1);
        assert!((y - 0.06).abs() < 1e-15 && (p + 0.08).abs() < 1e-15);
        assert_eq!(bound_step((0.3, -0.4), f64::INFINITY), (0.3, -0.4));
        for (d, b) in
            [((f64::NAN, 0.0), 0.1), ((f64::INFINITY, 0.0), 0.1), ((0.2, 0.0), 0.0), ((0.2, 0.0), f64::NAN)]
        {
            assert_eq!(bound_step(d, b), (0.0, 0.0), "{d:?} {b}");
        }
    }

    #[test]
    fn walk_velocity_is_finite_for_any_finite_head_angles() {
        let p = crate::params::ControlParams::default().walk;
        for (yaw, pitch) in [(2.0, 143.0), (-2.0, 143.0), (1e3, -1e3), (0.0, 1e300), (5.0, -5.0)] {
            let (vx, vt) = walk_velocity(yaw, pitch, &p);
            assert!(vx.is_finite() && vt.is_finite(), "({yaw}, {pitch}) -> ({vx}, {vt})");
            assert!(vx.abs() <= 1.0 && vt.abs() <= 1.0);
        }
    }
    use crate::params::ControlParams;
    use nao_geom::camera::BOTTOM_CAMERA_V33;

    #[test]
    fn walk_law_spot_values_fig_4_8() {
        let w = ControlParams::default().walk;
        let (vx, vt) = walk_velocity(0.0, 0.43, &w);
        assert!(vx.abs() < 1e-12 && vt == 0.0);
        let (vx, _) = walk_velocity(0.0, -0.6720, &w);
        assert!((vx - (1.0 - (-5.0f64 * (0.6720 + 0.43)).exp())).abs() < 1e-12);
        assert!(walk_velocity(0.5, 0.0, &w).1 > 0.0);
        assert!(walk_velocity(-0.5, 0.0, &w).1 < 0.0);
        assert!((walk_velocity(0.5, 0.0, &w).1 - 0.8 * 0.125).abs() < 1e-12);
        // clamping: v_Θ saturates at ±1, and then v_x is 0
        let (vx, vt) = walk_velocity(2.0, 0.0, &w);
        assert_eq!(vt, 1.0);
        assert_eq!(vx, 0.0);
        // pitch beyond c_MD makes v_x negative (walk back), clamped to [-1, 1]
        assert!(walk_velocity(0.0, 0.5149, &w).0 < 0.0);
        assert!(walk_velocity(0.0, 100.0, &w).0 >= -1.0);
    }

    #[test]
    fn stop_fires_on_tenth_step_and_resets() {
        let w = ControlParams::default().walk;
        let mut s = StopCriterion::default();
        for i in 1..=9 {
            assert!(!s.update(0.1, 0.01, &w), "step {i}");
        }
        assert!(s.update(0.1, 0.01, &w));
        s.reset();
        for _ in 0..9 {
            s.update(0.1, 0.0, &w);
        }
        assert!(!s.update(0.3, 0.0, &w), "non-qualifying step resets");
        assert_eq!(s.count(), 0);
        for _ in 0..9 {
            assert!(!s.update(0.0, -0.019, &w));
        }
        assert!(s.update(0.0, -0.019, &w));
    }

    /// §5.1, step by step: each sweep looks at the 3 pitches × 5 yaws (pitch by pitch, yaw
    /// by yaw), then turns the body by Θ = (2, 2, 0): two turns of 2 rad, and after the third
    /// sweep (Θ = 0) the search is exhausted — 45 looks and 2 turns in all.
    #[test]
    fn search_visits_15_poses_then_turns() {
        let pitches = [-0.4363, 0.0, 0.4363];
        let yaws = [-1.047, -0.524, 0.0, 0.524, 1.047];
        let mut expected = [SearchStep::Exhausted; 48];
        let mut n = 0;
        for sweep in 0..3 {
            for pitch in pitches {
                for yaw in yaws {
                    expected[n] = SearchStep::Look { yaw, pitch };
                    n += 1;
                }
            }
            if sweep < 2 {
                expected[n] = SearchStep::Turn(2.0);
                n += 1;
            }
        }
        assert_eq!(n, 47);
        let p = ControlParams::default().search;
        let mut s = SearchPattern::default();
        for (i, want) in expected.iter().enumerate() {
            assert_eq!(s.next(&p), *want, "step {i}");
        }
        assert_eq!(s.next(&p), SearchStep::Exhausted, "stays exhausted");
    }

    #[test]
    fn the_laws_task_is_the_head_law_then_the_walk_law_at_the_commanded_angles() {
        let p = ControlParams::default();
        let cam = BOTTOM_CAMERA_V33;
        let l = head_and_walk(&cam, (250.0, 150.0), Some(30.0), (0.1, 0.2), &p.head, &p.walk);
        let bound = step_bound(&cam, Some(30.0), &p.head);
        let delta = bound_step(head_control(&cam, Pixel::new(250.0, 150.0), &p.head).unwrap(), bound);
        assert_eq!(l.head, apply_head(0.1, 0.2, delta, &p.head));
        assert_eq!(l.walk, walk_velocity(l.head.0, l.head.1, &p.walk));
        assert_eq!((l.blob_center, l.head_error), ((250.0, 150.0), None));
        // a centre whose angles fail: the head holds (clamped) and the error is reported
        let bad = head_and_walk(&cam, (f64::NAN, 150.0), Some(30.0), (3.0, 0.2), &p.head, &p.walk);
        assert!(bad.head_error.is_some());
        assert_eq!(bad.head, apply_head(3.0, 0.2, (0.0, 0.0), &p.head));
    }

    #[test]
    fn head_moves_towards_the_object() {
        let h = ControlParams::default().head;
        let cam = BOTTOM_CAMERA_V33;
        // Object right of and below the target: turn right (yaw < 0) and look down (pitch > 0).
        let (dy, dp) = head_control(&cam, Pixel::new(250.0, 150.0), &h).unwrap();
        assert!(dy < 0.0 && dp > 0.0);
        let (dy, dp) = head_control(&cam, Pixel::new(160.0, 80.0), &h).unwrap();
        assert!(dy.abs() < 1e-12 && dp.abs() < 1e-12);
        assert_eq!(apply_head(2.0, 0.5, (1.0, 1.0), &h), (2.0857, 0.5149));
    }
}
