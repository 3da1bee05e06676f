//! Rigid-body contacts with rapier3d: the floor and the walls are fixed bodies, the foam cubes
//! dynamic ones. In the kinematic world the robot's links (the world chooses which: all with a
//! collision shape but the fingers) are kinematic position-based bodies that follow forward
//! kinematics of the animated body every step — so a swinging foot or a lowering hand pushes a
//! cube through real contacts, and "Nao pushed the cube away" happens by itself; a held cube
//! is carried kinematically by the hand and falls as a dynamic body when released (the
//! documented idealisation). The rigid-body robot ([`crate::dynamic`]) brings its own
//! colliders into this world ([`Physics::set_robot`]): there a cube is held only by the
//! contacts of its thumb and fingers ([`Physics::grip`], [`crate::dynamic::hand`]).
//!
//! rapier's API is f32 glam (`Pose`, `Vector`); the conversions from nalgebra's f64 poses
//! happen only here.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use crate::dynamic::hand::{grip, Grip, HandColliders};

/// Material of the foam cubes and of the robot's parts (`[cubes]` in `assets/sim.toml`).
///
/// The cubes are rigid boxes that give like foam under the rigid-body robot's contacts (the
/// dynamic world steps with [`crate::dynamic::foam::FoamContacts`]; the kinematic world
/// without, so there they stay rigid), and they do not bounce (restitution 0, rapier's
/// default: foam absorbs an impact).
#[derive(Clone, Copy, Debug)]
pub struct Materials {
    /// Foam density, kg/m³ (ours: 100, a stiff packing foam such as polyethylene or EVA
    /// craft foam, 30–150 kg/m³: a 5 cm cube weighs 12.5 g, 0.12 N).
    pub cube_density: f64,
    /// Cube–floor and cube–robot Coulomb friction (ours: 0.7, foam on a carpet-like floor;
    /// foam on plastic lies in the same range; rapier averages the two colliders' values).
    pub friction: f64,
    /// The foam's give ([`crate::dynamic::foam`]), carried by the cubes' colliders.
    pub foam: crate::dynamic::foam::FoamParams,
}

impl Default for Materials {
    fn default() -> Self {
        Self { cube_density: 100.0, friction: 0.7, foam: crate::dynamic::foam::FoamParams::default() }
    }
}

/// One kinematic robot part: the link it belongs to, the link-from-box pose and the body.
struct Part {
    link: usize,
    link_from_box: Isometry3<f64>,
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// The colliders of a rigid-body robot living in the room's world.
#[derive(Clone, Debug, Default)]
struct RobotColliders {
    /// Each collider and its model link.
    links: Vec<(ColliderHandle, usize)>,
    /// The right hand's.
    hand: HandColliders,
    /// What the hand touched over the last robot cycle, per cube collider.
    grips: Vec<(ColliderHandle, Grip)>,
}

/// The physics of the room: rapier's world, the cubes and the robot's kinematic parts.
pub struct Physics {
    world: PhysicsWorld,
    cubes: Vec<(RigidBodyHandle, ColliderHandle)>,
    parts: Vec<Part>,
    robot: RobotColliders,
    friction: f64,
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector.cast::<f32>();
    let q = iso.rotation.coords.cast::<f32>();
    Pose::from_parts(Vector::new(t.x, t.y, t.z), Rotation::from_xyzw(q.x, q.y, q.z, q.w).normalize())
}

fn to_iso(p: &Pose) -> Isometry3<f64> {
    let (t, r) = (p.translation, p.rotation);
    Isometry3::from_parts(
        Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        UnitQuaternion::from_quaternion(Quaternion::new(r.w as f64, r.x as f64, r.y as f64, r.z as f64)),
    )
}

impl Physics {
    /// The room (`half_size`, `wall_height`, m), stepping at `dt` s with gravity along the
    /// room's −z; cubes of edge `cube_size` at their room poses; kinematic boxes for the
    /// robot's parts given as (link index, link-from-box pose, half extents).
    pub fn new(
        half_size: f64,
        wall_height: f64,
        dt: f64,
        cube_size: f64,
        materials: Materials,
        cubes: &[Isometry3<f64>],
        parts: &[(usize, Isometry3<f64>, Vector3<f64>)],
    ) -> Self {
        let mut world = PhysicsWorld::default();
        world.integration_parameters.dt = dt as f32;
        // rapier's default gravity is along −y; the room is z-up
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        let (h, wh, mu) = (half_size as f32, wall_height as f32, materials.friction as f32);
        // the floor: a slab whose top face is z = 0, wider than the room
        world.insert(
            RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)),
            ColliderBuilder::cuboid(h + 0.5, h + 0.5, 0.05).friction(mu),
        );
        // four walls, 10 cm thick, outside the square
        for (x, y, hx, hy) in [
            (h + 0.05, 0.0, 0.05, h + 0.1),
            (-h - 0.05, 0.0, 0.05, h + 0.1),
            (0.0, h + 0.05, h + 0.1, 0.05),
            (0.0, -h - 0.05, h + 0.1, 0.05),
        ] {
            world.insert(
                RigidBodyBuilder::fixed().translation(Vector::new(x, y, wh / 2.0)),
                ColliderBuilder::cuboid(hx, hy, wh / 2.0).friction(mu),
            );
        }
        let c = (cube_size / 2.0) as f32;
        let cubes = cubes
            .iter()
            .map(|p| {
                // never asleep: a kinematic part moving into a sleeping cube would not wake it
                let body = RigidBodyBuilder::dynamic().pose(to_pose(p)).ccd_enabled(true).can_sleep(false);
                world.insert(
                    body,
                    crate::dynamic::foam::foam_collider(
                        ColliderBuilder::cuboid(c, c, c).density(materials.cube_density as f32).friction(mu),
                        &materials.foam,
                    ),
                )
            })
            .collect();
        let parts = parts
            .iter()
            .map(|(link, link_from_box, half)| {
                let collider =
                    ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32).friction(mu);
                let (body, collider) = world.insert(RigidBodyBuilder::kinematic_position_based(), collider);
                Part { link: *link, link_from_box: *link_from_box, body, collider }
            })
            .collect();
        Self { world, cubes, parts, robot: RobotColliders::default(), friction: materials.friction }
    }

    /// Registers a rigid-body robot's colliders (each with its model link, for
    /// [`Physics::links_touching`]) and its right hand's (for [`Physics::grip`]).
    pub fn set_robot(&mut self, colliders: &[ColliderHandle], links: &[usize], hand: HandColliders) {
        self.robot = RobotColliders {
            links: colliders.iter().copied().zip(links.iter().copied()).collect(),
            hand,
            grips: Vec::new(),
        };
    }

    /// Sets what the rigid-body robot's hand touched over its last cycle (its
    /// [`crate::dynamic::hand::CycleGrips::grips`]), for [`Physics::grip`].
    pub fn set_cycle_grips(&mut self, grips: &[(ColliderHandle, Grip)]) {
        self.robot.grips.clear();
        self.robot.grips.extend_from_slice(grips);
    }

    /// Adds a fixed box (a table, as in the thesis's first grasping set-up, §3.5) centred at
    /// `centre` with half extents `half`, m, with the cubes' friction. `None` for a
    /// non-finite or non-positive size.
    pub fn add_table(&mut self, centre: Vector3<f64>, half: Vector3<f64>) -> Option<ColliderHandle> {
        let ok = centre.iter().all(|v| v.is_finite()) && half.iter().all(|v| v.is_finite() && *v > 0.0);
        if !ok {
            return None;
        }
        let body = RigidBodyBuilder::fixed().translation(Vector::new(
            centre.x as f32,
            centre.y as f32,
            centre.z as f32,
        ));
        let collider = ColliderBuilder::cuboid(half.x as f32, half.y as f32, half.z as f32)
            .friction(self.friction as f32);
        Some(self.world.insert(body, collider).1)
    }

    /// What cube `i` touched over the robot's last cycle: the right hand's thumb or palm, its
    /// fingers, a fixed body, and the fingers' squeeze ([`crate::dynamic::hand::CycleGrips`],
    /// set by [`Physics::set_cycle_grips`]; for a cube the hand did not touch in the cycle,
    /// what touches it after the last step, [`grip`]). `None` without a rigid-body robot or for a cube
    /// that does not exist.
    pub fn grip(&self, i: usize) -> Option<Grip> {
        if self.robot.hand.fingers.is_empty() {
            return None;
        }
        let (_, collider) = self.cubes.get(i)?;
        // a cube the hand did not touch in the cycle: what touches it after the last step
        let g = self.robot.grips.iter().find(|(c, _)| c == collider).map(|(_, g)| *g);
        Some(g.unwrap_or_else(|| grip(&self.world, &self.robot.hand, *collider)))
    }

    /// The first cube the rigid-body robot's right hand holds by contact ([`Grip::holds`]).
    pub fn gripped_cube(&self) -> Option<usize> {
        (0..self.cubes.len()).find(|&i| self.grip(i).is_some_and(|g| g.holds()))
    }

    /// Moves the robot's parts to the links' room poses at once, without sweeping through
    /// what lies between (the start of a run).
    pub fn place(&mut self, room_from_link: &[Isometry3<f64>]) {
        for part in &self.parts {
            if let (Some(lp), Some(b)) = (room_from_link.get(part.link), self.world.bodies.get_mut(part.body))
            {
                let pose = to_pose(&(lp * part.link_from_box));
                b.set_position(pose, true);
                b.set_next_kinematic_position(pose);
            }
        }
    }

    /// One step: the robot's parts move to the links' room poses (their velocity is that
    /// motion over the step, so they push what they meet), a held cube `(index, room pose)`
    /// is carried kinematically, every other cube is dynamic.
    pub fn step(&mut self, room_from_link: &[Isometry3<f64>], held: Option<(usize, Isometry3<f64>)>) {
        for part in &self.parts {
            if let (Some(lp), Some(b)) = (room_from_link.get(part.link), self.world.bodies.get_mut(part.body))
            {
                b.set_next_kinematic_position(to_pose(&(lp * part.link_from_box)));
            }
        }
        for (i, (handle, _)) in self.cubes.iter().enumerate() {
            let Some(b) = self.world.bodies.get_mut(*handle) else { continue };
            match held {
                Some((k, pose)) if k == i => {
                    if !b.is_kinematic() {
                        b.set_body_type(RigidBodyType::KinematicPositionBased, true);
                    }
                    b.set_next_kinematic_position(to_pose(&pose));
                }
                _ => {
                    if b.is_kinematic() {
                        b.set_body_type(RigidBodyType::Dynamic, true);
                        b.set_linvel(Vector::ZERO, true);
                        b.set_angvel(Vector::ZERO, true);
                    }
                }
            }
        }
        self.world.step();
    }

    /// The room pose of cube `i`, if it exists.
    pub fn cube_pose(&self, i: usize) -> Option<Isometry3<f64>> {
        self.cubes.get(i).and_then(|(h, _)| self.world.bodies.get(*h)).map(|b| to_iso(b.position()))
    }

    /// The room velocity of cube `i` (m/s), if it exists.
    pub fn cube_velocity(&self, i: usize) -> Option<Vector3<f64>> {
        self.cubes.get(i).and_then(|(h, _)| self.world.bodies.get(*h)).map(|b| {
            let v = b.linvel();
            Vector3::new(v.x as f64, v.y as f64, v.z as f64)
        })
    }

    /// The links of the robot parts (or of the rigid-body robot's colliders) in contact with
    /// cube `i` after the last step (each link once, in contact order).
    pub fn links_touching(&self, i: usize) -> Vec<usize> {
        let Some((_, cube)) = self.cubes.get(i) else { return Vec::new() };
        let mut links = Vec::new();
        for pair in self.world.contact_pairs_with(*cube).filter(|p| p.has_any_active_contact()) {
            let other = if pair.collider1 == *cube { pair.collider2 } else { pair.collider1 };
            let link = self.parts.iter().find(|p| p.collider == other).map(|p| p.link);
            let link = link.or_else(|| self.robot.links.iter().find(|(c, _)| *c == other).map(|(_, l)| *l));
            if let Some(link) = link {
                if !links.contains(&link) {
                    links.push(link);
                }
            }
        }
        links
    }

    /// The rigid-body robot's colliders, each with its model link (empty for the kinematic
    /// world's robot): for analysis of contacts and collider pairs.
    pub fn robot_collider_links(&self) -> &[(ColliderHandle, usize)] {
        &self.robot.links
    }

    /// The rapier world (for a rigid-body robot that lives in it).
    pub fn world(&self) -> &PhysicsWorld {
        &self.world
    }

    /// The rapier world, to step or to add bodies to.
    pub fn world_mut(&mut self) -> &mut PhysicsWorld {
        &mut self.world
    }

    /// Number of cubes.
    pub fn cube_count(&self) -> usize {
        self.cubes.len()
    }
}
