#!/usr/bin/env python3
"""Breaks each nao-motion behaviour once (a one-line mutation), runs the test that should
catch it, restores the file, and prints whether the test failed. Usage:
`python3 scripts/motion_mutants.py [index ...]` (no index: all). Run on a clean tree."""
import subprocess, sys
import os
repo=os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
root=repo+'/crates/nao-motion/'
M = [
 ("dimensions: FootHeight 45.11 mm", "src/dimensions.rs", "pub const FOOT_HEIGHT: f64 = 0.04519;", "pub const FOOT_HEIGHT: f64 = 0.04511;", "--lib dimensions::tests::offsets_match_the_urdf"),
 ("dimensions: RAnkleRoll upper 0.397880", "src/dimensions.rs", "r(-0.768992, 0.397935),", "r(-0.768992, 0.39788),", "--lib dimensions::tests::leg_axes_and_limits_match_the_urdf"),
 ("ik: HipYawPitch axis mirrored", "src/leg_ik.rs", "rx(-s * FRAC_PI_4) * ry(q) * rx(s * FRAC_PI_4)", "rx(s * FRAC_PI_4) * ry(q) * rx(-s * FRAC_PI_4)", "--lib leg_ik::tests::hip_yaw_pitch_axis_is_the_urdf_axis"),
 ("ik: Euler split with the wrong 45° sign", "src/leg_ik.rs", "let n = rx(s * FRAC_PI_4) * r * rx(-ankle_roll)", "let n = rx(-s * FRAC_PI_4) * r * rx(-ankle_roll)", "--lib leg_ik::tests::inverse_round_trips_random_reachable_poses"),
 ("ik: 5-DoF ankle roll sign", "src/leg_ik.rs", "let ankle_roll = atan2(-m.y, sqrt(m.x * m.x + m.z * m.z));", "let ankle_roll = atan2(m.y, sqrt(m.x * m.x + m.z * m.z));", "--lib leg_ik::tests::inverse_with_given_hip_yaw_pitch_matches_position_and_normal"),
 ("ik: no reach check", "src/leg_ik.rs", "    if d > l1 + l2 {\n        return Err", "    if d > 10.0 {\n        return Err", "--lib leg_ik::tests::unreachable_and_non_finite_targets_are_errors"),
 ("preview: feedback sign flipped (Ac = A + BK, u = +K x)", "src/walk/preview.rs", "let mut u = -g.integral * self.error_sum - (0..3)", "let mut u = g.integral * self.error_sum + (0..3)", "--lib walk::preview::tests::tracks_a_ramp_of_the_reference_with_preview"),
 ("preview: closed loop built with the wrong sign", "src/walk/preview.rs", "ac[i][j] -= bt[i] * k[j];", "ac[i][j] += bt[i] * k[j];", "--lib walk::preview::tests::closed_loop_is_stable"),
 ("preview: 10 % less state feedback in the preview recursion", "src/walk/preview.rs", "ac[i][j] -= bt[i] * k[j];", "ac[i][j] -= 0.9 * bt[i] * k[j];", "--lib walk::preview::tests::gains_match_an_independent_doubling_solution"),
 ("preview: Riccati weight R 1e-5 for 1e-6", "src/walk/preview.rs", "r_jerk: 1e-6,", "r_jerk: 1e-5,", "--lib walk::preview::tests::gains_match_an_independent_doubling_solution"),
 ("preview: preview term dropped (ramp test)", "src/walk/preview.rs", "            u -= gp * reference(j + 1);", "            let _ = (gp, reference(j + 1));", "--lib walk::preview::tests::tracks_a_ramp_of_the_reference_with_preview"),
 ("preview: preview term dropped (gain shape)", "src/walk/preview.rs", "        preview[0] = -k[0];", "        preview[0] = k[0];", "--lib walk::preview::tests::preview_gains_have_kajitas_shape"),
 ("walk: preview term dropped (CoM tracking over 10 s)", "src/walk/preview.rs", "            u -= gp * reference(j + 1);", "            let _ = (gp, reference(j + 1));", "--test walk straight_at_full_speed"),
 ("walk: start at once (no preview lead)", "src/walk/planner.rs", "self.regular(p, command, t0.max(until), p.start_stop_double_support, Some(from))", "self.regular(p, command, t0, p.start_stop_double_support, Some(from))", "--test walk straight_at_full_speed"),
 ("walk: half step length", "src/walk/planner.rs", "let dx = c.vx * p.max_step_x;", "let dx = c.vx * p.max_step_x / 2.0;", "--test walk straight_at_full_speed"),
 ("walk: ZMP to the swing foot", "src/walk/planner.rs", "        let to = self.zmp_point(p, support_side);\n        let ss = p.step_period * (1.0 - p.double_support_ratio);\n        self.next_swing = support_side;\n        self.step_with(StepKind::Regular", "        let to = self.zmp_point(p, swing);\n        let ss = p.step_period * (1.0 - p.double_support_ratio);\n        self.next_swing = support_side;\n        self.step_with(StepKind::Regular", "--test walk straight_at_full_speed"),
 ("walk: ZMP 6 cm ahead of the sole", "src/walk/planner.rs", "self.foot(side).transform([p.zmp_offset_x, 0.0])", "self.foot(side).transform([p.zmp_offset_x, side.sign() * 0.06])", "--test walk straight_at_full_speed"),
 ("walk: half turn per step", "src/walk/planner.rs", "let dtheta = c.vtheta * p.max_step_theta;", "let dtheta = c.vtheta * p.max_step_theta / 2.0;", "--test walk turning_at_full_rate"),
 ("walk: no foot clearance", "src/walk/planner.rs", "    let y = y.max(y1).max(y2);", "    let y = y.max(y1 * 0.0).max(y2 * 0.0);", "--test walk turning_at_full_rate"),
 ("walk: feet may open beyond MaxStepY", "src/walk/planner.rs", "let y = (m * nominal.y).min(p.max_step_y);", "let y = m * nominal.y;", "--test walk changing_commands"),
 ("walk: no yaw reduction when keeping clear needs more than MaxStepY", "src/walk/planner.rs", "        if m * rel.y <= p.max_step_y + 1e-12 {", "        if true {", "--lib walk::planner::tests::the_swing_foot_stays_within_max_step_y"),
 ("walk: sideways on every step", "src/walk/planner.rs", "let dy = if c.vy * s > 0.0 {", "let dy = if c.vy * s != 0.0 {", "--test walk sideways_opens"),
 ("walk: closing step to half the separation", "src/walk/planner.rs", "let target = support.compose(&Pose2::new(0.0, s * p.foot_separation, 0.0));", "let target = support.compose(&Pose2::new(0.0, s * p.foot_separation / 2.0, 0.0));", "--test walk stop_brings"),
 ("walk: no final double support", "src/walk/planner.rs", "ds: p.start_stop_double_support,\n            ss: 0.0,", "ds: 0.01,\n            ss: 0.0,", "--test walk stop_brings"),
 ("walk: NaN passed through", "src/walk/mod.rs", "            return (WalkCommand::default(), CommandStatus::NonFiniteZeroed);", "            return (*c, CommandStatus::NonFiniteZeroed);", "--test walk non_finite"),
 ("walk: no clamping", "src/walk/mod.rs", "WalkCommand::new(c.vx.clamp(-1.0, 1.0), c.vy.clamp(-1.0, 1.0), c.vtheta.clamp(-1.0, 1.0));", "*c;", "--lib walk::tests::commands_are_clamped_or_zeroed"),
 ("walk: gyro correction on the swing leg too", "src/walk/mod.rs", "        if support != Support::Right {\n            apply(&mut left, LegSide::Left);", "        if true {\n            apply(&mut left, LegSide::Left);", "--lib walk::tests::gyro_feedback_moves_the_support_ankle_only"),
 ("walk: ZMP error measured - reference", "src/walk/mod.rs", "[r[0] - m[0], r[1] - m[1]]", "[m[0] - r[0], m[1] - r[1]]", "--lib walk::tests::zmp_feedback_reads_the_measurement_in_the_torso_ground_frame"),
 ("walk: ZMP reference compared in the walk frame, not the torso's", "src/walk/mod.rs", "let r = torso.inverse_transform(zmp_reference);", "let r = zmp_reference;", "--lib walk::tests::zmp_feedback_reads_the_measurement_in_the_torso_ground_frame"),
 ("balance: ankle pitch sign flipped", "src/walk/balance.rs", "ankle_pitch: (self.ankle_pitch_per_pitch_rate * pitch_rate", "ankle_pitch: (-self.ankle_pitch_per_pitch_rate * pitch_rate", "--lib walk::balance::tests::corrections_have_the_documented_signs_and_bounds"),
 ("walk: preview lookup rescans the plan (unbounded hint)", "src/walk/mod.rs", "            *r = self.zmp_at(self.time(self.tick + j as u64), &mut hint, &mut work);", "            hint = 0;\n            *r = self.zmp_at(self.time(self.tick + j as u64), &mut hint, &mut work);", "--lib walk::tests::cycle_work_is_bounded"),
 ("swing: sin(pi s) lift (jolts at touch-down)", "src/walk/swing.rs", "0.5 * (1.0 - libm_cos(2.0 * core::f64::consts::PI * s)) * height", "nalgebra::ComplexField::sin(core::f64::consts::PI * s) * height", "--lib walk::swing::tests::lift_peaks_at_mid_swing_and_lands"),
 ("keyframes: linear interpolation", "src/keyframes.rs", "h00 * qa[j] + h10 * h * tangent(i, j) + h01 * qb[j] + h11 * h * tangent(i + 1, j)", "qa[j] + s * (qb[j] - qa[j]) + 0.0 * (h00 + h10 + h01 + h11 + tangent(i, j))", "--lib keyframes::tests::smooth_and_without_overshoot"),
 ("keyframes: Catmull-Rom tangents (overshoot)", "src/keyframes.rs", "            if d0 * d1 <= 0.0 {\n                return 0.0;\n            }", "            if d0 * d1 <= 0.0 {\n                return (d0 + d1) / 2.0;\n            }", "--lib keyframes::tests::smooth_and_without_overshoot"),
 ("keyframes: start posture ignored", "src/keyframes.rs", "let lead = start.filter(", "let lead = None::<&[f64; J]>.or(None).filter(|_| false).or(start.filter(|_| false)).filter(", "--lib keyframes::tests::the_player_starts_from_the_current_posture"),
]
only = sys.argv[1:]
for k,(name, f, a, b, test) in enumerate(M):
    if only and str(k) not in only: continue
    p = root + f
    s = open(p).read()
    if a not in s:
        print(f"[{k}] {name}: PATTERN NOT FOUND"); continue
    open(p,'w').write(s.replace(a, b, 1))
    try:
        args = ['cargo','test','-q','-p','nao-motion'] + test.split()[:2] + ([test.split()[2]] if len(test.split())>2 else []) 
        r = subprocess.run(args, cwd=repo, capture_output=True, text=True, timeout=600)
        out = r.stdout + r.stderr
        failed = r.returncode != 0
        msg = ''
        for line in out.splitlines():
            if 'panicked' in line or line.startswith('error') :
                msg = line.strip()[:150]; 
            if 'panicked' in line: 
                i = out.splitlines().index(line); msg = ' | '.join(l.strip() for l in out.splitlines()[i:i+2])[:220]; break
        print(f"[{k}] {name}: {'FAILS (good)' if failed else 'STILL PASSES (bad)'} :: {msg}", flush=True)
    finally:
        open(p,'w').write(s)
