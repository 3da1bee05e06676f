//! Grasping by contact with the rigid-body robot (issue 12, §3): the right hand's thumb and
//! fingers are colliders, the fingers closed by a soft, torque-limited motor
//! (`crates/nao-sim/src/dynamic/hand.rs`), the cubes soft foam that gives under them
//! (`crates/nao-sim/src/dynamic/foam.rs`); a cube is held only by friction and squeeze.
//!
//! The rig ([`nao_sim::dynamic::rig`]): the standing robot holds its right arm straight
//! forward, palm down; a table (a fixed box, the thesis's first set-up, §3.5) carries a cube
//! placed at a chosen point of the open hand's `r_gripper` frame; the hand closes, then the
//! thumb tip rises 5 cm (palm down, inverse kinematics, over 1 s). Run: `cargo test --release
//! -p nao-sim --test dynamic_grasp`. `examples/hand_rig.rs` runs the same rig from the command
//! line, for other placements.

use nalgebra::Vector3;
use nao_control::robot::Robot;
use nao_sim::dynamic::rig::{RigCube, TableRig};
use nao_sim::dynamic::DynamicParams;
use nao_sim::world::{colour_rgb, Cube, PhysicsMode, SimParams, World};

/// Where the 5 cm cube sits in the open hand for a grasp, m (`r_gripper` frame): its near face
/// against the thumb, its top 3 mm below the gripper frame (the thumb runs 39 mm down its side).
const IN_HAND: [f64; 3] = [0.038, 0.0, -0.028];

/// The rig with the 5 cm foam cube at `at`, closed, then lifted 5 cm: (closing's fastest cube
/// speed, the grip after closing, the indentation after closing).
fn close_and_lift(rig: &mut TableRig) -> (f64, nao_sim::dynamic::hand::Grip, f64) {
    let fastest = rig.close().unwrap();
    let closed = rig.grip();
    let indentation = rig.indentation();
    rig.move_thumb(Vector3::new(0.0, 0.0, 0.05), 1.0).unwrap();
    (fastest, closed, indentation)
}

/// The 5 cm foam cube of the experiments between the thumb and the open fingers: the closing
/// fingers sink into the foam and squeeze it against the thumb without launching it; it rises
/// with the hand and stays there a second later, held by friction and squeeze alone (nothing
/// fixed touches it).
#[test]
fn the_five_centimetre_foam_cube_is_lifted_and_stays() {
    let mut rig = TableRig::new(IN_HAND, RigCube::foam(0.05), DynamicParams::default()).unwrap();
    let (fastest, closed, indentation) = close_and_lift(&mut rig);
    let (lifted, rise) = (rig.grip(), rig.rise());
    eprintln!(
        "closing: fastest {fastest:.3} m/s, {closed:?}, indentation {indentation:.4} m, hand {:.3}; \
         lifted: {lifted:?}, rise {rise:.4} m, indentation {:.4} m",
        rig.hand_angle().unwrap(),
        rig.indentation()
    );
    assert!(closed.fingers && closed.wrist && (3.0..15.0).contains(&closed.squeeze), "squeezed: {closed:?}");
    assert!((0.002..=0.0101).contains(&indentation), "the fingers sink into the foam: {indentation} m");
    assert!(fastest < 0.1, "the fingers do not launch the cube: {fastest} m/s");
    assert!(lifted.holds() && rise > 0.03, "held after the lift: {lifted:?}, rise {rise} m");
    rig.run(1.0).unwrap();
    let (g, rise) = (rig.grip(), rig.rise());
    assert!(g.holds() && rise > 0.03, "and stays: {g:?}, rise {rise} m");
}

/// The same cube, rigid (the foam's give off): the fingers land on its top face, and it stays
/// on the table when the hand rises — the rigid cube is wider than the hand's opening.
#[test]
fn a_rigid_five_centimetre_cube_slips_out() {
    let mut cube = RigCube::foam(0.05);
    cube.foam.enabled = false;
    let mut rig = TableRig::new(IN_HAND, cube, DynamicParams::default()).unwrap();
    let (_, closed, _) = close_and_lift(&mut rig);
    eprintln!("closed {closed:?}; after the lift {:?}, rise {:.4} m", rig.grip(), rig.rise());
    assert!(closed.fingers, "the fingers reach it: {closed:?}");
    assert!(!rig.grip().holds() && rig.rise() < 0.005, "it slipped out: rise {} m", rig.rise());
}

/// A 2.5 cm foam cube between the thumb and the open fingers is squeezed, lifted and held.
#[test]
fn a_small_cube_is_lifted_and_stays() {
    let mut rig =
        TableRig::new([0.022, 0.0, -0.031], RigCube::foam(0.025), DynamicParams::default()).unwrap();
    let (fastest, closed, _) = close_and_lift(&mut rig);
    eprintln!(
        "closing: fastest {fastest:.3} m/s, {closed:?}; lifted {:?} rise {:.4} m",
        rig.grip(),
        rig.rise()
    );
    assert!(closed.fingers && closed.wrist && closed.squeeze > 0.3, "squeezed: {closed:?}");
    assert!(fastest < 0.3, "not launched: {fastest} m/s");
    rig.run(1.0).unwrap();
    assert!(rig.grip().holds() && rig.rise() > 0.03, "held: {:?}, rise {} m", rig.grip(), rig.rise());
}

/// The hand too high (the cube 37 mm lower in it: its top below the thumb tip): the fingers
/// close onto its top face only, and it stays on the table.
#[test]
fn a_cube_under_a_hand_too_high_is_not_held() {
    let mut rig = TableRig::new([0.038, 0.0, -0.065], RigCube::foam(0.05), DynamicParams::default()).unwrap();
    let (_, closed, _) = close_and_lift(&mut rig);
    eprintln!("closed {closed:?}; lifted {:?}, rise {:.4} m", rig.grip(), rig.rise());
    assert!(closed.fingers && !closed.wrist, "the fingers press its top, the thumb misses: {closed:?}");
    assert!(!rig.grip().holds() && rig.rise() < 0.005, "not held: rise {} m", rig.rise());
}

/// The hand 35 mm to the side of the cube: one finger catches its edge, the thumb misses it.
#[test]
fn a_cube_offset_sideways_is_not_held() {
    let mut rig =
        TableRig::new([0.038, 0.035, -0.028], RigCube::foam(0.05), DynamicParams::default()).unwrap();
    close_and_lift(&mut rig);
    eprintln!("lifted {:?}, rise {:.4} m", rig.grip(), rig.rise());
    assert!(!rig.grip().holds() && rig.rise() < 0.015, "not held: rise {} m", rig.rise());
}

/// A cube 8 cm beside the hand: the fingers close fully on nothing, the cube stays.
#[test]
fn a_cube_beside_the_hand_is_not_lifted() {
    let mut rig =
        TableRig::new([0.034, 0.08, -0.030], RigCube::foam(0.05), DynamicParams::default()).unwrap();
    rig.close().unwrap();
    let hand = rig.hand_angle().unwrap();
    rig.move_thumb(Vector3::new(0.0, 0.0, 0.05), 1.0).unwrap();
    let moved = (rig.cube_position() - rig.start).norm();
    eprintln!("fingers at {hand:.3}, cube moved {moved:.5} m, {:?}", rig.grip());
    assert!(hand < 0.05, "the fingers close fully: RHand {hand}");
    assert!(!rig.grip().holds() && !rig.grip().fingers && moved < 1e-3, "untouched: moved {moved} m");
}

/// Frictionless finger and thumb pads (rapier averages with the cube's 0.7): the closing
/// fingers slide over the foam and push the cube out; it is not lifted.
#[test]
fn a_frictionless_hand_drops_the_cube() {
    let mut p = DynamicParams::default();
    p.hand.friction = 0.0;
    let mut rig = TableRig::new(IN_HAND, RigCube::foam(0.05), p).unwrap();
    close_and_lift(&mut rig);
    eprintln!("lifted {:?}, rise {:.4} m", rig.grip(), rig.rise());
    assert!(!rig.grip().holds() && rig.rise() < 0.015, "not held: rise {} m", rig.rise());
}

/// A weak hand (a finger spring of 0.05 instead of 0.3 N·m/rad) and a hot hand (the motor at
/// 88 °C, derated by NAOqi's thermal protection to 14 % of its torque) do not squeeze enough:
/// the cube stays on the table.
#[test]
fn a_weak_or_hot_hand_drops_the_cube() {
    let mut weak = DynamicParams::default();
    weak.hand.kp = 0.05;
    let mut rig = TableRig::new(IN_HAND, RigCube::foam(0.05), weak).unwrap();
    close_and_lift(&mut rig);
    eprintln!("weak: lifted {:?}, rise {:.4} m", rig.grip(), rig.rise());
    assert!(!rig.grip().holds() && rig.rise() < 0.02, "weak: not held, rise {} m", rig.rise());

    let mut rig = TableRig::new(IN_HAND, RigCube::foam(0.05), DynamicParams::default()).unwrap();
    let hand = rig.model.joint("RHand").unwrap();
    rig.nao.set_temperature(hand, 88.0).unwrap();
    close_and_lift(&mut rig);
    eprintln!("hot: lifted {:?}, rise {:.4} m", rig.grip(), rig.rise());
    assert!(!rig.grip().holds() && rig.rise() < 0.02, "hot: not held, rise {} m", rig.rise());
}

/// The closed hand sweeps sideways (the shoulder rolls inwards by 0.3 rad, about 7 cm at the
/// hand) through a cube standing beside it on the table: the contact pushes the cube; it is
/// not held.
#[test]
fn a_sweeping_hand_pushes_a_cube() {
    let mut rig = TableRig::new([0.03, 0.05, -0.03], RigCube::foam(0.05), DynamicParams::default()).unwrap();
    rig.close().unwrap();
    let untouched = (rig.cube_position() - rig.start).norm();
    rig.turn("RShoulderRoll", 0.3).unwrap();
    let moved = rig.cube_position() - rig.start;
    eprintln!("before the sweep {untouched:.5} m; swept: moved {moved:.4?}, {:?}", rig.grip());
    assert!(untouched < 1e-3, "the closing hand does not touch it");
    assert!(moved.norm() > 0.01 && moved.y > 0.005, "the hand pushed the cube sideways: {moved:?}");
    assert!(!rig.grip().holds());
}

/// The world with the rigid-body robot: closing the hand drives the motor (the fingers close
/// fully on nothing); no catch volume holds a cube; held is read from the contacts.
#[test]
fn the_dynamic_world_holds_by_contact_only() {
    let mut p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    p.camera.render_frames = false;
    let cube =
        Cube { position: Vector3::new(0.25, -0.1, 0.025), yaw: 0.0, colour: colour_rgb("red").unwrap() };
    let mut w = World::new(4, [0.0; 3], vec![cube.clone()], p, false).unwrap();
    w.set_hand_open(true);
    w.step(0.5);
    w.set_hand_open(false);
    w.step(0.5);
    let hand = w.joint_angles()[w.model.joint("RHand").unwrap()];
    assert!(hand < 0.05, "the motor closed the hand: {hand}");
    assert!(w.held_cube().is_none(), "nothing between the fingers");
    let g = w.cube_grip(0).expect("the rigid robot's grip is observed");
    assert!(g.supported && !g.fingers, "the cube lies on the floor: {g:?}");
    let caught =
        w.events().iter().any(|e| matches!(e, nao_sim::world::SimEvent::Grasp { check, .. } if check.caught));
    assert!(!caught, "no grasp event without contact");
    let kinematic = World::new(4, [0.0; 3], vec![cube], SimParams::kinematic(), false).unwrap();
    assert!(kinematic.cube_grip(0).is_none(), "the kinematic world has no contact grasp");
}
