//! Analytic inverse and forward kinematics of the Nao's legs.
//!
//! The chain of each leg, in torso axes (NAO_FACTS §2.1, [`crate::dimensions`]):
//!
//! ```text
//! torso ─T(0, ±HipOffsetY, −HipOffsetZ)─ HipYawPitch (about (0, 1, ∓1)/√2) ─ HipRoll (x)
//!       ─ HipPitch (y) ─T(0, 0, −Thigh)─ KneePitch (y) ─T(0, 0, −Tibia)─ AnklePitch (y)
//!       ─ AnkleRoll (x) ─T(0, 0, −FootHeight)─ sole
//! ```
//!
//! Six joints place the sole anywhere (position and orientation) in the leg's workspace:
//! [`inverse`] solves all six in closed form. HipYawPitch is one motor shared by both legs
//! ("LHipYawPitch always takes the priority", NAO_FACTS §2.1), so [`inverse_with_hip_yaw_pitch`]
//! solves the other five for a given HipYawPitch: the ankle position exactly and the sole's
//! normal (its roll and pitch) exactly, leaving the sole's yaw to what that HipYawPitch gives.
//! [`legs_inverse`] does what the robot does: the left leg gets its exact solution and the
//! right leg uses the left's HipYawPitch.
//!
//! Everything is closed form (a fixed count of operations, no iteration), `no_std`, and never
//! returns NaN: a non-finite target is [`IkError::NonFinite`], a target out of reach or out of the
//! joint ranges is [`IkError::Unreachable`].

use core::f64::consts::FRAC_PI_4;
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::dimensions::{
    JointRange, FOOT_HEIGHT, HIP_OFFSET_Y, HIP_OFFSET_Z, LEFT_LEG_LIMITS, RIGHT_LEG_LIMITS, THIGH_LENGTH,
    TIBIA_LENGTH,
};

/// Tolerance on the joint ranges when checking a solution, rad (numerical slack only).
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// Which leg.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LegSide {
    /// The left leg (joints `L…`, hip at +y).
    Left,
    /// The right leg (joints `R…`, hip at −y).
    Right,
}

impl LegSide {
    /// +1 for the left leg, −1 for the right.
    pub fn sign(self) -> f64 {
        match self {
            LegSide::Left => 1.0,
            LegSide::Right => -1.0,
        }
    }

    /// The other leg.
    pub fn other(self) -> LegSide {
        match self {
            LegSide::Left => LegSide::Right,
            LegSide::Right => LegSide::Left,
        }
    }

    /// This leg's joint ranges in [`LegJoints`] order.
    pub fn limits(self) -> &'static [JointRange; 6] {
        match self {
            LegSide::Left => &LEFT_LEG_LIMITS,
            LegSide::Right => &RIGHT_LEG_LIMITS,
        }
    }

    /// The hip joint (HipYawPitch origin) in the torso frame, m.
    pub fn hip(self) -> Vector3<f64> {
        Vector3::new(0.0, self.sign() * HIP_OFFSET_Y, -HIP_OFFSET_Z)
    }
}

/// The six joint angles of one leg, radians, in chain order. As an array (see
/// [`LegJoints::to_array`]) the order is [`LegJoints::NAMES`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LegJoints {
    /// HipYawPitch (shared by both legs on the robot).
    pub hip_yaw_pitch: f64,
    /// HipRoll.
    pub hip_roll: f64,
    /// HipPitch.
    pub hip_pitch: f64,
    /// KneePitch.
    pub knee_pitch: f64,
    /// AnklePitch.
    pub ankle_pitch: f64,
    /// AnkleRoll.
    pub ankle_roll: f64,
}

impl LegJoints {
    /// Joint names without the `L`/`R` prefix, in array order.
    pub const NAMES: [&'static str; 6] =
        ["HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"];

    /// The angles in [`LegJoints::NAMES`] order.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.hip_yaw_pitch,
            self.hip_roll,
            self.hip_pitch,
            self.knee_pitch,
            self.ankle_pitch,
            self.ankle_roll,
        ]
    }

    /// Angles from an array in [`LegJoints::NAMES`] order.
    pub fn from_array(q: [f64; 6]) -> Self {
        LegJoints {
            hip_yaw_pitch: q[0],
            hip_roll: q[1],
            hip_pitch: q[2],
            knee_pitch: q[3],
            ankle_pitch: q[4],
            ankle_roll: q[5],
        }
    }
}

/// Why a leg target has no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkError {
    /// The target pose (or the given HipYawPitch) has a NaN or infinite component.
    NonFinite,
    /// The target is out of reach: `joint` is `None` when the hip–ankle distance is beyond the
    /// stretched or folded leg, or the index (in [`LegJoints::NAMES`] order) of the first joint
    /// whose solution lies outside its range; `excess` is by how much (m or rad).
    Unreachable {
        /// The leg.
        side: LegSide,
        /// The offending joint, or `None` for the distance.
        joint: Option<usize>,
        /// How far beyond the limit, m (distance) or rad (joint).
        excess: f64,
    },
}

impl core::fmt::Display for IkError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IkError::NonFinite => write!(f, "leg target is not finite"),
            IkError::Unreachable { side, joint: None, excess } => {
                write!(f, "{side:?} leg target out of reach by {excess} m")
            }
            IkError::Unreachable { side, joint: Some(j), excess } => {
                let name = LegJoints::NAMES.get(*j).copied().unwrap_or("?");
                write!(f, "{side:?} leg: {name} beyond its range by {excess} rad")
            }
        }
    }
}

// float functions without std, called through nalgebra's (libm) traits
fn atan2(y: f64, x: f64) -> f64 {
    nalgebra::RealField::atan2(y, x)
}
fn sin(x: f64) -> f64 {
    nalgebra::ComplexField::sin(x)
}
fn cos(x: f64) -> f64 {
    nalgebra::ComplexField::cos(x)
}
fn acos(x: f64) -> f64 {
    nalgebra::ComplexField::acos(x)
}
fn sqrt(x: f64) -> f64 {
    nalgebra::ComplexField::sqrt(x)
}

fn rx(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::x_axis(), a)
}

fn ry(a: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Vector3::y_axis(), a)
}

/// The pelvis rotation HipYawPitch `q` gives: about (0, 1, ∓1)/√2, i.e. Rx(∓π/4) Ry(q) Rx(±π/4).
fn pelvis(side: LegSide, q: f64) -> Rotation3<f64> {
    let s = side.sign();
    rx(-s * FRAC_PI_4) * ry(q) * rx(s * FRAC_PI_4)
}

/// Forward kinematics: the sole frame's pose in the torso frame for joint angles `q`.
pub fn forward(side: LegSide, q: &LegJoints) -> Isometry3<f64> {
    let t = |z: f64| Isometry3::from_parts(Translation3::new(0.0, 0.0, z), UnitQuaternion::identity());
    let rot = |r: Rotation3<f64>| {
        Isometry3::from_parts(Translation3::identity(), UnitQuaternion::from_rotation_matrix(&r))
    };
    Isometry3::from_parts(Translation3::from(side.hip()), UnitQuaternion::identity())
        * rot(pelvis(side, q.hip_yaw_pitch) * rx(q.hip_roll) * ry(q.hip_pitch))
        * t(-THIGH_LENGTH)
        * rot(ry(q.knee_pitch))
        * t(-TIBIA_LENGTH)
        * rot(ry(q.ankle_pitch) * rx(q.ankle_roll))
        * t(-FOOT_HEIGHT)
}

fn finite(p: &Isometry3<f64>) -> bool {
    p.translation.vector.iter().all(|v| v.is_finite()) && p.rotation.coords.iter().all(|v| v.is_finite())
}

/// The knee angle for a hip–ankle distance `d`, or the distance error. With `reach` set, a
/// distance beyond the stretched leg is added to `*reach` and the leg stretched (knee 0)
/// towards the target instead.
fn knee_for(side: LegSide, d: f64, reach: Option<&mut f64>) -> Result<f64, IkError> {
    let (l1, l2) = (THIGH_LENGTH, TIBIA_LENGTH);
    if let Some(r) = reach {
        if d > l1 + l2 && d.is_finite() {
            *r = r.max(d - l1 - l2);
            return Ok(0.0);
        }
    }
    if d > l1 + l2 {
        return Err(IkError::Unreachable { side, joint: None, excess: d - l1 - l2 });
    }
    if d < (l2 - l1).abs() {
        return Err(IkError::Unreachable { side, joint: None, excess: (l2 - l1).abs() - d });
    }
    Ok(acos(((d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0)))
}

fn finite_joints(q: LegJoints) -> Result<LegJoints, IkError> {
    if q.to_array().iter().all(|v| v.is_finite()) {
        Ok(q)
    } else {
        Err(IkError::NonFinite)
    }
}

fn check_limits(side: LegSide, q: LegJoints) -> Result<LegJoints, IkError> {
    for (k, (v, range)) in q.to_array().iter().zip(side.limits().iter()).enumerate() {
        if !v.is_finite() {
            return Err(IkError::NonFinite);
        }
        if !range.contains(*v, LIMIT_TOLERANCE) {
            return Err(IkError::Unreachable { side, joint: Some(k), excess: range.excess(*v) });
        }
    }
    Ok(q)
}

/// Wraps an angle into (−π, π].
fn wrap(a: f64) -> f64 {
    let two_pi = 2.0 * core::f64::consts::PI;
    let mut a = a % two_pi;
    if a > core::f64::consts::PI {
        a -= two_pi;
    } else if a <= -core::f64::consts::PI {
        a += two_pi;
    }
    a
}

/// Full inverse kinematics: the six joint angles placing leg `side`'s sole at `sole` (its pose
/// in the torso frame), with the knee bent forward (KneePitch ≥ 0).
///
/// Closed form, from the foot up: the hip seen from the ankle fixes AnkleRoll and (by the
/// triangle thigh–tibia) KneePitch and AnklePitch; the remaining hip rotation
/// Rx(±π/4) M = Ry(HipYawPitch) Rx(HipRoll ± π/4) Ry(HipPitch) is a y–x–y Euler decomposition.
pub fn inverse(side: LegSide, sole: &Isometry3<f64>) -> Result<LegJoints, IkError> {
    check_limits(side, solve_full(side, sole, None)?)
}

/// [`inverse`] without the joint-range check (the distance is checked).
fn solve_full(side: LegSide, sole: &Isometry3<f64>, reach: Option<&mut f64>) -> Result<LegJoints, IkError> {
    if !finite(sole) {
        return Err(IkError::NonFinite);
    }
    let s = side.sign();
    let r = sole.rotation.to_rotation_matrix();
    let ankle = sole.translation.vector + r * Vector3::new(0.0, 0.0, FOOT_HEIGHT);
    // the hip seen from the ankle, in the foot's axes
    let v = r.inverse() * (side.hip() - ankle);
    // the branch |AnkleRoll| < π/2 (the hip may lie below the ankle's xy plane in a deep crouch)
    let ankle_roll = if v.z >= 0.0 { atan2(v.y, v.z) } else { atan2(-v.y, -v.z) };
    let knee = knee_for(side, v.norm(), reach)?;
    let w = rx(ankle_roll) * v;
    let (l1, l2) = (THIGH_LENGTH, TIBIA_LENGTH);
    let (ux, uz) = (-l1 * sin(knee), l2 + l1 * cos(knee));
    let ankle_pitch = wrap(atan2(ux, uz) - atan2(w.x, w.z));
    // M = R Rx(−ar) Ry(−(k + a)) = P(q0) Rx(roll) Ry(pitch); N = Rx(±π/4) M = Ry(q0) Rx(roll ± π/4) Ry(pitch)
    let n = rx(s * FRAC_PI_4) * r * rx(-ankle_roll) * ry(-(knee + ankle_pitch));
    let n = n.matrix();
    let sin_b = s * sqrt(n[(1, 0)] * n[(1, 0)] + n[(1, 2)] * n[(1, 2)]);
    let beta = atan2(sin_b, n[(1, 1)]);
    let hip_yaw_pitch = atan2(s * n[(0, 1)], s * n[(2, 1)]);
    let hip_pitch = atan2(s * n[(1, 0)], -s * n[(1, 2)]);
    let hip_roll = beta - s * FRAC_PI_4;
    finite_joints(LegJoints { hip_yaw_pitch, hip_roll, hip_pitch, knee_pitch: knee, ankle_pitch, ankle_roll })
}

/// Inverse kinematics of leg `side` for a given HipYawPitch (the shared joint): the five other
/// joints putting the ankle exactly where `sole` puts it and the sole's normal (its roll and
/// pitch relative to the torso) exactly as `sole`'s; the sole's yaw is whatever this
/// HipYawPitch gives (see [`sole_yaw_error`]).
pub fn inverse_with_hip_yaw_pitch(
    side: LegSide,
    sole: &Isometry3<f64>,
    hip_yaw_pitch: f64,
) -> Result<LegJoints, IkError> {
    check_limits(side, solve_given(side, sole, hip_yaw_pitch, None)?)
}

/// [`inverse_with_hip_yaw_pitch`] without the joint-range check (the distance is checked).
fn solve_given(
    side: LegSide,
    sole: &Isometry3<f64>,
    hip_yaw_pitch: f64,
    reach: Option<&mut f64>,
) -> Result<LegJoints, IkError> {
    if !finite(sole) || !hip_yaw_pitch.is_finite() {
        return Err(IkError::NonFinite);
    }
    let r = sole.rotation.to_rotation_matrix();
    let normal = r * Vector3::z();
    let ankle = sole.translation.vector + normal * FOOT_HEIGHT;
    let p0 = pelvis(side, hip_yaw_pitch).inverse();
    let p = p0 * (ankle - side.hip());
    // the leg's plane through the ankle, on the branch |HipRoll| < π/2
    let rho = sqrt(p.y * p.y + p.z * p.z);
    let (hip_roll, zp) = if p.z <= 0.0 { (atan2(p.y, -p.z), rho) } else { (atan2(-p.y, p.z), -rho) };
    let knee = knee_for(side, sqrt(p.x * p.x + zp * zp), reach)?;
    let (l1, l2) = (THIGH_LENGTH, TIBIA_LENGTH);
    let hip_pitch = wrap(atan2(-p.x, zp) - atan2(l2 * sin(knee), l1 + l2 * cos(knee)));
    let m = rx(-hip_roll) * (p0 * normal);
    let ankle_roll = atan2(-m.y, sqrt(m.x * m.x + m.z * m.z));
    let sum = atan2(m.x, m.z);
    let ankle_pitch = wrap(sum - hip_pitch - knee);
    finite_joints(LegJoints { hip_yaw_pitch, hip_roll, hip_pitch, knee_pitch: knee, ankle_pitch, ankle_roll })
}

/// The yaw (about the sole's normal) by which joints `q` miss the sole orientation `sole`, rad:
/// 0 for [`inverse`]'s solution; for [`inverse_with_hip_yaw_pitch`] the price of sharing the
/// HipYawPitch.
pub fn sole_yaw_error(side: LegSide, q: &LegJoints, sole: &Isometry3<f64>) -> f64 {
    let got = forward(side, q).rotation;
    let d = sole.rotation.inverse() * got;
    let x = d * Vector3::x();
    atan2(x.y, x.x)
}

/// Both legs as the robot moves them: the left leg's exact solution for `left_sole`, and the
/// right leg with the left's HipYawPitch for `right_sole` (NAO_FACTS §2.1: "LHipYawPitch always
/// takes the priority"). Returns (left, right).
pub fn legs_inverse(
    left_sole: &Isometry3<f64>,
    right_sole: &Isometry3<f64>,
) -> Result<(LegJoints, LegJoints), IkError> {
    let left = inverse(LegSide::Left, left_sole)?;
    let right = inverse_with_hip_yaw_pitch(LegSide::Right, right_sole, left.hip_yaw_pitch)?;
    Ok((left, right))
}

/// How much [`legs_inverse_clamped`] had to give up.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IkClamp {
    /// The largest clamp of a joint into its range, rad.
    pub joint: f64,
    /// The largest hip–ankle distance beyond the stretched leg, m (the leg is then stretched
    /// towards the target).
    pub reach: f64,
}

impl IkClamp {
    /// Whether both legs reached their targets exactly.
    pub fn is_exact(&self) -> bool {
        self.joint == 0.0 && self.reach == 0.0
    }
}

/// [`legs_inverse`] for a walk, which must always send targets: solutions beyond a joint's
/// range are clamped into it (HipYawPitch before the right leg is solved with it), and an
/// ankle beyond the stretched leg gets the stretched leg pointing at it, instead of failing.
/// Returns (left, right, what was clamped; [`IkClamp::is_exact`] when nothing was). Still an
/// error for a non-finite target or an ankle closer to the hip than the folded leg.
pub fn legs_inverse_clamped(
    left_sole: &Isometry3<f64>,
    right_sole: &Isometry3<f64>,
) -> Result<(LegJoints, LegJoints, IkClamp), IkError> {
    let clamp = |side: LegSide, q: LegJoints, worst: &mut f64| {
        let lim = side.limits();
        let a = q.to_array();
        LegJoints::from_array(core::array::from_fn(|k| {
            *worst = worst.max(lim[k].excess(a[k]));
            lim[k].clamp(a[k])
        }))
    };
    let mut c = IkClamp::default();
    let left = solve_full(LegSide::Left, left_sole, Some(&mut c.reach))?;
    let left = clamp(LegSide::Left, left, &mut c.joint);
    let right = solve_given(LegSide::Right, right_sole, left.hip_yaw_pitch, Some(&mut c.reach))?;
    let right = clamp(LegSide::Right, right, &mut c.joint);
    Ok((left, right, c))
}

#[cfg(test)]
mod tests;
