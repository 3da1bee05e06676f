//! `naopick.yuyv_to_hsy`, `Tracker`, `Blob`, `find_saturated_blob`.

use crate::convert::{value_error, yuyv_bytes};
use nao_vision::frame::{HSY_BYTES, PIXELS};
use nao_vision::{BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::prelude::*;

fn verr(e: nao_vision::VisionError) -> PyErr {
    value_error(e.to_string())
}

/// A connected blob: bbox (x, y, w, h), area, centre of the bbox and centroid.
#[pyclass(module = "naopick", name = "Blob", frozen)]
#[derive(Clone)]
pub struct PyBlob {
    pub inner: nao_vision::Blob,
}

#[pymethods]
impl PyBlob {
    /// (x, y, w, h) of the bounding box, ints.
    #[getter]
    fn bbox(&self) -> (u16, u16, u16, u16) {
        let b = self.inner.bbox;
        (b.x, b.y, b.w, b.h)
    }
    /// Number of pixels.
    #[getter]
    fn area(&self) -> u32 {
        self.inner.area
    }
    /// Centre of the bbox (x + w/2, y + h/2).
    #[getter]
    fn center(&self) -> (f64, f64) {
        self.inner.center
    }
    /// Mean pixel position.
    #[getter]
    fn centroid(&self) -> (f64, f64) {
        self.inner.centroid
    }
    fn __repr__(&self) -> String {
        format!(
            "Blob(bbox={:?}, area={}, center={:?}, centroid={:?})",
            self.bbox(),
            self.inner.area,
            self.inner.center,
            self.inner.centroid
        )
    }
}

fn frame_of<'a>(bytes: &'a [u8]) -> PyResult<YuyvFrame<'a>> {
    YuyvFrame::new(bytes).map_err(verr)
}

/// yuyv_to_hsy(frame) -> (240, 320, 3) uint8 with channels H (0..179), S, Y.
#[pyfunction]
pub fn yuyv_to_hsy<'py>(py: Python<'py>, frame: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let bytes = yuyv_bytes(frame, "frame")?;
    let mut out = vec![0u8; HSY_BYTES];
    nao_vision::color::yuyv_to_hsy(&frame_of(&bytes)?, &mut out).map_err(verr)?;
    PyArray1::from_vec(py, out).reshape([240, 320, 3])
}

fn parse_bbox(bbox: (i64, i64, i64, i64)) -> PyResult<BBox> {
    BBox::from_i64(bbox.0, bbox.1, bbox.2, bbox.3)
        .map_err(|_| value_error(format!("bbox {bbox:?} is empty or leaves the 320x240 image")))
}

fn parse_mode(mode: &str) -> PyResult<Mode> {
    match mode {
        "separable" => Ok(Mode::Separable),
        "joint" => Ok(Mode::Joint),
        other => Err(value_error(format!("mode must be 'separable' or 'joint', got {other:?}"))),
    }
}

/// find_saturated_blob(frame, min_saturation, min_area=500) -> Blob | None
#[pyfunction]
#[pyo3(signature = (frame, min_saturation, min_area = 500))]
pub fn find_saturated_blob(
    frame: &Bound<'_, PyAny>,
    min_saturation: i64,
    min_area: i64,
) -> PyResult<Option<PyBlob>> {
    let bytes = yuyv_bytes(frame, "frame")?;
    if !(0..=255).contains(&min_saturation) {
        return Err(value_error(format!("min_saturation must be in 0..=255, got {min_saturation}")));
    }
    if !(0..=PIXELS as i64).contains(&min_area) {
        return Err(value_error(format!("min_area must be in 0..=76800, got {min_area}")));
    }
    let mut labeller = Box::new(Labeller::new());
    let blob = nao_vision::find_saturated_blob(
        &frame_of(&bytes)?,
        BBox::FULL,
        min_saturation as u8,
        min_area as u32,
        &mut labeller,
    )
    .map_err(verr)?;
    Ok(blob.map(|inner| PyBlob { inner }))
}

/// The object tracker of §4.3: histograms of a patch, back projection, largest blob at the maximum.
#[pyclass(module = "naopick", name = "Tracker")]
pub struct PyTracker {
    inner: Box<Tracker>,
}

#[pymethods]
impl PyTracker {
    /// Tracker.from_patch(frame, bbox=(x, y, w, h), mode="separable" | "joint", min_area=1, delta=0)
    #[staticmethod]
    #[pyo3(signature = (frame, bbox, mode = "separable", min_area = 1, delta = 0))]
    fn from_patch(
        frame: &Bound<'_, PyAny>,
        bbox: (i64, i64, i64, i64),
        mode: &str,
        min_area: i64,
        delta: i64,
    ) -> PyResult<Self> {
        let bytes = yuyv_bytes(frame, "frame")?;
        let bbox = parse_bbox(bbox)?;
        let mode = parse_mode(mode)?;
        if !(0..=255).contains(&delta) {
            return Err(value_error(format!("delta must be in 0..=255, got {delta}")));
        }
        if !(0..=PIXELS as i64).contains(&min_area) {
            return Err(value_error(format!("min_area must be in 0..=76800, got {min_area}")));
        }
        let model = ObjectModel::from_patch(&frame_of(&bytes)?, bbox, mode).map_err(verr)?;
        let params = TrackerParams { delta: delta as u8, min_area: min_area as u32 };
        Ok(Self { inner: Box::new(Tracker::new(model, params)) })
    }

    /// Hue histogram (32,) float32, min-max normalized to 0..255.
    #[getter]
    fn hist_hue<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_vec(py, self.inner.model().hist.hue.to_vec())
    }
    /// Saturation histogram (32,) float32, min-max normalized to 0..255.
    #[getter]
    fn hist_sat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_vec(py, self.inner.model().hist.sat.to_vec())
    }
    /// Joint hue x saturation histogram (32, 32) float32, min-max normalized to 0..255.
    #[getter]
    fn hist_joint<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let flat: Vec<f32> = self.inner.model().hist.joint.iter().flatten().copied().collect();
        PyArray1::from_vec(py, flat).reshape([32, 32])
    }
    /// "separable" or "joint".
    #[getter]
    fn mode(&self) -> &'static str {
        match self.inner.model().mode {
            Mode::Separable => "separable",
            Mode::Joint => "joint",
        }
    }

    /// The exact reference back projection, (240, 320) uint8.
    fn back_project<'py>(
        &self,
        py: Python<'py>,
        frame: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<u8>>> {
        let bytes = yuyv_bytes(frame, "frame")?;
        let mut out = vec![0u8; PIXELS];
        self.inner.back_project(&frame_of(&bytes)?, &mut out).map_err(verr)?;
        PyArray1::from_vec(py, out).reshape([240, 320])
    }

    /// The per-frame path the robot runs: the largest blob at the frame's maximum, or None.
    fn track(&mut self, py: Python<'_>, frame: &Bound<'_, PyAny>) -> PyResult<Option<PyBlob>> {
        let bytes = yuyv_bytes(frame, "frame")?;
        let frame = frame_of(&bytes)?;
        let tracker = &mut self.inner;
        let blob = py.detach(|| tracker.track(&frame));
        Ok(blob.map(|inner| PyBlob { inner }))
    }

    /// The same as track() through the exact reference chain (slower; for comparison).
    fn track_reference(&mut self, frame: &Bound<'_, PyAny>) -> PyResult<Option<PyBlob>> {
        let bytes = yuyv_bytes(frame, "frame")?;
        Ok(self.inner.track_reference(&frame_of(&bytes)?).map(|inner| PyBlob { inner }))
    }

    /// Runs track() on the same frame `repeats` times and returns the median seconds per call
    /// (timing without Python overhead, for benchmarks).
    #[pyo3(signature = (frame, repeats = 200))]
    fn time_track(&mut self, py: Python<'_>, frame: &Bound<'_, PyAny>, repeats: usize) -> PyResult<f64> {
        if repeats == 0 {
            return Err(value_error("repeats must be >= 1"));
        }
        let bytes = yuyv_bytes(frame, "frame")?;
        let frame = frame_of(&bytes)?;
        let tracker = &mut self.inner;
        Ok(py.detach(|| {
            let mut times: Vec<f64> = (0..repeats)
                .map(|_| {
                    let t = std::time::Instant::now();
                    std::hint::black_box(tracker.track(std::hint::black_box(&frame)));
                    t.elapsed().as_secs_f64()
                })
                .collect();
            times.sort_by(f64::total_cmp);
            times[times.len() / 2]
        }))
    }
}
