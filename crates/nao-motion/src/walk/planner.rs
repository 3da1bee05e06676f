//! The step planner: from the normalized command to footsteps, and from footsteps to the ZMP
//! reference and the feet's trajectories.
//!
//! A step is one double support (both feet down, the ZMP moving from the old support foot to
//! the new one) followed by one single support (the swing foot moving to its target) — "a
//! double-support phase followed by a single-support phase", double support a third of the step
//! (NAO_FACTS §4). A walk starts with a 0.4 s double support, from the feet's midpoint to the
//! first support foot, and ends with a closing step (the swing foot set down beside the support
//! foot, at the reference separation) and a 0.4 s double support back to the midpoint [AL-WO].
//!
//! Per step the body advances, in its own frame, by (vx·MaxStepX, dy, vθ·MaxStepTheta), and the
//! swing foot lands beside the new body pose at half the foot separation. So the walk's speed at
//! command 1 is MaxStepX / step period (0.04 m / 0.42 s = 0.0952 m/s at the fastest step,
//! NAO_FACTS §4) and its turn rate MaxStepTheta / step period (0.349 / 0.42 = 0.831 rad/s).
//! Sideways, MaxStepY is the absolute foot separation (NAO_FACTS §4): a step of the foot on the
//! side of the motion opens the feet to up to MaxStepY (the body moves vy·(MaxStepY −
//! separation)) and the next step closes them to the separation again.
//!
//! Turning (ours): the turn is split evenly over the steps; each swing foot lands at the new
//! body yaw, so the feet's relative yaw alternates between ±vθ·MaxStepTheta. On the step that
//! closes the feet (toe in) and the one that opens them (heel in), the swing foot is set further
//! out if needed so that the feet's rectangles keep [`StepParams::min_foot_gap`] between them:
//! the feet never cross or touch. The feet never open beyond MaxStepY either: where keeping
//! clear would need more, that step turns less and the next ones make it up.

use super::swing::{lift, smoothstep};
use crate::leg_ik::LegSide;

pub(crate) use super::types::{cos, sin};
pub use super::types::{FootOutline, FootState, Pose2, StepParams, Support, WalkCommand};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StepKind {
    /// A step (the first one after standing has the long double support).
    Regular,
    /// The swing foot set down beside the support foot.
    Close,
    /// The final double support, no swing.
    Final,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Step {
    pub kind: StepKind,
    /// The swing leg (`None` for [`StepKind::Final`]).
    pub swing: Option<LegSide>,
    pub t0: f64,
    pub ds: f64,
    pub ss: f64,
    pub zmp_from: [f64; 2],
    pub zmp_to: [f64; 2],
    pub left_from: Pose2,
    pub left_to: Pose2,
    pub right_from: Pose2,
    pub right_to: Pose2,
}

impl Step {
    pub fn end(&self) -> f64 {
        self.t0 + self.ds + self.ss
    }

    /// ZMP reference at time `t` (within or after the step).
    pub fn zmp(&self, t: f64) -> [f64; 2] {
        let s = t - self.t0;
        if s < self.ds {
            let a = (s / self.ds).clamp(0.0, 1.0);
            [
                self.zmp_from[0] + a * (self.zmp_to[0] - self.zmp_from[0]),
                self.zmp_from[1] + a * (self.zmp_to[1] - self.zmp_from[1]),
            ]
        } else {
            self.zmp_to
        }
    }

    /// The feet and the support at time `t`.
    pub fn feet(&self, t: f64, step_height: f64) -> (FootState, FootState, Support) {
        let s = t - self.t0;
        let ground = |p: Pose2| FootState { pose: p, lift: 0.0 };
        match self.swing {
            Some(side) if s >= self.ds && self.ss > 0.0 => {
                let phase = ((s - self.ds) / self.ss).clamp(0.0, 1.0);
                let (from, to) = match side {
                    LegSide::Left => (self.left_from, self.left_to),
                    LegSide::Right => (self.right_from, self.right_to),
                };
                let a = smoothstep(phase);
                let swing = FootState {
                    pose: Pose2::new(
                        from.x + a * (to.x - from.x),
                        from.y + a * (to.y - from.y),
                        from.theta + a * (to.theta - from.theta),
                    ),
                    lift: lift(phase, step_height),
                };
                match side {
                    LegSide::Left => (swing, ground(self.right_to), Support::Right),
                    LegSide::Right => (ground(self.left_to), swing, Support::Left),
                }
            }
            _ => (ground(self.left_from), ground(self.right_from), Support::Double),
        }
    }
}

/// How many steps the plan holds: the preview needs 0.8 s ahead, at most four 0.42 s steps
/// (with the start's long double support) plus the closing ones.
pub const PLAN_CAPACITY: usize = 8;

/// The footstep plan: a fixed ring of [`Step`]s, contiguous in time, and the feet and body at
/// its end.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plan {
    steps: [Step; PLAN_CAPACITY],
    head: usize,
    len: usize,
    /// Feet at the end of the plan.
    pub left: Pose2,
    pub right: Pose2,
    /// The body (the feet's nominal midpoint) at the end of the plan.
    pub body: Pose2,
    pub next_swing: LegSide,
}

impl Plan {
    pub fn standing(separation: f64) -> Self {
        let idle = Step {
            kind: StepKind::Final,
            swing: None,
            t0: 0.0,
            ds: 0.0,
            ss: 0.0,
            zmp_from: [0.0; 2],
            zmp_to: [0.0; 2],
            left_from: Pose2::default(),
            left_to: Pose2::default(),
            right_from: Pose2::default(),
            right_to: Pose2::default(),
        };
        Plan {
            steps: [idle; PLAN_CAPACITY],
            head: 0,
            len: 0,
            left: Pose2::new(0.0, separation / 2.0, 0.0),
            right: Pose2::new(0.0, -separation / 2.0, 0.0),
            body: Pose2::default(),
            next_swing: LegSide::Left,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn get(&self, k: usize) -> Option<&Step> {
        if k < self.len {
            self.steps.get((self.head + k) % PLAN_CAPACITY)
        } else {
            None
        }
    }

    fn last(&self) -> Option<&Step> {
        self.len.checked_sub(1).and_then(|k| self.get(k))
    }

    /// End time of the plan, or `now` if empty.
    pub fn end(&self, now: f64) -> f64 {
        self.last().map_or(now, |s| s.end().max(now))
    }

    /// Drops the steps that ended at or before `t`.
    pub fn drop_finished(&mut self, t: f64) -> u32 {
        let mut work = 0;
        while let Some(s) = self.get(0) {
            work += 1;
            if s.end() > t {
                break;
            }
            self.head = (self.head + 1) % PLAN_CAPACITY;
            self.len -= 1;
        }
        work
    }

    fn push(&mut self, s: Step) -> bool {
        if self.len == PLAN_CAPACITY {
            return false;
        }
        let k = (self.head + self.len) % PLAN_CAPACITY;
        self.steps[k] = s;
        self.len += 1;
        self.left = s.left_to;
        self.right = s.right_to;
        true
    }

    fn foot(&self, side: LegSide) -> Pose2 {
        match side {
            LegSide::Left => self.left,
            LegSide::Right => self.right,
        }
    }

    fn midpoint(&self) -> [f64; 2] {
        [(self.left.x + self.right.x) / 2.0, (self.left.y + self.right.y) / 2.0]
    }

    /// Appends steps for `command` until the plan reaches `until` (or is full). `stop` asks for
    /// the closing step and the final double support. Returns the count of steps appended.
    pub fn extend(&mut self, p: &StepParams, command: &WalkCommand, stop: bool, now: f64, until: f64) -> u32 {
        let mut added = 0;
        while self.len < PLAN_CAPACITY && self.end(now) < until {
            if !self.push_next(p, command, stop, now, until) {
                break;
            }
            added += 1;
        }
        added
    }

    /// The body pose the plan ends at: the last regular step's body, or the feet's midpoint
    /// (mean yaw) once the plan is empty or closes with its final double support.
    pub fn end_body(&self) -> Pose2 {
        match self.last().map(|s| s.kind) {
            Some(StepKind::Regular) => self.body,
            _ => {
                let m = self.midpoint();
                Pose2::new(m[0], m[1], (self.left.theta + self.right.theta) / 2.0)
            }
        }
    }

    /// Appends steps that carry the body to `goal` (a pose in the walk's frame) until the plan
    /// reaches `until` (or is full): each new step's command is the remaining way in the body's
    /// frame over the largest step ([`walk_to_command`]), so the steps add up to the goal
    /// whatever the time the plan takes. Returns the steps appended and whether the goal is
    /// reached (the remaining way within [`WALK_TO_TOLERANCE`]; the closing steps follow).
    pub fn extend_to(&mut self, p: &StepParams, goal: &Pose2, now: f64, until: f64) -> (u32, bool) {
        let mut added = 0;
        loop {
            let (command, reached) = walk_to_command(p, &self.end_body().inverse().compose(goal));
            if self.len >= PLAN_CAPACITY || self.end(now) >= until || reached {
                return (added + self.extend(p, &command, reached, now, until), reached);
            }
            if !self.push_next(p, &command, false, now, until) {
                return (added, false);
            }
            added += 1;
        }
    }

    /// Appends the next step for `command` (see [`Plan::extend`]); false if none was added.
    fn push_next(&mut self, p: &StepParams, command: &WalkCommand, stop: bool, now: f64, until: f64) -> bool {
        let t0 = self.end(now);
        let kind = self.last().map(|s| s.kind);
        let step = match (kind, stop) {
            (None | Some(StepKind::Final), true) => return false,
            (None | Some(StepKind::Final), false) => {
                self.next_swing = first_swing(command);
                self.body = {
                    let m = self.midpoint();
                    Pose2::new(m[0], m[1], (self.left.theta + self.right.theta) / 2.0)
                };
                let from = self.midpoint();
                // a walk from standing starts `start_lead` after the command (within the
                // preview window, which sees its ZMP ramp from the feet's midpoint coming)
                let start = t0.max(now + p.start_lead).min(t0.max(until));
                self.regular(p, command, start, p.start_stop_double_support, Some(from))
            }
            (Some(StepKind::Regular | StepKind::Close), false) => {
                self.regular(p, command, t0, p.step_period * p.double_support_ratio, None)
            }
            (Some(StepKind::Regular), true) => self.close(p, t0),
            (Some(StepKind::Close), true) => self.final_double_support(p, t0),
        };
        self.push(step)
    }

    fn zmp_point(&self, p: &StepParams, side: LegSide) -> [f64; 2] {
        self.foot(side).transform([p.zmp_offset_x, 0.0])
    }

    #[allow(clippy::too_many_arguments)] // a private constructor: every field of the step
    fn step_with(
        &self,
        kind: StepKind,
        swing: LegSide,
        t0: f64,
        ds: f64,
        ss: f64,
        from: [f64; 2],
        to: [f64; 2],
        target: Pose2,
    ) -> Step {
        let (left_to, right_to) = match swing {
            LegSide::Left => (target, self.right),
            LegSide::Right => (self.left, target),
        };
        Step {
            kind,
            swing: Some(swing),
            t0,
            ds,
            ss,
            zmp_from: from,
            zmp_to: to,
            left_from: self.left,
            left_to,
            right_from: self.right,
            right_to,
        }
    }

    fn regular(
        &mut self,
        p: &StepParams,
        c: &WalkCommand,
        t0: f64,
        ds: f64,
        zmp_from: Option<[f64; 2]>,
    ) -> Step {
        let swing = self.next_swing;
        let support_side = swing.other();
        let support = self.foot(support_side);
        let s = swing.sign();
        let dx = c.vx * p.max_step_x;
        let dtheta = c.vtheta * p.max_step_theta;
        let dy = if c.vy * s > 0.0 { c.vy * (p.max_step_y - p.foot_separation) } else { 0.0 };
        let half = Pose2::new(0.0, 0.0, dtheta / 2.0);
        self.body = self.body.compose(&half).compose(&Pose2::new(dx, dy, 0.0)).compose(&half);
        let nominal = self.body.compose(&Pose2::new(0.0, s * p.foot_separation / 2.0, 0.0));
        let target = support.compose(&place_swing_foot(p, swing, &support.inverse().compose(&nominal)));
        let from = zmp_from.unwrap_or_else(|| self.zmp_point(p, swing));
        let to = self.zmp_point(p, support_side);
        let ss = p.step_period * (1.0 - p.double_support_ratio);
        self.next_swing = support_side;
        self.step_with(StepKind::Regular, swing, t0, ds, ss, from, to, target)
    }

    fn close(&mut self, p: &StepParams, t0: f64) -> Step {
        let swing = self.next_swing;
        let support_side = swing.other();
        let support = self.foot(support_side);
        let s = swing.sign();
        let target = support.compose(&Pose2::new(0.0, s * p.foot_separation, 0.0));
        self.body = support.compose(&Pose2::new(0.0, s * p.foot_separation / 2.0, 0.0));
        let from = self.zmp_point(p, swing);
        let to = self.zmp_point(p, support_side);
        let ds = p.step_period * p.double_support_ratio;
        let ss = p.step_period * (1.0 - p.double_support_ratio);
        self.next_swing = support_side;
        self.step_with(StepKind::Close, swing, t0, ds, ss, from, to, target)
    }

    fn final_double_support(&mut self, p: &StepParams, t0: f64) -> Step {
        // after the closing step, `next_swing` is the side that supported it
        let from = self.zmp_point(p, self.next_swing);
        Step {
            kind: StepKind::Final,
            swing: None,
            t0,
            ds: p.start_stop_double_support,
            ss: 0.0,
            zmp_from: from,
            zmp_to: self.midpoint(),
            left_from: self.left,
            left_to: self.left,
            right_from: self.right,
            right_to: self.right,
        }
    }
}

/// A walk-to is reached when the remaining way is below this in x and y (m) and in yaw (rad)
/// (ours: 2 mm and 0.01 rad, a tenth of a step's resolution at the V3.3's smallest steps).
pub const WALK_TO_TOLERANCE: [f64; 3] = [0.002, 0.002, 0.01];

/// The command for the next step towards `rel` (the remaining way in the body's frame): each
/// component the way over the largest step (MaxStepX, the sideways opening MaxStepY − the
/// separation, MaxStepTheta), clamped to [−1, 1]; and whether the way is within
/// [`WALK_TO_TOLERANCE`] (then the command is zero).
pub fn walk_to_command(p: &StepParams, rel: &Pose2) -> (WalkCommand, bool) {
    let t = WALK_TO_TOLERANCE;
    let theta = super::types::wrap_angle(rel.theta);
    if rel.x.abs() < t[0] && rel.y.abs() < t[1] && theta.abs() < t[2] {
        return (WalkCommand::default(), true);
    }
    let c = |v: f64, max: f64| (v / max).clamp(-1.0, 1.0);
    let command = WalkCommand::new(
        c(rel.x, p.max_step_x),
        c(rel.y, p.max_step_y - p.foot_separation),
        c(theta, p.max_step_theta),
    );
    (command, false)
}

/// The first swing leg of a walk: the side of the sideways motion, else of the turn, else left.
fn first_swing(c: &WalkCommand) -> LegSide {
    if c.vy < 0.0 || (c.vy == 0.0 && c.vtheta < 0.0) {
        LegSide::Right
    } else {
        LegSide::Left
    }
}

/// The swing foot's target `nominal` (in the support foot's frame) made feasible: its lateral
/// distance capped at MaxStepY, then [`keep_clear`] of the support foot; if keeping clear would
/// open the feet beyond MaxStepY, the foot's yaw relative to the support foot is reduced (to
/// 3/4, 1/2, 1/4, 0 — at most five tries, parallel feet always fit) and the turn lost on this
/// step is made up by the next ones (the body plan keeps its yaw).
pub(crate) fn place_swing_foot(p: &StepParams, swing: LegSide, nominal: &Pose2) -> Pose2 {
    let m = swing.sign();
    let y = (m * nominal.y).min(p.max_step_y);
    let mut rel = keep_clear(p, swing, &Pose2::new(nominal.x, m * y, nominal.theta));
    for k in 1..=4 {
        if m * rel.y <= p.max_step_y + 1e-12 {
            break;
        }
        let f = 1.0 - k as f64 / 4.0;
        rel = keep_clear(p, swing, &Pose2::new(nominal.x, m * y, nominal.theta * f));
    }
    rel
}

/// The swing foot's target `rel` (in the support foot's frame) moved outwards, if needed, so
/// that the two outlines keep [`StepParams::min_foot_gap`]: closed form for both the swing
/// foot's inner corners against the support's inner edge and the support's inner corners
/// against the swing foot's inner edge.
pub(crate) fn keep_clear(p: &StepParams, swing: LegSide, rel: &Pose2) -> Pose2 {
    // work as if the left foot swings (mirror y and yaw for the right)
    let m = swing.sign();
    let (x, y, th) = (rel.x, m * rel.y, m * rel.theta);
    let f = &p.foot;
    let (s, c) = (sin(th), cos(th));
    // swing corners (front|−back, −inner) above the support's inner edge y = inner
    let y1 = f.inner * (1.0 + c) + p.min_foot_gap - (f.front * s).min(-f.back * s);
    // support corners (front|−back, inner) below the swing foot's inner edge (in its frame)
    let y2 = if c > 1e-3 {
        (s * x + (-f.front * s).max(f.back * s) + f.inner * (1.0 + c) + p.min_foot_gap) / c
    } else {
        y1
    };
    let y = y.max(y1).max(y2);
    Pose2::new(x, m * y, rel.theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_algebra() {
        let a = Pose2::new(1.0, 2.0, 0.5);
        let b = Pose2::new(-0.3, 0.7, -1.2);
        let id = a.compose(&a.inverse());
        assert!(id.x.abs() < 1e-15 && id.y.abs() < 1e-15 && id.theta.abs() < 1e-15);
        let p = a.compose(&b).transform([0.1, 0.2]);
        let q = a.transform(b.transform([0.1, 0.2]));
        assert!((p[0] - q[0]).abs() < 1e-14 && (p[1] - q[1]).abs() < 1e-14);
        let back = a.inverse_transform(a.transform([0.3, -0.4]));
        assert!((back[0] - 0.3).abs() < 1e-15 && (back[1] + 0.4).abs() < 1e-15);
    }

    #[test]
    fn parallel_feet_at_the_separation_need_no_widening() {
        let p = StepParams::default();
        let rel = Pose2::new(0.04, 0.095, 0.0);
        assert_eq!(keep_clear(&p, LegSide::Left, &rel), rel);
        let rel = Pose2::new(0.04, -0.095, 0.0);
        assert_eq!(keep_clear(&p, LegSide::Right, &rel), rel);
        // toe-in by MaxStepTheta would overlap: widened
        let rel = Pose2::new(0.0, 0.095, -0.349);
        assert!(keep_clear(&p, LegSide::Left, &rel).y > 0.11);
    }

    #[test]
    fn the_swing_foot_stays_within_max_step_y() {
        let p = StepParams::default();
        // toe-in by 0.5 rad with the foot behind: clear only at 0.174 m, so the yaw gives way
        let got = place_swing_foot(&p, LegSide::Left, &Pose2::new(-0.04, 0.095, -0.5));
        assert!(got.y <= p.max_step_y + 1e-12, "{got:?}");
        assert!(got.theta.abs() < 0.5 && got.theta <= 0.0, "{got:?}");
        assert_eq!(keep_clear(&p, LegSide::Left, &got), got, "still clear");
        // mirrored for the right foot, and a nominal step beyond MaxStepY is capped
        let got = place_swing_foot(&p, LegSide::Right, &Pose2::new(-0.04, -0.095, 0.5));
        assert!(got.y >= -p.max_step_y - 1e-12 && got.theta.abs() < 0.5, "{got:?}");
        let got = place_swing_foot(&p, LegSide::Left, &Pose2::new(0.0, 0.2, 0.0));
        assert_eq!(got, Pose2::new(0.0, p.max_step_y, 0.0));
    }

    #[test]
    fn default_parameters_validate_and_bad_ones_are_named() {
        assert_eq!(StepParams::default().validate(), Ok(()));
        let bad = StepParams { step_period: 0.3, ..StepParams::default() };
        assert_eq!(bad.validate(), Err("step_period"));
        let bad = StepParams { max_step_y: 0.05, ..StepParams::default() };
        assert_eq!(bad.validate(), Err("max_step_y"));
    }
}
