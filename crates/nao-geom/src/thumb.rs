//! The virtual thumb (§3.3, eq. 3.4–3.10) and the Gauss–Newton estimate of the thumb vector
//! `Dᴴ` from N ≥ 2 images (§2.2, eq. 2.11–2.20).

use crate::camera::{CameraModel, Pixel};
use crate::error::GeomError;
use crate::frames::{optical_from_camera, Camera, Hand, Isometry, Point3, Torso};
use crate::plane::Plane;
use nalgebra as na;

/// Table 2.3 (mean of experiments 1–4): the thumb tip in the right-hand frame, metres.
pub const THUMB_IN_HAND_TABLE_2_3: Point3<Hand> = Point3::new(0.00295, -0.00305, -0.04205);
/// Table 2.3 (std of experiments 1–4), metres.
pub const THUMB_IN_HAND_STD_TABLE_2_3: [f64; 3] = [0.00054, 0.000759, 0.00082];

/// Eq. 3.4–3.9: the virtual thumb `Oᵀ`, the thumb tip `Dᵀ = T_T^H Dᴴ` projected onto the
/// plane along its normal.
pub fn virtual_thumb(
    torso_from_hand: &Isometry<Hand, Torso>,
    thumb_in_hand: &Point3<Hand>,
    plane: &Plane<Torso>,
) -> Result<Point3<Torso>, GeomError> {
    if !torso_from_hand.is_finite() || !thumb_in_hand.is_finite() {
        return Err(GeomError::NonFinite("thumb"));
    }
    let thumb_in_torso = *torso_from_hand * *thumb_in_hand;
    Ok(plane.project_point(&thumb_in_torso))
}

/// Eq. 3.10 then §2.1: the virtual thumb in the (Nao-oriented) camera frame and its measured
/// pixel, through the camera's distortion.
pub fn virtual_thumb_pixel(
    camera: &CameraModel,
    torso_from_camera: &Isometry<Camera, Torso>,
    virtual_thumb_in_torso: &Point3<Torso>,
) -> Result<Pixel, GeomError> {
    let in_camera = torso_from_camera.inverse() * *virtual_thumb_in_torso;
    camera.project(&(optical_from_camera() * in_camera))
}

/// A rectangle of whole pixels inside an image: upper-left corner (x, y) and size w × h.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// Left column.
    pub x: u16,
    /// Top row.
    pub y: u16,
    /// Width, px (≥ 1).
    pub w: u16,
    /// Height, px (≥ 1).
    pub h: u16,
}

/// §5.5's hand region for the hand check: the square of half-size `half_size` px around the
/// pixel of the thumb tip `Dᵀ = T_T^H Dᴴ` (projected through the camera's distortion, like
/// [`virtual_thumb_pixel`]), clamped to the camera's image. A square reaching past the image
/// border keeps at least one pixel column and row inside it.
///
/// ```
/// use nao_geom::camera::BOTTOM_CAMERA_V33;
/// use nao_geom::frames::{Isometry, Point3};
/// use nao_geom::thumb::hand_region_pixels;
/// // a thumb tip 0.3 m straight ahead of a camera whose frame is the torso frame
/// let hand = Isometry::from_translation(0.3, 0.0, 0.0);
/// let r = hand_region_pixels(&BOTTOM_CAMERA_V33, &Isometry::identity(), &hand, &Point3::new(0.0, 0.0, 0.0), 60)
///     .unwrap();
/// assert_eq!((r.w, r.h), (120, 120));
/// ```
pub fn hand_region_pixels(
    camera: &CameraModel,
    torso_from_camera: &Isometry<Camera, Torso>,
    torso_from_hand: &Isometry<Hand, Torso>,
    thumb_in_hand: &Point3<Hand>,
    half_size: u16,
) -> Result<PixelRect, GeomError> {
    let view = hand_view(camera, torso_from_camera, torso_from_hand, thumb_in_hand)?;
    view.region(camera, half_size as f64)
}

/// The hand as the camera sees it (§5.5): the thumb tip's measured pixel and its depth along
/// the optical axis. What a cube held at the thumb must look like follows from the depth: a
/// length `s` facing the camera spans about `fx · s / depth` px ([`HandView::apparent_size`]).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct HandView {
    /// The thumb tip's pixel, through the camera's distortion.
    pub thumb: Pixel,
    /// The thumb tip's depth in the optical frame (its z), m (> 0).
    pub depth: f64,
}

impl HandView {
    /// The apparent size, px, of a length `size` (m) facing the camera at the thumb tip's
    /// depth (pinhole, `fx`; the distortion is left out). A non-finite or negative `size`
    /// gives a non-finite or negative result, which [`HandView::region`] rejects.
    pub fn apparent_size(&self, camera: &CameraModel, size: f64) -> f64 {
        camera.intrinsics.fx * size / self.depth
    }

    /// The square of half-size `half_size` px around the thumb tip's pixel, clamped to the
    /// camera's image (at least one pixel column and row inside it, as [`hand_region_pixels`]).
    pub fn region(&self, camera: &CameraModel, half_size: f64) -> Result<PixelRect, GeomError> {
        if !(half_size.is_finite() && half_size >= 0.0) {
            return Err(GeomError::NonFinite("hand region half-size"));
        }
        let c = self.thumb;
        let (w, h) = (camera.width as f64, camera.height as f64);
        // `as u16` of a clamped, finite value: exact truncation towards zero, as the image indices
        let x0 = (c.x - half_size).clamp(0.0, w - 1.0) as u16;
        let y0 = (c.y - half_size).clamp(0.0, h - 1.0) as u16;
        let x1 = (c.x + half_size).clamp(1.0, w) as u16;
        let y1 = (c.y + half_size).clamp(1.0, h) as u16;
        Ok(PixelRect { x: x0, y: y0, w: x1.saturating_sub(x0).max(1), h: y1.saturating_sub(y0).max(1) })
    }
}

/// The [`HandView`] of the thumb tip `Dᵀ = T_T^H Dᴴ` in the (Nao-oriented) camera frame.
pub fn hand_view(
    camera: &CameraModel,
    torso_from_camera: &Isometry<Camera, Torso>,
    torso_from_hand: &Isometry<Hand, Torso>,
    thumb_in_hand: &Point3<Hand>,
) -> Result<HandView, GeomError> {
    if !torso_from_hand.is_finite() || !thumb_in_hand.is_finite() || !torso_from_camera.is_finite() {
        return Err(GeomError::NonFinite("hand view"));
    }
    let in_optical =
        optical_from_camera() * (torso_from_camera.inverse() * (*torso_from_hand * *thumb_in_hand));
    let thumb = camera.project(&in_optical)?;
    Ok(HandView { thumb, depth: in_optical.z() })
}

/// One view for the thumb estimate: the thumb tip's measured pixel and the sensed transform
/// `T_C^H` placing the hand frame in the (Nao-oriented) camera frame.
#[derive(Copy, Clone, Debug)]
pub struct ThumbView {
    /// Where the thumb tip appears in the image.
    pub pixel: Pixel,
    /// `T_{C,i}^H` of eq. 2.13.
    pub camera_from_hand: Isometry<Hand, Camera>,
}

/// Bounds of the Gauss–Newton iteration.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct GaussNewtonOptions {
    /// Maximum number of iterations.
    pub max_iterations: u32,
    /// Stop when the update's norm falls below this.
    pub step_tolerance: f64,
    /// Reject the problem when the reduced normal matrix's reciprocal condition number is below this.
    pub min_rcond: f64,
}

impl Default for GaussNewtonOptions {
    fn default() -> Self {
        Self { max_iterations: 50, step_tolerance: 1e-12, min_rcond: 1e-10 }
    }
}

/// The result of [`estimate_thumb`].
#[derive(Copy, Clone, Debug)]
pub struct ThumbEstimate {
    /// The estimated `D̃ᴴ`.
    pub thumb_in_hand: Point3<Hand>,
    /// Gauss–Newton iterations used.
    pub iterations: u32,
    /// RMS of the residual of eq. 2.20 at the solution (normalized image units).
    pub rms_residual: f64,
    /// Reciprocal condition number of the reduced normal matrix for `D` (1 = perfect, → 0 = unobservable).
    pub rcond: f64,
}

/// Eq. 2.11–2.20: Gauss–Newton for `P = (D̃ᴴ, l_1 … l_N)` from N ≥ 2 views, minimizing
/// `Σ ‖ l_i (R_i D̃ᴴ + t_i) − R⁻¹ K⁻¹ d_i ‖²`, where `R` is eq. 2.17 and `l_i` the inverse depth.
///
/// Pixels are undistorted before `K⁻¹` (the thesis applied `K⁻¹` to the raw pixel). The
/// `l_i` blocks of the normal equations are diagonal, so each step eliminates them (Schur
/// complement) and solves a 3x3 system: no allocation, any N. The estimated inverse depths
/// are written to `inverse_depths` (its length must equal the number of views).
pub fn estimate_thumb(
    camera: &CameraModel,
    views: &[ThumbView],
    inverse_depths: &mut [f64],
    options: GaussNewtonOptions,
) -> Result<ThumbEstimate, GeomError> {
    if views.len() < 2 {
        return Err(GeomError::TooFewMeasurements(2));
    }
    if inverse_depths.len() != views.len() {
        return Err(GeomError::LengthMismatch);
    }
    let camera_from_optical = optical_from_camera().inverse();
    // Measurements m_i = R⁻¹ K⁻¹ d_i, and the initial inverse depths from the hand origin.
    let measurement = |v: &ThumbView| -> Result<na::Vector3<f64>, GeomError> {
        if !v.camera_from_hand.is_finite() {
            return Err(GeomError::NonFinite("camera_from_hand"));
        }
        Ok((camera_from_optical * camera.pixel_to_ray(v.pixel)?).inner)
    };
    for (l, v) in inverse_depths.iter_mut().zip(views) {
        measurement(v)?;
        let depth = v.camera_from_hand.translation().x();
        if depth <= 1e-6 {
            return Err(GeomError::BehindCamera);
        }
        *l = 1.0 / depth;
    }
    let mut d = na::Vector3::<f64>::zeros();
    let mut rcond = 0.0;
    for iteration in 1..=options.max_iterations {
        let mut s = na::Matrix3::<f64>::zeros();
        let mut rhs = na::Vector3::<f64>::zeros();
        for (v, &l) in views.iter().zip(inverse_depths.iter()) {
            let r_i = v.camera_from_hand.rotation_matrix();
            let q = r_i * d + v.camera_from_hand.translation().coords;
            let r = l * q - measurement(v)?;
            let h_dl = l * r_i.transpose() * q;
            let h_ll = q.dot(&q);
            if h_ll < 1e-18 {
                return Err(GeomError::IllConditioned(0.0));
            }
            let g_d = l * r_i.transpose() * r;
            let g_l = q.dot(&r);
            s += na::Matrix3::identity() * (l * l) - h_dl * h_dl.transpose() / h_ll;
            rhs += -g_d + h_dl * (g_l / h_ll);
        }
        let eig = s.symmetric_eigenvalues();
        let (emin, emax) = (eig.min(), eig.max());
        rcond = if emax > 0.0 { emin / emax } else { 0.0 };
        if !(rcond >= options.min_rcond) {
            return Err(GeomError::IllConditioned(rcond));
        }
        let delta_d = s.try_inverse().ok_or(GeomError::IllConditioned(rcond))? * rhs;
        let mut step2 = delta_d.norm_squared();
        for (v, l) in views.iter().zip(inverse_depths.iter_mut()) {
            let r_i = v.camera_from_hand.rotation_matrix();
            let q = r_i * d + v.camera_from_hand.translation().coords;
            let r = *l * q - measurement(v)?;
            let h_dl = *l * r_i.transpose() * q;
            let delta_l = (-q.dot(&r) - h_dl.dot(&delta_d)) / q.dot(&q);
            *l += delta_l;
            step2 += delta_l * delta_l;
        }
        d += delta_d;
        if !d.iter().all(|x| x.is_finite()) {
            return Err(GeomError::NotConverged { iterations: iteration, residual: f64::NAN });
        }
        if libm::sqrt(step2) < options.step_tolerance {
            let mut sum = 0.0;
            for (v, &l) in views.iter().zip(inverse_depths.iter()) {
                let q = v.camera_from_hand.rotation_matrix() * d + v.camera_from_hand.translation().coords;
                sum += (l * q - measurement(v)?).norm_squared();
            }
            let rms = libm::sqrt(sum / (3 * views.len()) as f64);
            return Ok(ThumbEstimate {
                thumb_in_hand: Point3::wrap(d),
                iterations: iteration,
                rms_residual: rms,
                rcond,
            });
        }
    }
    let _ = rcond;
    Err(GeomError::NotConverged { iterations: options.max_iterations, residual: f64::NAN })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::BOTTOM_CAMERA_V33;
    use crate::frames::Vector3;

    /// A small deterministic generator for tests (SplitMix64 + Box–Muller).
    pub(crate) struct TestRng(u64);
    impl TestRng {
        pub(crate) fn new(seed: u64) -> Self {
            Self(seed)
        }
        pub(crate) fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
            z ^ (z >> 31)
        }
        pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
        }
        pub(crate) fn gauss(&mut self) -> f64 {
            let u1 = self.uniform(1e-12, 1.0);
            let u2 = self.uniform(0.0, 1.0);
            libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(2.0 * core::f64::consts::PI * u2)
        }
    }

    #[test]
    fn hand_region_is_centred_on_the_thumb_pixel_and_clamped() {
        let cam = BOTTOM_CAMERA_V33;
        let d = THUMB_IN_HAND_TABLE_2_3;
        let torso_from_camera = Isometry::<Camera, Torso>::from_xyz_rpy([0.05, 0.0, 0.1], [0.0, 0.7, 0.0]);
        // the hand placed so that the thumb tip lies 0.25 m along the optical axis: the image centre
        let axis = torso_from_camera * Point3::<Camera>::new(0.25, 0.0, 0.0);
        let torso_from_hand =
            Isometry::<Hand, Torso>::from_translation(axis.x() - d.x(), axis.y() - d.y(), axis.z() - d.z());
        let c = virtual_thumb_pixel(&cam, &torso_from_camera, &axis).unwrap();
        let r = hand_region_pixels(&cam, &torso_from_camera, &torso_from_hand, &d, 60).unwrap();
        assert_eq!((r.x, r.y), ((c.x - 60.0) as u16, (c.y - 60.0) as u16));
        assert_eq!((r.w, r.h), (((c.x + 60.0) as u16) - r.x, ((c.y + 60.0) as u16) - r.y));
        // the principal point of the V3.3 bottom camera is (151.62, 114.29)
        assert_eq!(r, PixelRect { x: 91, y: 54, w: 120, h: 120 }, "around {c:?}");
        // half size beyond the image: the whole image
        let r = hand_region_pixels(&cam, &torso_from_camera, &torso_from_hand, &d, 500).unwrap();
        assert_eq!(r, PixelRect { x: 0, y: 0, w: 320, h: 240 });
        // a thumb tip behind the camera has no region
        let behind = torso_from_camera * Point3::<Camera>::new(-0.25, 0.0, 0.0);
        let hand = Isometry::<Hand, Torso>::from_translation(
            behind.x() - d.x(),
            behind.y() - d.y(),
            behind.z() - d.z(),
        );
        assert_eq!(hand_region_pixels(&cam, &torso_from_camera, &hand, &d, 60), Err(GeomError::BehindCamera));
    }

    fn synthetic_views(rng: &mut TestRng, n: usize, noise_px: f64, out: &mut [ThumbView]) {
        let cam = BOTTOM_CAMERA_V33;
        let d = THUMB_IN_HAND_TABLE_2_3;
        let mut i = 0;
        while i < n {
            let hand = Isometry::<Hand, Camera>::from_xyz_rpy(
                [rng.uniform(0.12, 0.25), rng.uniform(-0.06, 0.06), rng.uniform(-0.05, 0.05)],
                [rng.uniform(-0.8, 0.8), rng.uniform(-0.6, 0.6), rng.uniform(-0.8, 0.8)],
            );
            let tip = optical_from_camera() * (hand * d);
            let Ok(px) = cam.project(&tip) else { continue };
            let px = Pixel::new(px.x + noise_px * rng.gauss(), px.y + noise_px * rng.gauss());
            if !cam.contains(px) {
                continue;
            }
            out[i] = ThumbView { pixel: px, camera_from_hand: hand };
            i += 1;
        }
    }

    #[test]
    fn exact_views_recover_thumb() {
        let mut rng = TestRng::new(1);
        let mut views = [ThumbView { pixel: Pixel::default(), camera_from_hand: Isometry::identity() }; 2];
        synthetic_views(&mut rng, 2, 0.0, &mut views);
        let mut l = [0.0; 2];
        let est = estimate_thumb(&BOTTOM_CAMERA_V33, &views, &mut l, GaussNewtonOptions::default()).unwrap();
        assert!(est.thumb_in_hand.distance(&THUMB_IN_HAND_TABLE_2_3) < 1e-9, "{est:?}");
        assert!(est.rms_residual < 1e-9);
    }

    #[test]
    fn one_pixel_noise_stays_within_table_2_3_spread() {
        // Eight views per estimate, 1 px noise, 40 seeded repetitions: the spread of the estimate
        // must not exceed Table 2.3's (which came from 2-view experiments on the real robot).
        let mut rng = TestRng::new(7);
        let mut errs = [[0.0f64; 3]; 40];
        for e in errs.iter_mut() {
            let mut views =
                [ThumbView { pixel: Pixel::default(), camera_from_hand: Isometry::identity() }; 8];
            synthetic_views(&mut rng, 8, 1.0, &mut views);
            let mut l = [0.0; 8];
            let est =
                estimate_thumb(&BOTTOM_CAMERA_V33, &views, &mut l, GaussNewtonOptions::default()).unwrap();
            let diff: Vector3<Hand> = est.thumb_in_hand - THUMB_IN_HAND_TABLE_2_3;
            *e = [diff.x(), diff.y(), diff.z()];
        }
        for axis in 0..3 {
            let mean = errs.iter().map(|e| e[axis]).sum::<f64>() / 40.0;
            let var = errs.iter().map(|e| (e[axis] - mean) * (e[axis] - mean)).sum::<f64>() / 39.0;
            let std = libm::sqrt(var);
            assert!(mean.abs() < THUMB_IN_HAND_STD_TABLE_2_3[axis], "axis {axis}: bias {mean}");
            assert!(std < THUMB_IN_HAND_STD_TABLE_2_3[axis] * 1.5, "axis {axis}: std {std}");
        }
    }

    #[test]
    fn degenerate_inputs_are_errors() {
        let cam = BOTTOM_CAMERA_V33;
        let v = ThumbView {
            pixel: Pixel::new(160.0, 120.0),
            camera_from_hand: Isometry::from_translation(0.2, 0.0, 0.0),
        };
        let mut l = [0.0; 1];
        assert_eq!(
            estimate_thumb(&cam, &[v], &mut l, GaussNewtonOptions::default()).unwrap_err(),
            GeomError::TooFewMeasurements(2)
        );
        let mut l2 = [0.0; 3];
        assert_eq!(
            estimate_thumb(&cam, &[v, v], &mut l2, GaussNewtonOptions::default()).unwrap_err(),
            GeomError::LengthMismatch
        );
        // Two identical views: D is unobservable along the ray.
        let mut l = [0.0; 2];
        assert!(matches!(
            estimate_thumb(&cam, &[v, v], &mut l, GaussNewtonOptions::default()),
            Err(GeomError::IllConditioned(_))
        ));
    }

    #[test]
    fn virtual_thumb_lies_on_plane() {
        let plane = Plane::<Torso>::new(0.05, -0.1, 1.0, 0.3).unwrap();
        let t = Isometry::<Hand, Torso>::from_xyz_rpy([0.2, -0.1, -0.1], [0.2, 0.5, -0.3]);
        let o = virtual_thumb(&t, &THUMB_IN_HAND_TABLE_2_3, &plane).unwrap();
        assert!(plane.signed_distance(&o).abs() < 1e-12);
    }
}
