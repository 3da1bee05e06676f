//! The names a trial's outcome is told by: the robot kind (§5.8) and the failure reasons
//! (Table 5.2), each parsed from and shown as one string.

use nao_control::{FailureReason, StateKind};

/// Which robot (§5.8). Parsed once, here: `"nominal"` / `"another"` (`FromStr`, clap's
/// `--robot`, Python's `robot=`); any other name is an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RobotKind {
    /// The nominal V3.3 with the calibration of Table 2.1.
    Nominal,
    /// Another V3.3: calibration and encoders perturbed within Table 5.5's spread.
    Another,
}

impl RobotKind {
    /// Every kind, in the order the CLI lists them.
    pub const ALL: [RobotKind; 2] = [RobotKind::Nominal, RobotKind::Another];

    /// The kind's name as users type it.
    pub fn name(self) -> &'static str {
        match self {
            RobotKind::Nominal => "nominal",
            RobotKind::Another => "another",
        }
    }
}

impl std::fmt::Display for RobotKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown robot kind or failure name.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} {got:?}; expected one of: {expected}")]
pub struct UnknownName {
    /// What was being parsed ("robot kind", "failure reason").
    pub what: &'static str,
    /// The name given.
    pub got: String,
    /// The accepted names, comma-separated.
    pub expected: String,
}

impl std::str::FromStr for RobotKind {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        RobotKind::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| UnknownName {
            what: "robot kind",
            got: s.to_string(),
            expected: RobotKind::ALL.map(RobotKind::name).join(", "),
        })
    }
}

/// Why a trial failed: the controller's reasons (Table 5.2) as the simulator scores them
/// against the truth, plus the simulator's own. The one list used by the trial loop, the CLI
/// table, Python (as [`Failure::name`] strings) and the tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Failure {
    /// No saturated blob in any search pose (§5.1).
    RoomEmpty,
    /// The tracker lost the cube while walking (§5.7).
    LostCubeWhileWalking,
    /// The cube was pushed away (the walk did not end, or the cube's position jumped).
    PushedCubeAway,
    /// The robot fell.
    Fell,
    /// The hand check found no cube after the last attempt, and the hand is really empty.
    HandEmpty,
    /// The hand check found no cube after the last attempt, but the cube is in the hand
    /// (Table 5.2's "hand-empty misdetection").
    HandEmptyMisdetection,
    /// The robot said Done, but the cube is not in its hand.
    HandCheckFalsePositive,
    /// Fine positioning did not reach `p_o` within its step bound.
    FinePositionFailed,
    /// A controller state exceeded its time bound.
    StateTimedOut,
    /// The trial's simulated-time limit ran out before the controller ended.
    TimeLimit,
}

impl Failure {
    /// Every failure, in the order tables list them.
    pub const ALL: [Failure; 10] = [
        Failure::RoomEmpty,
        Failure::LostCubeWhileWalking,
        Failure::PushedCubeAway,
        Failure::Fell,
        Failure::HandEmpty,
        Failure::HandEmptyMisdetection,
        Failure::HandCheckFalsePositive,
        Failure::FinePositionFailed,
        Failure::StateTimedOut,
        Failure::TimeLimit,
    ];

    /// The name users see (Table 5.2's wording where the thesis has one).
    pub fn name(self) -> &'static str {
        match self {
            Failure::RoomEmpty => "room is empty",
            Failure::LostCubeWhileWalking => "lost cube during walking",
            Failure::PushedCubeAway => "Nao pushed the cube away",
            Failure::Fell => "Nao fell",
            Failure::HandEmpty => "hand is empty",
            Failure::HandEmptyMisdetection => "hand is empty (misdetection)",
            Failure::HandCheckFalsePositive => "hand check false positive",
            Failure::FinePositionFailed => "fine positioning failed",
            Failure::StateTimedOut => "state timed out",
            Failure::TimeLimit => "time limit",
        }
    }

    /// How the simulator scores the controller's final state against the truth (`held`: the
    /// cube really is in the hand). `None` is a success.
    pub fn score(state: StateKind, held: bool) -> Option<Failure> {
        Some(match state {
            StateKind::Done if held => return None,
            StateKind::Done => Failure::HandCheckFalsePositive,
            StateKind::Failed(r) => match r {
                FailureReason::RoomEmpty => Failure::RoomEmpty,
                FailureReason::LostCubeWhileWalking => Failure::LostCubeWhileWalking,
                FailureReason::PushedCubeAway => Failure::PushedCubeAway,
                FailureReason::Fell => Failure::Fell,
                FailureReason::HandCheckFailed if held => Failure::HandEmptyMisdetection,
                FailureReason::HandCheckFailed => Failure::HandEmpty,
                FailureReason::FinePositionFailed => Failure::FinePositionFailed,
                FailureReason::Timeout(_) => Failure::StateTimedOut,
            },
            _ => Failure::TimeLimit,
        })
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Failure {
    type Err = UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Failure::ALL.into_iter().find(|k| k.name() == s).ok_or_else(|| UnknownName {
            what: "failure reason",
            got: s.to_string(),
            expected: Failure::ALL.map(Failure::name).join(", "),
        })
    }
}
