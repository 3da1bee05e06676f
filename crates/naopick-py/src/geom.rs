//! `naopick.Camera`: the calibrated camera of nao-geom.

use crate::convert::{f64_rows, finite, value_error};
use nao_geom::camera::{
    CameraModel, Distortion, IdealPixel, Intrinsics, Pixel, BOTTOM_CAMERA_V33, TOP_CAMERA_V33,
};
use nao_geom::frames::{Optical, Point3};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

/// A calibrated pinhole camera with 5-coefficient (OpenCV-order) lens distortion, 320x240.
#[pyclass(module = "naopick", name = "Camera", frozen)]
#[derive(Clone)]
pub struct PyCamera {
    pub inner: CameraModel,
}

pub fn rows_to_array<'py, const C: usize>(
    py: Python<'py>,
    rows: &[[f64; C]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    PyArray1::from_vec(py, flat).reshape([rows.len(), C])
}

/// Reads (N, C) rows, maps each through `f` (errors name the row) and returns (N, 2).
fn map_rows<'py, const C: usize>(
    py: Python<'py>,
    input: &Bound<'py, PyAny>,
    name: &str,
    f: impl Fn([f64; C]) -> Result<[f64; 2], nao_geom::GeomError>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = f64_rows::<C>(input, name)?;
    let out = rows
        .iter()
        .enumerate()
        .map(|(i, r)| f(*r).map_err(|e| value_error(format!("row {i}: {e}"))))
        .collect::<PyResult<Vec<_>>>()?;
    rows_to_array(py, &out)
}

#[pymethods]
impl PyCamera {
    /// Camera(fx, fy, px, py, dist=(k1, k2, p1, p2, k3))
    #[new]
    #[pyo3(signature = (fx, fy, px, py, dist = (0.0, 0.0, 0.0, 0.0, 0.0)))]
    fn new(fx: f64, fy: f64, px: f64, py: f64, dist: (f64, f64, f64, f64, f64)) -> PyResult<Self> {
        let intr = Intrinsics {
            fx: finite(fx, "fx")?,
            fy: finite(fy, "fy")?,
            px: finite(px, "px")?,
            py: finite(py, "py")?,
        };
        let d = Distortion::from_opencv([dist.0, dist.1, dist.2, dist.3, dist.4]);
        let inner = CameraModel::qvga(intr, d).map_err(|e| value_error(e.to_string()))?;
        Ok(Self { inner })
    }

    /// The V3.3 bottom camera of Table 2.1.
    #[staticmethod]
    fn bottom() -> Self {
        Self { inner: BOTTOM_CAMERA_V33 }
    }

    /// The V3.3 top camera of Table 2.2.
    #[staticmethod]
    fn top() -> Self {
        Self { inner: TOP_CAMERA_V33 }
    }

    /// The calibration matrix K, (3, 3) float64.
    #[getter(K)]
    fn k<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.inner.k();
        rows_to_array(
            py,
            &[
                [k[(0, 0)], k[(0, 1)], k[(0, 2)]],
                [k[(1, 0)], k[(1, 1)], k[(1, 2)]],
                [k[(2, 0)], k[(2, 1)], k[(2, 2)]],
            ],
        )
    }

    /// The distortion coefficients (k1, k2, p1, p2, k3), (5,) float64.
    #[getter]
    fn dist<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.inner.distortion.to_opencv().to_vec())
    }

    /// Projects (N, 3) optical-frame points to (N, 2) distorted pixels (= cv2.projectPoints
    /// with rvec = tvec = 0). A point with z <= 0 raises ValueError.
    fn project<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        map_rows::<3>(py, points, "points", |p| {
            self.inner.project(&Point3::<Optical>::new(p[0], p[1], p[2])).map(|q| [q.x, q.y])
        })
    }

    /// Distorts (N, 2) ideal pinhole pixels into the (N, 2) pixels the camera measures.
    fn distort_points<'py>(
        &self,
        py: Python<'py>,
        ideal: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        map_rows::<2>(py, ideal, "ideal", |p| {
            self.inner.distort(IdealPixel::new(p[0], p[1])).map(|q| [q.x, q.y])
        })
    }

    /// Undistorts (N, 2) measured pixels to (N, 2) ideal pixels (= cv2.undistortPoints(..., P=K)
    /// run to convergence); raises ValueError where the iteration does not converge.
    fn undistort_points<'py>(
        &self,
        py: Python<'py>,
        pixels: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        map_rows::<2>(py, pixels, "pixels", |p| {
            self.inner.undistort(Pixel::new(p[0], p[1])).map(|q| [q.x, q.y])
        })
    }

    /// (N, 2) pixels -> (N, 2) (yaw, pitch) of each pixel's ray: yaw > 0 left of the principal
    /// point, pitch > 0 below it; yaw = atan(-x), pitch = atan2(y, sqrt(1 + x^2)) for the
    /// undistorted normalized ray (x, y, 1).
    fn pixel_to_angles<'py>(
        &self,
        py: Python<'py>,
        pixels: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        map_rows::<2>(py, pixels, "pixels", |p| {
            self.inner.pixel_to_angles(Pixel::new(p[0], p[1])).map(|(a, b)| [a, b])
        })
    }

    fn __repr__(&self) -> String {
        let i = self.inner.intrinsics;
        format!(
            "Camera(fx={}, fy={}, px={}, py={}, dist={:?})",
            i.fx,
            i.fy,
            i.px,
            i.py,
            self.inner.distortion.to_opencv()
        )
    }
}
