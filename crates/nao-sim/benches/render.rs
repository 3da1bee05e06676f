//! Renderer cost per frame: the room with one cube and the robot's arm in view (bowed posture).
//! `cargo bench -p nao-sim`.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use nao_control::robot::{Motion, Robot};
use nao_sim::world::{colour_rgb, Cube, SimParams, World};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cube =
        Cube { position: Vector3::new(0.35, -0.06, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    let mut w = World::new(1, [0.0, 0.0, 0.0], vec![cube], SimParams::kinematic(), false).unwrap();
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    c.bench_function("step_1_15_s_bowed_render_and_physics", |b| {
        b.iter(|| black_box(&mut w).step(1.0 / 15.0))
    });
    // one frame alone: the bottom camera's bowed view (the arm, the hand and the cube in view)
    c.bench_function("render_one_frame", |b| b.iter(|| black_box(black_box(&mut w).render_bottom().len())));
    // the same with the camera moving every frame (the room is re-rendered, no reuse)
    w.set_render_reuse(false);
    c.bench_function("render_one_frame_moving_camera", |b| {
        b.iter(|| black_box(black_box(&mut w).render_bottom().len()))
    });
    w.set_render_reuse(true);
    // and the top camera's view of the same scene
    c.bench_function("render_top_frame", |b| b.iter(|| black_box(black_box(&mut w).render_top().len())));
    // walking: 1/15 s of physics and one motion-blurred frame (the camera moves every frame)
    let cube =
        Cube { position: Vector3::new(0.6, -0.1, 0.025), yaw: 0.0, colour: colour_rgb("red").unwrap() };
    let mut walker = World::new(2, [-0.6, 0.0, 0.0], vec![cube], SimParams::kinematic(), false).unwrap();
    walker.walk_velocity(0.6, 0.0, 0.1);
    walker.step(1.0);
    c.bench_function("step_1_15_s_walking_blurred_frame_and_physics", |b| {
        b.iter(|| black_box(&mut walker).step(1.0 / 15.0))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
