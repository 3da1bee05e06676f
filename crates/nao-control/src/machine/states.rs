//! The machine's states: [`State`] with each state's data, [`StateKind`] without it, the
//! [`Transition`]s between them and why a pick-up failed ([`FailureReason`]).

use super::{FineState, GraspState, SearchState, WalkState};

/// Why a pick-up failed (Table 5.2, plus the bounds this implementation adds).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum FailureReason {
    /// No saturated blob in any search pose of any sweep (§5.1).
    RoomEmpty,
    /// The tracker lost the cube while walking (§5.7), and the searches after it
    /// (`machine.walk_searches`) did not find it again.
    LostCubeWhileWalking,
    /// The walk did not end (the thesis's symptom of a pushed cube), or the cube's measured
    /// position jumped away during fine positioning.
    PushedCubeAway,
    /// The robot fell.
    Fell,
    /// After the last attempt the hand check found no cube in the hand.
    HandCheckFailed,
    /// Fine positioning did not reach `p_o` within its step bound.
    FinePositionFailed,
    /// A state exceeded its time bound (payload: the state's name).
    Timeout(&'static str),
}

impl FailureReason {
    /// A short name, as in Table 5.2.
    pub fn name(&self) -> &'static str {
        match self {
            FailureReason::RoomEmpty => "room is empty",
            FailureReason::LostCubeWhileWalking => "lost cube during walking",
            FailureReason::PushedCubeAway => "Nao pushed the cube away",
            FailureReason::Fell => "Nao fell",
            FailureReason::HandCheckFailed => "hand is empty",
            FailureReason::FinePositionFailed => "fine positioning failed",
            FailureReason::Timeout(_) => "state timed out",
        }
    }
}

/// The states, without their data.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum StateKind {
    /// Looking for a saturated blob (§5.1).
    Search,
    /// Building the object model (§4.2).
    Specify,
    /// Walking with head tracking (§4.3).
    Walk,
    /// Stepping to `p_o` (§5.3).
    FinePosition,
    /// Standing at `p_o` until the joints have cooled enough to bow (§5.7's remedy for its
    /// fall; `machine.max_bow_temperature`).
    Cool,
    /// Bowing down (§5.4).
    BowDown,
    /// Visual servoing and closing the hand (§5.5).
    Grasp,
    /// Sitting up to look at the hand (§5.5).
    SitUp,
    /// Checking the hand (§5.5).
    Check,
    /// Standing up for another attempt (§5.6).
    StandUp,
    /// The cube is in the hand.
    Done,
    /// Gave up.
    Failed(FailureReason),
}

impl StateKind {
    /// The state's name, for logs.
    pub fn name(&self) -> &'static str {
        match self {
            StateKind::Search => "Search",
            StateKind::Specify => "Specify",
            StateKind::Walk => "Walk",
            StateKind::FinePosition => "FinePosition",
            StateKind::Cool => "Cool",
            StateKind::BowDown => "BowDown",
            StateKind::Grasp => "Grasp",
            StateKind::SitUp => "SitUp",
            StateKind::Check => "Check",
            StateKind::StandUp => "StandUp",
            StateKind::Done => "Done",
            StateKind::Failed(_) => "Failed",
        }
    }
}

/// One transition, for logs.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Transition {
    /// State left.
    pub from: StateKind,
    /// State entered.
    pub to: StateKind,
    /// Robot time, s.
    pub time: f64,
    /// Grasp attempt (1-based) at the time of the transition.
    pub attempt: u32,
}

/// The states with the data each one carries. A state's data is built by its constructor
/// (e.g. [`WalkState::new`]) when the state is entered, so no state starts with another's
/// leftovers.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum State {
    /// Looking for a saturated blob (§5.1).
    Search(SearchState),
    /// Building the object model (§4.2); the search to resume if the blob is gone.
    Specify(SearchState),
    /// Walking with head tracking (§4.3).
    Walk(WalkState),
    /// Stepping to `p_o` (§5.3).
    FinePosition(FineState),
    /// Standing at `p_o` until the joints have cooled enough to bow (§5.7).
    Cool,
    /// Bowing down (§5.4).
    BowDown,
    /// Visual servoing and closing the hand (§5.5).
    Grasp(GraspState),
    /// Sitting up to look at the hand (§5.5).
    SitUp,
    /// Checking the hand (§5.5).
    Check,
    /// Standing up for another attempt (§5.6).
    StandUp,
    /// The cube is in the hand.
    Done,
    /// Gave up.
    Failed(FailureReason),
}

impl State {
    /// The state without its data.
    pub fn kind(&self) -> StateKind {
        match self {
            State::Search(_) => StateKind::Search,
            State::Specify(_) => StateKind::Specify,
            State::Walk(_) => StateKind::Walk,
            State::FinePosition(_) => StateKind::FinePosition,
            State::Cool => StateKind::Cool,
            State::BowDown => StateKind::BowDown,
            State::Grasp(_) => StateKind::Grasp,
            State::SitUp => StateKind::SitUp,
            State::Check => StateKind::Check,
            State::StandUp => StateKind::StandUp,
            State::Done => StateKind::Done,
            State::Failed(r) => StateKind::Failed(*r),
        }
    }
}
