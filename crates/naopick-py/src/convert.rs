//! Checked conversions between numpy arrays and Rust values, with messages a user can act on.

use numpy::{
    PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray,
    PyUntypedArrayMethods,
};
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
            return Err(type_error(format!(
                "{name} must be a float array (float64), got dtype {}",
                dt.str()?
            )));
        }
        a.call_method1("astype", ("float64",))?
    } else {
        let np = py.import("numpy")?;
        np.call_method1("asarray", (obj, "float64"))
            .map_err(|_| type_error(format!("{name} must be a numpy float64 array of shape (N, {C})")))?
    };
    let arr =
        arr.cast_into::<PyArrayDyn<f64>>().map_err(|_| type_error(format!("{name} must be float64")))?;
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
    Ok(flat
        .chunks_exact(C)
        .take(rows)
        .map(|c| {
            let mut a = [0.0; C];
            a.copy_from_slice(c);
            a
        })
        .collect())
}

/// A finite float argument.
pub fn finite(v: f64, name: &str) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(value_error(format!("{name} must be finite, got {v}")))
    }
}

/// A YUYV frame's bytes from numpy: borrowed (no copy) when the array is C-contiguous,
/// copied in C order otherwise (strided views, Fortran order). Dereferences to the 153,600 bytes.
pub enum YuyvBytes<'py> {
    /// A read-only borrow of a contiguous array.
    Borrowed(PyReadonlyArrayDyn<'py, u8>),
    /// A copy of a strided array.
    Owned(Vec<u8>),
}

impl std::ops::Deref for YuyvBytes<'_> {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            // contiguity was checked when borrowing; an empty slice would fail the frame's
            // length check downstream rather than panic
            YuyvBytes::Borrowed(ro) => ro.as_slice().unwrap_or(&[]),
            YuyvBytes::Owned(v) => v,
        }
    }
}

/// Reads a YUYV frame: uint8 of shape (240, 640) or (240, 320, 2), any strides (a
/// contiguous array is borrowed, not copied).
pub fn yuyv_bytes<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<YuyvBytes<'py>> {
    let a = obj.cast::<PyUntypedArray>().map_err(|_| {
        type_error(format!("{name} must be a numpy uint8 array of shape (240, 640) or (240, 320, 2)"))
    })?;
    if !a.dtype().is_equiv_to(&numpy::dtype::<u8>(obj.py())) {
        return Err(type_error(format!("{name} must have dtype uint8, got {}", a.dtype().str()?)));
    }
    let shape = a.shape();
    if shape != [240, 640] && shape != [240, 320, 2] {
        return Err(value_error(format!(
            "{name} must have shape (240, 640) or (240, 320, 2) (320x240 YUYV), got {shape:?}"
        )));
    }
    let arr = obj.cast::<PyArrayDyn<u8>>().map_err(|_| type_error(format!("{name} must be uint8")))?;
    let ro = arr.try_readonly().map_err(|e| value_error(format!("{name} cannot be read: {e}")))?;
    // only C order is the frame's byte order (`as_slice` also accepts Fortran order)
    if a.is_c_contiguous() && ro.as_slice().is_ok() {
        return Ok(YuyvBytes::Borrowed(ro));
    }
    Ok(YuyvBytes::Owned(ro.as_array().iter().copied().collect()))
}
