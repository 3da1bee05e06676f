//! The Nao as a rapier rigid-body robot driven by its motors (issue 12, step 1).
//!
//! [`DynamicNao::insert`] builds the robot inside a rapier [`PhysicsWorld`] it is handed, so
//! the robot, the floor, the walls and the cubes share one world and collide; the owner of the
//! world calls [`DynamicNao::cycle`] once per 10 ms robot cycle, which runs the physics
//! substeps (the world's other bodies step with it) and then reads the sensors.
//!
//! - **Bodies** ([`body`]): every link with mass or a collision shape is a dynamic body with
//!   the URDF's mass, centre of mass and inertia; links on fixed joints (frames, the thumbs)
//!   are merged into their parent body (parallel-axis theorem); the torso is a floating base.
//!   Cylinders become capsules of the same length (smoother contacts, cheaper); each foot's
//!   bottom is a thin sole box with the foot's real outline (NAO_FACTS §5), the only collider
//!   the foot force sensors read. Self-collision only where it matters (collision groups): the
//!   arms against the legs and the trunk, and one leg against the other. 27 bodies, 26 joints.
//! - **Joints**: revolute joints are *impulse* joints; the physics step, the solver iterations
//!   and what they cost, with the measured history that chose them, are in [`solver`].
//! - **Motors** ([`motors`]): one position motor per joint (`MotorModel::ForceBased`, gains
//!   [`DynamicParams::kp`], [`DynamicParams::kd`]), torque limited to the URDF effort times the
//!   joint's stiffness (NAOqi `setStiffnesses`), setpoints rate-limited to the joint's velocity
//!   limit, joint limits as rapier limits (handed to rapier only near a limit: the same physics
//!   with fewer rows). A mimic joint (RHipYawPitch) takes its master's
//!   target: the two HipYawPitch joints share one motor on the real robot. Here each has its
//!   own motor with the full effort (so the pair can exert twice the real torque), and the
//!   URDF's efforts are the file's (1.5 N·m for the head and arm joints, where NAO_FACTS §2.2
//!   gives 1.329–1.7835). No joint friction or backlash yet.
//! - **Heat** ([`thermal`], §5.7): every motor heats with the square of the torque it
//!   applies and cools towards the room (a winding and a housing per motor, rated by the
//!   V3.3's maxon motors' nominal torques and a maxon motor's thermal data); NAOqi's thermal
//!   protection derates a hot motor's torque limit, so a hot robot sags and falls by physics. The temperatures are in [`DynamicSensors`].
//! - **Sensors** ([`sensors`]): encoders, inertial unit and foot force sensors read from the
//!   physics each cycle; ground truth (link poses, centre of mass) separately.
//! - **Fall manager**: torso tilt from the inertial unit beyond
//!   [`DynamicParams::fall_tilt`] latches [`DynamicNao::fallen`].
//!
//!
//! Known limits (measured): single support is not reached open-loop (the ignored probe in
//! `tests/dynamic/` documents why: in double support the unloaded leg keeps pressing, and
//! the stance foot tips onto its edge); rapier's motor is softer than kp under a sustained
//! load (see [`DynamicParams::kp`]); the soles sink 1.9 mm into the floor with rapier's
//! default contact softness (0.12 mm with 240 Hz static contacts, `dyn_probe` argument 12).
//!
//! rapier's API is f32 glam; conversions to nalgebra's f64 happen in `convert` only.

pub mod body;
mod convert;
mod error;
pub mod foam;
pub mod hand;
pub mod hand_path;
pub mod motion;
pub mod motors;
mod params;
pub mod rig;
pub mod sensors;
pub mod solver;
pub mod support;
pub mod thermal;
pub mod walker;

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::prelude::*;

use crate::model::RobotModel;
pub use body::{JointHandle, RobotBodies};
pub(crate) use convert::{from_vec, to_iso, to_pose, to_vec};
pub use error::DynamicError;
pub use params::{DynamicParams, PhaseSolverParams};
pub use sensors::{DynamicSensors, FootFsr};
pub use solver::{configure, room_world};
pub use thermal::{HeatTorque, MotorHeat, ThermalNode, ThermalParams};

/// The dynamic Nao: its bodies and joints in a rapier world, its motors and its sensors.
///
/// ```no_run
/// use nao_sim::{dynamic::{room_world, DynamicNao, DynamicParams}, model::RobotModel, world::standing};
/// let model = RobotModel::nao_v33();
/// let params = DynamicParams::default();
/// let mut world = room_world(&params, 1.0).unwrap();
/// let q = standing(&model);
/// let mut nao = DynamicNao::insert(&mut world, &model, params, &q, &nalgebra::Isometry3::identity(), 7).unwrap();
/// nao.set_targets(&q).unwrap();
/// for _ in 0..100 {
///     nao.cycle(&mut world).unwrap(); // 10 ms
/// }
/// let torso = nao.torso_pose(&world).unwrap();
/// ```
pub struct DynamicNao {
    params: DynamicParams,
    bodies: RobotBodies,
    motors: motors::Motors,
    sensors: sensors::SensorState,
    fallen: bool,
    fall_manager: bool,
    /// The right hand's joint, and whether its target is closed (contact recycling off).
    hand_joint: Option<usize>,
    hand_closed: bool,
    /// What the right hand touches over the cycle (the holding rule, [`hand`]).
    grips: hand::CycleGrips,
    /// Whether the phase solver's cheap setting is in force ([`PhaseSolverParams`]).
    cheap: bool,
    /// Cycles run at the accurate and at the cheap setting.
    solver_cycles: [u64; 2],
}

impl DynamicNao {
    /// Builds the robot in `world` at joint angles `q` (indexed like the model's joints),
    /// standing on the floor z = 0 at `room_from_nao` (the Nao frame on the floor: x, y and
    /// yaw; its z and tilt are ignored), motors holding `q` at full stiffness. Sets the world's
    /// gravity, step and iterations from `params` ([`configure`]). `seed` seeds the sensors'
    /// noise.
    pub fn insert(
        world: &mut PhysicsWorld,
        model: &RobotModel,
        params: DynamicParams,
        q: &[f64],
        room_from_nao: &Isometry3<f64>,
        seed: u64,
    ) -> Result<Self, DynamicError> {
        params.validate()?;
        configure(world, &params);
        if q.len() != model.joints().len() {
            return Err(DynamicError::Length {
                what: "joint angles",
                expected: model.joints().len(),
                got: q.len(),
            });
        }
        if !q.iter().all(|v| v.is_finite()) || !room_from_nao.translation.vector.iter().all(|v| v.is_finite())
        {
            return Err(DynamicError::NonFinite("initial pose"));
        }
        let bodies = body::build(world, model, &params, q, room_from_nao)?;
        let mut motors = motors::Motors::new(model, &bodies, q, &params.thermal);
        // the hand's fingers sit behind a soft series spring, not the arm's stiff motor
        if let Ok(k) = model.joint(hand::HAND_JOINT) {
            let h = &params.hand;
            let gains =
                motors::Gains { kp: h.kp, kd: h.kd, preload: h.preload, open_preload: h.open_preload };
            motors.set_gains(k, gains)?;
        }
        let sensors = sensors::SensorState::new(&bodies, seed);
        let hand_joint = model.joint(hand::HAND_JOINT).ok();
        let hand_closed = hand_joint.and_then(|k| q.get(k)).is_some_and(|v| *v < 0.5);
        let mut nao = Self {
            params,
            bodies,
            motors,
            sensors,
            fallen: false,
            fall_manager: true,
            hand_joint,
            hand_closed,
            grips: hand::CycleGrips::default(),
            cheap: false,
            solver_cycles: [0; 2],
        };
        nao.read_sensors(world)?;
        Ok(nao)
    }

    /// The parameters.
    pub fn params(&self) -> &DynamicParams {
        &self.params
    }

    /// The bodies and joints in the world (handles, link placement).
    pub fn bodies(&self) -> &RobotBodies {
        &self.bodies
    }

    /// Sets every joint's target angle (rad, indexed like the model's joints; fixed joints and
    /// mimic joints are ignored: a mimic joint follows its master's target). The motors move
    /// their setpoints towards the targets at the joints' velocity limits.
    pub fn set_targets(&mut self, q: &[f64]) -> Result<(), DynamicError> {
        self.motors.set_targets(q)?;
        self.hand_closed = self.hand_joint.and_then(|k| q.get(k)).is_some_and(|v| *v < 0.5);
        Ok(())
    }

    /// Sets the stiffness (0..1, NAOqi `setStiffnesses`: the fraction of the motor's torque
    /// limit) of the joint with model index `joint`.
    pub fn set_stiffness(&mut self, joint: usize, stiffness: f64) -> Result<(), DynamicError> {
        self.motors.set_stiffness(joint, stiffness)
    }

    /// Sets every joint's stiffness (0..1).
    pub fn set_all_stiffness(&mut self, stiffness: f64) -> Result<(), DynamicError> {
        self.motors.set_all_stiffness(stiffness)
    }

    /// Every motor's sensed temperature ([`ThermalParams::sensed_node`]), °C, indexed like the
    /// model's joints (0 for joints without a motor). Also in [`DynamicSensors::temperatures`],
    /// as the robot reports them.
    pub fn temperatures(&self) -> Vec<f64> {
        self.motors.temperatures()
    }

    /// Every motor's winding and housing temperatures, °C, each indexed like the model's joints
    /// (0 for joints without a motor): the thermal state ([`thermal::nodes`]).
    pub fn motor_heat(&self) -> (Vec<f64>, Vec<f64>) {
        self.motors.heats()
    }

    /// Sets the winding and housing temperatures (°C) of the motor of model joint `joint`.
    pub fn set_motor_heat(&mut self, joint: usize, heat: MotorHeat) -> Result<(), DynamicError> {
        self.motors.set_heat(Some(joint), heat, &self.params.thermal)
    }

    /// The hottest motor's sensed temperature, °C (§5.7's "maximal joint temperature").
    pub fn max_temperature(&self) -> f64 {
        self.motors.max_temperature()
    }

    /// Sets the temperature (°C) of the motor of model joint `joint`, winding and housing (a
    /// robot that has worked before and rested); its torque limit is derated at once.
    pub fn set_temperature(&mut self, joint: usize, temperature: f64) -> Result<(), DynamicError> {
        self.motors.set_temperature(Some(joint), temperature, &self.params.thermal)
    }

    /// Sets every motor's temperature, winding and housing, °C.
    pub fn set_all_temperatures(&mut self, temperature: f64) -> Result<(), DynamicError> {
        self.motors.set_temperature(None, temperature, &self.params.thermal)
    }

    /// The torque each motor's controller commanded over the last cycle (what heats it), N·m,
    /// indexed like the model's joints (0 for joints without a motor).
    pub fn motor_torques(&self) -> Vec<f64> {
        self.motors.torques()
    }

    /// The torque each motor's constraint row applied in the world's last solver substep (its
    /// impulse over the substep, [`DynamicNao::dt`] over the world's solver iterations), N·m,
    /// indexed like the model's joints (0 for joints without a motor): what the physics
    /// applied, against the controller's commanded [`DynamicNao::motor_torques`].
    pub fn applied_motor_torques(&self, world: &PhysicsWorld) -> Vec<f64> {
        self.motors.applied_torques(world, self.substep(world))
    }

    /// Whether a joint's angle limit is handed to rapier only while the joint is near it
    /// (default on: the same physics with fewer constraint rows, see [`motors`]); off hands
    /// every limit to rapier at every step (for measurements and the equivalence test).
    pub fn set_limit_pruning(&mut self, on: bool) {
        self.motors.set_limit_pruning(on);
    }

    /// The current motor setpoints (rate-limited targets), indexed like the model's joints.
    pub fn setpoints(&self) -> Vec<f64> {
        self.motors.setpoints()
    }

    /// One 10 ms robot cycle: [`DynamicNao::substeps`] physics steps of the whole world,
    /// the motors' setpoints advanced before each, then the sensors read and the fall manager
    /// updated. The world steps with the foam cubes' contact hook ([`foam::FoamContacts`]).
    /// The same as [`DynamicNao::before_step`], `world.step_with_events(&self.contact_hooks(),
    /// &())` and [`DynamicNao::after_step`] for each substep, then [`DynamicNao::end_cycle`],
    /// for an owner that needs its own work between the substeps.
    pub fn cycle(&mut self, world: &mut PhysicsWorld) -> Result<(), DynamicError> {
        let hooks = self.contact_hooks();
        self.solver_cycles[usize::from(self.cheap)] += 1;
        for _ in 0..self.substeps() {
            self.before_step(world)?;
            world.step_with_events(&hooks, &());
            self.after_step(world);
        }
        self.end_cycle(world)
    }

    /// The contact hooks the world steps with: the foam cubes' give ([`foam`]).
    pub fn contact_hooks(&self) -> foam::FoamContacts {
        foam::FoamContacts { dt: self.dt() as f32 }
    }

    /// The physics step in force, s: [`DynamicParams::dt`], or the phase solver's while its
    /// cheap setting is ([`DynamicNao::set_cheap_solver`]).
    pub fn dt(&self) -> f64 {
        if self.cheap {
            self.params.phase_solver.dt
        } else {
            self.params.dt
        }
    }

    /// The solver substep of the world's step, s: [`DynamicNao::dt`] over its iterations.
    fn substep(&self, world: &PhysicsWorld) -> f64 {
        self.dt() / world.integration_parameters.num_solver_iterations.max(1) as f64
    }

    /// Physics steps in the next cycle at the setting in force.
    pub fn substeps(&self) -> usize {
        (self.params.cycle / self.dt()).round().max(1.0) as usize
    }

    /// Asks for the phase solver's cheap setting (`cheap`) or the accurate one for the next
    /// cycles ([`PhaseSolverParams`]; a no-op unless it is enabled): sets the world's step,
    /// iterations, sweeps and joint layout when the setting changes. Call between cycles.
    pub fn set_cheap_solver(&mut self, world: &mut PhysicsWorld, cheap: bool) {
        let cheap = cheap && self.params.phase_solver.enabled;
        if cheap == self.cheap {
            return;
        }
        self.cheap = cheap;
        let (p, c) = (&self.params, &self.params.phase_solver);
        if cheap {
            solver::set_step(world, c.dt, c.iterations, c.pgs_iterations, c.simd_joints);
        } else {
            solver::set_step(world, p.dt, p.iterations, p.pgs_iterations, p.simd_joints);
        }
    }

    /// Whether the right hand's target is closed (below half open).
    pub fn hand_closed(&self) -> bool {
        self.hand_closed
    }

    /// Whether the phase solver's cheap setting is in force.
    pub fn cheap_solver(&self) -> bool {
        self.cheap
    }

    /// Cycles run so far at the accurate setting and at the phase solver's cheap one.
    pub fn solver_cycles(&self) -> [u64; 2] {
        self.solver_cycles
    }

    /// Before a physics step: the motors' setpoints advance by one step towards the targets
    /// and are written to rapier.
    pub fn before_step(&mut self, world: &mut PhysicsWorld) -> Result<(), DynamicError> {
        // a closed hand's squeeze must not sit on recycled contacts (see contact_recycling)
        world.integration_parameters.contact_recycling = self.params.contact_recycling && !self.hand_closed;
        self.motors.apply(world, self.dt(), self.params.kp, self.params.kd)
    }

    /// After a physics step: the soles' contact forces are added to the cycle's FSR average,
    /// the right hand's contacts to the cycle's grips ([`hand::CycleGrips`]).
    pub fn after_step(&mut self, world: &PhysicsWorld) {
        if self.params.thermal.heat_torque == HeatTorque::Applied {
            self.motors.accumulate_applied(world, self.substep(world));
        }
        self.sensors.accumulate_fsr(world, &self.bodies, self.dt());
        self.grips.after_step(world, &self.bodies.hand);
    }

    /// The end of a cycle: the sensors are read (the FSRs as the average over the steps since
    /// the last cycle), the hand's grips of the cycle are decided, the motors heat with the
    /// cycle's torque ([`thermal`]) and the fall manager is updated.
    pub fn end_cycle(&mut self, world: &PhysicsWorld) -> Result<(), DynamicError> {
        self.grips.end_cycle();
        self.read_sensors(world)?;
        let p = &self.params;
        self.motors.heat(self.sensors.true_angles(), p.cycle, p.kp, p.kd, &p.thermal);
        self.sensors.set_temperatures(self.motors.temperatures());
        self.sensors.begin_cycle();
        Ok(())
    }

    fn read_sensors(&mut self, world: &PhysicsWorld) -> Result<(), DynamicError> {
        self.sensors.read(world, &self.bodies, &self.params)?;
        self.sensors.set_temperatures(self.motors.temperatures());
        let s = self.sensors.latest();
        let tilt = (s.roll.cos() * s.pitch.cos()).clamp(-1.0, 1.0).acos();
        if self.fall_manager && tilt > self.params.fall_tilt {
            self.fallen = true;
        }
        Ok(())
    }

    /// What the right hand held over the last cycle: each touched cube's [`hand::Grip`]
    /// ([`hand::CycleGrips`], the rule in [`hand`]).
    pub fn cycle_grips(&self) -> &hand::CycleGrips {
        &self.grips
    }

    /// The sensors read at the end of the last cycle (with their noise).
    pub fn sensors(&self) -> &DynamicSensors {
        self.sensors.latest()
    }

    /// Enables or disables the fall manager (NAOqi `setFallManagerEnabled`): a motion that
    /// tilts the torso on purpose beyond [`DynamicParams::fall_tilt`] (the bow, §5.4) turns it
    /// off. Enabled at insertion. Does not clear a latched fall.
    pub fn set_fall_manager(&mut self, enabled: bool) {
        self.fall_manager = enabled;
    }

    /// Whether the fall manager has detected a fall (latched).
    pub fn fallen(&self) -> bool {
        self.fallen
    }

    /// Applies an impulse (N·s, room axes) at the torso's centre of mass.
    pub fn push(&self, world: &mut PhysicsWorld, impulse_room: Vector3<f64>) -> Result<(), DynamicError> {
        if !impulse_room.iter().all(|v| v.is_finite()) {
            return Err(DynamicError::NonFinite("push impulse"));
        }
        let b = world.bodies.get_mut(self.bodies.torso_handle()).ok_or(DynamicError::Removed("torso"))?;
        b.apply_impulse(to_vec(impulse_room), true);
        Ok(())
    }

    /// Ground truth: the room pose of every link, indexed like the model's links.
    pub fn link_poses(&self, world: &PhysicsWorld) -> Result<Vec<Isometry3<f64>>, DynamicError> {
        self.bodies.link_poses(world)
    }

    /// Ground truth: the torso's room pose.
    pub fn torso_pose(&self, world: &PhysicsWorld) -> Result<Isometry3<f64>, DynamicError> {
        world
            .bodies
            .get(self.bodies.torso_handle())
            .map(|b| to_iso(b.position()))
            .ok_or(DynamicError::Removed("torso"))
    }

    /// Ground truth: the torso's room velocity (m/s, at its centre of mass) and angular
    /// velocity (rad/s).
    pub fn torso_velocity(&self, world: &PhysicsWorld) -> Result<(Vector3<f64>, Vector3<f64>), DynamicError> {
        world
            .bodies
            .get(self.bodies.torso_handle())
            .map(|b| (from_vec(b.linvel()), from_vec(b.angvel())))
            .ok_or(DynamicError::Removed("torso"))
    }

    /// Ground truth: the whole body's centre of mass in the room, m, and the total mass, kg.
    pub fn center_of_mass(&self, world: &PhysicsWorld) -> Result<(Point3<f64>, f64), DynamicError> {
        self.bodies.center_of_mass(world)
    }

    /// Ground truth: every revolute joint's angle from the two bodies' relative rotation,
    /// indexed like the model's joints (0 for fixed joints).
    pub fn joint_angles(&self, world: &PhysicsWorld) -> Result<Vec<f64>, DynamicError> {
        self.bodies.joint_angles(world)
    }
}
