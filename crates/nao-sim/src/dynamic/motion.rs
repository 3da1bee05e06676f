//! Keyframe motions the dynamic robot can hold (issue 12, step 3): bowing down to the floor
//! supported by the left arm (§5.4), sitting up to look at the hand (§5.5) and standing up
//! (§5.6), from the standing posture.
//!
//! The end postures are `assets/postures_dynamic.toml` (`[standing]`, `[bowed]`, `[sitting]`,
//! read with [`Postures`]); the intermediate keyframes are in this module
//! ([`KEYFRAMES`]), each a set of joint angles over the standing posture. A [`Motion`] is a
//! list of (duration, angles) keyframes interpolated with a smoothstep from the previous
//! keyframe; [`Motion::targets`] gives the joint targets at a time, which the motors then
//! rate-limit. The postures were designed with forward kinematics ([`torso_from_nao`],
//! [`fk_center_of_mass`], [`lowest_point`]: `examples/bow_design.rs`) and checked in the
//! dynamics (`tests/dynamic_motions.rs`, with [`super::support`]).
//!
//! Measured (default [`super::DynamicParams`], full stiffness):
//! - **The bow's geometry** (FK, soles flat): the straight left arm reaches the floor only when
//!   the torso's z axis is within ~0.16 rad of the floor (a grid over hips, knees, ankles and
//!   the left shoulder, `bow_design search`), and then the centre of mass is ≥ 5.6 cm beyond
//!   the toes. So the bowed posture leans 1.41 rad (z axis 0.16 rad from the floor; eq. 3.16's
//!   divisor sin 0.16 = 0.16) and the robot must tip onto its hand: during the bow the CoM is
//!   outside the support for 0.67 s, 4.5 cm at worst, before the hand lands.
//! - **The hold** (5 s): margin 3.5 cm (2.8 cm without the right fingers, which touch with
//!   0.7 N), the left arm carries 33 of 49 N, the torso creeps 1.7 mm.
//! - **Sitting and standing from the squat**: margin ≥ 4.2 cm every cycle, 20 cycles in a row,
//!   0.2 mm drift.
//! - **Sitting up from the bow fails**: the arm at its full reach cannot push — the hand
//!   leaves the floor as soon as the torso rises, the CoM still beyond the toes, and the robot
//!   falls on its face (the ignored test `bow_hold_sit_up_stand_up`; a random search over two
//!   sit-up keyframes, 41 tries, found none that works). A kneeling bow is the likely way out.
//! - **The kneeling bow** ([`kneel_down`], 9 s; keyframes `crouch`, `kn_tip`, `kn_lean`,
//!   `kn_knees`, `kneeling_bowed`): the squat, leaning over the toes onto both hands (the CoM
//!   beyond the toes, 7 cm at worst), the ankles stretched to 0.9 rad so the heels rise and
//!   the shins drop onto the floor (the LTibia/RTibia capsules collide with it and carry the
//!   load; the feet end toes-down behind, unloaded), the right arm raised off the floor.
//!   51 cycles with the CoM outside the support in all, 8.7 cm at worst as the shins land.
//!   Held 5 s: margin ≥ 2.8 cm (shins 35.5 N, left arm 12.3 N of 49.4 N, the right hand and
//!   the feet off the floor), creep 0.7 mm. By FK from the measured torso pose and joint
//!   angles (the room frame = the Nao frame standing before the bow, where p_o was
//!   measured): the torso's z axis is 0.48 rad from the floor (0.16 for the flat bow), p_o,
//!   the right thumb and its target 75 mm above p_o are in the bottom camera's view (pixels
//!   ≈ (129, 167), (223, 50), (167, 176) of 320 × 240), the thumb reaches all 9 motion-plane
//!   points ±3 cm around p_o.
//! - **Sitting up and standing up from the kneeling bow fail** ([`kneel_sit_up_stand_up`],
//!   the ignored test `kneeling_bow_sit_up_stand_up`): opening the hips (3 N·m each) does not
//!   raise the torso — the thighs turn over the knees instead, the body slides 5–8 cm forward
//!   on the shins, the torso stays 0.9–1.0 rad from the vertical (five variants of knees,
//!   hips, arms, timing tried with `examples/kneel_design.rs`). Getting back onto the feet
//!   with the hands on the floor works (`kn_unkneel`), but there the CoM stays at the toes with
//!   the torso tilted 1.45 rad: pushing with the arms (shoulders to 2.0 rad, 1.5 N·m) moves
//!   it < 1 cm, and standing up the robot falls on its face. One knee up first (§5.6's right
//!   leg: `kn_rfoot`, then `kn_feet`) plants both feet with the hands still down (margin
//!   ≥ 2.2 cm) but ends the same: the CoM 3 cm beyond the toes (x 0.157 m), the torso tilted
//!   1.31 rad, and unbending to the squat pushes the body onto the hands and the face. Not
//!   tried: moving the hands back towards the feet, a slower ramp of the hips.
//! - **The kneeling bow's displacement** (`bow_slip 50 kneel`, the torso's floor frame since
//!   the soles point backwards): σ (4.2, 6.7) mm, x −214..−196 mm, y −7.8..+18.2 mm, mean
//!   (−205.6, +4.8) mm (the torso moves ~0.2 m forward: a constant the controller's frame
//!   would absorb); worst hold margin 2.75 cm.
//! - **The bow's displacement of the Nao frame** (`examples/bow_slip.rs`, 50 bows with
//!   seeded ±0.01 rad starting joints and ±2 % timing): e = p_down − p_up has mean
//!   (+5.2, +4.9) mm and σ (1.5, 5.8) mm, against the thesis's σ (7.7, 31.2) mm (Fig. 5.3).

use std::collections::BTreeMap;
use std::sync::OnceLock;

use nalgebra::{Isometry3, Point3, Translation3, Vector3};

use crate::model::{RobotModel, ShapeKind};
use crate::world::motions::Postures;

/// The dynamic robot's postures file.
pub const POSTURES_DYNAMIC_TOML: &str = include_str!("../../../../assets/postures_dynamic.toml");

/// The postures of `assets/postures_dynamic.toml`.
pub fn postures() -> &'static Postures {
    static P: OnceLock<Postures> = OnceLock::new();
    // compiled in and checked by a unit test
    P.get_or_init(|| Postures::from_toml(POSTURES_DYNAMIC_TOML).unwrap_or_default())
}

/// Intermediate keyframes: name and the joints that differ from `[standing]` (rad).
pub const KEYFRAMES: &[(&str, &[(&str, f64)])] = &[
    // a deep squat, torso upright over the feet, arms forward for balance
    (
        "crouch",
        &[
            ("LHipPitch", -1.05),
            ("RHipPitch", -1.05),
            ("LKneePitch", 2.05),
            ("RKneePitch", 2.05),
            ("LAnklePitch", -1.0),
            ("RAnklePitch", -1.0),
            ("LShoulderPitch", 0.9),
            ("RShoulderPitch", 0.9),
        ],
    ),
    // the deepest squat with the hips at their limit: the torso leans 0.66 rad and the centre
    // of mass is 1 cm inside the toes (FK); the left arm hangs towards the floor. Between it
    // and the bow, unbending the knees tips the robot onto its left hand.
    (
        "deep",
        &[
            ("LHipPitch", -1.53),
            ("RHipPitch", -1.53),
            ("LKneePitch", 2.05),
            ("RKneePitch", 2.05),
            ("LAnklePitch", -1.18),
            ("RAnklePitch", -1.18),
            ("LShoulderPitch", 0.7),
            ("LShoulderRoll", -0.2),
            ("LElbowRoll", -0.05),
            ("RShoulderPitch", 0.3),
            ("RShoulderRoll", -0.25),
            ("HeadPitch", -0.3),
        ],
    ),
    // the kneeling bow (§5.4 "down to the floor"): from the squat, leaning over the toes
    (
        "kn_tip",
        &[
            ("LHipPitch", -0.6),
            ("RHipPitch", -0.6),
            ("LKneePitch", 1.6),
            ("RKneePitch", 1.6),
            ("LAnklePitch", -1.18),
            ("RAnklePitch", -1.18),
            ("LShoulderPitch", 0.9),
            ("RShoulderPitch", 0.9),
        ],
    ),
    // tipping over the toes onto both hands (the CoM leaves the feet for ~0.3 s)
    (
        "kn_lean",
        &[
            ("LHipPitch", -1.3),
            ("RHipPitch", -1.3),
            ("LKneePitch", 1.5),
            ("RKneePitch", 1.5),
            ("LAnklePitch", -1.18),
            ("RAnklePitch", -1.18),
            ("LShoulderPitch", 0.3),
            ("RShoulderPitch", 0.3),
        ],
    ),
    // the ankles stretched to their limit lift the heels and lower the knees: the shins
    // (LTibia, RTibia colliders) land on the floor, the hands in front
    (
        "kn_knees",
        &[
            ("LHipPitch", -1.3),
            ("RHipPitch", -1.3),
            ("LKneePitch", 2.0),
            ("RKneePitch", 2.0),
            ("LAnklePitch", 0.9),
            ("RAnklePitch", 0.9),
            ("LShoulderPitch", 0.3),
            ("RShoulderPitch", 0.3),
        ],
    ),
    // the kneeling bow: on the shins and the left hand, the right arm raised off the floor
    (
        "kneeling_bowed",
        &[
            ("LHipPitch", -1.3),
            ("RHipPitch", -1.3),
            ("LKneePitch", 2.0),
            ("RKneePitch", 2.0),
            ("LAnklePitch", 0.9),
            ("RAnklePitch", 0.9),
            ("LShoulderPitch", 0.3),
            ("RShoulderPitch", 0.2),
            ("RShoulderRoll", -0.25),
            ("RElbowYaw", 1.5),
            ("RElbowRoll", 0.6),
            ("HeadPitch", -0.3),
            ("HeadYaw", -0.3),
        ],
    ),
    // sitting up on the knees (fails to raise the torso, see the module doc)
    (
        "kneeling_sit",
        &[
            ("LHipPitch", -0.5),
            ("RHipPitch", -0.5),
            ("LKneePitch", 2.0),
            ("RKneePitch", 2.0),
            ("LAnklePitch", 0.9),
            ("RAnklePitch", 0.9),
            ("LShoulderPitch", 0.9),
            ("RShoulderPitch", 0.6),
            ("RShoulderRoll", -0.05),
            ("RElbowYaw", 1.5),
            ("RElbowRoll", 0.9),
            ("HeadPitch", -0.3),
            ("HeadYaw", -0.35),
        ],
    ),
    // back on the feet, hands on the floor (the reverse of kn_lean)
    (
        "kn_unkneel",
        &[
            ("LHipPitch", -1.3),
            ("RHipPitch", -1.3),
            ("LKneePitch", 1.5),
            ("RKneePitch", 1.5),
            ("LAnklePitch", -1.18),
            ("RAnklePitch", -1.18),
            ("LShoulderPitch", 0.3),
            ("RShoulderPitch", 0.3),
        ],
    ),
    // one knee up (§5.6, the right leg first): the right foot planted under the hip, the left
    // shin and the left hand still on the floor
    (
        "kn_rfoot",
        &[
            ("LHipPitch", -1.3),
            ("RHipPitch", -1.53),
            ("LKneePitch", 2.0),
            ("RKneePitch", 2.1),
            ("LAnklePitch", 0.9),
            ("RAnklePitch", -1.0),
            ("LShoulderPitch", 0.3),
            ("RShoulderPitch", 0.3),
            ("RShoulderRoll", -0.25),
            ("RElbowYaw", 1.5),
            ("RElbowRoll", 0.6),
            ("HeadPitch", -0.3),
            ("HeadYaw", -0.3),
        ],
    ),
    // then the left foot: squatting on both feet, both hands on the floor
    (
        "kn_feet",
        &[
            ("LHipPitch", -1.53),
            ("RHipPitch", -1.53),
            ("LKneePitch", 2.1),
            ("RKneePitch", 2.1),
            ("LAnklePitch", -1.0),
            ("RAnklePitch", -1.0),
            ("LShoulderPitch", 0.3),
            ("RShoulderPitch", 0.3),
            ("RShoulderRoll", -0.25),
            ("RElbowYaw", 1.5),
            ("RElbowRoll", 0.6),
            ("HeadPitch", -0.3),
            ("HeadYaw", -0.3),
        ],
    ),
];

/// A named keyframe's angles for `model`: `[standing]` overridden by the keyframe's joints, or
/// one of the file's three postures by its name.
pub fn keyframe(model: &RobotModel, name: &str) -> Option<Vec<f64>> {
    let p = postures();
    let file = match name {
        "standing" => Some(&p.standing),
        "bowed" => Some(&p.bowed),
        "sitting" => Some(&p.sitting),
        _ => None,
    };
    if let Some(f) = file {
        return Some(Postures::angles(model, f));
    }
    let (_, joints) = KEYFRAMES.iter().find(|(n, _)| *n == name)?;
    let mut m: BTreeMap<String, f64> = p.standing.clone();
    for (j, v) in joints.iter() {
        m.insert((*j).to_string(), *v);
    }
    Some(Postures::angles(model, &m))
}

/// A keyframe motion: from the targets it starts at, each keyframe reached after its duration
/// (s), interpolated with a smoothstep.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    start: Vec<f64>,
    frames: Vec<(f64, Vec<f64>)>,
}

impl Motion {
    /// A motion from `start` through `frames` (duration s, angles).
    pub fn new(start: Vec<f64>, frames: Vec<(f64, Vec<f64>)>) -> Self {
        Self { start, frames }
    }

    /// A motion from `start` through named keyframes ([`keyframe`]); `None` names an unknown
    /// keyframe.
    pub fn named(model: &RobotModel, start: Vec<f64>, frames: &[(f64, &str)]) -> Option<Self> {
        let frames =
            frames.iter().map(|(d, n)| keyframe(model, n).map(|q| (*d, q))).collect::<Option<Vec<_>>>()?;
        Some(Self::new(start, frames))
    }

    /// The total duration, s.
    pub fn duration(&self) -> f64 {
        self.frames.iter().map(|(d, _)| d).sum()
    }

    /// The last keyframe's angles (the start for an empty motion).
    pub fn end(&self) -> &[f64] {
        self.frames.last().map(|(_, q)| q.as_slice()).unwrap_or(&self.start)
    }

    /// The joint targets at time `t` (s from the start; clamped to the motion).
    pub fn targets(&self, t: f64) -> Vec<f64> {
        let mut from = &self.start;
        let mut t0 = 0.0;
        for (d, q) in &self.frames {
            if t < t0 + d {
                let s = ((t - t0) / d).clamp(0.0, 1.0);
                let s = s * s * (3.0 - 2.0 * s);
                return from.iter().zip(q).map(|(a, b)| a + (b - a) * s).collect();
            }
            t0 += d;
            from = q;
        }
        self.end().to_vec()
    }
}

/// The Nao frame (on the floor midway between the soles, x forward, z up) in the torso frame
/// (torso-from-Nao),
/// by forward kinematics, assuming both soles flat on the floor: the soles' midpoint with the
/// right sole's orientation.
pub fn torso_from_nao(model: &RobotModel, q: &[f64]) -> Isometry3<f64> {
    let poses = model.forward(q);
    let (r, l) = (model.link("r_sole"), model.link("l_sole"));
    match (r, l) {
        (Ok(r), Ok(l)) => {
            let mid = (poses[r].translation.vector + poses[l].translation.vector) / 2.0;
            Isometry3::from_parts(Translation3::from(mid), poses[r].rotation)
        }
        _ => Isometry3::identity(),
    }
}

/// The whole body's centre of mass in the torso frame by forward kinematics, m, and the mass.
pub fn fk_center_of_mass(model: &RobotModel, q: &[f64]) -> (Point3<f64>, f64) {
    let poses = model.forward(q);
    let mut sum = Vector3::zeros();
    let mut mass = 0.0;
    for (link, pose) in model.links().iter().zip(&poses) {
        sum += (pose * link.link_from_inertial).translation.vector * link.mass;
        mass += link.mass;
    }
    (Point3::from(sum / mass.max(1e-12)), mass)
}

/// The lowest point (smallest z in `frame_from_torso`'s frame) of the collision shapes of the
/// links named, by forward kinematics: box corners, cylinder ends less the radius, sphere
/// bottoms. `None` when no link has a shape.
pub fn lowest_point(
    model: &RobotModel,
    q: &[f64],
    frame_from_torso: &Isometry3<f64>,
    links: &[&str],
) -> Option<Point3<f64>> {
    let poses = model.forward(q);
    let mut best: Option<Point3<f64>> = None;
    let mut keep = |p: Point3<f64>| {
        if best.is_none_or(|b| p.z < b.z) {
            best = Some(p);
        }
    };
    for name in links {
        let Ok(l) = model.link(name) else { continue };
        for s in &model.links()[l].shapes {
            let f = frame_from_torso * poses[l] * s.link_from_shape;
            match s.kind {
                ShapeKind::Box(h) => {
                    for k in 0..8 {
                        let c = Vector3::new(
                            if k & 1 == 0 { -h.x } else { h.x },
                            if k & 2 == 0 { -h.y } else { h.y },
                            if k & 4 == 0 { -h.z } else { h.z },
                        );
                        keep(f * Point3::from(c));
                    }
                }
                ShapeKind::Cylinder(r, hl) => {
                    // the capsule the dynamics uses: half length hl − r, radius r
                    let a = (hl - r).max(0.0);
                    for e in [-a, a] {
                        let p = f * Point3::new(0.0, 0.0, e);
                        keep(Point3::new(p.x, p.y, p.z - r));
                    }
                }
                ShapeKind::Sphere(r) => {
                    let p = f * Point3::origin();
                    keep(Point3::new(p.x, p.y, p.z - r));
                }
            }
        }
    }
    best
}

/// The left arm's links (the hand and forearm touch the floor in the bowed posture).
pub const LEFT_ARM_LINKS: &[&str] = &["LShoulder", "LBicep", "LElbow", "LForeArm", "l_wrist", "l_gripper"];

/// The cube's position p_o in the Nao frame (midway between the soles, 0.35 m ahead), m.
pub const P_O: [f64; 2] = [0.35, -0.06];

/// The height of the motion plane above the floor (§5.5), m.
pub const MOTION_PLANE: f64 = 0.075;

/// What forward kinematics says of a bowed posture, in the Nao frame (soles flat on the floor).
#[derive(Clone, Debug, PartialEq)]
pub struct BowedReport {
    /// The centre of mass, m.
    pub com: Point3<f64>,
    /// Its margin in the soles' hull, m (negative: outside).
    pub feet_margin: f64,
    /// The left arm's lowest point, m (z < 0: pressed into the floor).
    pub left_hand: Point3<f64>,
    /// The centre of mass's margin in the hull of the soles and the left arm's lowest point, m.
    pub supported_margin: f64,
    /// The angle between the torso's z axis and the floor plane, rad (eq. 3.16 solves the
    /// motion plane for the torso's z: degenerate near 0).
    pub torso_z_to_floor: f64,
    /// The bottom camera's pixel of p_o on the floor (None: out of view).
    pub po_pixel: Option<(f64, f64)>,
    /// The bottom camera's pixel of the right thumb tip (None: out of view).
    pub thumb_pixel: Option<(f64, f64)>,
    /// The bottom camera's pixel of the thumb's target above p_o (None: out of view).
    pub target_pixel: Option<(f64, f64)>,
    /// Motion-plane points around p_o (±3 cm grid, 9 points) the right thumb reaches (IK).
    pub reached: usize,
    /// The right shoulder's distance from p_o + 75 mm, m.
    pub shoulder_to_target: f64,
}

/// The soles' outline corners (x, y) in the Nao frame for a posture, by forward kinematics.
pub fn sole_corners(model: &RobotModel, q: &[f64]) -> Vec<nalgebra::Point2<f64>> {
    let t = torso_from_nao(model, q).inverse();
    let poses = model.forward(q);
    let [(x0, x1), (y0, y1)] = super::body::LEFT_SOLE_OUTLINE;
    let mut out = Vec::new();
    for (side, name) in ["l_sole", "r_sole"].iter().enumerate() {
        let Ok(l) = model.link(name) else { continue };
        let (y0, y1) = if side == 0 { (y0, y1) } else { (-y1, -y0) };
        for (x, y) in [(x0, y0), (x0, y1), (x1, y0), (x1, y1)] {
            let p = t * poses[l] * Point3::new(x, y, 0.0);
            out.push(nalgebra::Point2::new(p.x, p.y));
        }
    }
    out
}

/// Forward-kinematics checks of a bowed posture `q` ([`BowedReport`]).
pub fn bowed_report(model: &RobotModel, q: &[f64]) -> BowedReport {
    bowed_report_in(model, q, &torso_from_nao(model, q))
}

/// [`bowed_report`] in a given floor frame `t` (torso-from-frame, the floor z = 0, p_o =
/// [`P_O`] in it): for the kneeling bow, whose soles are not flat, the room frame with the
/// torso's pose measured in the dynamics (the robot inserted at the room's origin, so the
/// room frame is the Nao frame standing before the bow, where the controller measured p_o).
pub fn bowed_report_in(model: &RobotModel, q: &[f64], t: &Isometry3<f64>) -> BowedReport {
    use super::support::{com_margin, support_polygon};
    use nalgebra::Point2;
    let t = *t;
    let nao = t.inverse();
    let poses = model.forward(q);
    let (com_t, _) = fk_center_of_mass(model, q);
    let com = nao * com_t;
    let feet = sole_corners(model, q);
    let c2 = Point2::new(com.x, com.y);
    let feet_margin = com_margin(&support_polygon(&feet), c2);
    let left_hand = lowest_point(model, q, &nao, LEFT_ARM_LINKS).unwrap_or(Point3::new(0.0, 0.0, 1.0));
    let mut pts = feet.clone();
    if left_hand.z < 0.005 {
        pts.push(Point2::new(left_hand.x, left_hand.y));
    }
    let supported_margin = com_margin(&support_polygon(&pts), c2);
    let tz = nao.rotation * Vector3::z();
    let torso_z_to_floor = tz.z.clamp(-1.0, 1.0).asin();
    let cam = nao_geom::camera::BOTTOM_CAMERA_V33;
    let project = |p_torso: Point3<f64>| -> Option<(f64, f64)> {
        let l = model.link("CameraBottom_frame").ok()?;
        let c = poses[l].inverse() * p_torso;
        let optical = nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-c.y, -c.z, c.x);
        let px = cam.project_in_domain(&optical).ok()?;
        cam.contains(px).then_some((px.x, px.y))
    };
    let po = Point3::new(P_O[0], P_O[1], 0.0);
    let po_pixel = project(t * po);
    let thumb_pixel =
        model.link("r_thumb_tip").ok().and_then(|l| project(Point3::from(poses[l].translation.vector)));
    let target = Point3::new(P_O[0], P_O[1], MOTION_PLANE);
    let target_pixel = project(t * target);
    let mut reached = 0;
    for dx in [-0.03, 0.0, 0.03] {
        for dy in [-0.03, 0.0, 0.03] {
            let p = t * Point3::new(P_O[0] + dx, P_O[1] + dy, MOTION_PLANE);
            if model.ik_right_thumb(p.coords, q).is_ok() {
                reached += 1;
            }
        }
    }
    let shoulder = model
        .link("RBicep")
        .map(|l| (Point3::from(poses[l].translation.vector) - t * target).norm())
        .unwrap_or(f64::NAN);
    BowedReport {
        com,
        feet_margin,
        left_hand,
        supported_margin,
        torso_z_to_floor,
        po_pixel,
        thumb_pixel,
        target_pixel,
        reached,
        shoulder_to_target: shoulder,
    }
}

/// The bow (§5.4) from `start`: a squat with the torso upright, the deepest squat, then the
/// bowed posture, the left hand reaching the floor (4 s).
pub fn bow_down(model: &RobotModel, start: Vec<f64>) -> Motion {
    Motion::named(model, start, &[(1.5, "crouch"), (1.0, "deep"), (1.5, "bowed")])
        .unwrap_or_else(|| Motion::new(vec![], vec![]))
}

/// The kneeling bow (§5.4) from `start` (standing): the squat, leaning over the toes onto both
/// hands, the ankles stretched so the shins land on the floor, then the right arm raised: the
/// robot on its shins and left hand (9 s).
pub fn kneel_down(model: &RobotModel, start: Vec<f64>) -> Motion {
    Motion::named(
        model,
        start,
        &[
            (1.5, "crouch"),
            (1.0, "kn_tip"),
            (1.0, "kn_tip"),
            (1.0, "kn_lean"),
            (1.5, "kn_lean"),
            (1.5, "kn_knees"),
            (1.5, "kn_knees"),
            (1.0, "kneeling_bowed"),
        ],
    )
    .unwrap_or_else(|| Motion::new(vec![], vec![]))
}

/// Sitting up on the knees and standing up from the kneeling bow (§5.5–5.6), as tried: the
/// torso raised over the knees, back to the bow, the right foot planted (one knee up), the left,
/// the deepest squat, the squat, standing (17 s). Known to fail (see the module doc).
pub fn kneel_sit_up_stand_up(model: &RobotModel, start: Vec<f64>) -> Motion {
    Motion::named(
        model,
        start,
        &[
            (1.5, "kneeling_sit"),
            (1.0, "kneeling_sit"),
            (1.5, "kneeling_bowed"),
            (1.5, "kn_rfoot"),
            (1.0, "kn_rfoot"),
            (1.5, "kn_feet"),
            (1.0, "kn_feet"),
            (1.5, "deep"),
            (1.5, "crouch"),
            (2.0, "standing"),
            (1.0, "standing"),
        ],
    )
    .unwrap_or_else(|| Motion::new(vec![], vec![]))
}

/// Sitting up (§5.5) from `start`: bending the knees to the deep squat (the centre of mass back
/// over the feet), the squat, then the sitting posture, hand in view (3.5 s).
pub fn sit_up(model: &RobotModel, start: Vec<f64>) -> Motion {
    Motion::named(model, start, &[(1.5, "deep"), (1.0, "crouch"), (1.0, "sitting")])
        .unwrap_or_else(|| Motion::new(vec![], vec![]))
}

/// Standing up (§5.6) from `start`: the squat, then standing (3 s).
pub fn stand_up(model: &RobotModel, start: Vec<f64>) -> Motion {
    Motion::named(model, start, &[(1.0, "crouch"), (2.0, "standing")])
        .unwrap_or_else(|| Motion::new(vec![], vec![]))
}

/// Plays `motion` on the robot (one [`Motion::targets`] per 10 ms cycle, then `hold` s more
/// at its end), calling `each` with the time and the [`super::support::Support`] after every
/// cycle.
pub fn play(
    world: &mut rapier3d::prelude::PhysicsWorld,
    nao: &mut super::DynamicNao,
    motion: &Motion,
    hold: f64,
    mut each: impl FnMut(f64, &super::support::Support),
) -> Result<(), super::DynamicError> {
    let dt = nao.params().cycle;
    let n = ((motion.duration() + hold) / dt).round() as usize;
    for k in 1..=n {
        let t = k as f64 * dt;
        nao.set_targets(&motion.targets(t))?;
        nao.cycle(world)?;
        let s = super::support::support(world, nao)?;
        each(t, &s);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_postures_file_parses_and_names_real_joints() {
        let p = Postures::from_toml(POSTURES_DYNAMIC_TOML).unwrap();
        let m = RobotModel::nao_v33();
        for table in [&p.standing, &p.bowed, &p.sitting] {
            assert!(!table.is_empty());
            for (name, v) in table {
                let (lo, hi) = m.limits(name).unwrap();
                assert!(*v >= lo - 1e-9 && *v <= hi + 1e-9, "{name} = {v} outside {lo}..{hi}");
            }
        }
        for (name, joints) in KEYFRAMES {
            for (j, v) in joints.iter() {
                let (lo, hi) = m.limits(j).unwrap();
                assert!(*v >= lo - 1e-9 && *v <= hi + 1e-9, "{name}: {j} = {v} outside {lo}..{hi}");
            }
            assert!(keyframe(&m, name).is_some());
        }
    }

    #[test]
    fn motion_interpolates_smoothly_between_keyframes() {
        let m = Motion::new(vec![0.0], vec![(1.0, vec![1.0]), (2.0, vec![-1.0])]);
        assert_eq!(m.duration(), 3.0);
        assert_eq!(m.targets(0.0), vec![0.0]);
        assert!((m.targets(0.5)[0] - 0.5).abs() < 1e-12);
        assert!((m.targets(1.0)[0] - 1.0).abs() < 1e-12);
        assert!((m.targets(2.0)[0] - 0.0).abs() < 1e-12);
        assert_eq!(m.targets(10.0), vec![-1.0]);
    }
}
