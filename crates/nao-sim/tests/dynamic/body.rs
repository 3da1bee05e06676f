//! The body and its motors: the URDF's masses, stiffness and rate limits, joint limits handed
//! to rapier only near them, the parameters' checks.

use crate::common::dynamic::{model_com, run, setup};
use nalgebra::{Isometry3, Vector3};
use nao_sim::dynamic::{DynamicError, DynamicParams};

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
