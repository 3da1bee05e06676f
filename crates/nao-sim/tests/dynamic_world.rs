//! The world with the rigid-body robot behind its Body seam: it stands, renders, senses and
//! falls by physics; pushes need the dynamic robot.

use nalgebra::Vector3;
use nao_control::robot::{CameraId, Robot};
use nao_sim::world::{colour_rgb, Cube, PhysicsMode, SimParams, World};

fn dynamic_world(seed: u64) -> World {
    let p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    let cube =
        Cube { position: Vector3::new(0.5, 0.0, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    World::new(seed, [0.0, 0.0, 0.0], vec![cube], p, false).unwrap()
}

#[test]
fn the_dynamic_robot_stands_in_the_world_and_its_camera_streams() {
    let mut w = dynamic_world(1);
    w.step(1.5); // the walking engine takes the legs to its stance in its first second
    let start = w.torso_in_room().translation.vector;
    let seq = w.camera_frame(CameraId::Bottom).unwrap().sequence;
    w.step(4.5);
    let end = w.torso_in_room().translation.vector;
    eprintln!("torso drift {:.5} m over 4.5 s; torso at {:.3?}", (end - start).norm(), end);
    assert!(!w.fallen());
    assert!((end - start).norm() < 0.002, "stands still: drift {}", (end - start).norm());
    assert!(end.z > 0.25 && end.z < 0.4, "torso at standing height: {}", end.z);
    let frames = w.camera_frame(CameraId::Bottom).unwrap().sequence - seq;
    assert!((60..=70).contains(&frames), "15 Hz camera: {frames} frames in 4.5 s");
    // the Nao frame on the floor lies between the soles and the CoM above it
    let nao = w.robot_pose();
    let com = w.center_of_mass();
    assert!(nao[0].abs() < 0.02 && nao[1].abs() < 0.02, "{nao:?}");
    assert!((com.x - nao[0]).abs() < 0.05 && com.y.abs() < 0.02 && com.z > 0.15, "CoM {com:?}");
    // sensing: the controller's transforms come from the encoders of the physical joints
    let s = w.sensed();
    assert!(s.head_pitch.abs() < 0.02 && !s.fallen);
}

#[test]
fn a_hard_push_topples_the_world_robot_and_a_soft_one_does_not() {
    let mut soft = dynamic_world(2);
    soft.step(0.5);
    assert!(soft.push(Vector3::new(0.5, 0.0, 0.0)));
    soft.step(3.0);
    assert!(!soft.fallen(), "0.5 N·s leaves it standing");
    let mut hard = dynamic_world(2);
    hard.step(0.5);
    assert!(hard.push(Vector3::new(8.0, 0.0, 0.0)));
    hard.step(3.0);
    let torso = hard.torso_in_room().translation.vector;
    eprintln!("after 8 N·s the torso is at {torso:.3?}");
    assert!(hard.fallen(), "8 N·s topples it, the fall manager reports it");
    assert!(torso.z < 0.2, "the torso ends low: {}", torso.z);
    assert!(!hard.push(Vector3::new(f64::NAN, 0.0, 0.0)), "a non-finite push is refused");
}

#[test]
fn the_kinematic_world_cannot_be_pushed_and_bad_parameters_are_errors() {
    let cube = Cube { position: Vector3::new(0.5, 0.0, 0.025), yaw: 0.0, colour: colour_rgb("red").unwrap() };
    let mut w = World::new(3, [0.0; 3], vec![cube.clone()], SimParams::kinematic(), false).unwrap();
    assert!(!w.push(Vector3::new(8.0, 0.0, 0.0)));
    let mut p = SimParams::kinematic();
    p.timing.dt = 0.0;
    let e = World::new(3, [0.0; 3], vec![cube.clone()], p, false).err().expect("dt 0 is refused");
    assert!(e.to_string().contains("timing.dt"), "{e}");
    let mut p = SimParams::kinematic();
    p.dynamic.kp = -1.0;
    let e = World::new(3, [0.0; 3], vec![cube.clone()], p, false).err().expect("kp < 0 is refused");
    assert!(e.to_string().contains("dynamic.kp"), "{e}");
    let outside = Cube { position: Vector3::new(1.2, 0.0, 0.025), ..cube };
    let e =
        World::new(3, [0.0; 3], vec![outside], SimParams::kinematic(), false).err().expect("off the floor");
    assert!(e.to_string().contains("cube 0"), "{e}");
}

#[test]
fn the_world_robot_walks_on_its_walking_engine_when_commanded() {
    let mut w = dynamic_world(4);
    w.step(1.5); // the walking engine takes over the legs and settles
    let start = w.robot_pose();
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(6.0);
    w.walk_velocity(0.0, 0.0, 0.0);
    w.step(2.0);
    let end = w.robot_pose();
    let (dx, dy) = (end[0] - start[0], end[1] - start[1]);
    eprintln!("walked ({dx:.3}, {dy:.3}) m, heading {:.3} rad in 6 s at vx = 1", end[2] - start[2]);
    assert!(!w.fallen(), "walking at full speed does not topple it");
    assert!(dx > 0.3 && dx < 0.7, "about 0.0952 m/s for 6 s (plus the closing step): {dx}");
    assert!(dy.abs() < 0.1, "mostly straight: {dy}");
    // standing still after the stop
    let before = w.torso_in_room().translation.vector;
    w.step(1.0);
    let moved = (w.torso_in_room().translation.vector - before).norm();
    assert!(moved < 0.01, "stands after the stop: {moved}");
}

/// Seed 5's rigid-body world (no rendering) with the phase solver on, its steps cheap or not
/// (`[dynamic.phase_solver] stepping`), a cube 0.5 m ahead.
fn phase_solver_world(stepping: bool) -> World {
    let mut p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    p.dynamic.phase_solver.enabled = true;
    p.dynamic.phase_solver.stepping = stepping;
    p.camera.render_frames = false;
    let cube =
        Cube { position: Vector3::new(0.5, 0.0, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    World::new(5, [0.0, 0.0, 0.0], vec![cube], p, false).unwrap()
}

/// The phase solver (`[dynamic.phase_solver]`): off, every cycle runs the accurate setting;
/// on, standing and walking run the cheap one (and the world steps at its dt), a recorded
/// motion the accurate one.
#[test]
fn the_phase_solver_runs_cheap_only_while_the_walking_engine_holds_the_legs() {
    use nao_control::robot::Motion;
    let mut w = dynamic_world(5);
    w.step(0.5);
    assert_eq!(w.body().solver_cycles(), Some([50, 0]), "off: all accurate");
    let mut w = phase_solver_world(true);
    w.step(1.0);
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(1.0);
    let [accurate, cheap] = w.body().solver_cycles().unwrap();
    assert_eq!(accurate + cheap, 200);
    assert!(cheap >= 199, "standing and walking run cheap: {accurate} accurate, {cheap} cheap");
    w.walk_velocity(0.0, 0.0, 0.0);
    w.step(1.5);
    w.play_motion(Motion::BowDown);
    w.step(2.0);
    let [accurate2, cheap2] = w.body().solver_cycles().unwrap();
    assert!(accurate2 - accurate >= 195, "the bow runs accurate: {} cycles", accurate2 - accurate);
    assert!(cheap2 - cheap <= 155, "{} cheap cycles in 3.5 s", cheap2 - cheap);
    assert!(!w.fallen(), "the bow goes on");
}

/// The phase solver with `stepping` off: standing still runs cheap, every step accurate.
#[test]
fn the_phase_solver_can_run_cheap_only_while_standing_still() {
    let mut w = phase_solver_world(false);
    w.step(1.0);
    let [accurate, cheap] = w.body().solver_cycles().unwrap();
    assert!(cheap >= 99 && accurate <= 1, "standing runs cheap: {accurate} accurate, {cheap} cheap");
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(1.0);
    let [accurate2, cheap2] = w.body().solver_cycles().unwrap();
    assert!(accurate2 - accurate >= 99, "walking runs accurate: {} cycles", accurate2 - accurate);
    assert!(cheap2 - cheap <= 1, "{} cheap cycles walking", cheap2 - cheap);
    assert!(!w.fallen());
}
