//! The single-support probe (ignored: a measured experiment) and its flat-foot leg IK.

use crate::common::dynamic::{all_finite, center_of_pressure, model_com, run, setup, tilt};
use nalgebra::Vector3;
use nao_sim::dynamic::{DynamicNao, DynamicParams};
use nao_sim::model::{LegSide, RobotModel};
use rapier3d::prelude::PhysicsWorld;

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
