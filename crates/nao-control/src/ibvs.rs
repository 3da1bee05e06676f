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
    /// The step's result is not finite although its inputs are: the products of eq. 3.15
    /// overflow `f64` (inputs near `f64::MAX`).
    Overflow,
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
            IbvsError::Overflow => write!(f, "the IBVS step overflows: its inputs are too large"),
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
    if rcond.is_nan() || rcond < MIN_RCOND {
        return Err(IbvsError::IllConditioned(rcond));
    }
    let inv = bbt.try_inverse().ok_or(IbvsError::IllConditioned(rcond))?;
    let l = abt * inv;
    Ok([[l[(0, 0)], l[(0, 1)]], [l[(1, 0)], l[(1, 1)]]])
}

/// Eq. 3.15: `v = −λ L̂⁻¹ (s − s*)`. A non-finite input is [`IbvsError::NonFinite`]; finite
/// inputs so large that the result overflows are [`IbvsError::Overflow`]: an `Ok` step is
/// always finite.
pub fn ibvs_step(
    s: [f64; 2],
    s_star: [f64; 2],
    l_inv: &[[f64; 2]; 2],
    gain: f64,
) -> Result<[f64; 2], IbvsError> {
    let inputs = s.iter().chain(&s_star).chain(l_inv.iter().flatten()).chain(core::iter::once(&gain));
    if inputs.clone().any(|v| !v.is_finite()) {
        return Err(IbvsError::NonFinite);
    }
    let e = [s[0] - s_star[0], s[1] - s_star[1]];
    let v = [
        -gain * (l_inv[0][0] * e[0] + l_inv[0][1] * e[1]),
        -gain * (l_inv[1][0] * e[0] + l_inv[1][1] * e[1]),
    ];
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(IbvsError::Overflow)
    }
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
    /// The step could not be computed ([`ibvs_step`]'s error, or a thumb position that is no
    /// longer finite): the thumb is not moved.
    Failed(IbvsError),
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
        let v = match ibvs_step(s, self.target, l_inv, gain) {
            Ok(v) => v,
            Err(e) => return ServoOutcome::Failed(e),
        };
        let position = [self.position[0] + v[0] * dt, self.position[1] + v[1] * dt];
        if !position.iter().all(|p| p.is_finite()) {
            return ServoOutcome::Failed(IbvsError::Overflow);
        }
        self.position = position;
        self.steps += 1;
        ServoOutcome::Move(self.position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::ControlParams;

    const L_INV: [[f64; 2]; 2] = [[-0.001291, 0.0004441], [-0.0003545, -0.0007072]];

    /// The plant: a known interaction matrix (px per m of thumb displacement) that is not the
    /// thesis's: the thesis's L (its L̂⁻¹ inverted, per Δt = 0.3 s, ≈ [[−2202, −1383],
    /// [1104, −4022]]) turned by 90° in the image, as if the camera were mounted rotated.
    const PLANT: [[f64; 2]; 2] = [[-1100.0, 4000.0], [-2200.0, -1400.0]];
    const P0: [f64; 2] = [0.2, -0.1];

    /// The feature at thumb position `p` of the plant whose feature at `P0` is `s0`, with its
    /// matrix multiplied by `sign`.
    fn plant(s0: [f64; 2], sign: f64, p: [f64; 2]) -> [f64; 2] {
        let dp = [p[0] - P0[0], p[1] - P0[1]];
        [
            s0[0] + sign * (PLANT[0][0] * dp[0] + PLANT[0][1] * dp[1]),
            s0[1] + sign * (PLANT[1][0] * dp[0] + PLANT[1][1] * dp[1]),
        ]
    }

    /// L̂⁻¹ from the machine's two exploration moves on the plant (eq. 2.29): 2 cm along x,
    /// then along y, as velocities held for one period.
    fn explore() -> [[f64; 2]; 2] {
        let g = ControlParams::default().grasp;
        let s0 = plant([100.0, 100.0], 1.0, P0);
        let moves = [[0.02, 0.0], [0.0, 0.02]];
        let dv = moves.map(|m| [m[0] / g.period_s, m[1] / g.period_s]);
        let ds = moves.map(|m| {
            let s = plant([100.0, 100.0], 1.0, [P0[0] + m[0], P0[1] + m[1]]);
            [s[0] - s0[0], s[1] - s0[1]]
        });
        estimate_interaction_inverse(&dv, &ds).unwrap()
    }

    /// The servo with `l_inv` on the plant (times `sign`) from the feature `start_px`.
    fn run(start_px: [f64; 2], sign: f64, l_inv: &[[f64; 2]; 2]) -> (ServoOutcome, u32) {
        let g = ControlParams::default().grasp;
        let mut servo = Servo::new([160.0, 180.0], P0);
        let mut s = plant(start_px, sign, P0);
        loop {
            match servo.step(s, l_inv, g.lambda, g.period_s, g.error_threshold_px, g.max_steps) {
                ServoOutcome::Move(p) => s = plant(start_px, sign, p),
                other => return (other, servo.steps),
            }
        }
    }

    #[test]
    fn exploration_estimates_the_plants_matrix() {
        // L̂⁻¹ = A B⁻¹ = (Δp/Δt) (L Δp)⁻¹ = L⁻¹/Δt: L̂⁻¹ L Δt is the identity
        let dt = ControlParams::default().grasp.period_s;
        let est = explore();
        let m = |i: usize, j: usize| (est[i][0] * PLANT[0][j] + est[i][1] * PLANT[1][j]) * dt;
        let product = [m(0, 0), m(0, 1), m(1, 0), m(1, 1)];
        let identity = [1.0, 0.0, 0.0, 1.0];
        assert!(product.iter().zip(identity).all(|(p, i)| (p - i).abs() < 1e-9), "{product:?}");
    }

    #[test]
    fn converges_within_40_steps_from_a_grid() {
        // With the estimate the error shrinks by (1 − λ) = 0.75 a step: 300 px → 5 px in 15.
        let est = explore();
        for x in (0..=320).step_by(40) {
            for y in (0..=240).step_by(40) {
                let (out, steps) = run([x as f64, y as f64], 1.0, &est);
                assert_eq!(out, ServoOutcome::Converged, "from ({x}, {y})");
                assert!(steps <= 16, "from ({x}, {y}): {steps} steps");
            }
        }
        // the thesis's matrix does not fit this plant: the estimate is what converges
        assert_eq!(run([20.0, 20.0], 1.0, &L_INV).0, ServoOutcome::GaveUp);
    }

    #[test]
    fn wrong_plant_sign_is_reported() {
        let (out, steps) = run([20.0, 20.0], -1.0, &explore());
        assert_eq!(out, ServoOutcome::GaveUp);
        assert_eq!(steps, 40);
    }

    /// Eq. 3.15 by hand: e = s − s* = (10, −20); L̂⁻¹ e = (1·10 + 2·(−20), 3·10 + 4·(−20))
    /// = (−30, −50); v = −0.5 · (−30, −50) = (15, 25).
    #[test]
    fn ibvs_step_is_eq_3_15() {
        let v = ibvs_step([170.0, 160.0], [160.0, 180.0], &[[1.0, 2.0], [3.0, 4.0]], 0.5);
        assert_eq!(v, Ok([15.0, 25.0]));
    }

    /// Finite but huge inputs overflow eq. 3.15's products: refused, never inf or NaN out; a
    /// non-finite input is refused before any arithmetic.
    #[test]
    fn an_overflowing_or_non_finite_step_is_an_error() {
        let big = f64::MAX / 2.0;
        let l = [[big, big], [big, big]];
        assert_eq!(ibvs_step([big, -big], [-big, big], &l, 1.0), Err(IbvsError::Overflow));
        assert_eq!(
            ibvs_step([1e300, 0.0], [0.0, 0.0], &[[1e10, 0.0], [0.0, 1.0]], 1.0),
            Err(IbvsError::Overflow)
        );
        assert_eq!(ibvs_step([f64::NAN, 0.0], [0.0, 0.0], &L_INV, 0.25), Err(IbvsError::NonFinite));
        assert_eq!(ibvs_step([0.0, 0.0], [0.0, 0.0], &L_INV, f64::INFINITY), Err(IbvsError::NonFinite));
        // the servo does not move the thumb on such a step
        let mut servo = Servo::new([0.0, 0.0], P0);
        assert_eq!(
            servo.step([1e300, 0.0], &[[1e10, 0.0], [0.0, 1.0]], 1.0, 0.3, 5.0, 40),
            ServoOutcome::Failed(IbvsError::Overflow)
        );
        assert_eq!((servo.position, servo.steps), (P0, 0));
    }

    proptest::proptest! {
        /// No finite input gives a non-finite step: it is finite or an error (over the whole
        /// f64 range, where the products can overflow).
        #[test]
        fn a_step_is_finite_or_an_error(
            s in proptest::array::uniform2(proptest::num::f64::NORMAL | proptest::num::f64::ZERO),
            t in proptest::array::uniform2(proptest::num::f64::NORMAL | proptest::num::f64::ZERO),
            l in proptest::array::uniform4(proptest::num::f64::NORMAL | proptest::num::f64::ZERO),
            gain in proptest::num::f64::NORMAL | proptest::num::f64::ZERO,
        ) {
            match ibvs_step(s, t, &[[l[0], l[1]], [l[2], l[3]]], gain) {
                Ok(v) => proptest::prop_assert!(v.iter().all(|x| x.is_finite()), "{v:?}"),
                Err(e) => proptest::prop_assert_eq!(e, IbvsError::Overflow),
            }
        }

        /// Moderate inputs (pixels, gains and L̂⁻¹ entries of a real servo) always give a step.
        #[test]
        fn a_moderate_step_is_computed(
            s in proptest::array::uniform2(-1e4f64..1e4),
            t in proptest::array::uniform2(-1e4f64..1e4),
            l in proptest::array::uniform4(-1e3f64..1e3),
            gain in 0.0f64..10.0,
        ) {
            let v = ibvs_step(s, t, &[[l[0], l[1]], [l[2], l[3]]], gain);
            proptest::prop_assert!(v.is_ok_and(|v| v.iter().all(|x| x.is_finite())), "{v:?}");
        }
    }

    /// L = [[100, 20], [−10, 50]] px per (m/s over one period), so by hand
    /// L̂⁻¹ = L⁻¹ = [[50, −20], [10, 100]] / 5200: with 2 moves (A B⁻¹) and with 6 (A B⁺).
    #[test]
    fn estimate_recovers_known_matrix() {
        let l = [[100.0, 20.0], [-10.0, 50.0]];
        let want = [[50.0 / 5200.0, -20.0 / 5200.0], [10.0 / 5200.0, 100.0 / 5200.0]];
        let close = |est: [[f64; 2]; 2]| {
            est.iter().flatten().zip(want.iter().flatten()).all(|(e, w)| (e - w).abs() < 1e-15)
        };
        let ds_of = |v: [f64; 2]| [l[0][0] * v[0] + l[0][1] * v[1], l[1][0] * v[0] + l[1][1] * v[1]];
        let dv = [[0.01, 0.0], [0.0, 0.01]];
        let est = estimate_interaction_inverse(&dv, &dv.map(ds_of)).unwrap();
        assert!(close(est), "{est:?}");
        let dv6 = [[0.01, 0.0], [0.0, 0.01], [0.01, 0.01], [-0.01, 0.02], [0.005, -0.01], [0.02, 0.003]];
        let est = estimate_interaction_inverse(&dv6, &dv6.map(ds_of)).unwrap();
        assert!(close(est), "{est:?}");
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
