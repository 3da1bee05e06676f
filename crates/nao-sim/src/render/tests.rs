//! The renderer's tests: geometry, determinism, motion blur and the room's reuse.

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
    let mut frame = |seed: u64| {
        let mut out = vec![0u8; W * H * 2];
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        r.render(&pose, None, &Room::default(), &solids, 2.0, &mut rng, &mut out);
        out
    };
    let (a, b, c) = (frame(5), frame(5), frame(6));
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
    assert!(differ(&fresh, &sharp_end) > 100 && differ(&fresh, &sharp_start) > 100, "blur smears the cube");
}

/// The reprojection bound holds: floor and wall points seen from two nearby poses move
/// by no more pixels than it says (and it is not loose by orders of magnitude).
#[test]
fn room_reprojection_bound_bounds_the_move_of_room_points() {
    let cam = BOTTOM_CAMERA_V33;
    let table = RayTable::new(&cam);
    let room = Room::default();
    let a = camera_pose(-0.3, 0.1, 0.45, 0.7, 0.2);
    let project = |pose: &Isometry3<f64>, x: Point3<f64>| {
        let p = pose.inverse() * x;
        let opt = nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-p.y, -p.z, p.x);
        cam.project_within_radius(&opt, table.max_radius)
            .ok()
            .filter(|px| px.x >= 0.0 && px.x < W as f64 && px.y >= 0.0 && px.y < H as f64)
    };
    // floor points under the view and wall points
    let mut points = Vec::new();
    for i in 0..40 {
        for j in 0..40 {
            points.push(Point3::new(-1.0 + 0.05 * i as f64, -1.0 + 0.05 * j as f64, 0.0));
        }
        points.push(Point3::new(1.0, -1.0 + 0.05 * i as f64, 0.15));
    }
    for (dx, dz, dpitch, dyaw) in
        [(1e-3, 0.0, 0.0, 0.0), (0.0, 0.0, 5e-4, 0.0), (2e-4, -3e-4, -2e-4, 3e-4), (0.0, 2e-3, 0.0, 1e-3)]
    {
        let b = camera_pose(-0.3 + dx, 0.1, 0.45 + dz, 0.7 + dpitch, 0.2 + dyaw);
        let bound = table.room_reprojection_bound(&a, &b, &room);
        let moved = points
            .iter()
            .filter_map(|x| Some((project(&a, *x)?, project(&b, *x)?)))
            .map(|(p, q)| ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt())
            .fold(0.0, f64::max);
        assert!(moved > 0.0 && moved <= bound, "moved {moved} px, bound {bound}");
        assert!(bound < 20.0 * moved, "bound {bound} loose against {moved}");
    }
    // a move as large as the distance to the floor has no bound
    let far = camera_pose(-0.3, 0.1, 0.0, 0.7, 0.2);
    assert_eq!(table.room_reprojection_bound(&a, &far, &room), f64::INFINITY);
}

/// A camera moved by less than the tolerance reuses the room's image: the frame differs
/// from a fresh one only where a sub-pixel shift of the room's image changes a pixel (each
/// byte stays within the range of its fresh neighbours — a 5x5 window, as the floor's
/// texture cells far away are smaller than a pixel — and few differ); a larger move
/// renders the room anew, byte-equal to a fresh frame.
#[test]
fn room_reuse_within_tolerance_and_rerender_beyond() {
    let cam = BOTTOM_CAMERA_V33;
    let room = Room::default();
    let solids = [blue_cube(0.4, 0.1)];
    let a = camera_pose(0.0, 0.0, 0.45, 0.7, 0.3);
    let frame = |r: &mut Renderer, pose: &Isometry3<f64>| {
        let mut out = vec![0u8; W * H * 2];
        r.render(pose, None, &room, &solids, 0.0, &mut rand_chacha::ChaCha8Rng::seed_from_u64(3), &mut out);
        out
    };
    let mut reusing = Renderer::new(&cam);
    frame(&mut reusing, &a);
    assert_eq!(reusing.room_renders(), 1);
    // a small move: four fifths of the tolerance's worth of turn
    let small = camera_pose(0.0, 0.0, 0.45, 0.7, 0.3 + 0.8 * ROOM_REUSE_PX * reusing.table.min_pixel_angle);
    let bound = reusing.table.room_reprojection_bound(&a, &small, &room);
    assert!(bound > 0.5 * ROOM_REUSE_PX && bound < ROOM_REUSE_PX, "bound {bound}");
    let reused = frame(&mut reusing, &small);
    assert_eq!(reusing.room_renders(), 1, "a move within the tolerance reuses the room");
    let fresh = frame(&mut Renderer::new(&cam), &small);
    let byte = |f: &[u8], u: isize, v: isize, c: usize| {
        let (u, v) = (u.clamp(0, W as isize / 2 - 1) as usize, v.clamp(0, H as isize - 1) as usize);
        f[v * 2 * W + 4 * u + c] as i32
    };
    let mut differ = 0;
    for v in 0..H as isize {
        for u in 0..W as isize / 2 {
            for c in 0..4 {
                let x = byte(&reused, u, v, c);
                if x == byte(&fresh, u, v, c) {
                    continue;
                }
                differ += 1;
                // at the border the window is cut: what moved out of view is not there
                let border = u < 2 || v < 2 || u >= W as isize / 2 - 2 || v >= H as isize - 2;
                if border {
                    continue;
                }
                let near: Vec<i32> = (-2..=2)
                    .flat_map(|dv| (-2..=2).map(move |du| (du, dv)))
                    .map(|(du, dv)| byte(&fresh, u + du, v + dv, c))
                    .collect();
                let (lo, hi) = (*near.iter().min().unwrap(), *near.iter().max().unwrap());
                assert!(x >= lo - 1 && x <= hi + 1, "byte {x} at ({u},{v},{c}) outside {lo}..{hi}");
            }
        }
    }
    assert!(differ > 0 && differ < W * H * 2 / 20, "{differ} bytes differ");
    // a larger move: re-rendered, the same bytes as a fresh renderer's
    let large = camera_pose(0.0, 0.0, 0.45, 0.7, 0.3 + 3.0 * ROOM_REUSE_PX * reusing.table.min_pixel_angle);
    assert!(reusing.table.room_reprojection_bound(&small, &large, &room) > ROOM_REUSE_PX);
    let again = frame(&mut reusing, &large);
    assert_eq!(reusing.room_renders(), 2, "a move beyond the tolerance re-renders the room");
    assert_eq!(again, frame(&mut Renderer::new(&cam), &large));
    // tolerance 0: only a bit-equal pose reuses
    let mut exact = Renderer::new(&cam);
    exact.set_room_tolerance(0.0);
    frame(&mut exact, &a);
    assert_eq!(frame(&mut exact, &small), fresh);
    assert_eq!(exact.room_renders(), 2);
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
    assert!(luma(row - 2) > 145.0 && luma(row + 2) < 140.0, "wall {} floor {}", luma(row - 2), luma(row + 2));
    // and the boundary is within a pixel of the prediction
    let edge = (row - 4..row + 4).find(|&v| luma(v) > 145.0 && luma(v + 1) < 140.0).expect("an edge");
    assert!((edge as f64 + 0.5 - px.y).abs() <= 1.0, "edge {edge} vs {:.2}", px.y);
}

/// The room as `render_room` drew it before its loop was made branch-free (session 9): the
/// reference the SIMD form must match bit for bit.
fn render_room_branching(
    table: &RayTable,
    room_from_camera: &Isometry3<f64>,
    room: &Room,
    rgb: &mut [f32],
    depth: &mut [f32],
) {
    let r_cam = room_from_camera.rotation.to_rotation_matrix().into_inner().cast::<f32>();
    let o = room_from_camera.translation.vector;
    let (ox, oy, oz) = (o.x as f32, o.y as f32, o.z as f32);
    let hs = room.half_size as f32;
    let wall_h = room.wall_height as f32;
    let k_floor = shade([1.0; 3], Vector3::new(0.0, 0.0, 1.0))[0];
    let floor = room.floor;
    let wall_x =
        [shade(room.wall, Vector3::new(1.0, 0.0, 0.0)), shade(room.wall, Vector3::new(-1.0, 0.0, 0.0))];
    let wall_y =
        [shade(room.wall, Vector3::new(0.0, 1.0, 0.0)), shade(room.wall, Vector3::new(0.0, -1.0, 0.0))];
    let rays = (0..W * H).map(|i| Vector3::new(table.cam[0][i], table.cam[1][i], table.cam[2][i]));
    for ((ray, px), dep) in rays.zip(rgb.chunks_exact_mut(3)).zip(depth.iter_mut()) {
        let d = r_cam * ray;
        let (dx, dy, dz) = (d.x, d.y, d.z);
        let mut best_t = f32::INFINITY;
        let mut colour = room.outside;
        if dz < -1e-9 {
            let t = -oz / dz;
            let (x, y) = (ox + t * dx, oy + t * dy);
            if x.abs() <= hs && y.abs() <= hs {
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

/// The branch-free room loop draws exactly (bit for bit, colour and depth) what the branching
/// one drew, for camera poses all over the room: near walls and corners, looking down, level,
/// up at the walls' tops and above them, and outside the room.
#[test]
fn room_loop_matches_the_branching_reference_bit_for_bit() {
    let table = RayTable::new(&BOTTOM_CAMERA_V33);
    let mut g = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let rooms = [Room::default(), Room { half_size: 20.0, wall_height: 0.5, ..Room::default() }];
    let (mut a_rgb, mut b_rgb) = (vec![0f32; W * H * 3], vec![1f32; W * H * 3]);
    let (mut a_dep, mut b_dep) = (vec![0f32; W * H], vec![1f32; W * H]);
    let mut kinds = [0usize; 3];
    for k in 0..60 {
        let room = &rooms[k % 2];
        let reach = room.half_size * if k % 10 == 9 { 1.3 } else { 0.98 };
        let pose = Isometry3::from_parts(
            Translation3::new(
                g.random_range(-reach..reach),
                g.random_range(-reach..reach),
                g.random_range(0.02..0.7),
            ),
            UnitQuaternion::from_euler_angles(
                g.random_range(-0.3..0.3),
                g.random_range(-0.8..1.5),
                g.random_range(-3.2..3.2),
            ),
        );
        render_room(&table, &pose, room, &mut a_rgb, &mut a_dep);
        render_room_branching(&table, &pose, room, &mut b_rgb, &mut b_dep);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert!(bits(&a_rgb) == bits(&b_rgb), "colour differs at pose {k}");
        assert!(bits(&a_dep) == bits(&b_dep), "depth differs at pose {k}");
        for (c, d) in a_rgb.chunks_exact(3).zip(&a_dep) {
            kinds[if *c == room.outside {
                0
            } else if d.is_finite() && c[0] == c[1] {
                1
            } else {
                2
            }] += 1;
        }
    }
    // the poses saw the outside, the walls and the floor
    assert!(kinds.iter().all(|&n| n > 10_000), "outside / walls / floor pixels {kinds:?}");
}

#[test]
fn solids_pass_matches_the_one_pass_reference_bit_for_bit() {
    let table = RayTable::new(&BOTTOM_CAMERA_V33);
    let mut g = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let room = Room::default();
    let (mut rgb0, mut dep0) = (vec![0f32; W * H * 3], vec![0f32; W * H]);
    let mut drawn = 0usize;
    for k in 0..40 {
        let pose = Isometry3::from_parts(
            Translation3::new(
                g.random_range(-0.3..0.3),
                g.random_range(-0.3..0.3),
                g.random_range(0.05..0.5),
            ),
            UnitQuaternion::from_euler_angles(
                g.random_range(-0.2..0.2),
                g.random_range(0.0..0.9),
                g.random_range(-3.2..3.2),
            ),
        );
        // boxes around and below the camera: far small ones, near large ones (links), some
        // reaching behind it, thin ones
        let solids: Vec<Solid> = (0..12)
            .map(|_| {
                let at = pose * Point3::new(g.random_range(-0.1..0.8), g.random_range(-0.4..0.4), -0.2);
                Solid {
                    pose: Isometry3::from_parts(
                        Translation3::new(at.x, at.y, g.random_range(0.0..0.3)),
                        UnitQuaternion::from_euler_angles(
                            g.random_range(-3.2..3.2),
                            g.random_range(-3.2..3.2),
                            g.random_range(-3.2..3.2),
                        ),
                    ),
                    half: Vector3::new(
                        g.random_range(0.001..0.1),
                        g.random_range(0.01..0.1),
                        g.random_range(0.01..0.2),
                    ),
                    colour: [g.random_range(0.0..255.0), 100.0, g.random_range(0.0..255.0)],
                }
            })
            .collect();
        render_room(&table, &pose, &room, &mut rgb0, &mut dep0);
        let (mut a_rgb, mut a_dep) = (rgb0.clone(), dep0.clone());
        let (mut b_rgb, mut b_dep) = (rgb0.clone(), dep0.clone());
        let a = solids::render_solids(&table, &pose, &solids, &mut a_rgb, &mut a_dep);
        let b = solids::render_solids_one_pass(&table, &pose, &solids, &mut b_rgb, &mut b_dep);
        let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(a, b, "written rectangle differs at pose {k}");
        assert!(bits(&a_rgb) == bits(&b_rgb), "colour differs at pose {k}");
        assert!(bits(&a_dep) == bits(&b_dep), "depth differs at pose {k}");
        drawn += a_dep.iter().zip(&dep0).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
    }
    // the boxes covered a good share of the pixels
    assert!(drawn > 100_000, "pixels drawn over the room: {drawn}");
}
