//! §3.2's own check of the desired plane, on simulated robots (issue 14): the standing robot
//! computes a plane parallel to the floor (eq. 3.1–3.3, from its sensed right-leg frame, at
//! an offset `o` above the sole), moves its thumb to six points a–f of that plane (the arm's
//! inverse kinematics on the nominal model, as `move_hand_to` does), and the true thumb tip's
//! height over the floor is measured at each (the thesis's ruler). The plane fitted through
//! the six true points (least squares) against the floor is the angle Table 3.1 gives
//! (4.4° ± 1.9° over 15 repetitions); unlike `plane_error_deg` it carries the arm's own
//! positioning errors (its joint offsets, link lengths and, on the rigid-body robot, its sag
//! under gravity on the motors' stiffness).
//!
//! `cargo run --release -p nao-sim --example thesis_plane_protocol -- [kinematic|dynamic] [robots] [first seed]`
//! (defaults: kinematic, 20 robots, seed 1). The thesis's robot sat next to a table and its
//! points are not given; here the robot stands, `o` = 0.29 m (the thumb 4 cm below the torso
//! origin), the points on a 2 × 3 grid 6 cm × 10 cm in front of the right shoulder; the 4th
//! and 5th arguments change `o` and the near row's x, a 6th `nominal` draws no variation.
mod common;

use nalgebra::{Matrix3, Vector3};
use nao_control::robot::Robot;
use nao_geom::frames::{Point3, RightLeg};
use nao_sim::world::{Cube, World};

/// Offset of the measured plane above the right sole, m.
const OFFSET: f64 = 0.29;
/// The six points a–f in the right-leg frame (x forward, y left), m.
const POINTS: [[f64; 2]; 6] =
    [[0.10, 0.02], [0.10, -0.03], [0.10, -0.08], [0.16, 0.02], [0.16, -0.03], [0.16, -0.08]];

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let robots_args = common::Robots::from_args(&args, 20);
    let common::Robots { physics, robots, first } = robots_args;
    let mut sim = robots_args.sim_params();
    // "nominal" as the 6th argument: the robot is its model (no variation)
    sim.variation.enabled = args.get(6).map(String::as_str) != Some("nominal");
    println!("{physics:?} world, {robots} robots from seed {first}: §3.2's six-point check, o = {OFFSET} m");
    println!("| seed | heights a–f over the floor − o, mm | fitted plane vs floor, ° |");
    println!("|---|---|---|");
    let mut angles = Vec::new();
    for seed in first..first + robots {
        let cube = Cube { position: Vector3::new(0.6, 0.5, 0.025), yaw: 0.0, colour: [25.0, 55.0, 190.0] };
        let Ok(mut w) = World::new(seed, [0.0, 0.0, 0.0], vec![cube], sim.clone(), false) else { continue };
        w.step(0.5);
        let mut heights = Vec::new();
        let mut true_points = Vec::new();
        let (o, x0) = (
            args.get(4).and_then(|s| s.parse().ok()).unwrap_or(OFFSET),
            args.get(5).and_then(|s| s.parse::<f64>().ok()).map_or(0.0, |x| x - POINTS[0][0]),
        );
        for [x, y] in POINTS {
            let target = w.sensed().torso_from_right_leg * Point3::<RightLeg>::new(x + x0, y, o);
            w.move_hand_to(target);
            if w.step_until_done(8.0, |_| {}).is_err() || !w.sensed().last_hand_target_reachable {
                break;
            }
            w.step(1.0);
            let Some(tip) = w.frame_in_room("r_thumb_tip") else { break };
            let sole = w.frame_in_room("r_sole").map_or(0.0, |s| s.translation.z);
            heights.push((tip.translation.z - sole - o) * 1e3);
            true_points.push(tip.translation.vector);
        }
        if true_points.len() < POINTS.len() || w.fallen() {
            println!("| {seed} | unreachable or fell after {} points | – |", true_points.len());
            continue;
        }
        let a = fitted_tilt(&true_points).to_degrees();
        angles.push(a);
        let h: Vec<String> = heights.iter().map(|h| format!("{h:+.1}")).collect();
        println!("| {seed} | {} | {a:.2} |", h.join(" "));
    }
    let n = angles.len() as f64;
    let m = angles.iter().sum::<f64>() / n;
    let sd = (angles.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    println!(
        "fitted plane against the floor over {} robots: {m:.2}° ± {sd:.2}° (thesis 4.4° ± 1.9°)",
        angles.len()
    );
}

/// The tilt of the least-squares plane z = c0 + c1 x + c2 y through the points, rad.
fn fitted_tilt(p: &[Vector3<f64>]) -> f64 {
    let (mut a, mut b) = (Matrix3::zeros(), Vector3::zeros());
    for q in p {
        let r = Vector3::new(1.0, q.x, q.y);
        a += r * r.transpose();
        b += r * q.z;
    }
    let c = a.lu().solve(&b).unwrap_or_else(Vector3::zeros);
    c.y.hypot(c.z).atan()
}
