//! The §5.7 experiment with a chosen controller timing, to measure what the executive's delays
//! do (the CLI's `experiment` always runs with the robot's delays):
//!
//! `timing_experiment [--latency robot|none] [--vision-factor N] [--trials 50] [--seed 2012]
//! [--params assets/params_sim.toml] [--threads 2]`
//!
//! Prints Table 5.1/5.2 and the executive's totals (ticks, frames, overruns, dropped runs).

use nao_control::executive::{CostModel, Latency};
use nao_control::ControlParams;
use nao_sim::trial::{run_trial_timed, table, trial_seed, world_of, RobotKind, TrialSetup, TrialTiming};
use nao_sim::world::SimParams;

mod common;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |name: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned();
    let latency = match arg("--latency").as_deref() {
        None | Some("robot") => Latency::ROBOT,
        Some("none") => Latency::NONE,
        Some(other) => panic!("--latency robot|none, not {other}"),
    };
    let num = |name: &str, default: u64| arg(name).map_or(default, |s| s.parse().expect("a number"));
    let trials = num("--trials", 50) as usize;
    let seed = num("--seed", 2012);
    let threads = num("--threads", 2) as usize;
    let costs = CostModel { vision_factor: num("--vision-factor", 1), ..CostModel::MEASURED };
    let params = arg("--params").map_or_else(ControlParams::default, |p| {
        ControlParams::load(std::path::Path::new(&p)).expect("params")
    });
    let sim = SimParams::kinematic();
    let timing = TrialTiming { latency, costs };
    let results = common::jobs::parallel_map(threads, trials, |i| {
        let setup = TrialSetup::random(trial_seed(seed, i as u64), RobotKind::Nominal);
        let mut world = world_of(&setup, &sim).expect("valid set-up");
        run_trial_timed(&mut world, &params, None, setup.time_limit, &timing)
    });
    println!("{trials} trials, seed {seed}, {latency:?}, vision cost x{}\n", costs.vision_factor);
    println!("{}", table(&results));
    let sum = |f: fn(&nao_sim::trial::TrialResult) -> u64| results.iter().map(f).sum::<u64>();
    let sim_s: f64 = results.iter().map(|r| r.duration_s).sum();
    println!(
        "ticks {} frames {} overruns {} dropped {} simulated {sim_s:.0} s ({:.3} frames/s)",
        sum(|r| r.ticks),
        sum(|r| r.frames),
        sum(|r| r.overruns),
        sum(|r| r.dropped),
        sum(|r| r.frames) as f64 / sim_s
    );
    for (i, r) in results.iter().enumerate() {
        println!(
            "trial {i:>3}: {:<8} attempts {} duration {:>6.1} s {}",
            if r.success { "success" } else { "failed" },
            r.attempts,
            r.duration_s,
            r.failure_reason.map(|f| f.name()).unwrap_or("")
        );
    }
}
