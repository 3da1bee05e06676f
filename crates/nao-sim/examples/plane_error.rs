//! Where the controller's floor and virtual-thumb errors come from (issue 14): for each
//! uncertainty source on its own (every other source and sensor noise off), and for all of
//! them, the errors of the controller's estimates when BowDown ends
//! ([`nao_sim::trial::bowed_estimate_errors`], the moment a trial's grasp starts) over seeded
//! robots, mean ± sd; and the plane error once the robot has rested 3 s more (the rigid-body
//! robot still rocks when the bow ends, and its inertial board's angle with it).
//!
//! `cargo run --release -p nao-sim --example plane_error -- [kinematic|dynamic] [robots] [first seed]`
//! (defaults: kinematic, 50 robots, seed 1). The cameras' calibration and mounting do not
//! enter these two errors (the floor comes from the legs or the inertial board, the thumb from
//! the arm's forward kinematics) and are left out.
mod common;

use nalgebra::Vector3;
use nao_sim::trial::{bowed_estimate_errors, estimate_errors};
use nao_sim::world::{Cube, PhysicsMode, SimParams, VariationParams, World};

const THUMB: [f64; 3] = [0.00295, -0.00305, -0.04205];

fn quiet(mut sim: SimParams) -> SimParams {
    sim.variation = VariationParams {
        enabled: true,
        camera_mount_sigma: 0.0,
        camera_shift_sigma: 0.0,
        joint_offset_sigma: 0.0,
        link_sigma: 0.0,
        thumb_sigma: [0.0; 3],
        imu_mount_sigma: 0.0,
        accel_gain_sigma: 0.0,
    };
    sim.body.encoder_sigma = 0.0;
    sim.dynamic.encoder_noise = 0.0;
    sim.dynamic.accel_noise = 0.0;
    sim.dynamic.gyro_noise = 0.0;
    sim
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let robots_args = common::Robots::from_args(&args, 50);
    let common::Robots { physics, robots, first } = robots_args;
    let base = robots_args.sim_params();
    let d = base.clone();
    let only = |f: &dyn Fn(&mut SimParams)| {
        let mut s = quiet(base.clone());
        f(&mut s);
        s
    };
    let mut cases: Vec<(&str, SimParams)> = vec![
        ("all sources", base.clone()),
        ("none", quiet(base.clone())),
        ("joint offsets", only(&|s| s.variation.joint_offset_sigma = d.variation.joint_offset_sigma)),
        ("link lengths", only(&|s| s.variation.link_sigma = d.variation.link_sigma)),
        ("thumb (Table 2.3)", only(&|s| s.variation.thumb_sigma = d.variation.thumb_sigma)),
        (
            "encoder noise",
            only(&|s| {
                s.body.encoder_sigma = d.body.encoder_sigma;
                s.dynamic.encoder_noise = d.dynamic.encoder_noise;
            }),
        ),
    ];
    if physics == PhysicsMode::Dynamic {
        cases.push(("board mounting", only(&|s| s.variation.imu_mount_sigma = d.variation.imu_mount_sigma)));
        cases.push((
            "accelerometer gains",
            only(&|s| s.variation.accel_gain_sigma = d.variation.accel_gain_sigma),
        ));
        cases.push((
            "inertial noise",
            only(&|s| {
                s.dynamic.accel_noise = d.dynamic.accel_noise;
                s.dynamic.gyro_noise = d.dynamic.gyro_noise;
            }),
        ));
    }
    println!("{physics:?} world, {robots} robots from seed {first}: errors when BowDown ends");
    println!("| source | plane error, ° | thumb error, mm | plane error 3 s later, ° | failed |");
    println!("|---|---|---|---|---|");
    for (name, sim) in cases {
        let (mut planes, mut thumbs, mut rested, mut failed) = (Vec::new(), Vec::new(), Vec::new(), 0);
        for seed in first..first + robots {
            let cube =
                Cube { position: Vector3::new(0.5, 0.0, 0.025), yaw: 0.3, colour: [25.0, 55.0, 190.0] };
            let Ok(mut w) = World::new(seed, [0.0, 0.0, 0.0], vec![cube], sim.clone(), false) else {
                failed += 1;
                continue;
            };
            w.step(0.5);
            match bowed_estimate_errors(&mut w, THUMB) {
                Ok(Some((p, t))) if !w.fallen() => {
                    planes.push(p);
                    thumbs.push(t);
                    w.step(3.0);
                    if let Some((r, _)) = estimate_errors(&w, THUMB) {
                        rested.push(r);
                    }
                }
                _ => failed += 1,
            }
        }
        let (pm, ps) = mean_sd(&planes);
        let (tm, ts) = mean_sd(&thumbs);
        let (rm, rs) = mean_sd(&rested);
        println!("| {name} | {pm:.2} ± {ps:.2} | {tm:.2} ± {ts:.2} | {rm:.2} ± {rs:.2} | {failed} |");
    }
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}
