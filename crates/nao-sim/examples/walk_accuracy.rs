//! Walking inaccuracy of the rigid-body Nao (thesis §4.1): the commanded (planned) walk
//! against where physics put the robot, over many seeds.
//!
//! `cargo run --release -p nao-sim --example walk_accuracy -- [SEEDS] [PUSH]` (defaults 10, 0.1).
//! `DT`, `IT` and `PGS` in the environment override the solver settings (`common::solver_from_env`).
//! Each run: a fresh robot (sensor noise seeded by the seed), a random initial push of σ `PUSH`
//! N·s on the torso, 1.5 s settle; then the command until the planned feet's midpoint has
//! covered the scenario's goal (or the planned yaw its turn), then stop and 2 s to come to rest. The ground truth is the
//! torso's ground projection and (unwrapped) yaw in the start frame.
//!
//! Scenarios: straight 1 m at vx = 1 and 0.5; curves vx = 1 with vθ = 0.25 and 0.5 over a
//! 1 m planned path; turning in place vθ = 1 by 90°. The plan ends beyond the goal: the
//! closing step (and, turning, the rest of the step's turn) comes after the stop.
//!
//! Measured (20 seeds, push σ 0.3 N·s, friction ±20 %; no fall in 100 walks; mean ± σ):
//!
//! | scenario | planned (x, y, θ) | walked / planned distance | position error | heading error |
//! |---|---|---|---|---|
//! | straight vx = 1 | (1.122, −0.008, 0) | 0.975 ± 0.006 | 0.052 ± 0.002 m | 0.076 ± 0.011 rad |
//! | straight vx = 0.5 | (1.062, 0.008, 0) | 0.941 ± 0.003 | 0.096 ± 0.004 m | 0.149 ± 0.012 rad |
//! | curve vθ = 0.25 | (0.300, 0.818, 2.443) | 1.077 ± 0.014 | 0.145 ± 0.012 m | 0.326 ± 0.022 rad |
//! | curve vθ = 0.5 | (−0.247, 0.187, 4.887) | 1.185 ± 0.009 | 0.064 ± 0.004 m | 0.195 ± 0.016 rad |
//! | turn in place | (−0.003, −0.003, 2.443) | — | 0.008 ± 0.002 m | 0.127 ± 0.011 rad |
//!
//! Straight at vx = 1 the robot walks 1.093 ± 0.006 m (lateral −0.050 ± 0.005 m, always
//! turning right, −0.076 rad); the kinematic world's 1 m walk gives 0.96 m, σ 0.013–0.02 m.
//! The spread here is a third of the kinematic model's: the physics is deterministic but for
//! the seeded noise, push and friction, and the walk uses no sensor. Turning makes it worse,
//! as the thesis observed: the heading error per metre grows 0.076 → 0.33 rad on the
//! vθ = 0.25 curve, the position error 5 % → 17 % of the distance; the robot under-turns
//! (2.117 of 2.443 rad; in place 2.317). With 10 seeds, push σ 0.1 N·s, friction ±10 %: the
//! same means, σ of the straight distance ratio 0.004.

mod common;

use nalgebra::{Isometry3, Vector3};
use nao_motion::walk::{Pose2, WalkCommand};
use nao_sim::dynamic::walker::{Walker, WalkerParams};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, Normal};

struct Run {
    fell: bool,
    planned: [f64; 3],
    actual: [f64; 3],
}

fn yaw(iso: &Isometry3<f64>) -> f64 {
    let x = iso.rotation * Vector3::x();
    x.y.atan2(x.x)
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn run(model: &RobotModel, cmd: WalkCommand, goal: f64, turn_goal: f64, seed: u64, push: f64) -> Run {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    let spread = std::env::var("A_FRIC").ok().and_then(|v| v.parse().ok()).unwrap_or(0.1);
    let mut dp = DynamicParams {
        friction: DynamicParams::default().friction * (1.0 + spread * (2.0 * rng.random::<f64>() - 1.0)),
        ..DynamicParams::default()
    };
    common::solver_from_env(&mut dp);
    let mut world = room_world(&dp, 5.0).unwrap();
    let q = standing(model);
    let mut nao = DynamicNao::insert(&mut world, model, dp, &q, &Isometry3::identity(), seed).unwrap();
    let mut walker = Walker::new(model, params(), &q).unwrap();
    for _ in 0..150 {
        walker.cycle(&mut nao, &mut world, WalkCommand::default()).unwrap();
    }
    let n = Normal::new(0.0, push.max(1e-12)).unwrap();
    nao.push(&mut world, Vector3::new(n.sample(&mut rng), n.sample(&mut rng), 0.0)).unwrap();
    let t0 = nao.torso_pose(&world).unwrap();
    let odo0 = walker.cycle(&mut nao, &mut world, WalkCommand::default()).unwrap().odometry;
    let (mut path, mut last_mid, mut heading, mut last_yaw) = (0.0, Pose2::default(), 0.0, yaw(&t0));
    let mut stopping = None;
    let mut planned = odo0;
    for k in 0..6000 {
        let c = if stopping.is_some() { WalkCommand::default() } else { cmd };
        let o = walker.cycle(&mut nao, &mut world, c).unwrap();
        let (l, r) = (o.engine.left_foot.pose, o.engine.right_foot.pose);
        let mid = Pose2::new((l.x + r.x) / 2.0, (l.y + r.y) / 2.0, 0.0);
        path += ((mid.x - last_mid.x).powi(2) + (mid.y - last_mid.y).powi(2)).sqrt();
        last_mid = mid;
        let t = nao.torso_pose(&world).unwrap();
        heading += wrap(yaw(&t) - last_yaw);
        last_yaw = yaw(&t);
        if nao.fallen() {
            return Run { fell: true, planned: [0.0; 3], actual: [0.0; 3] };
        }
        if stopping.is_none()
            && (path >= goal && goal > 0.0 || (o.odometry.theta - odo0.theta).abs() >= turn_goal)
        {
            stopping = Some(k);
        }
        if let Some(s) = stopping {
            if !o.walking && k > s + 200 {
                planned = o.odometry;
                break;
            }
        }
    }
    let t = nao.torso_pose(&world).unwrap();
    let rel = t0.inverse() * t;
    let p = odo0.inverse().compose(&planned);
    Run { fell: false, planned: [p.x, p.y, p.theta], actual: [rel.translation.x, rel.translation.y, heading] }
}

/// The walker's parameters: the defaults, overridden by `A_GP`, `A_GR` (gyro gains), `A_PERIOD`,
/// `A_ZMP` (both ZMP gains), `A_HIPROLL`.
fn params() -> WalkerParams {
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let mut p = WalkerParams::default();
    let b = &mut p.walk.balance;
    b.ankle_pitch_per_pitch_rate = env("A_GP", b.ankle_pitch_per_pitch_rate);
    b.ankle_roll_per_roll_rate = env("A_GR", b.ankle_roll_per_roll_rate);
    b.ankle_pitch_per_zmp_error = env("A_ZMP", b.ankle_pitch_per_zmp_error);
    b.ankle_roll_per_zmp_error = env("A_ZMP", b.ankle_roll_per_zmp_error);
    p.walk.steps.step_period = env("A_PERIOD", p.walk.steps.step_period);
    p.hip_roll_compensation = env("A_HIPROLL", p.hip_roll_compensation);
    p
}

fn stats(v: &[f64]) -> (f64, f64) {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    (m, s)
}

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let seeds = a.first().copied().unwrap_or(10.0) as u64;
    let push = a.get(1).copied().unwrap_or(0.1);
    let model = RobotModel::nao_v33();
    let inf = f64::INFINITY;
    let scenarios = [
        ("straight vx=1, 1 m", WalkCommand::new(1.0, 0.0, 0.0), 1.0, inf),
        ("straight vx=0.5, 1 m", WalkCommand::new(0.5, 0.0, 0.0), 1.0, inf),
        ("curve vx=1 vθ=0.25, 1 m", WalkCommand::new(1.0, 0.0, 0.25), 1.0, inf),
        ("curve vx=1 vθ=0.5, 1 m", WalkCommand::new(1.0, 0.0, 0.5), 1.0, inf),
        ("turn in place vθ=1, 90°", WalkCommand::new(0.0, 0.0, 1.0), 0.0, std::f64::consts::FRAC_PI_2),
    ];
    let only = std::env::var("ONLY").ok().and_then(|v| v.parse::<usize>().ok());
    for (i, (name, cmd, goal, turn)) in scenarios.iter().enumerate() {
        if only.is_some_and(|o| o != i) {
            continue;
        }
        let runs: Vec<Run> = (0..seeds).map(|s| run(&model, *cmd, *goal, *turn, 100 + s, push)).collect();
        let ok: Vec<&Run> = runs.iter().filter(|r| !r.fell).collect();
        let col = |f: &dyn Fn(&Run) -> f64| stats(&ok.iter().map(|r| f(r)).collect::<Vec<_>>());
        let (px, _) = col(&|r| r.planned[0]);
        let (ax, sx) = col(&|r| r.actual[0]);
        let (py, _) = col(&|r| r.planned[1]);
        let (ay, sy) = col(&|r| r.actual[1]);
        let (pt, _) = col(&|r| r.planned[2]);
        let (at, st) = col(&|r| r.actual[2]);
        let (ep, sep) =
            col(&|r| ((r.actual[0] - r.planned[0]).powi(2) + (r.actual[1] - r.planned[1]).powi(2)).sqrt());
        let (et, set) = col(&|r| (r.actual[2] - r.planned[2]).abs());
        let (ratio, sratio) = col(&|r| {
            let d = |v: &[f64; 3]| (v[0] * v[0] + v[1] * v[1]).sqrt();
            if d(&r.planned) > 0.05 {
                d(&r.actual) / d(&r.planned)
            } else {
                f64::NAN
            }
        });
        println!(
            "{name}: {} runs, {} fell | planned ({px:+.3} {py:+.3} {pt:+.3}) actual x {ax:+.3}±{sx:.3} y {ay:+.3}±{sy:.3} θ {at:+.3}±{st:.3} | position error {ep:.3}±{sep:.3} m, heading error {et:.3}±{set:.3} rad, distance ratio {ratio:.3}±{sratio:.3}",
            runs.len(),
            runs.len() - ok.len()
        );
    }
}
