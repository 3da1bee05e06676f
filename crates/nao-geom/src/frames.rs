//! Coordinate frames as types.
//!
//! The thesis juggles seven frames (optical, camera, head, torso, right leg, hand, Nao-on-floor)
//! and writes transforms as `T_A^B` ("from A to B": the pose of B expressed in A, so it maps
//! coordinates given in B into coordinates given in A). Mixing them up is the most common
//! bug in this kind of code, so here the frame is part of the type:
//!
//! * [`Point3<F>`] / [`Vector3<F>`] — a point / direction expressed in frame `F`;
//! * [`Isometry<Src, Dst>`] — a rigid transform that maps coordinates in `Src` to `Dst`.
//!   The thesis's `T_T^H` (torso to hand) is an `Isometry<Hand, Torso>`, and variables are
//!   named `torso_from_hand`.
//!
//! Composition type-checks: `Isometry<B, C> * Isometry<A, B> = Isometry<A, C>`.
//!
//! ```
//! use nao_geom::frames::{Isometry, Point3, Torso, Hand};
//! let torso_from_hand = Isometry::<Hand, Torso>::from_translation(0.1, -0.1, 0.0);
//! let thumb_in_hand = Point3::<Hand>::new(0.003, -0.003, -0.042);
//! let thumb_in_torso: Point3<Torso> = torso_from_hand * thumb_in_hand;
//! assert!((thumb_in_torso.x() - 0.103).abs() < 1e-12);
//! ```

use core::fmt;
use core::marker::PhantomData;
use core::ops::{Add, Mul, Neg, Sub};

use nalgebra as na;

/// A named coordinate frame (a zero-sized marker type).
pub trait Frame: Copy + Clone + fmt::Debug + PartialEq + 'static {
    /// The frame's name as it appears in the robot model and in logs.
    const NAME: &'static str;
}

macro_rules! frame {
    ($(#[$doc:meta])* $ty:ident, $name:literal) => {
        $(#[$doc])*
        #[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
        pub struct $ty;
        impl Frame for $ty {
            const NAME: &'static str = $name;
        }
    };
}

frame!(
    /// The computer-vision optical frame of a camera: x right, y down, z along the optical axis.
    Optical,
    "optical"
);
frame!(
    /// A camera frame in Nao orientation (x along the optical axis, y left, z up), §2 Fig. 2.10.
    Camera,
    "camera"
);
frame!(
    /// The head frame (after HeadYaw and HeadPitch).
    Head,
    "Head"
);
frame!(
    /// The torso frame `T` (x forward, y left, z up).
    Torso,
    "torso"
);
frame!(
    /// The right-leg frame `R`: the right sole, parallel to the floor while standing (§3.2).
    RightLeg,
    "r_sole"
);
frame!(
    /// The right-hand frame `H` (`r_gripper`).
    Hand,
    "r_gripper"
);
frame!(
    /// The Nao frame `N` on the floor: midway between the feet, x forward, z up (§5.3.1).
    Nao,
    "nao_floor"
);
frame!(
    /// The room (world) frame: origin at the room centre on the floor, z up.
    Room,
    "room"
);

/// A point expressed in frame `F`.
#[repr(transparent)]
pub struct Point3<F> {
    /// The coordinates, in metres.
    pub coords: na::Vector3<f64>,
    _frame: PhantomData<F>,
}

/// A direction (free vector) expressed in frame `F`.
#[repr(transparent)]
pub struct Vector3<F> {
    /// The components.
    pub inner: na::Vector3<f64>,
    _frame: PhantomData<F>,
}

/// A rigid transform mapping coordinates in `Src` to coordinates in `Dst`
/// (the thesis's `T_Dst^Src`). Equivalently: the pose of `Src` expressed in `Dst`.
#[repr(transparent)]
pub struct Isometry<Src, Dst> {
    /// The underlying nalgebra isometry.
    pub inner: na::Isometry3<f64>,
    _frames: PhantomData<(Src, Dst)>,
}

macro_rules! impl_copy {
    ($t:ident < $($g:ident),* >) => {
        impl<$($g),*> Clone for $t<$($g),*> { fn clone(&self) -> Self { *self } }
        impl<$($g),*> Copy for $t<$($g),*> {}
    };
}
impl_copy!(Point3<F>);
impl_copy!(Vector3<F>);
impl_copy!(Isometry<A, B>);

impl<F: Frame> fmt::Debug for Point3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Point3<{}>({}, {}, {})", F::NAME, self.coords.x, self.coords.y, self.coords.z)
    }
}
impl<F: Frame> fmt::Debug for Vector3<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Vector3<{}>({}, {}, {})", F::NAME, self.inner.x, self.inner.y, self.inner.z)
    }
}
impl<A: Frame, B: Frame> fmt::Debug for Isometry<A, B> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Isometry<{} -> {}>({:?})", A::NAME, B::NAME, self.inner)
    }
}
impl<F> PartialEq for Point3<F> {
    fn eq(&self, o: &Self) -> bool {
        self.coords == o.coords
    }
}
impl<F> PartialEq for Vector3<F> {
    fn eq(&self, o: &Self) -> bool {
        self.inner == o.inner
    }
}
impl<A, B> PartialEq for Isometry<A, B> {
    fn eq(&self, o: &Self) -> bool {
        self.inner == o.inner
    }
}

impl<F> Point3<F> {
    /// A point from its coordinates in `F`.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { coords: na::Vector3::new(x, y, z), _frame: PhantomData }
    }
    /// Wraps raw coordinates, asserting they are expressed in `F`.
    pub const fn wrap(coords: na::Vector3<f64>) -> Self {
        Self { coords, _frame: PhantomData }
    }
    /// The origin of `F`.
    pub const fn origin() -> Self {
        Self::new(0.0, 0.0, 0.0)
    }
    /// x coordinate.
    pub fn x(&self) -> f64 {
        self.coords.x
    }
    /// y coordinate.
    pub fn y(&self) -> f64 {
        self.coords.y
    }
    /// z coordinate.
    pub fn z(&self) -> f64 {
        self.coords.z
    }
    /// Homogeneous coordinates (x, y, z, 1).
    pub fn homogeneous(&self) -> na::Vector4<f64> {
        self.coords.push(1.0)
    }
    /// True when every coordinate is finite.
    pub fn is_finite(&self) -> bool {
        self.coords.iter().all(|v| v.is_finite())
    }
    /// Euclidean distance to another point of the same frame.
    pub fn distance(&self, other: &Self) -> f64 {
        (self.coords - other.coords).norm()
    }
}

impl<F> Vector3<F> {
    /// A vector from its components in `F`.
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { inner: na::Vector3::new(x, y, z), _frame: PhantomData }
    }
    /// Wraps raw components, asserting they are expressed in `F`.
    pub const fn wrap(inner: na::Vector3<f64>) -> Self {
        Self { inner, _frame: PhantomData }
    }
    /// x component.
    pub fn x(&self) -> f64 {
        self.inner.x
    }
    /// y component.
    pub fn y(&self) -> f64 {
        self.inner.y
    }
    /// z component.
    pub fn z(&self) -> f64 {
        self.inner.z
    }
    /// Euclidean norm.
    pub fn norm(&self) -> f64 {
        self.inner.norm()
    }
    /// Dot product.
    pub fn dot(&self, other: &Self) -> f64 {
        self.inner.dot(&other.inner)
    }
    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.inner.iter().all(|v| v.is_finite())
    }
    /// Scales the vector.
    pub fn scale(&self, s: f64) -> Self {
        Self::wrap(self.inner * s)
    }
}

impl<F> Sub for Point3<F> {
    type Output = Vector3<F>;
    fn sub(self, o: Self) -> Vector3<F> {
        Vector3::wrap(self.coords - o.coords)
    }
}
impl<F> Add<Vector3<F>> for Point3<F> {
    type Output = Point3<F>;
    fn add(self, v: Vector3<F>) -> Point3<F> {
        Point3::wrap(self.coords + v.inner)
    }
}
impl<F> Sub<Vector3<F>> for Point3<F> {
    type Output = Point3<F>;
    fn sub(self, v: Vector3<F>) -> Point3<F> {
        Point3::wrap(self.coords - v.inner)
    }
}
impl<F> Add for Vector3<F> {
    type Output = Vector3<F>;
    fn add(self, o: Self) -> Self {
        Self::wrap(self.inner + o.inner)
    }
}
impl<F> Sub for Vector3<F> {
    type Output = Vector3<F>;
    fn sub(self, o: Self) -> Self {
        Self::wrap(self.inner - o.inner)
    }
}
impl<F> Neg for Vector3<F> {
    type Output = Vector3<F>;
    fn neg(self) -> Self {
        Self::wrap(-self.inner)
    }
}

impl<Src, Dst> Isometry<Src, Dst> {
    /// The identity; only meaningful when `Src` and `Dst` coincide physically.
    pub fn identity() -> Self {
        Self::wrap(na::Isometry3::identity())
    }
    /// Wraps a raw isometry, asserting it maps `Src` coordinates to `Dst` coordinates.
    pub const fn wrap(inner: na::Isometry3<f64>) -> Self {
        Self { inner, _frames: PhantomData }
    }
    /// A pure translation: the origin of `Src` sits at (x, y, z) in `Dst`.
    pub fn from_translation(x: f64, y: f64, z: f64) -> Self {
        Self::wrap(na::Isometry3::translation(x, y, z))
    }
    /// From a translation and a rotation matrix (columns = `Src` axes expressed in `Dst`).
    /// Returns `None` when the matrix is not a rotation (non-orthonormal, det ≠ 1, non-finite).
    pub fn from_parts(translation: na::Vector3<f64>, rotation: na::Matrix3<f64>) -> Option<Self> {
        if !rotation.iter().chain(translation.iter()).all(|v| v.is_finite()) {
            return None;
        }
        let should_be_identity = rotation.transpose() * rotation;
        if (should_be_identity - na::Matrix3::identity()).abs().max() > 1e-6
            || (rotation.determinant() - 1.0).abs() > 1e-6
        {
            return None;
        }
        let rot = na::Rotation3::from_matrix_unchecked(rotation);
        Some(Self::wrap(na::Isometry3::from_parts(
            na::Translation3::from(translation),
            na::UnitQuaternion::from_rotation_matrix(&rot),
        )))
    }
    /// From a translation and roll/pitch/yaw (applied as rotZ(yaw)·rotY(pitch)·rotX(roll),
    /// the URDF `rpy` convention and NAO_FACTS §3.1's camera convention).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self::wrap(na::Isometry3::from_parts(
            na::Translation3::new(xyz[0], xyz[1], xyz[2]),
            na::UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        ))
    }
    /// The inverse transform, mapping `Dst` coordinates to `Src`.
    pub fn inverse(&self) -> Isometry<Dst, Src> {
        Isometry::wrap(self.inner.inverse())
    }
    /// The 4x4 homogeneous matrix.
    pub fn to_homogeneous(&self) -> na::Matrix4<f64> {
        self.inner.to_homogeneous()
    }
    /// The rotation part as a matrix.
    pub fn rotation_matrix(&self) -> na::Matrix3<f64> {
        self.inner.rotation.to_rotation_matrix().into_inner()
    }
    /// The translation: the origin of `Src` expressed in `Dst`.
    pub fn translation(&self) -> Point3<Dst> {
        Point3::wrap(self.inner.translation.vector)
    }
    /// Maps a direction (rotation only).
    pub fn transform_vector(&self, v: &Vector3<Src>) -> Vector3<Dst> {
        Vector3::wrap(self.inner.rotation * v.inner)
    }
    /// Maps a point.
    pub fn transform_point(&self, p: &Point3<Src>) -> Point3<Dst> {
        Point3::wrap(self.inner.rotation * p.coords + self.inner.translation.vector)
    }
    /// True when every number is finite.
    pub fn is_finite(&self) -> bool {
        self.inner.translation.vector.iter().all(|v| v.is_finite())
            && self.inner.rotation.coords.iter().all(|v| v.is_finite())
    }
}

impl<A, B, C> Mul<Isometry<A, B>> for Isometry<B, C> {
    type Output = Isometry<A, C>;
    fn mul(self, rhs: Isometry<A, B>) -> Isometry<A, C> {
        Isometry::wrap(self.inner * rhs.inner)
    }
}
impl<A, B> Mul<Point3<A>> for Isometry<A, B> {
    type Output = Point3<B>;
    fn mul(self, p: Point3<A>) -> Point3<B> {
        self.transform_point(&p)
    }
}
impl<A, B> Mul<Vector3<A>> for Isometry<A, B> {
    type Output = Vector3<B>;
    fn mul(self, v: Vector3<A>) -> Vector3<B> {
        self.transform_vector(&v)
    }
}

/// Eq. 2.17: `R_Cam^World`, which maps Nao-oriented camera coordinates (x forward, y left,
/// z up) to optical coordinates (x right, y down, z forward).
pub const OPTICAL_FROM_CAMERA_ROTATION: [[f64; 3]; 3] = [[0.0, -1.0, 0.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0]];

/// Eq. 2.17 as a typed transform (same origin, rotated axes).
pub fn optical_from_camera() -> Isometry<Camera, Optical> {
    let r = OPTICAL_FROM_CAMERA_ROTATION;
    let m = na::Matrix3::new(r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2]);
    // The matrix is an exact rotation (det +1), so from_parts cannot fail.
    match Isometry::from_parts(na::Vector3::zeros(), m) {
        Some(iso) => iso,
        None => Isometry::identity(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_2_17_maps_forward_to_optical_axis() {
        let iso = optical_from_camera();
        let fwd = iso * Vector3::<Camera>::new(1.0, 0.0, 0.0);
        assert!((fwd.inner - na::Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
        let left = iso * Vector3::<Camera>::new(0.0, 1.0, 0.0);
        assert!((left.inner - na::Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
        let up = iso * Vector3::<Camera>::new(0.0, 0.0, 1.0);
        assert!((up.inner - na::Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    }

    #[test]
    fn composition_and_inverse() {
        let a = Isometry::<Hand, Torso>::from_xyz_rpy([0.1, 0.2, 0.3], [0.1, -0.4, 0.7]);
        let p = Point3::<Hand>::new(0.5, -0.2, 0.05);
        let back = a.inverse() * (a * p);
        assert!(back.distance(&p) < 1e-14);
        let id: Isometry<Hand, Hand> = a.inverse() * a;
        assert!((id.to_homogeneous() - na::Matrix4::identity()).norm() < 1e-14);
    }

    #[test]
    fn from_parts_rejects_non_rotation() {
        assert!(Isometry::<Hand, Torso>::from_parts(na::Vector3::zeros(), na::Matrix3::identity() * 2.0)
            .is_none());
        let reflect = na::Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
        assert!(Isometry::<Hand, Torso>::from_parts(na::Vector3::zeros(), reflect).is_none());
    }
}
