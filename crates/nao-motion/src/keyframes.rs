//! A keyframe player for recorded motions (ALMotion's `angleInterpolation` for a stored
//! motion: joint targets with times, interpolated smoothly).
//!
//! A [`KeyframeMotion<J, K>`] holds up to `K` keyframes of `J` joint targets (fixed capacity in
//! the type, no allocation). Between keyframes each joint follows a monotone cubic Hermite
//! curve (Fritsch–Carlson, as in PCHIP): continuous in position and velocity, at rest at the
//! first and last keyframe, and never overshooting the keyframes' values — so a motion whose
//! keyframes respect the joint limits never leaves them. A [`KeyframePlayer`] plays a motion
//! from the robot's current posture: the posture at the start is an extra keyframe at time 0.

/// One keyframe: a time (s, from the motion's start) and the joint targets (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Keyframe<const J: usize> {
    /// Time from the start of the motion, s.
    pub time: f64,
    /// Joint targets, rad.
    #[cfg_attr(feature = "serde", serde(with = "serde_arrays"))]
    pub positions: [f64; J],
}

#[cfg(feature = "serde")]
mod serde_arrays {
    //! serde for `[f64; J]` of any `J` (serde's own impls stop at 32).
    use serde::de::{Error, SeqAccess, Visitor};
    use serde::ser::SerializeTuple;
    use serde::{Deserializer, Serializer};

    pub fn serialize<S: Serializer, const J: usize>(v: &[f64; J], s: S) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(J)?;
        for x in v {
            t.serialize_element(x)?;
        }
        t.end()
    }

    pub fn deserialize<'de, D: Deserializer<'de>, const J: usize>(d: D) -> Result<[f64; J], D::Error> {
        struct V<const J: usize>;
        impl<'de, const J: usize> Visitor<'de> for V<J> {
            type Value = [f64; J];
            fn expecting(&self, f: &mut core::fmt::Formatter) -> core::fmt::Result {
                write!(f, "{J} numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; J], A::Error> {
                let mut out = [0.0; J];
                for (k, o) in out.iter_mut().enumerate() {
                    *o = seq.next_element()?.ok_or_else(|| A::Error::invalid_length(k, &self))?;
                }
                Ok(out)
            }
        }
        d.deserialize_tuple(J, V::<J>)
    }
}

/// Why a keyframe was refused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyframeError {
    /// The motion already holds its capacity of keyframes.
    Full {
        /// The capacity, `K`.
        capacity: usize,
    },
    /// The keyframe's time or a target is NaN or infinite.
    NonFinite {
        /// Index the keyframe would have had.
        index: usize,
    },
    /// The keyframe's time is not after the previous one's (or is negative for the first).
    TimeNotIncreasing {
        /// Index the keyframe would have had.
        index: usize,
    },
}

/// A recorded motion: up to `K` keyframes of `J` joints, times strictly increasing from ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyframeMotion<const J: usize, const K: usize> {
    frames: [Keyframe<J>; K],
    len: usize,
}

impl<const J: usize, const K: usize> Default for KeyframeMotion<J, K> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const J: usize, const K: usize> KeyframeMotion<J, K> {
    /// An empty motion.
    pub const fn new() -> Self {
        KeyframeMotion { frames: [Keyframe { time: 0.0, positions: [0.0; J] }; K], len: 0 }
    }

    /// A motion from `(time, targets)` pairs, checked as [`KeyframeMotion::push`] checks them.
    pub fn from_frames(frames: &[(f64, [f64; J])]) -> Result<Self, KeyframeError> {
        let mut m = Self::new();
        for (t, q) in frames {
            m.push(*t, *q)?;
        }
        Ok(m)
    }

    /// Appends a keyframe at `time` (s from the start; after the last keyframe, ≥ 0 for the
    /// first) with joint targets `positions`.
    pub fn push(&mut self, time: f64, positions: [f64; J]) -> Result<(), KeyframeError> {
        let index = self.len;
        if index >= K {
            return Err(KeyframeError::Full { capacity: K });
        }
        if !time.is_finite() || !positions.iter().all(|q| q.is_finite()) {
            return Err(KeyframeError::NonFinite { index });
        }
        let previous = self.frames(index.checked_sub(1)).map_or(-f64::MIN_POSITIVE, |f| f.time);
        if time <= previous || time < 0.0 {
            return Err(KeyframeError::TimeNotIncreasing { index });
        }
        self.frames[index] = Keyframe { time, positions };
        self.len += 1;
        Ok(())
    }

    fn frames(&self, k: Option<usize>) -> Option<&Keyframe<J>> {
        k.filter(|k| *k < self.len).and_then(|k| self.frames.get(k))
    }

    /// The keyframes.
    pub fn keyframes(&self) -> &[Keyframe<J>] {
        &self.frames[..self.len]
    }

    /// Count of keyframes.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the motion has no keyframe.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Time of the last keyframe, s (0 when empty).
    pub fn duration(&self) -> f64 {
        self.keyframes().last().map_or(0.0, |f| f.time)
    }

    /// The targets at time `t` (s from the start), starting from `start` at time 0 if given
    /// (and if the first keyframe is after 0). Before the first point the first targets, after
    /// the last the last. `None` for an empty motion without a start or a non-finite `t`.
    pub fn sample(&self, t: f64, start: Option<&[f64; J]>) -> Option<[f64; J]> {
        if !t.is_finite() {
            return None;
        }
        let lead = start.filter(|_| self.keyframes().first().is_none_or(|f| f.time > 0.0));
        let n = self.len + usize::from(lead.is_some());
        let point = |i: usize| -> (f64, &[f64; J]) {
            match lead {
                Some(s) if i == 0 => (0.0, s),
                Some(_) => (self.frames[i - 1].time, &self.frames[i - 1].positions),
                None => (self.frames[i].time, &self.frames[i].positions),
            }
        };
        if n == 0 {
            return None;
        }
        let (t0, q0) = point(0);
        if n == 1 || t <= t0 {
            return Some(*q0);
        }
        let (tn, qn) = point(n - 1);
        if t >= tn {
            return Some(*qn);
        }
        // the segment [i, i + 1] holding t (at most K + 1 points: a bounded scan)
        let mut i = 0;
        while i + 2 < n && point(i + 1).0 <= t {
            i += 1;
        }
        let (ta, qa) = point(i);
        let (tb, qb) = point(i + 1);
        let h = tb - ta;
        let s = (t - ta) / h;
        // Hermite basis
        let (s2, s3) = (s * s, s * s * s);
        let (h00, h10, h01, h11) =
            (2.0 * s3 - 3.0 * s2 + 1.0, s3 - 2.0 * s2 + s, -2.0 * s3 + 3.0 * s2, s3 - s2);
        let tangent = |k: usize, j: usize| -> f64 {
            // Fritsch–Carlson / PCHIP tangent at point k for joint j; 0 at the ends
            if k == 0 || k + 1 >= n {
                return 0.0;
            }
            let (tp, qp) = point(k - 1);
            let (tk, qk) = point(k);
            let (tn, qn) = point(k + 1);
            let (h0, h1) = (tk - tp, tn - tk);
            let (d0, d1) = ((qk[j] - qp[j]) / h0, (qn[j] - qk[j]) / h1);
            if d0 * d1 <= 0.0 {
                return 0.0;
            }
            let (w1, w2) = (2.0 * h1 + h0, h1 + 2.0 * h0);
            (w1 + w2) / (w1 / d0 + w2 / d1)
        };
        Some(core::array::from_fn(|j| {
            h00 * qa[j] + h10 * h * tangent(i, j) + h01 * qb[j] + h11 * h * tangent(i + 1, j)
        }))
    }
}

/// What the player gives each cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlayerOutput<const J: usize> {
    /// Joint targets, rad.
    pub positions: [f64; J],
    /// Whether the motion has reached its last keyframe.
    pub finished: bool,
}

/// Plays a [`KeyframeMotion`] from the posture the robot is in when it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyframePlayer<const J: usize, const K: usize> {
    motion: KeyframeMotion<J, K>,
    started: Option<(f64, [f64; J])>,
}

impl<const J: usize, const K: usize> KeyframePlayer<J, K> {
    /// A player for `motion`, not started.
    pub fn new(motion: KeyframeMotion<J, K>) -> Self {
        KeyframePlayer { motion, started: None }
    }

    /// The motion played.
    pub fn motion(&self) -> &KeyframeMotion<J, K> {
        &self.motion
    }

    /// Starts (or restarts) the motion at time `now` (s) from the posture `current` (rad). A
    /// non-finite `now` or posture is refused.
    pub fn start(&mut self, now: f64, current: [f64; J]) -> Result<(), KeyframeError> {
        if !now.is_finite() || !current.iter().all(|q| q.is_finite()) {
            return Err(KeyframeError::NonFinite { index: 0 });
        }
        self.started = Some((now, current));
        Ok(())
    }

    /// The targets at time `now`, or `None` if not started (or `now` is not finite).
    pub fn cycle(&self, now: f64) -> Option<PlayerOutput<J>> {
        let (t0, from) = self.started.as_ref()?;
        let t = now - t0;
        let positions = self.motion.sample(t, Some(from))?;
        Some(PlayerOutput { positions, finished: t >= self.motion.duration() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion() -> KeyframeMotion<2, 4> {
        KeyframeMotion::from_frames(&[(0.5, [1.0, 0.0]), (1.0, [0.0, 0.5]), (2.0, [0.2, 1.0])]).unwrap()
    }

    #[test]
    fn passes_through_every_keyframe_and_holds_the_ends() {
        let m = motion();
        for f in m.keyframes() {
            let q = m.sample(f.time, None).unwrap();
            assert!((q[0] - f.positions[0]).abs() < 1e-12 && (q[1] - f.positions[1]).abs() < 1e-12);
        }
        assert_eq!(m.sample(0.0, None), Some([1.0, 0.0]));
        assert_eq!(m.sample(9.0, None), Some([0.2, 1.0]));
        assert_eq!(m.duration(), 2.0);
    }

    #[test]
    fn smooth_and_without_overshoot() {
        let m = motion();
        let start = [0.0, 0.0];
        let dt = 1e-4;
        let mut last = m.sample(0.0, Some(&start)).unwrap();
        let mut last_v = [0.0; 2];
        let mut t = dt;
        while t <= 2.2 {
            let q = m.sample(t, Some(&start)).unwrap();
            for j in 0..2 {
                let v = (q[j] - last[j]) / dt;
                // C¹: no jump in velocity between samples
                assert!((v - last_v[j]).abs() < 0.01, "velocity jump at {t}: {} → {v}", last_v[j]);
                last_v[j] = v;
                // no overshoot: within the keyframes' (and the start's) range
                assert!(q[j] >= -1e-12 && q[j] <= 1.0 + 1e-12, "{q:?} at {t}");
            }
            last = q;
            t += dt;
        }
        // at rest at the start and the end
        let v0 = (m.sample(1e-6, Some(&start)).unwrap()[0] - 0.0) / 1e-6;
        assert!(v0.abs() < 1e-3);
    }

    #[test]
    fn the_player_starts_from_the_current_posture() {
        let mut p = KeyframePlayer::new(motion());
        assert_eq!(p.cycle(1.0), None);
        p.start(10.0, [0.3, -0.2]).unwrap();
        let o = p.cycle(10.0).unwrap();
        assert_eq!(o.positions, [0.3, -0.2]);
        assert!(!o.finished);
        let o = p.cycle(10.5).unwrap();
        assert!((o.positions[0] - 1.0).abs() < 1e-12);
        let o = p.cycle(12.5).unwrap();
        assert!(o.finished && o.positions == [0.2, 1.0]);
        assert!(p.start(f64::NAN, [0.0; 2]).is_err());
    }

    #[test]
    fn bad_keyframes_are_refused() {
        let mut m = KeyframeMotion::<1, 2>::new();
        assert_eq!(m.sample(0.0, None), None);
        assert_eq!(m.push(-1.0, [0.0]), Err(KeyframeError::TimeNotIncreasing { index: 0 }));
        assert_eq!(m.push(0.5, [f64::NAN]), Err(KeyframeError::NonFinite { index: 0 }));
        m.push(0.5, [0.0]).unwrap();
        assert_eq!(m.push(0.5, [1.0]), Err(KeyframeError::TimeNotIncreasing { index: 1 }));
        m.push(0.7, [1.0]).unwrap();
        assert_eq!(m.push(0.9, [1.0]), Err(KeyframeError::Full { capacity: 2 }));
        assert_eq!(m.sample(f64::INFINITY, None), None);
        // a first keyframe at 0 is the start: the given posture is not used
        let m = KeyframeMotion::<1, 2>::from_frames(&[(0.0, [0.4]), (1.0, [0.0])]).unwrap();
        assert_eq!(m.sample(0.0, Some(&[9.0])), Some([0.4]));
    }

    #[test]
    fn works_for_all_26_joints() {
        let mut m = KeyframeMotion::<26, 3>::new();
        m.push(1.0, [0.5; 26]).unwrap();
        m.push(2.0, [-0.5; 26]).unwrap();
        let q = m.sample(1.5, Some(&[0.0; 26])).unwrap();
        assert!(q.iter().all(|v| v.abs() < 1e-12), "midway between ±0.5 with zero end tangents");
    }
}
