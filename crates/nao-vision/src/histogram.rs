//! The object model of §4.2: 32-bin hue and saturation histograms of the object patch,
//! min-max normalized to 0..255, and their back projection (§4.3.1).
//!
//! Everything here reproduces OpenCV exactly: `cv2.calcHist` with 32 bins over [0, 180) and
//! [0, 256), `cv2.normalize(..., 0, 255, NORM_MINMAX)` in `f32`, and `cv2.calcBackProject`
//! (value = the bin's normalized height rounded half-to-even and saturated to `u8`).

use crate::color::Chroma;
use crate::error::VisionError;
use crate::frame::{BBox, YuyvFrame, HSY_BYTES, PIXELS};

/// Bins per channel (§4.2).
pub const BINS: usize = 32;

/// How the back projection combines hue and saturation (spec §4).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Default)]
pub enum Mode {
    /// The thesis's two 1-D histograms: `B = round(B_H · B_S / 255)` (the default).
    #[default]
    Separable,
    /// One 32x32 hue–saturation histogram (`cv2.calcBackProject([hsv], [0, 1], ...)`).
    Joint,
}

/// The hue bin of `h` (0..=179), as OpenCV's `cvFloor(h · 32/180.0)`.
pub const HUE_BIN: [u8; 256] = {
    let mut t = [0u8; 256];
    let mut j = 0;
    while j < 256 {
        // floor(j·32/180) in exact integers; equal to OpenCV's f64 evaluation (checked in tests).
        let b = (j * 32) / 180;
        t[j] = if b > 31 { 31 } else { b as u8 };
        j += 1;
    }
    t
};

/// The saturation bin of `s` (0..=255): `s / 8`.
#[inline]
pub fn sat_bin(s: u8) -> usize {
    (s >> 3) as usize
}

/// Normalized histograms (f32, 0..255) of a patch, as OpenCV computes them.
#[derive(Clone, Debug, PartialEq)]
pub struct Histograms {
    /// Hue histogram, 32 bins over [0, 180).
    pub hue: [f32; BINS],
    /// Saturation histogram, 32 bins over [0, 256).
    pub sat: [f32; BINS],
    /// Joint histogram `[hue bin][sat bin]`.
    pub joint: [[f32; BINS]; BINS],
}

/// `cv2.normalize(src, None, 0, 255, cv2.NORM_MINMAX)` on f32 data, step for step.
/// Returns `false` when the data has no spread (OpenCV then yields all zeros).
fn normalize_minmax(data: &mut [f32]) -> bool {
    let (mut smin, mut smax) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in data.iter() {
        smin = smin.min(v as f64);
        smax = smax.max(v as f64);
    }
    let spread = smax - smin;
    let scale = 255.0 * if spread > f64::EPSILON { 1.0 / spread } else { 0.0 };
    let scale_f = scale as f32;
    let shift_f = 0.0f32 - (smin * scale_f as f64) as f32;
    for v in data.iter_mut() {
        *v = *v * scale_f + shift_f;
    }
    spread > f64::EPSILON
}

/// `saturate_cast<uchar>(float)`: round half to even, clamp to 0..=255.
fn saturate_u8(v: f32) -> u8 {
    if !(v > 0.0) {
        return 0;
    }
    if v >= 255.0 {
        return 255;
    }
    let floor = v as u32 as f32; // v in (0, 255): truncation is floor
    let frac = v - floor;
    let mut r = floor as u32;
    if frac > 0.5 || (frac == 0.5 && r % 2 == 1) {
        r += 1;
    }
    r as u8
}

/// An object specified by its histograms (§4.2), ready for back projection.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectModel {
    /// Which back projection to use.
    pub mode: Mode,
    /// The normalized histograms (all three are computed, whichever the mode).
    pub hist: Histograms,
    bp_hue: [u8; BINS],
    bp_sat: [u8; BINS],
    bp_joint: [[u8; BINS]; BINS],
}

impl ObjectModel {
    /// Builds the model from the patch `bbox` of a frame (§4.2). An empty or out-of-image box
    /// is [`VisionError::InvalidBbox`]; a histogram the mode needs that has no spread is
    /// [`VisionError::EmptyHistogram`].
    pub fn from_patch(frame: &YuyvFrame<'_>, bbox: BBox, mode: Mode) -> Result<Self, VisionError> {
        let bbox = bbox.validate()?;
        let mut hue = [0f32; BINS];
        let mut sat = [0f32; BINS];
        let mut joint = [[0f32; BINS]; BINS];
        for y in bbox.y as usize..(bbox.y + bbox.h) as usize {
            for x in bbox.x as usize..(bbox.x + bbox.w) as usize {
                let (yy, u, v) = frame.yuv(x, y);
                let (h, s) = crate::color::hue_saturation(yy, &Chroma::new(u, v));
                let (hb, sb) = (HUE_BIN[h as usize] as usize, sat_bin(s));
                hue[hb] += 1.0;
                sat[sb] += 1.0;
                joint[hb][sb] += 1.0;
            }
        }
        Self::from_counts(hue, sat, joint, mode)
    }

    /// Builds the model from raw (un-normalized) histogram counts.
    pub fn from_counts(
        mut hue: [f32; BINS],
        mut sat: [f32; BINS],
        mut joint: [[f32; BINS]; BINS],
        mode: Mode,
    ) -> Result<Self, VisionError> {
        let all = hue.iter().chain(sat.iter()).chain(joint.iter().flatten());
        if all.clone().any(|v| !v.is_finite() || *v < 0.0) {
            return Err(VisionError::InvalidParameter("histogram counts must be finite and >= 0"));
        }
        let hue_ok = normalize_minmax(&mut hue);
        let sat_ok = normalize_minmax(&mut sat);
        let joint_ok = normalize_minmax(joint.as_flattened_mut());
        let ok = match mode {
            Mode::Separable => hue_ok && sat_ok,
            Mode::Joint => joint_ok,
        };
        if !ok {
            return Err(VisionError::EmptyHistogram);
        }
        let mut bp_joint = [[0u8; BINS]; BINS];
        for (dst, src) in bp_joint.iter_mut().zip(joint.iter()) {
            for (d, s) in dst.iter_mut().zip(src.iter()) {
                *d = saturate_u8(*s);
            }
        }
        Ok(Self {
            mode,
            bp_hue: hue.map(saturate_u8),
            bp_sat: sat.map(saturate_u8),
            bp_joint,
            hist: Histograms { hue, sat, joint },
        })
    }

    /// The per-channel back projection of hue (`cv2.calcBackProject` of channel 0).
    #[inline]
    pub fn back_project_hue(&self, h: u8) -> u8 {
        self.bp_hue[HUE_BIN[h as usize] as usize]
    }

    /// The per-channel back projection of saturation.
    #[inline]
    pub fn back_project_sat(&self, s: u8) -> u8 {
        self.bp_sat[sat_bin(s)]
    }

    /// The back-projection value of a (hue bin, saturation bin) pair (bins < 32).
    #[inline]
    pub fn value_of_bins(&self, hue_bin: usize, sat_bin: usize) -> u8 {
        let (hb, sb) = (hue_bin % BINS, sat_bin % BINS);
        match self.mode {
            Mode::Separable => ((self.bp_hue[hb] as u32 * self.bp_sat[sb] as u32 + 127) / 255) as u8,
            Mode::Joint => self.bp_joint[hb][sb],
        }
    }

    /// The exact back-projection value of a pixel with hue `h` and saturation `s` (§4.3.1).
    #[inline]
    pub fn value(&self, h: u8, s: u8) -> u8 {
        match self.mode {
            Mode::Separable => {
                let p = self.back_project_hue(h) as u32 * self.back_project_sat(s) as u32;
                ((p + 127) / 255) as u8
            }
            Mode::Joint => self.bp_joint[HUE_BIN[h as usize] as usize][sat_bin(s)],
        }
    }

    /// The exact back projection of an HSY image (`3 x 76,800` bytes) into `out` (76,800 bytes).
    pub fn back_project_hsy(&self, hsy: &[u8], out: &mut [u8]) -> Result<(), VisionError> {
        if hsy.len() != HSY_BYTES {
            return Err(VisionError::BufferSize { what: "HSY image", expected: HSY_BYTES, got: hsy.len() });
        }
        if out.len() != PIXELS {
            return Err(VisionError::BufferSize {
                what: "back projection",
                expected: PIXELS,
                got: out.len(),
            });
        }
        for (px, o) in hsy.chunks_exact(3).zip(out.iter_mut()) {
            *o = self.value(px[0], px[1]);
        }
        Ok(())
    }

    /// The exact back projection of a YUYV frame (the reference chain, no approximation).
    pub fn back_project(&self, frame: &YuyvFrame<'_>, out: &mut [u8]) -> Result<(), VisionError> {
        if out.len() != PIXELS {
            return Err(VisionError::BufferSize {
                what: "back projection",
                expected: PIXELS,
                got: out.len(),
            });
        }
        for (src, dst) in frame.bytes().chunks_exact(4).zip(out.chunks_exact_mut(2)) {
            let c = Chroma::new(src[1], src[3]);
            let (h0, s0) = crate::color::hue_saturation(src[0], &c);
            let (h1, s1) = crate::color::hue_saturation(src[2], &c);
            dst[0] = self.value(h0, s0);
            dst[1] = self.value(h1, s1);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hue_bins_equal_opencv_double_floor() {
        let t = 32.0f64 / 180.0;
        for (j, &bin) in HUE_BIN.iter().enumerate().take(180) {
            assert_eq!(bin as f64, libm_floor(j as f64 * t), "hue {j}");
        }
    }

    fn libm_floor(v: f64) -> f64 {
        let t = v as i64 as f64;
        if t > v {
            t - 1.0
        } else {
            t
        }
    }

    #[test]
    fn saturate_rounds_half_even() {
        assert_eq!(saturate_u8(0.5), 0);
        assert_eq!(saturate_u8(1.5), 2);
        assert_eq!(saturate_u8(2.5), 2);
        assert_eq!(saturate_u8(2.51), 3);
        assert_eq!(saturate_u8(-3.0), 0);
        assert_eq!(saturate_u8(300.0), 255);
        assert_eq!(saturate_u8(f32::NAN), 0);
    }

    #[test]
    fn flat_histogram_is_rejected() {
        let r = ObjectModel::from_counts([1.0; BINS], [0.0; BINS], [[0.0; BINS]; BINS], Mode::Separable);
        assert_eq!(r.unwrap_err(), VisionError::EmptyHistogram);
    }

    #[test]
    fn separable_value_is_rounded_product() {
        let mut hue = [0.0; BINS];
        hue[21] = 10.0;
        hue[3] = 5.0;
        let mut sat = [0.0; BINS];
        sat[31] = 4.0;
        sat[30] = 1.0;
        let mut joint = [[0.0; BINS]; BINS];
        joint[21][31] = 1.0;
        let m = ObjectModel::from_counts(hue, sat, joint, Mode::Separable).unwrap();
        // hue bin 21 → 255, sat bin 30 → 63.75 → 64; 255·64/255 = 64.
        assert_eq!(m.value(120, 240), 64);
        // hue bin 3 → 127.5 → 128 (half to even), sat bin 31 → 255: 128.
        assert_eq!(m.value(17, 255), 128);
        assert_eq!(m.value(0, 0), 0);
    }
}
