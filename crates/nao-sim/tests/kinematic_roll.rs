//! §5.5's roll by −Φ in the kinematic world: the hand turns about its x axis with the thumb tip
//! held where the servo left it, as the rigid-body robot's does (`tests/dynamic_bow_hand.rs`).
//! A roll of the wrist joint alone swung the kneeling hand's thumb 42 mm off the wrist's axis
//! about that axis; the approach's IK then turned the hand back, and the thumb closed ~2 cm
//! from the servo's point (the kneeling world's missed closes, `examples/kneel_closes.rs`).
//! Run in release: `cargo test --release -p nao-sim --test kinematic_roll` (~2 s).

use nalgebra::{Point3, Vector3};
use nao_control::robot::{Motion, Robot};
use nao_control::ControlParams;
use nao_geom::frames;
use nao_geom::object::arm_roll;
use nao_geom::plane::desired_plane;
use nao_sim::world::{colour_rgb, Cube, SimParams, World};

/// A kinematic world (kneeling or on the feet), the robot at the room's origin, one cube at
/// the fine positioning's p_o (§5.3.2, room = Nao frame).
fn world(kneeling: bool) -> World {
    let mut p = SimParams::kinematic();
    p.motions.kneeling = kneeling;
    p.camera.render_frames = false;
    let cube =
        Cube { position: Vector3::new(0.35, -0.06, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    World::new(3, [0.0, 0.0, 0.0], vec![cube], p, false).unwrap()
}

/// The right thumb tip in the room (forward kinematics of the true joint angles).
fn thumb_in_room(w: &World) -> Point3<f64> {
    let l = w.model.link("r_thumb_tip").unwrap();
    let p = w.model.forward(w.joint_angles())[l];
    w.torso_in_room() * Point3::from(p.translation.vector)
}

/// Φ as the controller measures it (§5.5: the floor's normal in the hand frame).
fn phi(w: &World) -> f64 {
    let s = w.sensed();
    desired_plane(&s.torso_from_right_leg, 0.0).and_then(|f| arm_roll(&f, &s.torso_from_hand)).unwrap()
}

/// Bowed, the thumb moved to two points of the motion plane (as the servo does), then rolled
/// by −Φ: returns (Φ before, Φ after, the thumb's largest distance from where it was during
/// the roll and at its end, m).
fn roll_after_the_servo(kneeling: bool) -> (f64, f64, f64, f64) {
    let g = ControlParams::default().grasp;
    let mut w = world(kneeling);
    w.step(1.5);
    w.play_motion_until_done(Motion::BowDown, 30.0).expect("the bow ends");
    let s = w.sensed();
    let on_plane = |xy: [f64; 2]| {
        s.torso_from_right_leg * frames::Point3::<frames::RightLeg>::new(xy[0], xy[1], g.motion_plane_height)
    };
    for t in [on_plane(g.start_xy), on_plane([g.start_xy[0] + 0.04, g.start_xy[1] + 0.02])] {
        w.move_hand_to(t);
        w.step_until_done(6.0, |_| {}).expect("the hand move ends");
    }
    let (before, thumb) = (phi(&w), thumb_in_room(&w));
    w.roll_hand(-before);
    let mut swing = 0.0_f64;
    w.step_until_done(6.0, |w| swing = swing.max((thumb_in_room(w) - thumb).norm())).expect("the roll ends");
    (before, phi(&w), swing, (thumb_in_room(&w) - thumb).norm())
}

/// Kneeling. Measured (`cargo test --release -p nao-sim --test kinematic_roll -- --nocapture`):
/// Φ 0.347 → 0.107 rad, the thumb ends 0.3 mm from where it was (up to 8 mm on the way, the
/// joints' straight path). With the wrist joint alone (`held_thumb_roll` returning `None`) the
/// thumb ends 19 mm away (Φ → 0.00) and this test fails. On the flat feet the held-thumb IK cannot level
/// the hand (Φ 0.78 → 1.45 rad), so the wrist alone turns there, as before (Φ → 1.56 rad, the
/// thumb 42 mm away: the flat world's roll is not levelling either; not changed here).
#[test]
fn the_kneeling_kinematic_roll_keeps_the_thumb_where_the_servo_left_it() {
    let (before, after, swing, end) = roll_after_the_servo(true);
    eprintln!(
        "Φ {before:.3} -> {after:.3} rad; thumb moved up to {:.1} mm, ends {:.1} mm away",
        swing * 1e3,
        end * 1e3
    );
    assert!(end < 0.003, "the roll left the thumb {:.1} mm away", end * 1e3);
    assert!(swing < 0.015, "the roll swung the thumb {:.1} mm", swing * 1e3);
    assert!(after.abs() < before.abs(), "Φ {before} -> {after}");
}
