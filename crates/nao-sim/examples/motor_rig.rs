//! The static stiffness a rapier `ForceBased` position motor gives: a hinge holding a point
//! mass against gravity (a known torque) at 2 ms steps, for several solver settings
//! (iterations × PGS sweeps, joint warm-starting). Two rigs: the arm's motor (kp 200, kd 0.5,
//! 1 kg loaded with 2.7 N·m) and the hand's finger spring (the `RHand` motor's kp 0.3,
//! kd 0.003 on the 10 g finger body, about 6·10⁻⁶ kg·m² about its hinge, loaded with
//! 0.05 N·m, its torque limit the URDF's 0.292 N·m).
//! `cargo run --release -p nao-sim --example motor_rig [hand_kp]`.
//! Measured (session 10, the same as session 8 where both measured): the arm's effective
//! stiffness is below kp and depends on the solver: 125.6 N·m/rad at 8 iterations × 1 PGS
//! sweep (warm-starting joints changes nothing), 232.9 at 8 × 4, 17.4 at 1 × 1, 68.0 at 1 × 8,
//! 155.6 at 4 × 3, 134.3 at 5 × 2; the hand's spring is 0.300 N·m/rad, exactly kp, at every
//! setting (its soft row is solved by one sweep).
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
    for _ in 0..2000 {
        w.step();
    }
    let (_, angle) = w.bodies[arm].position().rotation.to_axis_angle();
    angle
}

fn main() {
    let hand_kp: f32 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(0.3);
    let arm = Rig { name: "arm", load: 2.7, max_torque: 3.348, kp: 200.0, kd: 0.5, mass: 1.0, body: None };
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
