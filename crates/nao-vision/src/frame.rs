//! The camera's native frame: packed YUYV (Y0 U Y1 V per pixel pair), 320x240 (spec §2).

use crate::error::VisionError;

/// Image width in pixels.
pub const WIDTH: usize = 320;
/// Image height in pixels.
pub const HEIGHT: usize = 240;
/// Pixels in a frame.
pub const PIXELS: usize = WIDTH * HEIGHT;
/// Bytes in a row of YUYV (2 bytes a pixel).
pub const YUYV_STRIDE: usize = WIDTH * 2;
/// Bytes in a YUYV frame (153,600).
pub const YUYV_BYTES: usize = YUYV_STRIDE * HEIGHT;
/// Bytes in an HSY image (3 bytes a pixel, channels H, S, Y).
pub const HSY_BYTES: usize = PIXELS * 3;

/// A borrowed, size-checked YUYV 320x240 frame.
#[derive(Copy, Clone, Debug)]
pub struct YuyvFrame<'a> {
    bytes: &'a [u8; YUYV_BYTES],
}

impl<'a> YuyvFrame<'a> {
    /// Checks the length: any size but 153,600 bytes is [`VisionError::BufferSize`].
    pub fn new(bytes: &'a [u8]) -> Result<Self, VisionError> {
        let bytes: &[u8; YUYV_BYTES] = bytes.try_into().map_err(|_| VisionError::BufferSize {
            what: "YUYV frame",
            expected: YUYV_BYTES,
            got: bytes.len(),
        })?;
        Ok(Self { bytes })
    }
    /// From an array reference (cannot fail).
    pub fn from_array(bytes: &'a [u8; YUYV_BYTES]) -> Self {
        Self { bytes }
    }
    /// The raw bytes.
    pub fn bytes(&self) -> &'a [u8; YUYV_BYTES] {
        self.bytes
    }
    /// One row's bytes (640 bytes: 160 pairs of Y0 U Y1 V). Rows past the end are clamped.
    pub fn row(&self, y: usize) -> &'a [u8] {
        let y = y.min(HEIGHT - 1);
        &self.bytes[y * YUYV_STRIDE..(y + 1) * YUYV_STRIDE]
    }
    /// (Y, U, V) of pixel (x, y); the chroma is the pair's shared U and V. Out-of-range
    /// coordinates are clamped.
    pub fn yuv(&self, x: usize, y: usize) -> (u8, u8, u8) {
        let row = self.row(y);
        let x = x.min(WIDTH - 1);
        let pair = &row[(x & !1) * 2..(x & !1) * 2 + 4];
        (pair[(x & 1) * 2], pair[1], pair[3])
    }
}

/// An axis-aligned box of pixels `(x, y, w, h)`, (x, y) the upper-left pixel.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default, Hash)]
pub struct BBox {
    /// Left column.
    pub x: u16,
    /// Top row.
    pub y: u16,
    /// Width in pixels.
    pub w: u16,
    /// Height in pixels.
    pub h: u16,
}

impl BBox {
    /// A box; see [`BBox::validate`] for the image check.
    pub const fn new(x: u16, y: u16, w: u16, h: u16) -> Self {
        Self { x, y, w, h }
    }
    /// The whole image.
    pub const FULL: BBox = BBox::new(0, 0, WIDTH as u16, HEIGHT as u16);
    /// Checks that the box is non-empty and inside the 320x240 image.
    pub fn validate(&self) -> Result<Self, VisionError> {
        if self.w == 0
            || self.h == 0
            || self.x as usize + self.w as usize > WIDTH
            || self.y as usize + self.h as usize > HEIGHT
        {
            return Err(VisionError::InvalidBbox);
        }
        Ok(*self)
    }
    /// From signed integers, as a caller (e.g. Python) may give them.
    pub fn from_i64(x: i64, y: i64, w: i64, h: i64) -> Result<Self, VisionError> {
        let ok = |v: i64| (0..=u16::MAX as i64).contains(&v);
        if !(ok(x) && ok(y) && ok(w) && ok(h)) {
            return Err(VisionError::InvalidBbox);
        }
        BBox::new(x as u16, y as u16, w as u16, h as u16).validate()
    }
    /// Area in pixels.
    pub fn area(&self) -> u32 {
        self.w as u32 * self.h as u32
    }
    /// Intersection over union with another box.
    pub fn iou(&self, o: &BBox) -> f64 {
        let x0 = self.x.max(o.x) as i32;
        let y0 = self.y.max(o.y) as i32;
        let x1 = (self.x + self.w).min(o.x + o.w) as i32;
        let y1 = (self.y + self.h).min(o.y + o.h) as i32;
        let inter = ((x1 - x0).max(0) * (y1 - y0).max(0)) as f64;
        let union = self.area() as f64 + o.area() as f64 - inter;
        if union <= 0.0 {
            0.0
        } else {
            inter / union
        }
    }
}
