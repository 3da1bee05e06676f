//! The world as the controller sees it: nao-control's [`Robot`](nao_control::robot::Robot) trait — sensed state from
//! the encoders (noise, offsets) and commands routed to the stages.
//!
//! With the rigid-body robot (`--physics dynamic`) the recorded motions are the dynamic
//! robot's keyframes ([`super::motions::dynamic_motion`]: the kneeling bow for BowDown), the
//! hand moves are Cartesian paths of the thumb ([`crate::dynamic::hand_path`], the IK of the
//! path's point every cycle, joint targets the motors track), and lifting the support arm raises the left
//! hand by shoulder pitch ([`crate::dynamic::motion::design::support_arm_lift`]) so the
//! physics tilts the robot. Off its feet the soles point backwards, so the sensed right-leg
//! frame (the controller's floor, eq. 3.16) is the right sole's place in the Nao frame as the
//! robot stood, carried by the off-feet Nao frame (see `dynamic_body.rs`).

use super::{encoder_reading, PhysicsMode, Posture, World};
use crate::dynamic::hand_path::HandPath;
use crate::model::RIGHT_ARM;
use crate::world::motions::Motions;
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use nao_control::robot::{CameraFrame, CameraId, Motion, Robot, SensedState};
use nao_geom::frames::{Camera, Hand, Isometry, Nao, Point3, RightLeg, Torso};
use nao_vision::YuyvFrame;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

fn typed<A, B>(iso: Isometry3<f64>) -> Isometry<A, B> {
    Isometry::wrap(iso)
}

/// The rigid robot's roll of the hand about its x axis (§5.5's "rotating the arm about −Φ")
/// with the thumb tip held where the servo left it: every cycle the oriented IK places the
/// thumb at `thumb` with the hand's z axis turned by the roll's angle so far. The thesis says
/// only that the arm is rotated until its y axis is parallel to the floor; a roll of the
/// wrist alone turns the thumb, 42 mm off the wrist's axis, about that axis and throws the
/// servo's result away (the bowed hand's Φ is 1.0–1.5 rad: the thumb swung 40–90 mm, through
/// the cube, `examples/servo_trace.rs`). Ours, not the thesis's.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct HandRoll {
    /// The thumb tip in the torso frame (sensed when the roll began), m.
    thumb: Vector3<f64>,
    /// The hand's (`r_gripper`) orientation in the torso frame when the roll began (sensed).
    hand: UnitQuaternion<f64>,
    /// The roll about the hand's x axis, rad.
    angle: f64,
    /// When it began, s.
    t0: f64,
    /// How long it takes, s.
    duration: f64,
}

impl World {
    /// The nominal model's inverse kinematics for the right thumb at `target` (torso frame),
    /// the hand's z axis towards `up` where it can, seeded with the arm's targets.
    fn hand_ik(&self, target: Vector3<f64>, up: Vector3<f64>) -> Result<Vec<f64>, crate::model::ModelError> {
        let seed = match self.motions.rest() {
            Some(rest) if self.kneel_weight() > 0.0 && !self.motions.playing() => rest,
            _ => self.body.targets(),
        };
        self.nominal
            .ik_right_thumb_oriented(target, Some(up), seed)
            .or_else(|_| self.nominal.ik_right_thumb(target, seed))
    }

    /// One cycle of a Cartesian hand move's inverse kinematics, seeded with the arm's targets:
    /// the oriented solution ([`World::hand_ik`]) unless it moves an arm joint by more than
    /// `[arm] ik_step_max` from the targets — a jump to another branch of the arm's solutions,
    /// which swings the hand through whatever lies near it (issue 12: the bowed hand knocked
    /// the cube 61 mm away 2 cm into a move) — and then the position-only solution from the
    /// targets, the nearest one (as ALMotion's Cartesian control follows the arm continuously).
    fn hand_ik_continuous(
        &self,
        target: Vector3<f64>,
        up: Vector3<f64>,
    ) -> Result<Vec<f64>, crate::model::ModelError> {
        let seed = self.body.targets();
        let max = crate::dynamic::motion::dynamic_postures().arm.ik_step_max;
        match self.nominal.ik_right_thumb_oriented(target, Some(up), seed) {
            Ok(sol) if self.arm_jump(&sol, seed) <= max => Ok(sol),
            _ => self.nominal.ik_right_thumb(target, seed),
        }
    }

    /// The largest change of a right-arm joint from `seed` to `sol`, rad (a jump to another
    /// branch of the arm's solutions when it exceeds `[arm] ik_step_max`).
    fn arm_jump(&self, sol: &[f64], seed: &[f64]) -> f64 {
        RIGHT_ARM
            .iter()
            .filter_map(|n| self.model.joint(n).ok())
            .map(|k| (sol[k] - seed[k]).abs())
            .fold(0.0, f64::max)
    }

    /// Sets the right arm's joint targets from `sol` (all joints).
    fn set_right_arm(&mut self, sol: &[f64]) {
        for n in RIGHT_ARM {
            if let Ok(k) = self.model.joint(n) {
                self.body.targets_mut()[k] = sol[k];
            }
        }
    }

    /// The room's up direction in the torso frame as the robot senses it (the rigid-body
    /// robot's inertial board; the kinematic body's true attitude, its idealisation).
    /// Measured on the rigid-body robot (`naopick trial --seed N --physics dynamic`, seeds
    /// 1–5): against the true up, the grasps of seeds 1 and 3 change (the board misjudges the
    /// bowed torso by about 1°, so the palm meets the cube differently), seeds 2, 4, 5 not.
    fn sensed_up(&self) -> Vector3<f64> {
        self.body.sensed_up().unwrap_or_else(|| self.room_from_torso().rotation.inverse() * Vector3::z())
    }

    /// The right thumb in the torso frame as the robot senses it (the nominal model's forward
    /// kinematics of the encoder readings).
    fn sensed_thumb(&self) -> Vector3<f64> {
        let read: Vec<f64> =
            self.body.joint_angles().iter().zip(self.body.encoder_offsets()).map(|(q, o)| q + o).collect();
        self.nominal
            .link("r_thumb_tip")
            .map(|l| self.nominal.forward(&read)[l].translation.vector)
            .unwrap_or_else(|_| Vector3::zeros())
    }

    /// One control cycle of a Cartesian hand move: the arm's targets from the inverse
    /// kinematics of the path's point now (a point the IK misses keeps the last targets); the
    /// move counts as commanded until the path ends, then settles as any arm move. A recorded
    /// motion playing ends the move (its keyframes own the arm).
    pub(super) fn advance_hand_path(&mut self) {
        if self.motions.playing() {
            self.hand_path = None;
        }
        let Some(path) = self.hand_path.clone() else { return };
        let (p, done) = path.point_at(self.t);
        let up = self.sensed_up();
        if let Ok(sol) = self.hand_ik_continuous(p, up) {
            self.set_right_arm(&sol);
        }
        self.motions.note_arm_command(self.t);
        if done {
            self.hand_path = None;
        }
    }

    /// One control cycle of a held-thumb roll ([`HandRoll`]): the arm's targets from the oriented
    /// IK of the roll so far; a cycle whose solution would jump an arm joint by more than
    /// `[arm] ik_step_max` keeps the last targets. A recorded motion or a hand move ends it.
    pub(super) fn advance_hand_roll(&mut self) {
        if self.motions.playing() || self.hand_path.is_some() {
            self.hand_roll = None;
        }
        let Some(roll) = self.hand_roll.clone() else { return };
        let a = if roll.duration > 0.0 { ((self.t - roll.t0) / roll.duration).clamp(0.0, 1.0) } else { 1.0 };
        let z =
            roll.hand * (UnitQuaternion::from_axis_angle(&Vector3::x_axis(), roll.angle * a) * Vector3::z());
        let seed = self.body.targets();
        let max = crate::dynamic::motion::dynamic_postures().arm.ik_step_max;
        if let Ok(sol) = self.nominal.ik_right_thumb_oriented(roll.thumb, Some(z), seed) {
            if self.arm_jump(&sol, seed) <= max {
                self.set_right_arm(&sol);
            }
        }
        self.motions.note_arm_command(self.t);
        if a >= 1.0 {
            self.hand_roll = None;
        }
    }

    /// The kinematic body's roll of the hand by `angle` about its x axis with the thumb tip
    /// held where it is sensed ([`HandRoll`]'s geometry, made in one command): the oriented IK
    /// followed in steps of at most `[arm] ik_step_max` of roll, each seeded with the last, so
    /// the arm stays on its branch. `None` when a step misses the thumb or jumps an arm joint
    /// by more than π/4, or when the arm cannot level the hand that way (its y axis ends no
    /// nearer the floor's plane than it began, as on the flat feet, where the held-thumb IK
    /// tilts the hand further): then the wrist alone turns, as before. Without it the
    /// kinematic roll turned the thumb about the wrist's axis, the approach's IK turned the
    /// hand back, and the thumb closed ~2 cm from where the servo had left it (the kneeling
    /// world's missed closes, `examples/kneel_closes.rs`).
    fn held_thumb_roll(&self, angle: f64) -> Option<Vec<f64>> {
        let up = self.sensed_up();
        let tilt = |q: &[f64]| {
            let hand = self.nominal.link("r_gripper").map(|l| self.nominal.forward(q)[l].rotation).ok()?;
            Some((hand * Vector3::y()).dot(&up).abs())
        };
        let hand = self.sensed_hand().rotation;
        let thumb = self.sensed_thumb();
        let max = crate::dynamic::motion::dynamic_postures().arm.ik_step_max.max(1e-3);
        let n = (angle.abs() / max).ceil().clamp(1.0, 200.0) as usize;
        let mut q = self.body.targets().to_vec();
        for i in 1..=n {
            let a = angle * i as f64 / n as f64;
            let z = hand * (UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a) * Vector3::z());
            let sol = self.nominal.ik_right_thumb_oriented(thumb, Some(z), &q).ok()?;
            if self.arm_jump(&sol, &q) > std::f64::consts::FRAC_PI_4 {
                return None;
            }
            q = sol;
        }
        (tilt(&q)? < tilt(self.body.targets())?).then_some(q)
    }

    /// The sensed hand (`r_gripper`) in the torso frame (the nominal model's forward
    /// kinematics of the encoder readings).
    fn sensed_hand(&self) -> Isometry3<f64> {
        let read: Vec<f64> =
            self.body.joint_angles().iter().zip(self.body.encoder_offsets()).map(|(q, o)| q + o).collect();
        self.nominal
            .link("r_gripper")
            .map(|l| self.nominal.forward(&read)[l])
            .unwrap_or_else(|_| Isometry3::identity())
    }

    /// True while a right-arm joint's reading is off its command (the arm still moving).
    fn arm_moving(&self) -> bool {
        let (targets, offsets, q) =
            (self.body.targets(), self.body.encoder_offsets(), self.body.held_angles());
        let tol = self.params.body.settled_tolerance;
        let off = RIGHT_ARM
            .iter()
            .filter_map(|n| self.model.joint(n).ok())
            .any(|k| (targets[k] - offsets[k] - q[k]).abs() > tol);
        // the rigid robot's arm can be blocked by a contact: the move ends after its time
        let limit = crate::dynamic::motion::dynamic_postures().arm.settle_s;
        off && (self.params.physics != PhysicsMode::Dynamic || self.motions.arm_within(self.t, limit))
    }

    /// How far the kinematic body is on its knees ([`super::Tilt::kneel`],
    /// [`Motions::kneel`]): always 0 unless `motions.kneeling`.
    pub(super) fn kneel_weight(&self) -> f64 {
        if self.params.motions.kneeling && self.params.physics == PhysicsMode::Kinematic {
            self.motions.kneel(self.t)
        } else {
            0.0
        }
    }

    /// True when the robot is off its feet: the rigid-body robot while a recorded motion plays
    /// or its end posture is not standing (its Nao frame is then the one captured at the
    /// motion's start), the kinematic one while it kneels or goes to or from its knees (its Nao
    /// frame stays where it stood).
    fn off_feet(&self) -> bool {
        match self.params.physics {
            PhysicsMode::Dynamic => self.motions.playing() || self.motions.posture() != Posture::Standing,
            PhysicsMode::Kinematic => self.kneel_weight() > 0.0,
        }
    }

    /// The right sole in the Nao frame of the standing posture (forward kinematics of the
    /// nominal model, as the robot's software computes it).
    fn nao_from_right_sole_standing(&self) -> Isometry3<f64> {
        let q = super::standing(&self.nominal);
        let r = self
            .nominal
            .link("r_sole")
            .map(|l| self.nominal.forward(&q)[l])
            .unwrap_or_else(|_| Isometry3::identity());
        super::body::nao_from_torso_by_legs(&self.nominal, &q) * r
    }

    fn set_target(&mut self, joint: &str, value: f64) {
        if let (Ok(k), true) = (self.model.joint(joint), value.is_finite()) {
            let (lo, hi) = self.model.joints()[k].limits;
            self.body.targets_mut()[k] = value.clamp(lo, hi);
        }
    }
}

impl Robot for World {
    fn time(&self) -> f64 {
        self.t
    }
    fn camera_frame(&self, camera: CameraId) -> Option<CameraFrame<'_>> {
        // the top camera is rendered on demand by `render_top` (the controller uses the bottom one)
        let stream = if camera == CameraId::Top { &self.top } else { &self.bottom };
        let timestamp = stream.time()?;
        Some(CameraFrame {
            image: YuyvFrame::new(stream.frame()).ok()?,
            timestamp,
            sequence: stream.sequence(),
        })
    }
    fn sensed(&self) -> SensedState {
        // Sensing draws noise, but the trait's sensed() takes &self: use a derived generator
        // seeded from the world's state so the run stays deterministic.
        let seed = self.bottom.sequence().wrapping_mul(0x9E37_79B9) ^ (self.t * 1e4) as u64;
        let mut me = ChaCha8Rng::seed_from_u64(seed);
        let sigma = self.params.body.encoder_sigma;
        let qs = encoder_reading(self.body.joint_angles(), self.body.encoder_offsets(), sigma, &mut me);
        // the robot's own software computes with the nominal model
        let poses = self.nominal.forward(&qs);
        let link =
            |name: &str| self.nominal.link(name).map(|l| poses[l]).unwrap_or_else(|_| Isometry3::identity());
        let joint = |name: &str| self.nominal.joint(name).map(|k| qs[k]).unwrap_or(0.0);
        let nao_from_torso = self.body.nao_from_torso(&self.nominal, &qs, &self.tilt(false));
        let torso_from_right_leg = if self.off_feet() {
            nao_from_torso.inverse() * self.nao_from_right_sole_standing()
        } else {
            link("r_sole")
        };
        SensedState {
            head_yaw: joint("HeadYaw"),
            head_pitch: joint("HeadPitch"),
            torso_from_bottom_camera: typed::<Camera, Torso>(link("CameraBottom_frame")),
            torso_from_hand: typed::<Hand, Torso>(link("r_gripper")),
            torso_from_right_leg: typed::<RightLeg, Torso>(torso_from_right_leg),
            nao_from_torso: typed::<Torso, Nao>(nao_from_torso),
            moving: self.motions.playing()
                || self.gait.walking_to()
                || self.body.legs_walking()
                || self.arm_moving()
                || self.hand_path.is_some()
                || self.hand_roll.is_some(),
            fallen: self.fall_detected(),
            last_hand_target_reachable: self.reachable,
            right_hand_opening: joint("RHand"),
            max_joint_temperature: self.temperature(),
        }
    }
    fn set_head(&mut self, yaw: f64, pitch: f64) {
        self.set_target("HeadYaw", yaw);
        self.set_target("HeadPitch", pitch);
    }
    fn walk_velocity(&mut self, vx: f64, vy: f64, vtheta: f64) {
        self.gait.set_velocity(vx, vy, vtheta);
    }
    fn walk_to(&mut self, dx: f64, dy: f64, dtheta: f64) {
        if self.motions.posture() == Posture::Standing && !self.body.walk_to([dx, dy, dtheta]) {
            self.gait.walk_to([dx, dy, dtheta], self.t);
        }
    }
    fn move_hand_to(&mut self, target: Point3<Torso>) {
        // keep the palm towards the floor: the hand's z axis along the room's up, in the torso
        // frame, as the robot senses it (its inertial board)
        let up = self.sensed_up();
        // ALMotion's inverse kinematics: the nominal model
        let sol = self.hand_ik(target.coords, up);
        self.motions.note_arm_command(self.t);
        self.hand_path = None;
        self.hand_roll = None;
        match sol {
            Ok(sol) if self.params.physics == PhysicsMode::Dynamic => {
                // the rigid robot: a Cartesian move from where the thumb is (the encoders)
                let start = self.sensed_thumb();
                let arm = &crate::dynamic::motion::dynamic_postures().arm;
                self.hand_path = HandPath::with_clearance(
                    start,
                    target.coords,
                    up,
                    arm.hand_clearance,
                    arm.hand_speed,
                    self.t,
                );
                if self.hand_path.is_none() {
                    self.set_right_arm(&sol);
                }
                self.reachable = true;
            }
            Ok(sol) => {
                self.set_right_arm(&sol);
                self.reachable = true;
            }
            Err(_) => self.reachable = false,
        }
    }
    fn roll_hand(&mut self, angle: f64) {
        let roll_speed = crate::dynamic::motion::dynamic_postures().arm.roll_speed;
        if self.params.physics == PhysicsMode::Dynamic && angle.is_finite() && roll_speed > 0.0 {
            // the rigid robot: the roll with the thumb held ([`HandRoll`])
            self.hand_path = None;
            self.hand_roll = Some(HandRoll {
                thumb: self.sensed_thumb(),
                hand: self.sensed_hand().rotation,
                angle,
                t0: self.t,
                duration: angle.abs() / roll_speed,
            });
            self.motions.note_arm_command(self.t);
            return;
        }
        if angle.is_finite() {
            if let Some(sol) = self.held_thumb_roll(angle) {
                // the kinematic body: the same roll with the thumb held, followed at once
                self.set_right_arm(&sol);
                self.motions.note_arm_command(self.t);
                return;
            }
        }
        if let (Ok(k), true) = (self.model.joint("RWristYaw"), angle.is_finite()) {
            let current = self.body.targets()[k];
            self.set_target("RWristYaw", current + angle);
            self.motions.note_arm_command(self.t);
        }
    }
    fn lift_support_arm(&mut self, dz: f64) {
        self.motions.lift_support_arm(dz, self.params.motions.support_lift_max);
        let moves_the_arm = self.params.physics == PhysicsMode::Dynamic || self.kneel_weight() > 0.0;
        if self.motions.posture() != Posture::Bowed || !moves_the_arm {
            return;
        }
        // the left hand raised by shoulder pitch from the bow's end posture, the torso where
        // the robot senses it; the physics (rigid-body robot) or the kneeling contacts
        // (kinematic body, `nao_from_torso_kneeling`) then tilt the robot onto the lower hand
        let Some(rest) = self.motions.rest() else { return };
        let read: Vec<f64> =
            self.body.joint_angles().iter().zip(self.body.encoder_offsets()).map(|(q, o)| q + o).collect();
        let floor_from_torso = self.body.nao_from_torso(&self.nominal, &read, &self.tilt(false));
        let lift = self.motions.support_lift();
        if let Some(p) =
            crate::dynamic::motion::design::support_arm_lift(&self.nominal, rest, &floor_from_torso, lift)
        {
            self.set_target("LShoulderPitch", p);
        }
    }
    fn set_hand_open(&mut self, open: bool) {
        if let Ok(k) = self.model.joint("RHand") {
            self.body.targets_mut()[k] = if open { 1.0 } else { 0.0 };
        }
        let hand = self.frame_in_room("r_gripper").unwrap_or_else(Isometry3::identity);
        let cubes = self.cube_poses();
        let checks = self.grasp.set_open(open, &hand, &cubes, self.params.cubes.size, &self.params.grasp);
        let t = self.t;
        self.events.extend(checks.into_iter().map(|check| super::SimEvent::Grasp { t, check }));
    }
    fn play_motion(&mut self, motion: Motion) {
        if self.fall_detected() {
            return;
        }
        self.gait.stop();
        let from = self.body.targets().to_vec();
        if self.params.physics == PhysicsMode::Dynamic {
            // the rigid-body robot's recorded motion: its slips and falls are the physics'
            if let Some(k) = super::motions::dynamic_motion(&self.model, motion, from) {
                self.motions.start_keyframes(motion, k, self.t, [0.0; 2]);
            }
            return;
        }
        let to = Motions::target(&self.model, motion, self.params.motions.kneeling);
        let duration = Motions::duration(&self.params.motions, motion);
        let slip = if motion == Motion::BowDown {
            let s = self.params.motions.bow_sigma;
            let (a, b): (f64, f64) =
                (StandardNormal.sample(&mut self.rng), StandardNormal.sample(&mut self.rng));
            [s[0] * a, s[1] * b]
        } else {
            [0.0; 2]
        };
        self.motions.start(motion, from, to, self.t, duration, slip);
    }
}
