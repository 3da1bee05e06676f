//! Property tests of nao-geom (proptest, deterministic seed via PROPTEST defaults in CI).

use nao_geom::camera::{Pixel, BOTTOM_CAMERA_V33, TOP_CAMERA_V33};
use nao_geom::frames::{optical_from_camera, Camera, Hand, Isometry, Optical, Point3, Torso};
use nao_geom::plane::{intersect_pixel_with_plane, Plane};
use nao_geom::thumb::{virtual_thumb, THUMB_IN_HAND_TABLE_2_3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, rng_seed: proptest::test_runner::RngSeed::Fixed(20121212), ..ProptestConfig::default() })]

    /// distort ∘ undistort is the identity to < 0.01 px on the whole image (spec §3).
    #[test]
    fn undistort_then_distort_round_trips(u in 0.0f64..320.0, v in 0.0f64..240.0, top in any::<bool>()) {
        let cam = if top { TOP_CAMERA_V33 } else { BOTTOM_CAMERA_V33 };
        let px = Pixel::new(u, v);
        let ideal = cam.undistort(px).unwrap();
        let back = cam.distort(ideal).unwrap();
        prop_assert!((back.x - u).hypot(back.y - v) < 0.01);
    }

    /// A point projected into the image, then back-projected onto a plane through it, returns.
    #[test]
    fn project_then_back_project_onto_plane(x in -0.3f64..0.3, y in -0.2f64..0.2, z in 0.3f64..3.0,
                                          nx in -1.0f64..1.0, ny in -1.0f64..1.0) {
        let cam = BOTTOM_CAMERA_V33;
        // Stay inside the lens's field of view (normalized radius ≤ 0.6; the 58° diagonal FOV
        // is 0.55): beyond r ≈ 0.72 the polynomial of eq. 2.8 folds back and is not invertible.
        prop_assume!((x / z).hypot(y / z) < 0.6);
        let p_opt = Point3::<Optical>::new(x, y, z);
        let px = cam.project(&p_opt).unwrap();
        prop_assume!(cam.contains(px));
        let torso_from_camera = Isometry::<Camera, Torso>::from_xyz_rpy([0.05, 0.0, 0.12], [0.1, 0.6, -0.2]);
        let p_torso = torso_from_camera * (optical_from_camera().inverse() * p_opt);
        let normal = nao_geom::Vector3::<Torso>::new(nx, ny, 1.0);
        let plane = Plane::from_point_normal(&p_torso, &normal).unwrap();
        match intersect_pixel_with_plane(&cam, px, &torso_from_camera, &plane) {
            Ok(hit) => prop_assert!(hit.distance(&p_torso) < 1e-6 * z.max(1.0), "{hit:?} vs {p_torso:?}"),
            // Grazing rays may be rejected, never silently wrong.
            Err(e) => prop_assert_eq!(e, nao_geom::GeomError::NoIntersection),
        }
    }

    /// The plane through three non-collinear points contains them.
    #[test]
    fn plane_contains_its_points(a in prop::array::uniform3(-1.0f64..1.0), b in prop::array::uniform3(-1.0f64..1.0),
                                 c in prop::array::uniform3(-1.0f64..1.0)) {
        let (p1, p2, p3) = (Point3::<Torso>::new(a[0], a[1], a[2]), Point3::new(b[0], b[1], b[2]), Point3::new(c[0], c[1], c[2]));
        let area = (p2 - p1).inner.cross(&(p3 - p1).inner).norm();
        match Plane::through_points(&p1, &p2, &p3) {
            Ok(plane) => {
                for p in [p1, p2, p3] { prop_assert!(plane.signed_distance(&p).abs() < 1e-9); }
            }
            Err(_) => prop_assert!(area < 1e-6, "non-degenerate points rejected (area {area})"),
        }
    }

    /// The virtual thumb lies on the plane, and the thumb tip lies on its normal line.
    #[test]
    fn virtual_thumb_on_plane(xyz in prop::array::uniform3(-0.3f64..0.3), rpy in prop::array::uniform3(-3.0f64..3.0),
                              tilt in prop::array::uniform2(-0.2f64..0.2), h in 0.1f64..0.5) {
        let plane = Plane::<Torso>::new(tilt[0], tilt[1], 1.0, h).unwrap();
        let torso_from_hand = Isometry::<Hand, Torso>::from_xyz_rpy(xyz, rpy);
        let o = virtual_thumb(&torso_from_hand, &THUMB_IN_HAND_TABLE_2_3, &plane).unwrap();
        prop_assert!(plane.signed_distance(&o).abs() < 1e-12);
        let tip = torso_from_hand * THUMB_IN_HAND_TABLE_2_3;
        let along = (tip - o).inner.cross(&plane.normal().inner).norm();
        prop_assert!(along < 1e-12);
    }
}
