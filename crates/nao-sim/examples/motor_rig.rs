//! The static stiffness a rapier `ForceBased` position motor gives: a hinge holding a point
//! mass against gravity (a known torque) at 2 ms steps, for several solver settings
//! (iterations × PGS sweeps, joint warm-starting). Two rigs: the arm's motor (kp 200, kd 0.5,
//! 1 kg loaded with 2.7 N·m) and the hand's finger spring (the `RHand` motor's kp 0.3,
//! kd 0.003 on the 10 g finger body, about 6·10⁻⁶ kg·m² about its hinge, loaded with
//! 0.05 N·m, its torque limit the URDF's 0.292 N·m).
//! `cargo run --release -p nao-sim --example motor_rig [hand_kp]`; with `MATCH=1` in the
//! environment, instead the arm motor's kp that gives, with the robot's kd 0.1, the
//! stiffness kp 200 gives at 8 iterations × 1 sweep, at 4–8 iterations × 1 sweep; with
//! `SCAN=1`, the arm's stiffness for kp 100–900 at kd 0.1 and 0.5, 4–8 iterations × 1 sweep.
//! Measured (session 10, the same as session 8 where both measured): the arm's effective
//! stiffness is below kp and depends on the solver: 125.6 N·m/rad at 8 iterations × 1 PGS
//! sweep (warm-starting joints changes nothing), 232.9 at 8 × 4, 17.4 at 1 × 1, 68.0 at 1 × 8,
//! 155.6 at 4 × 3, 134.3 at 5 × 2; the hand's spring is 0.300 N·m/rad, exactly kp, at every
//! setting (its soft row is solved by one sweep).
//! Session 15 (the sag averaged over the 4th second, which gives the same as the last step's):
//! at 1 sweep the arm gives 85 / 83 / 145 / 101 / 126 N·m/rad at 4 / 5 / 6 / 7 / 8
//! iterations (kd 0.5), not monotone in the iterations; and with the robot's kd 0.1
//! (`[dynamic]` kd) kp 200 gives 99 / 295 / 353 / 389 / 409 N·m/rad, more than kp. `SCAN`:
//! the stiffness is not monotone in kp either (kd 0.1, 8 × 1: kp 100 → 97, 200 → 409,
//! 400 → 178, 600 → 471 N·m/rad; 4 × 1: 106 / 99 / 496 / 349). So choosing kp per solver
//! setting to keep this rig's stiffness (`MATCH`: 4 × 1 would need kp 1218) is no principled
//! re-tune, and the heat model's `solver_stiffness_share` 0.63 (measured here with kd 0.5)
//! is not the robot's kd 0.1 share (2.05 in this rig).
use rapier3d::prelude::*;

/// A hinge about y holding a load with a position motor.
#[derive(Clone, Copy)]
struct Rig {
    name: &'static str,
    /// The load, N·m.
    load: f32,
    /// The motor's torque limit, N·m.
    max_torque: f32,
    kp: f32,
    kd: f32,
    /// The body's mass, kg.
    mass: f32,
    /// `None`: a point mass loaded by gravity at x = load / (mass g); `Some`: its centre of
    /// mass at x = this, m, its principal inertia the second field, loaded by a torque.
    body: Option<(f32, [f32; 3])>,
}

/// The sag (rad) of `rig`'s hinge after 4 s at 2 ms steps.
fn sag(rig: Rig, iterations: usize, ws: bool, pgs: usize) -> f32 {
    sag_trace(rig, iterations, ws, pgs).last().copied().unwrap_or(0.0)
}

/// The sag (rad) of `rig`'s hinge averaged over its 4th second (a lightly damped rig still
/// rings at 4 s).
fn mean_sag(rig: Rig, iterations: usize) -> f32 {
    let trace = sag_trace(rig, iterations, false, 1);
    trace[1500..].iter().sum::<f32>() / (trace.len() - 1500) as f32
}

/// The hinge's angle (rad) after each of 2000 steps of 2 ms.
fn sag_trace(rig: Rig, iterations: usize, ws: bool, pgs: usize) -> Vec<f32> {
    let mut w = PhysicsWorld {
        gravity: Vector::new(0.0, 0.0, -9.81),
        integration_parameters: IntegrationParameters {
            dt: 0.002,
            num_solver_iterations: iterations,
            warmstart_joints: ws,
            num_internal_pgs_iterations: pgs,
            ..IntegrationParameters::default()
        },
        ..PhysicsWorld::default()
    };
    let base = w.insert_body(RigidBodyBuilder::fixed());
    let arm = match rig.body {
        Some((com_x, inertia)) => {
            w.gravity = Vector::ZERO;
            let props = MassProperties::new(Vector::new(com_x, 0.0, 0.0), rig.mass, Vector::from(inertia));
            let h = w.insert_body(RigidBodyBuilder::dynamic().additional_mass_properties(props));
            w.bodies[h].add_torque(Vector::new(0.0, rig.load, 0.0), true);
            h
        }
        None => w.insert_body(RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
            Vector::new(rig.load / (rig.mass * 9.81), 0.0, 0.0),
            rig.mass,
            Vector::splat(1e-4),
        ))),
    };
    let x_to_y = Rotation::from_rotation_arc(Vector::X, Vector::Y);
    let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
        .local_frame1(Pose::from_parts(Vector::ZERO, x_to_y))
        .local_frame2(Pose::from_parts(Vector::ZERO, x_to_y))
        .motor_model(JointAxis::AngX, MotorModel::ForceBased)
        .motor_position(JointAxis::AngX, 0.0, rig.kp, rig.kd)
        .motor_max_force(JointAxis::AngX, rig.max_torque)
        .build();
    w.insert_impulse_joint(base, arm, joint);
    (0..2000)
        .map(|_| {
            w.step();
            let (axis, angle) = w.bodies[arm].position().rotation.to_axis_angle();
            angle * axis.y.signum()
        })
        .collect()
}

fn main() {
    let hand_kp: f32 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(0.3);
    let arm = Rig { name: "arm", load: 2.7, max_torque: 3.348, kp: 200.0, kd: 0.5, mass: 1.0, body: None };
    if std::env::var("SCAN").is_ok() {
        for kd in [0.1f32, 0.5] {
            for iterations in [4usize, 5, 6, 7, 8] {
                let row: Vec<String> = [100.0f32, 150.0, 200.0, 300.0, 400.0, 600.0, 900.0]
                    .iter()
                    .map(|&kp| format!("{kp}: {:.0}", arm.load / mean_sag(Rig { kp, kd, ..arm }, iterations)))
                    .collect();
                println!("kd {kd}, {iterations} × 1, kp: N·m/rad: {}", row.join(", "));
            }
        }
        return;
    }
    if std::env::var("MATCH").is_ok() {
        // the robot's gains (`[dynamic]` kp 200, kd 0.1) and its stiffness at 8 × 1
        let robot_arm = Rig { kd: 0.1, ..arm };
        let target = robot_arm.load / mean_sag(robot_arm, 8);
        match_kp(robot_arm, target);
        return;
    }
    // the URDF's r_fingers: 10 g, centre of mass 20 mm out along the fingers
    let fingers = Some((0.02, [1.141e-6, 1.661e-6, 2.562e-6]));
    let hand = Rig {
        name: "hand",
        load: 0.05,
        max_torque: 0.292,
        kp: hand_kp,
        kd: 0.003,
        mass: 0.01,
        body: fingers,
    };
    for rig in [arm, hand] {
        for (iterations, ws, pgs) in [
            (8usize, false, 1usize),
            (8, true, 1),
            (8, false, 4),
            (1, true, 1),
            (1, false, 8),
            (4, false, 3),
            (5, false, 2),
            (7, false, 1),
            (6, false, 1),
            (5, false, 1),
            (4, false, 1),
        ] {
            let angle = sag(rig, iterations, ws, pgs);
            println!(
                "{}: kp {} N·m/rad, load {} N·m, {iterations} iterations, warmstart {ws}, pgs {pgs}: sags {angle:.4} \
                 rad, effective stiffness {:.3} N·m/rad (share of kp {:.3})",
                rig.name,
                rig.kp,
                rig.load,
                rig.load / angle,
                rig.load / angle / rig.kp
            );
        }
    }
}

/// For each of 4, 5, 6 and 7 iterations × 1 PGS sweep, the arm motor's kp whose effective
/// stiffness is `target` N·m/rad (bisection on kp; the sag is monotone in kp).
fn match_kp(arm: Rig, target: f32) {
    for iterations in [4usize, 5, 6, 7, 8] {
        let (mut lo, mut hi) = (50.0f32, 2000.0f32);
        for _ in 0..30 {
            let kp = 0.5 * (lo + hi);
            let k = arm.load / mean_sag(Rig { kp, ..arm }, iterations);
            if k < target {
                lo = kp;
            } else {
                hi = kp;
            }
        }
        let kp = 0.5 * (lo + hi);
        println!("{iterations} × 1: kp {kp:.2} gives {target} N·m/rad (share of that kp {:.4})", target / kp);
    }
}
