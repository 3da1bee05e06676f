//! The seam between the controller and a robot (real or simulated): what the thesis got from
//! NAOqi, and nothing more. Commands never block; their outcome comes back as state.

use nao_geom::frames::{Camera, Hand, Isometry, Nao, Point3, RightLeg, Torso};
use nao_vision::YuyvFrame;

/// Which camera.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum CameraId {
    /// The top camera (forehead).
    Top,
    /// The bottom camera (mouth, 40° down on a V3.3).
    Bottom,
}

/// A recorded motion (§5.4, §5.6).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Bow down to the floor, supported on the left arm (§5.4).
    BowDown,
    /// Sit up from the bowed posture to look at the hand (§5.5).
    SitUp,
    /// Stand up again (§5.6).
    StandUp,
}

/// The latest frame of a camera, borrowed from the robot, with its capture time.
#[derive(Copy, Clone, Debug)]
pub struct CameraFrame<'a> {
    /// The YUYV image.
    pub image: YuyvFrame<'a>,
    /// Capture time, s (the robot's clock).
    pub timestamp: f64,
    /// A counter that increases with every new frame.
    pub sequence: u64,
}

/// What the robot's sensors and framework report — sensed, so with the sensors' errors.
#[derive(Copy, Clone, Debug)]
pub struct SensedState {
    /// HeadYaw, rad.
    pub head_yaw: f64,
    /// HeadPitch, rad.
    pub head_pitch: f64,
    /// `T_T^C` of the bottom camera (Nao-oriented camera frame).
    pub torso_from_bottom_camera: Isometry<Camera, Torso>,
    /// `T_T^H` of the right hand.
    pub torso_from_hand: Isometry<Hand, Torso>,
    /// `T_T^R` of the right sole.
    pub torso_from_right_leg: Isometry<RightLeg, Torso>,
    /// The torso in the Nao frame on the floor.
    pub nao_from_torso: Isometry<Torso, Nao>,
    /// True while a walk, walk-to, arm move or recorded motion is executing.
    pub moving: bool,
    /// True when the robot has fallen.
    pub fallen: bool,
    /// False when the last hand target could not be reached.
    pub last_hand_target_reachable: bool,
    /// The right hand's opening from its position sensor (`RHand`: 0 closed, 1 open). The
    /// fingers of a hand closed on a cube stop on it; a hand closed on nothing reaches 0.
    pub right_hand_opening: f64,
    /// The hottest joint's temperature sensor, °C (NAOqi's
    /// `Device/SubDeviceList/<joint>/Temperature/Sensor/Value`; §5.7's "maximal joint
    /// temperature"); 0 when the robot reports none.
    pub max_joint_temperature: f64,
}

impl SensedState {
    /// A neutral reading for stubs and tests: the head at (`head_yaw`, `head_pitch`) rad,
    /// every kinematic transform the identity (the torso, camera, hand, sole and Nao frames
    /// coincide), not moving, not fallen, the last hand target reachable, the hand open. Not a
    /// physically meaningful pose (the floor passes through the camera): a robot that only serves frames
    /// and a clock reports it, so that the machine searches and the vision runs. No temperature
    /// reading (0 °C).
    pub fn at_rest(head_yaw: f64, head_pitch: f64) -> Self {
        Self {
            head_yaw,
            head_pitch,
            torso_from_bottom_camera: Isometry::identity(),
            torso_from_hand: Isometry::identity(),
            torso_from_right_leg: Isometry::identity(),
            nao_from_torso: Isometry::identity(),
            moving: false,
            fallen: false,
            last_hand_target_reachable: true,
            right_hand_opening: 1.0,
            max_joint_temperature: 0.0,
        }
    }
}

/// The robot as the controller sees it. A real Nao (over NAOqi) and nao-sim implement it.
pub trait Robot {
    /// The robot's clock, s.
    fn time(&self) -> f64;
    /// The latest frame of a camera, if any.
    fn camera_frame(&self, camera: CameraId) -> Option<CameraFrame<'_>>;
    /// The sensed state.
    fn sensed(&self) -> SensedState;
    /// Head angles, rad (clamped by the robot to its limits).
    fn set_head(&mut self, yaw: f64, pitch: f64);
    /// Normalized walk velocity, each in [−1, 1] (like ALMotion's setWalkTargetVelocity).
    fn walk_velocity(&mut self, vx: f64, vy: f64, vtheta: f64);
    /// A small walk to a pose relative to the current one (m, m, rad).
    fn walk_to(&mut self, dx: f64, dy: f64, dtheta: f64);
    /// Move the right hand's thumb tip target to a point in the torso frame (arm IK by the robot).
    fn move_hand_to(&mut self, target: Point3<Torso>);
    /// Roll the right arm by this angle (rad) about the hand's x axis (§5.5's −Φ).
    fn roll_hand(&mut self, angle: f64);
    /// Move the left (support) arm up by this distance (m) (§5.5).
    fn lift_support_arm(&mut self, dz: f64);
    /// Open (true) or close (false) the right hand.
    fn set_hand_open(&mut self, open: bool);
    /// Play a recorded motion.
    fn play_motion(&mut self, motion: Motion);
}

#[cfg(test)]
mod tests {
    use super::SensedState;
    use nao_geom::frames::Point3;

    #[test]
    fn at_rest_is_the_head_angles_with_identity_transforms_and_nothing_happening() {
        let s = SensedState::at_rest(0.25, -0.5);
        assert_eq!((s.head_yaw, s.head_pitch), (0.25, -0.5));
        assert!(!s.moving && !s.fallen && s.last_hand_target_reachable);
        let [x, y, z] = [0.1, -0.2, 0.3];
        let c = s.torso_from_bottom_camera * Point3::new(x, y, z);
        let h = s.torso_from_hand * Point3::new(x, y, z);
        let r = s.torso_from_right_leg * Point3::new(x, y, z);
        let n = s.nao_from_torso * Point3::new(x, y, z);
        for p in [[c.x(), c.y(), c.z()], [h.x(), h.y(), h.z()], [r.x(), r.y(), r.z()], [n.x(), n.y(), n.z()]]
        {
            assert_eq!(p, [x, y, z]);
        }
    }
}
