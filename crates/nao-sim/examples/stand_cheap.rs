//! The phase solver's cheap setting only while standing still (session 20,
//! [`nao_sim::dynamic::PhaseSolverParams::stepping`] false): settles 1 s, walks 2 s, stops,
//! stands 5 s, then stands SECONDS more and prints the torso's drift over them, its speed in
//! the last second, the CPU time a standing second, the hottest motors and the cycles at each
//! setting; then walks 2 s and bows (whether the robot falls).
//! `stand_cheap DT IT PGS SIMD [SECONDS]` (`stand_cheap off 0 0 0 60`: the accurate setting
//! throughout). Measured: the solver's module doc ([`nao_sim::dynamic::solver`]).
use nalgebra::Vector3;
use nao_control::robot::{Motion, Robot};
use nao_sim::world::{colour_rgb, Cube, PhysicsMode, SimParams, Temperatures, World};

/// This thread's CPU time, s (0 where `/proc/thread-self/schedstat` is missing).
fn cpu() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse::<f64>().ok()))
        .map_or(0.0, |ns| ns * 1e-9)
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mut p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    let ps = &mut p.dynamic.phase_solver;
    ps.enabled = a.len() > 4 && a[1] != "off";
    if ps.enabled {
        let num = |i: usize| a[i].parse::<f64>().unwrap_or_else(|_| panic!("argument {i}: a number"));
        ps.dt = num(1);
        ps.iterations = num(2) as usize;
        ps.pgs_iterations = num(3) as usize;
        ps.simd_joints = a[4] == "1";
    }
    ps.standing = true;
    ps.stepping = false;
    let seconds: f64 = a.get(5).and_then(|s| s.parse().ok()).unwrap_or(60.0);
    let cube =
        Cube { position: Vector3::new(0.8, 0.3, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    let mut w = World::new(5, [0.0, 0.0, 0.0], vec![cube], p, false).expect("world");
    w.step(1.0);
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(2.0);
    w.walk_velocity(0.0, 0.0, 0.0);
    w.step(5.0);
    let start = w.torso_in_room().translation.vector;
    let t0 = cpu();
    let (mut prev, mut max_drift, mut max_v) = (start, 0.0_f64, 0.0_f64);
    let n = (seconds * 100.0) as usize;
    for i in 0..n {
        w.step(0.01);
        let x = w.torso_in_room().translation.vector;
        max_drift = max_drift.max((x - start).norm());
        if i + 100 >= n {
            max_v = max_v.max((x - prev).norm() / 0.01);
        }
        prev = x;
    }
    let t1 = cpu();
    let end = w.torso_in_room().translation.vector;
    println!(
        "stand {seconds} s: drift {:.3} mm (max {:.3}), end speed {:.2e} m/s, {:.1} ms CPU a second, hottest {:.1} °C, cycles (accurate, cheap) {:?}",
        (end - start).norm() * 1e3,
        max_drift * 1e3,
        max_v,
        (t1 - t0) / seconds * 1e3,
        w.temperature(),
        w.body().solver_cycles()
    );
    if let Temperatures::Nodes { housing, .. } = w.temperatures() {
        let names = nao_sim::model::RobotModel::nao_v33();
        let mut h: Vec<(usize, f64)> = housing.iter().copied().enumerate().collect();
        h.sort_by(|a, b| b.1.total_cmp(&a.1));
        let top: Vec<String> =
            h.iter().take(4).map(|&(k, t)| format!("{} {t:.2} °C", names.joints()[k].name)).collect();
        println!("hottest housings: {}", top.join(", "));
    }
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(2.0);
    w.walk_velocity(0.0, 0.0, 0.0);
    w.step(1.5);
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    println!("after a walk and the bow: fallen {}", w.fallen());
}
