//! The camera renderer: what a Nao camera sees, in YUYV, through the calibrated lens.
//!
//! Every output pixel has a precomputed ray (undistorted through the camera's calibration).
//! The floor and the walls are hit analytically; cubes and robot links are boxes, each tested
//! only on the pixels its projected bounds cover. Shading is ambient + Lambert; then the
//! sensor: RGB → YUYV (BT.601 limited range, chroma averaged over each pixel pair), Gaussian
//! noise, and optional motion blur (the average of the frame at the start and end of the
//! exposure). All randomness comes from the caller's seeded generator.

use nalgebra::{Isometry3, Point3, Vector3};
use nao_geom::camera::{CameraModel, Pixel};
use rand::Rng;
use rand_distr::{Distribution, Normal};

/// Image size.
pub const W: usize = 320;
/// Image size.
pub const H: usize = 240;

/// Room geometry and colours.
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    /// Half the side of the square floor, m (1.0 for the thesis's 2 m room).
    pub half_size: f64,
    /// Wall height, m.
    pub wall_height: f64,
    /// Floor RGB (unsaturated brown).
    pub floor: [f32; 3],
    /// Wall RGB (white).
    pub wall: [f32; 3],
    /// Beyond the room (unsaturated grey).
    pub outside: [f32; 3],
}

impl Default for Room {
    fn default() -> Self {
        Self {
            half_size: 1.0,
            wall_height: 0.3,
            floor: [150.0, 128.0, 112.0],
            wall: [238.0, 238.0, 234.0],
            outside: [120.0, 120.0, 118.0],
        }
    }
}

/// A box to draw: its pose in the room, half extents and RGB.
#[derive(Clone, Copy, Debug)]
pub struct Solid {
    /// Room-from-box pose.
    pub pose: Isometry3<f64>,
    /// Half extents, m.
    pub half: Vector3<f64>,
    /// RGB, 0..255.
    pub colour: [f32; 3],
}

/// The rays of a camera's pixels (optical frame, unit length).
pub struct RayTable {
    rays: Vec<Vector3<f32>>,
    camera: CameraModel,
    /// The lens model's monotonic normalized radius, found once (a bisection).
    max_radius: f64,
}

impl RayTable {
    /// Undistorts every pixel centre once.
    pub fn new(camera: &CameraModel) -> Self {
        let mut rays = Vec::with_capacity(W * H);
        for v in 0..H {
            for u in 0..W {
                let r = camera
                    .pixel_to_ray(Pixel::new(u as f64, v as f64))
                    .map(|r| r.inner.normalize())
                    .unwrap_or(Vector3::new(0.0, 0.0, 1.0));
                rays.push(r.cast::<f32>());
            }
        }
        Self { rays, camera: *camera, max_radius: camera.distortion.monotonic_radius() }
    }
    /// The camera this table was made for.
    pub fn camera(&self) -> &CameraModel {
        &self.camera
    }
}

/// Light direction (towards the light) and ambient share: a mostly diffuse room light.
const LIGHT: [f32; 3] = [0.3, 0.2, 0.93];
const AMBIENT: f32 = 0.55;
/// Share of the hemisphere (sky/ceiling) term in the diffuse light.
const HEMISPHERE: f32 = 0.6;

/// 2²³: adding it to a float in [0, 2²³) leaves the nearest integer in the mantissa bits.
const ROUND_MAGIC: f32 = 8_388_608.0;

/// The nearest integer to `v` for 0 ≤ v < 2²³ (a float add and a bit move; no saturating
/// conversion).
#[inline(always)]
fn round_small(v: f32) -> u32 {
    (v + ROUND_MAGIC).to_bits() & 0x7F_FFFF
}

fn floor_texture(x: f32, y: f32) -> f32 {
    // a little deterministic texture: a fine hash (7.3 mm cells) plus coarse tiles of 16x16
    // fine cells (11.7 cm); the offset keeps the argument positive (|x|, |y| ≤ the room)
    let cell = |v: f32| round_small((v + 64.0) * 137.0);
    // 10 bits of a multiplicative hash of the two cell indices
    let hash =
        |a: u32, b: u32| ((a.wrapping_mul(0x9E37_79B9) ^ b.wrapping_mul(0x85EB_CA6B)) >> 22) as i32 as f32;
    let (cx, cy) = (cell(x), cell(y));
    let fine = (hash(cx, cy) / 1024.0 - 0.5) * 6.0;
    fine + (hash(cx >> 4, cy >> 4) / 1024.0 - 0.5) * 8.0
}

/// `a.min(b)` without the NaN handling (one `minss`): the callers' values are never NaN.
#[inline(always)]
fn fmin(a: f32, b: f32) -> f32 {
    if a < b {
        a
    } else {
        b
    }
}

/// `a.max(b)` without the NaN handling (one `maxss`).
#[inline(always)]
fn fmax(a: f32, b: f32) -> f32 {
    if a > b {
        a
    } else {
        b
    }
}

fn shade(colour: [f32; 3], normal: Vector3<f32>) -> [f32; 3] {
    let l = Vector3::new(LIGHT[0], LIGHT[1], LIGHT[2]).normalize();
    let lambert = normal.dot(&l).max(0.0);
    let hemi = 0.5 + 0.5 * normal.z;
    let k = AMBIENT + (1.0 - AMBIENT) * (HEMISPHERE * hemi + (1.0 - HEMISPHERE) * lambert);
    colour.map(|c| c * k)
}

/// Ray / box slab test in the box frame: the entry distance, or `None` when the ray misses
/// the box, starts inside it or meets it behind the origin. Branch-light: the caller asks
/// [`box_normal`] for the face only when the hit is the nearest.
#[inline(always)]
fn ray_box(o: &Vector3<f32>, d: &Vector3<f32>, half: &Vector3<f32>) -> Option<f32> {
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    for i in 0..3 {
        // a zero component gets a huge inverse: the slab then holds all t or none
        let inv = if d[i].abs() < 1e-12 { 1e30f32.copysign(d[i]) } else { 1.0 / d[i] };
        let (a, b) = ((-half[i] - o[i]) * inv, (half[i] - o[i]) * inv);
        t0 = fmax(t0, fmin(a, b));
        t1 = fmin(t1, fmax(a, b));
    }
    (t0 <= t1 && t0 >= 1e-4).then_some(t0)
}

/// The outward normal (box frame) of the face a ray enters at distance `t`.
fn box_normal(o: &Vector3<f32>, d: &Vector3<f32>, half: &Vector3<f32>, t: f32) -> Vector3<f32> {
    let p = o + d * t;
    // the face whose plane the entry point is nearest (relative to the half extent)
    let mut axis = 0;
    let mut best = f32::INFINITY;
    for i in 0..3 {
        let gap = (half[i] - p[i].abs()).abs() / half[i].max(1e-6);
        if gap < best {
            best = gap;
            axis = i;
        }
    }
    let mut n = Vector3::zeros();
    n[axis] = if p[axis] >= 0.0 { 1.0 } else { -1.0 };
    n
}

/// Renders RGB (f32, 0..255) into `rgb` (W*H*3) for a camera whose Nao-oriented frame sits at
/// `room_from_camera`.
pub fn render_rgb(
    table: &RayTable,
    room_from_camera: &Isometry3<f64>,
    room: &Room,
    solids: &[Solid],
    rgb: &mut [f32],
    depth: &mut [f32],
) {
    render_room(table, room_from_camera, room, rgb, depth);
    render_solids(table, room_from_camera, solids, rgb, depth);
}

/// The floor, the walls and beyond, hit analytically for every pixel.
#[inline(never)]
fn render_room(
    table: &RayTable,
    room_from_camera: &Isometry3<f64>,
    room: &Room,
    rgb: &mut [f32],
    depth: &mut [f32],
) {
    let r_cam = room_from_camera.rotation.to_rotation_matrix().into_inner().cast::<f32>();
    // optical → camera (eq. 2.17 inverse): x_c = z_o, y_c = −x_o, z_c = −y_o
    let o = room_from_camera.translation.vector;
    let (ox, oy, oz) = (o.x as f32, o.y as f32, o.z as f32);
    let hs = room.half_size as f32;
    let wall_h = room.wall_height as f32;
    // constant normals, constant shading: the floor and each wall's colour once per frame
    let k_floor = shade([1.0; 3], Vector3::new(0.0, 0.0, 1.0))[0];
    let floor = room.floor;
    let wall_x =
        [shade(room.wall, Vector3::new(1.0, 0.0, 0.0)), shade(room.wall, Vector3::new(-1.0, 0.0, 0.0))];
    let wall_y =
        [shade(room.wall, Vector3::new(0.0, 1.0, 0.0)), shade(room.wall, Vector3::new(0.0, -1.0, 0.0))];
    for ((ray, px), dep) in table.rays.iter().zip(rgb.chunks_exact_mut(3)).zip(depth.iter_mut()) {
        let d = r_cam * Vector3::new(ray.z, -ray.x, -ray.y);
        let (dx, dy, dz) = (d.x, d.y, d.z);
        let mut best_t = f32::INFINITY;
        let mut colour = room.outside;
        // floor
        if dz < -1e-9 {
            let t = -oz / dz;
            let (x, y) = (ox + t * dx, oy + t * dy);
            if x.abs() <= hs && y.abs() <= hs {
                // the room is convex: a ray from inside reaching the floor inside crosses no wall
                let tex = floor_texture(x, y);
                px.copy_from_slice(&[
                    (floor[0] + tex) * k_floor,
                    (floor[1] + tex) * k_floor,
                    (floor[2] + tex) * k_floor,
                ]);
                *dep = t;
                continue;
            }
        }
        // walls: from inside the square only the wall the ray heads for on each axis; `d` and
        // `o` along the axis, `d2`/`o2` along the other one
        let mut wall = |d: f32, o: f32, d2: f32, o2: f32, shades: &[[f32; 3]; 2]| {
            if d.abs() > 1e-12 {
                let (plane, side) = if d > 0.0 { (hs, 1) } else { (-hs, 0) };
                let t = (plane - o) / d;
                if t > 0.0
                    && t < best_t
                    && (0.0..=wall_h).contains(&(oz + t * dz))
                    && (o2 + t * d2).abs() <= hs
                {
                    best_t = t;
                    colour = shades[side];
                }
            }
        };
        wall(dx, ox, dy, oy, &wall_x);
        wall(dy, oy, dx, ox, &wall_y);
        px.copy_from_slice(&colour);
        *dep = best_t;
    }
}

/// Draws the solids over the background, each on the pixels its projected bounds cover.
#[inline(never)]
fn render_solids(
    table: &RayTable,
    room_from_camera: &Isometry3<f64>,
    solids: &[Solid],
    rgb: &mut [f32],
    depth: &mut [f32],
) {
    let o = room_from_camera.translation.vector;
    let camera_from_room = room_from_camera.inverse();
    let mut spans = [(0u16, 0u16); H];
    for s in solids {
        let camera_from_box = camera_from_room * s.pose;
        let Some((u0, v0, u1, v1)) = projected_bounds(table.camera(), &camera_from_box, &s.half) else {
            continue;
        };
        // per-row spans of the silhouette where the lens model allows, else the rectangle
        let tight = silhouette_spans(table.camera(), table.max_radius, &camera_from_box, &s.half, &mut spans);
        let box_from_room = s.pose.inverse();
        let oc = (box_from_room * Point3::from(o)).coords.cast::<f32>();
        let rot = (box_from_room.rotation.to_rotation_matrix().into_inner()
            * room_from_camera.rotation.to_rotation_matrix().into_inner())
        .cast::<f32>();
        let half = s.half.cast::<f32>();
        let rot_room = s.pose.rotation.to_rotation_matrix().into_inner().cast::<f32>();
        for (v, span) in spans.iter().enumerate().take(v1).skip(v0) {
            let (a, b) = if tight { (span.0 as usize, span.1 as usize) } else { (u0, u1) };
            for u in a.max(u0)..b.min(u1) {
                let i = v * W + u;
                let ray = table.rays[i];
                let d = rot * Vector3::new(ray.z, -ray.x, -ray.y);
                if let Some(t) = ray_box(&oc, &d, &half) {
                    if t < depth[i] {
                        depth[i] = t;
                        let n = box_normal(&oc, &d, &half, t);
                        let c = shade(s.colour, rot_room * n);
                        rgb[3 * i..3 * i + 3].copy_from_slice(&c);
                    }
                }
            }
        }
    }
}

/// Samples along each of a box's 12 edges (the silhouette's boundary is made of edges).
const EDGE_SAMPLES: usize = 8;
/// Pixels added on each side of a row's span (chords of the distorted edges, pixel centres).
const SPAN_MARGIN: f64 = 1.5;

/// Per-row pixel spans `[a, b)` covering a box's distorted silhouette: the box's edges are
/// sampled, projected through the lens and every row takes the x-range of the edge pieces
/// crossing it, widened by [`SPAN_MARGIN`]. Rows not crossed get an empty span. Returns
/// `false` (spans unusable) when a sample lies behind the camera or outside the lens model's
/// monotonic domain (`max_radius`, normalized).
fn silhouette_spans(
    camera: &CameraModel,
    max_radius: f64,
    camera_from_box: &Isometry3<f64>,
    half: &Vector3<f64>,
    spans: &mut [(u16, u16); H],
) -> bool {
    let mut lo = [f64::INFINITY; H];
    let mut hi = [f64::NEG_INFINITY; H];
    let corner = |k: usize| {
        Vector3::new(
            if k & 1 == 0 { -half.x } else { half.x },
            if k & 2 == 0 { -half.y } else { half.y },
            if k & 4 == 0 { -half.z } else { half.z },
        )
    };
    for k in 0..8 {
        for bit in [1usize, 2, 4] {
            if k & bit != 0 {
                continue;
            }
            let (a, b) = (corner(k), corner(k | bit));
            let mut prev: Option<(f64, f64)> = None;
            for j in 0..=EDGE_SAMPLES {
                let p = camera_from_box * Point3::from(a + (b - a) * (j as f64 / EDGE_SAMPLES as f64));
                let opt = nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-p.y, -p.z, p.x);
                let Ok(px) = camera.project_within_radius(&opt, max_radius) else { return false };
                let cur = (px.x, px.y);
                let (x0, y0) = prev.unwrap_or(cur);
                let (ya, yb) = (y0.min(cur.1) - SPAN_MARGIN, y0.max(cur.1) + SPAN_MARGIN);
                let (xa, xb) = (x0.min(cur.0) - SPAN_MARGIN, x0.max(cur.0) + SPAN_MARGIN);
                // pixel row v covers y in [v - 0.5, v + 0.5) around its centre
                let r0 = (ya + 0.5).floor().max(0.0) as usize;
                let r1 = ((yb + 0.5).floor() as isize).min(H as isize - 1);
                for r in r0..=(r1.max(-1) as usize).min(H - 1) {
                    if r1 < 0 {
                        break;
                    }
                    lo[r] = lo[r].min(xa);
                    hi[r] = hi[r].max(xb);
                }
                prev = Some(cur);
            }
        }
    }
    for (r, span) in spans.iter_mut().enumerate() {
        *span = if lo[r] <= hi[r] {
            let a = (lo[r] + 0.5).floor().clamp(0.0, W as f64) as u16;
            let b = ((hi[r] + 0.5).floor() + 1.0).clamp(0.0, W as f64) as u16;
            (a, b)
        } else {
            (0, 0)
        };
    }
    true
}

/// The pixel rectangle covering a box's projection (with a margin), or the whole image when
/// a corner is behind the camera or outside the lens model's domain; `None` when the box is
/// entirely behind the camera.
fn projected_bounds(
    camera: &CameraModel,
    camera_from_box: &Isometry3<f64>,
    half: &Vector3<f64>,
) -> Option<(usize, usize, usize, usize)> {
    // Cull by the bounding sphere against a frustum wider than the lens (±32° x ±26°).
    let c = camera_from_box.translation.vector;
    let r = half.norm();
    let (th, tv) = (32f64.to_radians().tan(), 26f64.to_radians().tan());
    if c.x < -r
        || c.y.abs() - c.x * th > r * (1.0 + th * th).sqrt()
        || c.z.abs() - c.x * tv > r * (1.0 + tv * tv).sqrt()
    {
        return None;
    }
    let (mut u0, mut v0, mut u1, mut v1) =
        (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    // Corners in the Nao camera frame (x forward). Corners behind the near plane are replaced
    // by the points where the box's edges cross it, so a link reaching behind the camera
    // still gets the bounds of its visible part, not the whole image.
    const NEAR: f64 = 1e-3;
    let corners: [Vector3<f64>; 8] = core::array::from_fn(|k| {
        let c = Vector3::new(
            if k & 1 == 0 { -half.x } else { half.x },
            if k & 2 == 0 { -half.y } else { half.y },
            if k & 4 == 0 { -half.z } else { half.z },
        );
        (camera_from_box * Point3::from(c)).coords
    });
    let in_front = corners.iter().filter(|p| p.x > NEAR).count();
    if in_front == 0 {
        return None;
    }
    let mut add = |p: &Vector3<f64>| {
        // Nao camera → optical
        let opt = nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-p.y, -p.z, p.x);
        match camera.project_ideal(&opt) {
            Ok(px) => {
                u0 = u0.min(px.x);
                v0 = v0.min(px.y);
                u1 = u1.max(px.x);
                v1 = v1.max(px.y);
                true
            }
            Err(_) => false,
        }
    };
    let mut ok = true;
    for (k, p) in corners.iter().enumerate() {
        if p.x > NEAR {
            ok &= add(p);
            continue;
        }
        // the three edges from this corner to corners in front
        for bit in [1, 2, 4] {
            let q = &corners[k ^ bit];
            if q.x > NEAR {
                let s = (NEAR - p.x) / (q.x - p.x);
                ok &= add(&(p + (q - p) * s));
            }
        }
    }
    if !ok {
        return Some((0, 0, W, H));
    }
    let clamp = |v: f64, hi: usize| v.clamp(0.0, hi as f64) as usize;
    let (a, b, c, d) = (clamp(u0 - 14.0, W), clamp(v0 - 14.0, H), clamp(u1 + 15.0, W), clamp(v1 + 15.0, H));
    if a >= c || b >= d {
        return None;
    }
    Some((a, b, c, d))
}

/// Entries of the unit-Gaussian table the sensor noise is drawn from (1 MiB of f32: a frame
/// reads 460,800 samples, so its noise pattern repeats less than twice).
const NOISE_TABLE: usize = 1 << 18;
/// Samples one pixel pair reads.
const PAIR_SAMPLES: usize = 6;

/// A table of unit Gaussian samples; each frame reads it contiguously from a random start
/// (so frames differ, and the same seed gives the same bytes). Built once per process.
pub struct NoiseTable(&'static [f32]);

impl NoiseTable {
    /// The table, drawn from a fixed generator on first use; its last six
    /// entries repeat its first ones so a pair's samples never wrap.
    pub fn new() -> Self {
        static TABLE: std::sync::OnceLock<Vec<f32>> = std::sync::OnceLock::new();
        Self(TABLE.get_or_init(|| {
            let mut g = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0x5EED);
            let n = Normal::new(0.0f32, 1.0).expect("unit normal");
            let mut t: Vec<f32> = (0..NOISE_TABLE).map(|_| n.sample(&mut g)).collect();
            t.extend_from_within(..PAIR_SAMPLES);
            t
        }))
    }
}

impl Default for NoiseTable {
    fn default() -> Self {
        Self::new()
    }
}

/// RGB → YUYV as the camera delivers it (BT.601 limited range, chroma averaged over each
/// pixel pair), with Gaussian noise of `noise_sigma` (RGB units) drawn via `rng`.
pub fn rgb_to_yuyv(rgb: &[f32], noise_sigma: f32, rng: &mut impl Rng, out: &mut [u8]) {
    rgb_to_yuyv_with(rgb, noise_sigma, rng, &NoiseTable::new(), out)
}

/// As [`rgb_to_yuyv`] with a prepared noise table. The noise is independent per RGB channel
/// (correlated in YUV, as a sensor's is).
pub fn rgb_to_yuyv_with(
    rgb: &[f32],
    noise_sigma: f32,
    rng: &mut impl Rng,
    table: &NoiseTable,
    out: &mut [u8],
) {
    rgb_to_yuyv_blend(rgb, None, noise_sigma, rng, table, out)
}

/// As [`rgb_to_yuyv_with`] of the mean of `rgb` and `other` when given (a blurred exposure).
fn rgb_to_yuyv_blend(
    rgb: &[f32],
    other: Option<&[f32]>,
    noise_sigma: f32,
    rng: &mut impl Rng,
    table: &NoiseTable,
    out: &mut [u8],
) {
    match other {
        Some(other) => convert_pairs(
            rgb.chunks_exact(6)
                .zip(other.chunks_exact(6))
                .map(|(a, b)| core::array::from_fn(|c| 0.5 * (a[c] + b[c]))),
            noise_sigma,
            rng,
            table,
            out,
        ),
        None => convert_pairs(
            rgb.chunks_exact(6).map(|a| core::array::from_fn(|c| a[c])),
            noise_sigma,
            rng,
            table,
            out,
        ),
    }
}

/// The YUYV conversion of a stream of RGB pixel pairs (see [`rgb_to_yuyv`]).
#[inline(always)]
fn convert_pairs(
    pairs: impl Iterator<Item = [f32; 6]>,
    noise_sigma: f32,
    rng: &mut impl Rng,
    table: &NoiseTable,
    out: &mut [u8],
) {
    // clamped to 0..255, then rounded to the nearest integer (ties to even)
    let q = |v: f32| round_small(fmax(0.0, fmin(v, 255.0))) as u8;
    let k0: usize = rng.random::<u32>() as usize;
    const S: f32 = 1.0 / 255.0;
    let (yr, yg, yb) = (65.481 * S, 128.553 * S, 24.966 * S);
    // chroma of the pair's mean: half of each pixel's coefficient
    let (ur, ug, ub) = (-37.797 * S / 2.0, -74.203 * S / 2.0, 112.0 * S / 2.0);
    let (vr, vg, vb) = (112.0 * S / 2.0, -93.786 * S / 2.0, -18.214 * S / 2.0);
    for (j, (p, o)) in pairs.zip(out.chunks_exact_mut(4)).enumerate() {
        // the j-th pair reads the samples k0 + 6j .. k0 + 6j + 5 (mod the table's length)
        let base = k0.wrapping_add(PAIR_SAMPLES * j) & (NOISE_TABLE - 1);
        let n: &[f32; PAIR_SAMPLES] = table.0[base..base + PAIR_SAMPLES].try_into().expect("padded table");
        let p: [f32; 6] = core::array::from_fn(|c| p[c] + noise_sigma * n[c]);
        let y0 = 16.0 + yr * p[0] + yg * p[1] + yb * p[2];
        let y1 = 16.0 + yr * p[3] + yg * p[4] + yb * p[5];
        let (r, g, b) = (p[0] + p[3], p[1] + p[4], p[2] + p[5]);
        let u = 128.0 + ur * r + ug * g + ub * b;
        let v = 128.0 + vr * r + vg * g + vb * b;
        o.copy_from_slice(&[q(y0), q(u), q(y1), q(v)]);
    }
}

/// YUYV → RGB (for saving PNGs a person can look at).
pub fn yuyv_to_rgb8(yuyv: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(W * H * 3);
    for px in yuyv.chunks_exact(4) {
        let c = nao_vision::color::Chroma::new(px[1], px[3]);
        out.extend_from_slice(&c.rgb(px[0]));
        out.extend_from_slice(&c.rgb(px[2]));
    }
    out
}

/// Writes an RGB8 320x240 image as PNG.
pub fn save_png(path: &std::path::Path, rgb8: &[u8]) -> std::io::Result<()> {
    let file = std::fs::File::create(path)?;
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), W as u32, H as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header().map_err(std::io::Error::other)?;
    w.write_image_data(rgb8).map_err(std::io::Error::other)?;
    Ok(())
}

/// A renderer for one camera: its ray table and working buffers.
pub struct Renderer {
    table: RayTable,
    noise: NoiseTable,
    rgb: Vec<f32>,
    rgb_blur: Vec<f32>,
    /// The previous frame's sharp view and the camera pose it was seen from: the start of
    /// the next frame's exposure when the camera moves (motion blur), so it is not rendered
    /// twice.
    rgb_prev: Vec<f32>,
    prev_pose: Option<Isometry3<f64>>,
    depth: Vec<f32>,
    /// The room alone (colour, depth) as last seen, and the camera pose and room it was
    /// rendered for: a camera at rest (bowing, grasping) re-renders only the solids.
    room_rgb: Vec<f32>,
    room_depth: Vec<f32>,
    room_key: Option<(Isometry3<f64>, Room)>,
    reuse_room: bool,
}

impl Renderer {
    /// A renderer for a calibrated camera.
    pub fn new(camera: &CameraModel) -> Self {
        Self {
            table: RayTable::new(camera),
            noise: NoiseTable::new(),
            rgb: vec![0.0; W * H * 3],
            rgb_blur: vec![0.0; W * H * 3],
            rgb_prev: vec![0.0; W * H * 3],
            prev_pose: None,
            depth: vec![0.0; W * H],
            room_rgb: vec![0.0; W * H * 3],
            room_depth: vec![0.0; W * H],
            room_key: None,
            reuse_room: true,
        }
    }

    /// Whether a camera at rest reuses the room's image (default on; off re-renders the room
    /// every frame, as a moving camera must — for measurements).
    pub fn set_room_reuse(&mut self, on: bool) {
        self.reuse_room = on;
        self.room_key = None;
    }

    /// The room and the solids as seen from `room_from_camera` into `rgb`/`depth`, reusing
    /// the room's image when the camera has not moved (bit-equal pose, same room).
    fn render_view(&mut self, room_from_camera: &Isometry3<f64>, room: &Room, solids: &[Solid], blur: bool) {
        let hit = self.reuse_room
            && self.room_key.as_ref().is_some_and(|(pose, r)| pose == room_from_camera && r == room);
        if !hit {
            render_room(&self.table, room_from_camera, room, &mut self.room_rgb, &mut self.room_depth);
            self.room_key = Some((*room_from_camera, room.clone()));
        }
        let rgb = if blur { &mut self.rgb_blur } else { &mut self.rgb };
        rgb.copy_from_slice(&self.room_rgb);
        self.depth.copy_from_slice(&self.room_depth);
        render_solids(&self.table, room_from_camera, solids, rgb, &mut self.depth);
    }

    /// Renders a YUYV frame into `out` (153,600 bytes). With `blur_from`, the frame is the mean
    /// of the views from `blur_from` and `room_from_camera` (motion during the exposure). When
    /// `blur_from` is the pose of the previous frame rendered here, that frame's sharp view is
    /// the exposure's start (the world as it was then) and is not rendered again.
    #[allow(clippy::too_many_arguments)]
    pub fn render(
        &mut self,
        room_from_camera: &Isometry3<f64>,
        blur_from: Option<&Isometry3<f64>>,
        room: &Room,
        solids: &[Solid],
        noise_sigma: f32,
        rng: &mut impl Rng,
        out: &mut [u8],
    ) {
        self.render_view(room_from_camera, room, solids, false);
        let start: Option<&[f32]> = match blur_from {
            None => None,
            Some(prev) if self.prev_pose.as_ref() == Some(prev) => Some(&self.rgb_prev),
            Some(prev) => {
                self.render_view(prev, room, solids, true);
                Some(&self.rgb_blur)
            }
        };
        rgb_to_yuyv_blend(&self.rgb, start, noise_sigma, rng, &self.noise, out);
        // this frame's sharp view is the next one's exposure start
        std::mem::swap(&mut self.rgb, &mut self.rgb_prev);
        self.prev_pose = Some(*room_from_camera);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};
    use nao_geom::camera::BOTTOM_CAMERA_V33;
    use nao_vision::{find_saturated_blob, BBox, Labeller, YuyvFrame};
    use rand::SeedableRng;

    fn camera_pose(x: f64, y: f64, z: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(0.0, pitch, yaw))
    }

    fn blue_cube(x: f64, y: f64) -> Solid {
        Solid {
            pose: Isometry3::translation(x, y, 0.025),
            half: Vector3::new(0.025, 0.025, 0.025),
            colour: [30.0, 60.0, 200.0],
        }
    }

    /// A thin 5 cm tile: its silhouette's centroid is its projected centre (a cube's is not:
    /// its top and side faces bias the centroid).
    fn blue_tile(x: f64, y: f64) -> Solid {
        Solid {
            pose: Isometry3::translation(x, y, 0.001),
            half: Vector3::new(0.025, 0.025, 0.001),
            colour: [30.0, 60.0, 200.0],
        }
    }

    #[test]
    fn cube_renders_where_geometry_projects_it() {
        let cam = BOTTOM_CAMERA_V33;
        let mut r = Renderer::new(&cam);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut labeller = Box::new(Labeller::new());
        let pose = camera_pose(-0.5, 0.0, 0.45, 0.9, 0.0);
        // centre of the image and near the corners (distortion matters there)
        for (cx, cy) in [(0.0, 0.0), (-0.12, 0.09), (0.1, -0.1), (-0.04, 0.13), (0.12, 0.12)] {
            let target = Vector3::new(-0.5 + 0.35 + cx, cy, 0.001);
            let solids = [blue_tile(target.x, target.y)];
            let mut out = vec![0u8; W * H * 2];
            r.render(&pose, None, &Room::default(), &solids, 0.0, &mut rng, &mut out);
            let f = YuyvFrame::new(&out).unwrap();
            let blob =
                find_saturated_blob(&f, BBox::FULL, 100, 20, &mut labeller).unwrap().expect("cube visible");
            let b = blob.bbox;
            assert!(
                b.x > 0 && b.y > 0 && b.x + b.w < 320 && b.y + b.h < 240,
                "test tile must not touch the border: {b:?}"
            );
            // the cube's visible centre: project its centre (the top face biases the blob slightly)
            let p = pose.inverse() * Point3::from(target);
            let px = cam
                .project(&nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-p.y, -p.z, p.x))
                .unwrap();
            let d = ((blob.centroid.0 - px.x).powi(2) + (blob.centroid.1 - px.y).powi(2)).sqrt();
            assert!(
                d < 1.0,
                "cube at {cx},{cy}: blob {:?} vs projected ({:.1},{:.1})",
                blob.centroid,
                px.x,
                px.y
            );
        }
    }

    #[test]
    fn same_seed_same_bytes_and_noise_differs() {
        let mut r = Renderer::new(&BOTTOM_CAMERA_V33);
        let pose = camera_pose(0.0, 0.0, 0.45, 0.7, 0.3);
        let solids = [blue_cube(0.4, 0.1)];
        let mut a = vec![0u8; W * H * 2];
        let mut b = vec![0u8; W * H * 2];
        let mut c = vec![0u8; W * H * 2];
        r.render(
            &pose,
            None,
            &Room::default(),
            &solids,
            2.0,
            &mut rand_chacha::ChaCha8Rng::seed_from_u64(5),
            &mut a,
        );
        r.render(
            &pose,
            None,
            &Room::default(),
            &solids,
            2.0,
            &mut rand_chacha::ChaCha8Rng::seed_from_u64(5),
            &mut b,
        );
        r.render(
            &pose,
            None,
            &Room::default(),
            &solids,
            2.0,
            &mut rand_chacha::ChaCha8Rng::seed_from_u64(6),
            &mut c,
        );
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn motion_blur_is_the_mean_of_the_exposure_start_and_end() {
        let (start, end) = (camera_pose(0.0, 0.0, 0.45, 0.7, 0.30), camera_pose(0.0, 0.0, 0.45, 0.7, 0.36));
        let solids = [blue_cube(0.4, 0.1)];
        let rng = || rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let frame = |r: &mut Renderer, pose: &Isometry3<f64>, blur: Option<&Isometry3<f64>>| {
            let mut out = vec![0u8; W * H * 2];
            r.render(pose, blur, &Room::default(), &solids, 0.0, &mut rng(), &mut out);
            out
        };
        // the start view rendered for this frame, or kept from the previous frame: the same
        let fresh = frame(&mut Renderer::new(&BOTTOM_CAMERA_V33), &end, Some(&start));
        let mut r = Renderer::new(&BOTTOM_CAMERA_V33);
        let sharp_start = frame(&mut r, &start, None);
        let reused = frame(&mut r, &end, Some(&start));
        assert_eq!(fresh, reused);
        // and it lies between the two sharp views, differing from both at the cube's edges
        let sharp_end = frame(&mut Renderer::new(&BOTTOM_CAMERA_V33), &end, None);
        let between = fresh
            .iter()
            .zip(&sharp_start)
            .zip(&sharp_end)
            .all(|((&m, &a), &b)| m as i32 >= a.min(b) as i32 - 1 && m as i32 <= a.max(b) as i32 + 1);
        assert!(between, "a blurred byte outside its two views");
        let differ =
            |a: &[u8], b: &[u8]| a.iter().zip(b).filter(|(x, y)| (**x as i32 - **y as i32).abs() > 8).count();
        assert!(
            differ(&fresh, &sharp_end) > 100 && differ(&fresh, &sharp_start) > 100,
            "blur smears the cube"
        );
    }

    #[test]
    fn floor_wall_boundary_where_geometry_says() {
        // camera level at 0.3 m... looking at the wall at x = 1 from x = 0: the wall top
        // (z = 0.3) is at the horizon; the wall foot at atan(0.3 / 1) below it.
        let cam = BOTTOM_CAMERA_V33;
        let mut r = Renderer::new(&cam);
        let pose = camera_pose(0.0, 0.0, 0.3, 0.35, 0.0);
        let mut out = vec![0u8; W * H * 2];
        r.render(
            &pose,
            None,
            &Room::default(),
            &[],
            0.0,
            &mut rand_chacha::ChaCha8Rng::seed_from_u64(1),
            &mut out,
        );
        // predicted row of the wall foot in the image column of the principal point
        let foot = pose.inverse() * Point3::new(1.0, 0.0, 0.0);
        let px = cam
            .project(&nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-foot.y, -foot.z, foot.x))
            .unwrap();
        let col = px.x.round() as usize;
        let luma = |v: usize| out[v * 640 + (col & !1) * 2] as f64;
        // white wall above the foot, darker floor below
        let row = px.y.round() as usize;
        assert!(
            luma(row - 2) > 145.0 && luma(row + 2) < 140.0,
            "wall {} floor {}",
            luma(row - 2),
            luma(row + 2)
        );
        // and the boundary is within a pixel of the prediction
        let edge = (row - 4..row + 4).find(|&v| luma(v) > 145.0 && luma(v + 1) < 140.0).expect("an edge");
        assert!((edge as f64 + 0.5 - px.y).abs() <= 1.0, "edge {edge} vs {:.2}", px.y);
    }
}
