//! The closed loop's grasp on the kneeling robot, scripted: shared by
//! `tests/dynamic_world_motions.rs` and `examples/standup_trial.rs` (through
//! `examples/common/`).

use nao_control::robot::Robot;
use nao_geom::frames::{Point3, RightLeg};
use nao_sim::dynamic::motion::MOTION_PLANE;
use nao_sim::world::World;

/// From the bowed robot: the thumb to (0.27, −0.01) m on the motion plane (right-leg frame)
/// and 1.5 s to get there, then the support arm lifted 25 mm (§5.5: the robot tips forward)
/// and 1.5 s more.
pub fn grasp_and_lift(w: &mut World) {
    let s = w.sensed();
    w.move_hand_to(s.torso_from_right_leg * Point3::<RightLeg>::new(0.27, -0.01, MOTION_PLANE));
    w.step(1.5);
    w.lift_support_arm(0.025);
    w.step(1.5);
}
