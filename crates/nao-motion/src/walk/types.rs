//! The walk's types: floor poses, the foot outline, the step parameters (NAO_FACTS §4), the
//! normalized command, which feet support the robot and a foot's planned place.

use crate::leg_ik::LegSide;

/// A pose on the floor: position (m) and yaw (rad) in the walk's odometry frame (x forward, y
/// left at the start, z up). Yaw is not wrapped: a walk that turns twice reports 4π.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose2 {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Yaw, rad (anticlockwise seen from above).
    pub theta: f64,
}

impl Pose2 {
    /// A pose from its parts.
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Pose2 { x, y, theta }
    }

    /// `self ∘ other`: `other` given in `self`'s frame, expressed in `self`'s parent frame.
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let (s, c) = (sin(self.theta), cos(self.theta));
        Pose2::new(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            self.theta + other.theta,
        )
    }

    /// The inverse transform.
    pub fn inverse(&self) -> Pose2 {
        let (s, c) = (sin(self.theta), cos(self.theta));
        Pose2::new(-c * self.x - s * self.y, s * self.x - c * self.y, -self.theta)
    }

    /// A point of `self`'s frame in the parent frame.
    pub fn transform(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = (sin(self.theta), cos(self.theta));
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }

    /// A parent-frame point in `self`'s frame.
    pub fn inverse_transform(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = (sin(self.theta), cos(self.theta));
        let (dx, dy) = (p[0] - self.x, p[1] - self.y);
        [c * dx + s * dy, -s * dx + c * dy]
    }
}

pub(crate) fn sin(x: f64) -> f64 {
    nalgebra::ComplexField::sin(x)
}
pub(crate) fn cos(x: f64) -> f64 {
    nalgebra::ComplexField::cos(x)
}
/// `a` wrapped to (−π, π].
pub(crate) fn wrap_angle(a: f64) -> f64 {
    nalgebra::RealField::atan2(sin(a), cos(a))
}

/// The sole's outline in its own frame for the **left** foot, m (NAO_FACTS §5, \[CLIP\]: x
/// −47..+110 mm, y −38..+50 mm, the outer side +y); the right foot is its mirror.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FootOutline {
    /// Toe, ahead of the sole origin, m (0.110).
    pub front: f64,
    /// Heel, behind the sole origin, m (0.047).
    pub back: f64,
    /// Inner edge, towards the other foot, m (0.038).
    pub inner: f64,
    /// Outer edge, m (0.050).
    pub outer: f64,
}

impl Default for FootOutline {
    fn default() -> Self {
        FootOutline { front: 0.110, back: 0.047, inner: 0.038, outer: 0.050 }
    }
}

impl FootOutline {
    /// The four corners of foot `side` at `pose`, in the parent frame (counter-clockwise).
    pub fn corners(&self, side: LegSide, pose: &Pose2) -> [[f64; 2]; 4] {
        let (lo, hi) = match side {
            LegSide::Left => (-self.inner, self.outer),
            LegSide::Right => (-self.outer, self.inner),
        };
        [
            pose.transform([-self.back, lo]),
            pose.transform([self.front, lo]),
            pose.transform([self.front, hi]),
            pose.transform([-self.back, hi]),
        ]
    }
}

/// Parameters of the step planner.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StepParams {
    /// Duration of one step (double + single support), s: 0.42 (fastest) to 0.6 (slowest)
    /// (NAO_FACTS §4, min/max step frequency 2.38/1.67 Hz); default 0.5.
    pub step_period: f64,
    /// Share of the step in double support (NAO_FACTS §4, [AL-WO]: one third).
    pub double_support_ratio: f64,
    /// Double support at the start and the end of a walk, s (NAO_FACTS §4, [AL-WO]: 0.4).
    pub start_stop_double_support: f64,
    /// Time from the command that starts a walk from standing to the start of its first double
    /// support, s (ours: 0.81, the preview horizon, the walk's behaviour before the field
    /// existed; 0..0.81). The torso first turns after the start double support and the first
    /// swing: about 1.4 s after a turn command at 0.81 (1.2 s measured on the rigid robot,
    /// `examples/walk_lost.rs --trace`), 1.0 s at 0.4. The preview must see the first double
    /// support's ZMP ramp coming: in `tests/walk.rs` the cart-table ZMP stays within 1 cm of
    /// the reference from 0.4 on (0.3: 2.0 cm, 0: 14 cm). Measured at 0.4 (session 13,
    /// dynamic closed loop, `params_sim.toml`, seeds 1–10): lost while walking 2 → 3, seeds
    /// reaching BowDown 10 → 9, fell 1 → 0, 0/10 both; the 1 m walks unchanged
    /// (`walk_accuracy 6 0.1`). So the default stays the horizon.
    #[cfg_attr(feature = "serde", serde(default = "StepParams::default_start_lead"))]
    pub start_lead: f64,
    /// Forward step at command 1, m (MaxStepX 0.04, NAO_FACTS §4); backwards the same.
    pub max_step_x: f64,
    /// Largest foot separation, m (MaxStepY 0.14, absolute lateral, NAO_FACTS §4).
    pub max_step_y: f64,
    /// Turn per step at command 1, rad (MaxStepTheta 0.349066, NAO_FACTS §4).
    pub max_step_theta: f64,
    /// Swing-foot lift, m (StepHeight 0.02, NAO_FACTS §4).
    pub step_height: f64,
    /// Reference foot separation, m (0.095, NAO_FACTS §4, [AL-WO]).
    pub foot_separation: f64,
    /// Least gap between the feet's outlines, m (ours: 0.01).
    pub min_foot_gap: f64,
    /// The sole's outline (NAO_FACTS §5).
    pub foot: FootOutline,
    /// ZMP reference point in the support sole's frame, ahead of the sole origin, m (ours: 0.01,
    /// a little towards the middle of the 157 mm sole, whose origin lies 47 mm from the heel).
    pub zmp_offset_x: f64,
    /// Commands whose every component is below this (after clamping) stop the walk (ours: 1e-3).
    pub stop_threshold: f64,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            step_period: 0.5,
            double_support_ratio: 1.0 / 3.0,
            start_stop_double_support: 0.4,
            start_lead: StepParams::default_start_lead(),
            max_step_x: 0.04,
            max_step_y: 0.14,
            max_step_theta: 0.349066,
            step_height: 0.02,
            foot_separation: 0.095,
            min_foot_gap: 0.01,
            foot: FootOutline::default(),
            zmp_offset_x: 0.01,
            stop_threshold: 1e-3,
        }
    }
}

impl StepParams {
    /// [`StepParams::start_lead`]'s default, s (ours: 0.81, the preview horizon), also for
    /// files written before it.
    pub fn default_start_lead() -> f64 {
        (super::PREVIEW_SAMPLES as f64 + 1.0) * super::CYCLE_TIME
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), &'static str> {
        let ok = |v: f64, lo: f64, hi: f64| v.is_finite() && v >= lo && v <= hi;
        if !ok(self.step_period, 0.42 - 1e-12, 0.6 + 1e-12) {
            return Err("step_period");
        }
        if !ok(self.double_support_ratio, 0.05, 0.9) {
            return Err("double_support_ratio");
        }
        if !ok(self.start_stop_double_support, 0.05, 2.0) {
            return Err("start_stop_double_support");
        }
        if !ok(self.start_lead, 0.0, (super::PREVIEW_SAMPLES as f64 + 1.0) * super::CYCLE_TIME) {
            return Err("start_lead");
        }
        if !ok(self.max_step_x, 0.0, 0.08) {
            return Err("max_step_x");
        }
        if !ok(self.foot_separation, 0.05, 0.2) {
            return Err("foot_separation");
        }
        if !ok(self.max_step_y, self.foot_separation, 0.2) {
            return Err("max_step_y");
        }
        if !ok(self.max_step_theta, 0.0, 0.524) {
            return Err("max_step_theta");
        }
        if !ok(self.step_height, 0.0, 0.04) {
            return Err("step_height");
        }
        if !ok(self.min_foot_gap, 0.0, 0.05) {
            return Err("min_foot_gap");
        }
        let f = &self.foot;
        if !(ok(f.front, 0.0, 0.3) && ok(f.back, 0.0, 0.3) && ok(f.inner, 0.0, 0.1) && ok(f.outer, 0.0, 0.1))
        {
            return Err("foot");
        }
        if !ok(self.zmp_offset_x, -f.back, f.front) {
            return Err("zmp_offset_x");
        }
        if !ok(self.stop_threshold, 0.0, 1.0) {
            return Err("stop_threshold");
        }
        Ok(())
    }
}

/// A normalized walk command, each component in [−1, 1] (NAO_FACTS §4, setWalkTargetVelocity):
/// `vx` of MaxStepX per step forward, `vy` of the lateral step (positive to the left), `vtheta`
/// of MaxStepTheta per step (positive turns left).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WalkCommand {
    /// Forward, −1..1.
    pub vx: f64,
    /// Sideways (left positive), −1..1.
    pub vy: f64,
    /// Turn (anticlockwise positive), −1..1.
    pub vtheta: f64,
}

impl WalkCommand {
    /// A command from its parts.
    pub const fn new(vx: f64, vy: f64, vtheta: f64) -> Self {
        WalkCommand { vx, vy, vtheta }
    }
}

/// Which feet carry the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Support {
    /// Both feet (double support, or standing).
    Double,
    /// The left foot alone (the right swings).
    Left,
    /// The right foot alone (the left swings).
    Right,
}

/// A foot's planned place: its pose on the floor and its height above it (m; 0 on the floor).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootState {
    /// Pose of the sole's projection on the floor.
    pub pose: Pose2,
    /// Height of the sole above the floor, m.
    pub lift: f64,
}
