//! One simulated second of the rigid-body Nao walking (vx = 1) with the nao-motion engine:
//! 100 walker cycles (engine + 5 physics steps of 2 ms each).

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Isometry3;
use nao_motion::walk::WalkCommand;
use nao_sim::dynamic::walker::{Walker, WalkerParams};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;

fn walk_one_second(c: &mut Criterion) {
    let model = RobotModel::nao_v33();
    let dp = DynamicParams::default();
    let mut world = room_world(&dp, 20.0).unwrap();
    let q = standing(&model);
    let mut nao = DynamicNao::insert(&mut world, &model, dp, &q, &Isometry3::identity(), 1).unwrap();
    let mut walker = Walker::new(&model, WalkerParams::default(), &q).unwrap();
    let cmd = WalkCommand::new(1.0, 0.0, 0.0);
    for _ in 0..300 {
        walker.cycle(&mut nao, &mut world, cmd).unwrap();
    }
    let mut g = c.benchmark_group("dynamic_walk");
    g.sample_size(10);
    g.bench_function("walk_1s_vx1", |b| {
        b.iter(|| {
            for _ in 0..100 {
                walker.cycle(&mut nao, &mut world, cmd).unwrap();
            }
            assert!(!nao.fallen());
        })
    });
    g.finish();
}

criterion_group!(benches, walk_one_second);
criterion_main!(benches);
