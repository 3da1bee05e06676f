//! The rigid-body robot is drawn like the kinematic one (issue 14): its inertial board's
//! mounting and gains, joint offsets and link lengths make the controller's floor differ from
//! the true floor under the true torso by a small angle that depends on the robot drawn. When
//! the bow ends the robot still rocks on its shins and hand, and the board's angle (fused from
//! the accelerometer) is off by the motion too; once it rests, only the drawn errors remain.

use nalgebra::Vector3;
use nao_sim::trial::{bowed_estimate_errors, estimate_errors};
use nao_sim::world::{Cube, PhysicsMode, SimParams, World};

/// Table 2.3's mean thumb vector (the controller's `grasp.thumb_in_hand`).
const THUMB: [f64; 3] = [0.00295, -0.00305, -0.04205];

/// (plane error °, thumb error mm) when the bow ends, and the plane error 3 s later.
fn bowed_errors(sim: &SimParams, seed: u64) -> (f64, f64, f64) {
    let cube = Cube { position: Vector3::new(0.5, 0.0, 0.025), yaw: 0.3, colour: [25.0, 55.0, 190.0] };
    let mut w = World::new(seed, [0.0, 0.0, 0.0], vec![cube], sim.clone(), false).unwrap();
    w.step(0.5);
    let (plane, thumb) = bowed_estimate_errors(&mut w, THUMB).unwrap().expect("an estimate");
    w.step(3.0);
    let (rested, _) = estimate_errors(&w, THUMB).expect("an estimate");
    assert!(!w.fallen(), "seed {seed} fell");
    (plane, thumb, rested)
}

#[test]
fn a_drawn_rigid_body_robot_misjudges_the_floor_by_its_own_small_angle() {
    let mut sim = SimParams { physics: PhysicsMode::Dynamic, ..Default::default() };
    sim.camera.render_frames = false;
    let (a, ta, ra) = bowed_errors(&sim, 1);
    let (b, tb, rb) = bowed_errors(&sim, 2);
    eprintln!(
        "drawn: seed 1 {a:.3}° {ta:.2} mm (rested {ra:.3}°), seed 2 {b:.3}° {tb:.2} mm (rested {rb:.3}°)"
    );
    // the draws: board mounting 0.003 rad per axis, gains 1 %: a few tenths of a degree;
    // 3° would be ten σ of these sources
    for (e, t) in [(a, ta), (b, tb)] {
        assert!(e > 0.05 && e < 3.0, "plane error {e}°");
        assert!(t > 0.1 && t < 20.0, "thumb error {t} mm");
    }
    assert!((a - b).abs() > 0.02, "two robots, one error: {a} {b}");

    // at rest the drawn board's tilt remains (off the feet the floor's attitude is the
    // board's): a few tenths of a degree (the mounting's σ is 0.003 rad = 0.17° an axis)
    for r in [ra, rb] {
        assert!(r > 0.1 && r < 2.0, "rested plane error {r}°");
    }
    assert!((ra - rb).abs() > 0.02, "two robots, one rested error: {ra} {rb}");

    // the robot is its model: at rest only the sensors' noise and a slow rock remain
    sim.variation.enabled = false;
    let (c, _, rc) = bowed_errors(&sim, 1);
    eprintln!("nominal: seed 1 {c:.3}° (rested {rc:.3}°)");
    assert!(rc < 0.25, "rested plane error of the nominal robot {rc}°");
}
