//! The foam cubes' give: a force-dependent indentation of whatever presses on a foam collider
//! (the fingers, the thumb, the floor), as a rapier contact hook.
//!
//! **Why.** The experiment's objects are soft foam cubes (thesis §1, §5). A rigid 5 cm cube
//! is wider than the dynamic hand's opening (thumb front face to the open finger tips about
//! 46 mm, [`super::hand`]), so the closing fingers land on its top face and it slips out when
//! the hand rises. Real soft foam yields under the fingers by millimetres: the fingers and the
//! thumb sink into it and the cube is squeezed between them.
//!
//! **The model.** A foam collider carries its material in its rapier `user_data`
//! ([`FoamParams::user_data`], set by [`foam_collider`]) and asks for the contact hook
//! ([`ActiveHooks::MODIFY_SOLVER_CONTACTS`]). For each contact manifold of a foam collider
//! with anything else, [`FoamContacts`] (the hook the dynamic robot steps the world with,
//! [`super::DynamicNao::cycle`]):
//! - **depth:** keeps an indentation depth `d` in the manifold's persistent `user_data` and
//!   moves it towards `F / k` (at most [`FoamParams::max_depth`]) with the foam's relaxation
//!   time [`FoamParams::relaxation`] (foam is viscoelastic), where `F` is the manifold's
//!   normal force in the last step (its impulses over the step) and `k = 2 a E / (1 − ν²)`
//!   the stiffness of a flat punch of radius `a` on an elastic half-space (Sneddon), `a` the
//!   radius of the contact patch the manifold's points span (at least
//!   [`FoamParams::min_radius`]): a finger pad of 12 × 12 mm on the default foam ≈ 450 N/m, the
//!   cube's 5 × 5 cm face on the floor ≈ 1.9 kN/m (its weight sinks it 0.06 mm);
//! - **normal:** the pressed foam takes the indenter's shape, so it pushes back along the
//!   indenter's face normal, not the cube's: for a box indenter (a finger, the thumb, the
//!   floor) the normal becomes the indenter's face normal, among those pointing into the
//!   foam, along which the two boxes overlap least (the face through which it entered), and
//!   the contacts' separation the boxes' overlap along it (for other shapes, the palm's
//!   capsule, rapier's normal and separation stay);
//! - then solves the contact `d` deeper: the separation is increased by `d`, so the indenter
//!   rests `d` inside the cube's box and the force settles where `F ≈ k · d` — a foam spring
//!   under each contact, solved by rapier's own non-penetration and friction constraints.
//!
//! Friction and the cube's mass are rapier's; a cube can still be missed, pushed away or slip
//! out, and a contact that stops pressing lets the foam recover.
//!
//! **Limits.** One spring per contact manifold (not a pressure field); the cube's shape for
//! everything else (rendering, vision, the walls) stays the rigid box; the foam's parameters
//! are assumptions of the material's order of magnitude (the thesis's cubes are "foam"); two
//! foam cubes touch rigidly. The kinematic world steps without the hook: there the cubes stay
//! rigid.

use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

use super::DynamicError;

/// The foam's material (`[cubes.foam]` in `assets/sim.toml`).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct FoamParams {
    /// Whether the cubes are soft foam (false: rigid boxes, the model before the foam).
    pub enabled: bool,
    /// Young's modulus of the foam, Pa. Ours (an assumption, from the material's order of
    /// magnitude; the thesis's cubes are not specified beyond "foam"): soft, open-cell
    /// polyurethane foam (upholstery and craft foam) has a compressive modulus of about
    /// 10–50 kPa at small strain: 30 kPa. With [`FoamParams::poisson`] and a finger pad of
    /// 12 × 12 mm this is a contact stiffness of about 450 N/m: the hand's squeeze of a few
    /// newtons sinks a finger by millimetres, as a real foam cube feels.
    pub modulus: f64,
    /// Poisson's ratio of the foam. Ours (an assumption): 0.3, typical of open-cell PU foam
    /// (0.2–0.4 in the literature on flexible foams).
    pub poisson: f64,
    /// The smallest contact patch radius, m, for a contact at a point or along an edge (a
    /// finger's rounded edge is not sharp). Ours (an assumption): 3 mm, a quarter of a finger's
    /// 12 mm width.
    pub min_radius: f64,
    /// The deepest indentation, m: the foam densifies (stiffens sharply) beyond about 70 %
    /// strain of the layer under the indenter. Ours (an assumption): 10 mm, 40 % of the half
    /// cube.
    pub max_depth: f64,
    /// Relaxation time of the indentation, s: the foam's viscoelastic lag (flexible PU foams
    /// creep and recover over 0.01–1 s). Ours (an assumption): 0.03 s, three robot cycles.
    pub relaxation: f64,
}

impl Default for FoamParams {
    fn default() -> Self {
        Self {
            enabled: true,
            modulus: 30e3,
            poisson: 0.3,
            min_radius: 0.003,
            max_depth: 0.010,
            relaxation: 0.03,
        }
    }
}

/// The tag in the top 16 bits of a foam collider's `user_data`.
const TAG: u128 = 0xF0A3;

/// The foam's material as the contact hook reads it from a collider.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoamMaterial {
    /// The reduced modulus E / (1 − ν²), Pa.
    pub reduced_modulus: f32,
    /// The relaxation time, s.
    pub relaxation: f32,
    /// The deepest indentation, m (micrometre resolution).
    pub max_depth: f32,
    /// The smallest patch radius, m (micrometre resolution).
    pub min_radius: f32,
}

impl FoamMaterial {
    /// The indentation stiffness of a contact patch of radius `radius` m, N/m: a flat punch on
    /// an elastic half-space (Sneddon), 2 a E / (1 − ν²).
    pub fn stiffness(&self, radius: f32) -> f32 {
        2.0 * radius.max(self.min_radius) * self.reduced_modulus
    }
}

impl FoamParams {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<(), DynamicError> {
        for (v, field, hi) in [
            (self.modulus, "foam.modulus", f64::MAX),
            (self.min_radius, "foam.min_radius", 0.065),
            (self.max_depth, "foam.max_depth", 0.065),
            (self.relaxation, "foam.relaxation", f64::MAX),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= hi) {
                return Err(DynamicError::Param { field, why: "must be finite and > 0 (lengths < 65 mm)" });
            }
        }
        if !(0.0..0.5).contains(&self.poisson) {
            return Err(DynamicError::Param { field: "foam.poisson", why: "must be in [0, 0.5)" });
        }
        Ok(())
    }

    /// The material the hook reads.
    pub fn material(&self) -> FoamMaterial {
        FoamMaterial {
            reduced_modulus: (self.modulus / (1.0 - self.poisson * self.poisson)) as f32,
            relaxation: self.relaxation as f32,
            max_depth: (self.max_depth * 1e6).round() as f32 * 1e-6,
            min_radius: (self.min_radius * 1e6).round() as f32 * 1e-6,
        }
    }

    /// The collider `user_data` that carries this material: the tag, the reduced modulus and
    /// the relaxation time as f32 bits, the largest depth and the smallest radius in µm.
    pub fn user_data(&self) -> u128 {
        let m = self.material();
        let um = |v: f32| u128::from((v * 1e6).round().clamp(0.0, 65535.0) as u16);
        (TAG << 112)
            | (u128::from(m.reduced_modulus.to_bits()) << 80)
            | (u128::from(m.relaxation.to_bits()) << 48)
            | (um(m.max_depth) << 32)
            | (um(m.min_radius) << 16)
    }
}

impl FoamMaterial {
    /// The material a collider's `user_data` carries, if it is foam.
    pub fn from_user_data(data: u128) -> Option<Self> {
        if data >> 112 != TAG {
            return None;
        }
        let f = |shift: u32| f32::from_bits((data >> shift) as u32);
        let um = |shift: u32| f32::from((data >> shift) as u16) * 1e-6;
        Some(Self { reduced_modulus: f(80), relaxation: f(48), max_depth: um(32), min_radius: um(16) })
    }
}

/// `builder` as a foam collider of material `foam` (unchanged if the foam is disabled).
pub fn foam_collider(builder: ColliderBuilder, foam: &FoamParams) -> ColliderBuilder {
    if foam.enabled {
        builder.user_data(foam.user_data()).active_hooks(ActiveHooks::MODIFY_SOLVER_CONTACTS)
    } else {
        builder
    }
}

/// The contact hook that lets foam colliders give (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoamContacts {
    /// The physics step, s (turns the last step's impulses into forces).
    pub dt: f32,
}

/// How many corners' angles [`patch_radius`] keeps on the stack (a manifold of two boxes has
/// at most 8 points).
const CACHED_ANGLES: usize = 16;

/// The radius of the contact patch the points `points` span on the plane normal to `normal`:
/// the radius of a disc of the area of their convex polygon, at least a strip of
/// `2 · min_radius` along its outline (an edge contact) and a disc of `min_radius` (a point).
///
/// It runs in the contact hook for every foam contact manifold at every physics step, so it
/// allocates nothing: instead of sorting a copy of the points by their angle about the centre,
/// it walks the polygon from corner to corner, each time to the corner that follows in the
/// order of a stable sort by angle (ties by position in `points`), O(n²) for a manifold's few
/// points (at most 8 for two boxes) and for any count, and sums in that order, so the result is
/// the sort's to the bit (checked by a test against the sorting version). Each corner's angle is
/// computed once (up to [`CACHED_ANGLES`] corners): the same bits, ~10 × fewer `atan2` calls.
fn patch_radius<I>(points: I, normal: Vector, min_radius: f32) -> f32
where
    I: Iterator<Item = Vector> + Clone,
{
    let t1 = normal.any_orthonormal_vector();
    let t2 = normal.cross(t1);
    let count = points.clone().count();
    let n = count.max(1) as f32;
    let centre = points.clone().fold(Vector::ZERO, |s, p| s + p) / n;
    // the corners on the plane: (their place in `points`, (u, v))
    let corners = points.map(move |p| ((p - centre).dot(t1), (p - centre).dot(t2))).enumerate();
    // each corner's angle once (the same `atan2` of the same (u, v) the order needs: the walk
    // compares O(n²) pairs, and the angles were most of the hook's cost), on the stack for
    // the manifolds' few points, recomputed beyond that
    let mut angles = [0.0f32; CACHED_ANGLES];
    let cached = count <= CACHED_ANGLES;
    if cached {
        for (k, (u, v)) in corners.clone() {
            angles[k] = v.atan2(u);
        }
    }
    let angle = |c: &(usize, (f32, f32))| if cached { angles[c.0] } else { c.1 .1.atan2(c.1 .0) };
    // the stable sort's order: by angle, then by place
    let order =
        |a: &(usize, (f32, f32)), b: &(usize, (f32, f32))| angle(a).total_cmp(&angle(b)).then(a.0.cmp(&b.0));
    let (mut area, mut perimeter) = (0.0, 0.0);
    if let Some(first) = corners.clone().min_by(order) {
        let mut a = first;
        for _ in 0..count {
            let b = corners.clone().filter(|c| order(c, &a).is_gt()).min_by(order).unwrap_or(first);
            let ((ax, ay), (bx, by)) = (a.1, b.1);
            area += ax * by - bx * ay;
            perimeter += ((bx - ax).powi(2) + (by - ay).powi(2)).sqrt();
            a = b;
        }
    }
    let area = (area.abs() / 2.0)
        .max(perimeter / 2.0 * 2.0 * min_radius)
        .max(core::f32::consts::PI * min_radius * min_radius);
    (area / core::f32::consts::PI).sqrt()
}

/// A cuboid collider's centre, axes and half extents (world frame), if it is a cuboid.
fn cuboid(c: &Collider) -> Option<(Vector, [Vector; 3], Vector)> {
    let half = c.shape().as_cuboid()?.half_extents;
    let p = c.position();
    Some((p.translation, [p.rotation * Vector::X, p.rotation * Vector::Y, p.rotation * Vector::Z], half))
}

/// Half the extent of a cuboid's projection on `n`.
fn support(axes: &[Vector; 3], half: Vector, n: Vector) -> f32 {
    half.x * axes[0].dot(n).abs() + half.y * axes[1].dot(n).abs() + half.z * axes[2].dot(n).abs()
}

/// The conforming contact of cuboid `indenter` pressed into cuboid `foam`: of the indenter's
/// face normals that point into the foam (within 90° of `out`, rapier's normal out of the
/// indenter), the one along which the two boxes overlap least (the face through which the
/// indenter entered), and the boxes' separation along it (negative: overlap), m. `None` if
/// either collider is not a cuboid.
fn conforming_contact(foam: &Collider, indenter: &Collider, out: Vector) -> Option<(Vector, f32)> {
    let (cf, af, hf) = cuboid(foam)?;
    let (ci, ai, hi) = cuboid(indenter)?;
    let mut best: Option<(Vector, f32)> = None;
    for axis in ai {
        for n in [axis, -axis] {
            if n.dot(out) <= 0.0 {
                continue;
            }
            let sep = (cf - ci).dot(n) - support(&af, hf, n) - support(&ai, hi, n);
            if best.is_none_or(|(_, b)| sep > b) {
                best = Some((n, sep));
            }
        }
    }
    best
}

impl PhysicsHooks for FoamContacts {
    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        let colliders = ctx.colliders;
        let (Some(c1), Some(c2)) = (colliders.get(ctx.collider1), colliders.get(ctx.collider2)) else {
            return;
        };
        let (f1, f2) =
            (FoamMaterial::from_user_data(c1.user_data), FoamMaterial::from_user_data(c2.user_data));
        // the foam and the body pressing into it (two foam cubes: rigid, as before)
        let (foam, indenter, indenter_is_1) = match (f1, f2) {
            (Some(f), None) => (f, c2, false),
            (None, Some(f)) => (f, c1, true),
            _ => return,
        };
        let dt = self.dt.max(f32::MIN_POSITIVE);
        let Some(m) = ctx.rigid_mut() else { return };
        if m.solver_contacts.is_empty() {
            return;
        }
        let normal = *m.normal;
        let points = m.solver_contacts.iter().map(|c| (c.anchor1 + c.anchor2) * 0.5);
        let radius = patch_radius(points, normal, foam.min_radius);
        // the last step's normal force of this manifold
        let force: f32 = m.manifold.points.iter().map(|p| p.data.impulse.max(0.0)).sum::<f32>() / dt;
        let goal = (force / foam.stiffness(radius)).clamp(0.0, foam.max_depth);
        let mut depth = f32::from_bits(*m.user_data);
        if !depth.is_finite() {
            depth = 0.0;
        }
        depth += (goal - depth) * (dt / (foam.relaxation + dt));
        *m.user_data = depth.to_bits();
        // the pressed foam takes the indenter's shape: it pushes back along the indenter's face
        // normal, by the overlap along it (the manifold normal points from collider 1 to 2)
        let out = if indenter_is_1 { normal } else { -normal };
        let foam_collider = if indenter_is_1 { c2 } else { c1 };
        match conforming_contact(foam_collider, indenter, out) {
            Some((n, sep)) => {
                *m.normal = if indenter_is_1 { n } else { -n };
                for c in m.solver_contacts.iter_mut() {
                    c.dist = sep + depth;
                }
            }
            None => {
                for c in m.solver_contacts.iter_mut() {
                    c.dist += depth;
                }
            }
        }
    }
}

/// The indentation depth, m, the hook keeps for the contacts of collider `foam` with collider
/// `other` (0 without a contact or if `foam` is not foam).
pub fn indentation(world: &PhysicsWorld, foam: ColliderHandle, other: ColliderHandle) -> f64 {
    let Some(pair) = world.narrow_phase.contact_pair(foam, other) else { return 0.0 };
    pair.manifolds().iter().map(|m| f64::from(f32::from_bits(m.data.user_data))).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_material_round_trips_through_user_data() {
        let f = FoamParams::default();
        assert_eq!(FoamMaterial::from_user_data(f.user_data()), Some(f.material()));
        assert!(FoamMaterial::from_user_data(0).is_none());
        assert!(FoamParams { modulus: 0.0, ..f }.validate().unwrap_err().to_string().contains("modulus"));
        assert!(FoamParams { poisson: 0.5, ..f }.validate().is_err());
        // a 12 x 12 mm pad: about 450 N/m
        let k = f.material().stiffness(patch_radius(
            [
                Vector::ZERO,
                Vector::new(0.012, 0.0, 0.0),
                Vector::new(0.0, 0.012, 0.0),
                Vector::new(0.012, 0.012, 0.0),
            ]
            .into_iter(),
            Vector::Z,
            0.003,
        ));
        assert!((400.0..500.0).contains(&k), "{k}");
    }

    /// The patch radius as it was computed before (a sorted copy of the points per call).
    fn patch_radius_by_sorting(points: &[Vector], normal: Vector, min_radius: f32) -> f32 {
        let t1 = normal.any_orthonormal_vector();
        let t2 = normal.cross(t1);
        let n = points.len().max(1) as f32;
        let centre = points.iter().fold(Vector::ZERO, |s, p| s + *p) / n;
        let mut polygon: Vec<(f32, f32)> =
            points.iter().map(|p| ((*p - centre).dot(t1), (*p - centre).dot(t2))).collect();
        polygon.sort_by(|a, b| a.1.atan2(a.0).total_cmp(&b.1.atan2(b.0)));
        let (mut area, mut perimeter) = (0.0, 0.0);
        for (i, a) in polygon.iter().enumerate() {
            let b = polygon[(i + 1) % polygon.len()];
            area += a.0 * b.1 - b.0 * a.1;
            perimeter += ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        }
        let area = (area.abs() / 2.0)
            .max(perimeter / 2.0 * 2.0 * min_radius)
            .max(core::f32::consts::PI * min_radius * min_radius);
        (area / core::f32::consts::PI).sqrt()
    }

    /// The allocation-free walk gives the sorting version's radius to the bit: seeded random
    /// manifolds of 0 to 12 points on tilted planes, with repeated points (equal angles).
    #[test]
    fn the_patch_radius_walk_matches_the_sort_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
        for _ in 0..2000 {
            let normal =
                Vector::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 1.0).normalize();
            // beyond CACHED_ANGLES too: the angles recomputed
            let count = rng.random_range(0..=24);
            let mut points: Vec<Vector> = (0..count)
                .map(|_| {
                    Vector::new(
                        rng.random_range(-0.02..0.02),
                        rng.random_range(-0.02..0.02),
                        rng.random_range(-0.002..0.002),
                    )
                })
                .collect();
            if count > 2 && rng.random_bool(0.3) {
                points[count - 1] = points[0];
            }
            let min_radius = rng.random_range(0.001..0.005);
            let walk = patch_radius(points.iter().copied(), normal, min_radius);
            let sort = patch_radius_by_sorting(&points, normal, min_radius);
            assert_eq!(walk.to_bits(), sort.to_bits(), "{points:?}: {walk} vs {sort}");
        }
    }
}
