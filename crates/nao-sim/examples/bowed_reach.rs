//! How level the kneeling robot's right hand can be on the motion plane (issue 12): after the
//! dynamic World's kneeling bow (seed 3, the cube at p_o), for thumb targets on the motion
//! plane (75 mm, §5.5) around p_o, the nominal model's oriented IK
//! (`RobotModel::ik_right_thumb_oriented`, the hand's z towards up) from the bowed arm and the
//! best hand z·up over 243 seeds of the five arm joints, with that solution's RElbowRoll
//! (its stop is 1.5446 rad) and the lowest point of the open finger boxes.
//! `cargo run --release -p nao-sim --example bowed_reach` (~20 s).
//!
//! `PATH_FROM=dx,dy` (cm from p_o): the most level solution there, then the IK seeded by the
//! previous solution (as the World's hand moves) along straight lines to points around the
//! cube, printing the hand's z·up and the finger tips' height at each.
//!
//! Measured (`dx, dy` from p_o in the Nao frame, the bowed arm of main 5ae2361): 8 cm behind p_o
//! (the servo's start, `grasp.start_xy`) the best z·up is 0.18 (the hand 80° from level) and from
//! the bowed arm −0.44; at p_o 0.80 (−0.28 from the bowed arm), 2 cm beyond it 0.95, 3 cm to its
//! left 0.99, 6 cm to its left 1.00 even 8 cm behind it; to its right and behind it −0.20 to
//! 0.04. Every best solution has RElbowRoll at 1.06–1.54 (the elbow bent to its stop: the plane
//! lies close under the shoulder). Behind and to the right of the cube the open fingers of the
//! best solution reach down to 16–24 mm, below the cube's top (50 mm); to its left and beyond
//! it they stay at 87–117 mm. `PATH_FROM=-2,6`: from the level hand there (z·up 1.00) the
//! seeded IK reaches the thumb's place 3 cm behind the cube with z·up 0.56 (fingers 73 mm
//! up), but 3 cm behind and 3 cm right of it the branch flips (z·up −0.32, fingers 15 mm) and
//! stays flipped on the way back.
mod common;

use nalgebra::{Point3, Vector3};
use nao_sim::dynamic::hand::FINGER_LENGTH;
use nao_sim::dynamic::motion::{MOTION_PLANE, P_O};

fn main() {
    let Some(w) = common::bowed::bowed() else { return };
    let torso = w.torso_in_room();
    let up = torso.rotation.inverse() * Vector3::z();
    let q0 = w.joint_angles().to_vec();
    let m = &w.model;
    let (Ok(g), Ok(_), Ok(elbow)) = (m.link("r_gripper"), m.link("r_fingers"), m.joint("RElbowRoll")) else {
        return;
    };
    let ks = common::bowed::right_arm(m);
    let z_up = |q: &[f64]| (m.forward(q)[g].rotation * Vector3::z()).dot(&up);
    let finger_low = |q: &[f64]| common::bowed::finger_low(m, q, &torso, &[FINGER_LENGTH]);
    let best_at = |t: Vector3<f64>| -> Option<(f64, Vec<f64>)> {
        let mut best: Option<(f64, Vec<f64>)> = None;
        for a in [-0.6, 0.0, 0.8] {
            for b in [-0.8, -0.2, 0.2] {
                for c in [-1.0, 0.0, 1.2] {
                    for d in [0.3, 0.9, 1.4] {
                        for e in [-1.2, 0.0, 1.2] {
                            let mut q = q0.clone();
                            for (k, v) in ks.iter().zip([a, b, c, d, e]) {
                                q[*k] = v;
                            }
                            if let Ok(s) = m.ik_right_thumb_oriented(t, Some(up), &q) {
                                let zu = z_up(&s);
                                if best.as_ref().is_none_or(|(b, _)| zu > *b) {
                                    best = Some((zu, s));
                                }
                            }
                        }
                    }
                }
            }
        }
        best
    };
    let on_plane =
        |dx: f64, dy: f64, h: f64| (torso.inverse() * Point3::new(P_O[0] + dx, P_O[1] + dy, h)).coords;
    if let Ok(spec) = std::env::var("PATH_FROM") {
        // `PATH_FROM=dx,dy` (cm from p_o): the most level solution there, then the oriented IK
        // seeded by the previous cycle's solution (as the World's hand moves) along straight
        // lines to p_o - 3 cm (the thumb near the cube's near face) and around it
        let v: Vec<f64> = spec.split(',').filter_map(|x| x.parse().ok()).collect();
        let (sx, sy) = (v[0] / 100.0, v[1] / 100.0);
        let Some((zu, mut q)) = best_at(on_plane(sx, sy, MOTION_PLANE)) else { return };
        let arm: Vec<String> = ks.iter().map(|k| format!("{:.3}", q[*k])).collect();
        println!("start ({sx}, {sy}): best z·up {zu:.2}, arm {}", arm.join(" "));
        let hi = on_plane(sx, sy, MOTION_PLANE + 0.04);
        if let Ok(s) = m.ik_right_thumb_oriented(hi, Some(up), &q) {
            let arm: Vec<String> = ks.iter().map(|k| format!("{:.3}", s[*k])).collect();
            println!("  4 cm above it: z·up {:.2}, arm {}", z_up(&s), arm.join(" "));
        }
        for (ex, ey) in [(-0.03, 0.0), (-0.03, 0.03), (-0.03, -0.03), (0.0, 0.0), (-0.06, 0.0)] {
            for k in 1..=20 {
                let a = f64::from(k) / 20.0;
                let t = on_plane(sx + (ex - sx) * a, sy + (ey - sy) * a, MOTION_PLANE);
                if let Ok(s) = m.ik_right_thumb_oriented(t, Some(up), &q) {
                    q = s;
                }
            }
            println!(
                "  → ({ex:+.2}, {ey:+.2}): z·up {:.2}, finger low {:.0} mm",
                z_up(&q),
                finger_low(&q) * 1e3
            );
        }
        return;
    }
    println!("dx, dy from p_o (cm) | from the bowed arm: z·up | best: z·up, RElbowRoll, finger low (mm)");
    for dx in [-0.08, -0.05, -0.02, 0.0, 0.02, 0.04] {
        for dy in [-0.03, 0.0, 0.03, 0.06] {
            let t = on_plane(dx, dy, MOTION_PLANE);
            let from_bow = m
                .ik_right_thumb_oriented(t, Some(up), &q0)
                .or_else(|_| m.ik_right_thumb(t, &q0))
                .map(|s| format!("{:5.2}", z_up(&s)))
                .unwrap_or_else(|_| "  -  ".into());
            let best = best_at(t).map_or("-".into(), |(zu, s)| {
                format!("{zu:5.2}, {:.2}, {:.0}", s[elbow], finger_low(&s) * 1e3)
            });
            println!("{:+3.0}, {:+3.0} | {from_bow} | {best}", dx * 100.0, dy * 100.0);
        }
    }
}
