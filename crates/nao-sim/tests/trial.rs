//! Closed-loop trials: the controller of nao-control drives the simulated Nao through the
//! Robot trait, seeing only rendered frames. Outcomes are simulated, so the assertions are
//! about what must hold for any seed, plus a small seeded experiment that must succeed at
//! least sometimes.

use nao_control::ControlParams;
use nao_sim::trial::{run_experiment, run_trial, table, trial_seed, Failure, RobotKind, TrialSetup};
use nao_sim::world::SimParams;

#[test]
fn a_short_seeded_experiment_runs_to_the_end_and_picks_up_cubes() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let params = ControlParams::load(&root.join("assets/params_sim.toml")).unwrap();
    let results =
        run_experiment(6, 7, RobotKind::Nominal, &params, &SimParams::default(), 2, &|_, _| {}).unwrap();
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
    // reproducible trial by trial
    let again = run_trial(
        &TrialSetup::random(trial_seed(7, 2), RobotKind::Nominal),
        &params,
        &SimParams::default(),
        None,
    )
    .unwrap();
    assert_eq!(again, results[2]);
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
