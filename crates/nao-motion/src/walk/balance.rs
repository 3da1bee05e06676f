//! The balance-feedback hook: sensed body rates and the measured ZMP (centre of pressure) to
//! corrections of the support leg's ankle and hip. All gains 0 is open loop.
//!
//! Signs, in Aldebaran's axes (x forward, y left, z up): a positive pitch rate (about y) is the
//! torso falling forwards; adding to AnklePitch of a foot on the floor (toes down relative to
//! the shank) pushes the shank back, so the correction is +gain · rate (the same sign as the
//! HULKs walk's support-leg gyro balancing). A positive roll rate (about x) is falling to the
//! right; adding to AnkleRoll (the foot's left edge up relative to the shank) rolls the shank
//! left: +gain · rate. The ZMP terms move the measured ZMP towards the reference by ankle
//! torque: a reference ahead of the measurement presses the toes (+AnklePitch), one to the left
//! presses the left edge (−AnkleRoll).

use crate::leg_ik::LegJoints;

/// Gains of the balance feedback (0 everywhere = open loop).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct BalanceParams {
    /// AnklePitch per pitch rate, rad per rad/s (ours: 0.05; RoboCup walks such as HULKs' add
    /// gain × gyro y to the support ankle pitch).
    pub ankle_pitch_per_pitch_rate: f64,
    /// AnkleRoll per roll rate, rad per rad/s (ours: 0.05).
    pub ankle_roll_per_roll_rate: f64,
    /// HipRoll per roll rate, rad per rad/s (ours: 0, off).
    pub hip_roll_per_roll_rate: f64,
    /// AnklePitch per metre of ZMP error along x (reference − measured), rad/m (ours: 0, off
    /// until tuned on the dynamic robot).
    pub ankle_pitch_per_zmp_error: f64,
    /// AnkleRoll per metre of ZMP error along y (reference − measured), rad/m (ours: 0, off).
    pub ankle_roll_per_zmp_error: f64,
    /// Largest correction of any joint, rad (ours: 0.1).
    pub max_correction: f64,
}

impl Default for BalanceParams {
    fn default() -> Self {
        BalanceParams {
            ankle_pitch_per_pitch_rate: 0.05,
            ankle_roll_per_roll_rate: 0.05,
            hip_roll_per_roll_rate: 0.0,
            ankle_pitch_per_zmp_error: 0.0,
            ankle_roll_per_zmp_error: 0.0,
            max_correction: 0.1,
        }
    }
}

impl BalanceParams {
    /// All gains 0: the walk runs open loop.
    pub fn open_loop() -> Self {
        BalanceParams {
            ankle_pitch_per_pitch_rate: 0.0,
            ankle_roll_per_roll_rate: 0.0,
            hip_roll_per_roll_rate: 0.0,
            ankle_pitch_per_zmp_error: 0.0,
            ankle_roll_per_zmp_error: 0.0,
            max_correction: 0.1,
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), &'static str> {
        let gains = [
            (self.ankle_pitch_per_pitch_rate, "ankle_pitch_per_pitch_rate"),
            (self.ankle_roll_per_roll_rate, "ankle_roll_per_roll_rate"),
            (self.hip_roll_per_roll_rate, "hip_roll_per_roll_rate"),
            (self.ankle_pitch_per_zmp_error, "ankle_pitch_per_zmp_error"),
            (self.ankle_roll_per_zmp_error, "ankle_roll_per_zmp_error"),
        ];
        for (g, name) in gains {
            if !g.is_finite() || g.abs() > 100.0 {
                return Err(name);
            }
        }
        if !(self.max_correction.is_finite() && (0.0..=0.5).contains(&self.max_correction)) {
            return Err("max_correction");
        }
        Ok(())
    }

    /// The correction to add to a support leg's joints. `rates` are the torso's (roll, pitch)
    /// rates in rad/s, `zmp_error` the (x, y) ZMP error reference − measured in m, in the
    /// torso's ground frame; either may be absent (or non-finite: then ignored).
    pub fn correction(&self, rates: Option<[f64; 2]>, zmp_error: Option<[f64; 2]>) -> LegJoints {
        let finite2 = |v: Option<[f64; 2]>| v.filter(|v| v[0].is_finite() && v[1].is_finite());
        let [roll_rate, pitch_rate] = finite2(rates).unwrap_or([0.0; 2]);
        let [ex, ey] = finite2(zmp_error).unwrap_or([0.0; 2]);
        let m = self.max_correction;
        LegJoints {
            hip_yaw_pitch: 0.0,
            hip_roll: (self.hip_roll_per_roll_rate * roll_rate).clamp(-m, m),
            hip_pitch: 0.0,
            knee_pitch: 0.0,
            ankle_pitch: (self.ankle_pitch_per_pitch_rate * pitch_rate + self.ankle_pitch_per_zmp_error * ex)
                .clamp(-m, m),
            ankle_roll: (self.ankle_roll_per_roll_rate * roll_rate - self.ankle_roll_per_zmp_error * ey)
                .clamp(-m, m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_loop_ignores_the_sensors() {
        let c = BalanceParams::open_loop().correction(Some([1.0, -2.0]), Some([0.05, 0.02]));
        assert_eq!(c, LegJoints::default());
    }

    #[test]
    fn corrections_have_the_documented_signs_and_bounds() {
        let p = BalanceParams {
            ankle_pitch_per_zmp_error: 1.0,
            ankle_roll_per_zmp_error: 1.0,
            ..BalanceParams::default()
        };
        // falling forwards: toes down
        assert!(p.correction(Some([0.0, 0.5]), None).ankle_pitch > 0.0);
        // falling right: AnkleRoll up
        assert!(p.correction(Some([0.5, 0.0]), None).ankle_roll > 0.0);
        // the reference is ahead / left of the measurement
        assert!(p.correction(None, Some([0.01, 0.0])).ankle_pitch > 0.0);
        assert!(p.correction(None, Some([0.0, 0.01])).ankle_roll < 0.0);
        // bounded, and NaN is ignored
        assert_eq!(p.correction(Some([0.0, 1e9]), None).ankle_pitch, p.max_correction);
        assert_eq!(p.correction(Some([f64::NAN, 0.3]), None), LegJoints::default());
    }
}
