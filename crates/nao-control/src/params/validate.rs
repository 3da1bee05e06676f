//! [`ControlParams::validate`]: every field's range, the error naming the first bad field.

use super::{ControlParams, ParamError};

fn check(cond: bool, field: &'static str, reason: &'static str) -> Result<(), ParamError> {
    if cond {
        Ok(())
    } else {
        Err(ParamError { field, reason })
    }
}

fn finite(vals: &[f64], field: &'static str) -> Result<(), ParamError> {
    check(vals.iter().all(|v| v.is_finite()), field, "must be finite")
}

impl ControlParams {
    /// Checks every field's range; the error names the first bad field.
    pub fn validate(&self) -> Result<(), ParamError> {
        let h = &self.head;
        check(h.gain_yaw.is_finite(), "head.gain_yaw", "must be finite")?;
        check(h.gain_pitch.is_finite(), "head.gain_pitch", "must be finite")?;
        check(h.gain_yaw > 0.0 && h.gain_yaw <= 2.0, "head.gain_yaw", "must be in (0, 2]")?;
        check(h.gain_pitch > 0.0 && h.gain_pitch <= 2.0, "head.gain_pitch", "must be in (0, 2]")?;
        finite(&h.target_px, "head.target_px")?;
        check(
            (0.0..320.0).contains(&h.target_px[0]) && (0.0..240.0).contains(&h.target_px[1]),
            "head.target_px",
            "must lie in the 320x240 image",
        )?;
        finite(&h.yaw_limits, "head.yaw_limits")?;
        check(h.yaw_limits[0] < h.yaw_limits[1], "head.yaw_limits", "lower must be < upper")?;
        finite(&h.pitch_limits, "head.pitch_limits")?;
        check(h.pitch_limits[0] < h.pitch_limits[1], "head.pitch_limits", "lower must be < upper")?;
        check(h.max_step > 0.0, "head.max_step", "must be > 0 (inf: no bound)")?;
        check(h.max_step_widths > 0.0, "head.max_step_widths", "must be > 0 (inf: no bound)")?;
        let w = &self.walk;
        for (v, name) in [
            (w.c_theta, "walk.c_theta"),
            (w.c_x, "walk.c_x"),
            (w.c_md, "walk.c_md"),
            (w.stop_theta, "walk.stop_theta"),
            (w.stop_x, "walk.stop_x"),
        ] {
            check(v.is_finite(), name, "must be finite")?;
        }
        check(w.c_theta >= 0.0, "walk.c_theta", "must be >= 0 (eq. 4.2)")?;
        check(w.c_x >= 0.0, "walk.c_x", "must be >= 0 (eq. 4.3)")?;
        check(w.stop_theta > 0.0, "walk.stop_theta", "must be > 0")?;
        check(w.stop_x > 0.0, "walk.stop_x", "must be > 0")?;
        check(w.stop_steps >= 1, "walk.stop_steps", "must be >= 1")?;
        let s = &self.search;
        finite(&s.pitches, "search.pitches")?;
        finite(&s.yaws, "search.yaws")?;
        finite(&s.body_rotations, "search.body_rotations")?;
        check(s.min_area >= 1 && s.min_area <= 76_800, "search.min_area", "must be in 1..=76800")?;
        check(s.settle_s.is_finite() && s.settle_s >= 0.0, "search.settle_s", "must be >= 0")?;
        let f = &self.fine;
        finite(&f.target, "fine.target")?;
        check(f.tolerance.is_finite() && f.tolerance > 0.0, "fine.tolerance", "must be > 0")?;
        check(f.max_step.is_finite() && f.max_step > 0.0, "fine.max_step", "must be > 0")?;
        check(f.max_iterations >= 1, "fine.max_iterations", "must be >= 1")?;
        check(f.head_pitch.is_finite(), "fine.head_pitch", "must be finite")?;
        let g = &self.grasp;
        check(
            g.lambda.is_finite() && g.lambda > 0.0 && g.lambda <= 1.0,
            "grasp.lambda",
            "must be in (0, 1]",
        )?;
        check(
            (g.period_s - 0.3).abs() < 1e-9,
            "grasp.period_s",
            "must be 0.3: the executive releases the IBVS every 9 ticks of 1/30 s (executive::IBVS_TICKS)",
        )?;
        check(
            g.error_threshold_px.is_finite() && g.error_threshold_px > 0.0,
            "grasp.error_threshold_px",
            "must be > 0",
        )?;
        check(g.max_steps >= 1, "grasp.max_steps", "must be >= 1")?;
        check(
            g.motion_plane_height.is_finite() && g.motion_plane_height >= 0.0,
            "grasp.motion_plane_height",
            "must be >= 0",
        )?;
        finite(&g.target_offset_px, "grasp.target_offset_px")?;
        finite(g.interaction_inverse.as_flattened(), "grasp.interaction_inverse")?;
        let l = g.interaction_inverse;
        check(
            (l[0][0] * l[1][1] - l[0][1] * l[1][0]).abs() > 1e-12,
            "grasp.interaction_inverse",
            "must be invertible",
        )?;
        check(g.support_arm_lift.is_finite(), "grasp.support_arm_lift", "must be finite")?;
        check(g.approach.is_finite(), "grasp.approach", "must be finite")?;
        check(
            g.raise_after_close.is_finite() && g.raise_after_close >= 0.0,
            "grasp.raise_after_close",
            "must be finite and >= 0",
        )?;
        finite(&g.thumb_in_hand, "grasp.thumb_in_hand")?;
        finite(&g.start_xy, "grasp.start_xy")?;
        let c = &self.hand_check;
        check(c.min_area >= 1, "hand_check.min_area", "must be >= 1")?;
        check(
            c.region_half_size >= 1 && c.region_half_size <= 160,
            "hand_check.region_half_size",
            "must be in 1..=160",
        )?;
        check(c.cube_size.is_finite() && c.cube_size > 0.0, "hand_check.cube_size", "must be > 0")?;
        for (v, name) in [
            (c.region_cube_sizes, "hand_check.region_cube_sizes"),
            (c.min_face_fraction, "hand_check.min_face_fraction"),
            (c.max_centroid_offset, "hand_check.max_centroid_offset"),
        ] {
            check(v.is_finite() && v >= 0.0, name, "must be a number >= 0")?;
        }
        check(
            c.min_hand_opening.is_finite() && (0.0..1.0).contains(&c.min_hand_opening),
            "hand_check.min_hand_opening",
            "must be in [0, 1)",
        )?;
        let m = &self.machine;
        check(m.max_attempts >= 1 && m.max_attempts <= 10, "machine.max_attempts", "must be in 1..=10")?;
        check(m.lost_frames >= 1, "machine.lost_frames", "must be >= 1")?;
        for (v, name) in [
            (m.walk_timeout_s, "machine.walk_timeout_s"),
            (m.motion_timeout_s, "machine.motion_timeout_s"),
            (m.search_timeout_s, "machine.search_timeout_s"),
            (m.pushed_jump, "machine.pushed_jump"),
            (m.cool_timeout_s, "machine.cool_timeout_s"),
        ] {
            check(v.is_finite() && v > 0.0, name, "must be a positive number")?;
        }
        check(
            m.max_bow_temperature.is_finite() && m.max_bow_temperature >= 0.0,
            "machine.max_bow_temperature",
            "must be a temperature >= 0 °C (0: no check)",
        )?;
        Ok(())
    }
}
