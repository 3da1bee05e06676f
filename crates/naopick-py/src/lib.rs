//! Python bindings of naopick (`import naopick`): numpy in and out, typed errors as
//! `ValueError` / `TypeError` with messages.

mod control;
mod convert;
mod geom;
mod model;
mod results;
mod sensing;
mod sim;
mod sweep;
mod vision;

use pyo3::prelude::*;

/// The native module, re-exported by the `naopick` package.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<geom::PyCamera>()?;
    m.add_class::<vision::PyBlob>()?;
    m.add_class::<vision::PyTracker>()?;
    m.add_function(wrap_pyfunction!(vision::yuyv_to_hsy, m)?)?;
    m.add_function(wrap_pyfunction!(vision::find_saturated_blob, m)?)?;
    m.add_function(wrap_pyfunction!(control::walk_velocity, m)?)?;
    m.add_function(wrap_pyfunction!(control::head_control, m)?)?;
    m.add_function(wrap_pyfunction!(control::estimate_interaction_inverse, m)?)?;
    m.add_function(wrap_pyfunction!(control::ibvs_step, m)?)?;
    m.add_class::<model::PyRobotModel>()?;
    m.add_class::<sim::PySimulation>()?;
    m.add_class::<results::PyTrialResult>()?;
    m.add_class::<results::PyExperimentResult>()?;
    m.add_function(wrap_pyfunction!(results::run_experiment, m)?)?;
    m.add_function(wrap_pyfunction!(results::py_trial_seed, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::experiment_trial, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::experiment_session, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::params_hash, m)?)?;
    m.add_function(wrap_pyfunction!(sensing::sensed_frames, m)?)?;
    m.add_function(wrap_pyfunction!(sensing::move_hand, m)?)?;
    Ok(())
}
