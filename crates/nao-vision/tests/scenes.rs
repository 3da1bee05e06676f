//! Synthetic scenes shared by the integration tests: an unsaturated floor with noise, a white
//! wall band and one saturated two-tone cube, converted to YUYV like the camera (BT.601
//! limited range, chroma averaged over each pixel pair).

pub struct Rng(u64);
impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed ^ 0x5DEECE66D)
    }
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn gauss(&mut self) -> f64 {
        let u1 = self.uniform(1e-12, 1.0);
        let u2 = self.uniform(0.0, 1.0);
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

pub const COLOURS: [[f64; 3]; 4] =
    [[30.0, 60.0, 200.0], [200.0, 30.0, 35.0], [35.0, 160.0, 50.0], [215.0, 190.0, 30.0]];

pub struct Scene {
    pub yuyv: Vec<u8>,
    /// (x, y, w, h) of the cube rectangle.
    #[allow(dead_code)]
    pub cube: (usize, usize, usize, usize),
}

pub fn rgb_to_yuyv(rgb: &[[f64; 3]]) -> Vec<u8> {
    let mut out = vec![0u8; 320 * 240 * 2];
    let q = |v: f64| v.round().clamp(0.0, 255.0) as u8;
    for (i, pair) in rgb.chunks_exact(2).enumerate() {
        let yuv = |[r, g, b]: [f64; 3]| {
            (
                16.0 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0,
                128.0 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0,
                128.0 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0,
            )
        };
        let (y0, u0, v0) = yuv(pair[0]);
        let (y1, u1, v1) = yuv(pair[1]);
        out[4 * i..4 * i + 4].copy_from_slice(&[q(y0), q((u0 + u1) / 2.0), q(y1), q((v0 + v1) / 2.0)]);
    }
    out
}

/// One scene; `noise_seed` varies only the sensor noise so two frames of one scene differ.
pub fn scene(seed: u64, noise_seed: u64) -> Scene {
    let mut g = Rng::new(seed);
    let colour = COLOURS[(g.next() % 4) as usize];
    let floor = [g.uniform(110.0, 160.0), g.uniform(100.0, 140.0), g.uniform(90.0, 130.0)];
    let wall_rows = (g.next() % 60) as usize;
    let w = 12 + (g.next() % 70) as usize;
    let h = 12 + (g.next() % 60) as usize;
    let x = (g.next() as usize) % (320 - w);
    let y = wall_rows + (g.next() as usize) % (240 - h - wall_rows).max(1);
    let top = (h / 3).max(2);
    let shade_top = g.uniform(1.0, 1.15);
    let shade_front = g.uniform(0.65, 0.9);
    let mut n = Rng::new(noise_seed.wrapping_mul(31).wrapping_add(seed));
    let mut rgb = vec![[0.0; 3]; 320 * 240];
    for (i, p) in rgb.iter_mut().enumerate() {
        let (px, py) = (i % 320, i / 320);
        let base = if py < wall_rows {
            [235.0, 235.0, 232.0]
        } else if (x..x + w).contains(&px) && (y..y + h).contains(&py) {
            let s = if py < y + top { shade_top } else { shade_front };
            colour.map(|c| c * s)
        } else {
            let tex = 6.0 * ((px as f64 * 0.3).sin() * (py as f64 * 0.2).cos());
            floor.map(|c| c + tex)
        };
        *p = base.map(|c| c + 3.0 * n.gauss());
    }
    Scene { yuyv: rgb_to_yuyv(&rgb), cube: (x, y, w, h) }
}
