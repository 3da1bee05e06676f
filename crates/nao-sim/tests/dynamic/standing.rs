//! Standing still: drift, the FSRs, the encoders, the IMU; the weight following the CoM.

use crate::common::dynamic::{all_finite, center_of_pressure, run, setup, tilt};
use nalgebra::Vector3;
use nao_sim::dynamic::{DynamicParams, HeatTorque, ThermalParams};
use nao_sim::model::LegSide;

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

/// The joints on rapier's SIMD path (`DynamicParams::simd_joints`, `vendor/rapier3d`'s patch):
/// the same robot stands 10 s as still as on the scalar path (after the first second the torso
/// drifts ≤ 1 mm, the motors hold the posture within 0.02 rad), and the physics is not the
/// scalar path's (another Gauss–Seidel order: the end poses differ), so the switch takes effect.
#[test]
fn stands_still_on_the_simd_joint_path() {
    let mut ends = Vec::new();
    for simd_joints in [false, true] {
        let (_, mut world, mut nao, q) = setup(DynamicParams { simd_joints, ..DynamicParams::default() });
        run(&mut nao, &mut world, 1.0);
        let start = nao.torso_pose(&world).unwrap();
        run(&mut nao, &mut world, 9.0);
        let end = nao.torso_pose(&world).unwrap();
        let drift = (end.translation.vector - start.translation.vector).norm();
        let angles = nao.joint_angles(&world).unwrap();
        let worst = angles.iter().zip(&q).map(|(a, t)| (a - t).abs()).fold(0.0, f64::max);
        eprintln!("SIMD joints {simd_joints}: drift {:.3} mm, posture error {worst:.4} rad", drift * 1e3);
        assert!(all_finite(&nao, &world));
        assert!(drift <= 1e-3, "SIMD joints {simd_joints}: torso drifted {:.3} mm in 9 s", drift * 1e3);
        assert!(worst < 0.02 && !nao.fallen(), "SIMD joints {simd_joints}: posture error {worst}");
        ends.push(end.translation.vector);
    }
    assert_ne!(ends[0], ends[1], "the SIMD path gave the scalar path's physics bit for bit");
}

/// The torque the motors' rows apply ([`DynamicNao::applied_motor_torques`]) is the physics':
/// standing, the knees hold the body's weight with the same torque at the accurate setting and
/// at a cheaper one (gravity does not depend on the solver), ~0.67 N·m each, while the
/// controller's commanded torque (kp times the position error the solver leaves) differs
/// between them at the arms and ankles, so heating with the commanded torque would depend on
/// the solver setting (measured: `examples/motor_torque.rs`).
#[test]
fn the_motors_applied_torque_does_not_depend_on_the_solver() {
    let measure = |dt: f64, iterations: usize| {
        let (model, mut world, mut nao, _) =
            setup(DynamicParams { dt, iterations, ..DynamicParams::default() });
        run(&mut nao, &mut world, 2.0);
        let applied = nao.applied_motor_torques(&world);
        let commanded = nao.motor_torques();
        let k = ["LKneePitch", "RKneePitch", "LShoulderRoll", "RAnklePitch"].map(|n| model.joint(n).unwrap());
        (k.map(|j| applied[j]), k.map(|j| commanded[j]))
    };
    let (a, c) = measure(0.002, 8);
    let (a2, c2) = measure(0.0025, 6);
    eprintln!("applied {a:?} / {a2:?}, commanded {c:?} / {c2:?}");
    for knee in 0..2 {
        assert!((0.6..0.75).contains(&a[knee].abs()), "knee holds the weight: {}", a[knee]);
        assert!((a[knee] - a2[knee]).abs() < 0.02 * a[knee].abs(), "knee {} vs {}", a[knee], a2[knee]);
    }
    // the commanded torque is not the applied one and changes with the setting
    assert!(
        (c[2] - c2[2]).abs() > 0.1 && (a[2] - a2[2]).abs() < 0.01,
        "shoulder roll {c:?} {c2:?} {a:?} {a2:?}"
    );
}

/// Heating with the applied torque ([`HeatTorque::Applied`]) makes the motors' temperatures a
/// property of the physics, not of the solver setting: standing 30 s, every motor's
/// temperature at 2 ms / 8 iterations and at 2.5 ms / 6 agree within 0.05 K, while the
/// estimated torque ([`HeatTorque::Estimated`], the default) heats the arms' rolls more at the
/// cheaper setting.
#[test]
fn heating_with_the_applied_torque_does_not_depend_on_the_solver() {
    let temperatures = |dt: f64, iterations: usize, heat_torque: HeatTorque| {
        let thermal = ThermalParams { heat_torque, ..ThermalParams::default() };
        let (_, mut world, mut nao, _) =
            setup(DynamicParams { dt, iterations, thermal, ..DynamicParams::default() });
        run(&mut nao, &mut world, 30.0);
        nao.temperatures()
    };
    let worst = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let applied =
        worst(&temperatures(0.002, 8, HeatTorque::Applied), &temperatures(0.0025, 6, HeatTorque::Applied));
    let estimated = worst(
        &temperatures(0.002, 8, HeatTorque::Estimated),
        &temperatures(0.0025, 6, HeatTorque::Estimated),
    );
    eprintln!("largest difference between the settings: applied {applied:.3} K, estimated {estimated:.3} K");
    assert!(applied < 0.05, "applied: {applied} K");
    assert!(estimated > 0.2, "estimated: {estimated} K");
}
