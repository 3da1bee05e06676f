//! A Cartesian hand move, as ALMotion's `positionInterpolation` makes it: the right thumb
//! travels along straight lines in the torso frame at a bounded speed, and the arm follows the
//! inverse kinematics of the interpolated point every control cycle (instead of the arm
//! swinging in joint space to the target's joint angles, which sweeps the hand through
//! whatever lies between — issue 12: the bowed hand flung the cube 0.1–0.7 m).
//!
//! The move keeps the hand high: with `up` the room's vertical in the torso frame, a thumb
//! below the target rises straight up to the target's height first and then moves across; a
//! thumb above it moves across at its own height and then comes straight down onto the target.
//! The grasp's motion plane lies 75 mm above the floor (§5.5), above the 50 mm cube, so the
//! hand comes in over the cube, never through it nor down onto it at a slant.
//!
//! Limits (measured, issue 12; `examples/grasp_trace.rs`, `examples/bowed_reach.rs`,
//! `examples/bow_arm_search.rs`): only the thumb's path is planned; what keeps the rest of the
//! hand off the cube is the arm's IK branch. In the kneeling bow the motion plane lies close
//! under the right shoulder (RElbowRoll on its stop), so behind p_o, where the servo starts
//! (`grasp.start_xy`, 6 cm behind it in the room after the bow), the palm cannot face the
//! floor (best hand z·up over 243 IK seeds 0.63 there, 0.18 8 cm behind p_o), and on the
//! wrong branch the open fingers, 92 mm ahead of the
//! wrist, reach below the cube's top while the thumb is in the plane (they knocked the cube
//! 6-11 cm in the closed loop, session 8). The bow therefore ends with the thumb at the start
//! on the branch whose fingers stay ≥ 63 mm up (`kneeling_bowed`), and the World's path
//! following refuses the oriented IK's jumps to another branch (`[arm] ik_step_max`,
//! `world/robot.rs`).
//!
//! Robot software: plain geometry on the torso frame's coordinates, no physics; the caller
//! (the World in `--physics dynamic`, a real robot's motion layer) evaluates
//! [`HandPath::point_at`] each cycle and runs its own inverse kinematics on the point.

use nalgebra::Vector3;

/// A thumb path: four corners (start, risen to the higher of the two heights, the target at
/// that height, the target; consecutive corners may coincide) joined by straight segments
/// travelled at `speed`.
#[derive(Clone, Debug, PartialEq)]
pub struct HandPath {
    corners: [Vector3<f64>; 4],
    count: usize,
    speed: f64,
    t0: f64,
}

impl HandPath {
    /// The path from `start` to `target` (torso frame, m), starting at time `t0` (s), at
    /// `speed` m/s; `up` the room's up in the torso frame: the path travels across at the
    /// higher of the start's and the target's heights along it. `None` for non-finite input, a
    /// zero `up` or a speed ≤ 0.
    pub fn new(
        start: Vector3<f64>,
        target: Vector3<f64>,
        up: Vector3<f64>,
        speed: f64,
        t0: f64,
    ) -> Option<Self> {
        Self::with_clearance(start, target, up, 0.0, speed, t0)
    }

    /// As [`HandPath::new`], travelling across at least `clearance` m (≥ 0) above the target,
    /// then straight down onto it.
    pub fn with_clearance(
        start: Vector3<f64>,
        target: Vector3<f64>,
        up: Vector3<f64>,
        clearance: f64,
        speed: f64,
        t0: f64,
    ) -> Option<Self> {
        let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
        let ok = finite(&start) && finite(&target) && finite(&up) && t0.is_finite();
        if !(ok && speed > 0.0 && speed.is_finite() && clearance >= 0.0 && clearance.is_finite()) {
            return None;
        }
        let up = up.try_normalize(1e-9)?;
        // the travel height along up: the higher of the start and the target plus clearance
        let h = start.dot(&up).max(target.dot(&up) + clearance);
        let over_start = start + up * (h - start.dot(&up));
        let over_target = target + up * (h - target.dot(&up));
        Some(Self { corners: [start, over_start, over_target, target], count: 4, speed, t0 })
    }

    /// The path's length, m.
    pub fn length(&self) -> f64 {
        self.corners[..self.count].windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    /// The end time, s.
    pub fn end_time(&self) -> f64 {
        self.t0 + self.length() / self.speed
    }

    /// The target (the last corner).
    pub fn target(&self) -> Vector3<f64> {
        self.corners[self.count - 1]
    }

    /// The thumb's point at time `t` (clamped to the path) and whether the path has ended.
    pub fn point_at(&self, t: f64) -> (Vector3<f64>, bool) {
        let mut s = ((t - self.t0) * self.speed).max(0.0);
        for w in self.corners[..self.count].windows(2) {
            let d = (w[1] - w[0]).norm();
            if s < d && d > 0.0 {
                return (w[0] + (w[1] - w[0]) * (s / d), false);
            }
            s -= d;
        }
        (self.target(), true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rises_first_then_moves_straight_at_the_speed() {
        let up = Vector3::z();
        let p =
            HandPath::new(Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.3, 0.4, 0.1), up, 0.1, 1.0).unwrap();
        assert!((p.length() - 0.6).abs() < 1e-12);
        assert!((p.end_time() - 7.0).abs() < 1e-12);
        let (a, done) = p.point_at(1.5);
        assert!(!done && (a - Vector3::new(0.0, 0.0, 0.05)).norm() < 1e-12);
        let (b, _) = p.point_at(4.5); // 0.35 m: risen 0.1, then 0.25 across
        assert!((b - Vector3::new(0.15, 0.2, 0.1)).norm() < 1e-12);
        assert_eq!(p.point_at(9.0), (Vector3::new(0.3, 0.4, 0.1), true));
        assert_eq!(p.point_at(0.0).0, Vector3::zeros());
    }

    #[test]
    fn a_start_above_moves_across_then_down_and_bad_input_is_none() {
        let p =
            HandPath::new(Vector3::new(0.0, 0.0, 0.2), Vector3::new(0.0, 0.1, 0.1), Vector3::z(), 0.1, 0.0)
                .unwrap();
        assert!((p.end_time() - 2.0).abs() < 1e-12);
        let (m, _) = p.point_at(0.5);
        assert!((m - Vector3::new(0.0, 0.05, 0.2)).norm() < 1e-12);
        let (m, _) = p.point_at(1.5);
        assert!((m - Vector3::new(0.0, 0.1, 0.15)).norm() < 1e-12);
        assert!(HandPath::new(Vector3::zeros(), Vector3::x(), Vector3::z(), 0.0, 0.0).is_none());
        assert!(HandPath::new(Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 0.0), Vector3::z(), 0.1, 0.0)
            .is_none());
        assert!(HandPath::new(Vector3::zeros(), Vector3::x(), Vector3::zeros(), 0.1, 0.0).is_none());
        assert!(
            HandPath::with_clearance(Vector3::zeros(), Vector3::x(), Vector3::z(), -0.1, 0.1, 0.0).is_none()
        );
    }

    #[test]
    fn a_clearance_travels_higher_and_comes_down() {
        let p = HandPath::with_clearance(
            Vector3::zeros(),
            Vector3::new(0.1, 0.0, 0.0),
            Vector3::z(),
            0.05,
            0.1,
            0.0,
        )
        .unwrap();
        assert!((p.length() - 0.2).abs() < 1e-12);
        assert!((p.point_at(1.0).0 - Vector3::new(0.05, 0.0, 0.05)).norm() < 1e-12);
    }
}
