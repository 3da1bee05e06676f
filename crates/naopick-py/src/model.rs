//! `naopick.RobotModel`: the URDF's kinematics, forward and right-hand IK.

use crate::convert::{f64_rows, finite, value_error};
use crate::geom::rows_to_array;
use nao_sim::model::RobotModel;
use numpy::PyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

fn model_err(e: nao_sim::model::ModelError) -> PyErr {
    value_error(e.to_string())
}

/// The kinematic model of a robot (URDF), with forward kinematics and right-hand IK.
#[pyclass(module = "naopick", name = "RobotModel", frozen)]
pub struct PyRobotModel {
    inner: RobotModel,
}

fn angles(model: &RobotModel, q: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<f64>> {
    let mut out = model.zero();
    if let Some(d) = q {
        for (k, v) in d.iter() {
            let name: String = k.extract().map_err(|_| value_error("joint names must be strings"))?;
            let v: f64 =
                v.extract().map_err(|_| value_error(format!("joint {name}: angle must be a number")))?;
            let v = finite(v, &name)?;
            out[model.joint(&name).map_err(model_err)?] = v;
        }
    }
    Ok(out)
}

/// The homogeneous 4x4 matrix of `iso`, as a numpy array.
pub(crate) fn iso_to_array<'py>(
    py: Python<'py>,
    iso: &nalgebra::Isometry3<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = iso.to_homogeneous();
    let rows: Vec<[f64; 4]> = (0..4).map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)], m[(r, 3)]]).collect();
    rows_to_array(py, &rows)
}

#[pymethods]
impl PyRobotModel {
    /// The bundled Nao V3.3 (assets/nao_v33.urdf).
    #[staticmethod]
    fn nao_v33() -> Self {
        Self { inner: RobotModel::nao_v33() }
    }
    /// Loads a URDF file; ValueError naming the element when it is malformed.
    #[staticmethod]
    fn from_urdf(path: std::path::PathBuf) -> PyResult<Self> {
        Ok(Self { inner: RobotModel::from_urdf_file(&path).map_err(model_err)? })
    }
    /// Names of the revolute joints.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joint_names()
    }
    /// Names of all frames (links).
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.inner.links().iter().map(|l| l.name.clone()).collect()
    }
    /// (lower, upper) limits of a joint, rad.
    fn limits(&self, joint: &str) -> PyResult<(f64, f64)> {
        self.inner.limits(joint).map_err(model_err)
    }
    /// (4, 4) pose of frame `name` in `torso` at joint angles q (dict; missing = 0).
    #[pyo3(signature = (name, q = None))]
    fn frame<'py>(
        &self,
        py: Python<'py>,
        name: &str,
        q: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = angles(&self.inner, q)?;
        iso_to_array(py, &self.inner.frame(name, &q).map_err(model_err)?)
    }
    /// Arm joint angles putting r_thumb_tip at `target` (torso frame, m); ValueError when unreachable.
    #[pyo3(signature = (target, q0 = None))]
    fn ik_right_hand(
        &self,
        target: &Bound<'_, PyAny>,
        q0: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<HashMap<String, f64>> {
        let t = f64_rows::<3>(target, "target")?;
        if t.len() != 1 {
            return Err(value_error("target must have shape (3,)"));
        }
        let q0 = angles(&self.inner, q0)?;
        let sol = self
            .inner
            .ik_right_thumb(nalgebra::Vector3::new(t[0][0], t[0][1], t[0][2]), &q0)
            .map_err(model_err)?;
        Ok(["RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"]
            .iter()
            .filter_map(|n| self.inner.joint(n).ok().map(|k| (n.to_string(), sol[k])))
            .collect())
    }
}
