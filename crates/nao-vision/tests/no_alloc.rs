//! Proof that the per-frame path does not allocate: a counting global allocator around
//! `Tracker::track`, `find_saturated_blob` and `hand_check` (one test in this file, so no other
//! test thread allocates meanwhile).

mod scenes;

use nao_vision::{
    find_saturated_blob, hand_check, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame,
};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

#[test]
fn per_frame_path_does_not_allocate() {
    let scene = scenes::scene(5, 0);
    let frames: Vec<Vec<u8>> = (1..6).map(|n| scenes::scene(5, n).yuyv).collect();
    let f0 = YuyvFrame::new(&scene.yuyv).unwrap();
    let mut labeller = Box::new(Labeller::new());
    let blob = find_saturated_blob(&f0, BBox::FULL, 120, 100, &mut labeller).unwrap().unwrap();
    let model = ObjectModel::from_patch(&f0, blob.bbox, Mode::Separable).unwrap();
    let mut tracker = Box::new(Tracker::new(model, TrackerParams::default()));

    let region = Region::new(GLOBAL);
    let mut found = 0;
    for bytes in &frames {
        let f = YuyvFrame::new(bytes).unwrap();
        found += tracker.track(&f).is_some() as usize;
        found += find_saturated_blob(&f, BBox::FULL, 120, 100, &mut labeller).unwrap().is_some() as usize;
        found += hand_check(&f, BBox::new(100, 100, 120, 100), 120, 50, &mut labeller).unwrap().held as usize;
        tracker.specify(&f, blob.bbox, Mode::Joint).unwrap();
    }
    let stats = region.change();
    assert!(found >= 10, "the path must really run on frames with a cube");
    assert_eq!(stats.allocations, 0, "{stats:?}");
    assert_eq!(stats.reallocations, 0, "{stats:?}");
}
