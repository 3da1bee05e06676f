//! # nao-geom — the thesis's camera geometry, allocation-free
//!
//! Camera model (eq. 2.1–2.6), lens distortion (eq. 2.8–2.9), rays and angles (eq. 2.10),
//! typed coordinate frames (eq. 2.17, §2 of the spec), planes (eq. 3.1–3.3, §5.3.1), the
//! virtual thumb (eq. 3.4–3.10), the thumb estimate (eq. 2.11–2.20), the object position on
//! the floor (eq. 5.1–5.2) and the arm roll Φ (§5.5) of "Vision-based pick up of objects with
//! the humanoid robot Nao" (TU Graz, 2012).
//!
//! `#![no_std]` and no `alloc`: every function works on fixed-size values or caller-owned
//! slices. Every fallible function returns [`GeomError`]; none panics or returns NaN.
//!
//! ```
//! use nao_geom::camera::{BOTTOM_CAMERA_V33, Pixel};
//! use nao_geom::frames::{Optical, Point3};
//! let cam = BOTTOM_CAMERA_V33;
//! let px = cam.project(&Point3::<Optical>::new(0.05, 0.02, 0.4)).unwrap();
//! let back = cam.undistort(px).unwrap();
//! assert!((back.x - (cam.intrinsics.fx * 0.125 + cam.intrinsics.px)).abs() < 1e-6);
//! ```
#![no_std]
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used)]

pub mod camera;
pub mod error;
pub mod frames;
pub mod object;
pub mod plane;
pub mod thumb;

pub use camera::{CameraModel, Distortion, IdealPixel, Intrinsics, Pixel};
pub use error::GeomError;
pub use frames::{Isometry, Point3, Vector3};
pub use plane::Plane;
