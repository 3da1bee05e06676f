use super::*;

fn engine() -> WalkEngine {
    WalkEngine::new(WalkParams::default()).unwrap()
}

fn input(vx: f64, vy: f64, vt: f64) -> WalkInput {
    WalkInput { command: WalkCommand::new(vx, vy, vt), ..WalkInput::default() }
}

#[test]
fn standing_stays_standing() {
    let mut e = engine();
    for _ in 0..100 {
        let o = e.cycle(&WalkInput::default()).unwrap();
        assert!(!o.walking && o.support == Support::Double);
        assert!(o.odometry.x.abs() < 1e-12 && o.odometry.y.abs() < 1e-12);
        assert!(o.left.knee_pitch > 0.2, "knees bent at torso height 0.315");
        assert_eq!(o.left.hip_yaw_pitch, o.right.hip_yaw_pitch);
    }
}

#[test]
fn commands_are_clamped_or_zeroed() {
    let mut e = engine();
    let o = e.cycle(&input(2.0, -3.0, 0.5)).unwrap();
    assert_eq!(o.command_status, CommandStatus::Clamped);
    assert_eq!(o.command, WalkCommand::new(1.0, -1.0, 0.5));
    let o = e.cycle(&input(f64::NAN, 0.0, 0.2)).unwrap();
    assert_eq!(o.command_status, CommandStatus::NonFiniteZeroed);
    assert_eq!(o.command, WalkCommand::default());
    let o = e.cycle(&input(0.3, 0.0, f64::INFINITY)).unwrap();
    assert_eq!(o.command_status, CommandStatus::NonFiniteZeroed);
    assert!(o.joints().iter().all(|q| q.is_finite()));
    let o = e.cycle(&input(0.3, 0.0, 0.0)).unwrap();
    assert_eq!(o.command_status, CommandStatus::Accepted);
}

#[test]
fn bad_parameters_are_named() {
    let mut p = WalkParams::default();
    p.steps.step_period = 0.7;
    assert!(matches!(WalkEngine::new(p), Err(WalkError::InvalidParameter("step_period"))));
    let mut p = WalkParams::default();
    p.preview.com_height = 0.5;
    assert!(matches!(WalkEngine::new(p), Err(WalkError::InvalidParameter("preview.com_height"))));
    let mut p = WalkParams::default();
    p.balance.max_correction = f64::NAN;
    assert!(matches!(WalkEngine::new(p), Err(WalkError::InvalidParameter("max_correction"))));
}

#[test]
fn gyro_feedback_moves_the_support_ankle_only() {
    let run = |balance: BalanceParams, gyro: Option<[f64; 2]>| {
        let mut e = WalkEngine::new(WalkParams { balance, ..WalkParams::default() }).unwrap();
        let mut out = None;
        for k in 0..150 {
            let inp = WalkInput { gyro: if k == 149 { gyro } else { None }, ..input(1.0, 0.0, 0.0) };
            out = Some(e.cycle(&inp).unwrap());
        }
        out.unwrap()
    };
    let open = run(BalanceParams::open_loop(), Some([0.4, 0.4]));
    let none = run(BalanceParams::default(), None);
    assert_eq!(open.joints(), none.joints(), "open loop ignores the gyro");
    let fed = run(BalanceParams::default(), Some([0.4, 0.4]));
    assert!(none.support != Support::Double, "the test samples single support");
    let (sup, sw, sup_none, sw_none) = match none.support {
        Support::Left => (fed.left, fed.right, none.left, none.right),
        _ => (fed.right, fed.left, none.right, none.left),
    };
    assert!((sup.ankle_pitch - sup_none.ankle_pitch - 0.02).abs() < 1e-12);
    assert!((sup.ankle_roll - sup_none.ankle_roll - 0.02).abs() < 1e-12);
    assert_eq!(sw, sw_none, "the swing leg is not corrected");
}

#[test]
fn zmp_feedback_reads_the_measurement_in_the_torso_ground_frame() {
    let balance = BalanceParams { ankle_pitch_per_zmp_error: 1.0, ..BalanceParams::open_loop() };
    let mut e = WalkEngine::new(WalkParams { balance, ..WalkParams::default() }).unwrap();
    for _ in 0..150 {
        e.cycle(&input(1.0, 0.0, 0.5)).unwrap();
    }
    // what this cycle plans, then the same cycle with the ZMP measured 1 cm behind it
    let plain = e.clone().cycle(&input(1.0, 0.0, 0.5)).unwrap();
    let r = plain.odometry.inverse_transform(plain.zmp_reference);
    let at = |dx: f64| {
        let inp = WalkInput { measured_zmp: Some([r[0] - dx, r[1]]), ..input(1.0, 0.0, 0.5) };
        e.clone().cycle(&inp).unwrap()
    };
    assert_eq!(at(0.0).joints(), plain.joints(), "no error, no correction");
    let fed = at(0.01);
    let (got, want) = match plain.support {
        Support::Left => (fed.left.ankle_pitch, plain.left.ankle_pitch),
        Support::Right => (fed.right.ankle_pitch, plain.right.ankle_pitch),
        Support::Double => (fed.left.ankle_pitch, plain.left.ankle_pitch),
    };
    assert!((got - want - 0.01).abs() < 1e-12, "{got} vs {want}");
}

#[test]
fn cycle_work_is_bounded() {
    let mut e = engine();
    let mut max = 0;
    let commands = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, -1.0), (-1.0, 0.5, 0.5), (0.0, 0.0, 0.0)];
    for (vx, vy, vt) in commands {
        for _ in 0..300 {
            e.cycle(&input(vx, vy, vt)).unwrap();
            max = max.max(e.last_cycle_work());
        }
    }
    assert!(max <= MAX_CYCLE_WORK, "{max} > {MAX_CYCLE_WORK}");
    assert!(max >= PREVIEW_SAMPLES as u32, "the preview looks at every sample: {max}");
}

/// A walk from standing starts `start_lead` after its command: the ZMP reference leaves the
/// feet's midpoint then, and the first foot swings after the start double support (the first
/// turn of the torso, the feet's mean yaw, comes with that swing).
#[test]
fn a_walk_from_standing_starts_start_lead_after_the_command() {
    for lead in [0.4, StepParams::default_start_lead()] {
        let mut p = WalkParams::default();
        p.steps.start_lead = lead;
        walk_starts_after(p);
    }
    let mut p = WalkParams::default();
    p.steps.start_lead = 0.9;
    assert!(matches!(WalkEngine::new(p), Err(WalkError::InvalidParameter("start_lead"))));
}

fn walk_starts_after(p: WalkParams) {
    let s = &p.steps;
    let mut e = WalkEngine::new(p).unwrap();
    let (mut left_midpoint, mut swing, mut turned) = (None, None, None);
    for k in 1..=300 {
        let o = e.cycle(&input(0.0, 0.0, -1.0)).unwrap();
        let t = k as f64 * CYCLE_TIME;
        if left_midpoint.is_none() && o.zmp_reference[1].abs() > 1e-9 {
            left_midpoint = Some(t);
        }
        if swing.is_none() && o.support != Support::Double {
            swing = Some(t);
        }
        if turned.is_none() && o.odometry.theta < -0.01 {
            turned = Some(t);
        }
    }
    let (zmp, swing, turned) = (left_midpoint.unwrap(), swing.unwrap(), turned.unwrap());
    let ds = s.start_stop_double_support;
    assert!((zmp - s.start_lead).abs() <= 2.0 * CYCLE_TIME, "ZMP leaves the midpoint at {zmp} s");
    assert!((swing - (s.start_lead + ds)).abs() <= 2.0 * CYCLE_TIME, "first swing at {swing} s");
    assert!(turned < s.start_lead + ds + s.step_period, "the torso turns at {turned} s");
}
