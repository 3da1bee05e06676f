//! The thesis's experimental protocol (§5.7): the trials run in sessions on one robot.
//!
//! "In one experimental run, Nao tried five times to pick up the cube. Before the experiment
//! was started, the maximal joint temperature had to be less than 40 °C. After the five runs,
//! the 'naoqi' main executable was restarted. A blue coloured cube was placed randomly within
//! the room. The distance to the room border had to be larger than 30 cm." (§5.7)
//!
//! So the trials of one session share one robot (drawn from the session's first trial's seed,
//! [`crate::world::variation`]), and their joints stay warm: each trial starts from the
//! previous one's end temperatures, cooled over the rest between them
//! ([`crate::world::Temperatures`]). Each session starts cool, at the simulator's start
//! temperature, which must be below [`Protocol::max_start_temperature`]: the robot was cooled
//! (and NAOqi restarted) between sessions. Every trial draws its own set-up
//! ([`TrialSetup::random`]: the robot near the room's middle at a random heading, the cube at
//! a random place ≥ 0.30 m from the border, at a random yaw) and its own noise.
//!
//! A session's first trial is exactly the trial of its seed on its own
//! (`TrialSetup::random(trial_seed(seed, i))`), so [`Protocol::INDEPENDENT`] (sessions of
//! one trial) gives the independent trials of earlier versions.

use crate::trial::{trial_seed, RobotKind, TrialSetup};
use crate::world::{SimParams, Temperatures};
use serde::{Deserialize, Serialize};

/// How an experiment's trials are grouped into sessions (§5.7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Protocol {
    /// Trials per session on one robot, its joints warm from trial to trial. 5: §5.7, "In
    /// one experimental run, Nao tried five times to pick up the cube."
    pub session_length: usize,
    /// Rest between two trials of a session, s: the joints cool without load meanwhile (the
    /// cube is put back, the robot placed in the middle of the room). Ours, an assumption:
    /// 60 s; the thesis gives no time.
    pub rest_between_trials_s: f64,
    /// The hottest joint's temperature a session may start at, °C. 40 °C: §5.7, "Before the
    /// experiment was started, the maximal joint temperature had to be less than 40 °C."
    /// The simulator's start temperatures must be below it ([`Protocol::validate`]).
    pub max_start_temperature: f64,
}

impl Default for Protocol {
    /// [`Protocol::THESIS`].
    fn default() -> Self {
        Self::THESIS
    }
}

/// A protocol that cannot be run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProtocolError {
    /// A session needs at least one trial.
    #[error("session length must be at least 1, got {0}")]
    SessionLength(usize),
    /// The rest is not a finite, non-negative time.
    #[error("rest between trials must be a finite time >= 0 s, got {0}")]
    Rest(f64),
    /// The simulator's start temperature breaks §5.7's start condition.
    #[error("{field} = {value} °C: a session must start below {limit} °C (§5.7)")]
    HotStart {
        /// The simulator parameter.
        field: &'static str,
        /// Its value, °C.
        value: f64,
        /// The protocol's limit, °C.
        limit: f64,
    },
}

impl Protocol {
    /// The thesis's protocol: sessions of 5 trials, 60 s rests, starting below 40 °C.
    pub const THESIS: Protocol =
        Protocol { session_length: 5, rest_between_trials_s: 60.0, max_start_temperature: 40.0 };
    /// Every trial on its own robot, from the start temperature (sessions of one trial).
    pub const INDEPENDENT: Protocol = Protocol { session_length: 1, ..Protocol::THESIS };

    /// Sessions of `session_length` trials, the thesis's rest and start limit.
    pub fn with_session_length(session_length: usize) -> Self {
        Self { session_length, ..Self::THESIS }
    }

    /// Checks the protocol and that `sim`'s start temperatures (the kinematic world's and the
    /// motors') are below [`Protocol::max_start_temperature`].
    pub fn validate(&self, sim: &SimParams) -> Result<(), ProtocolError> {
        if self.session_length == 0 {
            return Err(ProtocolError::SessionLength(0));
        }
        if !(self.rest_between_trials_s.is_finite() && self.rest_between_trials_s >= 0.0) {
            return Err(ProtocolError::Rest(self.rest_between_trials_s));
        }
        let limit = self.max_start_temperature;
        for (field, value) in [
            ("hazards.start_temperature", sim.hazards.start_temperature),
            ("dynamic.thermal.start_temperature", sim.dynamic.thermal.start_temperature),
        ] {
            if !(value < limit) {
                return Err(ProtocolError::HotStart { field, value, limit });
            }
        }
        Ok(())
    }

    fn len(&self) -> usize {
        self.session_length.max(1)
    }

    /// (session, index in it) of trial `trial`.
    pub fn session_of(&self, trial: usize) -> (usize, usize) {
        (trial / self.len(), trial % self.len())
    }

    /// The number of sessions `trials` trials make (the last one may be short).
    pub fn sessions(&self, trials: usize) -> usize {
        trials.div_ceil(self.len())
    }

    /// The trials of session `session` among `trials` trials, in order.
    pub fn trials_of(&self, session: usize, trials: usize) -> std::ops::Range<usize> {
        let first = session.saturating_mul(self.len()).min(trials);
        first..first.saturating_add(self.len()).min(trials)
    }

    /// The set-up of trial `trial` of the experiment `seed`: its own random set-up
    /// (`TrialSetup::random(trial_seed(seed, trial))`) on its session's robot, starting from
    /// `previous` (the previous trial's end temperatures; ignored for a session's first trial,
    /// None after a trial that could not run) cooled over the rest (by the world, as its
    /// simulator parameters cool joints: [`crate::trial::world_of`]).
    pub fn setup(
        &self,
        seed: u64,
        trial: usize,
        robot: RobotKind,
        previous: Option<&Temperatures>,
    ) -> TrialSetup {
        let (session, index) = self.session_of(trial);
        let first = session * self.len();
        let mut setup = TrialSetup::random(trial_seed(seed, trial as u64), robot);
        setup.robot_seed = trial_seed(seed, first as u64);
        setup.session = Some((session, index));
        if index > 0 {
            setup.start_temperatures = previous.cloned();
            setup.rest_before_s = self.rest_between_trials_s;
        }
        setup
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sessions_group_consecutive_trials_and_the_first_is_the_trial_alone() {
        let p = Protocol::THESIS;
        assert_eq!(p.session_of(0), (0, 0));
        assert_eq!(p.session_of(7), (1, 2));
        assert_eq!(p.sessions(50), 10);
        assert_eq!(p.sessions(12), 3);
        assert_eq!(p.trials_of(2, 12), 10..12);
        assert_eq!(p.trials_of(5, 12), 12..12);
        let hot = Temperatures::All(55.0);
        let first = p.setup(9, 5, RobotKind::Nominal, Some(&hot));
        let alone = TrialSetup::random(trial_seed(9, 5), RobotKind::Nominal);
        assert_eq!(
            (first.robot_seed, first.robot_pose, first.start_temperatures.clone()),
            (alone.seed, alone.robot_pose, None)
        );
        let third = p.setup(9, 7, RobotKind::Nominal, Some(&hot));
        assert_eq!(third.robot_seed, trial_seed(9, 5), "the session's robot");
        assert_eq!(third.seed, trial_seed(9, 7), "the trial's own set-up and noise");
        assert_eq!((third.start_temperatures, third.rest_before_s), (Some(hot.clone()), 60.0));
        let single = Protocol::INDEPENDENT.setup(9, 7, RobotKind::Nominal, Some(&hot));
        assert_eq!((single.robot_seed, single.start_temperatures), (trial_seed(9, 7), None));
    }

    #[test]
    fn a_bad_protocol_or_a_hot_start_is_refused() {
        let sim = SimParams::default();
        assert_eq!(Protocol::THESIS.validate(&sim), Ok(()));
        assert!(Protocol::with_session_length(0).validate(&sim).is_err());
        let p = Protocol { rest_between_trials_s: f64::NAN, ..Protocol::THESIS };
        assert!(matches!(p.validate(&sim), Err(ProtocolError::Rest(_))));
        let mut hot = sim.clone();
        hot.hazards.start_temperature = 41.0;
        let e = Protocol::THESIS.validate(&hot).unwrap_err();
        assert!(e.to_string().contains("hazards.start_temperature"), "{e}");
    }
}
