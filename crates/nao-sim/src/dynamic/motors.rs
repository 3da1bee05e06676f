//! The joint motors: position control with rate-limited setpoints and NAOqi stiffness.
//!
//! Each revolute joint has a rapier `ForceBased` position motor: torque
//! `kp·(setpoint − angle) + kd·(setpoint velocity − velocity)`, clamped to the URDF effort
//! times the joint's stiffness (0..1, NAOqi `setStiffnesses`: stiffness 0 is a limp joint).
//! The setpoint moves towards the target by at most the joint's velocity limit each physics
//! step. A mimic joint (RHipYawPitch mimics LHipYawPitch) takes its master's target times
//! the multiplier plus the offset: the two HipYawPitch joints share one motor on the robot.
//! A motor is written to rapier only when its setpoint, velocity or torque limit changes
//! (writing a joint makes rapier rebuild its constraints).
//!
//! **Limit rows only near a limit.** rapier builds every joint's constraint rows anew at each
//! solver substep, and a limited joint has a limit row among them; but that row is inert
//! while the joint is inside its limits (rapier sets its impulse bounds to 0..0 at a substep
//! that starts inside, so it applies exactly no impulse). So before each physics step a
//! joint's limit is handed to rapier only while the joint is within [`LIMIT_MARGIN`] plus
//! [`LIMIT_SPEED_STEPS`] steps of its current speed of a limit — farther away it cannot reach
//! the limit within the step — and taken away again beyond that. The physics is the same
//! (bit for bit in `tests/dynamic/`'s check), the rows to build and solve are fewer
//! (measured in the module documentation of [`super`]).
//!
//! Each motor also has a winding and a housing temperature ([`super::thermal`]): once per cycle
//! its winding heats with the torque it applies (estimated from its error with the solver's
//! static stiffness, [`ThermalParams::solver_stiffness_share`]) and the housing passes the heat
//! on to the room, and its torque limit is the effort × stiffness × the thermal protection's
//! derating at the temperature it senses ([`ThermalParams::sensed_node`]), so a hot motor gives
//! less torque. The model is per motor and by joint name, so a motor added to
//! the model (a finger joint) heats the same way.

use nalgebra::{UnitQuaternion, Vector3};
use rapier3d::prelude::*;

use super::body::{joint_angle, JointHandle, RobotBodies};
use super::thermal::{HeatTorque, MotorHeat, ThermalParams};
use super::DynamicError;
use super::{from_vec, to_iso};
use crate::model::RobotModel;

#[derive(Clone, Debug)]
struct Motor {
    joint: usize,
    handle: JointHandle,
    /// `(master joint, multiplier, offset)` for a mimic joint.
    mimic: Option<(usize, f64, f64)>,
    target: f64,
    setpoint: f64,
    velocity: f64,
    stiffness: f64,
    effort: f64,
    max_speed: f64,
    limits: (f64, f64),
    /// This joint's own gains and preloads, instead of the robot's (the hand's spring,
    /// `hand.rs`).
    gains: Option<Gains>,
    /// Nominal (max. continuous) torque, N·m ([`ThermalParams::nominal_torque`]).
    nominal: f64,
    /// Drives through a self-locking gear ([`ThermalParams::self_locking`]).
    self_locking: bool,
    /// The setpoint moved since the last cycle's heating.
    driven: bool,
    /// The winding's and the housing's temperatures, °C.
    heat: MotorHeat,
    /// The sensed temperature ([`ThermalParams::sensed`] of `heat`), °C.
    temperature: f64,
    /// The torque the controller commanded over the last cycle, N·m.
    torque: f64,
    /// The thermal protection's share of the torque limit at `temperature` (quantised).
    derate: f64,
    /// The joint's true angle at the last cycle (for its velocity), rad.
    last_angle: Option<f64>,
    /// The torque the motor's row applied, summed over the cycle's physics steps, N·m, and
    /// their count ([`super::thermal::HeatTorque::Applied`]).
    applied: (f64, u32),
    /// The (setpoint, velocity, max torque, kp, kd) last written to rapier.
    written: [f32; 5],
    /// The joint's parent and child bodies and its frame in each (x along the axis), to
    /// measure its angle and speed for [`Motor::needs_limit`].
    bodies: (RigidBodyHandle, RigidBodyHandle),
    frames: (UnitQuaternion<f64>, UnitQuaternion<f64>),
    /// Whether rapier has the joint's angle limit now.
    limit_on: bool,
}

/// How near (rad) to one of its limits a joint must be for its limit row to be in rapier
/// (see the module documentation). Ours: 0.1 rad, far more than a joint moves in a 2 ms step
/// at the speeds the motors reach (≤ 7 rad/s: 0.014 rad); the speed term covers faster
/// motion (a fall, an impact).
pub const LIMIT_MARGIN: f64 = 0.1;
/// The margin's speed term: this many steps of the joint's current speed.
pub const LIMIT_SPEED_STEPS: f64 = 4.0;

/// The robot's motors.
#[derive(Clone, Debug)]
pub(crate) struct Motors {
    motors: Vec<Motor>,
    /// Model joint index → motor index.
    by_joint: Vec<Option<usize>>,
    /// Whether a joint's limit is in rapier only near the limit (see the module
    /// documentation); off: every limit at every step.
    prune_limits: bool,
}

impl Motors {
    pub(crate) fn new(model: &RobotModel, bodies: &RobotBodies, q: &[f64], thermal: &ThermalParams) -> Self {
        let mut motors = Vec::new();
        let mut by_joint = vec![None; model.joints().len()];
        for (k, j) in model.joints().iter().enumerate() {
            let Some(part) = bodies.joints.get(k).and_then(|p| p.as_ref()) else { continue };
            let (Some(&parent), Some(&child)) =
                (bodies.handles.get(part.parent), bodies.handles.get(part.child))
            else {
                continue;
            };
            by_joint[k] = Some(motors.len());
            let v = q.get(k).copied().unwrap_or(0.0).clamp(part.limits.0, part.limits.1);
            motors.push(Motor {
                joint: k,
                handle: part.handle,
                mimic: j.mimic,
                target: v,
                setpoint: v,
                velocity: 0.0,
                stiffness: 1.0,
                effort: part.effort,
                max_speed: part.velocity,
                limits: part.limits,
                gains: None,
                nominal: thermal.nominal_torque(&j.name, part.effort),
                self_locking: thermal.self_locking(&j.name),
                driven: false,
                heat: MotorHeat::uniform(thermal.start_temperature),
                temperature: thermal.start_temperature,
                torque: 0.0,
                derate: quantised(thermal.derate(thermal.start_temperature)),
                last_angle: None,
                applied: (0.0, 0),
                written: [f32::NAN; 5],
                bodies: (parent, child),
                frames: (part.frame1, part.frame2),
                limit_on: true,
            });
        }
        Self { motors, by_joint, prune_limits: true }
    }

    /// Whether joint limits are handed to rapier only near a limit (default) or always.
    pub(crate) fn set_limit_pruning(&mut self, on: bool) {
        self.prune_limits = on;
    }

    pub(crate) fn set_targets(&mut self, q: &[f64]) -> Result<(), DynamicError> {
        if q.len() != self.by_joint.len() {
            return Err(DynamicError::Length {
                what: "joint targets",
                expected: self.by_joint.len(),
                got: q.len(),
            });
        }
        if !q.iter().all(|v| v.is_finite()) {
            return Err(DynamicError::NonFinite("joint target"));
        }
        for m in &mut self.motors {
            let v = match m.mimic {
                Some((master, mult, off)) => q[master] * mult + off,
                None => q[m.joint],
            };
            m.target = v.clamp(m.limits.0, m.limits.1);
        }
        Ok(())
    }

    pub(crate) fn set_stiffness(&mut self, joint: usize, stiffness: f64) -> Result<(), DynamicError> {
        if !stiffness.is_finite() {
            return Err(DynamicError::NonFinite("stiffness"));
        }
        let k = self.by_joint.get(joint).copied().flatten().ok_or(DynamicError::NoJoint(joint))?;
        self.motors[k].stiffness = stiffness.clamp(0.0, 1.0);
        Ok(())
    }

    /// Gives joint `joint` its own position and velocity gains and preloads ([`Gains`]).
    pub(crate) fn set_gains(&mut self, joint: usize, gains: Gains) -> Result<(), DynamicError> {
        let k = self.by_joint.get(joint).copied().flatten().ok_or(DynamicError::NoJoint(joint))?;
        self.motors[k].gains = Some(gains);
        Ok(())
    }

    pub(crate) fn set_all_stiffness(&mut self, stiffness: f64) -> Result<(), DynamicError> {
        if !stiffness.is_finite() {
            return Err(DynamicError::NonFinite("stiffness"));
        }
        for m in &mut self.motors {
            m.stiffness = stiffness.clamp(0.0, 1.0);
        }
        Ok(())
    }

    pub(crate) fn setpoints(&self) -> Vec<f64> {
        let mut q = vec![0.0; self.by_joint.len()];
        for m in &self.motors {
            q[m.joint] = m.setpoint;
        }
        q
    }

    /// Advances every setpoint by one physics step of `dt` s and writes the changed motors,
    /// and hands rapier the limits of the joints near one (see the module documentation).
    pub(crate) fn apply(
        &mut self,
        world: &mut PhysicsWorld,
        dt: f64,
        kp: f64,
        kd: f64,
    ) -> Result<(), DynamicError> {
        for m in &mut self.motors {
            let max = m.max_speed * dt;
            let step = (m.target - m.setpoint).clamp(-max, max);
            m.setpoint += step;
            m.velocity = step / dt;
            m.driven |= step != 0.0;
            let g = m.gains.unwrap_or(Gains { kp, kd, preload: 0.0, open_preload: 0.0 });
            let limit = m.effort * m.stiffness * m.derate;
            let want = [
                g.aim(m.setpoint) as f32,
                (m.velocity * g.scale()) as f32,
                limit as f32,
                g.kp as f32,
                g.kd as f32,
            ];
            // multibody joints keep their limits (their rows are built differently)
            let limit = match m.handle {
                JointHandle::Impulse(_) if self.prune_limits => m.needs_limit(world, dt),
                _ => true,
            };
            if want != m.written || limit != m.limit_on {
                let j = m.handle.data_mut(world).ok_or(DynamicError::Removed("joint"))?;
                if want != m.written {
                    j.set_motor(JointAxis::AngX, want[0], want[1], want[3], want[4]);
                    j.set_motor_max_force(JointAxis::AngX, want[2]);
                    m.written = want;
                }
                if limit {
                    j.limit_axes |= JointAxesMask::ANG_X;
                } else {
                    j.limit_axes.remove(JointAxesMask::ANG_X);
                }
                m.limit_on = limit;
            }
        }
        Ok(())
    }

    /// One cycle of `dt` s of heating: each motor's commanded torque from the true joint
    /// `angles` (model-indexed), then its two temperatures and its derating.
    pub(crate) fn heat(&mut self, angles: &[f64], dt: f64, kp: f64, kd: f64, thermal: &ThermalParams) {
        for m in &mut self.motors {
            let Some(&angle) = angles.get(m.joint) else { continue };
            let velocity = m.last_angle.map_or(0.0, |a| (angle - a) / dt);
            m.last_angle = Some(angle);
            let limit = m.effort * m.stiffness * m.derate;
            let g = m.gains.unwrap_or(Gains { kp, kd, preload: 0.0, open_preload: 0.0 });
            let (aim, rate) = (g.aim(m.setpoint), m.velocity * g.scale());
            m.torque = (g.kp * (aim - angle) + g.kd * (rate - velocity)).clamp(-limit, limit);
            // the torque rapier's motor applies: its static stiffness is a share of kp
            let applied = (thermal.solver_stiffness_share * g.kp * (aim - angle) + g.kd * (rate - velocity))
                .clamp(-limit, limit);
            let applied = match thermal.heat_torque {
                HeatTorque::Estimated => applied,
                HeatTorque::Applied if m.applied.1 > 0 => m.applied.0 / f64::from(m.applied.1),
                HeatTorque::Applied => 0.0,
            };
            m.applied = (0.0, 0);
            let heating = thermal.heating_torque(applied, m.driven, m.self_locking);
            m.driven = false;
            m.heat = thermal.step_nodes(m.heat, heating, m.nominal, dt);
            m.temperature = thermal.sensed(m.heat);
            m.derate = quantised(thermal.derate(m.temperature));
        }
    }

    /// Sets both temperatures (°C) of the motor of model joint `joint`, or of every motor.
    pub(crate) fn set_temperature(
        &mut self,
        joint: Option<usize>,
        temperature: f64,
        thermal: &ThermalParams,
    ) -> Result<(), DynamicError> {
        self.set_heat(joint, MotorHeat::uniform(temperature), thermal)
    }

    /// Sets the winding and housing temperatures of the motor of model joint `joint`, or of
    /// every motor.
    pub(crate) fn set_heat(
        &mut self,
        joint: Option<usize>,
        heat: MotorHeat,
        thermal: &ThermalParams,
    ) -> Result<(), DynamicError> {
        if !(heat.winding.is_finite() && heat.housing.is_finite()) {
            return Err(DynamicError::NonFinite("temperature"));
        }
        let set = |m: &mut Motor| {
            m.heat = heat;
            m.temperature = thermal.sensed(heat);
            m.derate = quantised(thermal.derate(m.temperature));
        };
        match joint {
            Some(j) => {
                let k = self.by_joint.get(j).copied().flatten().ok_or(DynamicError::NoJoint(j))?;
                set(&mut self.motors[k]);
            }
            None => self.motors.iter_mut().for_each(set),
        }
        Ok(())
    }

    /// Every motor's winding and housing temperatures, °C, model-indexed (0 for joints without a
    /// motor).
    pub(crate) fn heats(&self) -> (Vec<f64>, Vec<f64>) {
        let (mut w, mut h) = (vec![0.0; self.by_joint.len()], vec![0.0; self.by_joint.len()]);
        for m in &self.motors {
            w[m.joint] = m.heat.winding;
            h[m.joint] = m.heat.housing;
        }
        (w, h)
    }

    /// Every motor's sensed temperature, °C, model-indexed (0 for joints without a motor).
    pub(crate) fn temperatures(&self) -> Vec<f64> {
        let mut t = vec![0.0; self.by_joint.len()];
        for m in &self.motors {
            t[m.joint] = m.temperature;
        }
        t
    }

    /// The hottest motor's sensed temperature, °C.
    pub(crate) fn max_temperature(&self) -> f64 {
        self.motors.iter().map(|m| m.temperature).fold(f64::NEG_INFINITY, f64::max)
    }

    /// Adds the torque every motor's row applied in the world's last solver substep (of
    /// `substep` s) to its cycle's sum, for [`super::thermal::HeatTorque::Applied`].
    pub(crate) fn accumulate_applied(&mut self, world: &PhysicsWorld, substep: f64) {
        for m in &mut self.motors {
            if let Some(t) = m.applied_torque(world, substep) {
                m.applied.0 += t;
                m.applied.1 += 1;
            }
        }
    }

    /// The torque every motor's rapier row applied in the world's last solver substep (its
    /// impulse over the substep of `substep` s), N·m, model-indexed (0 without one).
    pub(crate) fn applied_torques(&self, world: &PhysicsWorld, substep: f64) -> Vec<f64> {
        let mut t = vec![0.0; self.by_joint.len()];
        for m in &self.motors {
            if let Some(a) = m.applied_torque(world, substep) {
                t[m.joint] = a;
            }
        }
        t
    }

    /// Every motor's commanded torque over the last cycle, N·m, model-indexed (0 without one).
    pub(crate) fn torques(&self) -> Vec<f64> {
        let mut t = vec![0.0; self.by_joint.len()];
        for m in &self.motors {
            t[m.joint] = m.torque;
        }
        t
    }
}

impl Motor {
    /// The torque the motor's rapier row applied in the world's last solver substep (its
    /// impulse over the substep of `substep` s), N·m; `None` without the joint.
    fn applied_torque(&self, world: &PhysicsWorld, substep: f64) -> Option<f64> {
        let j = self.handle.data(world)?;
        Some(f64::from(j.motors[JointAxis::AngX as usize].impulse) / substep)
    }

    /// Whether the joint is near enough to one of its limits that the coming step of `dt` s
    /// may reach it ([`LIMIT_MARGIN`], [`LIMIT_SPEED_STEPS`]); true when unsure (a body
    /// gone, a non-finite angle).
    fn needs_limit(&self, world: &PhysicsWorld, dt: f64) -> bool {
        let (Some(p), Some(c)) = (world.bodies.get(self.bodies.0), world.bodies.get(self.bodies.1)) else {
            return true;
        };
        let (room_from_parent, room_from_child) =
            (to_iso(p.position()).rotation, to_iso(c.position()).rotation);
        let angle = joint_angle(&room_from_parent, &self.frames.0, &room_from_child, &self.frames.1);
        let relative = from_vec(c.angvel() - p.angvel());
        let rate = relative.dot(&(room_from_parent * self.frames.0 * Vector3::x()));
        let margin = LIMIT_MARGIN + LIMIT_SPEED_STEPS * rate.abs() * dt;
        let inside = angle > self.limits.0 + margin && angle < self.limits.1 - margin;
        !inside
    }
}

/// A joint's own motor gains (the hand's series spring, `hand.rs`): the setpoint range
/// 0..1 is written stretched to −`preload`..1 + `open_preload` (a spring wound past the
/// closed or the open stop, whichever end the joint is sent to), the velocity with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Gains {
    /// Position gain, N·m/rad.
    pub kp: f64,
    /// Velocity gain, N·m·s/rad.
    pub kd: f64,
    /// Past the lower end (0), in joint units.
    pub preload: f64,
    /// Past the upper end (1), in joint units.
    pub open_preload: f64,
}

impl Gains {
    /// The stretch of the setpoint range.
    fn scale(&self) -> f64 {
        1.0 + self.preload + self.open_preload
    }

    /// The setpoint written for `setpoint`.
    fn aim(&self, setpoint: f64) -> f64 {
        setpoint * self.scale() - self.preload
    }
}

/// The derating in steps of 1/200, so a warm motor is not rewritten to rapier every cycle.
fn quantised(derate: f64) -> f64 {
    (derate * 200.0).round() / 200.0
}
