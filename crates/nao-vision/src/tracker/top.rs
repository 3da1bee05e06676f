//! The exactly known ambiguous cells at the top of the fine table.
//!
//! A pixel in an ambiguous cell of the fine table (bound `2 hi`, see [`crate::tracker`]) is
//! evaluated by the exact chain (RGB, HSV, back projection: about 110 instructions on the
//! i586 build). The pixels that pass 2 evaluates are those of the ambiguous cells whose bound
//! reaches the frame's maximum: when the tracked object is in view, that maximum is the
//! largest bound `top` of the ambiguous cells, and its pixels are the object's edge colours —
//! a few dozen cells (22 on the `benches/compare_opencv.py` frame, 864 evaluations a frame).
//!
//! So when the table is built, each ambiguous cell at `top` (at most [`REFINED`] of them)
//! has its 128 (Y, U, V) evaluated by the exact chain: a cell found uniform becomes an exact
//! entry, one whose values stay below `top` gets its true (smaller) bound, and one that does
//! reach `top` is kept here (at most [`SLOTS`] cells): which of its triples are at `top`, one
//! bit each, and the largest value of the others. A pixel of a kept cell is then decided by a
//! hash probe and a bit (at the frame's maximum `top`) instead of the exact chain, and it is
//! evaluated only when the question is about a value below `top` that the others can reach.
//! The same every frame: nothing is filled while tracking. Fixed size, no allocation.

/// Ambiguous cells at `top` evaluated when the table is built (128 evaluations each: at most
/// 2 048 × 128 = 262 144, a quarter of the table's own build).
pub const REFINED: usize = 2048;
/// Kept cells (16 + 1 bytes each).
pub const SLOTS: usize = 1024;
/// Buckets of the open-addressing hash from a cell to its slot (twice [`SLOTS`]: a probe
/// takes about one step).
const BUCKETS: usize = 2 * SLOTS;
/// Slot bits of a bucket's key (`(cell + 1) << SLOT_BITS | slot`).
const SLOT_BITS: u32 = 11;

/// The kept cells: per slot, the bits of the triples at `top` and the largest other value;
/// the hash from a fine-table index to its slot.
pub(crate) struct TopCells {
    /// Per bucket: `(cell + 1) << SLOT_BITS | slot`, 0 when empty.
    keys: [u32; BUCKETS],
    /// Per slot, bit [`offset`] of the triples whose exact value is `top`.
    at_top: [[u32; 4]; SLOTS],
    /// Per slot, the largest exact value of its other triples.
    below: [u8; SLOTS],
    /// Slots taken.
    used: usize,
    /// The value the kept cells' bits stand for.
    top: u8,
}

/// The multiplicative hash of a fine-table index to its first bucket.
#[inline(always)]
fn bucket(cell: usize) -> usize {
    ((cell as u32).wrapping_mul(0x9E37_79B1) >> (32 - BUCKETS.trailing_zeros())) as usize
}

/// A triple's place in its cell (8 lumas × 4 U × 4 V, the fine table's 5 and 6 + 6 bits):
/// Y's low 3 bits at 4..7, U's low 2 at 2..4, V's at 0..2.
#[inline(always)]
pub(crate) fn offset(y: u8, u: u8, v: u8) -> usize {
    ((y & 7) as usize) << 4 | ((u & 3) as usize) << 2 | (v & 3) as usize
}

impl TopCells {
    /// Empties every bucket (the slots are written when a cell is kept) and sets `top`.
    pub(crate) fn clear(&mut self, top: u8) {
        self.keys = [0; BUCKETS];
        self.used = 0;
        self.top = top;
    }

    /// The value the kept cells' bits stand for.
    #[inline(always)]
    pub(crate) fn top(&self) -> u8 {
        self.top
    }

    /// Cells kept.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.used
    }

    /// Keeps the cell at fine-table index `cell`: `at_top` has bit [`offset`] set for each
    /// triple at `top`, `below` is the largest value of the others. `false` when the slots
    /// are all taken (the cell stays evaluated by the exact chain).
    pub(crate) fn keep(&mut self, cell: usize, at_top: [u32; 4], below: u8) -> bool {
        if self.used >= SLOTS {
            return false;
        }
        let slot = self.used;
        self.used += 1;
        self.at_top[slot] = at_top;
        self.below[slot] = below;
        let key = (cell as u32 + 1) << SLOT_BITS | slot as u32;
        let mut b = bucket(cell);
        for _ in 0..BUCKETS {
            if self.keys[b] == 0 {
                self.keys[b] = key;
                return true;
            }
            b = (b + 1) % BUCKETS;
        }
        false
    }

    /// The slot of the cell at fine-table index `cell`, if kept.
    #[inline(always)]
    fn slot(&self, cell: usize) -> Option<usize> {
        let want = cell as u32 + 1;
        let mut b = bucket(cell);
        for _ in 0..BUCKETS {
            let k = self.keys[b];
            if k >> SLOT_BITS == want {
                return Some((k & ((1 << SLOT_BITS) - 1)) as usize % SLOTS);
            }
            if k == 0 {
                return None;
            }
            b = (b + 1) % BUCKETS;
        }
        None
    }

    /// What a kept cell says of the triple (Y, U, V) of the cell at fine-table index `cell`:
    /// `Some(top)` when its value is `top`, `Some(below)` (an upper bound) when it is not,
    /// `None` when the cell is not kept.
    #[inline(always)]
    pub(crate) fn bound(&self, cell: usize, y: u8, u: u8, v: u8) -> Option<u8> {
        let slot = self.slot(cell)?;
        let k = offset(y, u, v);
        let bits = self.at_top[slot][(k >> 5) & 3];
        Some(if bits >> (k & 31) & 1 != 0 { self.top } else { self.below[slot] })
    }
}
