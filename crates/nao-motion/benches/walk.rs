//! The walking engine's costs: one 10 ms cycle while walking, and construction (the Riccati
//! solve for the preview gains).

use criterion::{criterion_group, criterion_main, Criterion};
use nao_motion::walk::{WalkCommand, WalkEngine, WalkInput, WalkParams};
use std::hint::black_box;

fn cycle(c: &mut Criterion) {
    let mut engine = WalkEngine::new(WalkParams::default()).expect("engine");
    let input = WalkInput {
        command: WalkCommand::new(0.8, 0.2, 0.3),
        gyro: Some([0.01, -0.02]),
        measured_zmp: Some([0.0, 0.01]),
        ..WalkInput::default()
    };
    // into the steady walk first
    for _ in 0..300 {
        engine.cycle(&input).expect("cycle");
    }
    c.bench_function("walk cycle (10 ms step, walking)", |b| {
        b.iter(|| black_box(engine.cycle(black_box(&input)).expect("cycle")))
    });
}

fn construction(c: &mut Criterion) {
    c.bench_function("walk engine construction (Riccati, 4000 iterations)", |b| {
        b.iter(|| black_box(WalkEngine::new(black_box(WalkParams::default())).expect("engine")))
    });
}

criterion_group!(benches, cycle, construction);
criterion_main!(benches);
