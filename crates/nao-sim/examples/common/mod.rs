//! Set-up shared by the examples (`mod common;` in each): a closed-loop trial on the
//! rigid-body robot from the command line, the robots of a per-robot study, the scripted
//! kneeling grasp of `tests/common/kneel.rs`, the rigid robot kneeling in an empty room
//! (`kneeling`), marks on saved frames (`draw`), independent jobs on a few threads (`jobs`),
//! the probes' command line (`args`), the robot bowed over the cube at p_o (`bowed`) and the
//! replay of an experiment's trial from its `trials.jsonl` (`replay`).

// each example compiles this module on its own and uses a part of it
#![allow(dead_code)]

use nao_control::ControlParams;
use nao_sim::trial::{world_of, RobotKind, TrialSetup};
use nao_sim::world::{PhysicsMode, SimParams, World};

pub mod args;
pub mod bowed;
pub mod draw;
pub mod jobs;
#[path = "../../tests/common/kneel.rs"]
pub mod kneel;
pub mod kneeling;
pub mod replay;

/// Overrides `p`'s solver settings from the environment: `DT` (the physics step, s), `IT`
/// (the solver iterations), `PGS` (the PGS sweeps per iteration); unset variables keep `p`'s.
/// For measuring the behaviour-changing solver settings with the probes (issue 12's speed,
/// `dynamic/solver.rs`).
pub fn solver_from_env(p: &mut nao_sim::dynamic::DynamicParams) {
    let var = |k: &str| std::env::var(k).ok();
    if let Some(v) = var("DT").and_then(|v| v.parse().ok()) {
        p.dt = v;
    }
    if let Some(v) = var("IT").and_then(|v| v.parse().ok()) {
        p.iterations = v;
    }
    if let Some(v) = var("PGS").and_then(|v| v.parse().ok()) {
        p.pgs_iterations = v;
    }
}

/// A closed-loop trial on the rigid-body robot from `SEED [PARAMS]`, the 1st and 2nd
/// arguments: trial `SEED`'s random setup (a nominal robot; `default_seed` without one), the
/// control parameters of the TOML file `PARAMS` (the thesis's without one) and its world with
/// the cameras rendering.
pub fn dynamic_trial_from_args(default_seed: u64) -> (TrialSetup, ControlParams, World) {
    let seed: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(default_seed);
    let params = std::env::args()
        .nth(2)
        .map(|p| ControlParams::load(std::path::Path::new(&p)).expect("parameters"))
        .unwrap_or_default();
    let setup = TrialSetup::random(seed, RobotKind::Nominal);
    let mut sim = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    sim.camera.render_frames = true;
    let w = world_of(&setup, &sim).unwrap();
    (setup, params, w)
}

/// The robots of a per-robot study, from `[kinematic|dynamic] [robots] [first seed]` (the
/// 1st to 3rd of `args`, the program's name at 0).
#[derive(Clone, Copy, Debug)]
pub struct Robots {
    /// The robot's body (`dynamic`: the rigid-body robot; anything else the kinematic one).
    pub physics: PhysicsMode,
    /// How many robots (`default_robots` without the argument).
    pub robots: u64,
    /// The first robot's seed (1 without the argument).
    pub first: u64,
}

impl Robots {
    /// Parses `args` (see [`Robots`]).
    pub fn from_args(args: &[String], default_robots: u64) -> Self {
        let physics = match args.get(1).map(String::as_str) {
            Some("dynamic") => PhysicsMode::Dynamic,
            _ => PhysicsMode::Kinematic,
        };
        let robots = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(default_robots);
        let first = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
        Self { physics, robots, first }
    }

    /// The simulator's default parameters with this body and no rendered frames.
    pub fn sim_params(&self) -> SimParams {
        let mut sim = SimParams { physics: self.physics, ..Default::default() };
        sim.camera.render_frames = false;
        sim
    }

    /// The robots' seeds.
    pub fn seeds(&self) -> std::ops::Range<u64> {
        self.first..self.first + self.robots
    }
}
