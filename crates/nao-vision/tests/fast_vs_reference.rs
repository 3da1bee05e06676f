//! The fast path (`Tracker::track`) against the exact reference chain on many scenes: the
//! issue allows the same blob bbox within 1 px on at least 99 % of frames; the fast path is
//! exact, so these tests also demand identical blobs on every frame, for several δ, on frames
//! without the object and on frames of random bytes.

mod scenes;

use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};

fn agreement(mode: Mode) -> (usize, usize, usize) {
    let mut labeller = Box::new(Labeller::new());
    let mut tracker: Option<Box<Tracker>> = None;
    let (mut frames, mut agree, mut found) = (0, 0, 0);
    for seed in 0..150u64 {
        let first = scenes::scene(seed, 0);
        let f0 = YuyvFrame::new(&first.yuyv).unwrap();
        let Some(blob) = find_saturated_blob(&f0, BBox::FULL, 120, 100, &mut labeller).unwrap() else {
            continue;
        };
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
                    d(a.bbox.x, b.bbox.x)
                        && d(a.bbox.y, b.bbox.y)
                        && d(a.bbox.w, b.bbox.w)
                        && d(a.bbox.h, b.bbox.h)
                }
                _ => false,
            };
            if !ok && frames < 40 {
                eprintln!(
                    "seed {seed} cube {:?} fast {:?} exact {:?}",
                    s.cube,
                    fast.map(|b| (b.bbox, b.area)),
                    exact.map(|b| (b.bbox, b.area))
                );
            }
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
                        if bad < 4 {
                            let c = nao_vision::color::Chroma::new(u, v).rgb(y);
                            eprintln!(
                                "yuv ({y},{u},{v}) rgb {c:?} hs ({h},{s}) fast {} exact {}",
                                t.fast_value(y, u, v),
                                model.value(h, s)
                            );
                        }
                    }
                }
            }
        }
        assert_eq!(bad, 0, "seed {seed}: {bad} of 2^24 values differ");
    }
}

/// A frame of patches whose colours have small non-zero values (≤ a quarter of the model's
/// largest), on grey: its maximum is none of the model's largest values.
fn faint_frame(t: &Tracker, seed: u64) -> Vec<u8> {
    let mut faint = Vec::new();
    let mut top = 0u8;
    for y in (16..=235u8).step_by(5) {
        for u in (16..=240u8).step_by(7) {
            for v in (16..=240u8).step_by(7) {
                top = top.max(t.fast_value(y, u, v));
            }
        }
    }
    for y in (16..=235u8).step_by(5) {
        for u in (16..=240u8).step_by(7) {
            for v in (16..=240u8).step_by(7) {
                let val = t.fast_value(y, u, v);
                if val > 0 && val <= top / 4 {
                    faint.push((y, u, v));
                }
            }
        }
    }
    let mut bytes = vec![128u8; nao_vision::frame::YUYV_BYTES];
    if faint.is_empty() {
        return bytes;
    }
    let mut rng = scenes::Rng::new(seed + 77);
    for _ in 0..20 {
        let (y, u, v) = faint[(rng.next() % faint.len() as u64) as usize];
        let (x0, y0) = ((rng.next() % 150) as usize * 2, (rng.next() % 220) as usize);
        let (w, h) = (2 + (rng.next() % 10) as usize * 2, 1 + (rng.next() % 20) as usize);
        for yy in y0..(y0 + h).min(240) {
            for xx in (x0..(x0 + w).min(320)).step_by(2) {
                let i = yy * 640 + xx * 2;
                bytes[i..i + 4].copy_from_slice(&[y, u, y, v]);
            }
        }
    }
    bytes
}

/// Identical results (bbox, area, centroid) on every frame: the model's scene with new noise,
/// another scene (often without the object's colour: the mixed-level fallback), random bytes
/// and an all-grey frame, for δ = 0, 5 and 40.
#[test]
fn fast_path_is_identical_to_reference_on_every_frame() {
    let mut labeller = Box::new(Labeller::new());
    let mut tracker: Option<Box<Tracker>> = None;
    let mut frames = 0;
    for seed in 0..40u64 {
        let first = scenes::scene(seed, 0);
        let f0 = YuyvFrame::new(&first.yuyv).unwrap();
        let Some(blob) = find_saturated_blob(&f0, BBox::FULL, 120, 100, &mut labeller).unwrap() else {
            continue;
        };
        let mode = if seed % 2 == 0 { Mode::Separable } else { Mode::Joint };
        let model = ObjectModel::from_patch(&f0, blob.bbox, mode).unwrap();
        let t = match tracker.as_mut() {
            Some(t) => {
                t.set_model(model);
                t
            }
            None => tracker.insert(Box::new(Tracker::new(model, TrackerParams::default()))),
        };
        let mut rng = scenes::Rng::new(seed + 1000);
        let random: Vec<u8> = (0..nao_vision::frame::YUYV_BYTES).map(|_| rng.next() as u8).collect();
        let grey = vec![128u8; nao_vision::frame::YUYV_BYTES];
        let inputs = [
            scenes::scene(seed, 7).yuyv,
            scenes::scene(seed + 500, 1).yuyv,
            random,
            grey,
            faint_frame(t, seed),
        ];
        for bytes in inputs.iter() {
            let f = YuyvFrame::new(bytes).unwrap();
            for delta in [0u8, 5, 40] {
                t.set_params(TrackerParams { delta, min_area: 1 });
                let fast = t.track(&f);
                let exact = t.track_reference(&f);
                assert_eq!(fast, exact, "seed {seed} δ {delta}: fast {fast:?} reference {exact:?}");
                frames += 1;
            }
        }
    }
    assert!(frames >= 300, "only {frames} frames compared");
}

/// Models with many distinct values (random histograms: more than the 14 single-entry levels,
/// so the mixed level and its fallback are exercised) agree with the reference on scenes,
/// faint frames and random bytes.
#[test]
fn fast_path_is_identical_for_rich_models() {
    use nao_vision::histogram::BINS;
    let mut tracker: Option<Box<Tracker>> = None;
    for seed in 0..16u64 {
        let mut rng = scenes::Rng::new(seed + 9000);
        let mut hue = [0f32; BINS];
        let mut sat = [0f32; BINS];
        let mut joint = [[0f32; BINS]; BINS];
        for b in 0..BINS {
            hue[b] = (rng.next() % 1000) as f32;
            sat[b] = (rng.next() % 1000) as f32;
            for cell in joint[b].iter_mut() {
                *cell = (rng.next() % 1000) as f32;
            }
        }
        let mode = if seed % 2 == 0 { Mode::Separable } else { Mode::Joint };
        let model = ObjectModel::from_counts(hue, sat, joint, mode).unwrap();
        let t = match tracker.as_mut() {
            Some(t) => {
                t.set_model(model);
                t
            }
            None => tracker.insert(Box::new(Tracker::new(model, TrackerParams::default()))),
        };
        let random: Vec<u8> = (0..nao_vision::frame::YUYV_BYTES).map(|_| rng.next() as u8).collect();
        let inputs = [scenes::scene(seed, 3).yuyv, faint_frame(t, seed), random];
        for bytes in inputs.iter() {
            let f = YuyvFrame::new(bytes).unwrap();
            for delta in [0u8, 5, 40] {
                t.set_params(TrackerParams { delta, min_area: 1 });
                let (fast, exact) = (t.track(&f), t.track_reference(&f));
                assert_eq!(fast, exact, "seed {seed} δ {delta}");
            }
        }
    }
}
