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
//! - **Joints**: revolute joints are *impulse* joints (`GenericJoint` with
//!   `LOCKED_REVOLUTE_AXES`, free axis `AngX`, `local_frame1` = parent-body-from-joint ×
//!   rotation(x → axis), `local_frame2` = rotation(x → axis)), the choice after measuring
//!   both (`examples/dyn_probe.rs`, standing 5 s after a 1 s settle, 2 ms, 8 iterations,
//!   kp 200, this shared 2-core machine): multibody joints ([`DynamicParams::multibody`])
//!   cost 1.78 ms a step (1.1× real time; kd 0.5), drift 0.65–4.9 mm and still move at
//!   5–19 mm/s at the end (kd 0.1 / 0.5); impulse joints cost 0.13–0.15 ms (13–15×), drift
//!   0.03–0.10 mm and end below 0.1 mm/s — as RUST_NOTES found (1.74 vs 0.17 ms).
//! - **Step and iterations** (60 s standing, kp 200, kd 0.1, drift after the first second /
//!   largest tilt): 1 ms / 8 it: 0.08 mm / 0.013 rad; 2 ms / 4: 0.35 mm / 0.018; 2 ms / 6:
//!   0.24 mm; **2 ms / 8: 0.24 mm / 0.015, the default**; 2 ms / 12: 0.14 mm; 5 ms / 8:
//!   0.73 mm / 0.020; 5 ms / 12: 0.26 mm. The cost a step grows about linearly with the
//!   iterations: 79 / 113 / 147 / 212 µs for 4 / 6 / 8 / 12 at 2 ms, and about the same per
//!   step at 5 ms (measured at load ~3 on this machine; 2 ms / 8 is 13× real time, 5 ms / 12
//!   about 24×).
//! - **Cost of the whole world** (`examples/profile_step.rs world 8`, the dynamic World with
//!   the bottom camera at 15 fps, the thread's CPU time per simulated second, median of 8,
//!   this shared 2-core machine at load 11–13, the binaries before and after run alternately,
//!   3–4 runs each): **2 ms / 8 (the default): standing 60–65 ms (15.5–16.7× real time),
//!   walking at full speed 78–84 ms (12–13×), kneeling in the bow 68–76 ms (13–15×)**,
//!   against 80–87 / 96–107 / 84–96 ms before session 7 (the same code measured 66–72 /
//!   82–89 / 72 ms at load 3–5 then); without rendering 54 / 64 / 56 ms (before: 71 / 79 /
//!   73). The
//!   gains: joint limit rows handed to rapier only near a limit ([`motors`], exact), rapier
//!   built in one codegen unit (the workspace's release profile), and the YUYV conversion
//!   reading its noise in contiguous runs (`render/sensor.rs`, the same bytes; a reused room
//!   is also copied back only where the solids were drawn, `render/mod.rs`). The room is
//!   rendered for 10 of 114 frames standing, 1 of 114 kneeling, every frame walking (the
//!   renderer's pose tolerance). Where the time goes (callgrind,
//!   `valgrind --tool=callgrind target/release/examples/profile_step world 1`, ~14 simulated
//!   s, inclusive): 17.42 G instructions before, 15.11 G after: rapier's step 81 % — building
//!   the 26 joints' constraint rows anew at each of the 8 solver substeps 36 % (42.6 %
//!   before; `JointConstraintBuilder::update`: the rows and their Gram–Schmidt
//!   orthogonalisation, ~3,000 instructions per joint and substep; rapier has no cheaper path
//!   for motorised joints: its SIMD joint path takes no motors in 3D and only colours of
//!   ≥ 64 joints), the solve 26 %, collision detection a few %; the renderer 15 % (the room
//!   8 %, the YUYV conversion 3 %, copying the room's image 2 %); the walking engine, the
//!   motors (with the limit check 0.7 %), the sensors and the link poses small (so caching the
//!   world's link poses would not show). The cost is thus ~linear in the substeps per
//!   simulated second (dt⁻¹ × iterations). Cheaper settings against all dynamic tests
//!   (`cargo test --release -p nao-sim --test dynamic --test dynamic_walk --test
//!   dynamic_world --test dynamic_world_motions --test dynamic_motions --test dynamic_kneel
//!   --test dynamic_grasp
//!   --test dynamic_heat`): 2 ms / 7 passed in session 7 (11.4 % fewer instructions in
//!   rapier) but fails session 8's code (the world's kneeling thumb ends 6.5 mm from a
//!   motion-plane target, the test allows 6);
//!   every larger step tried fails the 1 m walk (it overshoots: the test allows 1.01× of the
//!   1.082 m planned) and a kneeling test: 2.5 ms / 6, 7, 8 walk 1.124 / 1.123 / 1.101 m
//!   (and at 6 and 7 the kneeling bow leaves the thumb's target out of view, at 8 the world's
//!   kneeling hand lifts off the floor; at 6 the 5 cm cube test of `dynamic_grasp` fails
//!   too); 5 ms / 12, 14, 16 walk 1.11–1.12 m and the kneeling bow leaves p_o out of view or
//!   its hold fails; 2 ms / 6 walks 1.110 m; 5 ms / 8 and 10 ms / 12 fall walking. (The
//!   substep count is not the whole story: 2.5 ms / 8, 3200 substeps a second, fails where
//!   2 ms / 7, 3500, passes.) The issue's 20× (≤ 50 ms with rendering)
//!   is not reached: at today's cost per substep it needs about 3000 substeps a second
//!   standing and 2200 walking (this machine at load 11–13), and every setting below 3500 tried
//!   fails the walk or a kneeling test.
//! - **Session 8: fewer substeps with more PGS sweeps, and rapier's SIMD joint path.**
//!   Instructions per simulated second with rendering (callgrind, `profile_step world 1`
//!   with `--dump-before=profile_step::cpu_time`: one dump per timed second), standing /
//!   walking / kneeling: 2 ms / 8 / 1 sweep (the default) 0.767 / 0.938 / 0.827 G (the
//!   renderer 0.161 G of the walking second); 4 substeps × 3 sweeps 0.586 / 0.718 G (−24 %);
//!   5 × 2 −18.5 % over the whole run; 8 × 1 with the SIMD joint patch (`docs/patches/`,
//!   not applied: the motorised revolute joints solved four at a time)
//!   0.630 / 0.845 / 0.734 G (−18 / −10 / −11 %); both 0.521 / 0.689 G (−32 / −27 %: about
//!   41 / 58 ms, still short of 50 ms walking). None is the default, because each moves a
//!   test tuned to this solver: more sweeps stiffen the hand's soft finger spring towards
//!   its kp (rapier's motor is softer than kp with one sweep) and `dynamic_grasp` fails (4 × 3
//!   and 5 × 2: the 2.5 cm cube ends held by the fingers alone, the hand too high loses its
//!   finger contact; 6 × 2 also the frictionless hand); 4 × 2 lets the bow on the left arm
//!   creep 12 mm in 5 s (the test allows 5); the SIMD patch changes only the Gauss–Seidel
//!   order, and of all the dynamic tests only `a_cube_under_a_hand_too_high_is_not_held`
//!   fails (the cube rocks on the fingertips and is off them at the instant the test looks;
//!   not held either way). Also measured: no stabilisation pass (`num_internal_stabilization
//!   _iterations` 0) walks 0.966 m with a 0.23 rad heading error (fails); joint warm-starting
//!   with 5 or 6 substeps overshoots the walk (1.134 / 1.109 m); CCD costs nothing measurable
//!   (collision detection is ~3 % in all). Walking needs ≤ ~0.59 G a second for 50 ms here.
//! - **Session 9: the cost outside rapier's solver** (callgrind as above, one simulated
//!   second, standing / walking / kneeling): rapier's step 690 / 756 / 722 M instructions, its
//!   solver 664 / 723 / 691 M (87 / 80 / 84 % of the second); the rest of its step 26 / 33 /
//!   31 M (narrow phase 16–21 M, the foam hook 4.1–4.5 M, the cubes' CCD ≤ 3.5 M, broad phase
//!   < 0.5 M). All of ours outside rapier and the renderer: 16 / 18 / 14 M (2 %; the motors'
//!   limit check 7.8–8.3 M, the link and joint reads 5 M, sensors 2.5 M, walking engine and
//!   forward kinematics 2–3 M, heat 0.26 M, allocations < 1 M). The renderer 64 / 150 / 94 M
//!   → 57 / 128 / 85 M: the room's loop in SIMD lanes and box faces shaded once a frame
//!   (`render/mod.rs`; the same bytes). The whole second 0.769 / 0.925 / 0.829 G →
//!   **0.763 / 0.903 / 0.821 G**; `naopick trial --seed 3 --physics dynamic --json` is
//!   identical. Not measurable in time here (load 12–15; `profile_step world 6`, CPU time,
//!   alternately: before 61–63 / 84–85 / 72–76 ms, after 61–63 / 83–93 / 69–79 ms; criterion's
//!   wall-clock medians at that load are 3–8× these, so none is quoted). 20× stays a solver
//!   question (walking needs its solver ~43 % cheaper); no physics change was adopted.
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
//!   applies and cools towards the room (one thermal node per motor, rated by the
//!   V3.3's maxon motors); NAOqi's thermal protection derates a hot motor's torque limit, so a
//!   hot robot sags and falls by physics. The temperatures are in [`DynamicSensors`].
//! - **Sensors** ([`sensors`]): encoders, inertial unit and foot force sensors read from the
//!   physics each cycle; ground truth (link poses, centre of mass) separately.
//! - **Fall manager**: torso tilt from the inertial unit beyond
//!   [`DynamicParams::fall_tilt`] latches [`DynamicNao::fallen`].
//!
//!
//! Known limits (measured): single support is not reached open-loop (the ignored probe in
//! `tests/dynamic.rs` documents why: in double support the unloaded leg keeps pressing, and
//! the stance foot tips onto its edge); rapier's motor is softer than kp under a sustained
//! load (see [`DynamicParams::kp`]); the soles sink 1.9 mm into the floor with rapier's
//! default contact softness (0.12 mm with 240 Hz static contacts, `dyn_probe` argument 12).
//!
//! rapier's API is f32 glam; conversions to nalgebra's f64 happen in this module only.

pub mod body;
pub mod foam;
pub mod hand;
pub mod hand_path;
pub mod motion;
pub mod motors;
pub mod rig;
pub mod sensors;
pub mod support;
pub mod thermal;
pub mod walker;

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use serde::Deserialize;

use crate::model::RobotModel;
pub use body::{JointHandle, RobotBodies};
pub use sensors::{DynamicSensors, FootFsr};
pub use thermal::ThermalParams;

/// A dynamic-robot error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicError {
    /// A parameter is out of its range; names the field.
    #[error("dynamic parameter {field}: {why}")]
    Param {
        /// The field at fault.
        field: &'static str,
        /// What is wrong.
        why: &'static str,
    },
    /// A link that must be a body (the child of a revolute joint) has no mass.
    #[error("link {0:?} is the child of a revolute joint but has no mass")]
    Massless(String),
    /// A vector argument has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    Length {
        /// Which argument.
        what: &'static str,
        /// The expected length.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A non-finite input.
    #[error("non-finite input: {0}")]
    NonFinite(&'static str),
    /// No joint of that index, or not a revolute joint.
    #[error("joint {0} is not a revolute joint of the model")]
    NoJoint(usize),
    /// The model lacks a link the robot needs (the torso, a sole).
    #[error("the model has no link {0:?}")]
    NoLink(&'static str),
    /// rapier refused a multibody joint (it would close a loop); names the joint.
    #[error("rapier rejected multibody joint {0:?}")]
    JointRejected(String),
    /// A body or joint handle is no longer in the world (removed by its owner).
    #[error("the robot's {0} is no longer in the physics world")]
    Removed(&'static str),
}

/// Parameters of the dynamic robot. Every field says where its value comes from.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicParams {
    /// Physics step, s. Ours, measured: 2 ms stands still (RUST_NOTES; re-measured in the
    /// report); 5 ms drifts 19 mm in 5 s. Must divide [`DynamicParams::cycle`].
    pub dt: f64,
    /// Solver iterations (rapier `num_solver_iterations`, its substeps). Ours, measured:
    /// 8 (4 drifts 11 mm in 5 s, RUST_NOTES).
    pub iterations: usize,
    /// rapier `num_internal_pgs_iterations`: Gauss–Seidel sweeps per solver iteration. Ours,
    /// measured: 4 sweeps bring a motor's static stiffness to its kp (`examples/motor_rig.rs`)
    /// but the standing robot drifts no less (60 s: 0.39 mm against 0.23 mm for 1 sweep in
    /// 30 s) at 1.4× the cost per step, and single support fails the same; 1 (rapier's default).
    pub pgs_iterations: usize,
    /// The robot's control cycle, s: 10 ms, the DCM cycle of NAOqi 1.x (SPEC §6's 10 ms).
    pub cycle: f64,
    /// Motor stiffness (position gain), N·m/rad, every joint. Ours, measured (standing 60 s at
    /// 2 ms / 8 iterations, torso drift after the first second): kp 100 / kd 0.5 drifts
    /// 0.85 mm, 200 / 0.5 drifts 0.42 mm and tilts 0.020 rad at most; 30 leans the robot
    /// 0.14 rad (RUST_NOTES). rapier's motor is softer than kp under a steady load: a hinge
    /// rig (`examples/motor_rig.rs`) sags as if kp 200 were about 125 N·m/rad at 8
    /// iterations (17 at 1 iteration; see [`DynamicParams::pgs_iterations`]).
    pub kp: f64,
    /// Motor damping (velocity gain), N·m·s/rad, every joint. Ours, measured with kp 200:
    /// rapier's implicit motor holds position worse as kd grows (kd enters the spring's
    /// denominator) — with kp 100, kd 1 drifts 4 mm in 30 s, kd 2 sags 18 mm and kd 3 topples
    /// the standing robot; with kp 200, kd 0.5 drifts 0.42 mm in 60 s, 0.2 drifts 0.25 mm and
    /// 0.1 drifts 0.24 mm, tilts 0.015 rad at most and settles after a 0.5 N·s push within
    /// 2 s (torso < 0.3 mm/s); 0.1 is the choice.
    pub kd: f64,
    /// Coulomb friction of the robot's colliders and of the floor [`room_world`] makes. Ours:
    /// 0.7, the value physics.rs uses for foam on a carpet-like floor (rapier averages the
    /// two colliders' coefficients).
    pub friction: f64,
    /// Linear damping of every robot body, 1/s (rapier's air drag). Ours: 0 (no drag).
    pub linear_damping: f64,
    /// Angular damping of every robot body, 1/s. Ours: 0 (joint damping is `kd`).
    pub angular_damping: f64,
    /// Thickness of the sole boxes, m. Ours: 4 mm (the FSR layer; the rest of the foot's
    /// URDF box sits above it).
    pub sole_thickness: f64,
    /// Torso tilt from the vertical (from the inertial unit's roll and pitch) beyond which the
    /// fall manager latches "fallen", rad. Ours: 0.75 rad (43°); NAOqi's own threshold was
    /// not found. A robot pushed with 0.5 N·s tilts < 0.1 rad and recovers (measured).
    pub fall_tilt: f64,
    /// Encoder noise, standard deviation, rad, before quantisation. Ours (an assumption):
    /// 0.5 LSB of the 12-bit encoder.
    pub encoder_noise: f64,
    /// Encoder resolution, rad per count: 2π/4096, the V3.3's 12-bit magnetic rotary encoders
    /// (Aldebaran's joint documentation, "12 bit precision, i.e. 4096 values per turn";
    /// not checked against NAO_FACTS — an assumption until it is).
    pub encoder_lsb: f64,
    /// Gyrometer noise, standard deviation, rad/s. Ours (an assumption).
    pub gyro_noise: f64,
    /// Accelerometer noise, standard deviation, m/s². Ours (an assumption).
    pub accel_noise: f64,
    /// Time constant of the inertial board's accelerometer–gyrometer fusion (NAOqi's
    /// `AngleX`/`AngleY`, [`sensors::InertialBoard`]), s. Ours (an assumption): 0.5. Aldebaran
    /// documents the algorithm ("accelerometer is the only absolute reference and give the
    /// good torso angle in static mode ... in dynamic mode, a fusion of compute angle from
    /// accelerometer and gyrometer is done", doc.aldebaran.com/2-4/family/robots/
    /// inertial_robot.html) but not its constants.
    pub board_fusion_time: f64,
    /// Gravity, m/s², along the room's −z [`room_world`] sets.
    pub gravity: f64,
    /// rapier `warmstart_joints`: joint impulses carried over between steps. Ours, measured:
    /// no effect on standing drift, +15 % cost; off.
    pub warmstart_joints: bool,
    /// rapier `FrictionModel::Coulomb` (one friction constraint per contact point) instead of
    /// the default simplified model. Ours, measured: no effect on standing drift; off.
    pub coulomb_friction: bool,
    /// rapier `contact_recycling` (reuse contacts while a pair barely moves). Ours, measured:
    /// turning it off does not stop the feet's creep; but with it on, a cube held in the hand
    /// drops the moment the hand stops (the recycled contacts of the resting pair lose the
    /// squeeze; `examples/hand_rig.rs 22 0 -31 0.05 0.7 25` lifts a 2.5 cm cube, which drops
    /// when the hand stops with `RECYCLE=1` and stays with it off, as `tests/dynamic_grasp.rs`
    /// checks), and with it off the kneeling bow of `tests/dynamic_motions.rs` no longer holds.
    /// So: on (rapier's default), and turned off by the robot while its right hand is closed
    /// (target below half open).
    pub contact_recycling: bool,
    /// rapier `friction_in_bias_pass`: friction also solved in the position-correcting pass.
    /// Ours, measured: without it the feet creep sideways (the left sole 3.7 mm in 30 s,
    /// whatever the friction coefficient); with it 0.6 mm in 60 s.
    pub friction_in_bias_pass: bool,
    /// Joints as rapier multibody (reduced-coordinate) joints instead of impulse joints.
    /// Ours, measured: see the module documentation; false.
    pub multibody: bool,
    /// The right hand: its compliant finger motor and its friction ([`hand`]).
    pub hand: hand::HandParams,
    /// The motors' heating and thermal protection (`[dynamic.thermal]`; [`thermal`]).
    pub thermal: ThermalParams,
}

impl Default for DynamicParams {
    fn default() -> Self {
        Self {
            dt: 0.002,
            iterations: 8,
            pgs_iterations: 1,
            cycle: 0.010,
            kp: 200.0,
            kd: 0.1,
            friction: 0.7,
            linear_damping: 0.0,
            angular_damping: 0.0,
            sole_thickness: 0.004,
            fall_tilt: 0.75,
            encoder_noise: 0.5 * std::f64::consts::TAU / 4096.0,
            encoder_lsb: std::f64::consts::TAU / 4096.0,
            gyro_noise: 0.005,
            accel_noise: 0.05,
            board_fusion_time: 0.5,
            gravity: 9.81,
            warmstart_joints: false,
            coulomb_friction: false,
            contact_recycling: true,
            friction_in_bias_pass: true,
            multibody: false,
            hand: hand::HandParams::default(),
            thermal: ThermalParams::default(),
        }
    }
}

impl DynamicParams {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<(), DynamicError> {
        let positive = |v: f64, field| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(DynamicError::Param { field, why: "must be finite and > 0" })
            }
        };
        let non_negative = |v: f64, field| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(DynamicError::Param { field, why: "must be finite and >= 0" })
            }
        };
        positive(self.dt, "dt")?;
        positive(self.cycle, "cycle")?;
        positive(self.sole_thickness, "sole_thickness")?;
        positive(self.fall_tilt, "fall_tilt")?;
        positive(self.encoder_lsb, "encoder_lsb")?;
        positive(self.board_fusion_time, "board_fusion_time")?;
        non_negative(self.kp, "kp")?;
        non_negative(self.kd, "kd")?;
        non_negative(self.friction, "friction")?;
        non_negative(self.linear_damping, "linear_damping")?;
        non_negative(self.angular_damping, "angular_damping")?;
        non_negative(self.encoder_noise, "encoder_noise")?;
        non_negative(self.gyro_noise, "gyro_noise")?;
        non_negative(self.accel_noise, "accel_noise")?;
        non_negative(self.gravity, "gravity")?;
        self.hand.validate()?;
        if self.iterations == 0 {
            return Err(DynamicError::Param { field: "iterations", why: "must be >= 1" });
        }
        if self.pgs_iterations == 0 {
            return Err(DynamicError::Param { field: "pgs_iterations", why: "must be >= 1" });
        }
        self.thermal.validate()?;
        let n = self.cycle / self.dt;
        if (n - n.round()).abs() > 1e-6 || n.round() < 1.0 {
            return Err(DynamicError::Param { field: "dt", why: "must divide the cycle" });
        }
        Ok(())
    }

    /// Physics substeps per robot cycle.
    pub fn substeps(&self) -> usize {
        (self.cycle / self.dt).round().max(1.0) as usize
    }
}

/// A rapier world for the robot: z-up gravity, the step and solver iterations of `params`,
/// and a floor (a fixed slab whose top face is z = 0, `half_size` m each side of the origin)
/// with friction [`DynamicParams::friction`]. Walls and cubes are the owner's to add.
pub fn room_world(params: &DynamicParams, half_size: f64) -> Result<PhysicsWorld, DynamicError> {
    params.validate()?;
    if !(half_size.is_finite() && half_size > 0.0) {
        return Err(DynamicError::Param { field: "half_size", why: "must be finite and > 0" });
    }
    let mut world = PhysicsWorld::default();
    configure(&mut world, params);
    let h = half_size as f32;
    world.insert(
        RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)),
        ColliderBuilder::cuboid(h, h, 0.05).friction(params.friction as f32),
    );
    Ok(world)
}

/// Sets the world's gravity, step and solver iterations from `params`.
pub fn configure(world: &mut PhysicsWorld, params: &DynamicParams) {
    world.gravity = Vector::new(0.0, 0.0, -params.gravity as f32);
    world.integration_parameters.dt = params.dt as f32;
    world.integration_parameters.num_solver_iterations = params.iterations;
    world.integration_parameters.num_internal_pgs_iterations = params.pgs_iterations;
    world.integration_parameters.warmstart_joints = params.warmstart_joints;
    world.integration_parameters.friction_model =
        if params.coulomb_friction { FrictionModel::Coulomb } else { FrictionModel::Simplified };
    world.integration_parameters.contact_recycling = params.contact_recycling;
    world.integration_parameters.friction_in_bias_pass = params.friction_in_bias_pass;
}

pub(crate) fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector.cast::<f32>();
    let q = iso.rotation.coords.cast::<f32>();
    Pose::from_parts(Vector::new(t.x, t.y, t.z), Rotation::from_xyzw(q.x, q.y, q.z, q.w).normalize())
}

pub(crate) fn to_iso(p: &Pose) -> Isometry3<f64> {
    let (t, r) = (p.translation, p.rotation);
    Isometry3::from_parts(
        Translation3::new(t.x as f64, t.y as f64, t.z as f64),
        UnitQuaternion::from_quaternion(Quaternion::new(r.w as f64, r.x as f64, r.y as f64, r.z as f64)),
    )
}

pub(crate) fn to_vec(v: Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

pub(crate) fn from_vec(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x as f64, v.y as f64, v.z as f64)
}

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

    /// Every motor's temperature, °C, indexed like the model's joints (0 for joints without a
    /// motor). Also in [`DynamicSensors::temperatures`], as the robot reports them.
    pub fn temperatures(&self) -> Vec<f64> {
        self.motors.temperatures()
    }

    /// The hottest motor's temperature, °C (§5.7's "maximal joint temperature").
    pub fn max_temperature(&self) -> f64 {
        self.motors.max_temperature()
    }

    /// Sets the temperature (°C) of the motor of model joint `joint` (a robot that has worked
    /// before); its torque limit is derated at once.
    pub fn set_temperature(&mut self, joint: usize, temperature: f64) -> Result<(), DynamicError> {
        self.motors.set_temperature(Some(joint), temperature, &self.params.thermal)
    }

    /// Sets every motor's temperature, °C.
    pub fn set_all_temperatures(&mut self, temperature: f64) -> Result<(), DynamicError> {
        self.motors.set_temperature(None, temperature, &self.params.thermal)
    }

    /// The torque each motor's controller commanded over the last cycle (what heats it), N·m,
    /// indexed like the model's joints (0 for joints without a motor).
    pub fn motor_torques(&self) -> Vec<f64> {
        self.motors.torques()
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

    /// One 10 ms robot cycle: [`DynamicParams::substeps`] physics steps of the whole world,
    /// the motors' setpoints advanced before each, then the sensors read and the fall manager
    /// updated. The world steps with the foam cubes' contact hook ([`foam::FoamContacts`]).
    /// The same as [`DynamicNao::before_step`], `world.step_with_events(&self.contact_hooks(),
    /// &())` and [`DynamicNao::after_step`] for each substep, then [`DynamicNao::end_cycle`],
    /// for an owner that needs its own work between the substeps.
    pub fn cycle(&mut self, world: &mut PhysicsWorld) -> Result<(), DynamicError> {
        let hooks = self.contact_hooks();
        for _ in 0..self.params.substeps() {
            self.before_step(world)?;
            world.step_with_events(&hooks, &());
            self.after_step(world);
        }
        self.end_cycle(world)
    }

    /// The contact hooks the world steps with: the foam cubes' give ([`foam`]).
    pub fn contact_hooks(&self) -> foam::FoamContacts {
        foam::FoamContacts { dt: self.params.dt as f32 }
    }

    /// Before a physics step: the motors' setpoints advance by one step towards the targets
    /// and are written to rapier.
    pub fn before_step(&mut self, world: &mut PhysicsWorld) -> Result<(), DynamicError> {
        // a closed hand's squeeze must not sit on recycled contacts (see contact_recycling)
        world.integration_parameters.contact_recycling = self.params.contact_recycling && !self.hand_closed;
        self.motors.apply(world, self.params.dt, self.params.kp, self.params.kd)
    }

    /// After a physics step: the soles' contact forces are added to the cycle's FSR average.
    pub fn after_step(&mut self, world: &PhysicsWorld) {
        self.sensors.accumulate_fsr(world, &self.bodies, self.params.dt);
    }

    /// The end of a cycle: the sensors are read (the FSRs as the average over the steps since
    /// the last cycle), the motors heat with the cycle's torque ([`thermal`]) and the fall
    /// manager is updated.
    pub fn end_cycle(&mut self, world: &PhysicsWorld) -> Result<(), DynamicError> {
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
