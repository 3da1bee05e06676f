//! Errors of the vision pipeline.

use core::fmt;

/// Why a vision call could not produce a result.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum VisionError {
    /// A frame or buffer has the wrong length for 320x240.
    BufferSize {
        /// Which buffer.
        what: &'static str,
        /// Bytes expected.
        expected: usize,
        /// Bytes given.
        got: usize,
    },
    /// A bounding box is empty or leaves the image.
    InvalidBbox,
    /// The histogram of the patch has no mass (every bin equal), so it cannot specify an object.
    EmptyHistogram,
    /// A parameter is out of its range (the payload names it).
    InvalidParameter(&'static str),
}

impl fmt::Display for VisionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VisionError::BufferSize { what, expected, got } => {
                write!(f, "{what} must be {expected} bytes (320x240), got {got}")
            }
            VisionError::InvalidBbox => write!(f, "bounding box is empty or outside the 320x240 image"),
            VisionError::EmptyHistogram => write!(f, "patch histogram has no mass: every bin is equal"),
            VisionError::InvalidParameter(p) => write!(f, "parameter out of range: {p}"),
        }
    }
}

impl core::error::Error for VisionError {}
