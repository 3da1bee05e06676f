//! The kinematic walk (the documented idealisation of ALMotion's walk, §4.1): the normalized
//! command times the published maxima with per-step slip, the small walk-to, and the
//! stepping legs animated by leg IK.

use crate::model::{JointAngles, LegSide, RobotModel};
use crate::world::params::GaitParams;
use nalgebra::{Rotation3, Vector3};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// Per leg (left, right): the pelvis link, the ankle link and the chain's joints
/// (`RobotModel::leg_joints`, HipYawPitch … AnkleRoll), resolved once.
pub type LegIndices = [(usize, usize, [usize; 6]); 2];

/// Resolves the leg links and joints of `model` once.
pub fn leg_indices(model: &RobotModel) -> LegIndices {
    let link = |n: &str| model.link(n).unwrap_or(0);
    [LegSide::Left, LegSide::Right].map(|side| {
        let p = side.prefix();
        (
            link(&format!("{p}Pelvis")),
            link(&format!("{}_ankle", p.to_lowercase())),
            model.leg_joints(side).unwrap_or([0; 6]),
        )
    })
}

/// The displacement of one walking cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkStep {
    /// The Nao frame's displacement (x, y in the Nao frame at the cycle's start, m; θ, rad).
    pub base: [f64; 3],
    /// The step's stride at this cycle's speed (x, y m per step; turn rad per step).
    pub stride: [f64; 3],
    /// Phase of the step, 0..1.
    pub phase: f64,
    /// True when the left leg swings.
    pub swing_left: bool,
    /// The normalized command (vx, vy, vθ) of this cycle (a walk-to's converted).
    pub command: [f64; 3],
}

/// The walk's state: the command, a pending walk-to, the current step and its slip, and the
/// walk's planned odometry.
#[derive(Clone, Debug)]
pub struct Gait {
    command: [f64; 3],
    walk_to: Option<[f64; 3]>,
    step_slip: [f64; 2],
    next_step: f64,
    swing_left: bool,
    odometry: [f64; 3],
}

impl Default for Gait {
    fn default() -> Self {
        Self {
            command: [0.0; 3],
            walk_to: None,
            step_slip: [1.0, 0.0],
            next_step: 0.0,
            swing_left: false,
            odometry: [0.0; 3],
        }
    }
}

impl Gait {
    /// Sets the normalized velocity command, each clamped to [−1, 1] (non-finite: 0).
    pub fn set_velocity(&mut self, vx: f64, vy: f64, vtheta: f64) {
        let c = |v: f64| if v.is_finite() { v.clamp(-1.0, 1.0) } else { 0.0 };
        self.command = [c(vx), c(vy), c(vtheta)];
    }

    /// Starts a small walk to `(dx, dy, dθ)` relative to the current pose, at time `t`.
    pub fn walk_to(&mut self, goal: [f64; 3], t: f64) {
        if goal.iter().all(|v| v.is_finite()) {
            self.walk_to = Some(goal);
            self.next_step = t;
        }
    }

    /// Stops walking (a recorded motion takes over).
    pub fn stop(&mut self) {
        self.command = [0.0; 3];
        self.walk_to = None;
    }

    /// True while a walk-to executes.
    pub fn walking_to(&self) -> bool {
        self.walk_to.is_some()
    }

    /// The normalized velocity command (vx, vy, vθ) last set (zero after a stop).
    pub fn command(&self) -> [f64; 3] {
        self.command
    }
    /// The walk's planned odometry (x, y, m; θ, rad) since the world began, in the frame of
    /// the Nao frame at that time: the commanded velocities integrated without the slip, as
    /// the robot's own walk reports its position without sensors (ALMotion's
    /// `getRobotPosition(false)`, §4.1: the commanded walk is not the walked one). Recorded
    /// motions, pushes and falls do not move it.
    pub fn odometry(&self) -> [f64; 3] {
        self.odometry
    }

    /// True while the robot walks (a command or a walk-to).
    pub fn walking(&self) -> bool {
        self.walk_to.is_some() || self.command.iter().any(|v| v.abs() > 1e-6)
    }

    /// One cycle ending at `t` (of length `dt`): the displacement walked, drawing a new step's
    /// slip from `rng` when a step starts; `None` when not walking.
    pub fn advance(&mut self, t: f64, dt: f64, p: &GaitParams, rng: &mut impl Rng) -> Option<WalkStep> {
        let mut cmd = self.command;
        if let Some(rem) = self.walk_to {
            let h = p.walk_to_horizon_s;
            cmd = [
                (rem[0] / (p.max_vx * h)).clamp(-1.0, 1.0),
                (rem[1] / (p.max_vy * h)).clamp(-1.0, 1.0),
                (rem[2] / (p.max_vtheta * h)).clamp(-1.0, 1.0),
            ];
        }
        if !cmd.iter().any(|v| v.abs() > 1e-6) {
            return None;
        }
        if t >= self.next_step {
            self.next_step = t + 1.0 / p.step_hz;
            self.swing_left = !self.swing_left;
            let turn = cmd[2].abs();
            let sigma = p.slip_sigma + p.turn_slip_sigma * turn;
            let n1: f64 = StandardNormal.sample(rng);
            let n2: f64 = StandardNormal.sample(rng);
            self.step_slip = [1.0 - p.shortfall + sigma * n1, p.turn_drift_sigma * turn * n2];
        }
        let v = [cmd[0] * p.max_vx, cmd[1] * p.max_vy, cmd[2] * p.max_vtheta];
        let o = &mut self.odometry;
        let (sin, cos) = o[2].sin_cos();
        o[0] += (v[0] * cos - v[1] * sin) * dt;
        o[1] += (v[0] * sin + v[1] * cos) * dt;
        o[2] += v[2] * dt;
        let s = self.step_slip;
        let base = [
            v[0] * s[0] * dt,
            v[1] * s[0] * dt + s[1] * dt,
            v[2] * (1.0 + p.turn_slip_share * (s[0] - 1.0)) * dt,
        ];
        if let Some(rem) = self.walk_to.as_mut() {
            for (r, v) in rem.iter_mut().zip(v) {
                *r -= v * dt;
            }
            let tol = p.walk_to_tolerance;
            if rem[0].abs() < tol[0] && rem[1].abs() < tol[1] && rem[2].abs() < tol[2] {
                self.walk_to = None;
            }
        }
        let per_step = 1.0 / (dt * p.step_hz);
        let phase = (1.0 - (self.next_step - t) * p.step_hz).clamp(0.0, 1.0);
        Some(WalkStep {
            base,
            stride: [base[0] * per_step, base[1] * per_step, base[2] * per_step],
            phase,
            swing_left: self.swing_left,
            command: cmd,
        })
    }
}

/// The walking legs of one cycle: the stance ankle moves from +stride/2 to −stride/2 and
/// turns from +turn/2 to −turn/2 about the Nao frame's origin relative to its standing place
/// (so its sole stays still on the floor while the body advances and turns), the swing ankle
/// the other way and lifted by `step_height`·sin(πφ). The turn is made by HipYawPitch, the
/// joint both legs share (solved for the stance sole's yaw; the swing sole turns in mirror
/// image), the rest by analytic leg IK with flat feet. `q` are the standing legs' angles;
/// `None` when the IK has no solution (the legs then keep their last pose).
pub fn walking_legs(
    model: &RobotModel,
    legs: &LegIndices,
    q: &[f64],
    step: &WalkStep,
    step_height: f64,
) -> Option<JointAngles> {
    let poses = model.forward(q);
    let (r, l) = (model.link("r_sole").ok()?, model.link("l_sole").ok()?);
    let centre = (poses[r].translation.vector + poses[l].translation.vector) / 2.0;
    let mut shown = q.to_vec();
    let sides = [LegSide::Left, LegSide::Right];
    let phase = step.phase;
    let targets: Vec<(Vector3<f64>, f64)> = sides
        .iter()
        .zip(legs)
        .map(|(&side, &(hip, ankle, _))| {
            let swinging = (side == LegSide::Left) == step.swing_left;
            let k = if swinging { -(1.0 - 2.0 * phase) } else { 1.0 - 2.0 * phase };
            let lift = if swinging { step_height * (std::f64::consts::PI * phase).sin() } else { 0.0 };
            let yaw = 0.5 * step.stride[2] * k;
            let standing = poses[ankle].translation.vector;
            let mut from_centre = standing - centre;
            from_centre.z = 0.0;
            let turned = centre
                + Rotation3::from_axis_angle(&Vector3::z_axis(), yaw) * from_centre
                + Vector3::new(0.0, 0.0, standing.z - centre.z);
            (
                turned + Vector3::new(0.5 * step.stride[0] * k, 0.5 * step.stride[1] * k, lift)
                    - poses[hip].translation.vector,
                yaw,
            )
        })
        .collect();
    let stance = usize::from(step.swing_left); // index into `sides`: Left 0, Right 1
    let h = model.hip_yaw_pitch_for_sole_yaw(sides[stance], targets[stance].0, targets[stance].1).ok()?;
    for ((&side, (_, _, joints)), (target, _)) in sides.iter().zip(legs).zip(&targets) {
        let (q, _) = model.ik_leg(side, *target, h).ok()?;
        // HipYawPitch is shared (the right one mimics the left); then the five IK joints
        shown[joints[0]] = h;
        for (&j, v) in joints[1..].iter().zip(q) {
            shown[j] = v;
        }
    }
    Some(shown)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_walk_to_ends_near_its_goal_and_a_command_keeps_walking() {
        let p = GaitParams::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut g = Gait::default();
        g.walk_to([0.05, 0.0, 0.0], 0.0);
        let mut t = 0.0;
        let mut walked = 0.0;
        while g.walking() && t < 10.0 {
            t += 0.01;
            walked += g.advance(t, 0.01, &p, &mut rng).map_or(0.0, |s| s.base[0]);
        }
        assert!(!g.walking(), "the walk-to ends");
        assert!((walked - 0.05).abs() < 0.01, "walked {walked} of 0.05 m (slip)");
        g.set_velocity(0.5, 0.0, f64::NAN);
        let s = g.advance(t + 0.01, 0.01, &p, &mut rng).unwrap();
        assert!(s.base[0] > 0.0 && s.base[2] == 0.0, "{s:?}");
        g.stop();
        assert!(g.advance(t + 0.02, 0.01, &p, &mut rng).is_none());
    }

    /// The odometry integrates the command (here 0.5 of max_vx for 10 s, then a quarter turn
    /// at full rate) without the per-step slip, so it is not the walked displacement.
    #[test]
    fn the_odometry_is_the_commanded_walk_not_the_walked_one() {
        let p = GaitParams::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut g = Gait::default();
        g.set_velocity(0.5, 0.0, 0.0);
        let (mut t, mut walked) = (0.0, 0.0);
        for _ in 0..1000 {
            t += 0.01;
            walked += g.advance(t, 0.01, &p, &mut rng).map_or(0.0, |s| s.base[0]);
        }
        let o = g.odometry();
        assert!((o[0] - 0.5 * p.max_vx * 10.0).abs() < 1e-9 && o[1].abs() < 1e-12, "{o:?}");
        assert!((walked - o[0]).abs() > 1e-3, "the slip makes the walked {walked} differ from {o:?}");
        g.set_velocity(0.0, 0.0, 1.0);
        let turn = core::f64::consts::FRAC_PI_2 / p.max_vtheta;
        for _ in 0..(turn / 0.01).round() as usize {
            t += 0.01;
            g.advance(t, 0.01, &p, &mut rng);
        }
        assert!((g.odometry()[2] - core::f64::consts::FRAC_PI_2).abs() < 0.01 * p.max_vtheta);
    }
}
