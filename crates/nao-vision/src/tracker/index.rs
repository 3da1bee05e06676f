//! Table indices of pixels and pixel pairs, in shifts, masks and one multiply (see the
//! module docs of [`crate::tracker`]).

use super::{LUT_LEN, LUT_UV_BITS, LUT_Y_BITS, PAIR_LEN};

#[inline(always)]
pub(super) fn lut_index(y: u8, uv: usize) -> usize {
    (((y >> (8 - LUT_Y_BITS)) as usize) << (2 * LUT_UV_BITS) | uv) & (LUT_LEN - 1)
}

#[inline(always)]
pub(super) fn lut_uv(u: u8, v: u8) -> usize {
    ((u >> (8 - LUT_UV_BITS)) as usize) << LUT_UV_BITS | (v >> (8 - LUT_UV_BITS)) as usize
}

/// The table indices of a pixel pair's two pixels from its little-endian word
/// `Y0 | U << 8 | Y1 << 16 | V << 24`: the layout of [`lut_index`] (Y0's and Y1's top 5 bits at
/// 12..16, U's top 6 at 6..11, V's top 6 at 0..5), in shifts and masks.
#[inline(always)]
pub(super) fn pair_indices(w: u32) -> (usize, usize) {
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
pub(super) fn pair_cell(w: u32, fold: u32) -> usize {
    ((w & 0xF0F0_F0E0).wrapping_mul(fold) >> 17) as usize
}

/// The multiplier of [`pair_cell`]'s and [`two_cells`]'s fold, `1 + (1 << 12)`, hidden from
/// the optimiser, which would split the multiply back into a copy, a shift and an add.
#[inline(always)]
pub(super) fn fold_constant() -> u64 {
    core::hint::black_box(0x1001)
}

/// The pair-table indices of the two pixel pairs of an 8-byte chunk, on a 32-bit machine:
/// [`pair_cell`] on each pair word.
#[inline(always)]
#[cfg_attr(target_pointer_width = "64", allow(dead_code))]
pub(super) fn two_cells_32(c: &[u8; 8], fold: u64) -> (usize, usize) {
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
pub(super) fn two_cells_64(c: &[u8; 8], fold: u64) -> (usize, usize) {
    let t = (u64::from_le_bytes(*c) & 0xF0F0_F0E0_F0F0_F0E0).wrapping_mul(fold);
    ((t >> 17) as usize & (PAIR_LEN - 1), (t >> 49) as usize & (PAIR_LEN - 1))
}

/// The pair-table indices of an 8-byte chunk's two pixel pairs, as the target's word size
/// computes them best (`fold` from [`fold_constant`]).
#[inline(always)]
pub(super) fn two_cells(c: &[u8; 8], fold: u64) -> (usize, usize) {
    #[cfg(target_pointer_width = "64")]
    return two_cells_64(c, fold);
    #[cfg(not(target_pointer_width = "64"))]
    return two_cells_32(c, fold);
}
