//! The command line of the closed-loop probes (`approach_probe`, `walk_lost`):
//! `[--physics kinematic|dynamic] [--params FILE] [other flags] [SEED ...]`.

use nao_control::ControlParams;
use nao_sim::world::PhysicsMode;

/// What every probe reads from its command line.
pub struct ProbeArgs {
    /// `--physics kinematic` or anything else (the rigid-body robot, also without the flag).
    pub physics: PhysicsMode,
    /// `--params FILE`'s control parameters (the thesis's without the flag).
    pub params: ControlParams,
    /// The trial seeds (1 without one).
    pub seeds: Vec<u64>,
}

impl ProbeArgs {
    /// Parses the program's arguments. A flag other than `--physics` and `--params` goes to
    /// `flag(name, rest)`, which reads its values from `rest` and returns whether it knew it;
    /// anything else is a seed (a panic when it is not a number).
    pub fn parse(mut flag: impl FnMut(&str, &mut dyn Iterator<Item = String>) -> bool) -> Self {
        let mut physics = PhysicsMode::Dynamic;
        let mut params = ControlParams::default();
        let mut seeds = Vec::new();
        let mut args = std::env::args().skip(1);
        while let Some(a) = args.next() {
            match a.as_str() {
                "--physics" => {
                    physics = match args.next().as_deref() {
                        Some("kinematic") => PhysicsMode::Kinematic,
                        _ => PhysicsMode::Dynamic,
                    }
                }
                "--params" => {
                    let p = args.next().expect("--params FILE");
                    params = ControlParams::load(std::path::Path::new(&p)).expect("control parameters");
                }
                s => {
                    if !flag(s, &mut args) {
                        seeds.push(s.parse::<u64>().expect("a seed"));
                    }
                }
            }
        }
        if seeds.is_empty() {
            seeds.push(1);
        }
        Self { physics, params, seeds }
    }
}
