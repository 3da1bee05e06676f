//! Profiling a whole closed-loop trial of the dynamic robot (issue 12's speed): the path
//! `naopick trial --seed N --physics dynamic --params assets/params_sim.toml` runs
//! (controller, vision, both cameras, the World's cycle, the physics), stopped after a
//! simulated-time limit so that callgrind can take it.
//!
//! `cargo run --release -p nao-sim --example profile_trial -- [SEED] [SECONDS]` (defaults:
//! seed 1, the trial's own 400 s limit) prints the simulated seconds, the thread's CPU time
//! (`/proc/thread-self/schedstat`; wall clock where it is missing) and the milliseconds per
//! simulated second, the trial's outcome and how many frames it rendered. Under callgrind
//! (`valgrind --tool=callgrind target/release/examples/profile_trial 1 20`) the world's build
//! is in `nao_sim::trial::world_of`, the trial in `nao_sim::trial::run_trial_in`.
use nao_control::ControlParams;
use nao_sim::trial::{run_trial_in, world_of, RobotKind, TrialSetup};
use nao_sim::world::{PhysicsMode, SimParams};
use std::time::Instant;

/// This thread's CPU time, s, or the wall-clock time since `start`.
fn cpu_time(start: Instant) -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse::<f64>().ok()))
        .map_or_else(|| start.elapsed().as_secs_f64(), |ns| ns * 1e-9)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seed: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1);
    let setup = TrialSetup::random(seed, RobotKind::Nominal);
    let limit: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(setup.time_limit);
    let sim = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    let params = ControlParams::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/params_sim.toml"
    )))
    .expect("assets/params_sim.toml loads");
    let start = Instant::now();
    let mut world = world_of(&setup, &sim).expect("the trial's world builds");
    let built = cpu_time(start);
    let result = run_trial_in(&mut world, &params, None, limit);
    let cpu = cpu_time(start) - built;
    let (renders, frames) = world.bottom_room_renders();
    println!(
        "seed {seed}: {:.2} s simulated in {cpu:.2} s CPU ({:.1} ms per simulated second, {:.1}× real \
         time; world built in {built:.2} s); success {}, failure {:?}; {} controller frames, bottom \
         camera {frames} frames ({renders} rendered the room anew)",
        result.duration_s,
        1000.0 * cpu / result.duration_s,
        result.duration_s / cpu,
        result.success,
        result.failure_reason,
        result.frames,
    );
}
