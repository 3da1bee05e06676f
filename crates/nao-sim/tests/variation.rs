//! The simulated robot differs from the controller's model (issue 14), and the trial measures
//! the controller's estimates against the truth when a grasp starts.

use nalgebra::Vector3;
use nao_control::robot::Robot;
use nao_control::ControlParams;
use nao_sim::trial::{run_trial, trial_seed, RobotKind, TrialSetup};
use nao_sim::world::{Cube, SimParams, World};

fn params() -> ControlParams {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    ControlParams::load(&root.join("assets/params_sim.toml")).unwrap()
}

fn world(sim: SimParams, seed: u64) -> World {
    let cube = Cube { position: Vector3::new(0.5, 0.0, 0.025), yaw: 0.3, colour: [25.0, 55.0, 190.0] };
    World::new(seed, [0.0, 0.0, 0.0], vec![cube], sim, false).unwrap()
}

/// The camera pose the robot's software computes (nominal model, sensed angles) against the
/// true one (the drawn robot's camera link), in the torso frame: (angle rad, distance m).
fn camera_pose_error(w: &World) -> (f64, f64) {
    let sensed = w.sensed().torso_from_bottom_camera;
    let room_from_torso = w.torso_in_room();
    let truth = room_from_torso.inverse() * w.frame_in_room("CameraBottom_frame").unwrap();
    let est = sensed.inner;
    (est.rotation.angle_to(&truth.rotation), (est.translation.vector - truth.translation.vector).norm())
}

#[test]
fn the_drawn_robot_is_not_the_controllers_model_unless_disabled() {
    let mut sim = SimParams::kinematic();
    sim.body.encoder_sigma = 0.0;
    // no joint offsets: only the drawn kinematics (mounting, link lengths) differ
    sim.variation.joint_offset_sigma = 0.0;
    let drawn = world(sim.clone(), 11);
    let (angle, shift) = camera_pose_error(&drawn);
    // the mounting: 0.003 rad per axis
    assert!(angle > 1e-4 && angle < 0.03, "camera attitude error {angle} rad");
    assert!(shift > 1e-5 && shift < 0.01, "camera position error {shift} m");
    assert_ne!(drawn.true_camera(), &nao_geom::camera::BOTTOM_CAMERA_V33);

    sim.variation.enabled = false;
    let exact = world(sim, 11);
    let (angle, shift) = camera_pose_error(&exact);
    assert!(angle < 1e-7 && shift < 1e-7, "{angle} {shift}");
    assert_eq!(exact.true_camera(), &nao_geom::camera::BOTTOM_CAMERA_V33);
}

#[test]
fn grasp_start_errors_are_reported_and_vanish_for_a_perfect_robot() {
    let p = params();
    // trials of the experiment's seed 2012 that reach a grasp
    let setup = |i| TrialSetup::random(trial_seed(2012, i), RobotKind::Nominal);
    let mut sim = SimParams::kinematic();
    let r = run_trial(&setup(0), &p, &sim, None).unwrap();
    let (plane, thumb) = (r.plane_error_deg.expect("a grasp started"), r.thumb_error_mm.unwrap());
    assert!(plane > 0.01 && plane < 5.0, "plane error {plane}°");
    assert!(thumb > 0.1 && thumb < 30.0, "thumb error {thumb} mm");

    // the robot is its model and its encoders are exact: the estimates are the truth
    sim.variation.enabled = false;
    sim.body.encoder_sigma = 0.0;
    let r = run_trial(&setup(0), &p, &sim, None).unwrap();
    let (plane, thumb) = (r.plane_error_deg.expect("a grasp started"), r.thumb_error_mm.unwrap());
    assert!(plane < 1e-6, "plane error {plane}°");
    assert!(thumb < 1e-3, "thumb error {thumb} mm");
}
