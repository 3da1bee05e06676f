//! The fast path (`Tracker::track`) against the exact reference chain on many scenes: the
//! issue requires the same blob bbox within 1 px on at least 99 % of frames.

mod scenes;

use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};

fn agreement(mode: Mode) -> (usize, usize, usize) {
    let mut labeller = Box::new(Labeller::new());
    let mut tracker: Option<Box<Tracker>> = None;
    let (mut frames, mut agree, mut found) = (0, 0, 0);
    for seed in 0..150u64 {
        let first = scenes::scene(seed, 0);
        let f0 = YuyvFrame::new(&first.yuyv).unwrap();
        let Some(blob) = find_saturated_blob(&f0, BBox::FULL, 120, 100, &mut labeller).unwrap() else { continue };
        found += 1;
        let model = ObjectModel::from_patch(&f0, blob.bbox, mode).unwrap();
        let t = match tracker.as_mut() {
            Some(t) => {
                t.set_model(model);
                t
            }
            None => tracker.insert(Box::new(Tracker::new(model, TrackerParams { delta: 0, min_area: 1 }))),
        };
        for noise in 1..3u64 {
            let s = scenes::scene(seed, noise);
            let f = YuyvFrame::new(&s.yuyv).unwrap();
            let fast = t.track(&f);
            let exact = t.track_reference(&f);
            frames += 1;
            let ok = match (fast, exact) {
                (None, None) => true,
                (Some(a), Some(b)) => {
                    let d = |p: u16, q: u16| (p as i32 - q as i32).abs() <= 1;
                    d(a.bbox.x, b.bbox.x) && d(a.bbox.y, b.bbox.y) && d(a.bbox.w, b.bbox.w) && d(a.bbox.h, b.bbox.h)
                }
                _ => false,
            };
            if !ok && frames < 40 { eprintln!("seed {seed} cube {:?} fast {:?} exact {:?}", s.cube, fast.map(|b| (b.bbox, b.area)), exact.map(|b| (b.bbox, b.area))); }
            agree += ok as usize;
        }
    }
    (frames, agree, found)
}

#[test]
fn fast_path_matches_reference_on_99_percent_of_frames() {
    for mode in [Mode::Separable, Mode::Joint] {
        let (frames, agree, found) = agreement(mode);
        eprintln!("{mode:?}: {agree}/{frames} frames agree (cube specified in {found}/150 scenes)");
        assert!(found >= 140, "the saturated cube should be found in nearly every scene");
        assert!(agree as f64 >= 0.99 * frames as f64, "{mode:?}: only {agree}/{frames} frames agree");
    }
}

/// Exhaustive proof of exactness for several models: every one of the 2²⁴ (Y, U, V) values
/// gets the same value from the fast table as from the reference chain.
#[test]
fn fast_values_equal_reference_for_every_yuv() {
    let mut labeller = Box::new(Labeller::new());
    for (seed, mode) in [(3u64, Mode::Separable), (4, Mode::Joint), (9, Mode::Separable), (17, Mode::Joint)] {
        let sc = scenes::scene(seed, 0);
        let f = YuyvFrame::new(&sc.yuyv).unwrap();
        let blob = find_saturated_blob(&f, BBox::FULL, 120, 100, &mut labeller).unwrap().unwrap();
        let model = ObjectModel::from_patch(&f, blob.bbox, mode).unwrap();
        let t = Box::new(Tracker::new(model.clone(), TrackerParams::default()));
        eprintln!("seed {seed} {mode:?}: ambiguous cells {:.1} %", 100.0 * t.ambiguous_cell_fraction());
        let mut bad = 0u64;
        for y in 0..=255u8 {
            for u in 0..=255u8 {
                for v in 0..=255u8 {
                    let (h, s) = nao_vision::color::yuv_to_hs(y, u, v);
                    if t.fast_value(y, u, v) != model.value(h, s) {
                        bad += 1;
                        if bad < 4 { let c = nao_vision::color::Chroma::new(u, v).rgb(y); eprintln!("yuv ({y},{u},{v}) rgb {c:?} hs ({h},{s}) fast {} exact {}", t.fast_value(y, u, v), model.value(h, s)); }
                    }
                }
            }
        }
        assert_eq!(bad, 0, "seed {seed}: {bad} of 2^24 values differ");
    }
}
