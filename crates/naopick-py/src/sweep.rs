//! `naopick.experiment_session`, `experiment_trial` and `params_hash`: one session (or one
//! independent trial) of an experiment as `naopick experiment --out` records it, for sweeps that
//! schedule the work themselves (Ray).

use crate::convert::value_error;
use crate::sim::{control_params, parse_robot, sim_params};
use nao_sim::experiment::{run_session, ExperimentSpec, TrialRecord};
use nao_sim::protocol::Protocol;
use nao_sim::trial::{run_trial, trial_seed, TrialResult, TrialSetup};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::AtomicBool;

/// The record as a dict with the keys and values of a `trials.jsonl` line.
fn record_dict<'py>(py: Python<'py>, r: &TrialRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("trial", r.trial)?;
    d.set_item("seed", r.seed)?;
    d.set_item("robot", &r.robot)?;
    d.set_item("params_hash", &r.params_hash)?;
    d.set_item("robot_pose", r.robot_pose.to_vec())?;
    d.set_item("cube", (r.cube.0, r.cube.1, &r.cube.2))?;
    d.set_item("success", r.success)?;
    d.set_item("attempts", r.attempts)?;
    d.set_item("failure_reason", r.failure_reason.as_deref())?;
    d.set_item("duration_s", r.duration_s)?;
    d.set_item("transitions", r.transitions)?;
    d.set_item("control_errors", r.control_errors)?;
    d.set_item("ticks", r.ticks)?;
    d.set_item("frames", r.frames)?;
    d.set_item("overruns", r.overruns)?;
    d.set_item("error", r.error.as_deref())?;
    Ok(d)
}

/// experiment_trial(trial, seed, robot="nominal", params=None, sim_params=None, physics=None) -> dict:
/// trial `trial` of the experiment `seed` (set up by `trial_seed(seed, trial)`) as an
/// independent trial, as `naopick experiment --session-length 1` runs it (it shares no robot
/// or warm joints with other trials; §5.7's sessions: `experiment_session`) (the GIL released
/// meanwhile), as its `trials.jsonl` record: a
/// dict with the keys trial, seed, robot, params_hash, robot_pose, cube, success, attempts,
/// failure_reason, duration_s, transitions, control_errors, ticks, frames, overruns, error. A
/// trial that panics comes back with its message in `error`; bad parameters are a ValueError.
#[pyfunction]
#[pyo3(signature = (trial, seed, robot = "nominal", params = None, sim_params = None, physics = None))]
pub fn experiment_trial<'py>(
    py: Python<'py>,
    trial: usize,
    seed: u64,
    robot: &str,
    params: Option<std::path::PathBuf>,
    sim_params: Option<std::path::PathBuf>,
    physics: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = parse_robot(robot)?;
    let control = control_params(params.as_deref())?;
    let sim = self::sim_params(sim_params.as_deref(), physics)?;
    sim.validate().map_err(|e| value_error(e.to_string()))?;
    let hash = ExperimentSpec::params_hash(&control, &sim);
    let setup = TrialSetup::random(trial_seed(seed, trial as u64), kind);
    let outcome = py.detach(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_trial(&setup, &control, &sim, None)))
    });
    let record = match outcome {
        Ok(Ok(r)) => TrialRecord::new(trial, &setup, &hash, &r),
        Ok(Err(e)) => return Err(value_error(e.to_string())),
        Err(e) => {
            let msg = e
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| e.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            TrialRecord {
                error: Some(msg),
                ..TrialRecord::new(trial, &setup, &hash, &TrialResult::default())
            }
        }
    };
    record_dict(py, &record)
}

/// The most trials an `experiment_session` call's experiment may have (as `run_experiment`).
const MAX_TRIALS: usize = 10_000;

/// experiment_session(session, seed, trials, robot="nominal", params=None, sim_params=None,
/// session_length=5, rest_s=60.0, done=(), physics=None) -> list[str]: session `session` of the experiment
/// of `trials` trials and seed `seed` in §5.7's protocol (sessions of `session_length` trials
/// on one robot, each trial from the previous one's joint temperatures cooled over `rest_s`
/// seconds), exactly as `naopick experiment --out --session-length L --rest-s R` runs it: the
/// session's trials that are not in `done` (the JSON records of its finished trials, e.g. the
/// `trials.jsonl` lines of an interrupted sweep: the session resumes from their end
/// temperatures), in order, the GIL released meanwhile. Returns their `trials.jsonl` lines
/// (JSON objects, the fields of `naopick experiment --out`'s records). A trial that panics comes
/// back with its message in `error`. ValueError: bad parameters or protocol, a session past the
/// experiment's last, more than 10000 trials, or a `done` entry that is not a record of this
/// session (its trial, seed, session and parameter hash).
#[pyfunction]
#[pyo3(signature = (session, seed, trials, robot = "nominal", params = None, sim_params = None, session_length = Protocol::THESIS.session_length, rest_s = Protocol::THESIS.rest_between_trials_s, done = Vec::new(), physics = None))]
#[allow(clippy::too_many_arguments)]
pub fn experiment_session(
    py: Python<'_>,
    session: usize,
    seed: u64,
    trials: usize,
    robot: &str,
    params: Option<std::path::PathBuf>,
    sim_params: Option<std::path::PathBuf>,
    session_length: usize,
    rest_s: f64,
    done: Vec<String>,
    physics: Option<&str>,
) -> PyResult<Vec<String>> {
    let kind = parse_robot(robot)?;
    if trials == 0 || trials > MAX_TRIALS {
        return Err(value_error(format!("trials must be in 1..={MAX_TRIALS}, got {trials}")));
    }
    let control = control_params(params.as_deref())?;
    let sim = self::sim_params(sim_params.as_deref(), physics)?;
    sim.validate().map_err(|e| value_error(e.to_string()))?;
    let protocol = Protocol { session_length, rest_between_trials_s: rest_s, ..Protocol::THESIS };
    protocol.validate(&sim).map_err(|e| value_error(e.to_string()))?;
    let sessions = protocol.sessions(trials);
    if session >= sessions {
        return Err(value_error(format!("session {session}: the experiment has {sessions} sessions")));
    }
    let spec = ExperimentSpec { protocol, ..ExperimentSpec::new(trials, seed, kind, &control, &sim) };
    let ours = protocol.trials_of(session, trials);
    let mut finished = Vec::with_capacity(done.len());
    for (k, line) in done.iter().enumerate() {
        let r: TrialRecord =
            serde_json::from_str(line).map_err(|e| value_error(format!("done[{k}] is not a record: {e}")))?;
        let this_trial = ours.contains(&r.trial) && r.seed == trial_seed(seed, r.trial as u64);
        if !this_trial || r.session != Some(session) || r.params_hash != spec.params_hash {
            return Err(value_error(format!(
                "done[{k}] (trial {}, seed {}, session {:?}, parameters {}) is not a trial of session \
                 {session} of this experiment (seed {seed}, parameters {})",
                r.trial, r.seed, r.session, r.params_hash, spec.params_hash
            )));
        }
        finished.push(r);
    }
    let trial =
        |_: usize, setup: &TrialSetup| run_trial(setup, &control, &sim, None).map_err(|e| e.to_string());
    let mut records = Vec::new();
    py.detach(|| {
        run_session(&spec, kind, session, &trial, &finished, &AtomicBool::new(false), &mut |r| {
            records.push(r)
        })
    });
    records
        .iter()
        .map(|r| serde_json::to_string(r).map_err(|e| value_error(format!("trial {}: {e}", r.trial))))
        .collect()
}

/// params_hash(params=None, sim_params=None, physics=None) -> str: the hash `trials.jsonl` records name the
/// parameters by (FNV-1a of the control and simulator parameters' TOML).
#[pyfunction]
#[pyo3(signature = (params = None, sim_params = None, physics = None))]
pub fn params_hash(
    params: Option<std::path::PathBuf>,
    sim_params: Option<std::path::PathBuf>,
    physics: Option<&str>,
) -> PyResult<String> {
    let control = control_params(params.as_deref())?;
    let sim = self::sim_params(sim_params.as_deref(), physics)?;
    Ok(ExperimentSpec::params_hash(&control, &sim))
}
