//! Object position on the floor (§5.3.1, eq. 5.1–5.2) and the arm roll Φ (§5.5).

use crate::camera::{CameraModel, Pixel};
use crate::error::GeomError;
use crate::frames::{Camera, Hand, Isometry, Nao, Point3, Torso};
use crate::plane::{intersect_pixel_with_plane, Plane};

/// Eq. 5.1–5.2: the point of the floor seen at `pixel` (e.g. the bbox centre), in the Nao frame.
///
/// `floor_in_torso` is `π_f^T` (e.g. [`crate::plane::desired_plane`] with offset 0),
/// `torso_from_camera` is `T_T^C` and `nao_from_torso` places the torso in the Nao frame.
/// A ray parallel to or pointing away from the floor is [`GeomError::NoIntersection`].
pub fn object_position_in_nao(
    camera: &CameraModel,
    pixel: Pixel,
    floor_in_torso: &Plane<Torso>,
    torso_from_camera: &Isometry<Camera, Torso>,
    nao_from_torso: &Isometry<Torso, Nao>,
) -> Result<Point3<Nao>, GeomError> {
    let hit = intersect_pixel_with_plane(camera, pixel, torso_from_camera, floor_in_torso)?;
    Ok(*nao_from_torso * hit)
}

/// §5.5: the arm roll `Φ = asin(n_y / ‖(n_y, n_z)‖)` that makes the hand's y axis parallel to
/// the plane, from the plane pulled back into the hand frame (`π^H = T_T^Hᵀ π^T`).
/// Rotating the arm by `−Φ` levels the hand. A plane normal along the hand's x axis leaves
/// Φ undefined: [`GeomError::DegeneratePlane`].
pub fn arm_roll(
    plane_in_torso: &Plane<Torso>,
    torso_from_hand: &Isometry<Hand, Torso>,
) -> Result<f64, GeomError> {
    if !torso_from_hand.is_finite() {
        return Err(GeomError::NonFinite("torso_from_hand"));
    }
    let n = plane_in_torso.pull_back(torso_from_hand).normal();
    let norm_yz = libm::hypot(n.y(), n.z());
    if norm_yz < 1e-9 {
        return Err(GeomError::DegeneratePlane);
    }
    Ok(libm::asin((n.y() / norm_yz).clamp(-1.0, 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::BOTTOM_CAMERA_V33;
    use crate::frames::optical_from_camera;

    fn level_camera() -> (Isometry<Camera, Torso>, Plane<Torso>, Isometry<Torso, Nao>) {
        // Camera 0.45 m above the floor, pitched 40° down, torso 0.33 m above the floor.
        let torso_from_camera =
            Isometry::<Camera, Torso>::from_xyz_rpy([0.05, 0.0, 0.12], [0.0, 0.6981, 0.0]);
        let floor = Plane::<Torso>::new(0.0, 0.0, 1.0, 0.33).unwrap();
        let nao_from_torso = Isometry::<Torso, Nao>::from_translation(0.0, 0.0, 0.33);
        (torso_from_camera, floor, nao_from_torso)
    }

    #[test]
    fn floor_point_round_trips_through_the_image() {
        let cam = BOTTOM_CAMERA_V33;
        let (tc, floor, nt) = level_camera();
        let truth = Point3::<Nao>::new(0.35, -0.06, 0.0);
        let in_cam = tc.inverse() * (nt.inverse() * truth);
        let px = cam.project(&(optical_from_camera() * in_cam)).unwrap();
        let est = object_position_in_nao(&cam, px, &floor, &tc, &nt).unwrap();
        assert!(est.distance(&truth) < 1e-9, "{est:?}");
    }

    #[test]
    fn pixel_above_horizon_is_no_intersection() {
        let cam = BOTTOM_CAMERA_V33;
        let torso_from_camera = Isometry::<Camera, Torso>::from_xyz_rpy([0.05, 0.0, 0.12], [0.0, -0.3, 0.0]);
        let floor = Plane::<Torso>::new(0.0, 0.0, 1.0, 0.33).unwrap();
        let nt = Isometry::<Torso, Nao>::from_translation(0.0, 0.0, 0.33);
        let r = object_position_in_nao(&cam, Pixel::new(160.0, 0.0), &floor, &torso_from_camera, &nt);
        assert_eq!(r, Err(GeomError::NoIntersection));
    }

    #[test]
    fn arm_roll_of_rolled_hand() {
        let floor = Plane::<Torso>::new(0.0, 0.0, 1.0, 0.33).unwrap();
        for roll in [-0.4, 0.0, 0.25] {
            let t = Isometry::<Hand, Torso>::from_xyz_rpy([0.15, -0.1, 0.0], [roll, 0.0, 0.0]);
            let phi = arm_roll(&floor, &t).unwrap();
            // The up normal in a hand rolled by +roll about x is (0, sin roll, cos roll): Φ = roll,
            // and rolling the arm by −Φ levels the hand's y axis.
            assert!((phi - roll).abs() < 1e-12, "roll {roll} phi {phi}");
        }
    }
}
