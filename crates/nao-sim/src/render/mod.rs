//! The camera renderer: what a Nao camera sees, in YUYV, through the calibrated lens.
//!
//! Every output pixel has a precomputed ray (undistorted through the camera's calibration).
//! The floor and the walls are hit analytically; cubes and robot links are boxes, each tested
//! only on the pixels its projected bounds cover. Shading is ambient + Lambert; then the
//! sensor: RGB → YUYV (BT.601 limited range, chroma averaged over each pixel pair), Gaussian
//! noise, and optional motion blur (the average of the frame at the start and end of the
//! exposure). All randomness comes from the caller's seeded generator.

mod sensor;
mod solids;

pub use sensor::{rgb_to_yuyv, rgb_to_yuyv_with, save_png, yuyv_to_rgb8, NoiseTable};

use nalgebra::{Isometry3, Point3, Vector3};
use nao_geom::camera::{CameraModel, Pixel};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use sensor::rgb_to_yuyv_blend;
use solids::render_solids;

/// Image size.
pub const W: usize = 320;
/// Image size.
pub const H: usize = 240;

/// Room geometry and colours (`[room]` of `assets/sim.toml`).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Room {
    /// Half the side of the square floor, m (§5.7: the thesis's 2 m x 2 m room).
    pub half_size: f64,
    /// Wall height, m (ours: 0.3; the thesis: a white border).
    pub wall_height: f64,
    /// Floor RGB (§5.7: unsaturated; ours: brown 150, 128, 112).
    pub floor: [f32; 3],
    /// Wall RGB (§5.7: white).
    pub wall: [f32; 3],
    /// Beyond the room (ours: unsaturated grey).
    pub outside: [f32; 3],
    /// RGB the robot's links are drawn in (ours: the Nao's light grey).
    pub robot: [f32; 3],
}

impl Default for Room {
    fn default() -> Self {
        Self {
            half_size: 1.0,
            wall_height: 0.3,
            floor: [150.0, 128.0, 112.0],
            wall: [238.0, 238.0, 234.0],
            outside: [120.0, 120.0, 118.0],
            robot: [215.0, 215.0, 212.0],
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
