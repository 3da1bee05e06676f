//! `naopick`: the simulator's command line.
//!
//! - `naopick` / `naopick experiment`: the thesis's pick-up experiment (§5.7) in simulation,
//!   seeded, with a progress bar, reported as Tables 5.1/5.2 (`--trials 50` for the full run).
//! - `naopick render`: renders a scene from the bottom camera to PNG for a person to look at.
//! - `naopick geometry`: the thesis's camera geometry.

use clap::{Parser, Subcommand};
use nao_control::ControlParams;
use nao_geom::camera::{Pixel, BOTTOM_CAMERA_V33, TOP_CAMERA_V33};
use nao_sim::experiment::{run_experiment_trial, run_trials, ExperimentSpec, ResultsDir};
use nao_sim::protocol::Protocol;
use nao_sim::trial::{table, world_of, RobotKind, TrialSetup};
use nao_sim::world::{PhysicsMode, SimParams};

#[derive(Parser)]
#[command(name = "naopick", about = "naopick: the simulated Nao V3.3 picking up foam cubes (thesis §5)")]
struct Args {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// The pick-up experiment of §5.7 (default: 10 trials).
    Experiment {
        /// Number of trials (the thesis ran 50).
        #[arg(long, default_value_t = 10)]
        trials: usize,
        /// Experiment seed; trial i uses seed * 1000003 + i.
        #[arg(long, default_value_t = 2012)]
        seed: u64,
        /// Worker threads.
        #[arg(long, default_value_t = 2)]
        threads: usize,
        #[command(flatten)]
        world: WorldArgs,
        /// Results folder (trials.jsonl, the parameters); the same command with the same folder
        /// resumes an interrupted run. Default: a new folder under runs/.
        #[arg(long)]
        out: Option<std::path::PathBuf>,
        /// Record every trial to an MCAP beside trials.jsonl (DIR/trial-0007.mcap; a trial's
        /// file is written as .part and renamed when finished).
        #[arg(long)]
        mcap: bool,
        /// Trials per session on one robot, its joints warm from trial to trial (§5.7: "Nao
        /// tried five times"); 1 gives independent trials.
        #[arg(long, default_value_t = Protocol::THESIS.session_length)]
        session_length: usize,
        /// Rest between two trials of a session, s (the joints cool meanwhile).
        #[arg(long, default_value_t = Protocol::THESIS.rest_between_trials_s)]
        rest_s: f64,
    },
    /// One seeded trial, optionally recorded to MCAP (open it in Foxglove).
    Trial {
        /// Trial seed (the set-up is TrialSetup::random(seed)).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Record to this MCAP file.
        #[arg(long)]
        mcap: Option<std::path::PathBuf>,
        #[command(flatten)]
        world: WorldArgs,
        /// Print the trial result as one JSON object instead of the log.
        #[arg(long)]
        json: bool,
    },
    /// Render the bottom camera's view of a seeded scene to a PNG.
    Render {
        /// Seed of the scene.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output file.
        #[arg(long, default_value = "scene.png")]
        out: std::path::PathBuf,
    },
    /// Run a named scenario in the kinematic world (exit code 0 when its expected outcome
    /// happens); --list lists them.
    Scenario {
        /// The scenario's name.
        name: Option<String>,
        /// List the scenarios.
        #[arg(long)]
        list: bool,
    },
    /// Print the camera geometry of Tables 2.1/2.2.
    Geometry,
    /// Print the thesis's control parameters as TOML (the content of assets/params_thesis.toml;
    /// the robot's, assets/params.toml, change four of them).
    Params,
    /// Print the default simulator parameters as TOML (the content of assets/sim.toml).
    SimParams,
}

/// The control parameters of `path` (or the robot's, assets/params.toml); a bad file ends the
/// program with the loader's message, which names the key.
fn load_params(path: Option<&std::path::Path>) -> ControlParams {
    or_exit(path.map_or_else(ControlParams::robot, ControlParams::load))
}

/// The simulator parameters of `path` (or the defaults of assets/sim.toml); a bad file ends
/// the program with a message naming the key.
fn load_sim_params(path: Option<&std::path::Path>) -> SimParams {
    path.map_or_else(SimParams::default, |p| {
        or_exit(SimParams::load(p).map_err(|e| format!("{}: {e}", p.display())))
    })
}

/// A new results folder under `runs/`: the seed and the start time.
fn default_out_dir(seed: u64) -> std::path::PathBuf {
    let secs =
        std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    std::path::PathBuf::from("runs").join(format!("experiment-seed{seed}-{secs}"))
}

/// The robot, the controller's and the simulator's parameters and the physics: what
/// `experiment` and `trial` share.
#[derive(clap::Args)]
struct WorldArgs {
    /// Which robot (§5.8).
    #[arg(long, value_enum, default_value_t = RobotKind::Nominal)]
    robot: RobotKind,
    /// Control parameters (TOML), e.g. assets/params_thesis.toml (the thesis's own values);
    /// default: assets/params.toml (the robot's: the thesis's but five, documented there).
    #[arg(long)]
    params: Option<std::path::PathBuf>,
    /// Simulator parameters (TOML, the form of assets/sim.toml); default: assets/sim.toml's values.
    #[arg(long)]
    sim_params: Option<std::path::PathBuf>,
    /// The robot's physics (overrides the simulator parameters' `physics`, default
    /// "dynamic"): the rigid-body robot, or the kinematic idealisation (~7x faster; its box-test
    /// grasp was designed on --params assets/params_thesis.toml).
    #[arg(long, value_enum)]
    physics: Option<PhysicsMode>,
}

impl WorldArgs {
    /// The default world: the nominal robot, assets/params.toml's parameters, assets/sim.toml's.
    fn defaults() -> Self {
        Self { robot: RobotKind::Nominal, params: None, sim_params: None, physics: None }
    }

    /// The control and simulator parameters (with `--physics` applied); a bad file ends the
    /// program with a message.
    fn load(&self) -> (ControlParams, SimParams) {
        let mut sim = load_sim_params(self.sim_params.as_deref());
        if let Some(p) = self.physics {
            sim.physics = p;
        }
        (load_params(self.params.as_deref()), sim)
    }
}

/// The value, or the program ends with the error's message (exit code 2).
fn or_exit<T, E: std::fmt::Display>(r: Result<T, E>) -> T {
    r.unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    })
}

fn main() {
    let args = Args::parse();
    match args.command.unwrap_or(Command::Experiment {
        trials: 10,
        seed: 2012,
        threads: 2,
        world: WorldArgs::defaults(),
        out: None,
        mcap: false,
        session_length: Protocol::THESIS.session_length,
        rest_s: Protocol::THESIS.rest_between_trials_s,
    }) {
        Command::Experiment { trials, seed, threads, world, out, mcap, session_length, rest_s } => {
            let robot = world.robot;
            let (control, sim) = world.load();
            let protocol = Protocol { session_length, rest_between_trials_s: rest_s, ..Protocol::THESIS };
            or_exit(protocol.validate(&sim));
            let spec =
                ExperimentSpec { mcap, protocol, ..ExperimentSpec::new(trials, seed, robot, &control, &sim) };
            let out = out.unwrap_or_else(|| default_out_dir(seed));
            let dir = match ResultsDir::open(&out, &spec, &control, &sim) {
                Ok(d) => d,
                Err(e) => {
                    eprintln!("error: {e}");
                    std::process::exit(2);
                }
            };
            let resumed = dir.finished().len();
            println!(
                "results: {}/trials.jsonl{}",
                out.display(),
                if resumed > 0 {
                    format!(" (resuming: {resumed} of {trials} trials already finished)")
                } else {
                    String::new()
                }
            );
            // Ctrl-C / SIGTERM: finish the trials running, keep every finished one, say how to resume
            let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
            let flag = stop.clone();
            if let Err(e) = ctrlc::set_handler(move || flag.store(true, std::sync::atomic::Ordering::SeqCst))
            {
                eprintln!(
                    "warning: no Ctrl-C handler ({e}); an interrupted run still keeps its finished trials"
                );
            }
            let bar = indicatif::ProgressBar::new(trials as u64);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} trials  {elapsed_precise} (eta {eta})",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            bar.set_position(resumed as u64);
            let write_error = std::sync::Mutex::new(None);
            let t0 = std::time::Instant::now();
            let run = run_trials(
                &spec,
                robot,
                &|i, setup| {
                    let path = mcap.then(|| dir.mcap_path(i));
                    run_experiment_trial(setup, &control, &sim, path.as_deref())
                },
                threads,
                dir.finished(),
                &stop,
                &|r| {
                    if let Err(e) = dir.append(r) {
                        stop.store(true, std::sync::atomic::Ordering::SeqCst);
                        *write_error.lock().unwrap_or_else(|e| e.into_inner()) = Some(e.to_string());
                    }
                },
                &|d, _| bar.set_position(d as u64),
            );
            bar.finish_and_clear();
            if let Some(e) = write_error.into_inner().unwrap_or_else(|e| e.into_inner()) {
                eprintln!("error: {e}");
                std::process::exit(1);
            }
            if run.interrupted {
                eprintln!(
                    "interrupted: {} of {trials} trials are in {}/trials.jsonl (their MCAPs, if any, \
                     finished); run the same command with --out {} to resume",
                    run.records.len(),
                    out.display(),
                    out.display()
                );
                std::process::exit(130);
            }
            println!(
                "Pick-up experiment (§5.7) in simulation: {trials} trials, seed {seed}, robot {robot}, \
                 sessions of {session_length} ({rest_s} s rests)\n"
            );
            println!("{}", table(&run.records));
            let simulated: f64 = run.records.iter().map(|r| r.duration_s).sum();
            println!("simulated {simulated:.0} s in {:.1} s wall time", t0.elapsed().as_secs_f64());
            for r in &run.records {
                println!(
                    "trial {:>3} (session {:>2}.{}, start {:>4.1} °C): {:<8} attempts {} duration {:>6.1} s {}{}",
                    r.trial,
                    r.session.unwrap_or(r.trial),
                    r.session_trial.unwrap_or(0),
                    r.start_temperature_c.unwrap_or(f64::NAN),
                    if r.success { "success" } else { "failed" },
                    r.attempts,
                    r.duration_s,
                    r.failure_reason.as_deref().unwrap_or(""),
                    r.error.as_deref().map(|e| format!("error (seed {}): {e}", r.seed)).unwrap_or_default()
                );
            }
        }
        Command::Render { seed, out } => {
            let world =
                or_exit(world_of(&TrialSetup::random(seed, RobotKind::Nominal), &SimParams::default()));
            let rgb = nao_sim::render::yuyv_to_rgb8(world.frame());
            match nao_sim::render::save_png(&out, &rgb) {
                Ok(()) => println!("wrote {}", out.display()),
                Err(e) => {
                    eprintln!("error: {}: {e}", out.display());
                    std::process::exit(1);
                }
            }
        }
        Command::Trial { seed, mcap, world: args, json } => {
            let setup = TrialSetup::random(seed, args.robot);
            let (params, sim) = args.load();
            let mut world = or_exit(world_of(&setup, &sim));
            let result = match &mcap {
                Some(path) => {
                    let mut rec = match nao_sim::record::McapRecorder::create(path) {
                        Ok(r) => r,
                        Err(e) => {
                            eprintln!("error: {e}");
                            std::process::exit(1);
                        }
                    };
                    let r =
                        nao_sim::trial::run_trial_in(&mut world, &params, Some(&mut rec), setup.time_limit);
                    if let Err(e) = rec.finish() {
                        eprintln!("error: {}: {e}", path.display());
                        std::process::exit(1);
                    }
                    if !json {
                        println!("recorded {}", path.display());
                    }
                    r
                }
                None => nao_sim::trial::run_trial_in(&mut world, &params, None, setup.time_limit),
            };
            if json {
                println!("{}", nao_sim::trial::result_json(&result));
                return;
            }
            for t in &result.transitions {
                println!("{:7.2} s  {:?} -> {:?} (attempt {})", t.time, t.from, t.to, t.attempt);
            }
            for (time, e) in &result.control_errors {
                println!("{time:7.2} s  control error: {e}");
            }
            println!(
                "success {} attempts {} reason {} duration {:.1} s",
                result.success,
                result.attempts,
                result.failure_reason.map(|f| f.name()).unwrap_or("none"),
                result.duration_s
            );
        }
        Command::Scenario { name, list } => {
            if list || name.is_none() {
                for s in nao_sim::scenario::SCENARIOS {
                    println!("{:<24} {}", s.name, s.description);
                }
                return;
            }
            let name = name.unwrap_or_default();
            let scenario = match nao_sim::scenario::find(&name) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    std::process::exit(2);
                }
            };
            let params = match nao_sim::scenario::scenario_params() {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("error: scenario parameters: {e}");
                    std::process::exit(2);
                }
            };
            let run = or_exit(scenario.run(&params, &SimParams::kinematic()));
            let r = &run.result;
            println!("{}: {}", scenario.name, scenario.description);
            println!(
                "expected {:?} within {:.0} s; got success {} attempts {} reason {} after {:.1} s",
                scenario.expected,
                scenario.time_limit,
                r.success,
                r.attempts,
                r.failure_reason.map(|f| f.name()).unwrap_or("none"),
                r.duration_s
            );
            println!("{}", if run.passed { "PASS" } else { "FAIL" });
            if !run.passed {
                std::process::exit(1);
            }
        }
        Command::Params => print!("{}", ControlParams::default().to_toml()),
        Command::SimParams => print!("{}", SimParams::default().to_toml()),
        Command::Geometry => {
            for (name, cam) in [("bottom", BOTTOM_CAMERA_V33), ("top", TOP_CAMERA_V33)] {
                let i = cam.intrinsics;
                println!(
                    "{name}: fx {} fy {} px {} py {} dist {:?}",
                    i.fx,
                    i.fy,
                    i.px,
                    i.py,
                    cam.distortion.to_opencv()
                );
                if let Ok((y, p)) = cam.pixel_to_angles(Pixel::new(0.0, 0.0)) {
                    println!("  pixel (0, 0): yaw {y:.4} rad, pitch {p:.4} rad");
                }
            }
        }
    }
}
