//! The per-frame tracker of §4.3.1: back projection → threshold at the frame's maximum →
//! largest 8-connected blob, on a fixed workspace with no per-frame set-up or allocation.
//!
//! # Fast path and reference path
//!
//! [`Tracker::track`] is what the robot runs. It never converts to RGB or HSV per pixel:
//! when the model is set it fills a table from quantized (Y, U, V) — 5 bits of luma, 6 bits
//! each of chroma, 128 Ki entries of 16 bits — classifying every cell by the exact chain.
//! An entry is `2v + 1` when every (Y, U, V) of the cell has back-projection value `v`, and
//! `2 hi` when the cell is *ambiguous* (its pixels reach several values, at most `hi`); the
//! pixels of ambiguous cells are evaluated exactly, so the fast path is **exact**. The
//! ambiguous cells at the largest bound — the object's edge colours, the ones a frame with
//! the object in view evaluates — are then evaluated triple by triple once (`top.rs`): the
//! uniform ones become exact entries, and the others keep one bit a triple (at that bound
//! or not), so their pixels need a hash probe and a bit instead of the exact chain.
//!
//! A frame costs:
//! 1. one branch-free pass of **one look-up per pixel pair** in a second, coarse table (the
//!    pair's two lumas to 3 and 4 bits, U and V to 4 bits each; 32 Ki entries, indexed in
//!    five 32-bit operations, see [`PAIR_LEN`]): the OR of the thermometer codes of the
//!    fine cells either pixel can fall in (an upper bound of the row's highest level) and
//!    of the codes certainly present (pixels whose coarse band holds a single code). When
//!    the two agree, the row's highest level is known; a level ≥ 2 stands for one entry,
//!    and an odd one `2v + 1` is the row's exact maximum `v` (every other entry of the row
//!    is smaller, so bounded by `v`). Otherwise the bound is only an upper one, and the row
//!    is rescanned exactly (fine table) only if it exceeds the frame's best exact maximum
//!    so far — the rows of the highest bound first, so that the object's rows raise that
//!    maximum before the background's are looked at, and within a row only the pairs whose
//!    pair-table bound exceeds it;
//! 2. on the rows whose bound reaches the threshold, the same pair look-up skips pairs that
//!    cannot reach it (in a loop of its own), and the others get the fine look-up per
//!    pixel, emitting runs straight into the labeller.
//!
//! A scene touches few cells of the tables, so its working set stays in a Geode's 64 KiB L1.
//!
//! [`Tracker::track_reference`] runs the OpenCV-equal chain (HSY → back projection →
//! threshold → labelling); the tests compare the two on every YUV triple and on many
//! rendered and random scenes (identical blobs).

use crate::blob::{Blob, Labeller};
use crate::color::{hue_saturation, Chroma};
use crate::error::VisionError;
use crate::frame::{BBox, YuyvFrame, HEIGHT, PIXELS, WIDTH};
use crate::histogram::{Mode, ObjectModel, BINS, HUE_BIN};
use core::mem::MaybeUninit;
use core::ptr::addr_of_mut;

mod index;
mod scan;
mod table;
mod top;

use index::*;
use top::TopCells;

/// Luma bits of the fast-path table.
pub const LUT_Y_BITS: u32 = 5;
/// Chroma bits (each of U and V) of the fast-path table.
pub const LUT_UV_BITS: u32 = 6;
/// Entries of the fast-path table.
pub const LUT_LEN: usize = 1 << (LUT_Y_BITS + 2 * LUT_UV_BITS);
/// Low bit of a table entry: set when the cell's value is exact (`2v + 1`), clear when the
/// cell is ambiguous (`2 hi`, `hi` bounding its pixels' values).
const EXACT: u16 = 1;
/// Levels of the pass-1 thermometer code: 0 (value 0), 1 (every other entry), and one
/// level for each of the 14 largest distinct entries.
const LEVELS: usize = 16;
/// Entries of the pass-1 pair table, indexed by a pixel pair's coarse cell: the top 3 bits
/// of its first luma (index bits 0..3), the top 4 of its second luma (3..7), of U (7..11) and
/// of V (11..15) — the layout a mask, a copy shifted 12 bits up, an OR and a shift make of
/// the pair's word (`Y0 | U << 8 | Y1 << 16 | V << 24`).
pub const PAIR_LEN: usize = 1 << 15;
/// Fine luma cells (of [`LUT_Y_BITS`]) in a coarse band of the first pixel (3 bits) and of
/// the second (4 bits).
const BAND0: usize = 1 << (LUT_Y_BITS - 3);
const BAND1: usize = 1 << (LUT_Y_BITS - 4);
/// Fine chroma cells (of [`LUT_UV_BITS`]) along U and V in a coarse chroma cell (4 bits).
const CHROMA4: usize = 1 << (LUT_UV_BITS - 4);
/// Bytes of a row's span: sixteen pixel pairs, the step of pass 1 (32 bytes cost the
/// i586 build 10 k instructions a frame more: twice the steps, and pass 2 skips little more).
const SPAN_BYTES: usize = 64;
/// Spans of a row.
const SPANS: usize = 2 * WIDTH / SPAN_BYTES;
/// 32-bit words of a one-bit-a-row set of the frame's rows.
const ROW_WORDS: usize = HEIGHT.div_ceil(32);
/// Base hue/saturation margin (8-bit units) added to the range seen at a cell's corners; it
/// grows for dark and weakly coloured cells, where one unit of R, G or B moves H and S most
/// (H by ≈ 30 / spread, S by ≈ 255 / V), to cover rounding and clipping inside the cell.
const CELL_MARGIN: i32 = 2;
/// Below this RGB spread (max − min) at any corner, the hue of a cell is taken as unknown.
const GREY_SPREAD: i32 = 24;

/// Tracking parameters (spec §4).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TrackerParams {
    /// Keep pixels with back projection ≥ max − δ (§4.3.1 keeps only the maximum: δ = 0).
    pub delta: u8,
    /// Blobs smaller than this are ignored (§5.1: 500 px).
    pub min_area: u32,
}

impl Default for TrackerParams {
    fn default() -> Self {
        Self { delta: 0, min_area: 1 }
    }
}

/// The tracker: an object model, its fast-path table and the labelling workspace.
///
/// About 0.87 MB (`size_of`, see `docs/performance.md`); build it once (in a
/// `Box` or a `static`) and reuse it every frame.
pub struct Tracker {
    model: ObjectModel,
    params: TrackerParams,
    lut: [u16; LUT_LEN],
    /// Per coarse pair cell (see [`PAIR_LEN`]): in the low half, the OR of the thermometer
    /// codes `(1 << level) - 1` of every fine cell either pixel can fall in (an upper bound
    /// of the pair's levels); in the high half, the OR of the codes of the pixels whose band
    /// holds one code only (levels the pair certainly has). See [`Tracker::track`].
    pairs: [u32; PAIR_LEN],
    /// The largest entry of each level (levels ≥ 2 hold exactly one entry).
    level_entry: [u16; LEVELS],

    /// The ambiguous cells at the table's top bound, known exactly (see [`top`]).
    top: TopCells,
    row_bound: [u16; HEIGHT],
    /// Per row and span of [`SPAN_BYTES`] (sixteen pixel pairs), the OR of its pairs'
    /// pair-table entries (pass 1's bounds of its levels), for pass 2's skip.
    span_bound: [[u32; SPANS]; HEIGHT],
    labeller: Labeller,
    /// The last tracked frame's maximum back projection (0 before the first).
    peak: u8,
}

impl Tracker {
    /// A tracker for `model`. Builds the fast-path table (≈ 1 M evaluations of the exact chain).
    ///
    /// The value is 0.87 MB: moved into a `Box` it may pass through the stack, so prefer
    /// [`Tracker::init_in`] (a `static` or a heap slot).
    pub fn new(model: ObjectModel, params: TrackerParams) -> Self {
        let mut slot = MaybeUninit::uninit();
        Self::init_in(&mut slot, model, params);
        // SAFETY: `init_in` initialised every field.
        unsafe { slot.assume_init() }
    }

    /// Initialises a tracker for `model` in place in `slot` and returns it: the tables are
    /// filled where they lie, so no 0.87 MB value passes through the stack (its deepest
    /// frame is the table build's, a few kilobytes; a test builds one on a 64 KiB thread). `slot` can be a
    /// `Box::<Tracker>::new_uninit()` (a std user's heap slot) or, on the robot, a
    /// `static` in `.bss`:
    ///
    /// ```
    /// use core::mem::MaybeUninit;
    /// use nao_vision::{histogram::{BINS, Mode}, ObjectModel, Tracker, TrackerParams};
    /// let mut hue = [0.0f32; BINS];
    /// hue[0] = 1.0;
    /// let model = ObjectModel::from_counts(hue, hue, [[1.0; BINS]; BINS], Mode::Separable).unwrap();
    /// let mut slot = Box::<Tracker>::new_uninit();
    /// let tracker: &mut Tracker = Tracker::init_in(&mut slot, model, TrackerParams::default());
    /// assert_eq!(tracker.params(), TrackerParams::default());
    /// ```
    pub fn init_in(
        slot: &mut MaybeUninit<Tracker>,
        model: ObjectModel,
        params: TrackerParams,
    ) -> &mut Tracker {
        let p = slot.as_mut_ptr();
        // SAFETY: `p` comes from a `&mut MaybeUninit<Tracker>`, so it is valid and aligned
        // for writes of one `Tracker`; `addr_of_mut!` takes each field's address without
        // reading it. The two integer tables are zeroed in place (all-zero bytes are a valid
        // integer array; `rebuild_table` fills them below), the labeller is initialised in
        // place, and every other field is written whole.
        unsafe {
            addr_of_mut!((*p).model).write(model);
            addr_of_mut!((*p).params).write(params);
            addr_of_mut!((*p).lut).write_bytes(0, 1);
            addr_of_mut!((*p).pairs).write_bytes(0, 1);
            addr_of_mut!((*p).level_entry).write([0; LEVELS]);
            addr_of_mut!((*p).top).write_bytes(0, 1);
            addr_of_mut!((*p).row_bound).write([0; HEIGHT]);
            addr_of_mut!((*p).span_bound).write([[0; SPANS]; HEIGHT]);
            addr_of_mut!((*p).peak).write(0);
            Labeller::init_in(&mut *addr_of_mut!((*p).labeller).cast::<MaybeUninit<Labeller>>());
        }
        // SAFETY: every field of the slot was initialised above.
        let t = unsafe { slot.assume_init_mut() };
        t.rebuild_table();
        t
    }

    /// Replaces the model in place (no allocation) and rebuilds the table.
    pub fn set_model(&mut self, model: ObjectModel) {
        self.model = model;
        self.rebuild_table();
    }

    /// Specifies the object from a patch of a frame (§4.2) and replaces the model.
    pub fn specify(&mut self, frame: &YuyvFrame<'_>, bbox: BBox, mode: Mode) -> Result<(), VisionError> {
        let m = ObjectModel::from_patch(frame, bbox, mode)?;
        self.set_model(m);
        Ok(())
    }

    /// The model in use.
    pub fn model(&self) -> &ObjectModel {
        &self.model
    }

    /// The maximum back projection of the last frame [`Tracker::track`] or
    /// [`Tracker::track_reference`] ran on (0 before the first): the level it thresholded at
    /// (with δ = 0). The model is normalised so that its largest bin is 255, so a frame in
    /// which the object is out of view peaks low (the floor's best match), and its "largest
    /// blob at the maximum" is not the object (§4.3.1 keeps the maximum whatever it is).
    pub fn last_peak(&self) -> u8 {
        self.peak
    }

    /// The parameters in use.
    pub fn params(&self) -> TrackerParams {
        self.params
    }

    /// Sets the parameters.
    pub fn set_params(&mut self, params: TrackerParams) {
        self.params = params;
    }

    /// The exact chain's value of one (Y, U, V), out of line: rare, and kept out of the
    /// scanning loops' registers.
    #[inline(never)]
    fn exact_value(&self, luma: u8, u: u8, v: u8) -> u8 {
        let (h, s) = hue_saturation(luma, &Chroma::new(u, v));
        self.model.value(h, s)
    }

    /// The exact value of one pixel, from the table when its cell is unambiguous.
    #[inline(always)]
    fn pixel_value(&self, luma: u8, u: u8, v: u8, uv: usize) -> u8 {
        let e = self.lut[lut_index(luma, uv)];
        if e & EXACT != 0 {
            (e >> 1) as u8
        } else {
            let (h, s) = hue_saturation(luma, &Chroma::new(u, v));
            self.model.value(h, s)
        }
    }

    /// How many pixels of a frame fall in ambiguous cells (computed exactly), for measurements.
    pub fn ambiguous_pixels(&self, frame: &YuyvFrame<'_>) -> usize {
        let mut n = 0;
        for px in frame.bytes().chunks_exact(4) {
            let uv = lut_uv(px[1], px[3]);
            n += (self.lut[lut_index(px[0], uv)] & EXACT == 0) as usize;
            n += (self.lut[lut_index(px[2], uv)] & EXACT == 0) as usize;
        }
        n
    }

    /// The share of table cells that are ambiguous (for measurements).
    pub fn ambiguous_cell_fraction(&self) -> f64 {
        self.lut.iter().filter(|&&e| e & EXACT == 0).count() as f64 / LUT_LEN as f64
    }

    /// The fast-path back-projection value of one (Y, U, V) (for measurements and tests).
    pub fn fast_value(&self, y: u8, u: u8, v: u8) -> u8 {
        self.pixel_value(y, u, v, lut_uv(u, v))
    }

    /// The exact reference path: OpenCV-equal back projection, threshold and labelling.
    pub fn track_reference(&mut self, frame: &YuyvFrame<'_>) -> Option<Blob> {
        // two passes of the exact chain (no frame-sized buffer): the maximum, then the blobs
        let value = |x: usize, y: usize| {
            let (luma, u, v) = frame.yuv(x, y);
            let (h, s) = hue_saturation(luma, &Chroma::new(u, v));
            self.model.value(h, s)
        };
        let mut max = 0u8;
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                max = max.max(value(x, y));
            }
        }
        self.peak = max;
        if max == 0 {
            return None;
        }
        let threshold = max.saturating_sub(self.params.delta).max(1);
        let (model, min_area) = (&self.model, self.params.min_area);
        self.labeller.label_region(
            BBox::FULL,
            |x, y| {
                let (luma, u, v) = frame.yuv(x, y);
                let (h, s) = hue_saturation(luma, &Chroma::new(u, v));
                model.value(h, s) >= threshold
            },
            min_area,
        )
    }

    /// Thresholds a back projection at its maximum (≥ max − δ) and returns the largest blob.
    pub fn label_back_projection(&mut self, bp: &[u8; PIXELS]) -> Option<Blob> {
        let max = bp.iter().copied().max().unwrap_or(0);
        if max == 0 {
            return None;
        }
        let threshold = max.saturating_sub(self.params.delta).max(1);
        self.labeller.label_region(BBox::FULL, |x, y| bp[y * WIDTH + x] >= threshold, self.params.min_area)
    }

    /// The exact back projection of a frame into `out` (76,800 bytes).
    pub fn back_project(&self, frame: &YuyvFrame<'_>, out: &mut [u8]) -> Result<(), VisionError> {
        self.model.back_project(frame, out)
    }

    /// The fast-path back projection (the table's values) of a frame into `out`.
    pub fn back_project_fast(&self, frame: &YuyvFrame<'_>, out: &mut [u8]) -> Result<(), VisionError> {
        if out.len() != PIXELS {
            return Err(VisionError::BufferSize {
                what: "back projection",
                expected: PIXELS,
                got: out.len(),
            });
        }
        for (px, o) in frame.bytes().chunks_exact(4).zip(out.chunks_exact_mut(2)) {
            let uv = lut_uv(px[1], px[3]);
            o[0] = self.pixel_value(px[0], px[1], px[3], uv);
            o[1] = self.pixel_value(px[2], px[1], px[3], uv);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
