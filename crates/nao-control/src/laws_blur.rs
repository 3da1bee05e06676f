//! The head law's bounded step against the tracker. A frame taken while the camera turns
//! blends the views of the frame's start and end (the simulator's exposure is their mean,
//! `nao-sim` `render::sensor::rgb_to_yuyv_blend`). When the cube's two views overlap, the
//! overlap keeps the cube's own colour and the tracker (threshold at the frame's maximum,
//! §4.3.1) finds it there; when they do not, every cube pixel is half floor, and the frame's
//! maximum is no longer on the cube. The cube here is 40 px wide, as at the walk's usual
//! start (blobs of 1517–1560 px at 0.55 m, `examples/walk_lost.rs`).

extern crate std;
use super::*;
use crate::params::ControlParams;
use nao_geom::camera::BOTTOM_CAMERA_V33;
use nao_vision::frame::{HEIGHT, WIDTH};
use nao_vision::{BBox, Blob, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};
use std::boxed::Box;
use std::vec::Vec;

/// Grey floor, (Y, U, V).
const FLOOR: [u8; 3] = [110, 128, 128];
/// A saturated red cube, (Y, U, V) of RGB (220, 40, 30).
const CUBE: [u8; 3] = [93, 93, 219];
/// The cube's width and height in the image, px (even: whole YUYV pairs).
const CUBE_PX: usize = 40;
/// The cube's top-left corner before the head turns (left of the target pixel, as found by a
/// search pose), px.
const START: (usize, usize) = (40, 100);

/// A frame with the cube's top-left corner at (x0, y0).
fn frame_with_cube(x0: usize, y0: usize) -> Vec<u8> {
    let mut bytes = std::vec![0u8; WIDTH * HEIGHT * 2];
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let inside = (x0..x0 + CUBE_PX).contains(&x) && (y0..y0 + CUBE_PX).contains(&y);
            let c = if inside { CUBE } else { FLOOR };
            let i = (y * WIDTH + x) * 2;
            bytes[i] = c[0];
            bytes[i + 1] = if x % 2 == 0 { c[1] } else { c[2] };
        }
    }
    bytes
}

/// What the tracker finds in the frame taken while the head turns by `step` rad towards the
/// cube (yaw only): the cube's image moves by fx · tan(step) px (at the image centre), and
/// the frame is the mean of the two views. Also returns the cube's end position.
fn tracked_while_turning(step: f64) -> (Option<Blob>, usize) {
    let sharp = frame_with_cube(START.0, START.1);
    let bbox = BBox::from_i64(START.0 as i64, START.1 as i64, CUBE_PX as i64, CUBE_PX as i64).unwrap();
    let model = ObjectModel::from_patch(&YuyvFrame::new(&sharp).unwrap(), bbox, Mode::Separable).unwrap();
    let mut tracker = Box::new(Tracker::new(model, TrackerParams::default()));
    let shift = BOTTOM_CAMERA_V33.intrinsics.fx * libm::tan(step);
    let end = START.0 + 2 * (shift / 2.0).round() as usize;
    let moved = frame_with_cube(end, START.1);
    let blurred: Vec<u8> =
        sharp.iter().zip(&moved).map(|(&a, &b)| (a as u16 + b as u16).div_ceil(2) as u8).collect();
    (tracker.track(&YuyvFrame::new(&blurred).unwrap()), end)
}

/// The step eq. 4.1 asks for the cube at [`START`] is several times the bound; the bounded step
/// keeps the cube's blob (on the cube's view at the frame's end), the whole step loses it.
#[test]
fn the_tracker_keeps_a_cube_that_moves_by_the_bounded_step() {
    let p = ControlParams::default();
    let center = ((START.0 + CUBE_PX / 2) as f64, (START.1 + CUBE_PX / 2) as f64);
    let sensed = (1.047, 0.0);
    let bounded = head_and_walk(&BOTTOM_CAMERA_V33, center, Some(CUBE_PX as f64), sensed, &p.head, &p.walk);
    let (blob, end) = tracked_while_turning(bounded.head.0 - sensed.0);
    let blob = blob.expect("the bounded step keeps a blob");
    let on_cube = |b: &Blob, x0: usize| {
        (x0 as f64..(x0 + CUBE_PX) as f64).contains(&b.center.0)
            && (START.1 as f64..(START.1 + CUBE_PX) as f64).contains(&b.center.1)
    };
    assert!(on_cube(&blob, end), "blob at {:?}, cube from x = {end}", blob.center);
    let full = head_control(&BOTTOM_CAMERA_V33, Pixel::new(center.0, center.1), &p.head).unwrap();
    let (lost, end) = tracked_while_turning(full.0);
    assert!(lost.is_none_or(|b| !on_cube(&b, end)), "the whole step of {} rad: {lost:?}", full.0);
}
