//! The robot's body behind one seam ([`Body`]): joint targets and the motion layer's walk go
//! in; true joint angles, the torso's pose in the room and the encoders come out. Today's
//! implementation is [`KinematicBody`], the documented idealisation (joints reach their
//! targets within their speed limits, the base follows the walk); the rigid-body robot is the
//! other. The cameras, the grasp, the scoring of outcomes and the trial loop only see this.

use crate::model::{JointAngles, RobotModel};
use crate::physics::Physics;
use crate::world::gait::WalkStep;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};

/// The torso's tilt that the kinematic body applies on top of its leg kinematics (a
/// rigid-body robot gets these from its dynamics and ignores them).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tilt {
    /// Roll and pitch of the walking sway, rad.
    pub sway: [f64; 2],
    /// Forward tilt of the bowed robot leaning on its lifted support arm, rad (§5.5).
    pub support: f64,
}

/// What the world needs of a robot body.
pub trait Body: Send {
    /// True joint angles of the body as it is (the walking legs included).
    fn joint_angles(&self) -> &[f64];
    /// The joint targets the motors track, indexed like the model's joints.
    fn targets(&self) -> &[f64];
    /// The joint targets, to write.
    fn targets_mut(&mut self) -> &mut [f64];
    /// Fixed encoder offsets (zero for a nominal robot), rad.
    fn encoder_offsets(&self) -> &[f64];
    /// The joints track their targets for `dt` s.
    fn servo(&mut self, model: &RobotModel, dt: f64);
    /// The angles the joint servos hold, without the walking engine's leg animation.
    fn held_angles(&self) -> &[f64];
    /// The walk of this cycle (`None`: no walk command) and the kinematic walk's leg angles;
    /// `standing`: the robot stands on its feet with no recorded motion playing (a walking
    /// engine holds the legs then).
    fn walk(&mut self, step: Option<&WalkStep>, legs: Option<JointAngles>, standing: bool);
    /// Moves the Nao frame on the floor by (x, y in the Nao frame, m) — a displacement the
    /// motion layer's idealisation asks for (a rigid-body robot ignores it).
    fn displace(&mut self, slip: [f64; 2]);
    /// The Nao frame on the floor in the room, (x, y, θ): the truth.
    fn nao_in_room(&self) -> [f64; 3];
    /// Nao-from-torso for joint angles `q` (the Nao frame midway between the soles on the
    /// floor, oriented like the right sole), with `tilt`.
    fn nao_from_torso(&self, model: &RobotModel, q: &[f64], tilt: &Tilt) -> Isometry3<f64>;
    /// One cycle of contacts: the kinematic body moves its links' contact bodies to `links`
    /// (room poses, by link index) and steps the physics, carrying a held cube `(index, room
    /// pose)`; a rigid-body robot steps the physics with its motors instead.
    fn step_physics(
        &mut self,
        physics: &mut Physics,
        links: &[Isometry3<f64>],
        held: Option<(usize, Isometry3<f64>)>,
    ) {
        physics.step(links, held);
    }
    /// Every link's true pose in the room, by link index (forward kinematics of the body's
    /// angles from the torso, unless the body knows better).
    fn room_from_links(&self, model: &RobotModel, tilt: &Tilt) -> Vec<Isometry3<f64>> {
        let room_from_torso = self.room_from_torso(model, tilt);
        model.forward(self.joint_angles()).into_iter().map(|p| room_from_torso * p).collect()
    }
    /// True once the body's own fall detection (a rigid-body robot's fall manager) says it
    /// has fallen; the kinematic body never falls by itself.
    fn fallen(&self) -> bool {
        false
    }
    /// A push at the torso: `impulse` N·s in room axes. A kinematic body cannot be pushed
    /// (`false`).
    fn push(&mut self, physics: &mut Physics, impulse: Vector3<f64>) -> bool {
        let _ = (physics, impulse);
        false
    }
    /// The whole body's centre of mass in the room, when the body knows it (the rigid-body
    /// robot; the world computes it from the model otherwise).
    fn center_of_mass(&self) -> Option<Vector3<f64>> {
        None
    }
    /// The hottest joint motor's temperature, °C, when the body's motors heat (the rigid-body
    /// robot; the kinematic world's hazard model otherwise).
    fn motor_temperature(&self) -> Option<f64> {
        None
    }
    /// Every motor's temperature, °C, model-indexed (0 for joints without a motor), when the
    /// body's motors heat (the rigid-body robot).
    fn motor_temperatures(&self) -> Option<Vec<f64>> {
        None
    }
    /// Sets every motor's temperature, °C, model-indexed (entries of joints without a motor
    /// are ignored); a body without motor heating ignores it.
    fn set_motor_temperatures(&mut self, temperatures: &[f64]) -> Result<(), crate::dynamic::DynamicError> {
        let _ = temperatures;
        Ok(())
    }
    /// The torso's true pose in the room (the Nao frame follows the held legs: a stepping
    /// foot does not move the torso).
    fn room_from_torso(&self, model: &RobotModel, tilt: &Tilt) -> Isometry3<f64> {
        let [x, y, th] = self.nao_in_room();
        pose2(x, y, th) * self.nao_from_torso(model, self.held_angles(), tilt)
    }
}

/// The room pose of a Nao frame at (x, y, θ).
pub fn pose2(x: f64, y: f64, th: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, th))
}

/// The kinematic idealisation: each joint moves towards its target at up to its speed limit;
/// the encoders' controllers servo the (offset) reading to the command, so the true angle
/// settles at command − offset ("another robot", §5.8); the base follows the walk.
#[derive(Clone, Debug)]
pub struct KinematicBody {
    q: JointAngles,
    targets: JointAngles,
    offsets: JointAngles,
    /// The walking legs, when walking (else the body is `q`).
    shown: Option<JointAngles>,
    base: [f64; 3],
    max_speed: f64,
}

impl KinematicBody {
    /// A body at joint angles `q` (its targets too), with encoder `offsets`, its Nao frame at
    /// `base` in the room, joints capped at `max_speed` rad/s.
    pub fn new(q: JointAngles, offsets: JointAngles, base: [f64; 3], max_speed: f64) -> Self {
        Self { targets: q.clone(), q, offsets, shown: None, base, max_speed }
    }
}

impl Body for KinematicBody {
    fn joint_angles(&self) -> &[f64] {
        self.shown.as_deref().unwrap_or(&self.q)
    }
    fn targets(&self) -> &[f64] {
        &self.targets
    }
    fn targets_mut(&mut self) -> &mut [f64] {
        &mut self.targets
    }
    fn encoder_offsets(&self) -> &[f64] {
        &self.offsets
    }
    fn servo(&mut self, model: &RobotModel, dt: f64) {
        for (k, j) in model.joints().iter().enumerate() {
            if j.axis.is_none() {
                continue;
            }
            let max = j.velocity.min(self.max_speed) * dt;
            let d = (self.targets[k] - self.offsets[k] - self.q[k]).clamp(-max, max);
            self.q[k] += d;
        }
    }
    fn held_angles(&self) -> &[f64] {
        &self.q
    }
    fn walk(&mut self, walk: Option<&WalkStep>, legs: Option<JointAngles>, _standing: bool) {
        match walk {
            Some(w) => {
                let th = self.base[2];
                let [dx, dy, dth] = w.base;
                self.base[0] += dx * th.cos() - dy * th.sin();
                self.base[1] += dx * th.sin() + dy * th.cos();
                self.base[2] += dth;
                if legs.is_some() {
                    self.shown = legs;
                }
            }
            None => self.shown = None,
        }
    }
    fn displace(&mut self, slip: [f64; 2]) {
        let (sin, cos) = self.base[2].sin_cos();
        self.base[0] += slip[0] * cos - slip[1] * sin;
        self.base[1] += slip[0] * sin + slip[1] * cos;
    }
    fn nao_in_room(&self) -> [f64; 3] {
        self.base
    }
    fn nao_from_torso(&self, model: &RobotModel, q: &[f64], tilt: &Tilt) -> Isometry3<f64> {
        let mut iso = nao_from_torso_by_legs(model, q);
        if tilt.sway != [0.0; 2] {
            iso *= Isometry3::rotation(Vector3::new(tilt.sway[0], tilt.sway[1], 0.0));
        }
        if tilt.support != 0.0 {
            iso = Isometry3::rotation(Vector3::new(0.0, tilt.support, 0.0)) * iso;
        }
        iso
    }
}

/// Nao-from-torso from leg kinematics: the Nao frame midway between the soles, on the floor,
/// oriented like the right sole (feet flat) — what the robot's framework reports.
pub fn nao_from_torso_by_legs(model: &RobotModel, q: &[f64]) -> Isometry3<f64> {
    let poses = model.forward(q);
    let (Ok(r), Ok(l)) = (model.link("r_sole"), model.link("l_sole")) else { return Isometry3::identity() };
    let mid = (poses[r].translation.vector + poses[l].translation.vector) / 2.0;
    Isometry3::from_parts(Translation3::from(mid), poses[r].rotation).inverse()
}

/// What the joint encoders read for the true angles `q`: plus the fixed offsets `bias`
/// ("another robot") and Gaussian noise of `sigma` rad drawn from `rng`.
pub fn encoder_reading(q: &[f64], bias: &[f64], sigma: f64, rng: &mut impl Rng) -> JointAngles {
    match Normal::new(0.0, sigma.max(1e-9)) {
        Ok(n) => q.iter().zip(bias).map(|(q, b)| q + b + n.sample(rng)).collect(),
        Err(_) => q.iter().zip(bias).map(|(q, b)| q + b).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joints_track_their_targets_within_the_speed_cap_and_settle_at_command_minus_offset() {
        let model = RobotModel::nao_v33();
        let mut offsets = model.zero();
        let k = model.joint("HeadYaw").unwrap();
        offsets[k] = 0.05;
        let mut b = KinematicBody::new(model.zero(), offsets, [0.0; 3], 4.0);
        b.targets_mut()[k] = 1.0;
        b.servo(&model, 0.01);
        assert!((b.joint_angles()[k] - 0.04).abs() < 1e-12, "capped at 4 rad/s: {}", b.joint_angles()[k]);
        for _ in 0..100 {
            b.servo(&model, 0.01);
        }
        assert!((b.joint_angles()[k] - 0.95).abs() < 1e-12, "settles at command - offset");
    }

    #[test]
    fn displacement_is_in_the_nao_frame() {
        let model = RobotModel::nao_v33();
        let mut b =
            KinematicBody::new(model.zero(), model.zero(), [1.0, 0.0, std::f64::consts::FRAC_PI_2], 4.0);
        b.displace([0.1, 0.0]);
        let p = b.nao_in_room();
        assert!((p[0] - 1.0).abs() < 1e-12 && (p[1] - 0.1).abs() < 1e-12, "{p:?}");
    }
}
