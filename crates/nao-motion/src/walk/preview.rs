//! The cart-table model and its ZMP preview controller (Kajita et al., "Biped walking pattern
//! generation by using preview control of zero-moment point", ICRA 2003).
//!
//! Per horizontal axis the centre of mass (CoM) moves as a cart on a table of height z_c, with
//! the CoM jerk as input. With the state x = (c, ċ, c̈) and the sample time T:
//!
//! ```text
//! x(k+1) = A x(k) + B u(k),   A = [1 T T²/2; 0 1 T; 0 0 1],   B = [T³/6; T²/2; T]
//! p(k)   = C x(k),            C = [1 0 −z_c/g]            (the cart-table ZMP)
//! ```
//!
//! The controller is the preview servo of Katayama et al. as Kajita uses it (his eq. 7–11): an
//! integral of the ZMP error plus state feedback plus a weighted sum of the next N references,
//!
//! ```text
//! u(k) = −G_i Σ_{i≤k} (p(i) − p_ref(i)) − G_x x(k) − Σ_{j=1..N} G_p(j) p_ref(k+j)
//! ```
//!
//! with the gains from the discrete algebraic Riccati equation of the augmented system
//! (integrated error and state, 4×4). The Riccati equation is solved **once, at construction**,
//! by a fixed number of iterations of the Riccati difference equation (no loop to
//! convergence, no allocation); the result is checked and a non-converged solution is an error.
//! Each control step is then a fixed count of operations: N + 4 multiply–adds per axis.

/// The preview horizon in samples: 0.8 s at 10 ms (NAO_FACTS §4: "the preview controller looks
/// 0.8 s ahead").
pub const PREVIEW_SAMPLES: usize = 80;

/// Gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// Parameters of the preview controller.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PreviewParams {
    /// Height of the CoM above the sole, z_c, m. Ours: 0.25, the torso height 0.315 m
    /// (NAO_FACTS §4, ALMotion) plus the CoM's offset −0.065 m below the torso frame computed
    /// from the URDF masses (legs straight, arms hanging); see
    /// [`crate::walk::WalkParams::com_in_torso`]. [`crate::walk::WalkEngine::new`] sets it from those two.
    pub com_height: f64,
    /// Sample time T, s (10 ms, the ALMotion cycle).
    pub dt: f64,
    /// Weight of the ZMP error, Q_e (Kajita 2003: 1).
    pub q_error: f64,
    /// Weight of the jerk, R (Kajita 2003: 1e-6).
    pub r_jerk: f64,
    /// Iterations of the Riccati difference equation at construction (ours: 4000; the
    /// closed-loop poles at 10 ms converge in a few hundred).
    pub riccati_iterations: u32,
}

impl Default for PreviewParams {
    fn default() -> Self {
        PreviewParams { com_height: 0.25, dt: 0.01, q_error: 1.0, r_jerk: 1e-6, riccati_iterations: 4000 }
    }
}

/// Why the preview gains could not be computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PreviewError {
    /// A parameter is not finite or out of its range; names the field.
    InvalidParameter(&'static str),
    /// The Riccati iteration did not converge: the relative change of the last iteration.
    NotConverged(f64),
}

type M4 = [[f64; 4]; 4];
type V4 = [f64; 4];

fn mat_mul(a: &M4, b: &M4) -> M4 {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn transpose(a: &M4) -> M4 {
    let mut t = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            t[i][j] = a[j][i];
        }
    }
    t
}

fn mat_vec(a: &M4, v: &V4) -> V4 {
    let mut r = [0.0; 4];
    for i in 0..4 {
        r[i] = (0..4).map(|k| a[i][k] * v[k]).sum();
    }
    r
}

fn dot(a: &V4, b: &V4) -> f64 {
    (0..4).map(|k| a[k] * b[k]).sum()
}

/// The preview gains of Kajita 2003, eq. 8–11.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewGains {
    /// G_i, on the integrated ZMP error.
    pub integral: f64,
    /// G_x, on the state (c, ċ, c̈).
    pub state: [f64; 3],
    /// G_p(j), j = 1..=N, on the future references (index j − 1).
    pub preview: [f64; PREVIEW_SAMPLES],
    /// The cart-table matrices: A (3×3, row-major).
    pub a: [[f64; 3]; 3],
    /// B.
    pub b: [f64; 3],
    /// C.
    pub c: [f64; 3],
    /// The closed loop Ã − B̃K of the augmented system (for the stability check).
    pub closed_loop: [[f64; 4]; 4],
}

impl PreviewGains {
    /// Solves the Riccati equation of the augmented cart-table system and returns the gains.
    /// A fixed number of iterations ([`PreviewParams::riccati_iterations`]); the last step's
    /// relative change must be below 1e-9 or the result is [`PreviewError::NotConverged`].
    pub fn new(p: &PreviewParams) -> Result<Self, PreviewError> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(p.com_height) || p.com_height > 2.0 {
            return Err(PreviewError::InvalidParameter("com_height"));
        }
        if !positive(p.dt) || p.dt > 0.1 {
            return Err(PreviewError::InvalidParameter("dt"));
        }
        if !positive(p.q_error) {
            return Err(PreviewError::InvalidParameter("q_error"));
        }
        if !positive(p.r_jerk) {
            return Err(PreviewError::InvalidParameter("r_jerk"));
        }
        if p.riccati_iterations == 0 || p.riccati_iterations > 100_000 {
            return Err(PreviewError::InvalidParameter("riccati_iterations"));
        }
        let t = p.dt;
        let a = [[1.0, t, t * t / 2.0], [0.0, 1.0, t], [0.0, 0.0, 1.0]];
        let b = [t * t * t / 6.0, t * t / 2.0, t];
        let c = [1.0, 0.0, -p.com_height / GRAVITY];
        // augmented: state (Σe, x); Ã = [1 CA; 0 A], B̃ = [CB; B]
        let mut at = [[0.0; 4]; 4];
        at[0][0] = 1.0;
        for j in 0..3 {
            at[0][j + 1] = (0..3).map(|k| c[k] * a[k][j]).sum();
            for i in 0..3 {
                at[i + 1][j + 1] = a[i][j];
            }
        }
        let bt = [(0..3).map(|k| c[k] * b[k]).sum(), b[0], b[1], b[2]];
        let mut q = [[0.0; 4]; 4];
        q[0][0] = p.q_error;
        let r = p.r_jerk;
        let at_t = transpose(&at);
        // Riccati difference equation P ← Q + ÃᵀPÃ − ÃᵀPB̃ (R + B̃ᵀPB̃)⁻¹ B̃ᵀPÃ, from P = Q
        let mut pm = q;
        let mut change = f64::INFINITY;
        for _ in 0..p.riccati_iterations {
            let pa = mat_mul(&pm, &at);
            let pb = mat_vec(&pm, &bt);
            let s = r + dot(&bt, &pb);
            let bpa: V4 = core::array::from_fn(|j| (0..4).map(|k| bt[k] * pa[k][j]).sum());
            let apa = mat_mul(&at_t, &pa);
            let mut next = [[0.0; 4]; 4];
            let mut diff: f64 = 0.0;
            let mut norm: f64 = 0.0;
            for i in 0..4 {
                for j in 0..4 {
                    next[i][j] = q[i][j] + apa[i][j] - bpa[i] * bpa[j] / s;
                }
            }
            // keep P symmetric against rounding
            for i in 0..4 {
                for j in 0..4 {
                    let v = 0.5 * (next[i][j] + next[j][i]);
                    diff = diff.max((v - pm[i][j]).abs());
                    norm = norm.max(v.abs());
                    pm[i][j] = v;
                }
            }
            change = if norm > 0.0 { diff / norm } else { diff };
        }
        if change.is_nan() || change >= 1e-9 {
            return Err(PreviewError::NotConverged(change));
        }
        let pb = mat_vec(&pm, &bt);
        let s = r + dot(&bt, &pb);
        let pa = mat_mul(&pm, &at);
        let k: V4 = core::array::from_fn(|j| (0..4).map(|i| bt[i] * pa[i][j]).sum::<f64>() / s);
        let mut ac = at;
        for i in 0..4 {
            for j in 0..4 {
                ac[i][j] -= bt[i] * k[j];
            }
        }
        let ac_t = transpose(&ac);
        // X(1) = −Ãcᵀ P Ĩ, G_p(1) = −G_i, G_p(l) = B̃ᵀX(l−1)/s, X(l) = ÃcᵀX(l−1)
        let p_i: V4 = [pm[0][0], pm[1][0], pm[2][0], pm[3][0]];
        let mut x = mat_vec(&ac_t, &p_i).map(|v| -v);
        let mut preview = [0.0; PREVIEW_SAMPLES];
        preview[0] = -k[0];
        for g in preview.iter_mut().skip(1) {
            *g = dot(&bt, &x) / s;
            x = mat_vec(&ac_t, &x);
        }
        let gains =
            PreviewGains { integral: k[0], state: [k[1], k[2], k[3]], preview, a, b, c, closed_loop: ac };
        if !(gains.integral.is_finite()
            && gains.state.iter().all(|v| v.is_finite())
            && gains.preview.iter().all(|v| v.is_finite()))
        {
            return Err(PreviewError::NotConverged(f64::INFINITY));
        }
        Ok(gains)
    }
}

/// One axis of the cart-table model under preview control.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CartAxis {
    /// (c, ċ, c̈): CoM position (m), velocity (m/s), acceleration (m/s²).
    pub state: [f64; 3],
    /// Σ (p(i) − p_ref(i)), the integrated ZMP error, m.
    pub error_sum: f64,
}

impl CartAxis {
    /// At rest at `position` (CoM over the ZMP).
    pub fn at_rest(position: f64) -> Self {
        CartAxis { state: [position, 0.0, 0.0], error_sum: 0.0 }
    }

    /// The cart-table ZMP p = C x, m.
    pub fn zmp(&self, g: &PreviewGains) -> f64 {
        (0..3).map(|k| g.c[k] * self.state[k]).sum()
    }

    /// One control step: `reference(j)` is p_ref(k + j) for j = 0..=N (j = 0 now). Returns the
    /// jerk applied, m/s³. Exactly N + 1 calls to `reference`.
    pub fn step(&mut self, g: &PreviewGains, mut reference: impl FnMut(usize) -> f64) -> f64 {
        self.error_sum += self.zmp(g) - reference(0);
        let mut u = -g.integral * self.error_sum - (0..3).map(|k| g.state[k] * self.state[k]).sum::<f64>();
        for (j, gp) in g.preview.iter().enumerate() {
            u -= gp * reference(j + 1);
        }
        let x = self.state;
        for i in 0..3 {
            self.state[i] = (0..3).map(|k| g.a[i][k] * x[k]).sum::<f64>() + g.b[i] * u;
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gains() -> PreviewGains {
        PreviewGains::new(&PreviewParams::default()).unwrap()
    }

    #[test]
    fn closed_loop_is_stable() {
        // ‖Ãcⁿ‖ → 0: every closed-loop pole inside the unit circle
        let g = gains();
        let mut m = g.closed_loop;
        for _ in 0..10 {
            m = mat_mul(&m, &m); // Ãc^(2^10)
        }
        // (NaN-aware: an unstable loop overflows to inf and NaN)
        assert!(m.iter().flatten().all(|v| v.abs() < 1e-6), "closed loop not stable: Ãc^1024 = {m:?}");
    }

    #[test]
    fn preview_gains_have_kajitas_shape() {
        // G_p(1) = −G_i; the gains are negative and decay to ~0 at the horizon (0.8 s is
        // enough, Kajita 2003 Fig. 6); their sum balances the position gain, so a constant
        // reference held with the CoM at rest over it needs no jerk
        let g = gains();
        assert!(g.integral > 0.0);
        assert_eq!(g.preview[0], -g.integral);
        assert!(g.preview.iter().all(|v| *v <= 0.0));
        let peak = g.preview.iter().map(|v| v.abs()).fold(0.0, f64::max);
        let last = g.preview[PREVIEW_SAMPLES - 1].abs();
        assert!(last < 0.02 * peak, "not decayed: {last} of {peak}");
        let sum: f64 = g.preview.iter().sum();
        assert!((sum + g.state[0]).abs() < 1e-2 * g.state[0], "ΣG_p {sum} vs G_x0 {}", g.state[0]);
    }

    #[test]
    fn gains_match_an_independent_doubling_solution() {
        // scripts/preview_gains_reference.py: the same DARE solved by the structure-preserving
        // doubling algorithm in pure Python (z_c 0.25, T 0.01, Qe 1, R 1e-6)
        let g = gains();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
        assert!(close(g.integral, 656.6831863051684), "G_i {}", g.integral);
        for (got, want) in g.state.iter().zip([22857.579311518828, 4092.3776579396995, 76.95764791695507]) {
            assert!(close(*got, want), "G_x {got} vs {want}");
        }
        for (j, want) in [
            (1, -656.6831863051684),
            (2, -766.5075443375212),
            (10, -901.6881199117612),
            (40, -132.31566657703164),
            (80, -10.800036601922589),
        ] {
            assert!(close(g.preview[j - 1], want), "G_p({j}) {} vs {want}", g.preview[j - 1]);
        }
    }

    #[test]
    fn tracks_a_ramp_of_the_reference_with_preview() {
        // the reference ramps by 5 cm over 0.2 s from k = 100 (like a double support): the CoM
        // moves before it (preview), the ZMP error stays within 1 cm, and the CoM ends at rest
        // over the new reference
        let g = gains();
        let mut axis = CartAxis::at_rest(0.0);
        let reference = |k: usize| 0.05 * ((k as f64 - 100.0) / 20.0).clamp(0.0, 1.0);
        let mut max_err: f64 = 0.0;
        let mut moved_before = false;
        for k in 0..400 {
            axis.step(&g, |j| reference(k + j));
            let err = (axis.zmp(&g) - reference(k + 1)).abs();
            max_err = max_err.max(err);
            if k < 99 && axis.state[0] > 1e-3 {
                moved_before = true;
            }
        }
        assert!(moved_before, "no preview: the CoM did not move before the step");
        assert!(max_err < 0.01, "ZMP error {max_err}");
        assert!((axis.state[0] - 0.05).abs() < 1e-4 && axis.state[1].abs() < 1e-4, "{:?}", axis.state);
    }

    #[test]
    fn bad_parameters_are_named() {
        let bad = PreviewParams { com_height: f64::NAN, ..PreviewParams::default() };
        assert_eq!(PreviewGains::new(&bad), Err(PreviewError::InvalidParameter("com_height")));
        let few = PreviewParams { riccati_iterations: 3, ..PreviewParams::default() };
        assert!(matches!(PreviewGains::new(&few), Err(PreviewError::NotConverged(_))));
    }
}
