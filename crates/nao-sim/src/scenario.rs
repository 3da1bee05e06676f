//! Named scenarios: a set-up, a time budget and the outcome it must have — each runnable as
//! `naopick scenario NAME` (exit code 0 when the expected outcome happens) and each run by a
//! test (`tests/scenarios.rs`). Deterministic: every scenario has its own seed.

use crate::trial::{run_trial_in, Failure, RobotKind, TrialResult, UnknownName};
use crate::world::{colour_rgb, Cube, SimParams, World, WorldError};
use nalgebra::Vector3;
use nao_control::ControlParams;

/// The control parameters the scenarios run with: `assets/params_sim.toml` over
/// `assets/params.toml` (compiled in).
pub fn scenario_params() -> Result<ControlParams, String> {
    let overlay = include_str!("../../../assets/params_sim.toml").replace("extends = \"params.toml\"", "");
    ControlParams::from_toml_over(include_str!("../../../assets/params.toml"), &overlay)
}

/// What a scenario must end in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expected {
    /// The cube is picked up, on this attempt or earlier.
    SuccessBy(u32),
    /// The trial fails for this reason.
    Fails(Failure),
}

/// A named scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Its name (`naopick scenario NAME`).
    pub name: &'static str,
    /// What it shows.
    pub description: &'static str,
    /// Seed of the world.
    pub seed: u64,
    /// The robot.
    pub robot: RobotKind,
    /// The Nao frame in the room (x, y, θ).
    pub robot_pose: [f64; 3],
    /// The cubes: (x, y, colour name).
    pub cubes: &'static [(f64, f64, &'static str)],
    /// Simulated-time budget, s.
    pub time_limit: f64,
    /// The outcome it must have.
    pub expected: Expected,
}

/// Every scenario.
pub const SCENARIOS: [Scenario; 5] = [
    Scenario {
        name: "cube-ahead",
        description: "a blue cube 0.8 m straight ahead: picked up on the first attempt",
        seed: 101,
        robot: RobotKind::Nominal,
        robot_pose: [-0.3, 0.0, 0.0],
        cubes: &[(0.5, 0.0, "blue")],
        time_limit: 120.0,
        expected: Expected::SuccessBy(1),
    },
    Scenario {
        name: "cube-behind",
        description: "a red cube behind the robot: found after the search's body turns, then picked up",
        seed: 102,
        robot: RobotKind::Nominal,
        robot_pose: [0.2, 0.0, 0.0],
        cubes: &[(-0.4, 0.1, "red")],
        time_limit: 240.0,
        expected: Expected::SuccessBy(3),
    },
    Scenario {
        name: "empty-room",
        description: "no cube in the room: every search pose of every sweep sees nothing -> room is empty",
        seed: 103,
        robot: RobotKind::Nominal,
        robot_pose: [0.0, 0.0, 0.0],
        cubes: &[],
        time_limit: 300.0,
        expected: Expected::Fails(Failure::RoomEmpty),
    },
    Scenario {
        name: "two-cubes",
        description: "a green and a yellow cube: the robot specifies one and picks it up",
        seed: 104,
        robot: RobotKind::Nominal,
        robot_pose: [-0.4, -0.2, 0.3],
        cubes: &[(0.2, 0.0, "green"), (0.5, 0.6, "yellow")],
        time_limit: 240.0,
        expected: Expected::SuccessBy(3),
    },
    Scenario {
        name: "another-robot",
        description: "the cube ahead, seen by another robot (§5.8: calibration and encoders perturbed)",
        seed: 105,
        robot: RobotKind::Another,
        robot_pose: [-0.3, 0.1, -0.2],
        cubes: &[(0.3, 0.0, "blue")],
        time_limit: 240.0,
        expected: Expected::SuccessBy(3),
    },
];

/// The scenario named `name`.
pub fn find(name: &str) -> Result<&'static Scenario, UnknownName> {
    SCENARIOS.iter().find(|s| s.name == name).ok_or_else(|| UnknownName {
        what: "scenario",
        got: name.to_string(),
        expected: SCENARIOS.iter().map(|s| s.name).collect::<Vec<_>>().join(", "),
    })
}

/// A scenario's run: the trial and whether it had the expected outcome.
#[derive(Clone, Debug)]
pub struct ScenarioRun {
    /// The trial.
    pub result: TrialResult,
    /// True when the outcome is the expected one within the time budget.
    pub passed: bool,
}

impl Scenario {
    /// The scenario's world.
    pub fn world(&self, sim: &SimParams) -> Result<World, WorldError> {
        let cubes = self
            .cubes
            .iter()
            .map(|&(x, y, colour)| Cube {
                position: Vector3::new(x, y, sim.cubes.size / 2.0),
                yaw: sim.cubes.setup_yaw,
                colour: colour_rgb(colour).unwrap_or([25.0, 55.0, 190.0]),
            })
            .collect();
        World::new(self.seed, self.robot_pose, cubes, sim.clone(), self.robot == RobotKind::Another)
    }

    /// Whether a trial's result is the expected outcome.
    pub fn judge(&self, r: &TrialResult) -> bool {
        r.duration_s <= self.time_limit
            && match self.expected {
                Expected::SuccessBy(k) => r.success && r.attempts <= k,
                Expected::Fails(f) => r.failure_reason == Some(f),
            }
    }

    /// Runs the scenario with the control parameters `params`.
    pub fn run(&self, params: &ControlParams, sim: &SimParams) -> Result<ScenarioRun, WorldError> {
        let mut world = self.world(sim)?;
        let result = run_trial_in(&mut world, params, None, self.time_limit);
        Ok(ScenarioRun { passed: self.judge(&result), result })
    }
}
