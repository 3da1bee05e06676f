//! Checked conversions between numpy arrays and Rust values, with messages a user can act on.

use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// A ValueError with a message.
pub fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}

/// A TypeError with a message.
pub fn type_error(msg: impl Into<String>) -> PyErr {
    PyTypeError::new_err(msg.into())
}

/// Reads a float64 array of shape (N, C) (or (C,) for a single row) into rows, checking
/// dtype, shape and finiteness. Lists and tuples are accepted and converted.
pub fn f64_rows<const C: usize>(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; C]>> {
    let py = obj.py();
    let arr = if let Ok(a) = obj.cast::<PyUntypedArray>() {
        let dt = a.dtype();
        let kind: String = dt.getattr("kind")?.extract()?;
        if kind != "f" {
            return Err(type_error(format!("{name} must be a float array (float64), got dtype {}", dt.str()?)));
        }
        a.call_method1("astype", ("float64",))?
    } else {
        let np = py.import("numpy")?;
        np.call_method1("asarray", (obj, "float64"))
            .map_err(|_| type_error(format!("{name} must be a numpy float64 array of shape (N, {C})")))?
    };
    let arr = arr.cast_into::<PyArrayDyn<f64>>().map_err(|_| type_error(format!("{name} must be float64")))?;
    let ro = arr.readonly();
    let view = ro.as_array();
    let shape = view.shape().to_vec();
    let rows = match shape.as_slice() {
        [n, c] if *c == C => *n,
        [c] if *c == C => 1,
        _ => return Err(value_error(format!("{name} must have shape (N, {C}), got {shape:?}"))),
    };
    let flat: Vec<f64> = view.iter().copied().collect();
    if let Some(i) = flat.iter().position(|v| !v.is_finite()) {
        return Err(value_error(format!("{name} contains a non-finite value at row {}", i / C)));
    }
    Ok(flat.chunks_exact(C).take(rows).map(|c| {
        let mut a = [0.0; C];
        a.copy_from_slice(c);
        a
    }).collect())
}

/// A finite float argument.
pub fn finite(v: f64, name: &str) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(value_error(format!("{name} must be finite, got {v}")))
    }
}

/// Reads a YUYV frame: uint8 of shape (240, 640) or (240, 320, 2), any strides.
pub fn yuyv_bytes(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<u8>> {
    let a = obj
        .cast::<PyUntypedArray>()
        .map_err(|_| type_error(format!("{name} must be a numpy uint8 array of shape (240, 640) or (240, 320, 2)")))?;
    let dt = a.dtype();
    let dts = dt.str()?.to_string();
    if dts != "uint8" {
        return Err(type_error(format!("{name} must have dtype uint8, got {dts}")));
    }
    let shape = a.shape().to_vec();
    if shape != [240, 640] && shape != [240, 320, 2] {
        return Err(value_error(format!("{name} must have shape (240, 640) or (240, 320, 2) (320x240 YUYV), got {shape:?}")));
    }
    let arr = a.cast::<PyArrayDyn<u8>>().map_err(|_| type_error(format!("{name} must be uint8")))?;
    let ro = arr.readonly();
    if let Ok(slice) = ro.as_slice() {
        return Ok(slice.to_vec());
    }
    Ok(ro.as_array().iter().copied().collect())
}
