//! The simulated world: a Nao V3.3 in its room with foam cubes, as a pipeline of stages,
//! implementing nao-control's [`Robot`](nao_control::robot::Robot) trait.
//!
//! One cycle ([`World::step`] runs them every `timing.dt`) is, in order:
//! 1. [`motions`]: the recorded motion's keyframes become joint targets (§5.4–5.6);
//! 2. [`body`]: the joints track their targets (the [`Body`] seam; today the kinematic
//!    idealisation, [`KinematicBody`]);
//! 3. [`gait`]: the walk moves the body and steps its legs (§4.1);
//! 4. [`hazards`]: the joints heat and cool; a bow may end in a fall (§5.7; the kinematic
//!    idealisation only: the rigid-body robot's motors heat in `dynamic::thermal` and it
//!    falls only by physics);
//! 5. contacts ([`crate::physics`], rapier3d): the robot's links push the cubes, a held cube
//!    follows the hand ([`grasp`]);
//! 6. [`cameras`]: at 15 Hz the bottom camera renders the frame the controller sees.
//!
//! Everything random draws from one seeded generator per world; every number is a field of
//! [`SimParams`] (`assets/sim.toml`). The cubes' state has one owner, the physics: read it
//! through [`World::cube_pose`] and [`World::cube_poses`].

pub mod body;
pub mod cameras;
pub mod dynamic_body;
pub mod gait;
pub mod grasp;
pub mod hazards;
mod interventions;
pub mod motions;
pub mod params;
mod robot;
mod temperatures;
mod truth;
mod until_done;
pub mod variation;

pub use body::{encoder_reading, Body, KinematicBody, Tilt};
pub use grasp::GraspCheck;
pub use motions::{bowed, sitting, standing, Posture};
pub use params::{PhysicsMode, SimParams, SimParamsError};
pub use temperatures::Temperatures;
pub use variation::{RobotVariation, VariationParams};

use crate::model::{JointAngles, RobotModel};
use crate::physics::{Materials, Physics};
use crate::render::Room;
use cameras::CameraStream;
use gait::{Gait, LegIndices};
use grasp::Grasp;
use hazards::Hazards;
use motions::Motions;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Cube colours (saturated RGB).
pub fn colour_rgb(name: &str) -> Option<[f32; 3]> {
    Some(match name {
        "blue" => [25.0, 55.0, 190.0],
        "red" => [200.0, 28.0, 32.0],
        "green" => [30.0, 150.0, 45.0],
        "yellow" => [215.0, 190.0, 25.0],
        _ => return None,
    })
}

/// Where a foam cube starts: the set-up of a world (its state then lives in the physics).
#[derive(Clone, Debug)]
pub struct Cube {
    /// Centre in the room, m.
    pub position: Vector3<f64>,
    /// Yaw, rad.
    pub yaw: f64,
    /// RGB.
    pub colour: [f32; 3],
}

/// What a link is to the world: one rule for the contacts and the renderer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinkRole {
    /// A rapier body that pushes cubes.
    pub collides: bool,
    /// Drawn by the cameras.
    pub drawn: bool,
}

/// The role of the link named `name` for the kinematic world's contacts and for the
/// renderer: the fingers are drawn but do not push (the real fingers are under-actuated and
/// spring-loaded: they yield on a cube instead of shoving it; see the README); the head and
/// the torso push but are not drawn (the cameras sit inside). The rigid-body robot
/// (`--physics dynamic`) brings its own colliders, the fingers among them: its compliant
/// finger motor yields by physics (`crate::dynamic::hand`).
pub fn link_role(name: &str) -> LinkRole {
    match name {
        "r_fingers" | "l_fingers" => LinkRole { collides: false, drawn: true },
        "Head" | "torso" => LinkRole { collides: true, drawn: false },
        _ => LinkRole { collides: true, drawn: true },
    }
}

/// Something the simulator observed that a log should show (the MCAP's `/sim/events`).
#[derive(Clone, Debug, PartialEq)]
pub enum SimEvent {
    /// The set of robot links touching a cube changed.
    Contact {
        /// Time, s.
        t: f64,
        /// The cube.
        cube: usize,
        /// The links now touching it (none: the contact ended).
        links: Vec<String>,
        /// The cube's velocity, m/s (room).
        velocity: [f64; 3],
    },
    /// The kinematic hand closed and checked a cube against its catch volume; or, for the
    /// rigid-body robot, a cube became held (`caught`) or was lost by contact (`in_hand` is
    /// then the cube's centre in the `r_gripper` frame at that moment).
    Grasp {
        /// Time, s.
        t: f64,
        /// The check.
        check: GraspCheck,
    },
    /// The robot fell: a bow ended in a fall (kinematic world), or the fall manager
    /// detected one (rigid-body robot).
    Fell {
        /// Time, s.
        t: f64,
        /// The joints' temperature, °C.
        temperature: f64,
    },
}

/// A world that could not be built, or a wait for its robot that failed.
#[derive(Debug, thiserror::Error)]
pub enum WorldError {
    /// A parameter is out of its range.
    #[error("simulator parameters: {0}")]
    Params(#[from] SimParamsError),
    /// The rigid-body robot could not be built.
    #[error("dynamic robot: {0}")]
    Dynamic(#[from] crate::dynamic::DynamicError),
    /// The robot's pose is not on the floor.
    #[error("robot pose: {why}")]
    Robot {
        /// What is wrong.
        why: &'static str,
    },
    /// A joint temperature state that does not fit this world ([`World::set_temperatures`]).
    #[error("temperatures: {why}")]
    Temperatures {
        /// What is wrong.
        why: &'static str,
    },
    /// A cube lies outside the floor or inside the robot.
    #[error("cube {index} at ({x:.3}, {y:.3}): {why}")]
    Cube {
        /// Its index.
        index: usize,
        /// Its centre, m.
        x: f64,
        /// Its centre, m.
        y: f64,
        /// What is wrong.
        why: &'static str,
    },
    /// A wait for the robot's motion ([`World::step_until_done`]) with a timeout that is not
    /// a positive finite time of at most a day.
    #[error("timeout: {why}")]
    Timeout {
        /// What is wrong.
        why: &'static str,
    },
    /// The robot still reported a motion when the wait's timeout ran out.
    #[error("the robot still moves after {after_s:.2} s")]
    StillMoving {
        /// How long the world was stepped, s.
        after_s: f64,
    },
}

/// The simulated robot and room.
pub struct World {
    /// The simulated robot's true kinematics (drawn around the nominal model, [`variation`]).
    pub model: RobotModel,
    /// The nominal model (`assets/nao_v33.urdf`): the robot's own software (sensing, the arm's
    /// inverse kinematics) and the controller compute with it.
    pub nominal: RobotModel,
    /// Parameters.
    pub params: SimParams,
    /// The room.
    pub room: Room,
    rng: ChaCha8Rng,
    t: f64,
    body: Box<dyn Body>,
    motions: Motions,
    gait: Gait,
    hazards: Hazards,
    grasp: Grasp,
    physics: Physics,
    colours: Vec<[f32; 3]>,
    touching: Vec<Vec<usize>>,
    events: Vec<SimEvent>,
    reachable: bool,
    /// The Cartesian hand move under way (`--physics dynamic`, robot.rs).
    hand_path: Option<crate::dynamic::hand_path::HandPath>,
    /// The held-thumb roll of the hand under way (`--physics dynamic`, robot.rs).
    hand_roll: Option<robot::HandRoll>,
    hand_link: usize,
    legs: LegIndices,
    bottom: CameraStream,
    top: CameraStream,
}

impl World {
    /// A world: the robot's Nao frame at `robot_pose` (x, y, θ) in the room, and the cubes.
    /// The robot is drawn around the nominal model within `params.variation`'s spreads
    /// ([`RobotVariation`]); `another_robot` draws its calibration with Table 5.5's spread and
    /// its encoder offsets with σ `body.another_joint_offset_sigma` (§5.8). The robot's body
    /// is `params.physics`'s. Invalid parameters and cubes off the floor are errors.
    pub fn new(
        seed: u64,
        robot_pose: [f64; 3],
        cubes: Vec<Cube>,
        params: SimParams,
        another_robot: bool,
    ) -> Result<Self, WorldError> {
        Self::with_robot_seed(seed, seed, robot_pose, cubes, params, another_robot)
    }

    /// [`World::new`] with the robot drawn from `robot_seed` instead of `seed` (the world's
    /// other random numbers still come from `seed`): one robot for several worlds, as the
    /// trials of one session of §5.7's protocol share it ([`crate::protocol`]).
    pub fn with_robot_seed(
        seed: u64,
        robot_seed: u64,
        robot_pose: [f64; 3],
        cubes: Vec<Cube>,
        params: SimParams,
        another_robot: bool,
    ) -> Result<Self, WorldError> {
        params.validate()?;
        let half = params.room.half_size;
        for (index, c) in cubes.iter().enumerate() {
            let (x, y) = (c.position.x, c.position.y);
            let finite = x.is_finite() && y.is_finite() && c.position.z.is_finite();
            let r = params.cubes.size / 2.0;
            if !finite || x.abs() > half - r || y.abs() > half - r {
                return Err(WorldError::Cube { index, x, y, why: "must lie on the floor, inside the walls" });
            }
            // the standing robot's footprint in its Nao frame (the feet, NAO_FACTS §5: x from
            // −0.047 to 0.110 m, y within ±0.1 m), widened by the cube's half edge
            let (dx, dy) = (x - robot_pose[0], y - robot_pose[1]);
            let (s, c) = robot_pose[2].sin_cos();
            let (fx, fy) = (c * dx + s * dy, -s * dx + c * dy);
            if (-0.047 - r..=0.110 + r).contains(&fx) && fy.abs() <= 0.1 + r {
                return Err(WorldError::Cube { index, x, y, why: "intersects the robot's feet" });
            }
        }
        let margin = 0.12;
        let finite_pose = robot_pose.iter().all(|v| v.is_finite());
        if !finite_pose || robot_pose[0].abs() > half - margin || robot_pose[1].abs() > half - margin {
            return Err(WorldError::Robot {
                why: "the Nao frame must lie on the floor, 0.12 m inside the walls",
            });
        }
        let nominal = RobotModel::nao_v33();
        let rng = ChaCha8Rng::seed_from_u64(seed);
        let another_sigma = params.body.another_joint_offset_sigma;
        let RobotVariation { model, joint_offsets: offsets, bottom_camera: true_camera, top_camera, imu } =
            RobotVariation::draw(&nominal, &params.variation, another_robot, another_sigma, robot_seed);
        let q = standing(&model);
        let room = params.room.clone();
        let poses: Vec<Isometry3<f64>> = cubes
            .iter()
            .map(|c| {
                Isometry3::from_parts(
                    Translation3::from(c.position),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, c.yaw),
                )
            })
            .collect();
        let mut parts = Vec::new();
        let dynamic = params.physics == PhysicsMode::Dynamic;
        for (l, link) in model.links().iter().enumerate() {
            // the rigid-body robot brings its own colliders
            if !dynamic && link_role(&link.name).collides {
                for s in &link.shapes {
                    parts.push((l, s.link_from_shape, s.kind.box_half_extents()));
                }
            }
        }
        let materials = Materials {
            cube_density: params.cubes.density,
            friction: params.cubes.friction,
            // the foam's give is modelled only under the rigid-body robot; the kinematic
            // world's cubes are rigid (its grasp carries the cube kinematically)
            foam: crate::dynamic::foam::FoamParams {
                enabled: params.cubes.foam.enabled && dynamic,
                ..params.cubes.foam
            },
        };
        let mut physics = Physics::new(
            room.half_size,
            room.wall_height,
            params.timing.dt,
            params.cubes.size,
            materials,
            &poses,
            &parts,
        );
        let body: Box<dyn Body> = if dynamic {
            let d = params.dynamic.clone();
            Box::new(dynamic_body::DynamicBody::new(
                &mut physics,
                &model,
                d,
                q,
                offsets,
                imu,
                robot_pose,
                seed,
            )?)
        } else {
            Box::new(KinematicBody::new(q, offsets, robot_pose, params.body.max_joint_speed))
        };
        let mut w = Self {
            legs: gait::leg_indices(&model),
            hand_link: model.link("r_gripper").unwrap_or(0),
            hazards: Hazards::new(&params.hazards),
            nominal,
            touching: vec![Vec::new(); cubes.len()],
            colours: cubes.iter().map(|c| c.colour).collect(),
            model,
            params,
            room,
            rng,
            t: 0.0,
            body,
            motions: Motions::default(),
            gait: Gait::default(),
            grasp: if dynamic { Grasp::by_contact() } else { Grasp::default() },
            physics,
            events: Vec::new(),
            reachable: true,
            hand_path: None,
            hand_roll: None,
            bottom: CameraStream::new(true_camera),
            top: CameraStream::new(top_camera),
        };
        let links = w.links_in_room();
        w.physics.place(&links);
        w.render();
        Ok(w)
    }

    /// The torso's tilt that the kinematic body adds: the walking sway (when `with_sway`)
    /// and the lean on the lifted support arm.
    fn tilt(&self, with_sway: bool) -> Tilt {
        let g = &self.params.gait;
        let sway = if with_sway && self.gait.walking() && self.motions.posture() == Posture::Standing {
            let phase = 2.0 * std::f64::consts::PI * g.step_hz * self.t;
            [g.sway * phase.sin(), g.sway_pitch_share * g.sway * (2.0 * phase).sin()]
        } else {
            [0.0; 2]
        };
        let support = if self.motions.posture() == Posture::Bowed {
            self.params.motions.support_tilt_per_m * self.motions.support_lift()
        } else {
            0.0
        };
        Tilt { sway, support, kneel: self.kneel_weight() }
    }

    fn room_from_torso(&self) -> Isometry3<f64> {
        self.body.room_from_torso(&self.model, &self.tilt(true))
    }

    /// Every link's true pose in the room.
    pub fn links_in_room(&self) -> Vec<Isometry3<f64>> {
        self.body.room_from_links(&self.model, &self.tilt(true))
    }

    /// The true pose of a frame in the room.
    pub fn frame_in_room(&self, name: &str) -> Option<Isometry3<f64>> {
        let l = self.model.link(name).ok()?;
        self.links_in_room().get(l).copied()
    }

    /// Advances the world by `seconds` (cycles of `timing.dt`, frames at the camera rate).
    pub fn step(&mut self, seconds: f64) {
        let n = (seconds / self.params.timing.dt).round().max(1.0) as usize;
        for _ in 0..n {
            self.cycle();
            let due =
                self.bottom.time().is_none_or(|f| self.t - f >= self.params.timing.camera_period - 1e-9);
            if self.params.camera.render_frames && due {
                self.render();
            }
        }
    }

    /// One cycle: the stages in order.
    fn cycle(&mut self) {
        let dt = self.params.timing.dt;
        self.t += dt;
        // 1. recorded motions
        let motion = self.motions.advance(self.t, dt, self.body.targets_mut());
        self.body.displace(motion.slip);
        let kinematic = self.params.physics == PhysicsMode::Kinematic;
        if motion.finished == Some(nao_control::robot::Motion::BowDown) && kinematic {
            self.hazards.after_bow(&self.params.hazards, &mut self.rng);
            if self.hazards.fallen() {
                self.events.push(SimEvent::Fell { t: self.t, temperature: self.hazards.temperature() });
            }
        }
        // 2. the joints track their targets (a Cartesian hand move sets the arm's first)
        self.advance_hand_path();
        self.advance_hand_roll();
        self.body.servo(&self.model, dt);
        // 3. the walk moves the body and steps its legs
        let walk = if self.motions.posture() == Posture::Standing && !self.hazards.fallen() {
            self.gait.advance(self.t, dt, &self.params.gait, &mut self.rng)
        } else {
            None
        };
        let legs = walk.as_ref().and_then(|w| {
            let h = self.params.gait.step_height;
            gait::walking_legs(&self.model, &self.legs, self.body.held_angles(), w, h)
        });
        let standing = self.motions.posture() == Posture::Standing && !self.motions.playing();
        self.body.walk(walk.as_ref(), legs, standing && !self.fall_detected());
        // 4. heat (the kinematic idealisation; the rigid-body robot's motors heat in the physics)
        let bowed = self.motions.posture() == Posture::Bowed;
        if kinematic {
            self.hazards.heat(&self.params.hazards, dt, walk.is_some(), bowed);
        }
        // 5. contacts: the robot's links push cubes; the kinematic hand carries a held cube,
        // the rigid-body hand holds one only by its contacts
        let links = self.links_in_room();
        let held = links.get(self.hand_link).and_then(|hand| self.grasp.held_pose(hand));
        let was_fallen = self.body.fallen_truth();
        self.body.step_physics(&mut self.physics, &links, held);
        if !was_fallen && self.body.fallen_truth() {
            self.events.push(SimEvent::Fell { t: self.t, temperature: self.temperature() });
        }
        self.note_contacts();
        if self.grasp.is_by_contact() {
            let held = self.physics.gripped_cube();
            if let Some((cube, caught)) = self.grasp.observe(held) {
                let hand = self.frame_in_room("r_gripper").unwrap_or_else(Isometry3::identity);
                let centre = self.cube_position(cube).unwrap_or_default();
                let in_hand = (hand.inverse() * nalgebra::Point3::from(centre)).coords;
                let check = GraspCheck { cube, in_hand, caught };
                self.events.push(SimEvent::Grasp { t: self.t, check });
            }
        }
    }

    /// Puts a table (a fixed box, centred at `centre` with half extents `half`, m) into the
    /// room, as the thesis's first grasping set-up (§3.5: Nao next to a table); cubes placed on
    /// it rest there. `None` for a non-finite or non-positive size.
    pub fn add_table(&mut self, centre: Vector3<f64>, half: Vector3<f64>) -> Option<()> {
        self.physics.add_table(centre, half).map(|_| ())
    }

    /// What cube `i` touches after the last cycle (the rigid-body robot only): the hand's
    /// thumb or palm, its fingers, a fixed body, and the fingers' squeeze, N.
    pub fn cube_grip(&self, i: usize) -> Option<crate::dynamic::hand::Grip> {
        self.physics.grip(i)
    }

    fn note_contacts(&mut self) {
        for i in 0..self.cube_count() {
            let touching = self.physics.links_touching(i);
            if touching != self.touching[i] {
                let links = touching.iter().map(|&l| self.model.links()[l].name.clone()).collect();
                let v = self.physics.cube_velocity(i).unwrap_or_default();
                self.events.push(SimEvent::Contact { t: self.t, cube: i, links, velocity: v.into() });
                self.touching[i] = touching;
            }
        }
    }

    /// Sensed joint angles (with encoder noise and bias), advancing the world's generator.
    pub fn read_encoders(&mut self) -> JointAngles {
        let sigma = self.params.body.encoder_sigma;
        encoder_reading(self.body.joint_angles(), self.body.encoder_offsets(), sigma, &mut self.rng)
    }
}
