//! The robot's support polygon and the margin of its centre of mass (issue 12, step 3).
//!
//! [`floor_contacts`] reads the contact points of the robot's colliders with anything that is
//! not the robot (the floor, a cube lying on it) from rapier's solver manifolds, keeping the
//! points that pushed in the last physics step (impulse > 0) through a contact normal within
//! 45° of the vertical. [`support_polygon`] is their convex hull on the floor (x, y), and
//! [`com_margin`] the signed distance of a point (the centre of mass's floor projection) to
//! the hull's boundary: positive inside, negative outside. The posture is one the robot can
//! hold (statically) when the margin is positive.

use nalgebra::{Point2, Point3, Vector3};
use rapier3d::prelude::*;

use super::{from_vec, to_iso, DynamicError, DynamicNao};

/// One contact point of a robot collider with the floor (or another non-robot collider).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorContact {
    /// The robot's collider.
    pub collider: ColliderHandle,
    /// The room point, m.
    pub point: Point3<f64>,
    /// The normal force of the last physics step, N (impulse / dt).
    pub force: f64,
}

/// The contact points of the robot's colliders with non-robot colliders whose normal is within
/// 45° of the vertical and that carried load in the last step.
pub fn floor_contacts(world: &PhysicsWorld, nao: &DynamicNao) -> Result<Vec<FloorContact>, DynamicError> {
    let robot = nao.bodies().colliders();
    let dt = world.integration_parameters.dt as f64;
    let mut out = Vec::new();
    for &c in robot {
        let pose = to_iso(world.colliders.get(c).ok_or(DynamicError::Removed("collider"))?.position());
        for pair in world.contact_pairs_with(c) {
            let first = pair.collider1 == c;
            let other = if first { pair.collider2 } else { pair.collider1 };
            if robot.contains(&other) {
                continue;
            }
            for m in pair.solver_manifolds() {
                let n: Vector3<f64> = from_vec(m.data.normal);
                if n.z.abs() < std::f64::consts::FRAC_1_SQRT_2 {
                    continue;
                }
                for p in &m.points {
                    if !(p.data.impulse > 0.0) {
                        continue;
                    }
                    let local = from_vec(if first { p.local_p1 } else { p.local_p2 });
                    out.push(FloorContact {
                        collider: c,
                        point: pose * Point3::from(local),
                        force: p.data.impulse as f64 / dt,
                    });
                }
            }
        }
    }
    Ok(out)
}

/// The convex hull (counter-clockwise, no repeated or collinear vertices) of `points`
/// (Andrew's monotone chain). Fewer than three distinct points give those points.
pub fn support_polygon(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut p: Vec<Point2<f64>> =
        points.iter().copied().filter(|q| q.x.is_finite() && q.y.is_finite()).collect();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup_by(|a, b| (a.coords - b.coords).norm() < 1e-9);
    if p.len() < 3 {
        return p;
    }
    let cross = |o: &Point2<f64>, a: &Point2<f64>, b: &Point2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Point2<f64>> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point2<f64>>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for q in iter {
            while hull.len() >= start + 2 && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], q) <= 1e-12 {
                hull.pop();
            }
            hull.push(*q);
        }
        hull.pop();
    }
    hull
}

/// The signed distance, m, of `p` to the boundary of the convex polygon `hull`
/// (counter-clockwise, as [`support_polygon`] gives): positive inside, negative outside.
/// A hull of fewer than three points has no inside: minus the distance to its nearest point
/// or segment (−∞ for none).
pub fn com_margin(hull: &[Point2<f64>], p: Point2<f64>) -> f64 {
    let seg = |a: &Point2<f64>, b: &Point2<f64>| {
        let ab = b - a;
        let t = if ab.norm_squared() > 0.0 {
            ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p - (a + ab * t)).norm()
    };
    match hull.len() {
        0 => f64::NEG_INFINITY,
        1 => -(p - hull[0]).norm(),
        2 => -seg(&hull[0], &hull[1]),
        n => {
            let mut inside = true;
            let mut d = f64::INFINITY;
            for k in 0..n {
                let (a, b) = (&hull[k], &hull[(k + 1) % n]);
                let ab = b - a;
                if ab.x * (p.y - a.y) - ab.y * (p.x - a.x) < 0.0 {
                    inside = false;
                }
                d = d.min(seg(a, b));
            }
            if inside {
                d
            } else {
                -d
            }
        }
    }
}

/// The support state of the robot after a cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// The contact points (room).
    pub contacts: Vec<FloorContact>,
    /// Their convex hull on the floor.
    pub polygon: Vec<Point2<f64>>,
    /// The centre of mass (room).
    pub com: Point3<f64>,
    /// [`com_margin`] of the centre of mass's floor projection, m.
    pub margin: f64,
}

impl Support {
    /// The total normal force of the contacts on the colliders in `colliders`, N.
    pub fn force_on(&self, colliders: &[ColliderHandle]) -> f64 {
        self.contacts.iter().filter(|c| colliders.contains(&c.collider)).map(|c| c.force).sum()
    }
}

/// The model link (index) of the body a robot collider is attached to.
pub fn collider_link(world: &PhysicsWorld, nao: &DynamicNao, collider: ColliderHandle) -> Option<usize> {
    let body = world.colliders.get(collider)?.parent()?;
    let b = nao.bodies().handles().iter().position(|h| *h == body)?;
    nao.bodies().body_links().get(b).copied()
}

/// The robot's [`Support`] now: contacts, polygon, centre of mass and its margin.
pub fn support(world: &PhysicsWorld, nao: &DynamicNao) -> Result<Support, DynamicError> {
    let contacts = floor_contacts(world, nao)?;
    let pts: Vec<Point2<f64>> = contacts.iter().map(|c| Point2::new(c.point.x, c.point.y)).collect();
    let polygon = support_polygon(&pts);
    let (com, _) = nao.center_of_mass(world)?;
    let margin = com_margin(&polygon, Point2::new(com.x, com.y));
    Ok(Support { contacts, polygon, com, margin })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_and_margin_of_two_feet_and_a_hand() {
        // two 0.157 × 0.088 m soles 0.1 m apart and a hand 0.2 m ahead of the left one
        let mut pts = Vec::new();
        for y0 in [0.012, -0.100] {
            for (x, y) in [(-0.047, 0.0), (0.110, 0.0), (-0.047, 0.088), (0.110, 0.088), (0.03, 0.04)] {
                pts.push(Point2::new(x, y0 + y));
            }
        }
        let feet = support_polygon(&pts);
        assert_eq!(feet.len(), 4, "{feet:?}");
        // the centre: 0.047 + … nearest edge is the front/back (0.0785) or the side (0.1)
        assert!((com_margin(&feet, Point2::new(0.0315, 0.0)) - 0.0785).abs() < 1e-9);
        // 1 cm beyond the toes: outside by 1 cm
        assert!((com_margin(&feet, Point2::new(0.12, 0.0)) + 0.01).abs() < 1e-9);
        pts.push(Point2::new(0.31, 0.06));
        let with_hand = support_polygon(&pts);
        assert_eq!(with_hand.len(), 5, "{with_hand:?}");
        let m = com_margin(&with_hand, Point2::new(0.12, 0.0));
        assert!(m > 0.0 && m < 0.1, "{m}");
        // counter-clockwise
        let area: f64 = (0..with_hand.len())
            .map(|k| {
                let (a, b) = (with_hand[k], with_hand[(k + 1) % with_hand.len()]);
                a.x * b.y - a.y * b.x
            })
            .sum();
        assert!(area > 0.0);
        // degenerate hulls
        assert_eq!(com_margin(&[], Point2::origin()), f64::NEG_INFINITY);
        assert!((com_margin(&[Point2::new(1.0, 0.0)], Point2::origin()) + 1.0).abs() < 1e-12);
        let line = support_polygon(&[Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.5, 0.0)]);
        assert_eq!(line.len(), 2);
        assert!((com_margin(&line, Point2::new(0.5, 0.2)) + 0.2).abs() < 1e-12);
    }
}
