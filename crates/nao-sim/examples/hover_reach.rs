//! How far the open right hand reaches below its thumb in the kneeling bow, by the motion
//! plane's height (session 20, `grasp.descent`): after the dynamic World's kneeling bow (seed 3,
//! the cube at p_o), the thumb is moved as the World moves it (`dynamic/hand_path.rs`: straight
//! up from the bow's start `grasp.start_xy` on the 75 mm plane, then across at the new height;
//! the nominal model's oriented IK seeded with the last cycle's solution, the position-only IK
//! when the oriented one jumps more than `[arm] ik_step_max`) to thumb targets around where the
//! servo converges (right sole x 0.295-0.315, y −0.045..−0.025 m, `grasp_attempts` "servo ... at"),
//! and prints the hand's z·up, the lowest point of the open finger and thumb boxes and the thumb
//! minus it, for plane heights 70-150 mm.
//! `cargo run --release -p nao-sim --example hover_reach` (~3 s).
//!
//! Measured (session 20, main ab1a658): the arm reaches planes up to 115 mm on the grasp's branch
//! and none at 130 mm; but the higher the plane (nearer the shoulder), the further the hand
//! tilts: z·up 0.41-0.65 at 75 mm, 0.29-0.58 at 85, 0.03-0.42 at 100, −0.47-0.15 at 115. The
//! lowest hand point is 44-60 mm up at 75 mm, 47-65 at 85, 49-72 at 100, 41-73 at 115 (13-29 mm
//! below the thumb at 75 mm, 26-49 at 100): raising the plane 25 mm raises the fingers 4-13 mm,
//! and at the targets nearest the robot and furthest left they stay below the cube's top
//! (50 mm). No plane height clears the cube on this branch.
mod common;

use nalgebra::{Isometry3, Point3, Vector3};
use nao_control::robot::Robot;
use nao_geom::frames::{Point3 as GeomPoint, RightLeg};
use nao_sim::dynamic::hand::{hand_boxes, FINGERS_LINK, THUMB_LINK};
use nao_sim::model::RobotModel;

/// The lowest corner of the finger and thumb boxes at `q` (room z, m).
fn hand_low(m: &RobotModel, q: &[f64], torso: &Isometry3<f64>) -> f64 {
    let poses = m.forward(q);
    let mut low = f64::INFINITY;
    for link in [FINGERS_LINK, THUMB_LINK] {
        let (Ok(l), Some(boxes)) = (m.link(link), hand_boxes(link)) else { return f64::NAN };
        for b in boxes {
            for i in 0..8 {
                let sign = |k: usize| if i >> k & 1 == 1 { 1.0 } else { -1.0 };
                let c = Point3::new(sign(0) * b.half.x, sign(1) * b.half.y, sign(2) * b.half.z);
                low = low.min((torso * (poses[l] * (b.link_from_box * c))).z);
            }
        }
    }
    low
}

fn main() {
    let Some(w) = common::bowed::bowed() else { return };
    let torso = w.torso_in_room();
    let up = torso.rotation.inverse() * Vector3::z();
    let sole = w.sensed().torso_from_right_leg;
    let mut q0 = w.joint_angles().to_vec();
    let m = &w.model;
    let (Ok(g), Ok(tip), Ok(hand)) = (m.link("r_gripper"), m.link("r_thumb_tip"), m.joint("RHand")) else {
        return;
    };
    q0[hand] = 1.0; // open
    let ks = common::bowed::right_arm(m);
    let max_jump = nao_sim::dynamic::motion::dynamic_postures().arm.ik_step_max;
    let z_up = |q: &[f64]| (m.forward(q)[g].rotation * Vector3::z()).dot(&up);
    let thumb_z = |q: &[f64]| (torso * Point3::from(m.forward(q)[tip].translation.vector)).z;
    let at = |x: f64, y: f64, h: f64| {
        let p = sole * GeomPoint::<RightLeg>::new(x, y, h);
        Vector3::new(p.x(), p.y(), p.z())
    };
    // one cycle of the World's hand move: oriented unless it jumps
    let follow = |t: Vector3<f64>, q: &[f64]| -> Option<Vec<f64>> {
        let jump = |s: &[f64]| ks.iter().map(|&k| (s[k] - q[k]).abs()).fold(0.0, f64::max);
        match m.ik_right_thumb_oriented(t, Some(up), q) {
            Ok(s) if jump(&s) <= max_jump => Some(s),
            _ => m.ik_right_thumb(t, q).ok(),
        }
    };
    let path = |from: Vector3<f64>, to: Vector3<f64>, q: &mut Vec<f64>| -> bool {
        let n = ((to - from).norm() / 0.001).ceil().max(1.0) as usize; // 1 mm a cycle (0.1 m/s)
        for k in 1..=n {
            match follow(from + (to - from) * (k as f64 / n as f64), q) {
                Some(s) => *q = s,
                None => return false,
            }
        }
        true
    };
    let start = [0.335, -0.05];
    println!("plane mm | target (sole x, y mm) | z·up | thumb mm | hand low mm | thumb − low mm");
    for h in [0.070, 0.075, 0.085, 0.100, 0.115, 0.130, 0.150] {
        for (x, y) in [(0.305, -0.035), (0.295, -0.025), (0.315, -0.045), (0.295, -0.045), (0.315, -0.025)] {
            let mut q = q0.clone();
            let s0 = at(start[0], start[1], 0.075);
            let ok = follow(s0, &q).map(|s| q = s).is_some()
                && path(s0, at(start[0], start[1], h), &mut q)
                && path(at(start[0], start[1], h), at(x, y, h), &mut q);
            if !ok {
                println!("{:3.0} | ({:.0}, {:.0}) | unreachable", h * 1e3, x * 1e3, y * 1e3);
                continue;
            }
            let (tz, low) = (thumb_z(&q), hand_low(m, &q, &torso));
            println!(
                "{:3.0} | ({:.0}, {:.0}) | {:.2} | {:.0} | {:.0} | {:.0}",
                h * 1e3,
                x * 1e3,
                y * 1e3,
                z_up(&q),
                tz * 1e3,
                low * 1e3,
                (tz - low) * 1e3
            );
        }
    }
}
