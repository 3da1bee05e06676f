//! The postures and their geometry: the bowed posture must put p_o = (0.35, −0.06) m inside
//! the right hand's reach in the 75 mm motion plane and inside the bottom camera's image.

use nalgebra::Vector3;
use nao_sim::world::{Cube, SimParams, World};

fn world_with_cube(x: f64, y: f64) -> World {
    let cube = Cube { position: Vector3::new(x, y, 0.025), yaw: 0.0, colour: [25.0, 55.0, 190.0] };
    World::new(1, [0.0, 0.0, 0.0], vec![cube], SimParams::default(), false).unwrap()
}

#[test]
fn bowed_posture_sees_and_reaches_p_o() {
    use nao_control::robot::{Motion, Robot};
    let mut w = world_with_cube(0.35, -0.06);
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    let px = w.project_room_point(Vector3::new(0.35 + w.robot_pose()[0], -0.06 + w.robot_pose()[1], 0.025));
    eprintln!(
        "p_o in the bowed view: {px:?}; torso {:?}",
        w.frame_in_room("torso").map(|t| t.translation.vector)
    );
    assert!(px.is_some(), "p_o must be in the bottom camera's image when bowed");
    // reach: IK of the thumb to 75 mm above p_o, in the torso frame
    let torso = w.frame_in_room("torso").unwrap();
    let target =
        torso.inverse() * nalgebra::Point3::new(0.35 + w.robot_pose()[0], -0.06 + w.robot_pose()[1], 0.075);
    let sol = w.model.ik_right_thumb(target.coords, w.joint_angles());
    assert!(sol.is_ok(), "p_o + 75 mm must be within the right hand's reach: {sol:?}");
}

#[test]
fn sitting_shows_the_hand_to_the_bottom_camera() {
    use nao_control::robot::{Motion, Robot};
    let mut w = world_with_cube(0.35, -0.06);
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    w.play_motion(Motion::SitUp);
    w.step(3.0);
    let hand = w.frame_in_room("r_gripper").unwrap();
    let held_at = hand * nalgebra::Point3::new(0.03, 0.0, -0.025);
    let px = w.project_room_point(held_at.coords);
    eprintln!("held cube position in the sitting view: {px:?} (hand at {:?})", hand.translation.vector);
    assert!(px.is_some(), "the hand must be in view after sitting up");
}

#[test]
fn simulator_parameters_differ_from_the_thesis_only_in_the_target_offset() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let thesis = nao_control::ControlParams::load(&root.join("assets/params.toml")).unwrap();
    let mut sim = nao_control::ControlParams::load(&root.join("assets/params_sim.toml")).unwrap();
    assert_eq!(sim.grasp.target_offset_px, [3.0, -5.0]);
    sim.grasp.target_offset_px = thesis.grasp.target_offset_px;
    assert_eq!(sim, thesis);
}
