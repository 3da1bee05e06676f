//! Renderer cost per frame: the room with one cube and the robot's arm in view (bowed posture).
//! `cargo bench -p nao-sim`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use nao_control::robot::{Motion, Robot};
use nao_sim::world::{colour_rgb, Cube, SimParams, World};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cube = Cube { position: Vector3::new(0.35, -0.06, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    let mut w = World::new(1, [0.0, 0.0, 0.0], vec![cube], SimParams::default(), false);
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    c.bench_function("render_bowed_view_with_arm_and_cube", |b| b.iter(|| black_box(&mut w).step(1.0 / 15.0)));
}

criterion_group!(benches, bench);
criterion_main!(benches);
