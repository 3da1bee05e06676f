//! Experiments on disk: every finished trial is kept, an interrupted run resumes to the same
//! table, another experiment's folder is refused, a panicking trial is that trial's error.

use nao_control::ControlParams;
use nao_sim::experiment::{run_trials, table, ExperimentSpec, ResultsDir, TrialRecord};
use nao_sim::trial::{run_trial, RobotKind, TrialResult, TrialSetup};
use nao_sim::world::SimParams;
use std::sync::atomic::AtomicBool;

mod common;

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp("exp", name)
}

/// A fast stand-in trial (the outcome derived from the seed) so the bookkeeping is tested
/// without simulating; one closed-loop run below uses the real trial.
fn fake_trial(setup: &TrialSetup) -> Result<TrialResult, String> {
    Ok(TrialResult {
        success: !setup.seed.is_multiple_of(3),
        attempts: 1 + (setup.seed % 3) as u32,
        failure_reason: setup.seed.is_multiple_of(3).then_some(nao_sim::trial::Failure::HandEmpty),
        duration_s: setup.seed as f64 % 17.0,
        ..TrialResult::default()
    })
}

fn run_into(dir: &ResultsDir, spec: &ExperimentSpec, stop_after: Option<usize>) -> Vec<TrialRecord> {
    common::run_into(dir, spec, &|_, s| fake_trial(s), 2, stop_after).records
}

#[test]
fn an_interrupted_experiment_resumes_to_the_uninterrupted_table() {
    let (p, s) = (ControlParams::default(), SimParams::kinematic());
    let spec = ExperimentSpec::new(30, 9, RobotKind::Nominal, &p, &s);
    let whole = run_into(&ResultsDir::open(&tmp("whole"), &spec, &p, &s).unwrap(), &spec, None);
    assert_eq!(whole.len(), 30);
    let d = tmp("parts");
    let first = run_into(&ResultsDir::open(&d, &spec, &p, &s).unwrap(), &spec, Some(7));
    assert!(first.len() >= 7 && first.len() < 30, "stopped early: {}", first.len());
    // a line cut off by the interruption is dropped, not a corrupt file
    let path = d.join("trials.jsonl");
    let mut text = std::fs::read_to_string(&path).unwrap();
    text.push_str("{\"trial\": 29, \"se");
    std::fs::write(&path, text).unwrap();
    let again = ResultsDir::open(&d, &spec, &p, &s).unwrap();
    assert_eq!(again.finished().len(), first.len(), "every finished trial is kept");
    let rest = run_into(&again, &spec, None);
    assert_eq!(rest, whole, "the resumed records equal the uninterrupted run's");
    assert_eq!(table(&rest), table(&whole));
    let lines = std::fs::read_to_string(&path).unwrap().lines().count();
    assert_eq!(lines, 30, "one line per trial, none twice");
}

#[test]
fn another_experiment_in_the_same_folder_is_refused() {
    let (p, s) = (ControlParams::default(), SimParams::kinematic());
    let d = tmp("refuse");
    let spec = ExperimentSpec::new(3, 1, RobotKind::Nominal, &p, &s);
    ResultsDir::open(&d, &spec, &p, &s).unwrap();
    let mut other = p;
    other.walk.c_x = 4.0;
    let e = ResultsDir::open(&d, &ExperimentSpec::new(3, 1, RobotKind::Nominal, &other, &s), &other, &s);
    let msg = e.err().expect("refused").to_string();
    assert!(msg.contains("another experiment"), "{msg}");
    assert!(ResultsDir::open(&d, &ExperimentSpec::new(3, 2, RobotKind::Nominal, &p, &s), &p, &s).is_err());
    assert!(ResultsDir::open(&d, &ExperimentSpec::new(3, 1, RobotKind::Another, &p, &s), &p, &s).is_err());
    std::fs::write(d.join("trials.jsonl"), "not json\n").unwrap();
    let msg = ResultsDir::open(&d, &spec, &p, &s).err().expect("corrupt").to_string();
    assert!(msg.contains("line 1"), "{msg}");
}

#[test]
fn a_trial_that_panics_is_its_own_error_and_the_others_go_on() {
    let spec =
        ExperimentSpec::new(6, 4, RobotKind::Nominal, &ControlParams::default(), &SimParams::kinematic());
    let bad = nao_sim::trial::trial_seed(4, 2);
    let trial = move |_: usize, setup: &TrialSetup| {
        if setup.seed == bad {
            panic!("injected fault");
        }
        fake_trial(setup)
    };
    let prev = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let run =
        run_trials(&spec, RobotKind::Nominal, &trial, 2, &[], &AtomicBool::new(false), &|_| {}, &|_, _| {});
    std::panic::set_hook(prev);
    assert!(!run.interrupted);
    assert_eq!(run.records.len(), 6);
    let r = &run.records[2];
    assert_eq!((r.seed, r.error.as_deref()), (bad, Some("injected fault")));
    assert!(run.records.iter().filter(|r| r.trial != 2).all(|r| r.error.is_none()));
    assert!(table(&run.records).contains("simulator error"));
}

#[test]
fn a_real_trial_record_matches_its_result() {
    let (p, s) = (ControlParams::default(), SimParams::kinematic());
    let spec = ExperimentSpec::new(1, 3, RobotKind::Nominal, &p, &s);
    let d = tmp("real");
    let dir = ResultsDir::open(&d, &spec, &p, &s).unwrap();
    let trial = |_: usize, setup: &TrialSetup| run_trial(setup, &p, &s, None).map_err(|e| e.to_string());
    let stop = AtomicBool::new(false);
    let run =
        run_trials(&spec, RobotKind::Nominal, &trial, 1, &[], &stop, &|r| dir.append(r).unwrap(), &|_, _| {});
    // a session's first trial is the trial of its seed alone, recorded with its session
    let mut setup = TrialSetup::random(nao_sim::trial::trial_seed(3, 0), RobotKind::Nominal);
    let alone = run_trial(&setup, &p, &s, None).unwrap();
    setup.session = Some((0, 0));
    assert_eq!(run.records[0], TrialRecord::new(0, &setup, &spec.params_hash, &alone));
    let on_disk = ResultsDir::open(&d, &spec, &p, &s).unwrap();
    assert_eq!(on_disk.finished(), &run.records[..]);
}
