//! The error type of every fallible geometry function.

use core::fmt;

/// Why a geometric computation could not produce a result.
///
/// Every variant is a value, never a panic or a NaN: callers on a robot decide what to do.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum GeomError {
    /// An input number was NaN or infinite; the payload names the input.
    NonFinite(&'static str),
    /// Camera intrinsics are unusable (the payload says which field and why).
    InvalidCamera(&'static str),
    /// The point lies on or behind the camera's image plane (z ≤ 0 in the optical frame).
    BehindCamera,
    /// The point's ray lies beyond the radius where the distortion polynomial stops being
    /// monotonic, where eq. 2.8 folds far-away rays back into the image.
    OutsideDistortionDomain,
    /// An iterative method did not reach its tolerance within its iteration bound.
    NotConverged {
        /// Iterations performed.
        iterations: u32,
        /// The residual at the last iterate (units of the method: pixels, metres, ...).
        residual: f64,
    },
    /// The points given for a plane are (nearly) collinear or coincident.
    DegeneratePoints,
    /// A plane equation with a zero normal.
    DegeneratePlane,
    /// The ray is parallel to the plane, or the intersection lies behind the ray's origin.
    NoIntersection,
    /// A linear system is singular or too ill-conditioned to trust; the payload is the
    /// estimated reciprocal condition number (smallest / largest singular value).
    IllConditioned(f64),
    /// Too few views or measurements were given (payload: how many are needed).
    TooFewMeasurements(usize),
    /// Two slices that must have the same length do not.
    LengthMismatch,
}

impl fmt::Display for GeomError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeomError::NonFinite(what) => write!(f, "non-finite input: {what}"),
            GeomError::InvalidCamera(why) => write!(f, "invalid camera parameters: {why}"),
            GeomError::BehindCamera => write!(f, "point is on or behind the camera plane (z <= 0)"),
            GeomError::OutsideDistortionDomain => {
                write!(f, "ray lies outside the lens model's valid (monotonic) radius")
            }
            GeomError::NotConverged { iterations, residual } => {
                write!(f, "did not converge after {iterations} iterations (residual {residual:e})")
            }
            GeomError::DegeneratePoints => write!(f, "points are collinear or coincident"),
            GeomError::DegeneratePlane => write!(f, "plane has a zero normal"),
            GeomError::NoIntersection => write!(f, "ray is parallel to the plane or points away from it"),
            GeomError::IllConditioned(rc) => {
                write!(f, "system is singular or ill-conditioned (rcond {rc:e})")
            }
            GeomError::TooFewMeasurements(n) => write!(f, "too few measurements: at least {n} needed"),
            GeomError::LengthMismatch => write!(f, "input slices differ in length"),
        }
    }
}

impl core::error::Error for GeomError {}

/// Returns `Err(NonFinite(what))` unless every value is finite.
pub(crate) fn check_finite(values: &[f64], what: &'static str) -> Result<(), GeomError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(GeomError::NonFinite(what))
    }
}
