//! Closed-loop trials: the controller of nao-control drives the simulated Nao through the
//! Robot trait, seeing only rendered frames. Outcomes are simulated, so the assertions are
//! about what must hold for any seed, plus a small seeded experiment that must succeed at
//! least sometimes.

use nao_control::ControlParams;
use nao_sim::protocol::Protocol;
use nao_sim::trial::{run_experiment, run_trial, table, trial_seed, Failure, RobotKind, TrialSetup};
use nao_sim::world::SimParams;

#[test]
fn a_short_seeded_experiment_runs_to_the_end_and_picks_up_cubes() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let params = ControlParams::load(&root.join("assets/params_sim.toml")).unwrap();
    let results =
        run_experiment(6, 7, RobotKind::Nominal, &params, &SimParams::kinematic(), 2, &|_, _| {}).unwrap();
    eprintln!("{}", table(&results));
    assert_eq!(results.len(), 6);
    for r in &results {
        assert!(r.attempts >= 1 && r.attempts <= 3);
        if let Some(reason) = r.failure_reason {
            // the name users see parses back to the same reason
            assert_eq!(reason.name().parse::<Failure>(), Ok(reason));
        }
        assert!(r.duration_s < 400.0, "every trial ends before the time limit");
        assert!(!r.transitions.is_empty());
    }
    assert!(results.iter().any(|r| r.success), "at least one of six seeded trials picks the cube up");
    // reproducible trial by trial: a session's first trial alone, a later one from the
    // previous trial's end temperatures on the session's robot (§5.7's protocol)
    let sim = SimParams::kinematic();
    let first = run_trial(&TrialSetup::random(trial_seed(7, 0), RobotKind::Nominal), &params, &sim, None);
    assert_eq!(first.unwrap(), results[0]);
    let setup = Protocol::THESIS.setup(7, 2, RobotKind::Nominal, results[1].end_temperatures.as_ref());
    assert_eq!(run_trial(&setup, &params, &sim, None).unwrap(), results[2]);
}

#[test]
fn robot_kinds_and_failures_parse_from_their_names_and_nothing_else() {
    for k in RobotKind::ALL {
        assert_eq!(k.name().parse::<RobotKind>(), Ok(k));
    }
    let e = "Another".parse::<RobotKind>().unwrap_err();
    assert!(e.to_string().contains("nominal, another"), "{e}");
    for f in Failure::ALL {
        assert_eq!(f.name().parse::<Failure>(), Ok(f));
    }
    assert!("fell".parse::<Failure>().is_err());
}

fn timed(seed: u64, time_limit: f64, vision_factor: u64) -> nao_sim::trial::TrialResult {
    use nao_control::executive::{CostModel, Latency};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let params = ControlParams::load(&root.join("assets/params_sim.toml")).unwrap();
    let setup = TrialSetup::random(seed, RobotKind::Nominal);
    let mut world = nao_sim::trial::world_of(&setup, &SimParams::kinematic()).unwrap();
    let timing = nao_sim::trial::TrialTiming {
        latency: Latency::ROBOT,
        costs: CostModel { vision_factor, ..CostModel::MEASURED },
    };
    nao_sim::trial::run_trial_timed(&mut world, &params, None, time_limit, &timing)
}

/// The executive's counters in a trial at the measured costs: one tick per 1/30 s of the
/// trial, a frame processed every other tick except while Specify's one-off model build holds
/// the CPU, no overrun.
#[test]
fn a_trial_carries_its_ticks_frames_and_overruns() {
    let r = timed(trial_seed(2012, 47), 400.0, 1);
    assert!(r.success, "{r:?}");
    let ticks = (r.duration_s * 30.0).round() as u64;
    assert!(r.ticks.abs_diff(ticks) <= 1, "{} ticks in {} s", r.ticks, r.duration_s);
    assert_eq!(r.overruns, 0);
    // Specify's model build (≈ 0.85 G Geode cycles, ≈ 51 ticks) drops the tasks of the ticks it covers
    assert!(r.dropped > 50 && r.dropped < 200, "{}", r.dropped);
    assert!(r.frames > r.ticks / 2 - 40 && r.frames <= r.ticks / 2 + 1, "{} frames", r.frames);
}

/// Degraded mode: vision made 8 times too slow (a tracked frame ≈ 40 M Geode cycles at the
/// measured 1.25 M instructions, more than its two-tick deadline; 3 times no longer was once
/// the saturated search and the tracker got cheaper) overruns its budget, the control steps that cannot start
/// before their deadline are dropped, and the next ticks are dropped until the CPU has caught
/// up; the loop stays on its clock (one tick per 1/30 s to the time limit) and ends.
#[test]
fn vision_too_slow_drops_work_and_the_loop_stays_on_time() {
    let r = timed(trial_seed(2012, 47), 20.0, 8);
    eprintln!("{} ticks {} frames {} overruns {} dropped", r.ticks, r.frames, r.overruns, r.dropped);
    assert_eq!(r.ticks, 600, "20 s of ticks");
    // every vision run that had work overran (the others: a state waiting on a motion)
    assert!(r.overruns > r.frames * 9 / 10 && r.overruns <= r.frames, "{} overruns", r.overruns);
    assert!(r.dropped > 100, "{}", r.dropped);
    assert_eq!(r.failure_reason, Some(Failure::TimeLimit));
    let normal = timed(trial_seed(2012, 47), 20.0, 1);
    assert_eq!(normal.overruns, 0);
    assert!(normal.frames > 250, "{}", normal.frames);
    // frames are dropped: fewer processed than at the measured costs
    assert!(r.frames < normal.frames * 9 / 10, "{} frames, {} normally", r.frames, normal.frames);
}

/// The observer (the MCAP recorder) sees the world at least once a camera period, also while
/// Specify's model build holds the CPU and the machine does not step.
#[test]
fn the_observer_sees_every_camera_period() {
    struct Gaps(f64, f64, usize);
    impl nao_sim::trial::Observer for Gaps {
        fn cycle(
            &mut self,
            world: &nao_sim::world::World,
            _: &nao_control::PickUp,
            _: Option<&nao_control::Transition>,
        ) {
            self.1 = self.1.max(world.time() - self.0);
            self.0 = world.time();
            self.2 += 1;
        }
    }
    let cube = nao_sim::world::Cube {
        position: nalgebra::Vector3::new(0.5, 0.0, 0.03),
        yaw: 0.0,
        colour: nao_sim::world::colour_rgb("blue").unwrap(),
    };
    let mut world =
        nao_sim::world::World::new(11, [0.0; 3], vec![cube], SimParams::kinematic(), false).unwrap();
    let mut gaps = Gaps(0.0, 0.0, 0);
    let r = nao_sim::trial::run_trial_in(&mut world, &ControlParams::default(), Some(&mut gaps), 8.0);
    assert!(r.dropped > 0, "Specify's model build was in the 8 s");
    assert!(gaps.1 <= 0.071, "largest gap {} s", gaps.1);
    assert!(gaps.2 >= 8 * 15 - 2, "{} calls", gaps.2);
}
