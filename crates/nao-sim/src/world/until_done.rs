//! Waiting for the robot: step the world until it reports its motion done.
//!
//! The robot reports a recorded motion, a hand move or an arm that has not yet reached its
//! command as [`SensedState::moving`](nao_control::robot::SensedState::moving), as ALMotion's
//! `isRunning`/`wait` do. Tests, examples and benchmarks that play a motion and then look at
//! the result step the world in control cycles until that flag drops; these helpers are that
//! loop, once, with a timeout so that a motion that never ends is an error, not a hang.

use super::{World, WorldError};
use nao_control::robot::{Motion, Robot};

impl World {
    /// Steps the world one control cycle (`timing.dt`) at a time until the robot no longer
    /// reports a motion (`sensed().moving` false), calling `each` after every cycle (to log or
    /// track something on the way). Always steps at least one cycle. Returns the simulated
    /// seconds stepped.
    ///
    /// # Errors
    /// [`WorldError::Timeout`] for a `timeout_s` that is not a positive finite time;
    /// [`WorldError::StillMoving`] when the robot still moves after `timeout_s` (the world has
    /// then been stepped by `timeout_s`, rounded up to whole cycles).
    pub fn step_until_done(
        &mut self,
        timeout_s: f64,
        mut each: impl FnMut(&World),
    ) -> Result<f64, WorldError> {
        let cycles = self.cycles_within(timeout_s)?;
        let t0 = self.time();
        let dt = self.params.timing.dt;
        for _ in 0..cycles {
            self.step(dt);
            each(self);
            if !self.sensed().moving {
                return Ok(self.time() - t0);
            }
        }
        Err(WorldError::StillMoving { after_s: self.time() - t0 })
    }

    /// Plays `motion` ([`Robot::play_motion`]; a fallen robot plays none) and steps until it
    /// is done ([`World::step_until_done`]). Returns the simulated seconds it took.
    ///
    /// # Errors
    /// As [`World::step_until_done`]: a bad `timeout_s`, or the robot still moving after it.
    pub fn play_motion_until_done(&mut self, motion: Motion, timeout_s: f64) -> Result<f64, WorldError> {
        // check the timeout before the motion starts, so a bad one changes nothing
        self.cycles_within(timeout_s)?;
        self.play_motion(motion);
        self.step_until_done(timeout_s, |_| {})
    }

    /// How many control cycles fit in `timeout_s` (rounded up).
    fn cycles_within(&self, timeout_s: f64) -> Result<usize, WorldError> {
        if !(timeout_s.is_finite() && timeout_s > 0.0) {
            return Err(WorldError::Timeout { why: "must be a positive finite number of seconds" });
        }
        let dt = self.params.timing.dt;
        // at most a day of simulated time: a larger timeout is a mistake, not a wait
        if timeout_s > 86_400.0 {
            return Err(WorldError::Timeout { why: "must be at most a day (86 400 s)" });
        }
        Ok(((timeout_s / dt) - 1e-9).ceil().max(1.0) as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{SimParams, World};

    fn world() -> World {
        let mut p = SimParams::kinematic();
        p.camera.render_frames = false;
        World::new(1, [0.0, 0.0, 0.0], vec![], p, false).unwrap()
    }

    #[test]
    fn a_motion_is_played_to_its_end() {
        let mut w = world();
        let s = w.play_motion_until_done(Motion::BowDown, 30.0).unwrap();
        assert!(!w.sensed().moving);
        assert!(s > 1.0 && s < 30.0, "bow took {s} s");
        assert_eq!(w.posture(), crate::world::Posture::Bowed);
        assert!((w.time() - s).abs() < 1e-9);
    }

    #[test]
    fn a_motion_longer_than_the_timeout_is_an_error() {
        let mut w = world();
        let mut cycles = 0;
        w.play_motion(Motion::BowDown);
        let r = w.step_until_done(0.5, |_| cycles += 1);
        match r {
            Err(WorldError::StillMoving { after_s }) => assert!((after_s - 0.5).abs() < 1e-9, "{after_s}"),
            other => panic!("{other:?}"),
        }
        assert_eq!(cycles, 50);
        assert!(w.sensed().moving);
    }

    #[test]
    fn a_bad_timeout_is_refused_before_anything_moves() {
        let mut w = world();
        for t in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e9] {
            assert!(
                matches!(w.play_motion_until_done(Motion::BowDown, t), Err(WorldError::Timeout { .. })),
                "{t}"
            );
        }
        assert_eq!(w.time(), 0.0);
        assert!(!w.sensed().moving);
    }
}
