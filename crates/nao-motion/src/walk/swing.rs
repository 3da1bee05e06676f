//! Swing-foot profiles: smooth on the ground plane, a raised-cosine lift, the sole kept flat.

/// The quintic smoothstep 10s³ − 15s⁴ + 6s⁵ on s clamped to [0, 1]: 0 → 0 and 1 → 1 with zero
/// velocity and acceleration at both ends, so the swing foot leaves and lands without a jolt.
pub fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// The swing foot's height above the floor at phase `s` ∈ [0, 1] of the single support, m:
/// (1 − cos 2πs)/2 · `height`, peaking at mid-swing, with zero vertical velocity at lift-off
/// and touch-down. Outside [0, 1] the foot is on the floor (0).
pub fn lift(s: f64, height: f64) -> f64 {
    if !(0.0..=1.0).contains(&s) {
        return 0.0;
    }
    0.5 * (1.0 - libm_cos(2.0 * core::f64::consts::PI * s)) * height
}

fn libm_cos(x: f64) -> f64 {
    nalgebra::ComplexField::cos(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_is_flat_at_the_ends() {
        assert_eq!(smoothstep(0.0), 0.0);
        assert_eq!(smoothstep(1.0), 1.0);
        assert_eq!(smoothstep(-1.0), 0.0);
        assert!((smoothstep(0.5) - 0.5).abs() < 1e-15);
        let h = 1e-6;
        assert!(smoothstep(h) / h < 1e-9, "velocity at lift-off");
        assert!((1.0 - smoothstep(1.0 - h)) / h < 1e-9, "velocity at touch-down");
        // monotone
        let mut last = 0.0;
        for k in 0..=100 {
            let v = smoothstep(k as f64 / 100.0);
            assert!(v >= last);
            last = v;
        }
    }

    #[test]
    fn lift_peaks_at_mid_swing_and_lands() {
        assert!((lift(0.5, 0.02) - 0.02).abs() < 1e-15);
        assert!(lift(0.0, 0.02).abs() < 1e-15 && lift(1.0, 0.02).abs() < 1e-15);
        assert_eq!(lift(1.5, 0.02), 0.0);
        assert!(lift(1e-4, 0.02) / 1e-4 < 1e-4, "lifts off with zero velocity");
    }
}
