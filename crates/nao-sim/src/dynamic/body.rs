//! Bodies, colliders and joints of the dynamic Nao, built from the [`RobotModel`](crate::model::RobotModel).
//!
//! - One body per root link and per child of a revolute joint; the children of fixed joints
//!   (frames, the thumbs) are merged into their parent's body, their mass and inertia added by
//!   the parallel-axis theorem. A body's frame is its first link's frame.
//! - Colliders carry no mass (density 0): the body's mass properties are the URDF's, set as
//!   rapier "additional" mass properties.
//! - Collision groups: the environment (floor, walls, cubes: rapier's default groups), each
//!   leg, the arms and the trunk (torso and head). The legs collide with the environment, the
//!   other leg and the arms; the arms with everything but the other arm; the trunk with the
//!   environment and the arms. Neighbouring links never collide (`contacts_enabled(false)`
//!   on every joint, and a limb's links share a group).

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector2, Vector3};
use rapier3d::prelude::*;

use super::hand::HandColliders;
use super::{to_iso, DynamicError};

mod build;
pub(crate) use build::build;

/// The environment's collision group (floor, walls, cubes keep rapier's default "all").
pub const GROUP_ENV: Group = Group::GROUP_1;
/// The left leg's collision group.
pub const GROUP_LEFT_LEG: Group = Group::GROUP_2;
/// The right leg's collision group.
pub const GROUP_RIGHT_LEG: Group = Group::GROUP_3;
/// The arms' collision group.
pub const GROUP_ARMS: Group = Group::GROUP_4;
/// The trunk's (torso and head) collision group.
pub const GROUP_TRUNK: Group = Group::GROUP_5;

/// The sole frames' link names, left then right.
pub const SOLES: [&str; 2] = ["l_sole", "r_sole"];

/// The left foot's outline in its sole frame, m: x from −47 to +110 mm, y from −38 to
/// +50 mm (outer side +y) (NAO_FACTS §5, \[CLIP\]); the right foot is its mirror image.
pub const LEFT_SOLE_OUTLINE: [(f64, f64); 2] = [(-0.047, 0.110), (-0.038, 0.050)];

/// The left foot's FSRs in its sole frame (x, y), m: front-left, front-right, rear-left,
/// rear-right (NAO_FACTS §5, \[ROS33\], from the ankle frame, whose x and y the sole shares).
/// The right foot's are their mirror images (y negated, left and right swapped).
pub const LEFT_FSR: [(f64, f64); 4] =
    [(0.07025, 0.0299), (0.07025, -0.0231), (-0.03025, 0.0299), (-0.02965, -0.0191)];

/// A robot joint's handle in the rapier world.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum JointHandle {
    /// An impulse joint (the default, [`DynamicParams::multibody`](super::DynamicParams::multibody) false).
    Impulse(ImpulseJointHandle),
    /// A multibody joint ([`DynamicParams::multibody`](super::DynamicParams::multibody) true).
    Multibody(MultibodyJointHandle),
}

impl JointHandle {
    /// The joint's data.
    pub fn data<'a>(&self, world: &'a PhysicsWorld) -> Option<&'a GenericJoint> {
        match *self {
            JointHandle::Impulse(h) => world.impulse_joints.get(h).map(|j| &j.data),
            JointHandle::Multibody(h) => {
                let (mb, id) = world.multibody_joints.get(h)?;
                mb.link(id).map(|l| &l.joint.data)
            }
        }
    }
    /// The joint's data, mutably (marks it modified in rapier).
    pub fn data_mut<'a>(&self, world: &'a mut PhysicsWorld) -> Option<&'a mut GenericJoint> {
        match *self {
            JointHandle::Impulse(h) => world.impulse_joints.get_mut(h, true).map(|j| &mut j.data),
            JointHandle::Multibody(h) => {
                let (mb, id) = world.multibody_joints.get_mut(h)?;
                mb.link_mut(id).map(|l| &mut l.joint.data)
            }
        }
    }
}

/// A revolute joint of the robot in the world.
#[derive(Clone, Debug)]
pub(crate) struct JointPart {
    /// The rapier joint.
    pub handle: JointHandle,
    /// Parent and child body indices.
    pub parent: usize,
    pub child: usize,
    /// The joint frame (x along the axis) in the parent's and the child's body frames.
    pub frame1: UnitQuaternion<f64>,
    pub frame2: UnitQuaternion<f64>,
    /// Effort (N·m) and velocity (rad/s) limits, and the angle limits (rad).
    pub effort: f64,
    pub velocity: f64,
    pub limits: (f64, f64),
}

/// A foot's sole collider and its force sensors.
#[derive(Clone, Debug)]
pub(crate) struct SolePart {
    pub collider: ColliderHandle,
    /// The sole frame in the sole collider's frame.
    pub collider_from_sole: Isometry3<f64>,
    /// FSR positions in the sole frame, in [`LEFT_FSR`] order.
    pub fsr: [Vector2<f64>; 4],
}

/// The robot's bodies and joints in a rapier world, and where each model link sits.
#[derive(Clone, Debug)]
pub struct RobotBodies {
    pub(crate) handles: Vec<RigidBodyHandle>,
    /// Per body: the model link whose frame is the body's frame.
    pub(crate) roots: Vec<usize>,
    pub(crate) masses: Vec<f64>,
    /// Per body: its centre of mass in the body frame.
    pub(crate) local_com: Vec<Vector3<f64>>,
    /// Per model link: its body and the body-from-link pose.
    pub(crate) link_body: Vec<(usize, Isometry3<f64>)>,
    /// Per model joint: the revolute joint in the world (None for fixed joints).
    pub(crate) joints: Vec<Option<JointPart>>,
    pub(crate) soles: [SolePart; 2],
    pub(crate) colliders: Vec<ColliderHandle>,
    /// Per collider (in `colliders` order): its model link.
    pub(crate) collider_links: Vec<usize>,
    /// The right hand's thumb, palm and finger colliders.
    pub(crate) hand: HandColliders,
}

impl RobotBodies {
    /// The torso's (the floating base's) body.
    pub fn torso_handle(&self) -> RigidBodyHandle {
        self.handles[0]
    }

    /// Every body of the robot (the torso first).
    pub fn handles(&self) -> &[RigidBodyHandle] {
        &self.handles
    }

    /// Per body (in [`RobotBodies::handles`] order): the model link whose frame is the body's.
    pub fn body_links(&self) -> &[usize] {
        &self.roots
    }

    /// Every collider of the robot.
    pub fn colliders(&self) -> &[ColliderHandle] {
        &self.colliders
    }

    /// Per collider (in [`RobotBodies::colliders`] order): the model link it belongs to.
    pub fn collider_links(&self) -> &[usize] {
        &self.collider_links
    }

    /// The right hand's colliders: thumb and palm on the wrist body, and the fingers
    /// ([`super::hand`]).
    pub fn right_hand(&self) -> &HandColliders {
        &self.hand
    }

    /// The sole colliders, left then right.
    pub fn sole_colliders(&self) -> [ColliderHandle; 2] {
        [self.soles[0].collider, self.soles[1].collider]
    }

    /// The force sensors' positions (x, y in the sole frame, m), left foot then right foot, in
    /// [`DynamicSensors::fsr`](super::DynamicSensors::fsr) order.
    pub fn fsr_positions(&self) -> [[Vector2<f64>; 4]; 2] {
        [self.soles[0].fsr, self.soles[1].fsr]
    }

    /// The rapier joint of model joint `joint`, if it is a revolute joint.
    pub fn joint_handle(&self, joint: usize) -> Option<JointHandle> {
        self.joints.get(joint).and_then(|j| j.as_ref()).map(|j| j.handle)
    }

    /// The robot's total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.masses.iter().sum()
    }

    pub(crate) fn body_pose(
        &self,
        world: &PhysicsWorld,
        body: usize,
    ) -> Result<Isometry3<f64>, DynamicError> {
        world
            .bodies
            .get(self.handles[body])
            .map(|b| to_iso(b.position()))
            .ok_or(DynamicError::Removed("body"))
    }

    /// The room pose of every model link.
    pub fn link_poses(&self, world: &PhysicsWorld) -> Result<Vec<Isometry3<f64>>, DynamicError> {
        let poses =
            (0..self.handles.len()).map(|b| self.body_pose(world, b)).collect::<Result<Vec<_>, _>>()?;
        Ok(self.link_body.iter().map(|(b, body_from_link)| poses[*b] * body_from_link).collect())
    }

    /// The whole body's centre of mass (room, m) and mass (kg).
    pub fn center_of_mass(&self, world: &PhysicsWorld) -> Result<(Point3<f64>, f64), DynamicError> {
        // from the body poses and our mass properties (rapier updates its own at the next step)
        let mut sum = Vector3::zeros();
        for (b, m) in self.masses.iter().enumerate() {
            sum += (self.body_pose(world, b)? * Point3::from(self.local_com[b])).coords * *m;
        }
        let total = self.total_mass();
        Ok((Point3::from(sum / total), total))
    }

    /// Each revolute joint's angle from its two bodies' relative rotation (0 for fixed joints).
    pub fn joint_angles(&self, world: &PhysicsWorld) -> Result<Vec<f64>, DynamicError> {
        let rot = (0..self.handles.len())
            .map(|b| self.body_pose(world, b).map(|p| p.rotation))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(self
            .joints
            .iter()
            .map(|j| match j {
                Some(j) => joint_angle(&rot[j.parent], &j.frame1, &rot[j.child], &j.frame2),
                None => 0.0,
            })
            .collect())
    }
}

/// A revolute joint's angle about its axis (the joint frame's x), from the room rotations of
/// its parent and child bodies and the joint frame in each (`local_frame1`, `local_frame2`),
/// wrapped to (−π, π] as rapier and the encoders read it. The one place the angle is measured
/// ([`RobotBodies::joint_angles`], the motors' limit check).
pub(crate) fn joint_angle(
    room_from_parent: &UnitQuaternion<f64>,
    parent_from_joint: &UnitQuaternion<f64>,
    room_from_child: &UnitQuaternion<f64>,
    child_from_joint: &UnitQuaternion<f64>,
) -> f64 {
    let rel = (room_from_parent * parent_from_joint).inverse() * (room_from_child * child_from_joint);
    let q = rel.quaternion();
    let a = 2.0 * q.i.atan2(q.w);
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}
