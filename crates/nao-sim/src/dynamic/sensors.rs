//! The robot's sensors, read from the physics once per 10 ms cycle.
//!
//! - **Encoders**: each joint's angle from its two bodies' relative rotation, plus Gaussian
//!   noise ([`DynamicParams::encoder_noise`]), quantised to [`DynamicParams::encoder_lsb`].
//! - **Inertial unit**: the torso body's angular velocity (gyrometer) and the specific force
//!   `a − g` at the torso frame's origin (accelerometer, `a` the change of its velocity over
//!   the cycle), each with its noise, as the robot's [`InertialBoard`] measures them: in the
//!   board's frame, mounted in the torso with the drawn robot's error, the accelerometer with
//!   its gains ([`DynamicNao::set_imu_errors`], drawn per robot in
//!   [`crate::world::variation`]; exact until set). [`DynamicSensors::roll`] and
//!   [`DynamicSensors::pitch`] are the board's torso angles (NAOqi `AngleX`, `AngleY`), fused
//!   from its accelerometer and gyrometer. Everything the robot's software reads of its
//!   attitude comes from here — the fall manager ([`DynamicNao::fallen`]), the walking
//!   engine's measured ZMP ([`super::walker::Walker::measured_zmp`]), the pick-up controller's
//!   floor off the feet; the torso's true attitude is the simulator's
//!   ([`DynamicNao::true_tilt`], for analysis only).
//! - **Foot force sensors**: every contact point of a sole collider, its normal impulse over
//!   the step (a force, N), shared among the foot's four FSRs by bilinear weights over the
//!   rectangle the FSRs span (a point outside is clamped onto the rectangle's edge, so the
//!   sum is kept and each reading stays ≥ 0), averaged over the cycle's physics steps.
//!
//! **The fall manager** (in [`DynamicNao`], NAOqi's ALMotion fall manager) latches "fallen"
//! when the board's torso tilt, `acos(cos AngleX · cos AngleY)`, exceeds
//! [`DynamicParams::fall_tilt`]. Aldebaran documents the fall manager's idea, not its numbers:
//! "look at both the support polygon and the Center Of Mass (COM) of the robot. If the COM is
//! detected out of the support polygon, the fall manager process is activated", and "The fall
//! manager reflex is only activated when at least one foot touch the ground (based on ALFsr)"
//! (doc.aldebaran.com/2-1/naoqi/motion/reflexes-fall-manager.html). The tilt threshold is
//! ours (one parameter, 0.75 rad) and replaces the COM test; the foot-contact gate is not
//! modelled (a robot whose feet leave the floor before the tilt is reached would otherwise
//! never be reported). The truth's own "fallen" (the torso's true tilt beyond the same
//! threshold, [`crate::world::World::fallen`]) is kept apart for the experiment's statistics.
//!
//! Measured (`cargo test --release -p nao-sim --test dynamic the_fall_manager_reads_the_board`):
//! after an 8 N·s forward push the exact board calls the fall at 0.15 s, the cycle the true
//! tilt passes 0.75 rad; a board mounted 0.3 rad pitched forward at 0.06 s, backward at
//! 0.20 s; the FSRs read 0 N at 0.15 s (the feet are off the floor: a foot-contact gate
//! checked at the crossing would miss this fall). In the experiment (`naopick trial --seed N
//! --physics dynamic --json`, seeds 1–5, the drawn 0.003 rad board) reading the board instead
//! of the truth changed only the time the controller is told of the stand-up falls of seeds
//! 4 and 5 (0.07 s later: the fusion's lag); the outcomes are the same.

use nalgebra::{Point3, UnitQuaternion, Vector2, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rapier3d::prelude::*;

use super::body::RobotBodies;
#[cfg(doc)]
use super::DynamicNao;
use super::{from_vec, to_iso, DynamicError, DynamicParams};

/// The four force sensors of one foot, N: front-left, front-right, rear-left, rear-right.
pub type FootFsr = [f64; 4];

/// What the robot senses, read at the end of a cycle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DynamicSensors {
    /// Encoder readings, rad, indexed like the model's joints (0 for fixed joints).
    pub encoders: Vec<f64>,
    /// Gyrometer, rad/s, as the board reads it (its frame, which the robot's software takes
    /// for the torso's), with its noise.
    pub gyro: Vector3<f64>,
    /// Accelerometer (specific force), m/s², as the board reads it (its frame and gains, with
    /// its noise): about (0, 0, +9.81) standing still.
    pub accel: Vector3<f64>,
    /// The board's torso roll (NAOqi `AngleX`, about the room's x seen from the torso), rad:
    /// [`InertialBoard::angles`], not the truth.
    pub roll: f64,
    /// The board's torso pitch (NAOqi `AngleY`, positive leaning forward), rad.
    pub pitch: f64,
    /// The feet's force sensors, N, left foot then right foot.
    pub fsr: [FootFsr; 2],
    /// Motor temperatures, °C, indexed like the model's joints (0 for joints without a motor;
    /// NAOqi `Device/SubDeviceList/<Joint>/Temperature/Sensor/Value`), from the thermal model
    /// ([`super::thermal`]).
    pub temperatures: Vec<f64>,
}

impl DynamicSensors {
    /// The sum of a foot's four FSRs, N.
    pub fn foot_total(&self, side: usize) -> f64 {
        self.fsr.get(side).map_or(0.0, |f| f.iter().sum())
    }

    /// The sum of all eight FSRs, N.
    pub fn fsr_total(&self) -> f64 {
        self.foot_total(0) + self.foot_total(1)
    }
}

/// The sensors' state between cycles.
#[derive(Clone, Debug)]
pub(crate) struct SensorState {
    rng: ChaCha8Rng,
    fsr_sum: [FootFsr; 2],
    fsr_steps: usize,
    prev_velocity: Option<Vector3<f64>>,
    /// The torso's attitude at the last reading (the gyrometer's cycle mean).
    prev_rotation: Option<UnitQuaternion<f64>>,
    cycle_time: f64,
    latest: DynamicSensors,
    /// The true joint angles of the last reading (model-indexed), for the motors' heating.
    angles: Vec<f64>,
    /// The inertial board (exact until [`DynamicNao::set_imu_errors`]).
    board: InertialBoard,
    /// The last gyrometer and accelerometer readings in the torso frame (with their noise),
    /// to restart the board when its errors are set.
    torso_gyro: Vector3<f64>,
    torso_accel: Vector3<f64>,
    /// The torso's true tilt from the vertical at the last reading, rad (the truth).
    true_tilt: f64,
}

fn normal(rng: &mut ChaCha8Rng, sigma: f64) -> f64 {
    if sigma > 0.0 {
        let z: f64 = StandardNormal.sample(rng);
        z * sigma
    } else {
        0.0
    }
}

impl SensorState {
    pub(crate) fn new(bodies: &RobotBodies, seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            fsr_sum: [[0.0; 4]; 2],
            fsr_steps: 0,
            prev_velocity: None,
            prev_rotation: None,
            cycle_time: 0.0,
            latest: DynamicSensors {
                encoders: vec![0.0; bodies.joints.len()],
                temperatures: vec![0.0; bodies.joints.len()],
                ..Default::default()
            },
            angles: vec![0.0; bodies.joints.len()],
            board: InertialBoard::new(ImuErrors::EXACT, 0.5),
            torso_gyro: Vector3::zeros(),
            torso_accel: Vector3::zeros(),
            true_tilt: 0.0,
        }
    }

    /// Replaces the inertial board (new errors): it restarts from the last readings, so the
    /// current reading is already the new board's.
    fn set_board(&mut self, errors: ImuErrors, fusion_time: f64) {
        self.board = InertialBoard::new(errors, fusion_time);
        self.board_reading(0.0);
    }

    /// Passes the torso-frame readings through the board (its frame, gains and fusion over
    /// `dt` s) into the reading.
    fn board_reading(&mut self, dt: f64) {
        let (accel, gyro) = self.board.measure(&self.torso_accel, &self.torso_gyro);
        self.board.fuse(&accel, &gyro, dt);
        self.latest.gyro = gyro;
        self.latest.accel = accel;
        (self.latest.roll, self.latest.pitch) = self.board.angles();
    }

    pub(crate) fn latest(&self) -> &DynamicSensors {
        &self.latest
    }

    /// The true joint angles of the last reading, rad (model-indexed).
    pub(crate) fn true_angles(&self) -> &[f64] {
        &self.angles
    }

    /// Stores the motors' temperatures in the reading.
    pub(crate) fn set_temperatures(&mut self, temperatures: Vec<f64>) {
        self.latest.temperatures = temperatures;
    }

    /// Starts a new FSR average (after a cycle's reading).
    pub(crate) fn begin_cycle(&mut self) {
        self.fsr_sum = [[0.0; 4]; 2];
        self.fsr_steps = 0;
        self.cycle_time = 0.0;
    }

    /// Adds the sole contacts of the step just taken.
    pub(crate) fn accumulate_fsr(&mut self, world: &PhysicsWorld, bodies: &RobotBodies, dt: f64) {
        for (side, sole) in bodies.soles.iter().enumerate() {
            let f = &sole.fsr;
            let (xf, xr) = ((f[0].x + f[1].x) / 2.0, (f[2].x + f[3].x) / 2.0);
            let (yl, yr) = ((f[0].y + f[2].y) / 2.0, (f[1].y + f[3].y) / 2.0);
            for pair in world.contact_pairs_with(sole.collider) {
                let first = pair.collider1 == sole.collider;
                for m in pair.solver_manifolds() {
                    for p in &m.points {
                        if p.data.impulse.is_nan() || p.data.impulse <= 0.0 {
                            continue;
                        }
                        let local = from_vec(if first { p.local_p1 } else { p.local_p2 });
                        let at = sole.collider_from_sole.inverse() * Point3::from(local);
                        let force = p.data.impulse as f64 / dt;
                        let u = ((at.x - xr) / (xf - xr)).clamp(0.0, 1.0);
                        let v = ((at.y - yr) / (yl - yr)).clamp(0.0, 1.0);
                        let w = [u * v, u * (1.0 - v), (1.0 - u) * v, (1.0 - u) * (1.0 - v)];
                        for (s, wk) in self.fsr_sum[side].iter_mut().zip(w) {
                            *s += force * wk;
                        }
                    }
                }
            }
        }
        self.fsr_steps += 1;
        self.cycle_time += dt;
    }

    /// Reads the encoders and the inertial unit, and closes the cycle's FSR average.
    pub(crate) fn read(
        &mut self,
        world: &PhysicsWorld,
        bodies: &RobotBodies,
        params: &DynamicParams,
    ) -> Result<(), DynamicError> {
        let angles = bodies.joint_angles(world)?;
        let lsb = params.encoder_lsb;
        for (k, (out, a)) in self.latest.encoders.iter_mut().zip(&angles).enumerate() {
            *out = if bodies.joints[k].is_some() {
                ((a + normal(&mut self.rng, params.encoder_noise)) / lsb).round() * lsb
            } else {
                0.0
            };
        }
        self.angles = angles;
        let torso = world.bodies.get(bodies.torso_handle()).ok_or(DynamicError::Removed("torso"))?;
        let pose = to_iso(torso.position());
        let r = pose.rotation;
        let w = from_vec(torso.angvel());
        let v = from_vec(torso.velocity_at_point(torso.position().translation));
        let g = Vector3::new(0.0, 0.0, -params.gravity);
        let a = match self.prev_velocity {
            Some(prev) if self.cycle_time > 0.0 => (v - prev) / self.cycle_time,
            _ => Vector3::zeros(),
        };
        self.prev_velocity = Some(v);
        let noise3 =
            |rng: &mut ChaCha8Rng, s: f64| Vector3::new(normal(rng, s), normal(rng, s), normal(rng, s));
        // the gyrometer's reading is the cycle's mean angular velocity (the rotation since the
        // last reading over the cycle, torso frame), as a band-limited MEMS gyro's filtered
        // output is: the instantaneous velocity sampled every 10 ms aliases the solver's
        // micro-vibration of the resting robot into a steady rate the fusion integrates
        // (measured, the nominal kneeling robot at rest: board 0.55° off the true tilt with
        // instantaneous samples)
        let mean_w = match self.prev_rotation {
            Some(prev) if self.cycle_time > 0.0 => (prev.inverse() * r).scaled_axis() / self.cycle_time,
            _ => r.inverse() * w,
        };
        self.prev_rotation = Some(r);
        self.torso_gyro = mean_w + noise3(&mut self.rng, params.gyro_noise);
        self.torso_accel = r.inverse() * (a - g) + noise3(&mut self.rng, params.accel_noise);
        // the truth, for the simulator only: the torso z axis against the room's
        self.true_tilt = (r * Vector3::z()).z.clamp(-1.0, 1.0).acos();
        self.board.fusion_time = params.board_fusion_time;
        // the first reading (at insertion, before any cycle) starts the board at rest
        let dt = if self.cycle_time > 0.0 { params.cycle } else { 0.0 };
        self.board_reading(dt);
        if self.fsr_steps > 0 {
            let n = self.fsr_steps as f64;
            for (out, sum) in self.latest.fsr.iter_mut().zip(&self.fsr_sum) {
                for (o, s) in out.iter_mut().zip(sum) {
                    *o = s / n;
                }
            }
        }
        Ok(())
    }
}

/// The inertial board of a [`DynamicNao`] (here, beside the board, so that the robot's core
/// keeps to its bodies and motors).
impl super::DynamicNao {
    /// Sets the inertial board's errors (the drawn robot's mounting and gains,
    /// [`crate::world::variation`]); the board restarts at rest from the last reading, so
    /// [`DynamicNao::sensors`] reads through the new board at once. Exact at insertion.
    pub fn set_imu_errors(&mut self, errors: ImuErrors) {
        let fusion_time = self.params.board_fusion_time;
        self.sensors.set_board(errors, fusion_time);
    }

    /// The inertial board's errors.
    pub fn imu_errors(&self) -> &ImuErrors {
        self.sensors.board.errors()
    }

    /// Ground truth: the torso's tilt from the vertical at the last reading, rad (the angle
    /// between the torso's z axis and the room's). For the simulator's bookkeeping and analysis:
    /// the robot's software reads [`DynamicSensors::roll`] and [`DynamicSensors::pitch`].
    pub fn true_tilt(&self) -> f64 {
        self.sensors.true_tilt
    }
}

/// How one robot's inertial board differs from the ideal one (drawn per robot,
/// [`crate::world::variation`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuErrors {
    /// The board's mounting in the torso: a vector in the board's frame is
    /// `torso_from_board * v` in the torso's.
    pub torso_from_board: UnitQuaternion<f64>,
    /// Each accelerometer axis's gain (1: exact), board frame.
    pub accel_gain: Vector3<f64>,
}

impl ImuErrors {
    /// An ideal board: mounted exactly on the torso frame, exact gains.
    pub const EXACT: Self = Self {
        torso_from_board: UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(1.0, 0.0, 0.0, 0.0)),
        accel_gain: Vector3::new(1.0, 1.0, 1.0),
    };
}

impl Default for ImuErrors {
    fn default() -> Self {
        Self::EXACT
    }
}

/// The inertial board's torso-angle algorithm (NAOqi `AngleX`, `AngleY`): a complementary
/// filter of the up direction in the board's frame, propagated by the gyrometer and pulled
/// towards the accelerometer's specific force with a time constant
/// ([`super::DynamicParams::board_fusion_time`]); both
/// sensors read in the board's frame, the accelerometer with its gains. At rest it returns the
/// accelerometer's angle of the board, so a mounting or gain error is a tilt error; the robot's
/// software takes the angles as the torso's.
#[derive(Clone, Debug)]
pub struct InertialBoard {
    errors: ImuErrors,
    /// The fusion's time constant, s.
    fusion_time: f64,
    /// The up direction estimated in the board's frame (None before the first reading).
    up: Option<Vector3<f64>>,
}

impl InertialBoard {
    /// A board with these errors and fusion time constant `fusion_time` s (> 0,
    /// [`super::DynamicParams::board_fusion_time`]), before its first reading.
    pub fn new(errors: ImuErrors, fusion_time: f64) -> Self {
        Self { errors, fusion_time, up: None }
    }

    /// The board's errors.
    pub fn errors(&self) -> &ImuErrors {
        &self.errors
    }

    /// One cycle of `dt` s with the specific force (m/s²) and the angular velocity (rad/s) in
    /// the torso frame: [`Self::measure`] then [`Self::fuse`]. A non-finite or zero reading
    /// leaves the estimate as it was.
    pub fn update(&mut self, accel_in_torso: &Vector3<f64>, gyro_in_torso: &Vector3<f64>, dt: f64) {
        let (f, w) = self.measure(accel_in_torso, gyro_in_torso);
        self.fuse(&f, &w, dt);
    }

    /// What the board's sensors read of a specific force and an angular velocity given in the
    /// torso frame: (accelerometer, gyrometer), in the board's frame, the accelerometer with
    /// its gains.
    pub fn measure(
        &self,
        accel_in_torso: &Vector3<f64>,
        gyro_in_torso: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let board_from_torso = self.errors.torso_from_board.inverse();
        let f = (board_from_torso * accel_in_torso).component_mul(&self.errors.accel_gain);
        (f, board_from_torso * gyro_in_torso)
    }

    /// One cycle of `dt` s of the fusion with the board's own readings ([`Self::measure`]).
    /// A non-finite or zero reading leaves the estimate as it was.
    pub fn fuse(&mut self, f: &Vector3<f64>, w: &Vector3<f64>, dt: f64) {
        let n = f.norm();
        if !(n.is_finite() && n > 1e-9 && w.iter().all(|v| v.is_finite()) && dt.is_finite() && dt >= 0.0) {
            return;
        }
        let measured = f / n;
        let up = match self.up {
            None => measured,
            Some(up) => {
                // a direction fixed in the room, seen from the turning board: du/dt = −ω × u
                let predicted = up - w.cross(&up) * dt;
                // a time constant that is not > 0 (or NaN) trusts the accelerometer alone
                let k = if self.fusion_time > 0.0 { (dt / self.fusion_time).clamp(0.0, 1.0) } else { 1.0 };
                let fused = predicted * (1.0 - k) + measured * k;
                fused.try_normalize(1e-12).unwrap_or(measured)
            }
        };
        self.up = Some(up);
    }

    /// (`AngleX`, `AngleY`), rad: the board's roll and pitch (positive leaning forward) from
    /// its up estimate, in [`DynamicSensors::roll`]'s convention; (0, 0) before a reading.
    pub fn angles(&self) -> (f64, f64) {
        let Some(u) = self.up else { return (0.0, 0.0) };
        (u.y.atan2(u.z), (-u.x).atan2(Vector2::new(u.y, u.z).norm()))
    }
}

#[cfg(test)]
mod board_tests {
    use super::*;

    fn up_of(roll: f64, pitch: f64) -> Vector3<f64> {
        // the room's z seen from a torso at (roll, pitch): the third row of room_from_torso
        let r = UnitQuaternion::from_euler_angles(roll, pitch, 0.0);
        r.inverse() * Vector3::z()
    }

    #[test]
    fn an_exact_board_at_rest_reads_the_attitude() {
        let mut b = InertialBoard::new(ImuErrors::EXACT, 0.5);
        b.update(&(up_of(0.1, 1.05) * 9.81), &Vector3::zeros(), 0.01);
        let (x, y) = b.angles();
        assert!((x - 0.1).abs() < 1e-9 && (y - 1.05).abs() < 1e-9, "{x} {y}");
    }

    #[test]
    fn a_board_without_a_usable_time_constant_trusts_the_accelerometer() {
        for t in [0.0, -1.0, f64::NAN] {
            let mut b = InertialBoard::new(ImuErrors::EXACT, t);
            b.update(&(up_of(0.0, 0.2) * 9.81), &Vector3::zeros(), 0.01);
            b.update(&(up_of(0.0, 0.4) * 9.81), &Vector3::new(0.0, 5.0, 0.0), 0.01);
            let (x, y) = b.angles();
            assert!(x.abs() < 1e-9 && (y - 0.4).abs() < 1e-9, "{t}: {x} {y}");
        }
        // and DynamicParams refuses it
        let p = super::super::DynamicParams { board_fusion_time: 0.0, ..Default::default() };
        assert!(p.validate().is_err());
    }

    #[test]
    fn a_tilted_board_reads_its_own_tilt_and_follows_a_turn() {
        let mount = UnitQuaternion::from_euler_angles(0.0, 0.01, 0.0);
        let mut b = InertialBoard::new(ImuErrors { torso_from_board: mount, ..ImuErrors::EXACT }, 0.5);
        b.update(&(up_of(0.0, 0.5) * 9.81), &Vector3::zeros(), 0.01);
        assert!((b.angles().1 - 0.51).abs() < 1e-6, "{:?}", b.angles());
        // pitching forward at 1 rad/s for 0.1 s with an accelerometer that lags (still 0.5):
        // the gyrometer carries the estimate most of the way
        for _ in 0..10 {
            b.update(&(up_of(0.0, 0.5) * 9.81), &Vector3::new(0.0, 1.0, 0.0), 0.01);
        }
        let y = b.angles().1;
        assert!(y > 0.58 && y < 0.61, "{y}");
        // bad readings change nothing
        b.update(&Vector3::new(f64::NAN, 0.0, 9.81), &Vector3::zeros(), 0.01);
        assert_eq!(b.angles().1, y);
    }
}
