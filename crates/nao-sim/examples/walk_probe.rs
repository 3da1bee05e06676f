//! Probe: the rigid-body Nao walking with the nao-motion engine ([`Walker`]).
//!
//! `cargo run --release -p nao-sim --example walk_probe -- VX VY VT SECONDS [SEED]`
//! (defaults 1 0 0 10 1). Tuning by environment (see `walker_params` in the source):
//! `W_PERIOD`, `W_HIPROLL`, `W_SWING`, `W_GYRO_P`, `W_GYRO_R`, `W_ZMP_P`, `W_ZMP_R`, `W_COMX`,
//! `W_KP`, `W_KD`, `W_IT`, `W_USE_GYRO` (set: gyro feedback on), `W_HEIGHT`, `W_TRACE` (print every 0.5 s), `W_PUSH` (σ of a random
//! initial push, N·s).

use nalgebra::{Isometry3, Vector3};
use nao_motion::walk::WalkCommand;
use nao_sim::dynamic::walker::{Walker, WalkerParams};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;

fn env(k: &str, d: f64) -> f64 {
    std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d)
}

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let g = |i: usize, d: f64| a.get(i).copied().unwrap_or(d);
    let (vx, vy, vt, secs, seed) = (g(0, 1.0), g(1, 0.0), g(2, 0.0), g(3, 10.0), g(4, 1.0) as u64);
    let model = RobotModel::nao_v33();
    let dp = DynamicParams {
        kp: env("W_KP", DynamicParams::default().kp),
        kd: env("W_KD", DynamicParams::default().kd),
        iterations: env("W_IT", 8.0) as usize,
        ..DynamicParams::default()
    };
    let mut wp = WalkerParams::default();
    wp.walk.steps.step_period = env("W_PERIOD", wp.walk.steps.step_period);
    wp.walk.steps.step_height = env("W_HEIGHT", wp.walk.steps.step_height);
    wp.hip_roll_compensation = env("W_HIPROLL", wp.hip_roll_compensation);
    wp.swing_stiffness = env("W_SWING", wp.swing_stiffness);
    wp.use_gyro = std::env::var("W_USE_GYRO").is_ok();
    wp.walk.balance.ankle_pitch_per_pitch_rate = env("W_GYRO_P", wp.walk.balance.ankle_pitch_per_pitch_rate);
    wp.walk.balance.ankle_roll_per_roll_rate = env("W_GYRO_R", wp.walk.balance.ankle_roll_per_roll_rate);
    wp.walk.balance.hip_roll_per_roll_rate = env("W_GYRO_H", wp.walk.balance.hip_roll_per_roll_rate);
    wp.walk.balance.ankle_pitch_per_zmp_error = env("W_ZMP_P", wp.walk.balance.ankle_pitch_per_zmp_error);
    wp.walk.balance.ankle_roll_per_zmp_error = env("W_ZMP_R", wp.walk.balance.ankle_roll_per_zmp_error);
    wp.walk.com_in_torso.x = env("W_COMX", wp.walk.com_in_torso.x);
    let trace = std::env::var("W_TRACE").is_ok();
    let mut world = room_world(&dp, 5.0).unwrap();
    let q = standing(&model);
    let mut nao = DynamicNao::insert(&mut world, &model, dp, &q, &Isometry3::identity(), seed).unwrap();
    let mut walker = Walker::new(&model, wp, &q).unwrap();
    // settle: the posture blend, then 0.5 s standing
    let mut last = None;
    for _ in 0..150 {
        last = Some(walker.cycle(&mut nao, &mut world, WalkCommand::default()).unwrap());
    }
    let (com, _) = nao.center_of_mass(&world).unwrap();
    let torso0 = nao.torso_pose(&world).unwrap();
    let c_t = torso0.inverse() * com;
    println!(
        "settled: torso z {:.4}, CoM in torso ({:+.4} {:+.4} {:+.4}), engine com_in_torso z {:.3}, zmp {:?}",
        torso0.translation.z,
        c_t.x,
        c_t.y,
        c_t.z,
        wp.walk.com_in_torso.z,
        last.as_ref().and_then(|o| o.measured_zmp)
    );
    let push = env("W_PUSH", 0.0);
    if push > 0.0 {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let n = Normal::new(0.0, push).unwrap();
        nao.push(&mut world, Vector3::new(n.sample(&mut rng), n.sample(&mut rng), 0.0)).unwrap();
    }
    let start = std::time::Instant::now();
    let cycles = (secs / 0.01) as usize;
    let cmd = WalkCommand::new(vx, vy, vt);
    let mut fell_at = None;
    let mut max_tilt: f64 = 0.0;
    let mut out = None;
    for k in 0..cycles + 200 {
        let c = if k < cycles { cmd } else { WalkCommand::default() };
        let o = walker.cycle(&mut nao, &mut world, c).unwrap();
        let s = nao.sensors();
        max_tilt = max_tilt.max(s.roll.abs().max(s.pitch.abs()));
        if trace && k % 50 == 0 {
            let t = nao.torso_pose(&world).unwrap();
            println!(
                "t {:5.2} torso ({:+.3} {:+.3} {:.3}) roll {:+.3} pitch {:+.3} L {:5.1} R {:5.1} N {:?} odo ({:+.3} {:+.3} {:+.2})",
                k as f64 * 0.01,
                t.translation.x,
                t.translation.y,
                t.translation.z,
                s.roll,
                s.pitch,
                s.foot_total(0),
                s.foot_total(1),
                o.support,
                o.odometry.x,
                o.odometry.y,
                o.odometry.theta
            );
        }
        if nao.fallen() && fell_at.is_none() {
            fell_at = Some(k as f64 * 0.01);
            break;
        }
        out = Some(o);
    }
    let wall = start.elapsed().as_secs_f64();
    let t = nao.torso_pose(&world).unwrap();
    let rel = torso0.inverse() * t;
    let yaw = rel.rotation.euler_angles().2;
    let odo = out.map(|o| o.odometry).unwrap_or_default();
    println!(
        "cmd ({vx} {vy} {vt}) {secs} s seed {seed}: fell {:?}, max tilt {:.3}, moved ({:+.4} {:+.4}) yaw {:+.4}, planned ({:+.4} {:+.4} {:+.4}), rtf {:.2}",
        fell_at,
        max_tilt,
        rel.translation.x,
        rel.translation.y,
        yaw,
        odo.x,
        odo.y,
        odo.theta,
        (cycles + 200) as f64 * 0.01 / wall
    );
}
