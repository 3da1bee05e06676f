//! Which right-arm posture should end the kneeling bow (issue 12): after the dynamic World's
//! kneeling bow (seed 3, the cube at p_o), for 3^5 seeds of the five right-arm joints (`GRID=
//! a,b,c/...` replaces them), the nominal model's oriented IK (the hand's z towards up, as the
//! World's hand moves) at the servo's start (`grasp.start_xy` on the motion plane), and from
//! there, seeded by the previous cycle, the thumb paths of `tests/dynamic_bow_hand.rs`'s moves
//! (2 cm along each axis, then the plane above the cube; [`HandPath`] at 1 mm a cycle), with
//! the lowest point the open finger boxes reach over them and the hand's z·up. Prints the
//! best solutions (highest finger low) with their joint angles: the candidates for the bow's
//! last keyframe (`kneeling_bowed`).
//! `cargo run --release -p nao-sim --example bow_arm_search` (~90 s).
//!
//! Other modes: `PHYS=1` runs those moves in the World (the physics) and prints every 0.05 s
//! the arm's joint angles / targets, the thumb, the finger tip, the cube's travel and the
//! links touching it; `SWEEP=a,b,c,d,e/...` the hand's lowest point within 6 cm of p_o along
//! the joint-space swings from `kn_knees`' arm through the given arm postures; `VIEW=1` the
//! bottom camera's pixel of thumb targets above and ahead of the start.
//!
//! Φ (§5.5's roll about the hand's x axis): the search also prints each branch's Φ at the
//! start and its largest |Φ| over the moves (`BY_PHI=1`: smallest first among the branches
//! whose fingers stay ≥ 55 mm up); `ROLL=1` rolls the hand by −Φ with the thumb held at the
//! start and the moves' ends; `LEVEL=1` gives, over the servo's region (0-8 cm ahead of the
//! start, ±2 cm), the least |Φ| any of the 3^5 seeds reaches with the fingers ≥ 55 mm up.
//!
//! `LEVEL=1 HIP=d[,s[,k]]`: the same over a kneel changed by forward kinematics alone: both hip
//! pitches opened by d rad, LShoulderPitch by s, both knee pitches by k, the right shin kept
//! where the bow left it (a prediction: the physics decides where the body comes to rest).
//!
//! Measured (session 11, seed 3): opening the hips would level the hand in FK alone (`HIP=0.2`:
//! the right shoulder 2 cm back and 3 cm up, least Φ 0.00-0.27 over the whole region, at
//! the start 0.00), but the left hand leaves the floor (its gripper 3.1 cm up; no LShoulderPitch
//! brings it down: the straight arm is too short). Played in the physics (`kneeling_bowed`'s
//! hips −1.2, −1.1, −1.0 or −0.9, the last two with the knees at 2.1) the body tips forward
//! over the knees onto the left hand again: the torso's z·up stays 0.47, the shoulder moves
//! 1.0-3.8 cm *forward*, and the least Φ at the start is 1.11-1.12 (1.09 before); in the
//! closed loop (`FRONT=1 grasp_trace 1`, hips −1.1, the arm re-solved) the fingers landed on
//! the floor and pushed the cube 216 mm. With the left hand on the floor
//! the straight left arm fixes the shoulders' height. LShoulderPitch 0.55 or 0.8 (the arm more
//! vertical) changes nothing measurable (the left gripper stays at (0.359, 0.106, 0.025)). The
//! hips closed to their −1.53 limit and the knees to 2.1 (near their 2.12 limit) move the
//! shoulder 2.0 cm back (x 0.278 → 0.258 m, 0.7 cm lower) and the least Φ falls: at the start
//! 1.09 → 1.09, 2 cm ahead 1.00 → 0.92, 4 cm ahead 0.84 → 0.69, 6 cm ahead 0.61 → 0.38, 8 cm
//! ahead 0.28 → 0.00 (dy = 0); hips −1.45 alone: 4 cm 0.77, 6 cm 0.49. Not enough where the
//! servo ends: with that kneel `FRONT=1 grasp_trace N` seeds 1-3 all end
//! HandCheckFalsePositive, the grasps moving the cube 37, 34 and 38, 30 mm; with today's kneel
//! (main 381bd79) the same seeds end Fell, HandEmpty, HandEmpty, the first grasps moving it 21,
//! 10, 12 mm. Not kept. In both the hand closes with the cube's centre 31-67 mm to the hand's
//! −y side in `r_gripper` (a hold needs about (38, 0, −28) mm).
//!
//! `LEVEL=1 FAR=1` (session 11, seed 3, today's kneel): further ahead the arm levels the hand
//! on every IK seed: least Φ 0.00-0.08 rad with z·up 1.00 at 10, 12 and 14 cm ahead of the
//! start (±2 cm), 243 of 243 seeds solving (8 cm: 0.00-0.49). So a kneel that ends about 5-6
//! cm further back from the cube (the cube's centre 13-14 cm ahead of the start, the servo's
//! end 3-6 cm behind it) would put the close where the hand can be level; the kneel's own
//! joints cannot move the shoulder that far back (above), the stop before the bow can.
//!
//! Measured (session 10, seed 3, `LEVEL=1`): the kneeling arm cannot hold the hand level where
//! the servo works: at the start (thumb at room (0.288, −0.059, 0.073)) the least Φ is 1.09
//! rad (z·up 0.44), 2 cm left 0.87, 4 cm ahead 0.59-1.00, 6 cm ahead 0.32-0.78; only 8 cm
//! ahead (above the cube's centre) does it reach 0.00-0.49 (z·up 0.88-1.00). The least Φ is
//! also the best z·up in every cell: no branch choice levels the hand there; the plane lies
//! too close under the shoulder (RElbowRoll on its 1.545 stop). `ROLL=1`: at the start the
//! held-thumb roll cannot change Φ at all (1.09), 2 cm left 1.12 → 1.01.
//!
//! Measured (session 9, seed 3): from the old bow (the hand on the floor right-front of the
//! cube) the best branch at the start keeps the fingers ≥ 61-62 mm over the moves, z·up ≥
//! 0.59, RElbowRoll on its 1.545 stop (today's `kneeling_bowed`: −0.267, −0.03, −0.514, 1.54,
//! −0.053); the one-step swing from `kn_knees` to it dragged the cube 8 cm during the bow
//! (`SWEEP`: the hand 9 mm up near the cube), raised first (`kn_raise`, `kn_fold`) the hand
//! stays ≥ 66 mm up near p_o. `PHYS=1`: on that branch the oriented IK still jumped 0.4 rad
//! to another branch 1 cm into the +x move and the swinging fingers knocked the cube 61 mm;
//! with `[arm] ik_step_max` the moves keep the fingers ≥ 63 mm and the cube moves 2-5 mm (rapier
//! reports `r_thumb` on it as the thumb tip passes over its near edge at 73 mm, the cube's
//! top at 51 mm: not understood). `VIEW=1`: the
//! start is below the bottom camera's image (the thumb enters it 4 cm further forward).
mod common;

use common::bowed::right_arm;
use nalgebra::{Point3, Vector3};
use nao_control::robot::{Motion, Robot};
use nao_control::ControlParams;
use nao_geom::frames;
use nao_sim::dynamic::hand::FINGER_LENGTH;
use nao_sim::dynamic::hand_path::HandPath;
use nao_sim::dynamic::motion::{MOTION_PLANE, P_O};
use nao_sim::model::RIGHT_ARM;
use nao_sim::world::World;

fn main() {
    let Some(mut w) = common::bowed::before_the_bow() else { return };
    if w.play_motion_until_done(Motion::BowDown, 30.0).is_err() {
        return;
    }
    let start = ControlParams::default().grasp.start_xy;
    let s = w.sensed();
    let torso = w.torso_in_room();
    let up = torso.rotation.inverse() * Vector3::z();
    let bowed = w.cube_position(0).unwrap_or_default();
    let on_plane = |xy: [f64; 2]| {
        (s.torso_from_right_leg * frames::Point3::<frames::RightLeg>::new(xy[0], xy[1], MOTION_PLANE)).coords
    };
    let above = (torso.inverse() * Point3::new(bowed.x, bowed.y, MOTION_PLANE)).coords;
    let moves = [on_plane([start[0] + 0.02, start[1]]), on_plane([start[0], start[1] + 0.02]), above];
    if std::env::var_os("PHYS").is_some() {
        phys(&mut w, on_plane(start), &moves);
        return;
    }
    let q0 = w.joint_angles().to_vec();
    if std::env::var_os("VIEW").is_some() {
        // thumb targets above and ahead of the start: seeded from the bow's arm, in view?
        let m = &w.model;
        for dz in [0.0, 0.02, 0.04, 0.06] {
            for dx in [0.0, 0.02, 0.04] {
                let t = on_plane([start[0] + dx, start[1]]) + up * dz;
                let Ok(q) = m.ik_right_thumb_oriented(t, Some(up), &q0) else { continue };
                let rep = nao_sim::dynamic::motion::design::bowed_report_in(m, &q, &torso.inverse());
                let arm: Vec<String> = RIGHT_ARM
                    .iter()
                    .filter_map(|n| m.joint(n).ok())
                    .map(|k| format!("{:.3}", q[k]))
                    .collect();
                println!("dx {dx} dz {dz}: thumb pixel {:?} arm {}", rep.thumb_pixel, arm.join(" "));
            }
        }
        return;
    }
    if std::env::var_os("LEVEL").is_some() {
        // `HIP=d[,s[,k]]`: the kneel with both hip pitches opened by d rad (LShoulderPitch by
        // s, both knee pitches by k), the right shin kept where it lies (FK about RTibia)
        let hip: Vec<f64> =
            std::env::var("HIP").unwrap_or_default().split(',').filter_map(|x| x.parse().ok()).collect();
        if let (Some(&d), Ok(tib)) = (hip.first(), w.model.link("RTibia")) {
            let m = &w.model;
            let mut q1 = q0.clone();
            for (name, dq) in [
                ("LHipPitch", d),
                ("RHipPitch", d),
                ("LShoulderPitch", hip.get(1).copied().unwrap_or(0.0)),
                ("LKneePitch", hip.get(2).copied().unwrap_or(0.0)),
                ("RKneePitch", hip.get(2).copied().unwrap_or(0.0)),
            ] {
                if let Ok(k) = m.joint(name) {
                    q1[k] += dq;
                }
            }
            let tib_room = torso * m.forward(&q0)[tib];
            let torso1 = tib_room * m.forward(&q1)[tib].inverse();
            let up1 = torso1.rotation.inverse() * Vector3::z();
            let to1 = torso1.inverse() * torso;
            let on_plane1 = |xy: [f64; 2]| (to1 * Point3::from(on_plane(xy))).coords;
            let poses = m.forward(&q1);
            let at = |n: &str| m.link(n).map(|l| (torso1 * poses[l]).translation.vector).unwrap_or_default();
            println!(
                "HIP {d:+.2}: torso z·up {:.2}; RShoulder {:.3?}, l_gripper {:.3?} (room, m; before {:.3?})",
                (torso1.rotation * Vector3::z()).z,
                at("RShoulder").as_slice(),
                at("l_gripper").as_slice(),
                m.link("l_gripper")
                    .map(|l| (torso * m.forward(&q0)[l]).translation.vector)
                    .unwrap_or_default()
                    .as_slice()
            );
            level(&w, &q1, up1, &torso1, &on_plane1, start);
            return;
        }
        level(&w, &q0, up, &torso, &on_plane, start);
        return;
    }
    if std::env::var_os("ROLL").is_some() {
        roll(&w, &q0, up, &torso, on_plane(start), &moves);
        return;
    }
    if let Ok(spec) = std::env::var("SWEEP") {
        sweep(&w, &q0, &spec, P_O);
        return;
    }
    let m = &w.model;
    let (Ok(g), Ok(_), Ok(tip)) = (m.link("r_gripper"), m.link("r_fingers"), m.link("r_thumb_tip")) else {
        return;
    };
    let ks = right_arm(m);
    let z_up = |q: &[f64]| (m.forward(q)[g].rotation * Vector3::z()).dot(&up);
    let finger_low = |q: &[f64]| finger_low_at(m, q, &torso);
    let ik = |t: Vector3<f64>, q: &[f64]| {
        m.ik_right_thumb_oriented(t, Some(up), q).or_else(|_| m.ik_right_thumb(t, q))
    };
    // (finger low, min z·up, max |Φ| over the moves, the start's solution)
    let mut found: Vec<(f64, f64, f64, Vec<f64>)> = Vec::new();
    // `GRID=a,b,c/...` (five joints' three seed values each) replaces the default seeds
    let mut grid =
        [[-0.6, 0.0, 0.8], [-1.2, -0.6, -0.2], [-1.0, 0.5, 1.5], [0.3, 0.9, 1.4], [-1.2, 0.0, 1.2]];
    if let Ok(g) = std::env::var("GRID") {
        for (c, part) in g.split('/').enumerate().take(5) {
            for (i, v) in part.split(',').filter_map(|x| x.parse().ok()).enumerate().take(3) {
                grid[c][i] = v;
            }
        }
    }
    let mut seed = [0usize; 5];
    loop {
        let mut q = q0.clone();
        for (c, k) in ks.iter().enumerate() {
            q[*k] = grid[c][seed[c]];
        }
        if let Ok(qs) = ik(on_plane(start), &q) {
            let (mut low, mut zmin) = (finger_low(&qs), z_up(&qs));
            let mut phi_max = phi_at(m, &qs, up).abs();
            let mut q = qs.clone();
            for t in moves {
                let here = m.forward(&q)[tip].translation.vector;
                let Some(path) = HandPath::new(here, t, up, 0.1, 0.0) else { break };
                let mut k = 0;
                loop {
                    let (p, done) = path.point_at(f64::from(k) * 0.01);
                    if let Ok(s) = ik(p, &q) {
                        q = s;
                    }
                    low = low.min(finger_low(&q));
                    zmin = zmin.min(z_up(&q));
                    phi_max = phi_max.max(phi_at(m, &q, up).abs());
                    k += 1;
                    if done {
                        break;
                    }
                }
            }
            found.push((low, zmin, phi_max, qs));
        }
        let mut c = 0;
        while c < 5 {
            seed[c] += 1;
            if seed[c] < 3 {
                break;
            }
            seed[c] = 0;
            c += 1;
        }
        if c == 5 {
            break;
        }
    }
    // `BY_PHI=1`: the smallest max |Φ| first among the branches whose fingers stay ≥ 55 mm up
    if std::env::var_os("BY_PHI").is_some() {
        found.retain(|f| f.0 >= 0.055);
        found.sort_by(|a, b| a.2.total_cmp(&b.2));
    } else {
        found.sort_by(|a, b| b.0.total_cmp(&a.0));
    }
    let from_bow = ik(on_plane(start), &q0).map(|q| (finger_low(&q), phi_at(m, &q, up)));
    if let Ok((low, phi)) = from_bow {
        println!("from the bowed arm: finger low at the start {:.0} mm, Φ {phi:.2}", low * 1e3);
    }
    println!(
        "finger low over the moves (mm) | min z·up | max |Φ| | start z·up | start Φ | arm {RIGHT_ARM:?}"
    );
    let mut last = f64::NAN;
    for (low, zmin, phi_max, q) in found.iter().take(40) {
        if (low - last).abs() < 2e-4 {
            continue;
        }
        last = *low;
        let arm: Vec<String> = ks.iter().map(|k| format!("{:.3}", q[*k])).collect();
        println!(
            "{:5.0} | {zmin:5.2} | {phi_max:5.2} | {:5.2} | {:5.2} | {}",
            low * 1e3,
            z_up(q),
            phi_at(m, q, up),
            arm.join(" ")
        );
    }
}

/// `PHYS=1`: the World's own hand moves after the bow, every 0.05 s the right arm's joint
/// angles and targets, the true thumb and the cube's travel.
fn phys(w: &mut World, start: Vector3<f64>, moves: &[Vector3<f64>]) {
    let ks = right_arm(&w.model);
    let c0 = w.cube_position(0).unwrap_or_default();
    let Ok(tip) = w.model.link("r_thumb_tip") else { return };
    let Ok(fl) = w.model.link("r_fingers") else { return };
    let mut last = -1.0;
    for t in std::iter::once(start).chain(moves.iter().copied()) {
        w.move_hand_to(frames::Point3::<frames::Torso>::new(t.x, t.y, t.z));
        let target = w.torso_in_room() * Point3::from(t);
        println!("move to {:.3?} (room)", target.coords.as_slice());
        let _ = w.step_until_done(6.0, |w| {
            for e in w.events() {
                if let nao_sim::world::SimEvent::Contact { t, links, .. } = e {
                    if *t > w.time() - 0.0051 {
                        let c = w.cube_pose(0).unwrap_or_else(nalgebra::Isometry3::identity);
                        let th = w.frame_in_room("r_thumb").unwrap_or_else(nalgebra::Isometry3::identity);
                        let (b, tp) = (th * Point3::origin(), th * Point3::from(nao_sim::dynamic::hand::THUMB_TIP));
                        println!(
                            "t {t:.3} contact {links:?}: cube {:.3?} up·z {:.3}, thumb base {:.3?} tip {:.3?}",
                            c.translation.vector.as_slice(),
                            (c.rotation * Vector3::z()).z,
                            b.coords.as_slice(),
                            tp.coords.as_slice()
                        );
                    }
                }
            }
            if w.time() - last < 0.05 {
                return;
            }
            last = w.time();
            let q = w.joint_angles();
            let tg = w.body().targets();
            let poses = w.model.forward(q);
            let room = w.torso_in_room();
            let thumb = room * Point3::from(poses[tip].translation.vector);
            let fingers = room * (poses[fl] * Point3::new(FINGER_LENGTH, 0.0, -0.005));
            let a: Vec<String> = ks.iter().map(|k| format!("{:.2}/{:.2}", q[*k], tg[*k])).collect();
            println!(
                "t {:.2} thumb {:.3?} finger tip {:.3?} cube {:.1} mm | {}",
                w.time(),
                thumb.coords.as_slice(),
                fingers.coords.as_slice(),
                (w.cube_position(0).unwrap_or_default() - c0).norm() * 1e3,
                a.join(" ")
            );
        });
    }
}

/// `SWEEP=a,b,c,d,e/...`: the right arm interpolated linearly from kn_knees' arm through the
/// given arm postures (torso as after the bow), and the hand points' (wrist, gripper, thumb tip,
/// finger tips) lowest height within 6 cm (horizontally) of p_o's cube centre.
fn sweep(w: &World, q0: &[f64], spec: &str, cube: [f64; 2]) {
    let m = &w.model;
    let ks = right_arm(m);
    let torso = w.torso_in_room();
    let mut keys = vec![vec![0.3, -0.2, 1.2, 0.4, 0.0]];
    keys.extend(spec.split('/').map(|k| k.split(',').filter_map(|x| x.parse().ok()).collect::<Vec<f64>>()));
    let (Ok(wr), Ok(g), Ok(tip), Ok(f)) =
        (m.link("r_wrist"), m.link("r_gripper"), m.link("r_thumb_tip"), m.link("r_fingers"))
    else {
        return;
    };
    for pair in keys.windows(2) {
        let mut low = f64::INFINITY;
        for i in 0..=50 {
            let a = f64::from(i) / 50.0;
            let mut q = q0.to_vec();
            for (c, k) in ks.iter().enumerate() {
                q[*k] = pair[0][c] + (pair[1][c] - pair[0][c]) * a;
            }
            let poses = m.forward(&q);
            let pts = [
                poses[wr] * Point3::origin(),
                poses[g] * Point3::origin(),
                poses[tip] * Point3::origin(),
                poses[f] * Point3::new(FINGER_LENGTH, 0.0, 0.0),
                poses[f] * Point3::new(FINGER_LENGTH / 2.0, 0.0, 0.0),
            ];
            for p in pts {
                let r = torso * p;
                if (r.x - cube[0]).hypot(r.y - cube[1]) < 0.06 {
                    low = low.min(r.z);
                }
            }
        }
        println!("{:?} -> {:?}: hand points near the cube down to {:.0} mm", pair[0], pair[1], low * 1e3);
    }
}

/// §5.5's Φ (the roll about the hand's x axis that levels its y axis) of the hand at `q`.
fn phi_at(m: &nao_sim::model::RobotModel, q: &[f64], up: Vector3<f64>) -> f64 {
    let Ok(g) = m.link("r_gripper") else { return f64::NAN };
    let n = m.forward(q)[g].rotation.inverse() * up;
    (n.y / n.y.hypot(n.z)).clamp(-1.0, 1.0).asin()
}

/// The lowest point of the open finger boxes at `q` (room z, m), base to tips.
fn finger_low_at(m: &nao_sim::model::RobotModel, q: &[f64], torso: &nalgebra::Isometry3<f64>) -> f64 {
    common::bowed::finger_low(m, q, torso, &common::bowed::BASE_AND_TIPS)
}

/// `ROLL=1`: at the start and the moves' ends (the arm following as the World's hand moves
/// do, from the bow's arm), Φ, and the roll by −Φ made with the thumb tip held (the oriented
/// IK at the thumb with the hand's z turned by −Φ about its x): Φ after it, the thumb's miss,
/// the largest joint change and the finger boxes' lowest point along it (10 steps).
fn roll(
    w: &World,
    q0: &[f64],
    up: Vector3<f64>,
    torso: &nalgebra::Isometry3<f64>,
    start: Vector3<f64>,
    moves: &[Vector3<f64>],
) {
    let m = &w.model;
    let (Ok(g), Ok(tip)) = (m.link("r_gripper"), m.link("r_thumb_tip")) else { return };
    let ks = right_arm(m);
    let mut q = q0.to_vec();
    for t in std::iter::once(start).chain(moves.iter().copied()) {
        let Ok(s) = m.ik_right_thumb_oriented(t, Some(up), &q).or_else(|_| m.ik_right_thumb(t, &q)) else {
            println!("unreachable {t:?}");
            continue;
        };
        q = s;
        let phi = phi_at(m, &q, up);
        let poses = m.forward(&q);
        let thumb = poses[tip].translation.vector;
        let rot = poses[g].rotation;
        let mut qr = q.clone();
        let mut low = finger_low_at(m, &q, torso);
        for i in 1..=10 {
            let a = -phi * f64::from(i) / 10.0;
            let z = rot * nalgebra::UnitQuaternion::from_axis_angle(&Vector3::x_axis(), a) * Vector3::z();
            if let Ok(s) = m.ik_right_thumb_oriented(thumb, Some(z), &qr) {
                qr = s;
            }
            low = low.min(finger_low_at(m, &qr, torso));
        }
        let miss = (m.forward(&qr)[tip].translation.vector - thumb).norm();
        let dq = ks.iter().map(|k| (qr[*k] - q[*k]).abs()).fold(0.0, f64::max);
        let arm = |q: &[f64]| ks.iter().map(|k| format!("{:.2}", q[*k])).collect::<Vec<_>>().join(" ");
        println!(
            "thumb {:.3?}: Φ {phi:.2} z·up {:.2} arm {} -> held-thumb roll: Φ {:.2} z·up {:.2} miss {:.1} mm, max Δq {dq:.2}, fingers down to {:.0} mm, arm {}",
            (torso * Point3::from(thumb)).coords.as_slice(),
            (rot * Vector3::z()).dot(&up),
            arm(&q),
            phi_at(m, &qr, up),
            (m.forward(&qr)[g].rotation * Vector3::z()).dot(&up),
            miss * 1e3,
            low * 1e3,
            arm(&qr)
        );
    }
}

/// `LEVEL=1`: over the motion plane the servo visits (0-8 cm ahead of the start, ±2 cm to the
/// side, sole axes), for the 3^5 seeds of the five arm joints, the oriented IK's smallest |Φ|
/// among the solutions whose open fingers stay ≥ 55 mm up (above the cube's 50 mm top), with
/// its hand z·up, and the best z·up: whether the kneeling arm can hold its hand level there.
fn level(
    w: &World,
    q0: &[f64],
    up: Vector3<f64>,
    torso: &nalgebra::Isometry3<f64>,
    on_plane: &dyn Fn([f64; 2]) -> Vector3<f64>,
    start: [f64; 2],
) {
    let m = &w.model;
    let Ok(g) = m.link("r_gripper") else { return };
    let ks = right_arm(m);
    let grid = [[-0.6, 0.0, 0.8], [-1.2, -0.6, -0.2], [-1.0, 0.5, 1.5], [0.3, 0.9, 1.4], [-1.2, 0.0, 1.2]];
    println!("dx dy (cm) | thumb (room) | min |Φ| (fingers ≥ 55 mm) z·up there | best z·up | solutions");
    // `FAR=1`: 8-14 cm ahead (where a kneel further back from the cube would put the servo's end)
    let far = std::env::var_os("FAR").is_some();
    let ahead: &[f64] = if far { &[0.08, 0.10, 0.12, 0.14] } else { &[0.0, 0.02, 0.04, 0.06, 0.08] };
    for &dx in ahead {
        for dy in [-0.02, 0.0, 0.02] {
            let t = on_plane([start[0] + dx, start[1] + dy]);
            let (mut best_phi, mut z_there, mut best_z, mut n) = (f64::INFINITY, f64::NAN, -1.0f64, 0);
            let mut best_q: Vec<f64> = Vec::new();
            for i in 0..243usize {
                let mut q = q0.to_vec();
                let mut c = i;
                for (j, k) in ks.iter().enumerate() {
                    q[*k] = grid[j][c % 3];
                    c /= 3;
                }
                let Ok(s) = m.ik_right_thumb_oriented(t, Some(up), &q) else { continue };
                n += 1;
                let z = (m.forward(&s)[g].rotation * Vector3::z()).dot(&up);
                best_z = best_z.max(z);
                let phi = phi_at(m, &s, up).abs();
                if finger_low_at(m, &s, torso) >= 0.055 && phi < best_phi {
                    (best_phi, z_there) = (phi, z);
                    best_q = ks.iter().map(|k| s[*k]).collect();
                }
            }
            let r = torso * Point3::from(t);
            println!(
                "{:3.0} {:3.0} | {:.3?} | {best_phi:5.2} {z_there:5.2} | {best_z:5.2} | {n} | {best_q:.3?}",
                dx * 100.0,
                dy * 100.0,
                r.coords.as_slice()
            );
        }
    }
}
