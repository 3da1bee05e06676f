//! `naopick.sensed_frames(sim)` and `naopick.move_hand(sim, target)`: the robot as its
//! controller sees and drives it (for the virtual-thumb experiment of §3.3.2).

use crate::convert::{finite, value_error};
use crate::geom::rows_to_array;
use crate::sim::PySimulation;
use nao_control::robot::Robot;
use nao_geom::frames::{Point3, Torso};
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn matrix<'py>(py: Python<'py>, m: nalgebra::Matrix4<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<[f64; 4]> = (0..4).map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)], m[(r, 3)]]).collect();
    rows_to_array(py, &rows)
}

/// sensed_frames(sim) -> dict: what the robot's sensing reports now (the encoders, with the
/// robot's offsets and noise, through the model), as (4, 4) poses: `torso_from_hand`
/// (r_gripper), `torso_from_bottom_camera`, `torso_from_right_leg` (r_sole), `nao_from_torso`;
/// and `head` (yaw, pitch), `moving`, `fallen`, `hand_target_reachable` (the last
/// `move_hand` target), `right_hand_opening` (RHand, 0 closed, 1 open) and
/// `max_joint_temperature` (°C, the hottest joint's temperature sensor).
#[pyfunction]
pub fn sensed_frames<'py>(py: Python<'py>, sim: PyRef<'py, PySimulation>) -> PyResult<Bound<'py, PyDict>> {
    let s = sim.world.sensed();
    let d = PyDict::new(py);
    d.set_item("torso_from_hand", matrix(py, s.torso_from_hand.to_homogeneous())?)?;
    d.set_item("torso_from_bottom_camera", matrix(py, s.torso_from_bottom_camera.to_homogeneous())?)?;
    d.set_item("torso_from_right_leg", matrix(py, s.torso_from_right_leg.to_homogeneous())?)?;
    d.set_item("nao_from_torso", matrix(py, s.nao_from_torso.to_homogeneous())?)?;
    d.set_item("head", (s.head_yaw, s.head_pitch))?;
    d.set_item("moving", s.moving)?;
    d.set_item("fallen", s.fallen)?;
    d.set_item("hand_target_reachable", s.last_hand_target_reachable)?;
    d.set_item("right_hand_opening", s.right_hand_opening)?;
    d.set_item("max_joint_temperature", s.max_joint_temperature)?;
    Ok(d)
}

/// move_hand(sim, target): command the right thumb tip to `target` (x, y, z) m in the torso
/// frame, as the controller does (arm IK, palm towards the floor where the arm allows; step
/// the simulation to see it move). An unreachable target leaves the arm where it is and sets
/// `sensed_frames(sim)["hand_target_reachable"]` to False.
#[pyfunction]
pub fn move_hand(mut sim: PyRefMut<'_, PySimulation>, target: (f64, f64, f64)) -> PyResult<()> {
    let (x, y, z) =
        (finite(target.0, "target.x")?, finite(target.1, "target.y")?, finite(target.2, "target.z")?);
    if x.hypot(y).hypot(z) > 1.0 {
        return Err(value_error(format!("target must be within 1 m of the torso, got ({x}, {y}, {z})")));
    }
    sim.world.move_hand_to(Point3::<Torso>::new(x, y, z));
    Ok(())
}
