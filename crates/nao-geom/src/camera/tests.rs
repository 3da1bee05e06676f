use super::*;

#[test]
fn a_projection_that_overflows_is_an_error_not_an_infinity() {
    // found by the geometry fuzz target: a far off-axis point through the distortion
    let cam = BOTTOM_CAMERA_V33;
    let p = Point3::<Optical>::new(1e200, 1e200, 1.0);
    assert!(matches!(cam.project(&p), Err(GeomError::NonFinite(_))));
    assert!(cam.distort(IdealPixel::new(1e200, 0.0)).is_err());
    assert!(cam.project_ideal(&Point3::<Optical>::new(1e300, 0.0, 1e-11)).is_err());
    assert!(cam.project(&Point3::<Optical>::new(0.1, 0.0, 1.0)).is_ok());
}

#[test]
fn principal_point_projects_to_itself() {
    let cam = BOTTOM_CAMERA_V33;
    let p = cam.project(&Point3::new(0.0, 0.0, 1.0)).unwrap();
    assert_eq!(p, Pixel::new(cam.intrinsics.px, cam.intrinsics.py));
    assert_eq!(cam.pixel_to_angles(p).unwrap(), (0.0, 0.0));
}

#[test]
fn hand_computed_distortion() {
    // x = 0.1, y = -0.2: r² = 0.05; radial = 1 + 0.31431·0.05 − 1.10508·0.0025 = 1.0129528
    let d = BOTTOM_CAMERA_V33.distortion;
    let (xd, yd) = d.distort_normalized(0.1, -0.2);
    let radial = 1.0 + 0.31431 * 0.05 - 1.10508 * 0.0025;
    let xt = 2.0 * -0.00016 * 0.1 * -0.2 + -0.00092 * (0.05 + 0.02);
    let yt = -0.00016 * (0.05 + 0.08) + 2.0 * -0.00092 * 0.1 * -0.2;
    assert!((xd - (0.1 * radial + xt)).abs() < 1e-15);
    assert!((yd - (-0.2 * radial + yt)).abs() < 1e-15);
}

#[test]
fn undistort_inverts_distort_over_whole_image() {
    for cam in [BOTTOM_CAMERA_V33, TOP_CAMERA_V33] {
        let mut worst: f64 = 0.0;
        for v in (0..=240).step_by(4) {
            for u in (0..=320).step_by(4) {
                let px = Pixel::new(u as f64, v as f64);
                let ideal = cam.undistort(px).unwrap();
                let back = cam.distort(ideal).unwrap();
                worst = worst.max(libm::hypot(back.x - px.x, back.y - px.y));
            }
        }
        assert!(worst < 0.01, "worst residual {worst}");
        assert!(worst < 1e-6, "Newton should be far below spec, got {worst}");
    }
}

#[test]
fn project_within_radius_matches_project_in_domain() {
    let cam = BOTTOM_CAMERA_V33;
    let r = cam.distortion.monotonic_radius();
    for (x, y) in [(0.0, 0.0), (0.3, -0.2), (0.5, 0.5), (1.0, 0.3), (-0.7, 0.1)] {
        let p = Point3::<Optical>::new(x, y, 1.0);
        assert_eq!(cam.project_within_radius(&p, r), cam.project_in_domain(&p));
    }
    let p = Point3::<Optical>::new(0.1, 0.0, 1.0);
    assert_eq!(cam.project_within_radius(&p, 0.05), Err(GeomError::OutsideDistortionDomain));
    assert_eq!(cam.project_within_radius(&p, f64::NAN), Err(GeomError::OutsideDistortionDomain));
}

#[test]
fn monotonic_radius_of_table_2_1() {
    // 1 + 3 k1 r² + 5 k2 r⁴ = 0 → r² = 0.5185 for k1 = 0.31431, k2 = −1.10508.
    let r = BOTTOM_CAMERA_V33.distortion.monotonic_radius();
    assert!((r * r - 0.51852).abs() < 1e-3, "{r}");
    assert_eq!(Distortion::NONE.monotonic_radius(), 10.0);
    let cam = BOTTOM_CAMERA_V33;
    // A ray 45° off-axis folds back into the image with `project`, but is rejected here.
    let far = Point3::<Optical>::new(1.0, 0.3, 1.0);
    assert!(cam.contains(cam.project(&far).unwrap()));
    assert_eq!(cam.project_in_domain(&far), Err(GeomError::OutsideDistortionDomain));
    assert!(cam.project_in_domain(&Point3::new(0.1, 0.1, 1.0)).is_ok());
}

#[test]
fn behind_camera_and_nan_are_errors() {
    let cam = BOTTOM_CAMERA_V33;
    assert_eq!(cam.project(&Point3::new(0.0, 0.0, -1.0)), Err(GeomError::BehindCamera));
    assert_eq!(cam.project(&Point3::new(0.0, 0.0, 0.0)), Err(GeomError::BehindCamera));
    assert!(matches!(cam.project(&Point3::new(f64::NAN, 0.0, 1.0)), Err(GeomError::NonFinite(_))));
    assert!(matches!(cam.undistort(Pixel::new(f64::INFINITY, 0.0)), Err(GeomError::NonFinite(_))));
}

#[test]
fn invalid_intrinsics_rejected() {
    let i = Intrinsics { fx: 0.0, fy: 1.0, px: 0.0, py: 0.0 };
    assert!(CameraModel::qvga(i, Distortion::NONE).is_err());
    let i = Intrinsics { fx: 1.0, fy: -1.0, px: 0.0, py: 0.0 };
    assert!(CameraModel::qvga(i, Distortion::NONE).is_err());
}

#[test]
fn angle_signs_follow_section_2() {
    let cam = BOTTOM_CAMERA_V33;
    let (yaw, pitch) = cam.pixel_to_angles(Pixel::new(10.0, 200.0)).unwrap();
    assert!(yaw > 0.0, "left of principal point is positive yaw");
    assert!(pitch > 0.0, "below principal point is positive pitch");
}

#[test]
fn angle_between_rays_eq_2_10() {
    let a = Vector3::<Optical>::new(0.0, 0.0, 1.0);
    let b = Vector3::<Optical>::new(1.0, 0.0, 1.0);
    assert!((angle_between_rays(&a, &b).unwrap() - core::f64::consts::FRAC_PI_4).abs() < 1e-12);
    assert!(angle_between_rays(&a, &Vector3::new(0.0, 0.0, 0.0)).is_err());
}

#[test]
fn projection_matrix_matches_project_ideal() {
    use crate::frames::Camera;
    let cam = TOP_CAMERA_V33;
    let optical_from_world: Isometry<Camera, Optical> = crate::frames::optical_from_camera()
        * Isometry::<Camera, Camera>::from_xyz_rpy([0.1, -0.2, 0.05], [0.05, 0.1, -0.2]);
    let p = cam.projection_matrix(&optical_from_world);
    let world = Point3::<Camera>::new(1.0, 0.2, -0.3);
    let h = p * world.homogeneous();
    let ideal = cam.project_ideal(&(optical_from_world * world)).unwrap();
    assert!((h.x / h.z - ideal.x).abs() < 1e-9 && (h.y / h.z - ideal.y).abs() < 1e-9);
}
