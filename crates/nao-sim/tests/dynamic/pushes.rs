//! Pushes and falls: a small push, a hard one, the fall manager reading the inertial board,
//! a fall onto a cube, and the world keeping the truth's fall apart from the robot's.

use crate::common::dynamic::{all_finite, run, setup, tilt};
use nalgebra::Vector3;
use nao_sim::dynamic::sensors::ImuErrors;
use nao_sim::dynamic::{DynamicNao, DynamicParams};
use rapier3d::prelude::PhysicsWorld;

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
