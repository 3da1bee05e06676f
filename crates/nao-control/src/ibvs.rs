//! Image-based visual servoing of the virtual thumb (§2.3, §3.4, §5.5).

use nalgebra as na;

/// Why an interaction-matrix estimate failed.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum IbvsError {
    /// Fewer than 2 moves, or the slices differ in length.
    TooFewMoves,
    /// The feature changes are (nearly) linearly dependent: B is singular or ill-conditioned
    /// (payload: the reciprocal condition number).
    IllConditioned(f64),
    /// A non-finite number was given.
    NonFinite,
}

impl core::fmt::Display for IbvsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            IbvsError::TooFewMoves => {
                write!(f, "need at least 2 moves, with as many feature changes as hand moves")
            }
            IbvsError::IllConditioned(r) => {
                write!(f, "feature changes are singular or ill-conditioned (rcond {r:e})")
            }
            IbvsError::NonFinite => write!(f, "non-finite input"),
        }
    }
}

/// Smallest accepted reciprocal condition number of B.
pub const MIN_RCOND: f64 = 1e-6;

/// Eq. 2.28–2.29: `L̂⁻¹ = A B⁺` from hand moves `dv[i]` (columns of A) and the feature changes
/// `ds[i]` they caused (columns of B). Following eq. 2.22 (`ṡ = L v`), a move is a hand velocity
/// (m/s) held for one control period Δt and `ds` the feature change over that period; eq. 3.15
/// and 3.17 then move the thumb by `−λ L̂⁻¹ e Δt` a step, and the error shrinks by (1 − λ). With two moves this is `A B⁻¹`; with more, the least-squares
/// pseudo-inverse `B⁺ = Bᵀ (B Bᵀ)⁻¹`. Singular or ill-conditioned B is an error.
pub fn estimate_interaction_inverse(dv: &[[f64; 2]], ds: &[[f64; 2]]) -> Result<[[f64; 2]; 2], IbvsError> {
    if dv.len() < 2 || dv.len() != ds.len() {
        return Err(IbvsError::TooFewMoves);
    }
    if dv.iter().chain(ds.iter()).flatten().any(|v| !v.is_finite()) {
        return Err(IbvsError::NonFinite);
    }
    // A Bᵀ and B Bᵀ accumulated column by column: no allocation for any N.
    let mut abt = na::Matrix2::<f64>::zeros();
    let mut bbt = na::Matrix2::<f64>::zeros();
    for (a, b) in dv.iter().zip(ds) {
        let (a, b) = (na::Vector2::new(a[0], a[1]), na::Vector2::new(b[0], b[1]));
        abt += a * b.transpose();
        bbt += b * b.transpose();
    }
    let eig = bbt.symmetric_eigenvalues();
    let (lo, hi) = (eig.min(), eig.max());
    // singular values of B are the square roots of BBᵀ's eigenvalues
    let rcond = if hi > 0.0 { libm::sqrt(lo.max(0.0) / hi) } else { 0.0 };
    if !(rcond >= MIN_RCOND) {
        return Err(IbvsError::IllConditioned(rcond));
    }
    let inv = bbt.try_inverse().ok_or(IbvsError::IllConditioned(rcond))?;
    let l = abt * inv;
    Ok([[l[(0, 0)], l[(0, 1)]], [l[(1, 0)], l[(1, 1)]]])
}

/// Eq. 3.15: `v = −λ L̂⁻¹ (s − s*)`.
pub fn ibvs_step(s: [f64; 2], s_star: [f64; 2], l_inv: &[[f64; 2]; 2], gain: f64) -> [f64; 2] {
    let e = [s[0] - s_star[0], s[1] - s_star[1]];
    [-gain * (l_inv[0][0] * e[0] + l_inv[0][1] * e[1]), -gain * (l_inv[1][0] * e[0] + l_inv[1][1] * e[1])]
}

/// The servo's state across its 300 ms steps (§5.5).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Servo {
    /// s*, the desired feature.
    pub target: [f64; 2],
    /// The commanded thumb position (p_x, p_y) in the motion plane (eq. 3.17).
    pub position: [f64; 2],
    /// Control steps taken.
    pub steps: u32,
    /// ‖e‖ of the last step, px.
    pub last_error: f64,
}

/// What a servo step decided.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ServoOutcome {
    /// Move the thumb to this (p_x, p_y).
    Move([f64; 2]),
    /// ‖e‖ ≤ threshold.
    Converged,
    /// The step bound was reached without converging.
    GaveUp,
}

impl Servo {
    /// A servo towards `target` from the thumb position `start`.
    pub fn new(target: [f64; 2], start: [f64; 2]) -> Self {
        Self { target, position: start, steps: 0, last_error: f64::INFINITY }
    }

    /// One control step from the measured feature `s`: eq. 3.14, 3.15, 3.17.
    pub fn step(
        &mut self,
        s: [f64; 2],
        l_inv: &[[f64; 2]; 2],
        gain: f64,
        dt: f64,
        threshold: f64,
        max_steps: u32,
    ) -> ServoOutcome {
        let e = [s[0] - self.target[0], s[1] - self.target[1]];
        self.last_error = libm::hypot(e[0], e[1]);
        if self.last_error <= threshold {
            return ServoOutcome::Converged;
        }
        if self.steps >= max_steps || !self.last_error.is_finite() {
            return ServoOutcome::GaveUp;
        }
        let v = ibvs_step(s, self.target, l_inv, gain);
        self.position = [self.position[0] + v[0] * dt, self.position[1] + v[1] * dt];
        self.steps += 1;
        ServoOutcome::Move(self.position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ControlParams;

    const L_INV: [[f64; 2]; 2] = [[-0.001291, 0.0004441], [-0.0003545, -0.0007072]];

    fn inverse(m: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
        let d = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        [[m[1][1] / d, -m[0][1] / d], [-m[1][0] / d, m[0][0] / d]]
    }

    /// A linear plant s = s0 + L (p − p0) whose L matches the thesis's L̂⁻¹: L̂⁻¹ relates a hand
    /// velocity held for one period Δt to the feature change it causes (eq. 2.26 with velocity
    /// moves), so the displacement Jacobian is L = (L̂⁻¹)⁻¹ / Δt. Optionally sign-flipped.
    fn run(start_px: [f64; 2], sign: f64) -> (ServoOutcome, u32) {
        let g = ControlParams::default().grasp;
        let li = inverse(L_INV);
        let l = li.map(|r| r.map(|v| v / g.period_s));
        let target = [160.0, 180.0];
        let p0 = [0.2, -0.1];
        let mut servo = Servo::new(target, p0);
        // pick the plant offset so that s(p0) = start_px
        let s_of = |p: [f64; 2]| {
            let dp = [p[0] - p0[0], p[1] - p0[1]];
            [
                start_px[0] + sign * (l[0][0] * dp[0] + l[0][1] * dp[1]),
                start_px[1] + sign * (l[1][0] * dp[0] + l[1][1] * dp[1]),
            ]
        };
        let mut s = s_of(p0);
        loop {
            match servo.step(s, &L_INV, g.lambda, g.period_s, g.error_threshold_px, g.max_steps) {
                ServoOutcome::Move(p) => s = s_of(p),
                other => return (other, servo.steps),
            }
        }
    }

    #[test]
    fn converges_within_40_steps_from_a_grid() {
        // The error shrinks by (1 − λ) = 0.75 a step: from 300 px to 5 px takes 15 steps.
        for x in (0..=320).step_by(40) {
            for y in (0..=240).step_by(40) {
                let (out, steps) = run([x as f64, y as f64], 1.0);
                assert_eq!(out, ServoOutcome::Converged, "from ({x}, {y})");
                assert!(steps <= 40);
            }
        }
    }

    #[test]
    fn wrong_plant_sign_is_reported() {
        let (out, steps) = run([20.0, 20.0], -1.0);
        assert_eq!(out, ServoOutcome::GaveUp);
        assert_eq!(steps, 40);
    }

    #[test]
    fn estimate_recovers_known_matrix() {
        let l = inverse(L_INV);
        let dv = [[0.01, 0.0], [0.0, 0.01]];
        let ds: [[f64; 2]; 2] =
            dv.map(|v| [l[0][0] * v[0] + l[0][1] * v[1], l[1][0] * v[0] + l[1][1] * v[1]]);
        let est = estimate_interaction_inverse(&dv, &ds).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                assert!((est[i][j] - L_INV[i][j]).abs() < 1e-12);
            }
        }
        // N = 6 noisy-free moves: the same answer by the pseudo-inverse
        let dv6 = [[0.01, 0.0], [0.0, 0.01], [0.01, 0.01], [-0.01, 0.02], [0.005, -0.01], [0.02, 0.003]];
        let ds6 = dv6.map(|v| [l[0][0] * v[0] + l[0][1] * v[1], l[1][0] * v[0] + l[1][1] * v[1]]);
        let est = estimate_interaction_inverse(&dv6, &ds6).unwrap();
        assert!((est[1][1] - L_INV[1][1]).abs() < 1e-12);
    }

    #[test]
    fn collinear_moves_are_an_error() {
        let dv = [[0.01, 0.0], [0.02, 0.0]];
        let ds = [[3.0, 1.0], [6.0, 2.0]];
        assert!(matches!(estimate_interaction_inverse(&dv, &ds), Err(IbvsError::IllConditioned(_))));
        assert_eq!(estimate_interaction_inverse(&dv[..1], &ds[..1]), Err(IbvsError::TooFewMoves));
        assert_eq!(
            estimate_interaction_inverse(&[[f64::NAN, 0.0], [0.0, 1.0]], &ds),
            Err(IbvsError::NonFinite)
        );
    }
}
