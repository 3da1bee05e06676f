//! `naopick.experiment_trial` and `params_hash`: one trial of an experiment as
//! `naopick experiment --out` records it, for sweeps that schedule trials themselves (Ray).

use crate::convert::value_error;
use crate::sim::{control_params, parse_robot, sim_params};
use nao_sim::experiment::{ExperimentSpec, TrialRecord};
use nao_sim::trial::{run_trial, trial_seed, TrialResult, TrialSetup};
use pyo3::prelude::*;
use pyo3::types::PyDict;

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

/// experiment_trial(trial, seed, robot="nominal", params=None, sim_params=None) -> dict:
/// trial `trial` of the experiment `seed` (set up by `trial_seed(seed, trial)`) as an
/// independent trial, as `naopick experiment --session-length 1` runs it (a sweep schedules
/// trials apart, so they do not share a robot or its warm joints; §5.7's sessions need
/// `run_experiment`) (the GIL released meanwhile), as its `trials.jsonl` record: a
/// dict with the keys trial, seed, robot, params_hash, robot_pose, cube, success, attempts,
/// failure_reason, duration_s, transitions, control_errors, ticks, frames, overruns, error. A
/// trial that panics comes back with its message in `error`; bad parameters are a ValueError.
#[pyfunction]
#[pyo3(signature = (trial, seed, robot = "nominal", params = None, sim_params = None))]
pub fn experiment_trial<'py>(
    py: Python<'py>,
    trial: usize,
    seed: u64,
    robot: &str,
    params: Option<std::path::PathBuf>,
    sim_params: Option<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = parse_robot(robot)?;
    let control = control_params(params.as_deref())?;
    let sim = self::sim_params(sim_params.as_deref())?;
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

/// params_hash(params=None, sim_params=None) -> str: the hash `trials.jsonl` records name the
/// parameters by (FNV-1a of the control and simulator parameters' TOML).
#[pyfunction]
#[pyo3(signature = (params = None, sim_params = None))]
pub fn params_hash(
    params: Option<std::path::PathBuf>,
    sim_params: Option<std::path::PathBuf>,
) -> PyResult<String> {
    let control = control_params(params.as_deref())?;
    let sim = self::sim_params(sim_params.as_deref())?;
    Ok(ExperimentSpec::params_hash(&control, &sim))
}
