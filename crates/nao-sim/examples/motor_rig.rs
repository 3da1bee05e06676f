//! The static stiffness a rapier `ForceBased` position motor gives: a hinge holding a point
//! mass against gravity (a known torque), kp 200, kd 0.5, 2 ms steps, for several solver
//! iteration counts, joint warm-starting and internal PGS sweeps.
//! `cargo run --release -p nao-sim --example motor_rig`.
//! Measured: the effective stiffness is below kp and depends on the iterations: about 125
//! N·m/rad at 8 iterations (warm-starting joints changes nothing), 233 with 4 PGS sweeps per
//! iteration, 17 at 1 iteration, 68 at 1 iteration with 8 sweeps.

use rapier3d::prelude::*;

fn main() {
    for (load, max_torque, iterations, ws, pgs) in [
        (2.7f32, 3.348f32, 8usize, false, 1usize),
        (2.7, 3.348, 8, true, 1),
        (2.7, 3.348, 8, false, 4),
        (2.7, 3.348, 1, true, 1),
        (2.7, 3.348, 1, false, 8),
    ] {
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
        // 1 kg at x = load / g on a hinge about y: a gravity torque of `load` N·m
        let arm = w.insert_body(RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
            Vector::new(load / 9.81, 0.0, 0.0),
            1.0,
            Vector::splat(1e-4),
        )));
        let x_to_y = Rotation::from_rotation_arc(Vector::X, Vector::Y);
        let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(Pose::from_parts(Vector::ZERO, x_to_y))
            .local_frame2(Pose::from_parts(Vector::ZERO, x_to_y))
            .motor_model(JointAxis::AngX, MotorModel::ForceBased)
            .motor_position(JointAxis::AngX, 0.0, 200.0, 0.5)
            .motor_max_force(JointAxis::AngX, max_torque)
            .build();
        w.insert_impulse_joint(base, arm, joint);
        for _ in 0..2000 {
            w.step();
        }
        let (_, angle) = w.bodies[arm].position().rotation.to_axis_angle();
        println!(
            "load {load} N·m, torque limit {max_torque} N·m, {iterations} iterations, warmstart {ws}, pgs {pgs}: sags {angle:.4} rad, \
             effective stiffness {:.0} N·m/rad",
            load / angle
        );
    }
}
