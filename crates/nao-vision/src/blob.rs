//! 8-connected blobs by run-length union–find, in fixed buffers (§4.3.1, §5.1).
//!
//! The caller scans rows top to bottom and pushes the runs of foreground pixels of each row
//! ([`Labeller::push_run`]); runs of consecutive rows are joined when they touch, including
//! diagonally. Capacity is the worst case of a 320x240 image (160 runs a row), so no input
//! can overflow it. The largest blob wins; among blobs of equal area, the one whose first
//! pixel comes first in raster order (top row first, then leftmost) — the same blob
//! `np.argmax` picks from `cv2.connectedComponentsWithStats`' areas.

use crate::frame::{BBox, HEIGHT, WIDTH};
use core::mem::MaybeUninit;
use core::ptr::addr_of_mut;

/// Worst-case number of runs in a 320x240 image.
pub const MAX_RUNS: usize = WIDTH / 2 * HEIGHT;

/// A connected blob and its statistics (§4.3.1).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Blob {
    /// Bounding box `o_bb = (x_ul, y_ul, w, h)`.
    pub bbox: BBox,
    /// Number of pixels.
    pub area: u32,
    /// Centre of the bounding box `o_c = (x_ul + w/2, y_ul + h/2)`.
    pub center: (f64, f64),
    /// Mean pixel position (as `cv2.connectedComponentsWithStats`' centroids).
    pub centroid: (f64, f64),
}

/// The labelling workspace: fixed buffers, reused frame after frame (no allocation).
/// About 420 KB (11 bytes for each of the worst case's 38,400 runs).
pub struct Labeller {
    /// Run extents `x0..=x1`.
    runs: [[u16; 2]; MAX_RUNS],
    /// Row of each run.
    run_y: [u8; MAX_RUNS],
    /// Union–find parent of each run (indices fit in u16: MAX_RUNS < 65,536).
    parent: [u16; MAX_RUNS],
    /// Pixel count accumulated at each root.
    area: [u32; MAX_RUNS],
    len: usize,
    /// The saturated-blob search's luma windows (16 KB), kept for the next search.
    saturation: crate::saturation::SatCells,
    prev_start: usize,
    row_start: usize,
    row_y: u16,
}

impl Default for Labeller {
    fn default() -> Self {
        Self::new()
    }
}

impl Labeller {
    /// An empty workspace.
    pub const fn new() -> Self {
        Self {
            runs: [[0; 2]; MAX_RUNS],
            run_y: [0; MAX_RUNS],
            parent: [0; MAX_RUNS],
            area: [0; MAX_RUNS],
            len: 0,
            saturation: crate::saturation::SatCells::new(),
            prev_start: 0,
            row_start: 0,
            row_y: u16::MAX,
        }
    }

    /// Initialises an empty workspace in place in `slot` (no 0.4 MB value on the stack; see
    /// [`crate::Tracker::init_in`]) and returns it.
    pub fn init_in(slot: &mut MaybeUninit<Labeller>) -> &mut Labeller {
        let p = slot.as_mut_ptr();
        // SAFETY: `p` comes from a `&mut MaybeUninit<Labeller>`, so it is valid and aligned
        // for writes of one `Labeller`; `addr_of_mut!` takes each field's address without
        // reading it. The integer arrays are zeroed in place (all-zero bytes are a valid
        // integer array, and `new` sets them to zero too); every other field is written whole.
        unsafe {
            addr_of_mut!((*p).runs).write_bytes(0, 1);
            addr_of_mut!((*p).run_y).write_bytes(0, 1);
            addr_of_mut!((*p).parent).write_bytes(0, 1);
            addr_of_mut!((*p).area).write_bytes(0, 1);
            addr_of_mut!((*p).len).write(0);
            addr_of_mut!((*p).saturation).write(crate::saturation::SatCells::new());
            addr_of_mut!((*p).prev_start).write(0);
            addr_of_mut!((*p).row_start).write(0);
            addr_of_mut!((*p).row_y).write(u16::MAX);
        }
        // SAFETY: every field of the slot was initialised above.
        unsafe { slot.assume_init_mut() }
    }

    /// The saturated-blob search's cached luma windows.
    pub(crate) fn saturation_cells(&mut self) -> &mut crate::saturation::SatCells {
        &mut self.saturation
    }

    /// Starts a new image.
    pub fn reset(&mut self) {
        self.len = 0;
        self.prev_start = 0;
        self.row_start = 0;
        self.row_y = u16::MAX;
    }

    /// Starts row `y`. Rows must come in increasing order; skipped rows are empty.
    #[inline]
    pub fn begin_row(&mut self, y: u16) {
        // Runs of the previous row are neighbours only if that row is y - 1.
        if self.row_y != u16::MAX && self.row_y + 1 == y {
            self.prev_start = self.row_start;
        } else {
            self.prev_start = self.len;
        }
        self.row_start = self.len;
        self.row_y = y;
    }

    /// Adds the run of foreground pixels `x0..=x1` to the current row; runs must come left to
    /// right and not overlap. Invalid runs are ignored (they cannot occur from a row scan).
    #[inline]
    pub fn push_run(&mut self, x0: u16, x1: u16) {
        if self.len >= MAX_RUNS || x1 < x0 || x1 as usize >= WIDTH || self.row_y as usize >= HEIGHT {
            return;
        }
        let i = self.len;
        self.runs[i] = [x0, x1];
        self.run_y[i] = self.row_y as u8;
        self.parent[i] = i as u16;
        self.len += 1;
        // Join with touching runs of the previous row (8-connectivity: extend by one pixel).
        let mut j = self.prev_start;
        while j < self.row_start && (self.runs[j][1] as u32 + 1) < x0 as u32 {
            j += 1;
        }
        self.prev_start = j;
        while j < self.row_start && self.runs[j][0] as u32 <= x1 as u32 + 1 {
            self.union(i, j);
            j += 1;
        }
    }

    fn find(&mut self, mut i: usize) -> usize {
        let mut root = i;
        while self.parent[root] as usize != root {
            root = self.parent[root] as usize;
        }
        while self.parent[i] as usize != root {
            let next = self.parent[i] as usize;
            self.parent[i] = root as u16;
            i = next;
        }
        root
    }

    fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        // The smaller index (earlier in raster order) becomes the root.
        if ra < rb {
            self.parent[rb] = ra as u16;
        } else if rb < ra {
            self.parent[ra] = rb as u16;
        }
    }

    /// Finishes the image and returns the largest blob of at least `min_area` pixels.
    pub fn largest(&mut self, min_area: u32) -> Option<Blob> {
        // Areas at the roots (a root is the smallest index of its set, so it comes first).
        for i in 0..self.len {
            let root = self.find(i);
            let n = (self.runs[i][1] - self.runs[i][0] + 1) as u32;
            if root == i {
                self.area[i] = n;
            } else {
                self.area[root] += n;
            }
        }
        let mut best: Option<usize> = None;
        for i in 0..self.len {
            if self.parent[i] as usize == i {
                let a = self.area[i];
                if a >= min_area && best.is_none_or(|b| a > self.area[b]) {
                    best = Some(i);
                }
            }
        }
        let best = best?;
        // Statistics of the winner only.
        let (mut x0, mut x1, mut y1) = (u16::MAX, 0u16, 0u16);
        let y0 = self.run_y[best] as u16;
        let (mut sum_x, mut sum_y) = (0u64, 0u64);
        for i in best..self.len {
            if self.parent[i] as usize != best {
                continue;
            }
            let [a, b] = self.runs[i];
            let y = self.run_y[i] as u16;
            let n = (b - a + 1) as u64;
            x0 = x0.min(a);
            x1 = x1.max(b);
            y1 = y1.max(y);
            sum_x += n * (a as u64 + b as u64) / 2;
            sum_y += n * y as u64;
        }
        let area = self.area[best];
        let (w, h) = (x1 - x0 + 1, y1 - y0 + 1);
        Some(Blob {
            bbox: BBox::new(x0, y0, w, h),
            area,
            center: (x0 as f64 + w as f64 / 2.0, y0 as f64 + h as f64 / 2.0),
            centroid: (sum_x as f64 / area as f64, sum_y as f64 / area as f64),
        })
    }

    /// Labels a row-major boolean predicate over a region: convenience for small images and
    /// tests; the per-frame paths push runs directly.
    pub fn label_region(
        &mut self,
        region: BBox,
        mut is_foreground: impl FnMut(usize, usize) -> bool,
        min_area: u32,
    ) -> Option<Blob> {
        self.reset();
        for y in region.y..region.y + region.h {
            self.begin_row(y);
            let mut start: Option<u16> = None;
            for x in region.x..region.x + region.w {
                match (is_foreground(x as usize, y as usize), start) {
                    (true, None) => start = Some(x),
                    (false, Some(s)) => {
                        self.push_run(s, x - 1);
                        start = None;
                    }
                    _ => {}
                }
            }
            if let Some(s) = start {
                self.push_run(s, region.x + region.w - 1);
            }
        }
        self.largest(min_area)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::boxed::Box;

    fn label(img: &[&str], min_area: u32) -> Option<Blob> {
        let mut l = Box::new(Labeller::new());
        let h = img.len() as u16;
        let w = img[0].len() as u16;
        l.label_region(BBox::new(0, 0, w, h), |x, y| img[y].as_bytes()[x] == b'#', min_area)
    }

    #[test]
    fn diagonal_pixels_are_connected() {
        let b = label(&["#..", ".#.", "..#"], 1).unwrap();
        assert_eq!(b.area, 3);
        assert_eq!(b.bbox, BBox::new(0, 0, 3, 3));
        assert_eq!(b.centroid, (1.0, 1.0));
        assert_eq!(b.center, (1.5, 1.5));
    }

    #[test]
    fn u_shape_merges_late() {
        let b = label(&["#...#", "#...#", "#####"], 1).unwrap();
        assert_eq!(b.area, 9);
        assert_eq!(b.bbox, BBox::new(0, 0, 5, 3));
    }

    #[test]
    fn two_equal_blobs_tie_goes_to_raster_first() {
        let b = label(&["...##", "...##", ".....", "##...", "##..."], 1).unwrap();
        assert_eq!(b.bbox, BBox::new(3, 0, 2, 2));
    }

    #[test]
    fn largest_wins_and_min_area_filters() {
        let img = ["##....", "##..##", "....##", "....##"];
        assert_eq!(label(&img, 1).unwrap().area, 6);
        assert_eq!(label(&img, 7), None);
        assert_eq!(label(&["....", "...."], 1), None);
    }

    #[test]
    fn checkerboard_worst_case_fits() {
        let mut l = Box::new(Labeller::new());
        let b = l.label_region(BBox::FULL, |x, y| (x + y) % 2 == 0, 1).unwrap();
        // Diagonal neighbours connect the whole checkerboard.
        assert_eq!(b.area, (WIDTH * HEIGHT / 2) as u32);
        let b = l.label_region(BBox::FULL, |x, y| x % 2 == 0 && y % 2 == 0, 1).unwrap();
        assert_eq!(b.area, 1);
        assert_eq!(b.bbox, BBox::new(0, 0, 1, 1));
    }

    #[test]
    fn blob_touching_border() {
        let mut l = Box::new(Labeller::new());
        let b = l.label_region(BBox::FULL, |x, y| x >= 300 && y >= 230, 1).unwrap();
        assert_eq!(b.bbox, BBox::new(300, 230, 20, 10));
        assert_eq!(b.area, 200);
    }
}
