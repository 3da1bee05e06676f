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

mod scan;
mod table;
mod top;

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

#[inline(always)]
fn lut_index(y: u8, uv: usize) -> usize {
    (((y >> (8 - LUT_Y_BITS)) as usize) << (2 * LUT_UV_BITS) | uv) & (LUT_LEN - 1)
}

#[inline(always)]
fn lut_uv(u: u8, v: u8) -> usize {
    ((u >> (8 - LUT_UV_BITS)) as usize) << LUT_UV_BITS | (v >> (8 - LUT_UV_BITS)) as usize
}

/// The table indices of a pixel pair's two pixels from its little-endian word
/// `Y0 | U << 8 | Y1 << 16 | V << 24`: the layout of [`lut_index`] (Y0's and Y1's top 5 bits at
/// 12..16, U's top 6 at 6..11, V's top 6 at 0..5), in shifts and masks.
#[inline(always)]
fn pair_indices(w: u32) -> (usize, usize) {
    let uv = ((w >> 4) & 0xFC0) | (w >> 26);
    ((((w << 9) & 0x1F000) | uv) as usize, (((w >> 7) & 0x1F000) | uv) as usize)
}

/// The pair table's index of a pixel pair from its little-endian word
/// `Y0 | U << 8 | Y1 << 16 | V << 24`: Y0's top 3 bits, Y1's, U's and V's top 4, side by side
/// in three 32-bit operations (`fold` from [`fold_constant`]). Kept, the four fields sit at
/// bits 5..8, 20..24, 12..16 and 28..32; a copy 12 bits up puts Y0 at 17..20 and U at 24..28,
/// in the gaps around Y1 and V and clear of every kept field, so bits 17..32 of
/// `a | (a << 12)` are the index (no carries, no mask). That fold is one multiply by
/// `1 + (1 << 12)`: the bits it loses above bit 31 are the copy's Y1 and V, which the index
/// does not use. On the i586 build a mask, a multiply and a shift instead of a mask, a copy,
/// a shift, an OR and a shift, and one register fewer of the 7 general ones.
#[inline(always)]
fn pair_cell(w: u32, fold: u32) -> usize {
    ((w & 0xF0F0_F0E0).wrapping_mul(fold) >> 17) as usize
}

/// The multiplier of [`pair_cell`]'s and [`two_cells`]'s fold, `1 + (1 << 12)`, hidden from
/// the optimiser, which would split the multiply back into a copy, a shift and an add.
#[inline(always)]
fn fold_constant() -> u64 {
    core::hint::black_box(0x1001)
}

/// The pair-table indices of the two pixel pairs of an 8-byte chunk, on a 32-bit machine:
/// [`pair_cell`] on each pair word.
#[inline(always)]
#[cfg_attr(target_pointer_width = "64", allow(dead_code))]
fn two_cells_32(c: &[u8; 8], fold: u64) -> (usize, usize) {
    let (a, b) = c.split_at(4);
    let word = |h: &[u8]| u32::from_le_bytes(h.try_into().unwrap_or([0; 4]));
    (pair_cell(word(a), fold as u32), pair_cell(word(b), fold as u32))
}

/// [`two_cells_32`] on a 64-bit machine: [`pair_cell`]'s mask, copy and fold on both pairs
/// of one 64-bit word at once, the fold `a | (a << 12) = a * 0x1001` as one multiply (the
/// low pair's copied Y1 and V land at bits 32..36 and 40..44, clear of the high pair's fields
/// and of its index at 49..64; no field overlaps another, so there are no carries). Five
/// operations for two pairs; the same indices (a unit test checks).
#[inline(always)]
#[cfg_attr(not(target_pointer_width = "64"), allow(dead_code))]
fn two_cells_64(c: &[u8; 8], fold: u64) -> (usize, usize) {
    let t = (u64::from_le_bytes(*c) & 0xF0F0_F0E0_F0F0_F0E0).wrapping_mul(fold);
    ((t >> 17) as usize & (PAIR_LEN - 1), (t >> 49) as usize & (PAIR_LEN - 1))
}

/// The pair-table indices of an 8-byte chunk's two pixel pairs, as the target's word size
/// computes them best (`fold` from [`fold_constant`]).
#[inline(always)]
fn two_cells(c: &[u8; 8], fold: u64) -> (usize, usize) {
    #[cfg(target_pointer_width = "64")]
    return two_cells_64(c, fold);
    #[cfg(not(target_pointer_width = "64"))]
    return two_cells_32(c, fold);
}

/// The tracker: an object model, its fast-path table and the labelling workspace.
///
/// About 0.87 MB (`size_of`, see the README "Performance" section); build it once (in a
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
mod tests {
    extern crate std;
    use super::*;
    use std::boxed::Box;

    /// A small deterministic generator (xorshift) for test words.
    fn words(n: usize) -> impl Iterator<Item = u32> {
        let mut x = 0x9E37_79B9u32;
        (0..n).map(move |_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            x
        })
    }

    #[test]
    fn pair_indices_follow_lut_index() {
        for w in words(100_000) {
            let [y0, u, y1, v] = w.to_le_bytes();
            let uv = lut_uv(u, v);
            assert_eq!(pair_indices(w), (lut_index(y0, uv), lut_index(y1, uv)), "{w:#010x}");
        }
    }

    #[test]
    fn pair_cell_keeps_the_top_bits() {
        for w in words(100_000) {
            let [y0, u, y1, v] = w.to_le_bytes();
            let want = (y0 >> 5) as usize
                | ((y1 >> 4) as usize) << 3
                | ((u >> 4) as usize) << 7
                | ((v >> 4) as usize) << 11;
            assert_eq!(pair_cell(w, fold_constant() as u32), want, "{w:#010x}");
        }
    }

    /// A separable model from a deterministic generator (many distinct values).
    fn rich_model(seed: u32) -> ObjectModel {
        let mut w = words(3 * BINS * BINS).map(move |x| (x ^ seed) % 1000);
        let mut next = || w.next().unwrap_or(1) as f32;
        let (mut hue, mut sat, mut joint) = ([0f32; BINS], [0f32; BINS], [[0f32; BINS]; BINS]);
        for b in 0..BINS {
            hue[b] = next();
            sat[b] = next();
            joint[b].iter_mut().for_each(|c| *c = next());
        }
        ObjectModel::from_counts(hue, sat, joint, Mode::Separable).unwrap()
    }

    #[test]
    fn two_cells_64_equals_32() {
        let mut source = words(usize::MAX);
        for _ in 0..200_000 {
            let (a, b) = (source.next().unwrap_or(0), source.next().unwrap_or(0));
            let c = (a as u64 | (b as u64) << 32).to_le_bytes();
            let fold = fold_constant() as u32;
            let want = (pair_cell(a, fold), pair_cell(b, fold));
            assert_eq!(two_cells_64(&c, fold_constant()), want, "{a:#010x} {b:#010x}");
            assert_eq!(two_cells_32(&c, fold_constant()), want);
        }
    }

    #[test]
    fn pair_table_bounds_the_fine_levels() {
        let t = Box::new(Tracker::new(rich_model(7), TrackerParams::default()));
        // the fine codes, and where each level's entry sits
        let level = |e: u16| t.level_entry.iter().rposition(|&x| x == e).unwrap_or(1);
        let code = |y: u8, u: u8, v: u8| {
            let e = t.lut[lut_index(y, lut_uv(u, v))];
            (1u32 << level(e)) - 1
        };
        let (mut sure_pairs, mut sure_pixels) = (0, 0);
        for w in words(200_000) {
            let [y0, u, y1, v] = w.to_le_bytes();
            let (c0, c1) = (code(y0, u, v), code(y1, u, v));
            let p = t.pairs[pair_cell(w, fold_constant() as u32)];
            let (upper, sure) = (p & 0xFFFF, p >> 16);
            assert_eq!((c0 | c1) & !upper, 0, "{w:#010x}: the upper bound misses a level");
            assert_eq!(sure & !(c0 | c1), 0, "{w:#010x}: a level the pair does not have");
            // a sure level is the code of one of the two pixels
            assert!(sure == 0 || sure == c0 || sure == c1 || sure == c0 | c1, "{w:#010x}");
            sure_pairs += (sure == upper) as usize;
            sure_pixels += (sure != 0) as usize;
        }
        // the table must decide most pairs, or pass 1 rescans most rows
        assert!(sure_pairs > 100_000, "{sure_pairs} of 200000 pairs decided");
        assert!(sure_pixels > 0);
    }

    /// Every triple of every kept top cell: the kept bit says exactly whether its value is
    /// `top`, and the others are bounded by the cell's `below`; the cells not kept say
    /// nothing.
    #[test]
    fn kept_top_cells_are_exact() {
        let t = Box::new(Tracker::new(rich_model(11), TrackerParams::default()));
        let top = t.top.top();
        let mut kept = 0;
        for cell in 0..LUT_LEN {
            let (yq, uq, vq) = ((cell >> 12) as u8, (cell >> 6 & 63) as u8, (cell & 63) as u8);
            let triple = |k: u8| (yq << 3 | k >> 4, uq << 2 | (k >> 2 & 3), vq << 2 | (k & 3));
            let (y, u, v) = triple(0);
            if t.top.bound(cell, y, u, v).is_none() {
                continue;
            }
            kept += 1;
            assert_eq!(t.lut[cell], (top as u16) << 1, "a kept cell keeps its ambiguous entry");
            for k in 0..128u8 {
                let (y, u, v) = triple(k);
                let exact = t.exact_value(y, u, v);
                match t.top.bound(cell, y, u, v) {
                    Some(b) if b == top => assert_eq!(exact, top, "({y}, {u}, {v})"),
                    Some(b) => assert!(exact <= b && exact < top, "({y}, {u}, {v}): {exact} > {b}"),
                    None => panic!("cell {cell} half kept"),
                }
            }
        }
        assert!(kept > 0 && kept == t.top.len(), "{kept} cells kept of {}", t.top.len());
    }
}
