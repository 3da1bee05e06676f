//! `naopick.walk_velocity`, `head_control`, `estimate_interaction_inverse`, `ibvs_step`.

use crate::convert::{f64_rows, finite, value_error};
use crate::geom::{rows_to_array, PyCamera};
use nao_control::ibvs;
use nao_control::laws;
use nao_control::ControlParams;
use nao_geom::camera::{Pixel, BOTTOM_CAMERA_V33};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// walk_velocity(head_yaw, head_pitch) -> (vx, vtheta), eq. 4.2-4.3, clamped to [-1, 1].
#[pyfunction]
pub fn walk_velocity(head_yaw: f64, head_pitch: f64) -> PyResult<(f64, f64)> {
    let (y, p) = (finite(head_yaw, "head_yaw")?, finite(head_pitch, "head_pitch")?);
    Ok(laws::walk_velocity(y, p, &ControlParams::default().walk))
}

/// head_control(object_px, target_px=(160, 80), camera=Camera.bottom()) -> (d_yaw, d_pitch), eq. 4.1.
#[pyfunction]
#[pyo3(signature = (object_px, target_px = (160.0, 80.0), camera = None))]
pub fn head_control(
    object_px: (f64, f64),
    target_px: (f64, f64),
    camera: Option<PyRef<'_, PyCamera>>,
) -> PyResult<(f64, f64)> {
    let mut head = ControlParams::default().head;
    head.target_px = [finite(target_px.0, "target_px")?, finite(target_px.1, "target_px")?];
    let cam = camera.map_or(BOTTOM_CAMERA_V33, |c| c.inner);
    let px = Pixel::new(finite(object_px.0, "object_px")?, finite(object_px.1, "object_px")?);
    laws::head_control(&cam, px, &head).map_err(|e| value_error(e.to_string()))
}

/// estimate_interaction_inverse(dv, ds): dv (2, N) hand moves, ds (2, N) feature changes ->
/// (2, 2) L^-1 = dv ds^+ (eq. 2.28-2.29). ValueError when ds is singular or ill-conditioned.
#[pyfunction]
pub fn estimate_interaction_inverse<'py>(
    py: Python<'py>,
    dv: &Bound<'py, PyAny>,
    ds: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let np = py.import("numpy")?;
    // Accept (2, N): transpose to rows of moves.
    let to_rows = |a: &Bound<'py, PyAny>, name: &str| -> PyResult<Vec<[f64; 2]>> {
        let arr = np.call_method1("asarray", (a,))?;
        let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
        if shape.len() != 2 || shape[0] != 2 {
            return Err(value_error(format!("{name} must have shape (2, N), got {shape:?}")));
        }
        f64_rows::<2>(&arr.getattr("T")?, name)
    };
    let (a, b) = (to_rows(dv, "dv")?, to_rows(ds, "ds")?);
    if a.len() != b.len() {
        return Err(value_error(format!("dv and ds must have the same N, got {} and {}", a.len(), b.len())));
    }
    let l = ibvs::estimate_interaction_inverse(&a, &b).map_err(|e| value_error(e.to_string()))?;
    rows_to_array(py, &l)
}

/// ibvs_step(s, s_star, l_inv, gain=0.25) -> (2,) v = -gain * l_inv (s - s_star), eq. 3.15;
/// ValueError for a non-finite input or a step that overflows (the core's `IbvsError`).
#[pyfunction]
#[pyo3(signature = (s, s_star, l_inv, gain = 0.25))]
pub fn ibvs_step<'py>(
    py: Python<'py>,
    s: &Bound<'py, PyAny>,
    s_star: &Bound<'py, PyAny>,
    l_inv: &Bound<'py, PyAny>,
    gain: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s = f64_rows::<2>(s, "s")?;
    let t = f64_rows::<2>(s_star, "s_star")?;
    let l = f64_rows::<2>(l_inv, "l_inv")?;
    if s.len() != 1 || t.len() != 1 || l.len() != 2 {
        return Err(value_error("s and s_star must have shape (2,), l_inv (2, 2)"));
    }
    let v = ibvs::ibvs_step(s[0], t[0], &[l[0], l[1]], finite(gain, "gain")?)
        .map_err(|e| value_error(format!("ibvs_step: {e}")))?;
    Ok(PyArray1::from_vec(py, v.to_vec()))
}
