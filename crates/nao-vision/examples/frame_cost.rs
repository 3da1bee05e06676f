//! Runs one stage of the vision pipeline `n` times on a room-like scene, for instruction
//! counting under callgrind (see `scripts/callgrind_vision.sh`):
//! `frame_cost <stage> <n>` with stage in convert | back_project | label | track | track_reference | none.

use nao_vision::frame::{HSY_BYTES, PIXELS, YUYV_BYTES};
use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};
use std::hint::black_box;

fn scene() -> Vec<u8> {
    let mut b = vec![0u8; YUYV_BYTES];
    let mut state = 12345u32;
    for y in 0..240usize {
        for x in (0..320usize).step_by(2) {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            let n = (state >> 28) as u8;
            let i = y * 640 + x * 2;
            let px = if y < 30 {
                [200 + n, 127, 201 + n, 129]
            } else if (180..220).contains(&x) && (130..165).contains(&y) {
                [60 + n, 200 + (n & 3), 62 + n, 110]
            } else {
                [118 + n, 122, 120 + n, 134]
            };
            b[i..i + 4].copy_from_slice(&px);
        }
    }
    b
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let stage = args.get(1).map(String::as_str).unwrap_or("track");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let bytes = scene();
    let frame = YuyvFrame::new(&bytes).unwrap();
    let mut labeller = Box::new(Labeller::new());
    let blob = find_saturated_blob(&frame, BBox::FULL, 120, 500, &mut labeller).unwrap().unwrap();
    let model = ObjectModel::from_patch(&frame, blob.bbox, Mode::Separable).unwrap();
    let mut tracker = Box::new(Tracker::new(model.clone(), TrackerParams::default()));
    let mut hsy = vec![0u8; HSY_BYTES];
    let mut bp: Box<[u8; PIXELS]> = vec![0u8; PIXELS].into_boxed_slice().try_into().unwrap();
    model.back_project(&frame, &mut bp[..]).unwrap();
    let mut sink = 0usize;
    if stage == "stats" {
        println!("ambiguous pixels {} of 76800; rows at max: see track", tracker.ambiguous_pixels(&frame));
        println!("blob {:?}", tracker.track(&frame));
    }
    for _ in 0..n {
        match stage {
            "convert" => nao_vision::color::yuyv_to_hsy(black_box(&frame), &mut hsy).unwrap(),
            "back_project" => model.back_project(black_box(&frame), &mut bp[..]).unwrap(),
            "label" => sink += tracker.label_back_projection(black_box(&bp)).map_or(0, |b| b.area as usize),
            "track" => sink += tracker.track(black_box(&frame)).map_or(0, |b| b.area as usize),
            "track_reference" => sink += tracker.track_reference(black_box(&frame)).map_or(0, |b| b.area as usize),
            _ => {}
        }
    }
    black_box(sink);
}
