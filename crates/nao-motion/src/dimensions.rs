//! The Nao H25 V3.3's link offsets and leg joint limits, in metres and radians.
//!
//! Every value is the one `assets/nao_v33.urdf` uses (the project's own URDF, written from
//! `NAO_FACTS.md`); the test in this file parses the URDF and checks each constant against its
//! joint origins and limits. Frames follow Aldebaran's convention: x forward, y left, z up, all
//! joint frames parallel at the zero pose (NAO_FACTS §1).

/// Torso → HeadYaw, along z (NAO_FACTS §1, NeckOffsetZ 126.50 mm [AL-L33]).
pub const NECK_OFFSET_Z: f64 = 0.1265;
/// Torso → ShoulderPitch, along y (± for left/right; NAO_FACTS §1, 98.00 mm [AL-L33]).
pub const SHOULDER_OFFSET_Y: f64 = 0.098;
/// Torso → ShoulderPitch, along z (NAO_FACTS §1, 100.00 mm [AL-L33]).
pub const SHOULDER_OFFSET_Z: f64 = 0.100;
/// ShoulderRoll → ElbowYaw, along x (NAO_FACTS §1, UpperArmLength 105.00 mm [AL-L33]).
pub const UPPER_ARM_LENGTH: f64 = 0.105;
/// ShoulderRoll → ElbowYaw, along y (+ left, − right; NAO_FACTS §1, ElbowOffsetY 15.00 mm).
pub const ELBOW_OFFSET_Y: f64 = 0.015;
/// ElbowRoll → WristYaw, along x (NAO_FACTS §1, LowerArmLength 55.95 mm [AL-L33]).
pub const LOWER_ARM_LENGTH: f64 = 0.05595;
/// WristYaw → hand (gripper) frame, along x (NAO_FACTS §1, HandOffsetX 57.75 mm [AL-L33]).
pub const HAND_OFFSET_X: f64 = 0.05775;
/// WristYaw → hand (gripper) frame, along −z (NAO_FACTS §1, HandOffsetZ 12.31 mm [AL-L33];
/// the URDF uses 12.31 on both hands, not the ROS RHand typo 12.13).
pub const HAND_OFFSET_Z: f64 = 0.01231;
/// Torso → HipYawPitch, along y (± for left/right; NAO_FACTS §1, HipOffsetY 50.00 mm).
pub const HIP_OFFSET_Y: f64 = 0.050;
/// Torso → HipYawPitch, along −z (NAO_FACTS §1, HipOffsetZ 85.00 mm).
pub const HIP_OFFSET_Z: f64 = 0.085;
/// HipPitch → KneePitch, along −z (NAO_FACTS §1, ThighLength 100.00 mm).
pub const THIGH_LENGTH: f64 = 0.100;
/// KneePitch → AnklePitch, along −z (NAO_FACTS §1, TibiaLength 102.90 mm [AL-L33]).
pub const TIBIA_LENGTH: f64 = 0.1029;
/// AnkleRoll → sole, along −z. NAO_FACTS §1 lists a disagreement (45.19 mm [AL-L33, BH11]
/// against 45.11 mm in the ROS generated URDFs); `assets/nao_v33.urdf` uses **45.19 mm**, and
/// so does this crate.
pub const FOOT_HEIGHT: f64 = 0.04519;

/// The HipYawPitch axis of the left leg in torso axes, (0, 1, −1)/√2 (NAO_FACTS §2.1); the
/// right leg's is (0, 1, 1)/√2. Both legs share one motor.
pub const LEFT_HIP_YAW_PITCH_AXIS: [f64; 3] =
    [0.0, core::f64::consts::FRAC_1_SQRT_2, -core::f64::consts::FRAC_1_SQRT_2];
/// The HipYawPitch axis of the right leg in torso axes (see [`LEFT_HIP_YAW_PITCH_AXIS`]).
pub const RIGHT_HIP_YAW_PITCH_AXIS: [f64; 3] =
    [0.0, core::f64::consts::FRAC_1_SQRT_2, core::f64::consts::FRAC_1_SQRT_2];

/// A joint's range, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct JointRange {
    /// Lower limit, rad.
    pub lower: f64,
    /// Upper limit, rad.
    pub upper: f64,
}

impl JointRange {
    /// Whether `q` lies in the range, with `tolerance` rad of slack on either side.
    pub fn contains(&self, q: f64, tolerance: f64) -> bool {
        q >= self.lower - tolerance && q <= self.upper + tolerance
    }

    /// How far `q` lies outside the range (0 inside), rad.
    pub fn excess(&self, q: f64) -> f64 {
        if q < self.lower {
            self.lower - q
        } else if q > self.upper {
            q - self.upper
        } else {
            0.0
        }
    }

    /// `q` clamped into the range.
    pub fn clamp(&self, q: f64) -> f64 {
        q.clamp(self.lower, self.upper)
    }
}

const fn r(lower: f64, upper: f64) -> JointRange {
    JointRange { lower, upper }
}

/// The left leg's joint ranges in [`crate::leg_ik::LegJoints`] order (HipYawPitch, HipRoll,
/// HipPitch, KneePitch, AnklePitch, AnkleRoll): the V3.3 Aldebaran degree table of
/// NAO_FACTS §2.2 in radians, as `assets/nao_v33.urdf` writes them.
pub const LEFT_LEG_LIMITS: [JointRange; 6] = [
    r(-1.145303, 0.74081),
    r(-0.379472, 0.790477),
    r(-1.535889, 0.48409),
    r(-0.092346, 2.112528),
    r(-1.189516, 0.922747),
    r(-0.39788, 0.769001),
];

/// The right leg's joint ranges, same order as [`LEFT_LEG_LIMITS`] (NAO_FACTS §2.2; the right
/// knee and ankle differ slightly from the left's mirror, as in Aldebaran's table).
pub const RIGHT_LEG_LIMITS: [JointRange; 6] = [
    r(-1.145303, 0.74081),
    r(-0.790477, 0.379472),
    r(-1.535889, 0.48409),
    r(-0.103083, 2.120198),
    r(-1.186448, 0.932056),
    r(-0.768992, 0.397935),
];

/// Length of the stretched leg from the hip joint to the sole, m (thigh + tibia + foot).
pub const LEG_LENGTH: f64 = THIGH_LENGTH + TIBIA_LENGTH + FOOT_HEIGHT;

#[cfg(test)]
mod tests {
    use super::*;

    fn joint<'a>(robot: &'a urdf_rs::Robot, name: &str) -> &'a urdf_rs::Joint {
        robot.joints.iter().find(|j| j.name == name).unwrap_or_else(|| panic!("no joint {name}"))
    }

    fn origin(robot: &urdf_rs::Robot, name: &str) -> [f64; 3] {
        let o = &joint(robot, name).origin;
        assert_eq!(*o.rpy, [0.0, 0.0, 0.0], "{name} has a rotation");
        *o.xyz
    }

    fn robot() -> urdf_rs::Robot {
        let text: String =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/nao_v33.urdf"))
                .expect("read the URDF");
        urdf_rs::read_from_string(&text).expect("parse the URDF")
    }

    #[test]
    fn offsets_match_the_urdf() {
        let u = robot();
        let eq = |a: [f64; 3], b: [f64; 3], what: &str| {
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-12, "{what}: urdf {a:?} vs constants {b:?}");
            }
        };
        eq(origin(&u, "HeadYaw"), [0.0, 0.0, NECK_OFFSET_Z], "neck");
        eq(origin(&u, "LShoulderPitch"), [0.0, SHOULDER_OFFSET_Y, SHOULDER_OFFSET_Z], "left shoulder");
        eq(origin(&u, "RShoulderPitch"), [0.0, -SHOULDER_OFFSET_Y, SHOULDER_OFFSET_Z], "right shoulder");
        eq(origin(&u, "LElbowYaw"), [UPPER_ARM_LENGTH, ELBOW_OFFSET_Y, 0.0], "left elbow");
        eq(origin(&u, "RElbowYaw"), [UPPER_ARM_LENGTH, -ELBOW_OFFSET_Y, 0.0], "right elbow");
        eq(origin(&u, "LWristYaw"), [LOWER_ARM_LENGTH, 0.0, 0.0], "left wrist");
        eq(origin(&u, "RWristYaw"), [LOWER_ARM_LENGTH, 0.0, 0.0], "right wrist");
        eq(origin(&u, "LHand_frame_joint"), [HAND_OFFSET_X, 0.0, -HAND_OFFSET_Z], "left hand");
        eq(origin(&u, "RHand_frame_joint"), [HAND_OFFSET_X, 0.0, -HAND_OFFSET_Z], "right hand");
        for (side, sy) in [("L", 1.0), ("R", -1.0)] {
            eq(origin(&u, &format!("{side}HipYawPitch")), [0.0, sy * HIP_OFFSET_Y, -HIP_OFFSET_Z], "hip");
            eq(origin(&u, &format!("{side}HipRoll")), [0.0; 3], "hip roll");
            eq(origin(&u, &format!("{side}HipPitch")), [0.0; 3], "hip pitch");
            eq(origin(&u, &format!("{side}KneePitch")), [0.0, 0.0, -THIGH_LENGTH], "knee");
            eq(origin(&u, &format!("{side}AnklePitch")), [0.0, 0.0, -TIBIA_LENGTH], "ankle");
            eq(origin(&u, &format!("{side}AnkleRoll")), [0.0; 3], "ankle roll");
            eq(origin(&u, &format!("{side}Sole_joint")), [0.0, 0.0, -FOOT_HEIGHT], "sole");
        }
    }

    #[test]
    fn leg_axes_and_limits_match_the_urdf() {
        let u = robot();
        let names = ["HipYawPitch", "HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"];
        let axes = |hyp: [f64; 3]| {
            [hyp, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]
        };
        for (side, limits, axis) in [
            ("L", LEFT_LEG_LIMITS, axes(LEFT_HIP_YAW_PITCH_AXIS)),
            ("R", RIGHT_LEG_LIMITS, axes(RIGHT_HIP_YAW_PITCH_AXIS)),
        ] {
            for k in 0..6 {
                let j = joint(&u, &format!("{side}{}", names[k]));
                assert!((j.limit.lower - limits[k].lower).abs() < 1e-12, "{} lower", j.name);
                assert!((j.limit.upper - limits[k].upper).abs() < 1e-12, "{} upper", j.name);
                for (got, want) in j.axis.xyz.iter().zip(axis[k]) {
                    assert!((got - want).abs() < 1e-8, "{} axis", j.name);
                }
            }
        }
    }

    #[test]
    fn range_helpers() {
        let q = r(-1.0, 2.0);
        assert!(q.contains(2.0, 0.0) && !q.contains(2.1, 0.05));
        assert_eq!(q.excess(3.0), 1.0);
        assert_eq!(q.clamp(-5.0), -1.0);
    }
}
