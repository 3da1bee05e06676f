//! Set-up shared by the experiment tests (`experiment.rs`, `experiment_sessions.rs`,
//! `experiment_mcap.rs`): a fresh results folder, and a run of an experiment's trials into one
//! that can be interrupted after some trials (as Ctrl-C does) and resumed; the dynamic robot's
//! tests' set-up in [`dynamic`], the scripted kneeling grasp in [`kneel`].

// each test file compiles this module on its own and uses a part of it
#![allow(dead_code)]

pub mod dynamic;
pub mod kneel;

use nao_sim::experiment::{run_trials, ExperimentSpec, ResultsDir, Run};
use nao_sim::trial::{RobotKind, TrialResult, TrialSetup};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// An empty folder `naopick-{group}-{name}-{pid}` in the system's temporary folder (removed
/// first if an earlier run left it), unique to this test process.
pub fn tmp(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("naopick-{group}-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `spec`'s trials not yet in `dir` with `trial` in `threads` workers (a nominal robot),
/// appending each finished trial to `dir`; with `stop_after: Some(k)`, asks the run to stop once
/// `k` trials of this run have finished (the trials running then still finish). Asserts that
/// the run says it was interrupted exactly when it left trials undone.
pub fn run_into(
    dir: &ResultsDir,
    spec: &ExperimentSpec,
    trial: &(dyn Fn(usize, &TrialSetup) -> Result<TrialResult, String> + Sync),
    threads: usize,
    stop_after: Option<usize>,
) -> Run {
    let stop = AtomicBool::new(false);
    let finished = AtomicUsize::new(0);
    let run = run_trials(
        spec,
        RobotKind::Nominal,
        trial,
        threads,
        dir.finished(),
        &stop,
        &|r| {
            dir.append(r).unwrap();
            if stop_after.is_some_and(|k| finished.fetch_add(1, Ordering::SeqCst) + 1 >= k) {
                stop.store(true, Ordering::SeqCst);
            }
        },
        &|_, _| {},
    );
    assert_eq!(run.interrupted, run.records.len() < spec.trials);
    run
}
