//! The rigid-body robot bowed over the cube at p_o, for the studies of the kneeling arm
//! (`bow_arm_search`, `bowed_reach`, `hover_reach`): the world before and after the bow, the
//! right arm's joints and the lowest point of the open finger boxes.

use nalgebra::{Isometry3, Point3, Vector3};
use nao_sim::dynamic::hand::FINGER_LENGTH;
use nao_sim::dynamic::motion::P_O;
use nao_sim::model::{RobotModel, RIGHT_ARM};
use nao_sim::world::{colour_rgb, Cube, PhysicsMode, SimParams, World};

/// The rigid-body robot of seed 3 (frames not rendered) standing 1.5 s before a blue cube at
/// p_o, ready to bow (`None` when the world cannot be built).
pub fn before_the_bow() -> Option<World> {
    let mut p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    p.camera.render_frames = false;
    let colour = colour_rgb("blue").unwrap_or([0.0, 0.0, 1.0]);
    let cube = Cube { position: Vector3::new(P_O[0], P_O[1], 0.025), yaw: 0.0, colour };
    let mut w = World::new(3, [0.0, 0.0, 0.0], vec![cube], p, false).ok()?;
    w.step(1.5);
    Some(w)
}

/// [`before_the_bow`], then the bow played until the robot has come to rest (at most 30 s).
#[allow(dead_code)] // not every example that uses this module bows
pub fn bowed() -> Option<World> {
    use nao_control::robot::{Motion, Robot};
    let mut w = before_the_bow()?;
    w.play_motion(Motion::BowDown);
    for _ in 0..3000 {
        w.step(0.01);
        if !w.sensed().moving {
            break;
        }
    }
    Some(w)
}

/// The indices of the right arm's five joints ([`RIGHT_ARM`]) in `m`'s joint vector.
pub fn right_arm(m: &RobotModel) -> Vec<usize> {
    RIGHT_ARM.iter().filter_map(|n| m.joint(n).ok()).collect()
}

/// The lowest point (room z, m) of the open finger boxes at `q`, `torso` the torso in the
/// room: their corners ±17.5 mm to the side and 1 mm up / 11 mm down in `r_fingers`, at each
/// of `along` (m along the fingers, e.g. the tips alone `[FINGER_LENGTH]`); NaN without the
/// link.
pub fn finger_low(m: &RobotModel, q: &[f64], torso: &Isometry3<f64>, along: &[f64]) -> f64 {
    let Ok(f) = m.link("r_fingers") else { return f64::NAN };
    let poses = m.forward(q);
    let mut low = f64::INFINITY;
    for &x in along {
        for y in [-0.0175, 0.0175] {
            for z in [0.001, -0.011] {
                low = low.min((torso * (poses[f] * Point3::new(x, y, z))).z);
            }
        }
    }
    low
}

/// Along the whole finger box: its base and its tips.
pub const BASE_AND_TIPS: [f64; 2] = [0.0, FINGER_LENGTH];
