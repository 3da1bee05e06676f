//! The rigid-body robot behind the [`Body`] seam: [`DynamicNao`] (rapier bodies, motors,
//! sensors) living in the room's physics world, so its feet, hands and body meet the floor
//! and the cubes through contacts, and its pose, falls and slips are what the physics does.
//!
//! While it stands with no recorded motion playing, the legs belong to the walking engine
//! ([`Walker`]: nao-motion's LIPM preview walk fed by the robot's gyro, accelerometer and foot
//! sensors), which turns the walk command into leg targets; the head and arms keep the
//! controller's targets. Recorded motions (bow, sit up, stand up) drive every joint.
//!
//! Off its feet (from the start of a recorded motion until it stands again) the Nao frame is
//! **the floor frame captured at the motion's start** (the soles' frame as the robot stood):
//! the soles point backwards when kneeling, so a frame midway between them means nothing. The
//! torso in it ([`Body::nao_from_torso`]) is what the robot can sense: its tilt from the
//! inertial board's torso angles ([`crate::dynamic::sensors::InertialBoard`]: the accelerometer and gyrometer as the
//! drawn robot's board measures them, so its mounting and gain errors tilt the controller's
//! floor), its height from the joint angles (the lowest supporting link on the floor,
//! [`crate::dynamic::motion::design::floor_from_torso`]) and, for x, y and the heading
//! relative to the captured frame, the torso's true displacement (odometry, idealised as
//! exact). The fall manager's 0.75 rad would call the bow a fall, so off the feet a fall is a
//! torso tilt beyond `[fall] tilt` of `assets/postures_dynamic.toml`.
//!
//! Two falls are kept: the robot's ([`Body::fallen`]: its fall manager and the off-feet
//! detection, on the board's torso angles, what the controller is told) and the truth's
//! ([`Body::fallen_truth`]: the same rules on the torso's true tilt, for the experiment's
//! statistics). They differ only by the board's errors, noise and fusion lag.
//!
//! A walk-to (fine positioning's steps) is the walking engine's footstep-exact walk-to
//! ([`Walker::walk_to`]), and the robot reports itself moving until the engine's last planned
//! step is down ([`Body::legs_walking`]). What it does not do yet (the documented gaps of
//! `--physics dynamic`): standing up from the
//! kneeling bow falls (see `crates/nao-sim/src/dynamic/motion/mod.rs`). A cube is grasped
//! only by contact: the hand motor closes the compliant fingers against the thumb
//! (`crates/nao-sim/src/dynamic/hand.rs`); nothing is carried kinematically. The motors heat
//! with their torque and are derated when hot (`crates/nao-sim/src/dynamic/thermal.rs`).

use super::body::{nao_from_torso_by_legs, pose2, Body, Tilt};
use super::gait::WalkStep;
use crate::dynamic::sensors::ImuErrors;
use crate::dynamic::walker::{Walker, WalkerParams};
use crate::dynamic::{DynamicError, DynamicNao, DynamicParams};
use crate::model::{JointAngles, RobotModel};
use crate::physics::Physics;
use nalgebra::{Isometry3, Vector3};
use nao_motion::walk::WalkCommand;

/// The rigid-body robot as a world body.
pub struct DynamicBody {
    nao: DynamicNao,
    targets: JointAngles,
    offsets: JointAngles,
    /// Truth cached at the end of each cycle: joint angles, link poses, torso pose, CoM.
    q: JointAngles,
    links: Vec<Isometry3<f64>>,
    torso: Isometry3<f64>,
    com: Vector3<f64>,
    /// Link indices of the soles, for the Nao frame on the floor.
    soles: (usize, usize),
    /// The last error the physics reported (the body then holds its last state).
    error: Option<String>,
    /// The walking engine, holding the legs while the robot stands.
    walker: Option<Walker>,
    /// This cycle's walk command, and whether the walker holds the legs.
    command: [f64; 3],
    walking: bool,
    /// Off its feet: the Nao frame captured when the robot left them (room-from-Nao).
    off_feet: Option<Isometry3<f64>>,
    /// A fall detected off the feet (latched).
    fell_off_feet: bool,
    /// Cycles in a row the torso has been tilted beyond the off-feet fall threshold.
    tilted_cycles: u32,
    /// The truth's fall (the torso's true tilt under the fall manager's rules), latched, and
    /// its cycles in a row beyond the off-feet threshold.
    truth_fallen: bool,
    truth_tilted_cycles: u32,
}

impl DynamicBody {
    /// Builds the robot in the room's physics at joint angles `q` (its motors holding them),
    /// its Nao frame at `nao` (x, y, θ) on the floor, encoder `offsets` ("another robot"),
    /// the inertial board's errors `imu`, sensor noise seeded by `seed`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        physics: &mut Physics,
        model: &RobotModel,
        params: DynamicParams,
        q: JointAngles,
        offsets: JointAngles,
        imu: ImuErrors,
        nao: [f64; 3],
        seed: u64,
    ) -> Result<Self, DynamicError> {
        let world = physics.world_mut();
        let nao_pose = pose2(nao[0], nao[1], nao[2]);
        let mut dynamic = DynamicNao::insert(world, model, params, &q, &nao_pose, seed)?;
        dynamic.set_imu_errors(imu);
        let b = dynamic.bodies();
        physics.set_robot(b.colliders(), b.collider_links(), b.right_hand().clone());
        let soles = (model.link("l_sole").unwrap_or(0), model.link("r_sole").unwrap_or(0));
        let walker = Walker::new(model, WalkerParams::default(), &q).map_err(|e| e.to_string());
        let (walker, error) = match walker {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(format!("no walking engine: {e}"))),
        };
        let mut body = Self {
            nao: dynamic,
            targets: q.clone(),
            offsets,
            q,
            links: Vec::new(),
            torso: Isometry3::identity(),
            com: Vector3::zeros(),
            soles,
            error,
            walker,
            command: [0.0; 3],
            walking: false,
            off_feet: None,
            fell_off_feet: false,
            tilted_cycles: 0,
            truth_fallen: false,
            truth_tilted_cycles: 0,
        };
        body.read(physics)?;
        Ok(body)
    }

    fn read(&mut self, physics: &Physics) -> Result<(), DynamicError> {
        let world = physics.world();
        self.q = self.nao.joint_angles(world)?;
        self.links = self.nao.link_poses(world)?;
        self.torso = self.nao.torso_pose(world)?;
        self.com = self.nao.center_of_mass(world)?.0.coords;
        // the truth's fall: the fall manager's rules on the torso's true tilt
        let tilt = self.nao.true_tilt();
        if self.off_feet.is_some() {
            let fall = &crate::dynamic::motion::dynamic_postures().fall;
            self.truth_tilted_cycles =
                if tilt > fall.tilt { self.truth_tilted_cycles.saturating_add(1) } else { 0 };
            let held = f64::from(self.truth_tilted_cycles) * self.nao.params().cycle >= fall.hold_s;
            self.truth_fallen |= held && self.truth_tilted_cycles > 0;
        } else {
            self.truth_tilted_cycles = 0;
            self.truth_fallen |= tilt > self.nao.params().fall_tilt;
        }
        Ok(())
    }

    /// The inertial board's torso angles (`AngleX`, `AngleY`), rad: what the robot's software
    /// reads as the torso's roll and pitch ([`crate::dynamic::sensors::InertialBoard::angles`]).
    pub fn board_angles(&self) -> (f64, f64) {
        let s = self.nao.sensors();
        (s.roll, s.pitch)
    }

    /// Ground truth: the torso's tilt from the vertical, rad.
    pub fn true_tilt(&self) -> f64 {
        self.nao.true_tilt()
    }

    /// The robot's sensors (encoders, inertial unit, foot force sensors) at the last cycle.
    pub fn sensors(&self) -> &crate::dynamic::DynamicSensors {
        self.nao.sensors()
    }

    /// The Nao frame on the floor from the soles (room-from-Nao): midway between them,
    /// oriented like the right sole's heading.
    fn soles_frame(&self) -> Isometry3<f64> {
        let (Some(l), Some(r)) = (self.links.get(self.soles.0), self.links.get(self.soles.1)) else {
            return Isometry3::identity();
        };
        let mid = (l.translation.vector + r.translation.vector) / 2.0;
        let x = r.rotation * Vector3::x();
        pose2(mid.x, mid.y, x.y.atan2(x.x))
    }

    /// Whether the robot is off its feet (a recorded motion started and it has not stood up
    /// again): the Nao frame is then the one captured at the motion's start.
    pub fn off_feet(&self) -> bool {
        self.off_feet.is_some()
    }

    /// The last error the physics or the walking engine reported, if any.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }
}

impl Body for DynamicBody {
    fn joint_angles(&self) -> &[f64] {
        &self.q
    }
    fn targets(&self) -> &[f64] {
        &self.targets
    }
    fn targets_mut(&mut self) -> &mut [f64] {
        &mut self.targets
    }
    fn encoder_offsets(&self) -> &[f64] {
        &self.offsets
    }
    fn servo(&mut self, _model: &RobotModel, _dt: f64) {
        // the joint controllers servo the (offset) encoder reading to the command, so the
        // motors aim at command − offset; they move during the physics step
        let aim: Vec<f64> = self.targets.iter().zip(&self.offsets).map(|(t, o)| t - o).collect();
        if let Err(e) = self.nao.set_targets(&aim) {
            self.error = Some(e.to_string());
        }
        if let Some(w) = self.walker.as_mut() {
            w.set_upper_body(&aim);
        }
    }
    fn held_angles(&self) -> &[f64] {
        &self.q
    }
    fn walk(&mut self, step: Option<&WalkStep>, _legs: Option<JointAngles>, standing: bool) {
        self.command = step.map_or([0.0; 3], |s| s.command);
        self.walking = standing && self.walker.is_some();
        match (standing, self.off_feet.is_some()) {
            (false, false) if !self.fallen() => {
                // a recorded motion starts: capture the Nao frame, the bow's tilt is no fall;
                // the motion owns the legs now, so a walk-to under way ends
                if let Some(w) = self.walker.as_mut() {
                    w.cancel_walk_to();
                }
                self.off_feet = Some(self.soles_frame());
                self.nao.set_fall_manager(false);
            }
            (true, true) => {
                self.off_feet = None;
                self.nao.set_fall_manager(true);
            }
            _ => {}
        }
        if self.off_feet.is_some() {
            let s = self.nao.sensors();
            let tilt = (s.roll.cos() * s.pitch.cos()).clamp(-1.0, 1.0).acos();
            let fall = &crate::dynamic::motion::dynamic_postures().fall;
            self.tilted_cycles = if tilt > fall.tilt { self.tilted_cycles.saturating_add(1) } else { 0 };
            if f64::from(self.tilted_cycles) * self.nao.params().cycle >= fall.hold_s
                && self.tilted_cycles > 0
            {
                self.fell_off_feet = true;
            }
        } else {
            self.tilted_cycles = 0;
        }
    }
    fn walk_to(&mut self, goal: [f64; 3]) -> bool {
        let Some(w) = self.walker.as_mut() else { return false };
        if let Err(e) = w.walk_to(goal[0], goal[1], goal[2]) {
            self.error = Some(e.to_string());
        }
        true
    }
    fn legs_walking(&self) -> bool {
        self.walking && self.walker.as_ref().is_some_and(Walker::walking)
    }
    fn displace(&mut self, _slip: [f64; 2]) {
        // the physics moves the robot: nothing is displaced by decree
    }
    fn nao_in_room(&self) -> [f64; 3] {
        let f = self.off_feet.unwrap_or_else(|| self.soles_frame());
        let x = f.rotation * Vector3::x();
        [f.translation.x, f.translation.y, x.y.atan2(x.x)]
    }
    fn nao_from_torso(&self, model: &RobotModel, q: &[f64], _tilt: &Tilt) -> Isometry3<f64> {
        let Some(room_from_nao) = self.off_feet else { return nao_from_torso_by_legs(model, q) };
        let (roll, pitch) = self.board_angles();
        let floor = crate::dynamic::motion::design::floor_from_torso(model, q, roll, pitch);
        // x, y and heading relative to the captured frame: the odometry (the truth)
        let rel = room_from_nao.inverse() * self.torso;
        let x = rel.rotation * Vector3::x();
        let (tx, ty) = (rel.translation.x, rel.translation.y);
        let yaw = x.y.atan2(x.x);
        pose2(tx, ty, yaw) * floor
    }
    fn room_from_torso(&self, _model: &RobotModel, _tilt: &Tilt) -> Isometry3<f64> {
        self.torso
    }
    fn room_from_links(&self, _model: &RobotModel, _tilt: &Tilt) -> Vec<Isometry3<f64>> {
        self.links.clone()
    }
    fn step_physics(
        &mut self,
        physics: &mut Physics,
        _links: &[Isometry3<f64>],
        _held: Option<(usize, Isometry3<f64>)>,
    ) {
        // the phase solver (`[dynamic.phase_solver]`): its cheap setting only while the walking
        // engine holds the legs and the hand is open; standing still unless `standing` is off,
        // stepping unless `stepping` is off (a walk-to only with `walk_to`)
        let ps = &self.nao.params().phase_solver;
        let (walk_to, standing, stepping) = (ps.walk_to, ps.standing, ps.stepping);
        let cheap = self.walking
            && !self.nao.hand_closed()
            && self.walker.as_ref().is_some_and(|w| {
                if w.walking() {
                    stepping && (walk_to || !w.walking_to())
                } else {
                    standing
                }
            });
        self.nao.set_cheap_solver(physics.world_mut(), cheap);
        let result = match (self.walking, self.walker.as_mut()) {
            (true, Some(w)) => {
                let [vx, vy, vt] = self.command;
                match w.cycle(&mut self.nao, physics.world_mut(), WalkCommand::new(vx, vy, vt)) {
                    Ok(out) => {
                        // the legs' targets are the engine's: a recorded motion starts from them
                        for (t, (o, a)) in self.targets.iter_mut().zip(self.offsets.iter().zip(&out.targets))
                        {
                            *t = a + o;
                        }
                        Ok(())
                    }
                    Err(e) => Err(e.to_string()),
                }
            }
            _ => self.nao.cycle(physics.world_mut()).map_err(|e| e.to_string()),
        };
        physics.set_cycle_grips(self.nao.cycle_grips().grips());
        let result = result.and_then(|_| self.read(physics).map_err(|e| e.to_string()));
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
    fn fallen(&self) -> bool {
        self.nao.fallen() || self.fell_off_feet
    }
    fn fallen_truth(&self) -> bool {
        self.truth_fallen
    }
    fn sensed_up(&self) -> Option<Vector3<f64>> {
        let (roll, pitch) = self.board_angles();
        Some(nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, 0.0).inverse() * Vector3::z())
    }
    fn push(&mut self, physics: &mut Physics, impulse: Vector3<f64>) -> bool {
        self.nao.push(physics.world_mut(), impulse).is_ok()
    }
    fn center_of_mass(&self) -> Option<Vector3<f64>> {
        Some(self.com)
    }
    fn solver_cycles(&self) -> Option<[u64; 2]> {
        Some(self.nao.solver_cycles())
    }
    fn motor_temperature(&self) -> Option<f64> {
        Some(self.nao.max_temperature())
    }
    fn motor_temperatures(&self) -> Option<Vec<f64>> {
        Some(self.nao.temperatures())
    }
    fn motor_heat(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        Some(self.nao.motor_heat())
    }
    fn set_motor_heat(
        &mut self,
        winding: &[f64],
        housing: &[f64],
    ) -> Result<(), crate::dynamic::DynamicError> {
        for (joint, (&w, &h)) in winding.iter().zip(housing).enumerate() {
            match self.nao.set_motor_heat(joint, crate::dynamic::MotorHeat { winding: w, housing: h }) {
                // a joint without a motor has no temperature to set
                Ok(()) | Err(crate::dynamic::DynamicError::NoJoint(_)) => {}
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }
}
