//! The dynamic Nao's cost: one physics step of the standing robot (rapier's `step` of the
//! world: 27 bodies, 26 impulse joints with motors, the floor), one 10 ms robot cycle (the
//! substeps, the motors and the sensors), one simulated second of standing, and one simulated
//! second of the whole dynamic World standing with the bottom camera rendering at 15 fps.
//! `cargo bench -p nao-sim --bench dynamic`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Vector3};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::{colour_rgb, standing, Cube, PhysicsMode, SimParams, World};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let model = RobotModel::nao_v33();
    let q = standing(&model);
    let params = DynamicParams::default();
    let mut world = room_world(&params, 1.0).expect("world");
    let mut nao =
        DynamicNao::insert(&mut world, &model, params, &q, &Isometry3::identity(), 1).expect("robot");
    nao.set_targets(&q).expect("targets");
    // settled on its soles
    for _ in 0..100 {
        nao.cycle(&mut world).expect("cycle");
    }
    c.bench_function("dynamic_physics_step_standing", |b| b.iter(|| black_box(&mut world).step()));
    c.bench_function("dynamic_cycle_10ms_standing", |b| {
        b.iter(|| black_box(&mut nao).cycle(black_box(&mut world)).expect("cycle"))
    });
    let mut g = c.benchmark_group("dynamic_long");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("dynamic_one_simulated_second_standing", |b| {
        b.iter(|| {
            for _ in 0..100 {
                nao.cycle(&mut world).expect("cycle");
            }
        })
    });
    let p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    let cube =
        Cube { position: Vector3::new(0.35, -0.06, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    let mut w = World::new(1, [0.0, 0.0, 0.0], vec![cube], p, false).expect("world");
    w.step(1.0);
    g.bench_function("world_stand_1s_rendering", |b| b.iter(|| black_box(&mut w).step(1.0)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
