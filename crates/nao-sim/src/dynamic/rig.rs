//! The table rig of the dynamic hand (the thesis's first set-up, a cube on a table, §3.5):
//! the standing rigid-body robot holds its right arm straight forward, palm down; a table (a
//! fixed box) carries a cube placed at a chosen point of the open hand's `r_gripper` frame;
//! the hand can close, the arm move the thumb tip (palm down, inverse kinematics) or turn a
//! joint, and the table be taken away. Shared by `tests/dynamic_grasp.rs` and
//! `examples/hand_rig.rs`. Everything happens in the physics: the rig only sets motor targets.

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::*;

use super::foam::{self, FoamParams};
use super::hand::Grip;
use super::{room_world, DynamicError, DynamicNao, DynamicParams};
use crate::model::{ModelError, RobotModel, RIGHT_ARM};
use crate::world::standing;

/// A rig error: the robot's or the model's (a joint or link name, an unreachable target).
#[derive(Debug, Clone, thiserror::Error)]
pub enum RigError {
    /// The rigid-body robot refused.
    #[error(transparent)]
    Dynamic(#[from] DynamicError),
    /// The model refused (an unknown name, an inverse kinematics failure).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The cube's material on the rig (as `[cubes]` of `assets/sim.toml`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigCube {
    /// Edge, m.
    pub size: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Coulomb friction.
    pub friction: f64,
    /// The foam's give.
    pub foam: FoamParams,
}

impl RigCube {
    /// The experiment's cube (`[cubes]` defaults) with edge `size` m.
    pub fn foam(size: f64) -> Self {
        let c = crate::world::params::CubeParams::default();
        Self { size, density: c.density, friction: c.friction, foam: c.foam }
    }
}

/// The robot, its world, the table and the cube.
pub struct TableRig {
    /// The robot's model.
    pub model: RobotModel,
    /// The physics world (robot, floor, table, cube).
    pub world: PhysicsWorld,
    /// The rigid-body robot.
    pub nao: DynamicNao,
    /// The joint targets, indexed like the model's joints.
    pub q: Vec<f64>,
    /// The table's body.
    pub table: RigidBodyHandle,
    /// The cube's body.
    pub cube: RigidBodyHandle,
    /// The cube's collider.
    pub collider: ColliderHandle,
    /// The cube's position after settling on the table, m (room frame).
    pub start: Vector3<f64>,
    /// The open hand's `r_gripper` pose when the cube was placed (room frame).
    pub room_from_gripper: Isometry3<f64>,
}

impl TableRig {
    /// The robot with its arm forward, hand open (robot parameters `params`); after 1.5 s a
    /// table and the cube `cube` centred at `in_gripper` (m, the open hand's `r_gripper`
    /// frame); 0.3 s to settle.
    pub fn new(in_gripper: [f64; 3], cube: RigCube, params: DynamicParams) -> Result<Self, RigError> {
        let model = RobotModel::nao_v33();
        let mut q = standing(&model);
        for (n, v) in [
            ("RShoulderPitch", 0.0),
            ("RShoulderRoll", 0.0),
            ("RElbowYaw", 0.0),
            ("RElbowRoll", 0.05),
            ("RWristYaw", 0.0),
            ("RHand", 1.0),
        ] {
            q[model.joint(n)?] = v;
        }
        let mut world = room_world(&params, 1.0)?;
        let mut nao = DynamicNao::insert(&mut world, &model, params, &q, &Isometry3::identity(), 3)?;
        nao.set_targets(&q)?;
        for _ in 0..150 {
            nao.cycle(&mut world)?;
        }
        let g = nao.link_poses(&world)?[model.link("r_gripper")?];
        let c = g * Point3::from(Vector3::from(in_gripper));
        let h = cube.size / 2.0;
        let top = (c.z - h) as f32;
        let (table, _) = world.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(c.x as f32, c.y as f32, top / 2.0)),
            ColliderBuilder::cuboid(0.07, 0.07, top / 2.0).friction(0.7),
        );
        let (body, collider) = world.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(c.x as f32, c.y as f32, c.z as f32))
                .can_sleep(false),
            foam::foam_collider(
                ColliderBuilder::cuboid(h as f32, h as f32, h as f32)
                    .density(cube.density as f32)
                    .friction(cube.friction as f32),
                &cube.foam,
            ),
        );
        let mut rig = Self {
            model,
            world,
            nao,
            q,
            table,
            cube: body,
            collider,
            start: Vector3::zeros(),
            room_from_gripper: g,
        };
        rig.run(0.3)?;
        rig.start = rig.cube_position();
        Ok(rig)
    }

    /// Runs the robot's cycles for `seconds`.
    pub fn run(&mut self, seconds: f64) -> Result<(), RigError> {
        for _ in 0..(seconds / 0.01).round() as usize {
            self.nao.cycle(&mut self.world)?;
        }
        Ok(())
    }

    /// The cube's centre, m (room frame).
    pub fn cube_position(&self) -> Vector3<f64> {
        let t = self.world.bodies[self.cube].translation();
        Vector3::new(t.x as f64, t.y as f64, t.z as f64)
    }

    /// The cube's speed, m/s.
    pub fn cube_speed(&self) -> f64 {
        self.world.bodies[self.cube].linvel().length() as f64
    }

    /// The cube's rise above its place on the table, m.
    pub fn rise(&self) -> f64 {
        self.cube_position().z - self.start.z
    }

    /// What the cube touched over the last robot cycle ([`super::hand::CycleGrips`]).
    pub fn grip(&self) -> Grip {
        self.nao.cycle_grips().grip(&self.world, self.nao.bodies().right_hand(), self.collider)
    }

    /// The deepest foam indentation of the cube by a finger, thumb or palm collider, m.
    pub fn indentation(&self) -> f64 {
        let hand = self.nao.bodies().right_hand();
        hand.fingers
            .iter()
            .chain(&hand.wrist)
            .map(|&c| foam::indentation(&self.world, self.collider, c))
            .fold(0.0, f64::max)
    }

    /// The measured `RHand` angle (0 closed, 1 open).
    pub fn hand_angle(&self) -> Result<f64, RigError> {
        Ok(self.nao.joint_angles(&self.world)?[self.model.joint("RHand")?])
    }

    /// Closes the hand (`RHand` target 0) for 1 s; returns the cube's largest speed meanwhile.
    pub fn close(&mut self) -> Result<f64, RigError> {
        self.q[self.model.joint("RHand")?] = 0.0;
        self.nao.set_targets(&self.q)?;
        let mut fastest: f64 = 0.0;
        for _ in 0..100 {
            self.nao.cycle(&mut self.world)?;
            fastest = fastest.max(self.cube_speed());
        }
        Ok(fastest)
    }

    /// Turns joint `name` by `by` rad over 1 s, then waits 1 s.
    pub fn turn(&mut self, name: &str, by: f64) -> Result<(), RigError> {
        let i = self.model.joint(name)?;
        let from = self.q[i];
        for k in 0..200 {
            self.q[i] = from + by * ((k + 1) as f64 / 100.0).min(1.0);
            self.nao.set_targets(&self.q)?;
            self.nao.cycle(&mut self.world)?;
        }
        Ok(())
    }

    /// Moves the thumb tip by `shift` (m, torso frame) over `seconds` s (a smooth cosine
    /// profile), palm down, then holds for as long again.
    pub fn move_thumb(&mut self, shift: Vector3<f64>, seconds: f64) -> Result<(), RigError> {
        let fk = self.model.forward(&self.q);
        let tip = fk[self.model.link("r_thumb_tip")?].translation.vector;
        let goal = self.model.ik_right_thumb_oriented(tip + shift, Some(Vector3::z()), &self.q)?;
        let from = self.q.clone();
        let n = (seconds / 0.01).round().max(1.0) as usize;
        for k in 0..2 * n {
            let s = 0.5 - 0.5 * (std::f64::consts::PI * ((k + 1) as f64 / n as f64).min(1.0)).cos();
            for name in RIGHT_ARM {
                let i = self.model.joint(name)?;
                self.q[i] = from[i] + s * (goal[i] - from[i]);
            }
            self.nao.set_targets(&self.q)?;
            self.nao.cycle(&mut self.world)?;
        }
        Ok(())
    }

    /// Takes the table away (the cube then rests on the hand, or falls).
    pub fn remove_table(&mut self) {
        self.world.remove_body(self.table);
    }
}
