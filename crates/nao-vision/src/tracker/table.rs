//! The fast-path tables of [`Tracker`]: the fine table's cells classified by the exact
//! chain, their levels, and the pair table built from them (see the module docs of
//! [`crate::tracker`]).

use super::*;

impl Tracker {
    /// Classifies every cell of the table (see the module docs).
    pub(super) fn rebuild_table(&mut self) {
        let y_step = 1i32 << (8 - LUT_Y_BITS);
        let uv_step = 1i32 << (8 - LUT_UV_BITS);
        for yq in 0..1i32 << LUT_Y_BITS {
            for uq in 0..1i32 << LUT_UV_BITS {
                for vq in 0..1i32 << LUT_UV_BITS {
                    let (y0, u0, v0) = (yq * y_step, uq * uv_step, vq * uv_step);
                    let entry =
                        self.classify_cell(y0, y0 + y_step - 1, u0, u0 + uv_step - 1, v0, v0 + uv_step - 1);
                    self.lut[lut_index(y0 as u8, lut_uv(u0 as u8, v0 as u8))] = entry;
                }
            }
        }
        self.refine_top();
        // Levels: the 14 largest distinct entries get levels 15..2 (largest first), every
        // other entry but exact 0 level 1, exact 0 level 0.
        let mut present = [false; 512];
        for &e in self.lut.iter() {
            present[e as usize & 511] = true;
        }
        let mut level_of = [1u8; 512];
        level_of[EXACT as usize] = 0;
        self.level_entry = [0; LEVELS];
        self.level_entry[0] = EXACT;
        let mut next = LEVELS - 1;
        for e in (2..512).rev().filter(|&e| present[e]) {
            if next >= 2 {
                level_of[e] = next as u8;
                self.level_entry[next] = e as u16;
                next -= 1;
            } else {
                self.level_entry[1] = self.level_entry[1].max(e as u16);
            }
        }
        self.rebuild_pairs(&level_of);
    }

    /// Evaluates the ambiguous cells at the largest ambiguous bound `top` triple by triple
    /// (at most [`top::REFINED`] cells): a uniform cell becomes exact, one below `top` gets
    /// its true bound, one reaching `top` is kept in [`TopCells`] (see [`crate::tracker::top`]).
    fn refine_top(&mut self) {
        let top = self.lut.iter().filter(|&&e| e & EXACT == 0).map(|&e| (e >> 1) as u8).max().unwrap_or(0);
        self.top.clear(top);
        let mut refined = 0;
        for cell in 0..LUT_LEN {
            let e = self.lut[cell];
            if e & EXACT != 0 || (e >> 1) as u8 != top {
                continue;
            }
            if refined == top::REFINED {
                break;
            }
            refined += 1;
            let (yq, uq, vq) = ((cell >> 12) as u8, (cell >> 6 & 63) as u8, (cell & 63) as u8);
            let (mut lo, mut hi, mut below) = (u8::MAX, 0u8, 0u8);
            let mut at_top = [0u32; 4];
            for y in yq << 3..=(yq << 3 | 7) {
                for u in uq << 2..=(uq << 2 | 3) {
                    for v in vq << 2..=(vq << 2 | 3) {
                        let x = self.exact_value(y, u, v);
                        (lo, hi) = (lo.min(x), hi.max(x));
                        if x == top {
                            let k = top::offset(y, u, v);
                            at_top[(k >> 5) & 3] |= 1 << (k & 31);
                        } else {
                            below = below.max(x);
                        }
                    }
                }
            }
            if lo == hi {
                self.lut[cell] = (lo as u16) << 1 | EXACT;
            } else if hi != top || !self.top.keep(cell, at_top, below) {
                // a bound as tight as the cell allows (and as before when not kept)
                self.lut[cell] = (hi as u16) << 1;
            }
        }
    }

    /// Fills the pair table from the fine table's levels, one coarse chroma cell (a block
    /// of 128 entries: every pair of luma bands) at a time: first each fine luma cell's
    /// codes over the coarse cell's 4 × 4 fine chroma cells (their OR, and whether they are
    /// all equal), then each band's from those.
    fn rebuild_pairs(&mut self, level_of: &[u8; 512]) {
        const FINE_LUMA: usize = 1 << LUT_Y_BITS;
        for c4 in 0..256usize {
            let (u4, v4) = (c4 & 15, c4 >> 4);
            let mut column = [(0u16, true); FINE_LUMA];
            for (y, col) in column.iter_mut().enumerate() {
                let code = |u: usize, v: usize| {
                    let e = self.lut[(y << (2 * LUT_UV_BITS) | u << LUT_UV_BITS | v) & (LUT_LEN - 1)];
                    (1u16 << (level_of[e as usize & 511] & 15)) - 1
                };
                let first = code(u4 * CHROMA4, v4 * CHROMA4);
                let (mut or, mut same) = (0u16, true);
                for u in u4 * CHROMA4..(u4 + 1) * CHROMA4 {
                    for v in v4 * CHROMA4..(v4 + 1) * CHROMA4 {
                        let c = code(u, v);
                        or |= c;
                        same &= c == first;
                    }
                }
                *col = (or, same);
            }
            // a band's OR, and whether it holds one code only
            let band = |y: usize, n: usize| {
                let cols = &column[(y * n).min(FINE_LUMA - n)..][..n];
                let or = cols.iter().fold(0, |m, c| m | c.0);
                (or, cols.iter().all(|c| c.1 && c.0 == or))
            };
            for y1 in 0..16 {
                for y0 in 0..8 {
                    let ((or0, same0), (or1, same1)) = (band(y0, BAND0), band(y1, BAND1));
                    let sure = if same0 { or0 } else { 0 } | if same1 { or1 } else { 0 };
                    self.pairs[(c4 << 7 | y1 << 3 | y0) & (PAIR_LEN - 1)] =
                        (or0 | or1) as u32 | (sure as u32) << 16;
                }
            }
        }
    }

    /// The table entry of a cell: `2v + 1` for a common value `v`, or `2 hi` with `hi` the
    /// largest value its pixels can take.
    fn classify_cell(&self, y0: i32, y1: i32, u0: i32, u1: i32, v0: i32, v1: i32) -> u16 {
        let (mut smin, mut smax) = (255i32, 0i32);
        let mut hues = [0i32; 8];
        let mut grey = false;
        let (mut min_spread, mut min_v) = (255i32, 255i32);
        let mut k = 0;
        for y in [y0, y1] {
            for u in [u0, u1] {
                for v in [v0, v1] {
                    let rgb = Chroma::new(u as u8, v as u8).rgb(y as u8);
                    let spread =
                        *rgb.iter().max().unwrap_or(&0) as i32 - *rgb.iter().min().unwrap_or(&0) as i32;
                    grey |= spread < GREY_SPREAD;
                    min_spread = min_spread.min(spread.max(1));
                    min_v = min_v.min((*rgb.iter().max().unwrap_or(&0) as i32).max(1));
                    let [h, s, _] = crate::color::rgb_to_hsv(rgb);
                    smin = smin.min(s as i32);
                    smax = smax.max(s as i32);
                    hues[k] = h as i32;
                    k += 1;
                }
            }
        }
        let margin_s = CELL_MARGIN + 2 * 255 / min_v;
        let margin_h = CELL_MARGIN + 90 / min_spread;
        let sb0 = ((smin - margin_s).max(0) >> 3) as usize;
        let sb1 = ((smax + margin_s).min(255) >> 3) as usize;
        // The hue bins the cell can reach: all of them near grey, else the corners' arc.
        let mut hue_bins = [false; BINS];
        if grey {
            hue_bins = [true; BINS];
        } else {
            let (mut lo, mut hi) = (i32::MAX, i32::MIN);
            let wraps = hues.iter().any(|&h| h < 45) && hues.iter().any(|&h| h >= 135);
            for &h in hues.iter() {
                let h = if wraps && h < 90 { h + 180 } else { h };
                lo = lo.min(h);
                hi = hi.max(h);
            }
            for h in lo - margin_h..=hi + margin_h {
                hue_bins[HUE_BIN[h.rem_euclid(180) as usize] as usize] = true;
            }
        }
        // The common value, or AMBIGUOUS with the largest reachable value in the low byte.
        let (mut lo, mut hi) = (u8::MAX, 0u8);
        for (hb, _) in hue_bins.iter().enumerate().filter(|(_, &on)| on) {
            for sb in sb0..=sb1 {
                let v = self.model.value_of_bins(hb, sb);
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if lo == hi {
            (lo as u16) << 1 | EXACT
        } else {
            (hi as u16) << 1
        }
    }
}
