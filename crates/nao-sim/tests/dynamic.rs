//! The dynamic Nao (issue 12, step 1): standing still, pushes, foot force sensors, encoders.
//! Run in release: `cargo test --release -p nao-sim --test dynamic`.

use nalgebra::{Isometry3, Vector3};
use nao_sim::dynamic::sensors::ImuErrors;
use nao_sim::dynamic::{room_world, DynamicError, DynamicNao, DynamicParams};
use nao_sim::model::{LegSide, RobotModel};
use nao_sim::world::standing;
use rapier3d::prelude::PhysicsWorld;

fn setup(params: DynamicParams) -> (RobotModel, PhysicsWorld, DynamicNao, Vec<f64>) {
    let model = RobotModel::nao_v33();
    let q = standing(&model);
    let mut world = room_world(&params, 1.0).unwrap();
    let mut nao = DynamicNao::insert(&mut world, &model, params, &q, &Isometry3::identity(), 3).unwrap();
    nao.set_targets(&q).unwrap();
    (model, world, nao, q)
}

fn run(nao: &mut DynamicNao, world: &mut PhysicsWorld, seconds: f64) {
    for _ in 0..(seconds / nao.params().cycle).round() as usize {
        nao.cycle(world).unwrap();
    }
}

fn tilt(nao: &DynamicNao) -> f64 {
    let s = nao.sensors();
    (s.roll.cos() * s.pitch.cos()).acos()
}

fn all_finite(nao: &DynamicNao, world: &PhysicsWorld) -> bool {
    let s = nao.sensors();
    let poses = nao.link_poses(world).unwrap();
    s.encoders.iter().all(|v| v.is_finite())
        && s.gyro.iter().chain(s.accel.iter()).all(|v| v.is_finite())
        && s.roll.is_finite()
        && s.pitch.is_finite()
        && s.fsr.iter().flatten().all(|v| v.is_finite())
        && poses
            .iter()
            .all(|p| p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|v| v.is_finite()))
}

/// Standing 60 s at the standing posture: after the first second (the robot settling onto its
/// soles) the torso drifts ≤ 1 mm, is still at the end, stays upright; the FSRs carry the
/// weight; the encoders read the physics angles within their noise; the accelerometer reads g.
#[test]
fn stands_still_for_a_minute() {
    let (_, mut world, mut nao, q) = setup(DynamicParams::default());
    run(&mut nao, &mut world, 1.0);
    let start = nao.torso_pose(&world).unwrap();
    let mut max_speed: f64 = 0.0;
    let mut max_spin: f64 = 0.0;
    let mut max_tilt: f64 = 0.0;
    for c in 0..5900 {
        nao.cycle(&mut world).unwrap();
        max_tilt = max_tilt.max(tilt(&nao));
        if c >= 5600 {
            let (v, w) = nao.torso_velocity(&world).unwrap();
            max_speed = max_speed.max(v.norm());
            max_spin = max_spin.max(w.norm());
        }
    }
    let end = nao.torso_pose(&world).unwrap();
    let drift = (end.translation.vector - start.translation.vector).norm();
    assert!(all_finite(&nao, &world));
    eprintln!(
        "standing 59 s: drift {:.3} mm, end speed {max_speed:.2e} m/s, spin {max_spin:.2e} rad/s, tilt {max_tilt:.4} rad",
        drift * 1e3
    );
    assert!(drift <= 1e-3, "torso drifted {:.3} mm in 59 s", drift * 1e3);
    assert!(max_speed < 1e-3 && max_spin < 1e-2, "jitter: {max_speed:.2e} m/s, {max_spin:.2e} rad/s");
    assert!(max_tilt < 0.05 && !nao.fallen(), "tilt {max_tilt}");
    // the feet carry the weight
    let (_, mass) = nao.center_of_mass(&world).unwrap();
    let weight = mass * nao.params().gravity;
    let s = nao.sensors();
    assert!((s.fsr_total() - weight).abs() < 0.02 * weight, "FSR {} N vs {weight} N", s.fsr_total());
    for side in 0..2 {
        assert!(
            (s.foot_total(side) - weight / 2.0).abs() < 0.05 * weight,
            "foot {side}: {}",
            s.foot_total(side)
        );
    }
    // encoders: the physics angle within 4σ of noise plus half a count
    let p = nao.params().clone();
    let angles = nao.joint_angles(&world).unwrap();
    for (k, (e, a)) in s.encoders.iter().zip(&angles).enumerate() {
        assert!((e - a).abs() <= 4.0 * p.encoder_noise + p.encoder_lsb / 2.0, "joint {k}: {e} vs {a}");
        assert!((e / p.encoder_lsb - (e / p.encoder_lsb).round()).abs() < 1e-6, "quantised");
    }
    // the motors hold the posture (gravity bends the joints by < 0.02 rad)
    let worst = angles.iter().zip(&q).map(|(a, t)| (a - t).abs()).fold(0.0, f64::max);
    assert!(worst < 0.02, "posture error {worst}");
    // the accelerometer reads +g up the torso, the gyro nothing
    assert!((s.accel - Vector3::new(0.0, 0.0, p.gravity)).norm() < 0.3, "accel {:?}", s.accel);
    assert!(s.gyro.norm() < 0.05, "gyro {:?}", s.gyro);
}

fn pushed(impulse: f64) -> (DynamicNao, PhysicsWorld, f64) {
    let (_, mut world, mut nao, _) = setup(DynamicParams::default());
    run(&mut nao, &mut world, 1.0);
    let z0 = nao.torso_pose(&world).unwrap().translation.z;
    let before = nao.torso_pose(&world).unwrap().rotation;
    nao.push(&mut world, Vector3::new(impulse, 0.0, 0.0)).unwrap();
    nao.cycle(&mut world).unwrap();
    // the gyrometer reads the torso's mean angular velocity over the cycle (the rotation since
    // the last reading over the cycle's time, torso frame), within its noise
    let after = nao.torso_pose(&world).unwrap().rotation;
    let truth = (before.inverse() * after).scaled_axis() / nao.params().cycle;
    let gyro = nao.sensors().gyro;
    assert!((gyro - truth).norm() < 5.0 * nao.params().gyro_noise, "gyro {gyro:?} vs {truth:?}");
    assert!(impulse == 0.0 || truth.y > 0.05, "a forward push pitches the torso: {truth:?}");
    run(&mut nao, &mut world, 3.0);
    (nao, world, z0)
}

/// A 0.5 N·s push at the torso leaves the robot standing.
#[test]
fn a_small_push_leaves_it_standing() {
    let (nao, world, z0) = pushed(0.5);
    let z = nao.torso_pose(&world).unwrap().translation.z;
    assert!(all_finite(&nao, &world));
    assert!(!nao.fallen() && tilt(&nao) < 0.05, "tilt {}", tilt(&nao));
    assert!((z - z0).abs() < 5e-3, "torso height {z} vs {z0}");
}

/// An 8 N·s push at the torso topples the robot: the torso ends low and the fall manager
/// reports it.
#[test]
fn a_hard_push_topples_it() {
    let (nao, world, z0) = pushed(8.0);
    let z = nao.torso_pose(&world).unwrap().translation.z;
    assert!(all_finite(&nao, &world));
    assert!(nao.fallen(), "fall not detected");
    assert!(z < 0.15 && z < z0 - 0.1, "torso at {z} m");
}

/// The time (s after the push) at which the fall manager and the truth (the torso's true
/// tilt beyond the same threshold) first call an 8 N·s forward push a fall, on a robot whose
/// inertial board is mounted pitched by `mount` rad.
fn fall_times(mount: f64) -> (Option<f64>, Option<f64>) {
    let (_, mut world, mut nao, _) = setup(DynamicParams::default());
    let torso_from_board = nalgebra::UnitQuaternion::from_euler_angles(0.0, mount, 0.0);
    nao.set_imu_errors(ImuErrors { torso_from_board, ..ImuErrors::EXACT });
    run(&mut nao, &mut world, 1.0);
    nao.push(&mut world, Vector3::new(8.0, 0.0, 0.0)).unwrap();
    let (mut detected, mut truth) = (None, None);
    let limit = nao.params().fall_tilt;
    for c in 1..=300 {
        nao.cycle(&mut world).unwrap();
        let t = c as f64 * nao.params().cycle;
        if detected.is_none() && nao.fallen() {
            detected = Some(t);
            // NAOqi's fall manager is active only with a foot on the ground (ALFsr); measured:
            // 0 N at 0.15 s (the exact board), the 8 N·s push throws the feet off the floor
            // first, so a gate on contact at the crossing would miss this fall (not modelled)
            eprintln!(
                "mount {mount:+.1}: detected at {t:.2} s, FSR total {:.1} N",
                nao.sensors().fsr_total()
            );
        }
        if truth.is_none() && nao.true_tilt() > limit {
            truth = Some(t);
        }
    }
    (detected, truth)
}

/// The fall manager reads the inertial board's torso angles, not the truth: a board mounted
/// 0.3 rad pitched forward calls the same fall earlier than the true tilt does, one mounted
/// backward later; an exact board within a few cycles of the truth (its fusion); and a board
/// mounted beyond the threshold calls a robot that stands upright fallen.
#[test]
fn the_fall_manager_reads_the_board() {
    let (exact, truth) = fall_times(0.0);
    let (forward, truth_f) = fall_times(0.3);
    let (backward, truth_b) = fall_times(-0.3);
    eprintln!("fall detected / true at: exact {exact:?} / {truth:?}, +0.3 {forward:?} / {truth_f:?}, −0.3 {backward:?} / {truth_b:?}");
    let (exact, truth) = (exact.expect("exact board"), truth.expect("truth"));
    // the physics is the same whatever the board's mounting
    assert_eq!(truth_f, Some(truth));
    assert_eq!(truth_b, Some(truth));
    assert!((exact - truth).abs() <= 0.03, "exact board at {exact} s vs the truth at {truth} s");
    let (forward, backward) = (forward.expect("forward board"), backward.expect("backward board"));
    assert!(forward < truth - 0.03, "a board pitched forward calls it at {forward} s (truth {truth} s)");
    assert!(backward > truth + 0.03, "a board pitched backward calls it at {backward} s (truth {truth} s)");
    // a board mounted beyond the threshold: the upright robot is "fallen" to its software
    let (_, mut world, mut nao, _) = setup(DynamicParams::default());
    let beyond = nao.params().fall_tilt + 0.05;
    let torso_from_board = nalgebra::UnitQuaternion::from_euler_angles(0.0, beyond, 0.0);
    nao.set_imu_errors(ImuErrors { torso_from_board, ..ImuErrors::EXACT });
    run(&mut nao, &mut world, 0.5);
    assert!(nao.fallen() && nao.true_tilt() < 0.05, "fallen {} true tilt {}", nao.fallen(), nao.true_tilt());
    assert!((nao.sensors().pitch - beyond).abs() < 0.05, "board pitch {}", nao.sensors().pitch);
}

/// The centre of pressure the FSRs give (room x, y), from both feet.
fn center_of_pressure(model: &RobotModel, nao: &DynamicNao, world: &PhysicsWorld) -> (f64, f64) {
    let poses = nao.link_poses(world).unwrap();
    let s = nao.sensors();
    let mut sum = Vector3::zeros();
    for (side, sole) in ["l_sole", "r_sole"].iter().enumerate() {
        let pose = poses[model.link(sole).unwrap()];
        for (f, p) in s.fsr[side].iter().zip(nao.bodies().fsr_positions()[side]) {
            sum += (pose * nalgebra::Point3::new(p.x, p.y, 0.0)).coords * *f;
        }
    }
    (sum.x / s.fsr_total(), sum.y / s.fsr_total())
}

/// Shifting the hips 3 cm to the left (both legs by the leg IK, soles flat) moves the weight
/// onto the left foot's FSRs; the sum stays the weight; the FSRs' centre of pressure is the
/// centre of mass's ground projection (static balance); the legs track the IK angles.
#[test]
fn weight_follows_the_centre_of_mass() {
    let (model, mut world, mut nao, q) = setup(DynamicParams::default());
    run(&mut nao, &mut world, 1.0);
    let s = nao.sensors().clone();
    let balance0 = s.foot_total(0) / s.fsr_total();
    let (com0, _) = nao.center_of_mass(&world).unwrap();
    let cop0 = center_of_pressure(&model, &nao, &world);
    let fk = model.forward(&q);
    let mut target = q.clone();
    for (side, ankle) in [(LegSide::Left, "l_ankle"), (LegSide::Right, "r_ankle")] {
        let chain = model.leg_joints(side).unwrap();
        let hip = model.joints()[chain[0]].origin.translation.vector;
        let ankle_from_hip = fk[model.link(ankle).unwrap()].translation.vector - hip;
        let (leg, _) = model.ik_leg(side, ankle_from_hip - Vector3::new(0.0, 0.03, 0.0), 0.0).unwrap();
        for (&j, v) in chain[1..].iter().zip(leg) {
            target[j] = v;
        }
    }
    nao.set_targets(&target).unwrap();
    run(&mut nao, &mut world, 2.0);
    let s = nao.sensors();
    let (com, mass) = nao.center_of_mass(&world).unwrap();
    let cop = center_of_pressure(&model, &nao, &world);
    let weight = mass * nao.params().gravity;
    assert!(all_finite(&nao, &world) && !nao.fallen());
    assert!((s.fsr_total() - weight).abs() < 0.03 * weight, "FSR {} N vs {weight} N", s.fsr_total());
    let balance = s.foot_total(0) / s.fsr_total();
    assert!((balance0 - 0.5).abs() < 0.05, "standing balance {balance0}");
    assert!(com.y > com0.y + 0.015, "CoM y {:.4} from {:.4}", com.y, com0.y);
    assert!(balance > 0.55, "left foot carries {:.0} % (CoM y {:.4} m)", balance * 100.0, com.y);
    for ((cx, cy), c) in [(cop0, com0), (cop, com)] {
        assert!(
            (cx - c.x).abs() < 0.01 && (cy - c.y).abs() < 0.01,
            "CoP ({cx:.4}, {cy:.4}) vs CoM ({:.4}, {:.4})",
            c.x,
            c.y
        );
    }
    let angles = nao.joint_angles(&world).unwrap();
    for side in [LegSide::Left, LegSide::Right] {
        for j in model.leg_joints(side).unwrap() {
            assert!((angles[j] - target[j]).abs() < 0.03, "joint {}: {} vs {}", j, angles[j], target[j]);
        }
    }
    eprintln!(
        "CoM y {:.4} -> {:.4} m, CoP y {:.4} -> {:.4} m, left share {:.3} -> {:.3}",
        com0.y, com.y, cop0.1, cop.1, balance0, balance
    );
}

/// Stiffness 0 makes the robot limp: it collapses (the motors' torque is the effort times the
/// stiffness); the setpoints are rate-limited to the joints' velocity limits.
#[test]
fn stiffness_and_rate_limits() {
    let (model, mut world, mut nao, q) = setup(DynamicParams::default());
    let head = model.joint("HeadYaw").unwrap();
    let mut t = q.clone();
    t[head] = 1.0;
    nao.set_targets(&t).unwrap();
    nao.cycle(&mut world).unwrap();
    let sp = nao.setpoints()[head];
    let max = model.joints()[head].velocity * nao.params().cycle;
    assert!((sp - max).abs() < 1e-9, "setpoint {sp} after one cycle, max {max}");
    // the mimic joint follows its master's target
    let l = model.joint("LHipYawPitch").unwrap();
    let r = model.joint("RHipYawPitch").unwrap();
    t[l] = -0.3;
    t[r] = 0.2; // ignored
    nao.set_targets(&t).unwrap();
    run(&mut nao, &mut world, 0.3);
    assert!((nao.setpoints()[r] - nao.setpoints()[l]).abs() < 1e-12);
    assert!(matches!(
        nao.set_stiffness(model.joint("LSole_joint").unwrap(), 0.5),
        Err(DynamicError::NoJoint(_))
    ));
    nao.set_all_stiffness(0.0).unwrap();
    run(&mut nao, &mut world, 2.0);
    assert!(nao.fallen() || nao.torso_pose(&world).unwrap().translation.z < 0.2, "a limp robot collapses");
}

/// One run for [`limits_near_only_change_nothing`]: the arms and the head swung into their
/// upper limits, then an 8 N·s push topples the robot; the link poses at the end and the
/// largest overshoot of a limit seen at a cycle's end (rad).
fn into_limits(prune: bool) -> (Vec<Isometry3<f64>>, f64) {
    let (model, mut world, mut nao, q) = setup(DynamicParams::default());
    nao.set_limit_pruning(prune);
    run(&mut nao, &mut world, 0.5);
    let mut t = q.clone();
    for (k, j) in model.joints().iter().enumerate() {
        if j.axis.is_some()
            && (j.name.contains("Shoulder") || j.name.contains("Elbow") || j.name == "HeadYaw")
        {
            t[k] = j.limits.1;
        }
    }
    nao.set_targets(&t).unwrap();
    let mut overshoot: f64 = f64::NEG_INFINITY;
    for c in 0..250 {
        if c == 50 {
            nao.push(&mut world, Vector3::new(8.0, 0.0, 0.0)).unwrap();
        }
        nao.cycle(&mut world).unwrap();
        let angles = nao.joint_angles(&world).unwrap();
        for (j, a) in model.joints().iter().zip(&angles) {
            if j.axis.is_some() {
                overshoot = overshoot.max(a - j.limits.1).max(j.limits.0 - a);
            }
        }
    }
    assert!(nao.fallen());
    (nao.link_poses(&world).unwrap(), overshoot)
}

/// Joint limits handed to rapier only near a limit (the default, `motors.rs`) give the same
/// physics, bit for bit, as every limit at every step — with joints driven into their limits
/// and a fall.
#[test]
fn limits_near_only_change_nothing() {
    let (near, overshoot) = into_limits(true);
    let (always, overshoot_always) = into_limits(false);
    eprintln!("largest overshoot of a limit: {overshoot:.4} rad");
    assert!(overshoot > -0.01, "no joint reached a limit: {overshoot}");
    assert_eq!(overshoot.to_bits(), overshoot_always.to_bits());
    for (k, (a, b)) in near.iter().zip(&always).enumerate() {
        assert_eq!(a, b, "link {k} differs");
    }
}

/// Parameters: serde defaults, range checks naming the field.
#[test]
fn parameters_are_checked() {
    let p: DynamicParams = serde_json::from_str("{}").unwrap();
    assert_eq!(p, DynamicParams::default());
    assert_eq!(p.substeps(), 5);
    let bad = DynamicParams { dt: 0.003, ..DynamicParams::default() };
    assert!(matches!(bad.validate(), Err(DynamicError::Param { field: "dt", .. })));
    let bad = DynamicParams { kp: f64::NAN, ..DynamicParams::default() };
    assert!(matches!(bad.validate(), Err(DynamicError::Param { field: "kp", .. })));
    assert!(serde_json::from_str::<DynamicParams>("{\"kq\": 1}").is_err());
}

/// The whole-body centre of mass in the torso frame at joint angles `q` (kinematics only).
fn model_com(model: &RobotModel, q: &[f64]) -> Vector3<f64> {
    let fk = model.forward(q);
    let (mut sum, mut mass) = (Vector3::zeros(), 0.0);
    for (l, link) in model.links().iter().enumerate() {
        sum += (fk[l] * link.link_from_inertial).translation.vector * link.mass;
        mass += link.mass;
    }
    sum / mass
}

/// Both legs by the flat-foot IK with the torso moved by `shift` and rolled by `roll` (rad,
/// about its x axis) over feet that stay flat on the floor (torso axes of the standing pose),
/// the right foot moved by `inward` (+y) and raised by `lift` m. The chain is roll–pitch–
/// pitch–pitch–roll with flat feet, so a torso roll is the ankle roll less `roll`.
fn legs(model: &RobotModel, q0: &[f64], shift: Vector3<f64>, roll: f64, inward: f64, lift: f64) -> Vec<f64> {
    try_legs(model, q0, shift, roll, inward, lift).unwrap()
}

/// [`legs`], or `None` when a leg cannot reach.
fn try_legs(
    model: &RobotModel,
    q0: &[f64],
    shift: Vector3<f64>,
    roll: f64,
    inward: f64,
    lift: f64,
) -> Option<Vec<f64>> {
    let fk = model.forward(q0);
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), roll);
    let mut q = q0.to_vec();
    for (side, ankle, offset) in [
        (LegSide::Left, "l_ankle", Vector3::zeros()),
        (LegSide::Right, "r_ankle", Vector3::new(0.0, inward, lift)),
    ] {
        let chain = model.leg_joints(side).unwrap();
        let hip = model.joints()[chain[0]].origin.translation.vector;
        let ankle_room = fk[model.link(ankle).unwrap()].translation.vector + offset;
        let ankle_from_hip = rot.inverse() * (ankle_room - shift) - hip;
        let (mut leg, _) = model.ik_leg(side, ankle_from_hip, 0.0).ok()?;
        leg[4] -= roll;
        for (&j, v) in chain[1..].iter().zip(leg) {
            q[j] = v;
        }
    }
    Some(q)
}

/// The torso shift that puts the centre of mass `over` (x, y from the left sole, room axes)
/// for a torso `roll` and the right foot moved by `inward` and `lift` (fixed-point iteration
/// on the kinematic CoM).
fn shift_for_com(
    model: &RobotModel,
    q0: &[f64],
    over: (f64, f64),
    roll: f64,
    inward: f64,
    lift: f64,
) -> Vector3<f64> {
    let sole = model.forward(q0)[model.link("l_sole").unwrap()].translation.vector;
    let rot = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), roll);
    let mut shift = Vector3::zeros();
    for _ in 0..50 {
        let q = legs(model, q0, shift, roll, inward, lift);
        let rel = rot * model_com(model, &q) + shift - sole;
        shift += Vector3::new(over.0 - rel.x, over.1 - rel.y, 0.0);
    }
    shift
}

/// Probe (a measured experiment, not a requirement; ignored, run with `--ignored`): single
/// support on the left foot. The torso is moved (and rolled by `PROBE_ROLL`) by the flat-foot
/// leg IK until the kinematic CoM is over the left sole at (0.01, `PROBE_Y` = −0.025) m (2 s,
/// double support); optionally the hips keep moving over the stance foot until the FSRs show
/// the swing foot carrying less than `PROBE_UNLOAD` of the weight, and the swing leg's
/// stiffness drops to `PROBE_RS`; then the right foot is moved inward by `PROBE_IN`, lifted
/// 2 cm (`PROBE_T` = 1 s) and held (3 s). `PROBE_TRACE` prints the phases.
///
/// It fails today, without falling. With the defaults the stance hip roll sags 0.07 rad (the
/// upper body's gravity load on it is 2.7 N·m upright, 3.05 N·m at the end, of 3.35 N·m; a
/// 3× effort changes nothing, so it is the motor's softness, not its limit), the stance foot
/// tips 0.12 rad onto its inner edge and the robot rolls 0.10–0.13 rad onto the lifted foot
/// (3–6 mm up, 10–15 % of the weight). Double support is the root: with the kinematic CoM over
/// the left sole the right foot still carries 39 % (19 N) — the more loaded leg sags more, so
/// the stiff position-controlled other leg presses on the floor — and 3 cm more hip shift by
/// FSR feedback (CoM 6 mm from the sole's centre line) still leaves 28 %. Tried without
/// success: kp 400 / 800 / 3000, 16 / 32 iterations, 2 / 4 PGS sweeps, a 4 s lift, the torso
/// rolled −0.1 / −0.15 rad with the swing foot 2 cm inward, swing-leg stiffness 0.3 / 0.15,
/// kd 0.1 / 0.02 (`PROBE_KD`: the hip-roll sag drops to 0.038 / 0.026 rad, the roll stays).
/// Single support needs force-aware balance (unload the swing foot by its FSRs, hold the CoM
/// over the stance foot by feedback), as RUST_NOTES predicted.
#[test]
#[ignore]
fn single_support_probe() {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let kp = env("PROBE_KP", 200.0);
    let oy = env("PROBE_Y", -0.025);
    let roll = env("PROBE_ROLL", 0.0);
    let inward = env("PROBE_IN", 0.0);
    let iterations = env("PROBE_IT", 8.0) as usize;
    let pgs_iterations = env("PROBE_PGS", 1.0) as usize;
    let (model, mut world, mut nao, q0) = setup(DynamicParams {
        kp,
        kd: env("PROBE_KD", 0.1),
        iterations,
        pgs_iterations,
        ..DynamicParams::default()
    });
    run(&mut nao, &mut world, 1.0);
    let over = (0.01, oy);
    let shift = shift_for_com(&model, &q0, over, roll, 0.0, 0.0);
    let q_shift = legs(&model, &q0, shift, roll, 0.0, 0.0);
    let shift_lift = shift_for_com(&model, &q0, over, roll, inward, 0.02);
    let q_lift = legs(&model, &q0, shift_lift, roll, inward, 0.02);
    let ramp = |nao: &mut DynamicNao, world: &mut PhysicsWorld, from: &[f64], to: &[f64], secs: f64| {
        let n = (secs / nao.params().cycle) as usize;
        for c in 1..=n {
            let s = c as f64 / n as f64;
            let s = 0.5 - 0.5 * (std::f64::consts::PI * s).cos();
            let q: Vec<f64> = from.iter().zip(to).map(|(a, b)| a + (b - a) * s).collect();
            nao.set_targets(&q).unwrap();
            nao.cycle(world).unwrap();
            if std::env::var("PROBE_TRACE").is_ok() && c % 25 == 0 {
                let s = nao.sensors();
                eprintln!(
                    "  ramp {:.2}: roll {:+.4} left share {:.3} right foot {:.2} N",
                    c as f64 / n as f64,
                    s.roll,
                    s.foot_total(0) / s.fsr_total().max(1e-9),
                    s.foot_total(1)
                );
            }
        }
    };
    {
        // the static gravity torque about the left hip roll axis in single support (torso upright)
        let fk = model.forward(&q_lift);
        let hr = model.joint("LHipRoll").unwrap();
        let child = model.joints()[hr].child;
        let (p, axis) = (fk[child].translation.vector, fk[child].rotation * Vector3::x());
        // links below the hip roll: the descendants of its child
        let mut below = vec![false; model.links().len()];
        below[child] = true;
        for _ in 0..10 {
            for j in model.joints() {
                if below[j.parent] {
                    below[j.child] = true;
                }
            }
        }
        let mut torque = 0.0;
        for (l, link) in model.links().iter().enumerate() {
            if !below[l] {
                let r = (fk[l] * link.link_from_inertial).translation.vector - p;
                torque += r.cross(&Vector3::new(0.0, 0.0, -9.81 * link.mass)).dot(&axis);
            }
        }
        eprintln!("static LHipRoll gravity torque in single support: {torque:.3} N·m");
    }
    ramp(&mut nao, &mut world, &q0, &q_shift, 2.0);
    run(&mut nao, &mut world, 1.0);
    let double = nao.sensors().clone();
    let hip_roll_load = |nao: &DynamicNao, world: &PhysicsWorld| {
        // gravity torque about the left hip roll axis of everything above it, at the true poses
        let poses = nao.link_poses(world).unwrap();
        let hr = model.joint("LHipRoll").unwrap();
        let child = model.joints()[hr].child;
        let (p, axis) = (poses[child].translation.vector, poses[child].rotation * Vector3::x());
        let mut below = vec![false; model.links().len()];
        below[child] = true;
        for _ in 0..10 {
            for j in model.joints() {
                if below[j.parent] {
                    below[j.child] = true;
                }
            }
        }
        let mut torque = 0.0;
        for (l, link) in model.links().iter().enumerate() {
            if !below[l] {
                let r = (poses[l] * link.link_from_inertial).translation.vector - p;
                torque += r.cross(&Vector3::new(0.0, 0.0, -9.81 * link.mass)).dot(&axis);
            }
        }
        torque
    };
    if std::env::var("PROBE_TRACE").is_ok() {
        eprintln!(
            "  LHipRoll gravity load of the upper body after the shift: {:.3} N·m",
            hip_roll_load(&nao, &world)
        );
        let poses = nao.link_poses(&world).unwrap();
        let sole = poses[model.link("l_sole").unwrap()].translation.vector;
        let torso = nao.torso_pose(&world).unwrap();
        let (com, _) = nao.center_of_mass(&world).unwrap();
        let kin = torso * nalgebra::Point3::from(model_com(&model, &nao.joint_angles(&world).unwrap()));
        let cop = center_of_pressure(&model, &nao, &world);
        eprintln!(
            "  after the shift: CoM - left sole ({:+.4}, {:+.4}); kinematic CoM at the sensed angles \
             ({:+.4}, {:+.4}); CoP ({:+.4}, {:+.4}); torso roll {:+.4}",
            com.x - sole.x,
            com.y - sole.y,
            kin.x - sole.x,
            kin.y - sole.y,
            cop.0 - sole.x,
            cop.1 - sole.y,
            nao.sensors().roll
        );
    }
    // feedback from the FSRs: move the hips further over the stance foot until the swing foot
    // carries less than `PROBE_UNLOAD` of the weight (at most 3 cm more, 2 cm/s)
    let unload = env("PROBE_UNLOAD", 1.0);
    let mut extra = 0.0;
    let mut q_shift = q_shift;
    while extra < 0.03 {
        let s = nao.sensors();
        if s.foot_total(1) < unload * s.fsr_total() {
            break;
        }
        extra += 0.0002;
        match try_legs(&model, &q0, shift + Vector3::new(0.0, extra, 0.0), roll, 0.0, 0.0) {
            Some(q) => q_shift = q,
            None => break,
        }
        nao.set_targets(&q_shift).unwrap();
        nao.cycle(&mut world).unwrap();
    }
    let q_lift = try_legs(&model, &q0, shift_lift + Vector3::new(0.0, extra, 0.0), roll, inward, 0.02)
        .unwrap_or(q_lift);
    if std::env::var("PROBE_TRACE").is_ok() {
        let s = nao.sensors();
        eprintln!("  unloading: extra hip shift {extra:.4} m, right foot {:.2} N", s.foot_total(1));
    }
    // the swing leg's stiffness (NAOqi stiffness: its torque limit), lowered before the lift so
    // that it stops pressing on the floor
    let swing_stiffness = env("PROBE_RS", 1.0);
    for j in model.leg_joints(LegSide::Right).unwrap() {
        if model.joints()[j].mimic.is_none() {
            nao.set_stiffness(j, swing_stiffness).unwrap();
        }
    }
    run(&mut nao, &mut world, 0.5);
    if std::env::var("PROBE_TRACE").is_ok() {
        let s = nao.sensors();
        eprintln!(
            "  swing stiffness {swing_stiffness}: left share {:.3} roll {:+.4}",
            s.foot_total(0) / s.fsr_total(),
            s.roll
        );
    }
    ramp(&mut nao, &mut world, &q_shift, &q_lift, env("PROBE_T", 1.0));
    let mut min_left_share: f64 = 1.0;
    let mut max_tilt: f64 = 0.0;
    for _ in 0..300 {
        nao.cycle(&mut world).unwrap();
        let s = nao.sensors();
        min_left_share = min_left_share.min(s.foot_total(0) / s.fsr_total().max(1e-9));
        max_tilt = max_tilt.max(tilt(&nao));
    }
    eprintln!("  LHipRoll gravity load of the upper body at the end: {:.3} N·m", hip_roll_load(&nao, &world));
    let angles = nao.joint_angles(&world).unwrap();
    for side in [LegSide::Left, LegSide::Right] {
        for j in model.leg_joints(side).unwrap() {
            eprintln!(
                "  {:>14}: target {:+.4} angle {:+.4} error {:+.4}",
                model.joints()[j].name,
                q_lift[j],
                angles[j],
                angles[j] - q_lift[j]
            );
        }
    }
    eprintln!("  torso roll {:+.4} pitch {:+.4}", nao.sensors().roll, nao.sensors().pitch);
    if std::env::var("PROBE_TRACE").is_ok() {
        // where the roll comes from: each left-leg body's orientation in the room
        let poses = nao.link_poses(&world).unwrap();
        for name in ["l_sole", "l_ankle", "LAnklePitch_link", "LTibia", "LThigh", "LHip", "LPelvis", "torso"]
        {
            let r = poses[model.link(name).unwrap()].rotation;
            let (roll, pitch, yaw) = r.euler_angles();
            eprintln!("  {name:>16}: roll {roll:+.4} pitch {pitch:+.4} yaw {yaw:+.4}");
        }
    }
    let poses = nao.link_poses(&world).unwrap();
    let right_sole_z = poses[model.link("r_sole").unwrap()].translation.z;
    let (com, _) = nao.center_of_mass(&world).unwrap();
    let left = poses[model.link("l_sole").unwrap()].translation.vector;
    eprintln!(
        "single support: shift {:.4?} m; double support left share {:.2}; over 3 s on one foot: \
         fallen {}, min left share {:.3}, max tilt {:.3} rad, right sole at z {:.4} m, CoM over the \
         left sole at ({:.4}, {:.4}) m",
        shift_lift.as_slice(),
        double.foot_total(0) / double.fsr_total(),
        nao.fallen(),
        min_left_share,
        max_tilt,
        right_sole_z,
        com.x - left.x,
        com.y - left.y
    );
    assert!(all_finite(&nao, &world));
    assert!(!nao.fallen() && min_left_share > 0.99 && right_sole_z > 0.01, "single support failed");
}

/// The robot and a cube share the world: pushed hard forwards, the robot falls onto a foam
/// cube on the floor in front of it and shoves it.
#[test]
fn the_robot_and_a_cube_collide() {
    use rapier3d::prelude::{ColliderBuilder, RigidBodyBuilder, Vector};
    let (_, mut world, mut nao, _) = setup(DynamicParams::default());
    let (cube, cube_collider) = world.insert(
        RigidBodyBuilder::dynamic().translation(Vector::new(0.22, 0.0, 0.025)),
        ColliderBuilder::cuboid(0.025, 0.025, 0.025).density(100.0).friction(0.7),
    );
    run(&mut nao, &mut world, 1.0);
    let start = world.bodies[cube].translation();
    nao.push(&mut world, Vector3::new(8.0, 0.0, 0.0)).unwrap();
    let mut touched = false;
    for _ in 0..200 {
        nao.cycle(&mut world).unwrap();
        touched |= world.contact_pairs_with(cube_collider).any(|p| {
            p.has_any_active_contact()
                && nao.bodies().colliders().iter().any(|c| *c == p.collider1 || *c == p.collider2)
        });
    }
    let moved = (world.bodies[cube].translation() - start).length();
    assert!(nao.fallen() && touched, "fallen {} touched {touched}", nao.fallen());
    assert!(moved > 0.01, "the cube moved {moved} m");
}

/// The bodies carry the URDF's masses: 27 bodies (the thumbs and the frames merged into their
/// parents), 26 motorised joints, the total mass and the whole-body CoM of the kinematic model.
#[test]
fn bodies_carry_the_urdf_masses() {
    let (model, world, nao, q) = setup(DynamicParams::default());
    assert_eq!(nao.bodies().handles().len(), 27);
    let joints = (0..model.joints().len()).filter(|&j| nao.bodies().joint_handle(j).is_some()).count();
    assert_eq!(joints, 26);
    let total: f64 = model.links().iter().map(|l| l.mass).sum();
    let (com, mass) = nao.center_of_mass(&world).unwrap();
    assert!((mass - total).abs() < 1e-9, "{mass} vs {total}");
    let kinematic = nao.torso_pose(&world).unwrap() * nalgebra::Point3::from(model_com(&model, &q));
    assert!((com - kinematic).norm() < 1e-4, "CoM {com:?} vs {kinematic:?}");
    // rapier's own mass properties, after a step: the same mass and centre of mass
    let mut world = world;
    let mut nao = nao;
    nao.cycle(&mut world).unwrap();
    let handles = nao.bodies().handles();
    let rapier_mass: f64 = handles.iter().map(|h| world.bodies[*h].mass() as f64).sum();
    assert!((rapier_mass - total).abs() < 1e-4, "rapier's masses sum to {rapier_mass}");
    let rapier_com = handles.iter().fold(Vector3::zeros(), |s, h| {
        let b = &world.bodies[*h];
        let c = b.center_of_mass();
        s + Vector3::new(c.x as f64, c.y as f64, c.z as f64) * b.mass() as f64
    }) / rapier_mass;
    let (com, _) = nao.center_of_mass(&world).unwrap();
    assert!((com.coords - rapier_com).norm() < 1e-4, "rapier's CoM {rapier_com:?} vs {com:?}");
}

/// In the world the two falls are apart: a robot whose inertial board is drawn mounted far
/// beyond the fall threshold (σ 2 rad per axis, seed 5) is "fallen" to its own software (the
/// controller is told so, `SensedState::fallen`) while it stands upright, and the truth
/// (`World::fallen`, what the experiment counts; no `Fell` event) says it stands.
#[test]
fn the_world_keeps_the_truths_fall_apart_from_the_robots() {
    use nao_control::robot::Robot;
    use nao_sim::world::{PhysicsMode, SimEvent, SimParams, World};
    let mut p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    p.variation.imu_mount_sigma = 2.0;
    let mut w = World::new(5, [0.0, 0.0, 0.0], vec![], p, false).unwrap();
    w.step(1.0);
    let upright = w.torso_in_room().rotation * Vector3::z();
    eprintln!("board-fallen {}, truly fallen {}, torso z axis {upright:.3?}", w.fall_detected(), w.fallen());
    assert!(w.fall_detected() && w.sensed().fallen, "the board's angles call it fallen");
    assert!(!w.fallen() && upright.z > 0.99, "it stands: {upright:?}");
    assert!(!w.events().iter().any(|e| matches!(e, SimEvent::Fell { .. })));
}
