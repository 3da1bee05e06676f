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
#[derive(Clone, Debug)]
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
        Self { half_size: 1.0, wall_height: 0.3, floor: [150.0, 128.0, 112.0], wall: [238.0, 238.0, 234.0], outside: [120.0, 120.0, 118.0] }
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
        Self { rays, camera: *camera }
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

fn floor_texture(x: f64, y: f64) -> f32 {
    // a little deterministic texture: a fine hash (7 mm cells) plus coarse tiles (12 cm)
    // offset keeps the argument positive, so truncation is floor (no libm call)
    let cell = |v: f64, s: f64| ((v + 64.0) * s) as u64;
    let hash = |a: u64, b: u64| (a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xC2B2_AE3D_27D4_EB4F)) >> 54;
    let fine = (hash(cell(x, 137.0), cell(y, 137.0)) as f32 / 1024.0 - 0.5) * 6.0;
    fine + (hash(cell(x, 8.0), cell(y, 8.0)) as f32 / 1024.0 - 0.5) * 8.0
}

fn shade(colour: [f32; 3], normal: Vector3<f32>) -> [f32; 3] {
    let l = Vector3::new(LIGHT[0], LIGHT[1], LIGHT[2]).normalize();
    let lambert = normal.dot(&l).max(0.0);
    let hemi = 0.5 + 0.5 * normal.z;
    let k = AMBIENT + (1.0 - AMBIENT) * (HEMISPHERE * hemi + (1.0 - HEMISPHERE) * lambert);
    colour.map(|c| c * k)
}

/// Ray / box slab test in the box frame; returns (t, normal in box frame).
fn ray_box(o: &Vector3<f32>, d: &Vector3<f32>, half: &Vector3<f32>) -> Option<(f32, Vector3<f32>)> {
    let (mut t0, mut t1) = (f32::NEG_INFINITY, f32::INFINITY);
    let mut axis = 0usize;
    let mut sign = 1.0f32;
    for i in 0..3 {
        if d[i].abs() < 1e-12 {
            if o[i].abs() > half[i] {
                return None;
            }
            continue;
        }
        let inv = 1.0 / d[i];
        let (mut a, mut b) = ((-half[i] - o[i]) * inv, (half[i] - o[i]) * inv);
        let mut s = -1.0;
        if a > b {
            core::mem::swap(&mut a, &mut b);
            s = 1.0;
        }
        if a > t0 {
            t0 = a;
            axis = i;
            sign = s;
        }
        t1 = t1.min(b);
        if t0 > t1 {
            return None;
        }
    }
    if t1 < 0.0 || t0 < 1e-4 {
        return None;
    }
    let mut n = Vector3::zeros();
    n[axis] = sign;
    Some((t0, n))
}

/// Renders RGB (f32, 0..255) into `rgb` (W*H*3) for a camera whose Nao-oriented frame sits at
/// `room_from_camera`.
pub fn render_rgb(table: &RayTable, room_from_camera: &Isometry3<f64>, room: &Room, solids: &[Solid], rgb: &mut [f32], depth: &mut [f32]) {
    let r_cam = room_from_camera.rotation.to_rotation_matrix().into_inner().cast::<f32>();
    // optical → camera (eq. 2.17 inverse): x_c = z_o, y_c = −x_o, z_c = −y_o
    let o = room_from_camera.translation.vector;
    let (ox, oy, oz) = (o.x, o.y, o.z);
    let hs = room.half_size;
    for (i, ray) in table.rays.iter().enumerate() {
        let dc = Vector3::new(ray.z, -ray.x, -ray.y);
        let d = r_cam * dc;
        let (dx, dy, dz) = (d.x as f64, d.y as f64, d.z as f64);
        let mut best_t = f64::INFINITY;
        let mut colour = room.outside;
        // floor
        if dz < -1e-9 {
            let t = -oz / dz;
            let (x, y) = (ox + t * dx, oy + t * dy);
            if x.abs() <= hs && y.abs() <= hs {
                best_t = t;
                let tex = floor_texture(x, y);
                colour = shade(room.floor.map(|c| c + tex), Vector3::new(0.0, 0.0, 1.0));
            }
        }
        // walls (inside faces of the square)
        for (axis, dir, n) in [(0, dx, -1.0f64), (0, dx, 1.0), (1, dy, -1.0), (1, dy, 1.0)] {
            // wall plane at coordinate = -n * hs, facing inward with normal n
            let plane = -n * hs;
            let origin = if axis == 0 { ox } else { oy };
            if dir.abs() < 1e-12 {
                continue;
            }
            let t = (plane - origin) / dir;
            if t <= 0.0 || t >= best_t {
                continue;
            }
            let z = oz + t * dz;
            let other = if axis == 0 { oy + t * dy } else { ox + t * dx };
            if (0.0..=room.wall_height).contains(&z) && other.abs() <= hs {
                best_t = t;
                let normal = if axis == 0 { Vector3::new(n as f32, 0.0, 0.0) } else { Vector3::new(0.0, n as f32, 0.0) };
                colour = shade(room.wall, normal);
            }
        }
        rgb[3 * i..3 * i + 3].copy_from_slice(&colour);
        depth[i] = best_t as f32;
    }
    // solids, each on the pixels its projected bounds cover
    let camera_from_room = room_from_camera.inverse();
    for s in solids {
        let Some((u0, v0, u1, v1)) = projected_bounds(table.camera(), &(camera_from_room * s.pose), &s.half) else { continue };
        let box_from_room = s.pose.inverse();
        let oc = (box_from_room * Point3::from(o)).coords.cast::<f32>();
        let rot = (box_from_room.rotation.to_rotation_matrix().into_inner() * room_from_camera.rotation.to_rotation_matrix().into_inner()).cast::<f32>();
        let half = s.half.cast::<f32>();
        let rot_room = s.pose.rotation.to_rotation_matrix().into_inner().cast::<f32>();
        for v in v0..v1 {
            for u in u0..u1 {
                let i = v * W + u;
                let ray = table.rays[i];
                let d = rot * Vector3::new(ray.z, -ray.x, -ray.y);
                if let Some((t, n)) = ray_box(&oc, &d, &half) {
                    if t < depth[i] {
                        depth[i] = t;
                        let c = shade(s.colour, rot_room * n);
                        rgb[3 * i..3 * i + 3].copy_from_slice(&c);
                    }
                }
            }
        }
    }
}

/// The pixel rectangle covering a box's projection (with a margin), or the whole image when
/// a corner is behind the camera or outside the lens model's domain; `None` when the box is
/// entirely behind the camera.
fn projected_bounds(camera: &CameraModel, camera_from_box: &Isometry3<f64>, half: &Vector3<f64>) -> Option<(usize, usize, usize, usize)> {
    // Cull by the bounding sphere against a frustum wider than the lens (±32° x ±26°).
    let c = camera_from_box.translation.vector;
    let r = half.norm();
    let (th, tv) = (32f64.to_radians().tan(), 26f64.to_radians().tan());
    if c.x < -r || c.y.abs() - c.x * th > r * (1.0 + th * th).sqrt() || c.z.abs() - c.x * tv > r * (1.0 + tv * tv).sqrt() {
        return None;
    }
    let (mut u0, mut v0, mut u1, mut v1) = (f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut behind = 0;
    let mut full = false;
    for k in 0..8 {
        let c = Vector3::new(
            if k & 1 == 0 { -half.x } else { half.x },
            if k & 2 == 0 { -half.y } else { half.y },
            if k & 4 == 0 { -half.z } else { half.z },
        );
        let p = camera_from_box * Point3::from(c);
        // Nao camera → optical
        let opt = nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-p.y, -p.z, p.x);
        if p.x <= 1e-3 {
            behind += 1;
            full = true;
            continue;
        }
        // pinhole bounds, widened below for the lens's distortion (at most ~10 px at the border)
        if let Ok(px) = camera.project_ideal(&opt) {
            u0 = u0.min(px.x);
            v0 = v0.min(px.y);
            u1 = u1.max(px.x);
            v1 = v1.max(px.y);
        } else {
            full = true;
        }
    }
    if behind == 8 {
        return None;
    }
    if full {
        return Some((0, 0, W, H));
    }
    let clamp = |v: f64, hi: usize| v.clamp(0.0, hi as f64) as usize;
    let (a, b, c, d) = (clamp(u0 - 14.0, W), clamp(v0 - 14.0, H), clamp(u1 + 15.0, W), clamp(v1 + 15.0, H));
    if a >= c || b >= d {
        return None;
    }
    Some((a, b, c, d))
}

/// Entries of the unit-Gaussian table the sensor noise is drawn from.
const NOISE_TABLE: usize = 1 << 16;

/// A table of unit Gaussian samples; each frame reads it from a random start with a random
/// odd stride (so frames differ, and the same seed gives the same bytes).
pub struct NoiseTable(Vec<f32>);

impl NoiseTable {
    /// Draws the table from a fixed generator.
    pub fn new() -> Self {
        let mut g = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(0x5EED);
        let n = Normal::new(0.0f32, 1.0).expect("unit normal");
        Self((0..NOISE_TABLE).map(|_| n.sample(&mut g)).collect())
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

/// As [`rgb_to_yuyv`] with a prepared noise table.
pub fn rgb_to_yuyv_with(rgb: &[f32], noise_sigma: f32, rng: &mut impl Rng, table: &NoiseTable, out: &mut [u8]) {
    let q = |v: f32| v.round().clamp(0.0, 255.0) as u8;
    let mut k: usize = rng.random::<u32>() as usize;
    let stride: usize = (rng.random::<u32>() as usize) | 1;
    for (p, o) in rgb.chunks_exact(6).zip(out.chunks_exact_mut(4)) {
        let mut px = [0f32; 6];
        for (d, s) in px.iter_mut().zip(p) {
            k = k.wrapping_add(stride);
            *d = s + noise_sigma * table.0[k & (NOISE_TABLE - 1)];
        }
        let yuv = |r: f32, g: f32, b: f32| {
            (
                16.0 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0,
                128.0 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0,
                128.0 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0,
            )
        };
        let (y0, u0, v0) = yuv(px[0], px[1], px[2]);
        let (y1, u1, v1) = yuv(px[3], px[4], px[5]);
        o.copy_from_slice(&[q(y0), q((u0 + u1) / 2.0), q(y1), q((v0 + v1) / 2.0)]);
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
    depth: Vec<f32>,
}

impl Renderer {
    /// A renderer for a calibrated camera.
    pub fn new(camera: &CameraModel) -> Self {
        Self { table: RayTable::new(camera), noise: NoiseTable::new(), rgb: vec![0.0; W * H * 3], rgb_blur: vec![0.0; W * H * 3], depth: vec![0.0; W * H] }
    }

    /// Renders a YUYV frame into `out` (153,600 bytes). With `blur_from`, the frame is the mean
    /// of the views from `blur_from` and `room_from_camera` (motion during the exposure).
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
        render_rgb(&self.table, room_from_camera, room, solids, &mut self.rgb, &mut self.depth);
        if let Some(prev) = blur_from {
            render_rgb(&self.table, prev, room, solids, &mut self.rgb_blur, &mut self.depth);
            for (a, b) in self.rgb.iter_mut().zip(&self.rgb_blur) {
                *a = 0.5 * (*a + *b);
            }
        }
        rgb_to_yuyv_with(&self.rgb, noise_sigma, rng, &self.noise, out);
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
        Solid { pose: Isometry3::translation(x, y, 0.001), half: Vector3::new(0.025, 0.025, 0.001), colour: [30.0, 60.0, 200.0] }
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
            let blob = find_saturated_blob(&f, BBox::FULL, 100, 20, &mut labeller).unwrap().expect("cube visible");
            let b = blob.bbox;
            assert!(b.x > 0 && b.y > 0 && b.x + b.w < 320 && b.y + b.h < 240, "test tile must not touch the border: {b:?}");
            // the cube's visible centre: project its centre (the top face biases the blob slightly)
            let p = pose.inverse() * Point3::from(target);
            let px = cam.project(&nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-p.y, -p.z, p.x)).unwrap();
            let d = ((blob.centroid.0 - px.x).powi(2) + (blob.centroid.1 - px.y).powi(2)).sqrt();
            assert!(d < 1.0, "cube at {cx},{cy}: blob {:?} vs projected ({:.1},{:.1})", blob.centroid, px.x, px.y);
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
        r.render(&pose, None, &Room::default(), &solids, 2.0, &mut rand_chacha::ChaCha8Rng::seed_from_u64(5), &mut a);
        r.render(&pose, None, &Room::default(), &solids, 2.0, &mut rand_chacha::ChaCha8Rng::seed_from_u64(5), &mut b);
        r.render(&pose, None, &Room::default(), &solids, 2.0, &mut rand_chacha::ChaCha8Rng::seed_from_u64(6), &mut c);
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn floor_wall_boundary_where_geometry_says() {
        // camera level at 0.3 m... looking at the wall at x = 1 from x = 0: the wall top
        // (z = 0.3) is at the horizon; the wall foot at atan(0.3 / 1) below it.
        let cam = BOTTOM_CAMERA_V33;
        let mut r = Renderer::new(&cam);
        let pose = camera_pose(0.0, 0.0, 0.3, 0.35, 0.0);
        let mut out = vec![0u8; W * H * 2];
        r.render(&pose, None, &Room::default(), &[], 0.0, &mut rand_chacha::ChaCha8Rng::seed_from_u64(1), &mut out);
        // predicted row of the wall foot in the image column of the principal point
        let foot = pose.inverse() * Point3::new(1.0, 0.0, 0.0);
        let px = cam.project(&nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-foot.y, -foot.z, foot.x)).unwrap();
        let col = px.x.round() as usize;
        let luma = |v: usize| out[v * 640 + (col & !1) * 2] as f64;
        // white wall above the foot, darker floor below
        let row = px.y.round() as usize;
        assert!(luma(row - 2) > 145.0 && luma(row + 2) < 140.0, "wall {} floor {}", luma(row - 2), luma(row + 2));
        // and the boundary is within a pixel of the prediction
        let edge = (row - 4..row + 4).find(|&v| luma(v) > 145.0 && luma(v + 1) < 140.0).expect("an edge");
        assert!((edge as f64 + 0.5 - px.y).abs() <= 1.0, "edge {edge} vs {:.2}", px.y);
    }
}
