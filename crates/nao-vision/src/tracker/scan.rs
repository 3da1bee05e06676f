//! The per-frame passes of [`Tracker::track`] (see the module docs of [`crate::tracker`]).

use super::*;

impl Tracker {
    /// The per-frame path (§4.3.1): the largest blob of pixels at the frame's maximum back
    /// projection (≥ max − δ), or `None` when the maximum is 0 or no blob reaches `min_area`.
    pub fn track(&mut self, frame: &YuyvFrame<'_>) -> Option<Blob> {
        // The undecided rows, one bit a row per level of their bound.
        let mut undecided = [[0u32; ROW_WORDS]; LEVELS];
        let global = self.first_pass(frame, &mut undecided);
        let global = self.rescan(frame, &undecided, global);
        self.peak = global;
        if global == 0 {
            return None;
        }
        let threshold = global.saturating_sub(self.params.delta).max(1);
        // Pass 2: runs of the rows that can reach the threshold, straight into the labeller.
        // An entry e is on when odd and ≥ 2t + 1, off when below 2t, exact-evaluated otherwise.
        let t2 = (threshold as u16) << 1;
        let reach = self.reach_bit(t2);
        self.labeller.reset();
        for y in 0..HEIGHT {
            if self.row_bound[y] < t2 {
                continue;
            }
            let row: &[u8; 2 * WIDTH] = match frame.row(y).try_into() {
                Ok(r) => r,
                Err(_) => continue,
            };
            self.scan_row(row, y as u16, threshold, reach);
        }
        self.labeller.largest(self.params.min_area)
    }

    /// Pass 1: every row's highest level, from the pair table; returns the largest exact
    /// row maximum and marks the other rows in `undecided` (a bit per row, at the level of
    /// its bound). When the level the row certainly has equals its upper bound, the row's
    /// highest level is known; a level ≥ 2 stands for one table entry, so an exact one gives
    /// the row's exact maximum. Out of line, so that its loop has the registers to itself.
    #[inline(never)]
    fn first_pass(&mut self, frame: &YuyvFrame<'_>, undecided: &mut [[u32; ROW_WORDS]; LEVELS]) -> u8 {
        let mut global = 0u8;
        for y in 0..HEIGHT {
            let m = match frame.row(y).try_into() {
                Ok(row) => Self::row_levels(&self.pairs, row, &mut self.span_bound[y]),
                Err(_) => 0,
            };
            let level = (16 - (m as u16).leading_zeros()) as usize & (LEVELS - 1);
            let sure = (16 - ((m >> 16) as u16).leading_zeros()) as usize;
            let e = self.level_entry[level];
            // Level 1 mixes entries, and a level not certainly reached bounds the row only:
            // an upper bound (even) is all that is known.
            if level == 1 || sure != level {
                self.row_bound[y] = e & !EXACT;
                undecided[level][(y >> 5) & (ROW_WORDS - 1)] |= 1 << (y & 31);
            } else {
                self.row_bound[y] = e;
                global = global.max((e >> 1) as u8);
            }
        }
        global
    }

    /// The undecided rows bounded above `global` (ambiguous cells, mixed level), the
    /// highest bound first, so that the rows of the frame's maximum raise it before the
    /// others are looked at: most are then bounded by it and skipped. In a rescanned row
    /// only the pixels bounded above the best exact maximum so far are evaluated; its bound
    /// becomes the larger of its exact maximum and that best (an upper bound of it). Returns
    /// the frame's maximum. The order changes which rows are rescanned, not the maximum, nor
    /// (the bounds staying bounds) the runs of pass 2.
    fn rescan(
        &mut self,
        frame: &YuyvFrame<'_>,
        undecided: &[[u32; ROW_WORDS]; LEVELS],
        mut global: u8,
    ) -> u8 {
        for level in (1..LEVELS).rev() {
            if (self.level_entry[level] >> 1) <= global as u16 {
                continue;
            }
            'rows: for (k, &word) in undecided[level].iter().enumerate() {
                let mut bits = word;
                while bits != 0 {
                    let y = 32 * k + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    // a row of this level may be bounded by a maximum raised since
                    if (self.level_entry[level] >> 1) <= global as u16 {
                        break 'rows;
                    }
                    if let Ok(row) = frame.row(y).try_into() {
                        global = self.raise_row_max(row, global);
                    }
                    if let Some(b) = self.row_bound.get_mut(y) {
                        *b = (global as u16) << 1;
                    }
                }
            }
        }
        global
    }

    /// The pair-table bit that a pixel able to reach `t2 = 2 threshold` sets: bit `l − 1`
    /// of the thermometer code, `l` the lowest level holding an entry ≥ `t2` (levels are
    /// ordered by entry, so every such pixel is at level `l` or above).
    fn reach_bit(&self, t2: u16) -> u32 {
        let l = (1..LEVELS).find(|&l| self.level_entry[l] >= t2).unwrap_or(1);
        1 << (l - 1)
    }

    /// Pass 2 of one row: its runs of pixels at or above `threshold`, into the labeller.
    /// Outside a run, two pixel pairs whose pair-table bound lacks `reach` (see
    /// [`Tracker::reach_bit`]) are skipped with one look-up each ([`Tracker::skip_quads`]).
    #[inline(always)]
    fn scan_row(&mut self, row: &[u8; 2 * WIDTH], y: u16, threshold: u8, reach: u32) {
        self.labeller.begin_row(y);
        let row_y = y as usize % HEIGHT;
        let (mut open, mut start) = (false, 0u16);
        let quads = row.as_chunks::<8>().0;
        let mut q = 0;
        while q < quads.len() {
            if !open {
                q = Self::skip_quads(&self.pairs, &self.span_bound[row_y], quads, q, reach);
            }
            let Some(c) = quads.get(q) else { break };
            let (a, b) = c.split_at(4);
            let (a, b) = (a.try_into().unwrap_or(&[0; 4]), b.try_into().unwrap_or(&[0; 4]));
            let x = 4 * q as u16;
            self.pair_runs(a, x, threshold, &mut open, &mut start);
            self.pair_runs(b, x + 2, threshold, &mut open, &mut start);
            q += 1;
        }
        if open {
            self.labeller.push_run(start, (WIDTH - 1) as u16);
        }
    }

    /// The first 8-byte chunk (two pixel pairs) from `q` on whose pair-table bounds have
    /// `reach`, or `quads.len()`: the common case of pass 2, in a loop of its own so that
    /// its few values stay in registers (out of line: inlined, the scan's other values
    /// spilled its registers, 20 instructions a chunk on the i586 build instead of 15).
    #[inline(never)]
    fn skip_quads(
        pairs: &[u32; PAIR_LEN],
        spans: &[u32; SPANS],
        quads: &[[u8; 8]],
        mut q: usize,
        reach: u32,
    ) -> usize {
        const QUADS: usize = SPAN_BYTES / 8;
        let fold = fold_constant();
        while let Some(c) = quads.get(q) {
            // a whole span at once when its bound lacks `reach`
            if q.is_multiple_of(QUADS) && spans[(q / QUADS) % SPANS] & reach == 0 {
                q += QUADS;
                continue;
            }
            let (i0, i1) = two_cells(c, fold);
            if (pairs[i0] | pairs[i1]) & reach != 0 {
                break;
            }
            q += 1;
        }
        q.min(quads.len())
    }

    /// The two pixels of the pair `c` at column `x` in pass 2: opens and closes runs.
    #[inline(always)]
    fn pair_runs(&mut self, c: &[u8; 4], x: u16, threshold: u8, open: &mut bool, start: &mut u16) {
        let t2 = (threshold as u16) << 1;
        let (i0, i1) = pair_indices(u32::from_le_bytes(*c));
        let (i0, i1) = (i0 & (LUT_LEN - 1), i1 & (LUT_LEN - 1));
        let (e0, e1) = (self.lut[i0], self.lut[i1]);
        if !*open && e0 < t2 && e1 < t2 {
            return;
        }
        let on = |e: u16, i: usize, luma: u8| -> bool {
            if e < t2 {
                false
            } else if e & EXACT != 0 {
                true
            } else {
                self.ambiguous_on(i, luma, c[1], c[3], threshold)
            }
        };
        let ons = [on(e0, i0, c[0]), on(e1, i1, c[2])];
        for (k, on) in ons.into_iter().enumerate() {
            if on != *open {
                let xk = x + k as u16;
                if on {
                    *start = xk;
                } else {
                    self.labeller.push_run(*start, xk - 1);
                }
                *open = on;
            }
        }
    }

    /// The OR of the pair-table entries of one row: in the low half an upper bound of the
    /// row's highest level, in the high half levels the row certainly has. One look-up per
    /// pixel pair, branch-free: on a 32-bit machine [`pair_cell`] on each pair word (a
    /// load, a mask, a multiply, a shift and an OR from the table: five instructions a pair
    /// on the i586 build), on a 64-bit one two pairs a step ([`two_cells`]).
    #[inline(always)]
    #[cfg(not(target_pointer_width = "64"))]
    fn row_levels(pairs: &[u32; PAIR_LEN], row: &[u8; 2 * WIDTH], spans: &mut [u32; SPANS]) -> u32 {
        let fold = fold_constant() as u32;
        // a span (sixteen pairs) a step into one accumulator, stored: the loop keeps the row,
        // the table, the mask, the multiplier and the span in registers; the row's OR
        // from the stored spans after
        for (q, span) in row.as_chunks::<SPAN_BYTES>().0.iter().zip(spans.iter_mut()) {
            let mut c = 0u32;
            for w in q.as_chunks::<4>().0 {
                c |= pairs[pair_cell(u32::from_le_bytes(*w), fold) & (PAIR_LEN - 1)];
            }
            *span = c;
        }
        spans.iter().fold(0, |m, &c| m | c)
    }

    /// The 64-bit `row_levels`: two pairs a step ([`two_cells`]).
    #[inline(always)]
    #[cfg(target_pointer_width = "64")]
    fn row_levels(pairs: &[u32; PAIR_LEN], row: &[u8; 2 * WIDTH], spans: &mut [u32; SPANS]) -> u32 {
        let fold = fold_constant();
        let mut m = 0u32;
        // a span (eight chunks of two pairs) a step
        for (q, span) in row.as_chunks::<SPAN_BYTES>().0.iter().zip(spans.iter_mut()) {
            let (mut c0, mut c1) = (0u32, 0u32);
            for c in q.as_chunks::<8>().0 {
                let (i0, i1) = two_cells(c, fold);
                c0 |= pairs[i0];
                c1 |= pairs[i1];
            }
            *span = c0 | c1;
            m |= c0 | c1;
        }
        m
    }

    /// The row's maximum where it exceeds `best`: the largest of `best` and the exact values
    /// of the row's pixels whose entry bounds them above `best` (the others cannot raise it,
    /// and are neither looked at again nor evaluated). A pixel pair whose pair-table bound
    /// lacks the level above `best` ([`Tracker::above_bit`]) is skipped with one look-up.
    fn raise_row_max(&self, row: &[u8; 2 * WIDTH], mut best: u8) -> u8 {
        let fold = fold_constant() as u32;
        let mut above = self.above_bit(best);
        for c in row.as_chunks::<4>().0 {
            let w = u32::from_le_bytes(*c);
            if self.pairs[pair_cell(w, fold) & (PAIR_LEN - 1)] & above == 0 {
                continue;
            }
            let (i0, i1) = pair_indices(w);
            let before = best;
            for (i, luma) in [(i0, c[0]), (i1, c[2])] {
                let e = self.lut[i & (LUT_LEN - 1)];
                if (e >> 1) > best as u16 {
                    let v = if e & EXACT != 0 {
                        (e >> 1) as u8
                    } else {
                        self.ambiguous_value(i & (LUT_LEN - 1), luma, c[1], c[3], best)
                    };
                    best = best.max(v);
                }
            }
            if best != before {
                above = self.above_bit(best);
            }
        }
        best
    }

    /// The pair-table bit that a pixel able to exceed `best` sets: bit `l − 1` of the
    /// thermometer code, `l` the lowest level whose entry bounds a value above `best`
    /// (every pixel below level `l` is bounded by `best`); 0 when no level does.
    fn above_bit(&self, best: u8) -> u32 {
        (1..LEVELS).find(|&l| (self.level_entry[l] >> 1) > best as u16).map_or(0, |l| 1 << (l - 1))
    }

    /// Whether the pixel (Y, U, V) of the ambiguous cell at fine-table index `cell` is at or
    /// above `threshold`: from the kept top cells when they decide it, else by the exact
    /// chain (out of line).
    #[inline(always)]
    fn ambiguous_on(&self, cell: usize, luma: u8, u: u8, v: u8, threshold: u8) -> bool {
        match self.top.bound(cell, luma, u, v) {
            Some(b) if b == self.top.top() => b >= threshold,
            Some(b) if b < threshold => false,
            _ => self.exact_value(luma, u, v) >= threshold,
        }
    }

    /// The value of the pixel (Y, U, V) of the ambiguous cell at fine-table index `cell`
    /// where it exceeds `best` (a value ≤ `best` otherwise): from the kept top cells when
    /// they decide it, else by the exact chain (out of line).
    #[inline(always)]
    fn ambiguous_value(&self, cell: usize, luma: u8, u: u8, v: u8, best: u8) -> u8 {
        match self.top.bound(cell, luma, u, v) {
            Some(b) if b == self.top.top() || b <= best => b,
            _ => self.exact_value(luma, u, v),
        }
    }
}
