//! The walking driver: the nao-motion walking engine ([`nao_motion::walk::WalkEngine`]) on the
//! rigid-body robot ([`DynamicNao`]).
//!
//! Each 10 ms [`Walker::cycle`]:
//! 1. reads the robot's sensors as the real robot has them (nothing of the ground truth): the
//!    inertial board's gyrometer (roll and pitch rates) and accelerometer, in the board's frame
//!    with their noise, and the measured ZMP, the centre of pressure of the eight FSRs placed
//!    by the forward kinematics of the *encoders* and levelled by the board's torso angles
//!    (`AngleX`, `AngleY`: [`super::sensors::InertialBoard`], its drawn mounting error
//!    included), the torso's ground frame the engine expects;
//! 2. runs [`WalkEngine::cycle`] with the command;
//! 3. maps its 12 leg targets by name to the model's joints (the HipYawPitch pair gets the one
//!    value; the right is a mimic joint), adds the stance-hip roll compensation (see
//!    [`WalkerParams::hip_roll_compensation`]), keeps the arms and head at the posture the
//!    walker started from, lowers the swing leg's stiffness if asked, and
//! 4. steps the robot one cycle ([`DynamicNao::cycle`]): physics decides the rest.
//!
//! For the first [`WalkerParams::settle`] seconds the walker ignores the command and blends
//! from the robot's initial posture to the engine's standing posture (the engine's torso
//! height), so a robot inserted in any standing posture starts walking from the engine's.
//!
//! **What it took to walk** (measured, `examples/walk_probe.rs`, `examples/walk_accuracy.rs`):
//! nothing beyond the engine's defaults (0.5 s steps, a third in double support, 2 cm lift,
//! torso 0.315 m, CoM offset (0, 0, −0.065) m) and the dynamic robot's defaults (2 ms, 8
//! iterations, kp 200, kd 0.1, friction 0.7). Open-loop single support failed in the static
//! probe of `tests/dynamic/` (the CoM held over one foot); here the preview-controlled CoM
//! swings laterally and its acceleration unloads the swing foot, so every step reaches single
//! support without force feedback. The engine's gyro feedback is off (see
//! [`WalkerParams::use_gyro`]: it spreads the heading and keeps the standing robot rocking);
//! the ZMP feedback's gains stay 0; the stance hip roll compensation and a softer swing leg are
//! available but unused (0 and 1). The real CoM of the settled robot, in the torso frame, is
//! (+0.0098, 0, −0.0593) m against the engine's fixed (0, 0, −0.065); setting the engine's x to
//! 0.0098 changed the 1 m walk by 2 cm and is not used.
//!
//! **Measured walks** (seed 1, no fall in any; ground truth against the engine's plan):
//! vx = 1 for 14 s 1.090 of 1.121 m planned, 5 cm left of the line, heading −0.078 rad;
//! vx = 0.5 0.528 of 0.561 m; vy = ±1 for 8 s 0.342 / 0.335 of 0.354 m; vx = −1 0.678 of
//! 0.639 m; vx = vy = 1 (0.639, 0.333) of (0.641, 0.354) m; vθ = ±1 for 8 s 5.34 / 5.56 of
//! 5.59 rad; vx = 1, vθ = 0.5 for 10 s 3.35 of 3.49 rad. Step period 0.42 s: 1.417 of 1.320
//! m (the feet slip forward, heading +0.21 rad); 0.6 s: 0.853 of 0.921 m. A 1 N·s push before
//! the walk does not topple it (with or without the gyro feedback); 2 N·s does, either way.

use nalgebra::{UnitQuaternion, Vector3};
use nao_motion::walk::{
    Pose2, Support, WalkCommand, WalkEngine, WalkError, WalkInput, WalkOutput, WalkParams,
};
use rapier3d::prelude::PhysicsWorld;

use super::{DynamicError, DynamicNao};
use crate::model::{JointAngles, ModelError, RobotModel};

/// A walker error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WalkerError {
    /// The walking engine refused its parameters or could not reach the planned feet.
    #[error("walking engine: {0:?}")]
    Walk(WalkError),
    /// The robot (physics) failed.
    #[error(transparent)]
    Dynamic(#[from] DynamicError),
    /// The model lacks a joint or link the walker needs.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A walker parameter is out of range; names it.
    #[error("walker parameter {0}")]
    Param(&'static str),
}

impl From<WalkError> for WalkerError {
    fn from(e: WalkError) -> Self {
        WalkerError::Walk(e)
    }
}

/// Parameters of the walker: the engine's, and what the driver adds on the dynamic robot.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WalkerParams {
    /// The walking engine's parameters.
    pub walk: WalkParams,
    /// Stance hip roll compensation, rad: added (outward-positive: +LHipRoll for the left
    /// stance leg, −RHipRoll for the right) to the stance leg's hip roll in single support,
    /// smoothly in and out over the step's single support, against the hip roll's sag under
    /// the upper body's weight (the rapier motor is softer than its kp under load, see
    /// [`super::DynamicParams::kp`]). Real Nao walks do the same (B-Human's hip roll
    /// compensation).
    pub hip_roll_compensation: f64,
    /// Stiffness (0..1) of the swing leg's joints in single support; 1 = full.
    pub swing_stiffness: f64,
    /// Feed the gyrometer to the engine's balance feedback. Ours, measured: off. With the
    /// engine's default gains (0.05 rad per rad/s on both ankles) the straight 1 m walk
    /// (`examples/walk_accuracy.rs`, 6 seeds) covers 0.883 ± 0.013 of the planned distance
    /// with a heading spread of σ 0.166 rad, at 0.02 0.975 ± 0.009 / σ 0.082 rad, off
    /// 0.974 ± 0.004 / σ 0.006 rad; and with it on the robot standing after a walk keeps
    /// rocking (the torso moves 5.6 mm in 1 s, 2 s after the stop; off: < 2 mm). No fall in
    /// any of these: the preview-controlled CoM alone keeps this robot up.
    pub use_gyro: bool,
    /// Feed the measured ZMP (FSR centre of pressure) to the engine's balance feedback (the
    /// engine's ZMP gains are 0 by default, so this changes nothing unless they are set;
    /// measured: gains 0.5 rad/m turn the straight walk 0.26 rad off course).
    pub use_zmp: bool,
    /// Blend from the initial posture to the engine's standing posture, s.
    pub settle: f64,
    /// Least FSR total for a measured ZMP, N (below it the robot is not on its feet).
    pub min_fsr: f64,
    /// Standing still this long (s, no step planned or under way), the legs stop squeezing
    /// each other through the floor: see [`WalkerParams::relax_time`]. Ours: 5 s, longer
    /// than fine positioning's pause between two corrective steps.
    pub relax_after: f64,
    /// Time constant (s) of the standing legs' relaxation; 0 = none. The feet stand where
    /// the last steps put them, friction holds them, and the engine's standing targets ask for
    /// its own stance width: the two legs' roll joints (hip and ankle) then push against each
    /// other through the floor — a statically indeterminate squeeze that no posture change can
    /// relieve and that heats those motors while the robot only stands (measured, seed 3 at
    /// `p_o`, `examples/cool_stand.rs`: the hip rolls held −0.019 / +0.015 rad of error, their
    /// housings +0.1 K/s, 81 °C after 10 minutes). Standing still for
    /// [`WalkerParams::relax_after`], the walker moves the rolls' *differential* targets
    /// (left minus right, the squeeze mode; the common mode, which holds the torso's sway,
    /// stays the engine's) towards the encoders' with this time constant; a walk takes the
    /// offset back with it. Ours: 1 s.
    pub relax_time: f64,
}

impl Default for WalkerParams {
    fn default() -> Self {
        Self {
            walk: WalkParams::default(),
            hip_roll_compensation: 0.0,
            swing_stiffness: 1.0,
            use_gyro: false,
            use_zmp: true,
            settle: 1.0,
            min_fsr: 5.0,
            relax_after: 5.0,
            relax_time: 1.0,
        }
    }
}

/// What one walker cycle did.
#[derive(Clone, Debug, PartialEq)]
pub struct WalkerOutput {
    /// The joint targets sent to the robot, indexed like the model's joints.
    pub targets: JointAngles,
    /// Whether a walk is under way.
    pub walking: bool,
    /// The engine's planned odometry (the torso's ground projection and yaw in the walk's frame:
    /// the Nao frame of the robot when the walker was made, once settled).
    pub odometry: Pose2,
    /// Which feet the engine plans to carry the robot.
    pub support: Support,
    /// The measured ZMP fed to the engine, m, torso ground frame (None off the ground).
    pub measured_zmp: Option<[f64; 2]>,
    /// The engine's whole output.
    pub engine: WalkOutput,
    /// The robot's fall manager after the cycle.
    pub fallen: bool,
}

/// The walking driver of a [`DynamicNao`].
pub struct Walker {
    params: WalkerParams,
    engine: WalkEngine,
    model: RobotModel,
    /// Model joint index of each of the engine's 12 outputs.
    legs: [usize; 12],
    soles: [usize; 2],
    initial: JointAngles,
    base: JointAngles,
    cycles: u64,
    /// A walk-to asked for before the settling blend ended, handed to the engine after it.
    pending_goal: Option<Pose2>,
    /// Whether the engine stepped at the last cycle.
    walking: bool,
    /// Cycles the robot has stood still (no step planned or under way).
    still_cycles: u64,
    /// The standing legs' differential roll offsets, rad, (hip, ankle): added to the left
    /// leg's targets and taken from the right's ([`WalkerParams::relax_time`]).
    relaxed: [f64; 2],
}

impl Walker {
    /// A walker for a robot of `model` that stands at joint angles `initial` (its arms and head
    /// stay there).
    pub fn new(model: &RobotModel, params: WalkerParams, initial: &[f64]) -> Result<Self, WalkerError> {
        let p = &params;
        if !(p.hip_roll_compensation.is_finite() && p.hip_roll_compensation.abs() <= 0.2) {
            return Err(WalkerError::Param("hip_roll_compensation"));
        }
        if !(p.swing_stiffness.is_finite() && (0.0..=1.0).contains(&p.swing_stiffness)) {
            return Err(WalkerError::Param("swing_stiffness"));
        }
        if !(p.settle.is_finite() && p.settle >= 0.0) {
            return Err(WalkerError::Param("settle"));
        }
        if !(p.min_fsr.is_finite() && p.min_fsr >= 0.0) {
            return Err(WalkerError::Param("min_fsr"));
        }
        if !(p.relax_after.is_finite() && p.relax_after >= 0.0) {
            return Err(WalkerError::Param("relax_after"));
        }
        if !(p.relax_time.is_finite() && p.relax_time >= 0.0) {
            return Err(WalkerError::Param("relax_time"));
        }
        if initial.len() != model.joints().len() {
            return Err(DynamicError::Length {
                what: "initial joint angles",
                expected: model.joints().len(),
                got: initial.len(),
            }
            .into());
        }
        let engine = WalkEngine::new(params.walk)?;
        let mut legs = [0; 12];
        for (k, name) in WalkOutput::JOINT_NAMES.iter().enumerate() {
            legs[k] = model.joint(name)?;
        }
        let soles = [model.link("l_sole")?, model.link("r_sole")?];
        let initial = initial.to_vec();
        Ok(Self {
            params,
            engine,
            model: model.clone(),
            legs,
            soles,
            base: initial.clone(),
            initial,
            cycles: 0,
            pending_goal: None,
            walking: false,
            still_cycles: 0,
            relaxed: [0.0; 2],
        })
    }

    /// Walks to `(dx, dy, dθ)` (m, m, rad) relative to where the planned steps end (standing:
    /// the Nao frame) with the engine's footstep-exact walk-to
    /// ([`WalkEngine::walk_to`], ALMotion's `moveTo`), from the first cycle after the settling
    /// blend. While it runs the velocity command is ignored.
    pub fn walk_to(&mut self, dx: f64, dy: f64, dtheta: f64) -> Result<(), WalkerError> {
        let goal = Pose2::new(dx, dy, dtheta);
        if self.settled() {
            self.engine.walk_to(goal)?;
        } else if dx.is_finite() && dy.is_finite() && dtheta.is_finite() {
            self.pending_goal = Some(goal);
        } else {
            return Err(WalkError::InvalidParameter("walk_to goal").into());
        }
        Ok(())
    }

    /// Ends a walk-to under way (the steps already planned are still walked).
    pub fn cancel_walk_to(&mut self) {
        self.pending_goal = None;
        self.engine.cancel_walk_to();
    }

    /// Whether the walk goes on: a walk-to not yet all planned, or steps still planned (the
    /// closing step and double support after a stop included: ALMotion's `moveIsActive`).
    pub fn walking(&self) -> bool {
        self.walking || self.pending_goal.is_some() || self.engine.walking_to()
    }

    /// Whether a walk-to (footstep-exact, [`Walker::walk_to`]) is pending or under way.
    pub fn walking_to(&self) -> bool {
        self.pending_goal.is_some() || self.engine.walking_to()
    }

    /// The parameters.
    pub fn params(&self) -> &WalkerParams {
        &self.params
    }

    /// Sets the targets of every joint but the legs' (head and arms: the controller's), which
    /// the walker passes to the motors with its leg targets.
    pub fn set_upper_body(&mut self, q: &[f64]) {
        for (k, (b, v)) in self.base.iter_mut().zip(q).enumerate() {
            if !self.legs.contains(&k) && v.is_finite() {
                *b = *v;
            }
        }
    }

    /// Whether the settling blend is over (commands are followed).
    pub fn settled(&self) -> bool {
        self.cycles as f64 * nao_motion::walk::CYCLE_TIME >= self.params.settle
    }

    /// The measured ZMP: the FSRs' centre of pressure in the torso's ground frame, placed by
    /// the encoders' forward kinematics and levelled by the inertial board's torso angles
    /// ([`super::DynamicSensors::roll`], [`super::DynamicSensors::pitch`]; None below
    /// [`WalkerParams::min_fsr`]).
    pub fn measured_zmp(&self, nao: &DynamicNao) -> Option<[f64; 2]> {
        let s = nao.sensors();
        let total = s.fsr_total();
        if total < self.params.min_fsr || s.encoders.len() != self.model.joints().len() {
            return None;
        }
        let fk = self.model.forward(&s.encoders);
        let level = UnitQuaternion::from_euler_angles(s.roll, s.pitch, 0.0);
        let fsr = nao.bodies().fsr_positions();
        let mut sum = Vector3::zeros();
        for side in 0..2 {
            let sole = level * fk[self.soles[side]];
            for (p, f) in fsr[side].iter().zip(s.fsr[side]) {
                sum += (sole * nalgebra::Point3::new(p.x, p.y, 0.0)).coords * f;
            }
        }
        let c = sum / total;
        Some([c.x, c.y])
    }

    /// The differential roll offsets ([`WalkerParams::relax_time`]) of this cycle, applied to
    /// the engine's 12 leg targets: while the robot has stood still for
    /// [`WalkerParams::relax_after`] they follow the encoders' differential error, otherwise
    /// they decay to 0 with the same time constant.
    fn relax(&mut self, nao: &DynamicNao, legs: &mut [f64; 12], still: bool) {
        let tau = self.params.relax_time;
        if tau <= 0.0 {
            return;
        }
        self.still_cycles = if still { self.still_cycles + 1 } else { 0 };
        let rate = (nao_motion::walk::CYCLE_TIME / tau).min(1.0);
        let standing = self.still_cycles as f64 * nao_motion::walk::CYCLE_TIME >= self.params.relax_after;
        let encoders = &nao.sensors().encoders;
        // (left, right) engine outputs of hip roll and ankle roll (WalkOutput::JOINT_NAMES)
        for (m, (l, r)) in [(1, 7), (5, 11)].into_iter().enumerate() {
            if standing {
                let error_l = legs[l] + self.relaxed[m] - encoders[self.legs[l]];
                let error_r = legs[r] - self.relaxed[m] - encoders[self.legs[r]];
                self.relaxed[m] -= rate * 0.5 * (error_l - error_r);
            } else {
                self.relaxed[m] -= rate * self.relaxed[m];
            }
            legs[l] += self.relaxed[m];
            legs[r] -= self.relaxed[m];
        }
    }

    /// One 10 ms cycle: sense, run the engine on `command`, set the robot's targets and step
    /// its physics (the whole `world` steps).
    pub fn cycle(
        &mut self,
        nao: &mut DynamicNao,
        world: &mut PhysicsWorld,
        command: WalkCommand,
    ) -> Result<WalkerOutput, WalkerError> {
        let settled = self.settled();
        if let (true, Some(goal)) = (settled, self.pending_goal.take()) {
            self.engine.walk_to(goal)?;
        }
        let s = nao.sensors();
        let measured_zmp = self.measured_zmp(nao);
        let input = WalkInput {
            command: if settled { command } else { WalkCommand::default() },
            gyro: self.params.use_gyro.then_some([s.gyro.x, s.gyro.y]),
            accelerometer: Some([s.accel.x, s.accel.y, s.accel.z]),
            measured_zmp: if self.params.use_zmp { measured_zmp } else { None },
        };
        let out = self.engine.cycle(&input)?;
        let mut legs = out.joints();
        // stance hip roll compensation, smooth over the single support
        let c = self.params.hip_roll_compensation;
        if c != 0.0 && out.support != Support::Double {
            let lift = match out.support {
                Support::Left => out.right_foot.lift,
                _ => out.left_foot.lift,
            };
            let h = self.params.walk.steps.step_height.max(1e-6);
            let w = (lift / h).clamp(0.0, 1.0).sqrt();
            match out.support {
                Support::Left => legs[1] += c * w,
                _ => legs[7] -= c * w,
            }
        }
        self.relax(nao, &mut legs, settled && !out.walking && command == WalkCommand::default());
        let mut targets = self.base.clone();
        for (k, &j) in self.legs.iter().enumerate() {
            targets[j] = legs[k];
        }
        if !settled {
            let s = (self.cycles as f64 * nao_motion::walk::CYCLE_TIME / self.params.settle.max(1e-9))
                .clamp(0.0, 1.0);
            let s = 0.5 - 0.5 * (std::f64::consts::PI * s).cos();
            for &j in &self.legs {
                targets[j] = self.initial[j] + (targets[j] - self.initial[j]) * s;
            }
        }
        nao.set_targets(&targets)?;
        if self.params.swing_stiffness < 1.0 {
            let swing = match out.support {
                Support::Left => Some(6..12),
                Support::Right => Some(1..6),
                Support::Double => None,
            };
            for (k, &j) in self.legs.iter().enumerate() {
                if k == 6 {
                    continue; // RHipYawPitch: a mimic joint
                }
                let soft = swing.as_ref().is_some_and(|r| r.contains(&k));
                nao.set_stiffness(j, if soft { self.params.swing_stiffness } else { 1.0 })?;
            }
        }
        nao.cycle(world)?;
        self.cycles += 1;
        self.walking = out.walking;
        Ok(WalkerOutput {
            targets,
            walking: out.walking,
            odometry: out.odometry,
            support: out.support,
            measured_zmp,
            engine: out,
            fallen: nao.fallen(),
        })
    }
}
