//! The camera renderer: what a Nao camera sees, in YUYV, through the calibrated lens.
//!
//! Every output pixel has a precomputed ray (undistorted through the camera's calibration).
//! The floor and the walls are hit analytically; cubes and robot links are boxes, each tested
//! only on the pixels its projected bounds cover. Shading is ambient + Lambert; then the
//! sensor: RGB → YUYV (BT.601 limited range, chroma averaged over each pixel pair), Gaussian
//! noise, and optional motion blur (the average of the frame at the start and end of the
//! exposure). All randomness comes from the caller's seeded generator.
//!
//! The room (floor and walls) is the costly part of a frame (about 60 %), and the solids are
//! few: a [`Renderer`] keeps the room's image and reuses it while the camera has moved less
//! than [`ROOM_REUSE_PX`] pixels since it was rendered, by a bound on every room point's
//! reprojection derived from the pose change and the lens ([`RayTable::room_reprojection_bound`]);
//! the solids are drawn from the current pose every frame, and a reused room is copied back
//! into the working buffers only in the rectangle the last frame's solids were drawn in (the
//! same bytes; callgrind, `profile_step` bowed, 30 frames: the renderer 212 M → 180 M
//! instructions). Measured
//! (`examples/profile_step.rs world 6`, the dynamic robot, 2 ms / 8): standing, the room is
//! rendered for 8 of 86 frames; kneeling in the bow 29 of 86; walking all of them.
//!
//! The room's loop is branch-free (every pixel computes its floor hit and both walls, then
//! selects; LLVM runs it four pixels at a time) and a box's six faces are shaded once a frame,
//! both giving the same bytes as before (`tests.rs` keeps the branching room loop and checks
//! the two bit for bit). callgrind, `profile_step moving` (31 frames of the bowed view, the
//! room re-rendered each): the renderer 406 M → 351 M instructions, the room 207 M → 167 M,
//! the boxes 105.5 M → 91.3 M, the YUYV conversion 55 M, copying the room back 29 M. A
//! box's pixels in a row are tested in a branch-free pass (SIMD lanes), then the nearer hits
//! drawn (the same bits; session 13): the boxes 188 M → 137 M (`profile_step moving
//! frames=30`), a dynamic trial's renderer 1.87 G → 1.65 G in seed 1's first 10 s.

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

/// The rays of a camera's pixels (unit length).
pub struct RayTable {
    /// The rays in the Nao camera frame (x forward: x_c = z_o, y_c = −x_o, z_c = −y_o, eq.
    /// 2.17 inverse), one array per axis (for the room's SIMD loop).
    cam: [Vec<f32>; 3],
    camera: CameraModel,
    /// The lens model's monotonic normalized radius, found once (a bisection).
    max_radius: f64,
    /// The smallest angle between the rays of two neighbouring pixels (a row's or a
    /// column's), rad: its inverse bounds how many pixels an image point moves per radian
    /// of its ray's turn (to first order), wherever it lies in the image.
    min_pixel_angle: f64,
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
        let angle = |a: &Vector3<f32>, b: &Vector3<f32>| {
            let (a, b) = (a.cast::<f64>(), b.cast::<f64>());
            a.cross(&b).norm().atan2(a.dot(&b))
        };
        let mut min_pixel_angle = f64::INFINITY;
        for v in 0..H {
            for u in 0..W {
                let r = &rays[v * W + u];
                if u + 1 < W {
                    min_pixel_angle = min_pixel_angle.min(angle(r, &rays[v * W + u + 1]));
                }
                if v + 1 < H {
                    min_pixel_angle = min_pixel_angle.min(angle(r, &rays[(v + 1) * W + u]));
                }
            }
        }
        let cam = [
            rays.iter().map(|r| r.z).collect(),
            rays.iter().map(|r| -r.x).collect(),
            rays.iter().map(|r| -r.y).collect(),
        ];
        Self { cam, camera: *camera, max_radius: camera.distortion.monotonic_radius(), min_pixel_angle }
    }
    /// The camera this table was made for.
    pub fn camera(&self) -> &CameraModel {
        &self.camera
    }

    /// An upper bound (to first order in the move) of how far, in pixels, the image of any
    /// point of the room's floor and walls moves when the camera goes from pose `a` to pose
    /// `b` (room-from-camera); infinite when the move is not small against the room.
    ///
    /// A room point `X` at distance `d` from the camera is seen along the ray `R⁻¹(X − o)`.
    /// Turning the camera by the angle `θ` of `R_a⁻¹ R_b` turns every ray by at most `θ`;
    /// moving its centre by `δ = |o_b − o_a|` turns the ray to `X` by at most `δ / (d − δ)`
    /// (the arc `δ` seen from at least `d − δ` away). Every floor point lies at least the
    /// camera's height above the floor away, every wall point at least the camera's distance
    /// to that wall's plane, so `d ≥ d_min` = the least of the two poses' heights and wall
    /// distances. An image point moves at most `1 / min_pixel_angle` pixels per radian its
    /// ray turns (the lens's largest magnification, from the ray table): the bound is
    /// `(θ + δ / (d_min − δ)) / min_pixel_angle`.
    pub fn room_reprojection_bound(&self, a: &Isometry3<f64>, b: &Isometry3<f64>, room: &Room) -> f64 {
        let theta = (a.rotation.inverse() * b.rotation).angle();
        let delta = (b.translation.vector - a.translation.vector).norm();
        let reach = |p: &Isometry3<f64>| {
            let o = p.translation.vector;
            o.z.min(room.half_size - o.x.abs()).min(room.half_size - o.y.abs())
        };
        let d_min = reach(a).min(reach(b));
        if !(d_min > delta) || !theta.is_finite() {
            return f64::INFINITY;
        }
        (theta + delta / (d_min - delta)) / self.min_pixel_angle
    }
}

/// How far (pixels) the room's image may have moved for a [`Renderer`] to reuse it: a camera
/// that moved less than this since the room was last rendered
/// ([`RayTable::room_reprojection_bound`]) keeps that image (the solids are drawn anew every
/// frame). Ours: 0.25 px, a quarter of a pixel, below the 0.5 px at which a point-sampled
/// pixel centre can change which pixel a room point falls in by rounding; the dynamic robot's
/// camera, standing or kneeling, jitters by far less than this from frame to frame.
pub const ROOM_REUSE_PX: f64 = 0.25;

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

/// What a working buffer holds: the room's image of render `generation`
/// ([`Renderer::room_renders`]) except in the rectangle the solids were drawn in last.
#[derive(Clone, Copy, Debug, Default)]
struct Held {
    generation: Option<u64>,
    dirty: Option<(usize, usize, usize, usize)>,
}

/// Makes `buffer` (`channels` floats a pixel) the room's image `room` of render
/// `generation`: only the rectangle `held` says was drawn over is copied back when the
/// buffer holds that render already, the whole image otherwise.
fn restore_room(buffer: &mut [f32], room: &[f32], channels: usize, held: &Held, generation: u64) {
    match (held.generation == Some(generation), held.dirty) {
        (true, None) => {}
        (true, Some((u0, v0, u1, v1))) => {
            for v in v0..v1 {
                let (a, b) = (channels * (v * W + u0), channels * (v * W + u1));
                buffer[a..b].copy_from_slice(&room[a..b]);
            }
        }
        (false, _) => buffer.copy_from_slice(room),
    }
}

/// The floor, the walls and beyond, hit analytically for every pixel.
///
/// Branch-free over the pixels (every pixel computes its floor hit, its texture and both
/// walls, then selects), so that the loop runs in SIMD lanes: the same arithmetic per pixel
/// as the branching form it replaced (`render/tests.rs` keeps that form and checks that the
/// two agree bit for bit).
#[inline(never)]
fn render_room(
    table: &RayTable,
    room_from_camera: &Isometry3<f64>,
    room: &Room,
    rgb: &mut [f32],
    depth: &mut [f32],
) {
    let m = room_from_camera.rotation.to_rotation_matrix().into_inner().cast::<f32>();
    let o = room_from_camera.translation.vector;
    let (ox, oy, oz) = (o.x as f32, o.y as f32, o.z as f32);
    let hs = room.half_size as f32;
    let wall_h = room.wall_height as f32;
    // constant normals, constant shading: each surface's light factor once per frame (a
    // wall's colour is `shade`'s, its colour times the factor)
    let k = |x: f32, y: f32, z: f32| shade([1.0; 3], Vector3::new(x, y, z))[0];
    let k_floor = k(0.0, 0.0, 1.0);
    // the walls facing +x (at x = −hs, seen by a ray heading −x), −x, +y and −y
    let (k_x, k_y) = ([k(1.0, 0.0, 0.0), k(-1.0, 0.0, 0.0)], [k(0.0, 1.0, 0.0), k(0.0, -1.0, 0.0)]);
    let (floor, wall_rgb, outside) = (room.floor, room.wall, room.outside);
    let (cx, cy, cz) = (&table.cam[0][..], &table.cam[1][..], &table.cam[2][..]);
    let n = cx.len().min(cy.len()).min(cz.len()).min(depth.len()).min(rgb.len() / 3);
    let (rgb, depth) = (&mut rgb[..3 * n], &mut depth[..n]);
    for i in 0..n {
        let (x0, x1, x2) = (cx[i], cy[i], cz[i]);
        // the room direction of the ray, summed as nalgebra's matrix × vector sums it
        let dx = m[(0, 0)] * x0 + m[(0, 1)] * x1 + m[(0, 2)] * x2;
        let dy = m[(1, 0)] * x0 + m[(1, 1)] * x1 + m[(1, 2)] * x2;
        let dz = m[(2, 0)] * x0 + m[(2, 1)] * x1 + m[(2, 2)] * x2;
        // floor (the room is convex: a ray from inside reaching the floor inside crosses no
        // wall)
        let t_floor = -oz / dz;
        let (fx, fy) = (ox + t_floor * dx, oy + t_floor * dy);
        let on_floor = (dz < -1e-9) & (fx.abs() <= hs) & (fy.abs() <= hs);
        let tex = floor_texture(fx, fy);
        // walls: from inside the square only the wall the ray heads for on each axis
        let wall = |d: f32, o: f32, d2: f32, o2: f32, best: f32| {
            let plane = if d > 0.0 { hs } else { -hs };
            let t = (plane - o) / d;
            let z = oz + t * dz;
            let hit = (d.abs() > 1e-12)
                & (t > 0.0)
                & (t < best)
                & (z >= 0.0)
                & (z <= wall_h)
                & ((o2 + t * d2).abs() <= hs);
            (hit, t, d > 0.0)
        };
        let (hit_x, t_x, pos_x) = wall(dx, ox, dy, oy, f32::INFINITY);
        let best_x = if hit_x { t_x } else { f32::INFINITY };
        let (hit_y, t_y, pos_y) = wall(dy, oy, dx, ox, best_x);
        // the surface's base colour and light factor (1 outside: its colour is unshaded)
        let k_wall = match (hit_y, pos_y, pos_x) {
            (true, true, _) => k_y[1],
            (true, false, _) => k_y[0],
            (false, _, true) => k_x[1],
            (false, _, false) => k_x[0],
        };
        let (hit_wall, factor) = (hit_x | hit_y, if on_floor { k_floor } else { k_wall });
        let factor = if on_floor | hit_wall { factor } else { 1.0 };
        let pick = |c: usize| {
            let base = if hit_wall { wall_rgb[c] } else { outside[c] };
            (if on_floor { floor[c] + tex } else { base }) * factor
        };
        rgb[3 * i] = pick(0);
        rgb[3 * i + 1] = pick(1);
        rgb[3 * i + 2] = pick(2);
        depth[i] = if on_floor {
            t_floor
        } else if hit_y {
            t_y
        } else {
            best_x
        };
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
    /// rendered for: a camera at rest (bowing, grasping) or moving less than
    /// [`Renderer::set_room_tolerance`]'s pixels re-renders only the solids.
    room_rgb: Vec<f32>,
    room_depth: Vec<f32>,
    room_key: Option<(Isometry3<f64>, Room)>,
    reuse_room: bool,
    room_tolerance_px: f64,
    room_renders: u64,
    /// What `rgb`, `rgb_blur`, `rgb_prev` and `depth` hold of the room (so a reused room is
    /// copied back only where the solids were drawn).
    held_rgb: Held,
    held_blur: Held,
    held_prev: Held,
    held_depth: Held,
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
            room_tolerance_px: ROOM_REUSE_PX,
            room_renders: 0,
            held_rgb: Held::default(),
            held_blur: Held::default(),
            held_prev: Held::default(),
            held_depth: Held::default(),
        }
    }

    /// The largest move of the room's image, pixels, for which the image is reused (default
    /// [`ROOM_REUSE_PX`]; 0 reuses it only for a bit-equal camera pose). A negative or
    /// non-finite value is taken as 0.
    pub fn set_room_tolerance(&mut self, px: f64) {
        self.room_tolerance_px = if px.is_finite() { px.max(0.0) } else { 0.0 };
        self.room_key = None;
    }

    /// How many times the room has been rendered (not reused) so far.
    pub fn room_renders(&self) -> u64 {
        self.room_renders
    }

    /// Whether a camera at rest reuses the room's image (default on; off re-renders the room
    /// every frame, as a moving camera must — for measurements).
    pub fn set_room_reuse(&mut self, on: bool) {
        self.reuse_room = on;
        self.room_key = None;
    }

    /// The room and the solids as seen from `room_from_camera` into `rgb`/`depth`, reusing
    /// the room's image when the camera has moved less than the tolerance since it was
    /// rendered (same room; the pose it was rendered for stays the reference, so a slow drift
    /// re-renders once it adds up to the tolerance).
    fn render_view(&mut self, room_from_camera: &Isometry3<f64>, room: &Room, solids: &[Solid], blur: bool) {
        let hit = self.reuse_room
            && self.room_key.as_ref().is_some_and(|(pose, r)| {
                r == room
                    && (pose == room_from_camera
                        || self.table.room_reprojection_bound(pose, room_from_camera, room)
                            < self.room_tolerance_px)
            });
        if !hit {
            render_room(&self.table, room_from_camera, room, &mut self.room_rgb, &mut self.room_depth);
            self.room_key = Some((*room_from_camera, room.clone()));
            self.room_renders += 1;
        }
        // the room's image of this render, copied back only where the last solids were drawn
        let generation = self.room_renders;
        let (rgb, held) = if blur {
            (&mut self.rgb_blur, &mut self.held_blur)
        } else {
            (&mut self.rgb, &mut self.held_rgb)
        };
        restore_room(rgb, &self.room_rgb, 3, held, generation);
        restore_room(&mut self.depth, &self.room_depth, 1, &self.held_depth, generation);
        let dirty = render_solids(&self.table, room_from_camera, solids, rgb, &mut self.depth);
        *held = Held { generation: Some(generation), dirty };
        self.held_depth = Held { generation: Some(generation), dirty };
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
        std::mem::swap(&mut self.held_rgb, &mut self.held_prev);
        self.prev_pose = Some(*room_from_camera);
    }
}

#[cfg(test)]
mod tests;
