//! The pinhole camera with Bouguet/OpenCV lens distortion (§2.1, eq. 2.1–2.10).

use crate::error::{check_finite, GeomError};
use crate::frames::{Isometry, Optical, Point3, Vector3};
use nalgebra as na;

/// A pixel as the camera measures it (distorted), origin at the top-left pixel, x right, y down.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct Pixel {
    /// Column coordinate.
    pub x: f64,
    /// Row coordinate.
    pub y: f64,
}

/// A pixel of the ideal (undistorted) pinhole image: `K · (x/z, y/z, 1)`.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct IdealPixel {
    /// Column coordinate.
    pub x: f64,
    /// Row coordinate.
    pub y: f64,
}

impl Pixel {
    /// A measured pixel.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
}
impl IdealPixel {
    /// An ideal pinhole pixel.
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }
}

/// Linear intrinsics `K = [[fx, 0, px], [0, fy, py], [0, 0, 1]]` (eq. 2.4), in pixels.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Intrinsics {
    /// Focal length along x.
    pub fx: f64,
    /// Focal length along y.
    pub fy: f64,
    /// Principal point x.
    pub px: f64,
    /// Principal point y.
    pub py: f64,
}

impl Intrinsics {
    /// The calibration matrix K (eq. 2.4).
    pub fn matrix(&self) -> na::Matrix3<f64> {
        na::Matrix3::new(self.fx, 0.0, self.px, 0.0, self.fy, self.py, 0.0, 0.0, 1.0)
    }
}

/// Lens distortion of eq. 2.8–2.9 in OpenCV's order `(k1, k2, p1, p2, k3)`.
///
/// The thesis's κ1, κ2, κ5 are the radial `k1, k2, k3`; its tangential κ3, κ4 are `p1, p2`.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct Distortion {
    /// Radial κ1.
    pub k1: f64,
    /// Radial κ2.
    pub k2: f64,
    /// Tangential κ3 (OpenCV p1).
    pub p1: f64,
    /// Tangential κ4 (OpenCV p2).
    pub p2: f64,
    /// Radial κ5 (OpenCV k3).
    pub k3: f64,
}

impl Distortion {
    /// No distortion.
    pub const NONE: Distortion = Distortion { k1: 0.0, k2: 0.0, p1: 0.0, p2: 0.0, k3: 0.0 };

    /// The coefficients in OpenCV order `[k1, k2, p1, p2, k3]`.
    pub fn to_opencv(&self) -> [f64; 5] {
        [self.k1, self.k2, self.p1, self.p2, self.k3]
    }

    /// From OpenCV order `[k1, k2, p1, p2, k3]`.
    pub fn from_opencv(c: [f64; 5]) -> Self {
        Self { k1: c[0], k2: c[1], p1: c[2], p2: c[3], k3: c[4] }
    }

    /// Eq. 2.8–2.9: distorts a normalized image point `(x̃, ỹ)` (closed form).
    pub fn distort_normalized(&self, x: f64, y: f64) -> (f64, f64) {
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        let xt = 2.0 * self.p1 * x * y + self.p2 * (r2 + 2.0 * x * x);
        let yt = self.p1 * (r2 + 2.0 * y * y) + 2.0 * self.p2 * x * y;
        (x * radial + xt, y * radial + yt)
    }

    /// The normalized radius up to which the radial map `r ↦ r (1 + k1 r² + k2 r⁴ + k3 r⁶)`
    /// is increasing: beyond it eq. 2.8 folds rays back towards the centre, so a distorted
    /// pixel no longer identifies its ray. Found by bisection (60 steps); capped at 10.
    pub fn monotonic_radius(&self) -> f64 {
        let slope = |r2: f64| 1.0 + r2 * (3.0 * self.k1 + r2 * (5.0 * self.k2 + r2 * 7.0 * self.k3));
        let (mut lo, mut hi) = (0.0f64, 100.0f64);
        if slope(hi) > 0.0 && slope(hi / 4.0) > 0.0 && slope(hi / 16.0) > 0.0 {
            return 10.0;
        }
        // the first sign change of the slope on a coarse grid, then bisection
        let mut prev = 0.0;
        for i in 1..=400 {
            let r2 = i as f64 * 0.25;
            if slope(r2) <= 0.0 {
                lo = prev;
                hi = r2;
                break;
            }
            prev = r2;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if slope(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        libm::sqrt(lo).min(10.0)
    }

    /// The distortion map and its 2x2 Jacobian at a normalized point.
    fn distort_with_jacobian(&self, x: f64, y: f64) -> ((f64, f64), [[f64; 2]; 2]) {
        let r2 = x * x + y * y;
        let a = 1.0 + r2 * (self.k1 + r2 * (self.k2 + r2 * self.k3));
        // g = 2 · d(a)/d(r²), so d(a)/dx = g·x and d(a)/dy = g·y.
        let g = 2.0 * self.k1 + r2 * (4.0 * self.k2 + 6.0 * self.k3 * r2);
        let fx = x * a + 2.0 * self.p1 * x * y + self.p2 * (r2 + 2.0 * x * x);
        let fy = y * a + self.p1 * (r2 + 2.0 * y * y) + 2.0 * self.p2 * x * y;
        let j = [
            [
                a + g * x * x + 2.0 * self.p1 * y + 6.0 * self.p2 * x,
                g * x * y + 2.0 * self.p1 * x + 2.0 * self.p2 * y,
            ],
            [
                g * x * y + 2.0 * self.p1 * x + 2.0 * self.p2 * y,
                a + g * y * y + 6.0 * self.p1 * y + 2.0 * self.p2 * x,
            ],
        ];
        ((fx, fy), j)
    }
}

/// One-sigma uncertainties of a calibration (Tables 2.1, 2.2 and 5.5), same units as the values.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CalibrationSigma {
    /// σ of fx, fy, px, py.
    pub intrinsics: Intrinsics,
    /// σ of k1, k2, p1, p2, k3.
    pub distortion: Distortion,
}

/// Image width of every frame this project handles (QVGA, §2).
pub const IMAGE_WIDTH: u32 = 320;
/// Image height of every frame this project handles (QVGA, §2).
pub const IMAGE_HEIGHT: u32 = 240;

/// Bound on Newton iterations in [`CameraModel::undistort`].
pub const UNDISTORT_MAX_ITERATIONS: u32 = 20;
/// Residual (pixels) at which [`CameraModel::undistort`] stops; far below the 0.01 px required.
pub const UNDISTORT_TOLERANCE_PX: f64 = 1e-7;

/// A calibrated camera: intrinsics, distortion and image size.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CameraModel {
    /// Linear intrinsics (eq. 2.4).
    pub intrinsics: Intrinsics,
    /// Lens distortion (eq. 2.8–2.9).
    pub distortion: Distortion,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

/// Table 2.1: Nao V3.3 bottom camera at 320x240 (κ5 not estimated: 0).
pub const BOTTOM_CAMERA_V33: CameraModel = CameraModel {
    intrinsics: Intrinsics { fx: 379.74162, fy: 380.32080, px: 151.62371, py: 114.28645 },
    distortion: Distortion { k1: 0.31431, k2: -1.10508, p1: -0.00016, p2: -0.00092, k3: 0.0 },
    width: IMAGE_WIDTH,
    height: IMAGE_HEIGHT,
};

/// Table 2.1's one-sigma uncertainties of the bottom camera.
pub const BOTTOM_CAMERA_V33_SIGMA: CalibrationSigma = CalibrationSigma {
    intrinsics: Intrinsics { fx: 1.02104, fy: 1.02530, px: 1.49148, py: 1.33429 },
    distortion: Distortion { k1: 0.02009, k2: 0.13029, p1: 0.00179, p2: 0.00204, k3: 0.0 },
};

/// Table 2.2: Nao V3.3 top camera at 320x240.
pub const TOP_CAMERA_V33: CameraModel = CameraModel {
    intrinsics: Intrinsics { fx: 376.23709, fy: 376.69494, px: 164.97117, py: 116.48445 },
    distortion: Distortion { k1: 0.28675, k2: -1.02994, p1: 0.00413, p2: -0.00097, k3: 0.0 },
    width: IMAGE_WIDTH,
    height: IMAGE_HEIGHT,
};

/// Table 2.2's one-sigma uncertainties of the top camera.
pub const TOP_CAMERA_V33_SIGMA: CalibrationSigma = CalibrationSigma {
    intrinsics: Intrinsics { fx: 0.78425, fy: 0.80820, px: 1.59096, py: 1.37492 },
    distortion: Distortion { k1: 0.01777, k2: 0.11198, p1: 0.00177, p2: 0.00217, k3: 0.0 },
};

/// Table 5.5: typical robot-to-robot spread of a calibration (the "another robot" noise model, §5.8).
pub const ROBOT_TO_ROBOT_SIGMA: CalibrationSigma = CalibrationSigma {
    intrinsics: Intrinsics { fx: 1.752265, fy: 1.81293, px: 6.67373, py: 1.099 },
    distortion: Distortion { k1: 0.01378, k2: 0.03757, p1: 0.002145, p2: 0.000025, k3: 0.0 },
};

/// The pixel, or [`GeomError::NonFinite`] when a coordinate overflowed (a point far off the
/// optical axis, through a large distortion: found by the `geometry` fuzz target).
fn finite_pixel(px: Pixel) -> Result<Pixel, GeomError> {
    check_finite(&[px.x, px.y], "projected pixel")?;
    Ok(px)
}

impl CameraModel {
    /// A validated camera model: focal lengths must be positive and every number finite.
    pub fn new(
        intrinsics: Intrinsics,
        distortion: Distortion,
        width: u32,
        height: u32,
    ) -> Result<Self, GeomError> {
        check_finite(&[intrinsics.fx, intrinsics.fy, intrinsics.px, intrinsics.py], "intrinsics")?;
        check_finite(&distortion.to_opencv(), "distortion")?;
        if intrinsics.fx <= 0.0 {
            return Err(GeomError::InvalidCamera("fx must be > 0"));
        }
        if intrinsics.fy <= 0.0 {
            return Err(GeomError::InvalidCamera("fy must be > 0"));
        }
        if width == 0 || height == 0 {
            return Err(GeomError::InvalidCamera("image size must be non-zero"));
        }
        Ok(Self { intrinsics, distortion, width, height })
    }

    /// The same camera at the QVGA size of this project.
    pub fn qvga(intrinsics: Intrinsics, distortion: Distortion) -> Result<Self, GeomError> {
        Self::new(intrinsics, distortion, IMAGE_WIDTH, IMAGE_HEIGHT)
    }

    /// The calibration matrix K (eq. 2.4).
    pub fn k(&self) -> na::Matrix3<f64> {
        self.intrinsics.matrix()
    }

    /// The camera matrix `P = K[R | t]` (eq. 2.5) for a camera whose optical frame is placed
    /// by `optical_from_world` (R and t = −R c of eq. 2.5).
    pub fn projection_matrix<W>(&self, optical_from_world: &Isometry<W, Optical>) -> na::Matrix3x4<f64> {
        let rt = optical_from_world.to_homogeneous().fixed_view::<3, 4>(0, 0).into_owned();
        self.k() * rt
    }

    /// Eq. 2.6 without distortion: the ideal pixel of a point given in the optical frame.
    pub fn project_ideal(&self, p: &Point3<Optical>) -> Result<IdealPixel, GeomError> {
        if !p.is_finite() {
            return Err(GeomError::NonFinite("point"));
        }
        if p.z() <= 1e-12 {
            return Err(GeomError::BehindCamera);
        }
        let (xn, yn) = (p.x() / p.z(), p.y() / p.z());
        let ideal = self.ideal_of_normalized(xn, yn);
        check_finite(&[ideal.x, ideal.y], "projected pixel")?;
        Ok(ideal)
    }

    /// Projects an optical-frame point to the measured (distorted) pixel: eq. 2.7, 2.8–2.9, then K.
    /// Equals `cv2.projectPoints` with `rvec = tvec = 0`.
    pub fn project(&self, p: &Point3<Optical>) -> Result<Pixel, GeomError> {
        if !p.is_finite() {
            return Err(GeomError::NonFinite("point"));
        }
        if p.z() <= 1e-12 {
            return Err(GeomError::BehindCamera);
        }
        let (xd, yd) = self.distortion.distort_normalized(p.x() / p.z(), p.y() / p.z());
        finite_pixel(self.pixel_of_normalized(xd, yd))
    }

    /// Like [`CameraModel::project`], but a ray beyond the distortion polynomial's monotonic
    /// radius is [`GeomError::OutsideDistortionDomain`] instead of a folded-back pixel. Use
    /// this to decide whether a point is really seen (renderers, visibility checks).
    pub fn project_in_domain(&self, p: &Point3<Optical>) -> Result<Pixel, GeomError> {
        self.project_within_radius(p, self.distortion.monotonic_radius())
    }

    /// [`CameraModel::project_in_domain`] with the domain's normalized radius given: pass
    /// `self.distortion.monotonic_radius()`, computed once, when projecting many points (the
    /// radius takes a bisection to find). A ray at or beyond `max_radius` is
    /// [`GeomError::OutsideDistortionDomain`].
    pub fn project_within_radius(&self, p: &Point3<Optical>, max_radius: f64) -> Result<Pixel, GeomError> {
        if !p.is_finite() {
            return Err(GeomError::NonFinite("point"));
        }
        if p.z() <= 1e-12 {
            return Err(GeomError::BehindCamera);
        }
        let (x, y) = (p.x() / p.z(), p.y() / p.z());
        if !(libm::hypot(x, y) < max_radius) {
            return Err(GeomError::OutsideDistortionDomain);
        }
        self.project(p)
    }

    /// Distorts an ideal pinhole pixel into the pixel the camera would measure (closed form).
    pub fn distort(&self, ideal: IdealPixel) -> Result<Pixel, GeomError> {
        check_finite(&[ideal.x, ideal.y], "pixel")?;
        let (xn, yn) = self.normalized(ideal.x, ideal.y);
        let (xd, yd) = self.distortion.distort_normalized(xn, yn);
        finite_pixel(self.pixel_of_normalized(xd, yd))
    }

    /// Undistorts a measured pixel to its ideal pinhole pixel (like `cv2.undistortPoints(..., P=K)`
    /// run to convergence). Newton iteration on the 2x2 Jacobian of eq. 2.8–2.9, at most
    /// [`UNDISTORT_MAX_ITERATIONS`] steps, stopping below [`UNDISTORT_TOLERANCE_PX`] pixels of
    /// residual; anything else is [`GeomError::NotConverged`].
    pub fn undistort(&self, pixel: Pixel) -> Result<IdealPixel, GeomError> {
        let (xn, yn) = self.undistort_normalized(pixel)?;
        Ok(self.ideal_of_normalized(xn, yn))
    }

    /// Undistorts a measured pixel to normalized coordinates `(x/z, y/z)` of its ray.
    pub fn undistort_normalized(&self, pixel: Pixel) -> Result<(f64, f64), GeomError> {
        check_finite(&[pixel.x, pixel.y], "pixel")?;
        let (xd, yd) = self.normalized(pixel.x, pixel.y);
        let (mut x, mut y) = (xd, yd);
        let fmax = self.intrinsics.fx.max(self.intrinsics.fy);
        let mut residual = f64::INFINITY;
        for iteration in 0..UNDISTORT_MAX_ITERATIONS {
            let ((fx, fy), j) = self.distortion.distort_with_jacobian(x, y);
            let (ex, ey) = (fx - xd, fy - yd);
            residual = libm::sqrt(ex * ex + ey * ey) * fmax;
            if !residual.is_finite() {
                break;
            }
            if residual < UNDISTORT_TOLERANCE_PX {
                let _ = iteration;
                return Ok((x, y));
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            if det.abs() < 1e-12 {
                break;
            }
            let dx = (j[1][1] * ex - j[0][1] * ey) / det;
            let dy = (-j[1][0] * ex + j[0][0] * ey) / det;
            x -= dx;
            y -= dy;
        }
        Err(GeomError::NotConverged { iterations: UNDISTORT_MAX_ITERATIONS, residual })
    }

    /// The ray through a measured pixel in the optical frame, `(x/z, y/z, 1)` after undistortion
    /// (the `d = K⁻¹x` of eq. 2.10, on the undistorted pixel).
    pub fn pixel_to_ray(&self, pixel: Pixel) -> Result<Vector3<Optical>, GeomError> {
        let (x, y) = self.undistort_normalized(pixel)?;
        Ok(Vector3::new(x, y, 1.0))
    }

    /// Eq. 2.10: the angle between the rays of two measured pixels (undistorted first).
    pub fn angle_between_pixels(&self, a: Pixel, b: Pixel) -> Result<f64, GeomError> {
        let da = self.pixel_to_ray(a)?;
        let db = self.pixel_to_ray(b)?;
        angle_between_rays(&da, &db)
    }

    /// The (yaw, pitch) of a pixel's ray relative to the principal axis, the angles a pan-tilt
    /// head would turn by to centre the pixel (§4.3.2): yaw about the camera's up axis first
    /// (positive to the left, i.e. for pixels left of the principal point), then pitch
    /// (positive down, i.e. for pixels below it).
    /// With the ray `(x, y, 1)` in the optical frame: `yaw = atan(−x)`,
    /// `pitch = atan2(y, sqrt(1 + x²))`.
    pub fn pixel_to_angles(&self, pixel: Pixel) -> Result<(f64, f64), GeomError> {
        let (x, y) = self.undistort_normalized(pixel)?;
        Ok(ray_to_angles(x, y))
    }

    /// True when the pixel lies inside the image rectangle `[0, width) x [0, height)`.
    pub fn contains(&self, p: Pixel) -> bool {
        p.x >= 0.0 && p.y >= 0.0 && p.x < self.width as f64 && p.y < self.height as f64
    }

    fn normalized(&self, u: f64, v: f64) -> (f64, f64) {
        ((u - self.intrinsics.px) / self.intrinsics.fx, (v - self.intrinsics.py) / self.intrinsics.fy)
    }
    fn pixel_of_normalized(&self, x: f64, y: f64) -> Pixel {
        Pixel::new(self.intrinsics.fx * x + self.intrinsics.px, self.intrinsics.fy * y + self.intrinsics.py)
    }
    fn ideal_of_normalized(&self, x: f64, y: f64) -> IdealPixel {
        IdealPixel::new(
            self.intrinsics.fx * x + self.intrinsics.px,
            self.intrinsics.fy * y + self.intrinsics.py,
        )
    }
}

/// Yaw/pitch of a normalized optical ray `(x, y, 1)`; see [`CameraModel::pixel_to_angles`].
pub fn ray_to_angles(x: f64, y: f64) -> (f64, f64) {
    let yaw = libm::atan(-x);
    let pitch = libm::atan2(y, libm::sqrt(1.0 + x * x));
    (yaw, pitch)
}

/// Eq. 2.10: `cos Θ = d1ᵀd2 / (‖d1‖‖d2‖)`; a zero ray is an error.
pub fn angle_between_rays(d1: &Vector3<Optical>, d2: &Vector3<Optical>) -> Result<f64, GeomError> {
    if !d1.is_finite() || !d2.is_finite() {
        return Err(GeomError::NonFinite("ray"));
    }
    let n = d1.norm() * d2.norm();
    if n <= 0.0 {
        return Err(GeomError::DegeneratePoints);
    }
    let c = (d1.dot(d2) / n).clamp(-1.0, 1.0);
    Ok(libm::acos(c))
}

#[cfg(test)]
mod tests;
