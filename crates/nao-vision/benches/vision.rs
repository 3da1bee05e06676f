//! Per-frame costs at 320x240: conversion, back projection, threshold + labelling, track().
//! `cargo bench -p nao-vision`. Instruction counts: `scripts/callgrind_vision.sh`.

use criterion::{criterion_group, criterion_main, Criterion};
use nao_vision::frame::{HSY_BYTES, PIXELS, YUYV_BYTES};
use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};
use std::hint::black_box;

#[path = "scene.rs"]
mod scene;
use scene::scene;

fn bench(c: &mut Criterion) {
    let bytes = scene();
    let frame = YuyvFrame::new(&bytes).unwrap();
    let mut labeller = Box::new(Labeller::new());
    let blob = find_saturated_blob(&frame, BBox::FULL, 120, 500, &mut labeller).unwrap().unwrap();
    for mode in [Mode::Separable, Mode::Joint] {
        let model = ObjectModel::from_patch(&frame, blob.bbox, mode).unwrap();
        let mut tracker = Box::new(Tracker::new(model.clone(), TrackerParams::default()));
        let mut hsy = vec![0u8; HSY_BYTES];
        let mut bp = vec![0u8; PIXELS];
        let name = format!("{mode:?}").to_lowercase();
        c.bench_function(&format!("{name}/convert_yuyv_to_hsy"), |b| {
            b.iter(|| nao_vision::color::yuyv_to_hsy(black_box(&frame), &mut hsy))
        });
        c.bench_function(&format!("{name}/back_project_reference"), |b| {
            b.iter(|| model.back_project(black_box(&frame), &mut bp))
        });
        c.bench_function(&format!("{name}/back_project_table"), |b| {
            b.iter(|| tracker.back_project_fast(black_box(&frame), &mut bp))
        });
        model.back_project(&frame, &mut bp).unwrap();
        let bp_arr: Box<[u8; PIXELS]> = bp.clone().into_boxed_slice().try_into().unwrap();
        c.bench_function(&format!("{name}/threshold_and_label"), |b| {
            b.iter(|| tracker.label_back_projection(black_box(&bp_arr)))
        });
        c.bench_function(&format!("{name}/track"), |b| b.iter(|| tracker.track(black_box(&frame))));
        c.bench_function(&format!("{name}/track_reference"), |b| {
            b.iter(|| tracker.track_reference(black_box(&frame)))
        });
    }
    c.bench_function("memcpy_frame", |b| {
        let mut dst = vec![0u8; YUYV_BYTES];
        b.iter(|| dst.copy_from_slice(black_box(&bytes)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
