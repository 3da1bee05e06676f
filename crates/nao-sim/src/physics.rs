//! Rigid-body contacts with rapier3d: the floor and walls are fixed, the foam cubes dynamic,
//! and the robot's feet and hand (wrist, fingers, thumb) kinematic position-based bodies that
//! follow forward kinematics every step — so feet and hands push cubes through real contacts.
//! rapier's API uses glam (f32); conversions from nalgebra happen here only.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// The physics world of the room.
pub struct Physics {
    world: PhysicsWorld,
    cubes: Vec<RigidBodyHandle>,
    /// (link index, link-from-shape pose, body) of each kinematic robot part.
    parts: Vec<(usize, Isometry3<f64>, RigidBodyHandle)>,
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector.cast::<f32>();
    let q = iso.rotation.coords.cast::<f32>();
    Pose::from_parts(Vector::new(t.x, t.y, t.z), Rotation::from_xyzw(q.x, q.y, q.z, q.w).normalize())
}

fn iso(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let r = p.rotation;
    Isometry3::from_parts(
        nalgebra::Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r.w as f64, r.x as f64, r.y as f64, r.z as f64)),
    )
}

impl Physics {
    /// The room (`half_size`, `wall_height`), cubes of edge `cube_size` (foam: 100 kg/m³,
    /// friction 0.7) at their room poses, and kinematic boxes for the robot parts given as
    /// (link index, link-from-shape pose, half extents).
    pub fn new(half_size: f64, wall_height: f64, dt: f64, cube_size: f64, cubes: &[Isometry3<f64>], parts: &[(usize, Isometry3<f64>, Vector3<f64>)]) -> Self {
        let mut world = PhysicsWorld::default();
        world.integration_parameters.dt = dt as f32;
        // rapier defaults to y-up gravity; the room is z-up
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        let (h, wh) = (half_size as f32, wall_height as f32);
        world.insert(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)), ColliderBuilder::cuboid(h + 0.5, h + 0.5, 0.05).friction(0.7));
        for (x, y, hx, hy) in [(h + 0.05, 0.0, 0.05, h), (-h - 0.05, 0.0, 0.05, h), (0.0, h + 0.05, h, 0.05), (0.0, -h - 0.05, h, 0.05)] {
            world.insert(RigidBodyBuilder::fixed().translation(Vector::new(x, y, wh / 2.0)), ColliderBuilder::cuboid(hx, hy, wh / 2.0));
        }
        let c = (cube_size / 2.0) as f32;
        let cubes = cubes
            .iter()
            .map(|p| world.insert(RigidBodyBuilder::dynamic().pose(pose(p)).ccd_enabled(true), ColliderBuilder::cuboid(c, c, c).density(100.0).friction(0.7)).0)
            .collect();
        let parts = parts
            .iter()
            .map(|(link, shape, half)| {
                let body = RigidBodyBuilder::kinematic_position_based();
                let col = ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32).friction(0.5);
                (*link, *shape, world.insert(body, col).0)
            })
            .collect();
        Self { world, cubes, parts }
    }

    /// Teleports the robot parts to the links' room poses (no velocity): for the start.
    pub fn place(&mut self, link_poses: &[Isometry3<f64>]) {
        for (link, shape, body) in &self.parts {
            if let (Some(lp), Some(b)) = (link_poses.get(*link), self.world.bodies.get_mut(*body)) {
                b.set_position(pose(&(lp * shape)), true);
                b.set_next_kinematic_position(pose(&(lp * shape)));
            }
        }
    }

    /// Places the robot parts (from the links' room poses) and any held cube, then steps.
    pub fn step(&mut self, link_poses: &[Isometry3<f64>], held: Option<(usize, Isometry3<f64>)>) {
        for (link, shape, body) in &self.parts {
            if let (Some(lp), Some(b)) = (link_poses.get(*link), self.world.bodies.get_mut(*body)) {
                b.set_next_kinematic_position(pose(&(lp * shape)));
            }
        }
        for (i, h) in self.cubes.iter().enumerate() {
            let Some(b) = self.world.bodies.get_mut(*h) else { continue };
            match held {
                Some((k, p)) if k == i => {
                    if !b.is_kinematic() {
                        b.set_body_type(RigidBodyType::KinematicPositionBased, true);
                    }
                    b.set_next_kinematic_position(pose(&p));
                }
                _ => {
                    if b.is_kinematic() {
                        b.set_body_type(RigidBodyType::Dynamic, true);
                    }
                }
            }
        }
        self.world.step();
    }

    /// The room pose of cube `i`.
    pub fn cube_pose(&self, i: usize) -> Option<Isometry3<f64>> {
        self.cubes.get(i).and_then(|h| self.world.bodies.get(*h)).map(|b| iso(b.position()))
    }
}
