//! The walking engine: a normalized walk velocity in, twelve leg joint targets out, every 10 ms.
//!
//! Each [`WalkEngine::cycle`]:
//! 1. the command is checked (each component clamped to [−1, 1]; a non-finite component
//!    zeroes the whole command, which stops the walk — see [`CommandStatus`]);
//! 2. the [step planner](planner) extends the footstep plan to cover the next 0.8 s;
//! 3. the [preview controller](preview) moves the cart-table CoM one 10 ms sample along x and y,
//!    looking 80 samples of ZMP reference ahead;
//! 4. the feet (support foot fixed, swing foot on its [profile](swing)) and the torso (the CoM
//!    minus a fixed offset, upright, at a fixed height, with the feet's mean yaw) give the soles
//!    in the torso frame, and [`crate::leg_ik::legs_inverse_clamped`] the joints;
//! 5. the [balance feedback](balance) adds its corrections to the support leg(s).
//!
//! **The CoM approximation:** the whole body's centre of mass is taken as a fixed point of the
//! torso frame, [`WalkParams::com_in_torso`] (default (0, 0, −0.065) m: the V3.3's URDF masses
//! with the legs straight and the arms hanging), so the torso height is
//! z_c − com_in_torso.z = 0.315 m, ALMotion's torso height (NAO_FACTS §4). The swing leg's
//! motion moving the true CoM is not modelled.
//!
//! The cost of a cycle is bounded: every loop has a fixed bound (80 preview samples, a plan of
//! at most [`planner::PLAN_CAPACITY`] steps); nothing iterates to convergence at run time (see
//! [`WalkEngine::last_cycle_work`] and [`MAX_CYCLE_WORK`]).

pub mod balance;
pub mod planner;
pub mod preview;
pub mod swing;
pub mod types;

use nalgebra::{Isometry3, Vector3};

pub use balance::BalanceParams;
pub use planner::{FootOutline, FootState, Pose2, StepParams, Support, WalkCommand};
pub use preview::{PreviewError, PreviewGains, PreviewParams, PREVIEW_SAMPLES};

use crate::leg_ik::{legs_inverse_clamped, IkClamp, IkError, LegJoints, LegSide};
use planner::{cos, sin, Plan, PLAN_CAPACITY};
use preview::CartAxis;

/// The engine's cycle time, s (ALMotion's 10 ms).
pub const CYCLE_TIME: f64 = 0.01;

/// Upper bound on [`WalkEngine::last_cycle_work`]: plan lookups for the N + 1 preview samples
/// and the output, plus dropping and appending plan steps.
pub const MAX_CYCLE_WORK: u32 = (PREVIEW_SAMPLES as u32 + 2) + 3 * PLAN_CAPACITY as u32;

/// Parameters of the walking engine.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WalkParams {
    /// The step planner.
    pub steps: StepParams,
    /// The preview controller; its `com_height` is z_c, and with [`WalkParams::com_in_torso`]
    /// fixes the torso height.
    pub preview: PreviewParams,
    /// The whole-body CoM as a fixed point of the torso frame, m (ours: (0, 0, −0.065), from the
    /// URDF masses with legs straight and arms hanging; x and y ≈ 0).
    pub com_in_torso: ComOffset,
    /// The balance feedback.
    pub balance: BalanceParams,
}

/// The CoM's position in the torso frame, m.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ComOffset {
    /// Forward, m.
    pub x: f64,
    /// Left, m.
    pub y: f64,
    /// Up, m (negative: below the torso origin).
    pub z: f64,
}

impl Default for ComOffset {
    fn default() -> Self {
        ComOffset { x: 0.0, y: 0.0, z: -0.065 }
    }
}

impl WalkParams {
    /// Height of the torso frame above the floor, m: z_c − com_in_torso.z (0.315 by default,
    /// ALMotion's torso height, NAO_FACTS §4).
    pub fn torso_height(&self) -> f64 {
        self.preview.com_height - self.com_in_torso.z
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), WalkError> {
        self.steps.validate().map_err(WalkError::InvalidParameter)?;
        self.balance.validate().map_err(WalkError::InvalidParameter)?;
        let c = &self.com_in_torso;
        if !(c.x.is_finite() && c.y.is_finite() && c.z.is_finite() && c.x.abs() < 0.1 && c.y.abs() < 0.1) {
            return Err(WalkError::InvalidParameter("com_in_torso"));
        }
        if (self.preview.dt - CYCLE_TIME).abs() > 1e-12 {
            return Err(WalkError::InvalidParameter("preview.dt"));
        }
        let h = self.torso_height();
        if !(h.is_finite() && h > 0.2 && h < crate::dimensions::HIP_OFFSET_Z + crate::dimensions::LEG_LENGTH)
        {
            return Err(WalkError::InvalidParameter("preview.com_height"));
        }
        Ok(())
    }
}

/// What the engine was told and what it sensed this cycle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WalkInput {
    /// The normalized walk velocity.
    pub command: WalkCommand,
    /// Torso (roll, pitch) rates from the gyrometer, rad/s, or none.
    pub gyro: Option<[f64; 2]>,
    /// Torso acceleration from the accelerometer, m/s², or none. Not used by the current
    /// feedback (kept so a real-robot adapter passes everything the inertial unit gives).
    pub accelerometer: Option<[f64; 3]>,
    /// The measured ZMP (centre of pressure of the foot sensors), m, in the torso's ground
    /// frame (origin under the torso, x forward, y left), or none.
    pub measured_zmp: Option<[f64; 2]>,
}

/// What the engine did with the command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandStatus {
    /// Used as given.
    Accepted,
    /// A component was outside [−1, 1] and was clamped.
    Clamped,
    /// A component was NaN or infinite: the whole command was replaced by zero (stop).
    NonFiniteZeroed,
}

/// The engine's output for one cycle (targets for the end of the cycle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WalkOutput {
    /// Left leg joint targets.
    pub left: LegJoints,
    /// Right leg joint targets (its HipYawPitch equals the left's: one motor).
    pub right: LegJoints,
    /// Which feet carry the robot.
    pub support: Support,
    /// Planned odometry: the torso's ground projection and yaw in the walk's frame (the frame
    /// of the standing robot when the engine was made).
    pub odometry: Pose2,
    /// Whether a walk is under way (the plan holds steps).
    pub walking: bool,
    /// The command as used.
    pub command: WalkCommand,
    /// What happened to the command.
    pub command_status: CommandStatus,
    /// Time of these targets since the engine was made, s.
    pub time: f64,
    /// The ZMP reference, m, in the walk's frame.
    pub zmp_reference: [f64; 2],
    /// The cart-table ZMP of the planned CoM (C x), m, in the walk's frame.
    pub cart_zmp: [f64; 2],
    /// The planned CoM (x, y, z), m, in the walk's frame.
    pub com: [f64; 3],
    /// The left foot's planned place.
    pub left_foot: FootState,
    /// The right foot's planned place.
    pub right_foot: FootState,
    /// What the leg IK had to clamp this cycle (nothing normally; otherwise the soles miss
    /// their planned poses slightly).
    pub ik_clamped: IkClamp,
}

impl WalkOutput {
    /// Names of [`WalkOutput::joints`], in order.
    pub const JOINT_NAMES: [&'static str; 12] = [
        "LHipYawPitch",
        "LHipRoll",
        "LHipPitch",
        "LKneePitch",
        "LAnklePitch",
        "LAnkleRoll",
        "RHipYawPitch",
        "RHipRoll",
        "RHipPitch",
        "RKneePitch",
        "RAnklePitch",
        "RAnkleRoll",
    ];

    /// The 12 leg joint targets, rad, in [`WalkOutput::JOINT_NAMES`] order.
    pub fn joints(&self) -> [f64; 12] {
        let (l, r) = (self.left.to_array(), self.right.to_array());
        core::array::from_fn(|k| if k < 6 { l[k] } else { r[k - 6] })
    }
}

/// Why the engine could not be made or could not produce targets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WalkError {
    /// A parameter is out of range; names the field.
    InvalidParameter(&'static str),
    /// The preview gains could not be computed.
    Preview(PreviewError),
    /// The leg IK failed: a non-finite target, or an ankle closer to the hip than the folded
    /// leg (a bug or extreme parameters; joint ranges and the stretched leg's reach are
    /// clamped instead, see [`WalkOutput::ik_clamped`]). The engine's state advanced, so the
    /// next cycle continues the plan.
    Ik(IkError),
}

impl From<PreviewError> for WalkError {
    fn from(e: PreviewError) -> Self {
        WalkError::Preview(e)
    }
}

impl From<IkError> for WalkError {
    fn from(e: IkError) -> Self {
        WalkError::Ik(e)
    }
}

/// The walking engine. Make it once (the Riccati solve), then call [`WalkEngine::cycle`] every
/// 10 ms.
#[derive(Debug, Clone)]
pub struct WalkEngine {
    params: WalkParams,
    gains: PreviewGains,
    plan: Plan,
    axes: [CartAxis; 2],
    tick: u64,
    work: u32,
    /// The walk-to under way: the body pose to reach, in the walk's frame.
    goal: Option<Pose2>,
}

impl WalkEngine {
    /// A standing engine: feet parallel at the reference separation, the CoM at rest over
    /// their midpoint at the origin of the walk's frame. Solves the preview gains.
    pub fn new(params: WalkParams) -> Result<Self, WalkError> {
        params.validate()?;
        let gains = PreviewGains::new(&params.preview)?;
        Ok(WalkEngine {
            params,
            gains,
            plan: Plan::standing(params.steps.foot_separation),
            axes: [CartAxis::at_rest(0.0), CartAxis::at_rest(0.0)],
            tick: 0,
            work: 0,
            goal: None,
        })
    }

    /// Walks to `goal` (x, y m, θ rad), relative to the body pose where the steps already
    /// planned end (standing: the feet's midpoint and mean yaw), as ALMotion's `moveTo`: the
    /// footsteps are planned from the remaining way, each at most the largest step
    /// ([`planner::walk_to_command`]), so they add up to the goal however long the preview's
    /// latency makes the walk (a velocity command converted from the distance would keep
    /// walking for the 0.8 s of steps already planned when it stops). While a walk-to is under
    /// way the velocity command is ignored; it ends when the plan reaches the goal (then the
    /// closing step and the final double support follow) or [`WalkEngine::cancel_walk_to`].
    /// A non-finite goal is refused (nothing changes).
    pub fn walk_to(&mut self, goal: Pose2) -> Result<(), WalkError> {
        if !(goal.x.is_finite() && goal.y.is_finite() && goal.theta.is_finite()) {
            return Err(WalkError::InvalidParameter("walk_to goal"));
        }
        self.goal = Some(self.plan.end_body().compose(&goal));
        Ok(())
    }

    /// Ends the walk-to under way (the velocity command drives the walk again).
    pub fn cancel_walk_to(&mut self) {
        self.goal = None;
    }

    /// Whether a walk-to is under way (its steps not all planned yet).
    pub fn walking_to(&self) -> bool {
        self.goal.is_some()
    }

    /// The parameters.
    pub fn params(&self) -> &WalkParams {
        &self.params
    }

    /// The preview gains solved at construction.
    pub fn gains(&self) -> &PreviewGains {
        &self.gains
    }

    /// Iterations of the cycle's bounded loops in the last [`WalkEngine::cycle`] (plan lookups
    /// and plan edits); never above [`MAX_CYCLE_WORK`].
    pub fn last_cycle_work(&self) -> u32 {
        self.work
    }

    fn time(&self, tick: u64) -> f64 {
        tick as f64 * CYCLE_TIME
    }

    fn sanitize(&self, c: &WalkCommand) -> (WalkCommand, CommandStatus) {
        let v = [c.vx, c.vy, c.vtheta];
        if !v.iter().all(|x| x.is_finite()) {
            return (WalkCommand::default(), CommandStatus::NonFiniteZeroed);
        }
        let clamped =
            WalkCommand::new(c.vx.clamp(-1.0, 1.0), c.vy.clamp(-1.0, 1.0), c.vtheta.clamp(-1.0, 1.0));
        let status = if clamped == *c { CommandStatus::Accepted } else { CommandStatus::Clamped };
        (clamped, status)
    }

    /// The ZMP reference at time `t`, with a moving index into the plan (`hint`), counting work.
    fn zmp_at(&self, t: f64, hint: &mut usize, work: &mut u32) -> [f64; 2] {
        while let Some(s) = self.plan.get(*hint) {
            *work += 1;
            if t < s.end() || *hint + 1 == self.plan.len() {
                return s.zmp(t);
            }
            *hint += 1;
        }
        let (l, r) = (self.plan.left, self.plan.right);
        [(l.x + r.x) / 2.0, (l.y + r.y) / 2.0]
    }

    fn feet_at(&self, t: f64, work: &mut u32) -> (FootState, FootState, Support) {
        for k in 0..self.plan.len() {
            *work += 1;
            if let Some(s) = self.plan.get(k) {
                if t < s.end() || k + 1 == self.plan.len() {
                    return s.feet(t, self.params.steps.step_height);
                }
            }
        }
        let ground = |p| FootState { pose: p, lift: 0.0 };
        (ground(self.plan.left), ground(self.plan.right), Support::Double)
    }

    /// One 10 ms cycle: plans, moves the CoM one sample, and returns the leg joint targets for
    /// the end of the cycle. Errors only if the legs cannot reach the planned feet
    /// ([`WalkError::Ik`]); bad commands are handled as [`CommandStatus`] says.
    pub fn cycle(&mut self, input: &WalkInput) -> Result<WalkOutput, WalkError> {
        let (command, command_status) = self.sanitize(&input.command);
        let p = self.params;
        let th = p.steps.stop_threshold;
        let stop = command.vx.abs() < th && command.vy.abs() < th && command.vtheta.abs() < th;
        let now = self.time(self.tick);
        let mut work = self.plan.drop_finished(now);
        let horizon = now + (PREVIEW_SAMPLES as f64 + 1.0) * CYCLE_TIME;
        match self.goal {
            Some(goal) => {
                let (added, reached) = self.plan.extend_to(&p.steps, &goal, now, horizon);
                work += added;
                if reached {
                    self.goal = None;
                }
            }
            None => work += self.plan.extend(&p.steps, &command, stop, now, horizon),
        }
        // the preview: references p_ref(k + j), j = 0..=N, for both axes at once
        let mut refs = [[0.0; 2]; PREVIEW_SAMPLES + 1];
        let mut hint = 0;
        for (j, r) in refs.iter_mut().enumerate() {
            *r = self.zmp_at(self.time(self.tick + j as u64), &mut hint, &mut work);
        }
        for (axis, state) in self.axes.iter_mut().enumerate() {
            state.step(&self.gains, |j| refs[j][axis]);
        }
        self.tick += 1;
        let t = self.time(self.tick);
        let (left_foot, right_foot, support) = self.feet_at(t, &mut work);
        self.work = work;
        // the torso: upright, the feet's mean yaw, the CoM minus its fixed offset
        let yaw = (left_foot.pose.theta + right_foot.pose.theta) / 2.0;
        let com = [self.axes[0].state[0], self.axes[1].state[0]];
        let (s, c) = (sin(yaw), cos(yaw));
        let o = &p.com_in_torso;
        let torso = Pose2::new(com[0] - (c * o.x - s * o.y), com[1] - (s * o.x + c * o.y), yaw);
        let h = p.torso_height();
        let torso3 = Isometry3::new(Vector3::new(torso.x, torso.y, h), Vector3::z() * torso.theta);
        let sole = |f: &FootState| {
            torso3.inverse()
                * Isometry3::new(Vector3::new(f.pose.x, f.pose.y, f.lift), Vector3::z() * f.pose.theta)
        };
        let (mut left, mut right, ik_clamped) = legs_inverse_clamped(&sole(&left_foot), &sole(&right_foot))?;
        // balance feedback on the support leg(s)
        let zmp_reference = refs[1];
        let zmp_error = input.measured_zmp.map(|m| {
            let r = torso.inverse_transform(zmp_reference);
            [r[0] - m[0], r[1] - m[1]]
        });
        let corr = p.balance.correction(input.gyro, zmp_error);
        let apply = |q: &mut LegJoints, side: LegSide| {
            let lim = side.limits();
            q.hip_roll = lim[1].clamp(q.hip_roll + corr.hip_roll);
            q.ankle_pitch = lim[4].clamp(q.ankle_pitch + corr.ankle_pitch);
            q.ankle_roll = lim[5].clamp(q.ankle_roll + corr.ankle_roll);
        };
        if support != Support::Right {
            apply(&mut left, LegSide::Left);
        }
        if support != Support::Left {
            apply(&mut right, LegSide::Right);
        }
        let cart_zmp = [self.axes[0].zmp(&self.gains), self.axes[1].zmp(&self.gains)];
        Ok(WalkOutput {
            left,
            right,
            support,
            odometry: torso,
            walking: self.plan.len() > 0,
            command,
            command_status,
            time: t,
            zmp_reference,
            cart_zmp,
            com: [com[0], com[1], p.preview.com_height],
            left_foot,
            right_foot,
            ik_clamped,
        })
    }
}

#[cfg(test)]
mod tests;
