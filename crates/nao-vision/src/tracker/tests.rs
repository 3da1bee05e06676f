//! Unit tests of the tracker's index arithmetic and tables.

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

/// `last_peak` is the frame's maximum back projection, on the fast and the reference path
/// alike: for uniform frames of many (Y, U, V) it equals the exact value of that colour,
/// and it is 0 before the first frame.
#[test]
fn last_peak_is_the_frames_maximum_back_projection() {
    let mut t = Box::new(Tracker::new(rich_model(3), TrackerParams::default()));
    assert_eq!(t.last_peak(), 0);
    let mut bytes = std::vec![0u8; 2 * PIXELS];
    let (mut low, mut high) = (0, 0);
    for w in words(300) {
        let [y, u, v, _] = w.to_le_bytes();
        for px in bytes.chunks_exact_mut(4) {
            px.copy_from_slice(&[y, u, y, v]);
        }
        let f = YuyvFrame::new(&bytes).unwrap();
        let want = t.exact_value(y, u, v);
        t.track(&f);
        assert_eq!(t.last_peak(), want, "fast path, ({y}, {u}, {v})");
        t.track_reference(&f);
        assert_eq!(t.last_peak(), want, "reference path, ({y}, {u}, {v})");
        low += (want < 128) as u32;
        high += (want >= 128) as u32;
    }
    assert!(low > 0 && high > 0, "{low} low and {high} high peaks: the colours must reach both");
}
