//! The simulated world's physics-free models against what they promise: walking slip, turning
//! drift, feet pushing cubes, grasping, the bow-down displacement, rendering of the hand and
//! of cubes at all distances and colours.

use nalgebra::Vector3;
use nao_control::robot::{Motion, Robot};
use nao_sim::world::{colour_rgb, Cube, SimParams, World};
use nao_vision::{find_saturated_blob, BBox, Labeller, YuyvFrame};

fn cube(x: f64, y: f64, colour: &str) -> Cube {
    Cube { position: Vector3::new(x, y, 0.025), yaw: 0.0, colour: colour_rgb(colour).unwrap() }
}

/// Simulator parameters with a slip-free, sway-free walk and no rendering.
fn exact_gait() -> SimParams {
    let mut p = SimParams::kinematic();
    p.camera.render_frames = false;
    p.gait.slip_sigma = 0.0;
    p.gait.turn_slip_sigma = 0.0;
    p.gait.sway = 0.0;
    p
}

/// [`exact_gait`] with a mean shortfall of the distance walked.
fn exact_gait_with_shortfall(shortfall: f64) -> SimParams {
    let mut p = exact_gait();
    p.gait.shortfall = shortfall;
    p
}

fn stats(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let s = (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
    (m, s)
}

/// Where the Nao frame ends after commanding 1 m forward at full speed (1 / max_vx s).
fn walk_one_metre(seed: u64, p: &SimParams) -> [f64; 3] {
    let mut w = World::new(seed, [-0.8, 0.0, 0.0], vec![cube(0.7, 0.7, "blue")], p.clone(), false).unwrap();
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(1.0 / p.gait.max_vx);
    let q = w.robot_pose();
    [q[0] + 0.8, q[1], q[2]]
}

#[test]
fn a_slip_free_walk_lands_on_the_command_and_slip_makes_it_fall_short() {
    // without slip the kinematic walk integrates the command exactly
    let exact = walk_one_metre(1, &exact_gait_with_shortfall(0.0));
    assert!((exact[0] - 1.0).abs() < 0.002 && exact[1].abs() < 1e-9, "exact walk: {exact:?}");
    // with the default slip the mean distance is 1 − shortfall, clearly below the command
    let mut p = SimParams::kinematic();
    p.camera.render_frames = false;
    let walked: Vec<f64> = (0..30u64).map(|seed| walk_one_metre(seed, &p)[0]).collect();
    let (m, s) = stats(&walked);
    let se = s / (walked.len() as f64).sqrt();
    eprintln!("walked {m:.4} ± {s:.4} m (se {se:.4}) for 1 m commanded");
    assert!(s > 0.003, "per-step slip spreads the distance: σ {s}");
    assert!((m - (1.0 - p.gait.shortfall)).abs() < 3.0 * se + 0.002, "mean {m} near 1 − shortfall");
    assert!(m < 1.0 - 3.0 * se, "the walk falls short of the command: {m} ± {se}");
}

#[test]
fn turning_drifts_more_than_walking_straight() {
    let mut p = SimParams::kinematic();
    p.camera.render_frames = false;
    let (mut curved_err, mut straight_err) = (Vec::new(), Vec::new());
    for seed in 0..12u64 {
        let q = walk_one_metre(seed, &p);
        straight_err.push((q[0] - 1.0).hypot(q[1]));
        let mut c =
            World::new(seed, [-0.5, -0.5, 0.0], vec![cube(0.7, 0.7, "blue")], p.clone(), false).unwrap();
        c.walk_velocity(0.6, 0.0, 0.5);
        c.step(6.0);
        curved_err.push((c.robot_pose()[2] - 0.5 * p.gait.max_vtheta * 6.0).abs());
    }
    // relative heading error while turning vs relative distance error walking straight
    let (ce, _) = stats(&curved_err);
    let (se, _) = stats(&straight_err);
    let ideal = 0.5 * p.gait.max_vtheta * 6.0;
    eprintln!("heading error turning {ce:.4} rad of {ideal:.2}; straight error {se:.4} m of 1");
    assert!(ce / ideal > se * 0.5, "turning drift {ce} vs straight {se}");
}

#[test]
fn a_cube_in_the_path_of_a_foot_is_pushed() {
    let mut w =
        World::new(1, [0.0, 0.0, 0.0], vec![cube(0.16, -0.05, "blue")], SimParams::kinematic(), false)
            .unwrap();
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(2.0);
    let c = w.cube_position(0).unwrap();
    assert!(c.x > 0.2, "the cube was pushed forward: {c:?}");
    let mut w =
        World::new(1, [0.0, 0.0, 0.0], vec![cube(0.16, 0.4, "blue")], SimParams::kinematic(), false).unwrap();
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(2.0);
    // a dynamic body settling on the floor moves by far less than a millimetre
    let stayed = (w.cube_position(0).unwrap() - Vector3::new(0.16, 0.4, 0.025)).norm();
    assert!(stayed < 1e-3, "a cube off the path stays: moved {stayed} m");
}

#[test]
fn the_moving_hand_pushes_a_cube_it_does_not_enclose() {
    // the bowed thumb tip sweeps 8 cm sideways through where a cube stands on the floor
    let probe = bowed_world(Vector3::new(0.7, 0.7, 0.025));
    let thumb = probe.frame_in_room("r_thumb_tip").unwrap().translation.vector;
    let start = Vector3::new(thumb.x, thumb.y + 0.04, 0.025);
    let mut w = bowed_world(start);
    let torso = w.frame_in_room("torso").unwrap();
    let target = torso.inverse() * nalgebra::Point3::from(thumb + Vector3::new(0.0, 0.08, 0.01));
    w.move_hand_to(nao_geom::frames::Point3::new(target.x, target.y, target.z));
    w.step(2.0);
    let moved = (w.cube_position(0).unwrap() - start).norm();
    eprintln!("thumb tip {thumb:.3?}; cube moved {moved:.4} m to {:.3?}", w.cube_position(0).unwrap());
    assert!(w.sensed().last_hand_target_reachable, "the sweep is inside the arm's reach");
    assert!(moved > 0.01, "the hand pushed the cube");
    assert!(w.held_cube().is_none() && w.cube_on_floor(0), "pushed, not held");
    // the same sweep with no cube in its way leaves a cube 15 cm further out alone
    let aside = Vector3::new(thumb.x, thumb.y + 0.25, 0.025);
    let mut w = bowed_world(aside);
    w.move_hand_to(nao_geom::frames::Point3::new(target.x, target.y, target.z));
    w.step(2.0);
    assert!((w.cube_position(0).unwrap() - aside).norm() < 1e-3, "a cube out of the hand's way stays");
}

/// The kinematic robot bowed on its flat feet (`[motions] kneeling = false`,
/// `assets/sim_flat.toml`), a cube at `cube_at`: the flat bow's hand ends at a standing cube's
/// height, which the hand-contact tests below need; the default kneeling bow holds the thumb on
/// the 75 mm motion plane (0.079 m up here), above a cube's 0.05 m top.
fn bowed_world(cube_at: Vector3<f64>) -> World {
    let mut w = World::new(
        2,
        [0.0, 0.0, 0.0],
        vec![Cube { position: cube_at, yaw: 0.0, colour: colour_rgb("blue").unwrap() }],
        {
            let mut p = SimParams::kinematic();
            p.motions.bow_sigma = [0.0, 0.0];
            p.motions.kneeling = false;
            p
        },
        false,
    )
    .unwrap();
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    w
}

#[test]
fn enclosed_cube_is_lifted_and_one_beside_the_hand_is_not() {
    // put the cube where the open hand's grasp volume is, then close and sit up
    let w0 = bowed_world(Vector3::new(0.35, -0.06, 0.025));
    let hand = w0.frame_in_room("r_gripper").unwrap();
    let inside = hand * nalgebra::Point3::new(0.03, 0.0, -0.02);
    let mut w = bowed_world(Vector3::new(inside.x, inside.y, inside.z));
    w.set_hand_open(false);
    w.play_motion(Motion::SitUp);
    w.step(3.0);
    assert!(w.held_cube().is_some(), "enclosed cube is held");
    assert!(
        w.cube_position(0).unwrap().z > 0.1,
        "and lifted with the hand: {:?}",
        w.cube_position(0).unwrap()
    );
    let beside = hand * nalgebra::Point3::new(0.03, 0.09, -0.02);
    let mut w = bowed_world(Vector3::new(beside.x, beside.y, beside.z));
    w.set_hand_open(false);
    w.play_motion(Motion::SitUp);
    w.step(3.0);
    assert!(w.held_cube().is_none(), "a cube beside the hand is not held");
}

#[test]
/// A named check of the kinematic world's noise model (not a physics result): the bow's
/// displacement is drawn from `motions.bow_sigma` (Fig. 5.3's σ) and spread over the motion.
fn noise_model_check_the_kinematic_bow_draws_its_displacement_with_the_configured_sigma() {
    let mut p = SimParams::kinematic();
    p.hazards.start_temperature = 30.0;
    p.camera.render_frames = false;
    let (mut dx, mut dy) = (Vec::new(), Vec::new());
    for seed in 0..200u64 {
        let mut w =
            World::new(seed, [0.0, 0.0, 0.0], vec![cube(0.7, 0.7, "blue")], p.clone(), false).unwrap();
        w.play_motion(Motion::BowDown);
        w.step(3.2);
        let q = w.robot_pose();
        dx.push(q[0]);
        dy.push(q[1]);
    }
    let (_, sx) = stats(&dx);
    let (_, sy) = stats(&dy);
    eprintln!("bow displacement σx {sx:.4} σy {sy:.4} (configured 0.0077, 0.0312)");
    let sigma = p.motions.bow_sigma;
    assert!((sx / sigma[0] - 1.0).abs() < 0.2 && (sy / sigma[1] - 1.0).abs() < 0.2);
}

#[test]
fn the_hand_appears_in_view_and_occludes_the_cube() {
    let mut labeller = Box::new(Labeller::new());
    let w = bowed_world(Vector3::new(0.35, -0.06, 0.025));
    let f = YuyvFrame::new(w.frame()).unwrap();
    let area_free =
        find_saturated_blob(&f, BBox::FULL, 120, 20, &mut labeller).unwrap().expect("cube in view").area;
    // the thumb right above the cube, between camera and cube
    let mut w = bowed_world(Vector3::new(0.35, -0.06, 0.025));
    let torso = w.frame_in_room("torso").unwrap();
    let cam = w.frame_in_room("CameraBottom_frame").unwrap().translation.vector;
    let mid = cam + (Vector3::new(0.35, -0.06, 0.025) - cam) * 0.6;
    let target = torso.inverse() * nalgebra::Point3::from(mid);
    w.move_hand_to(nao_geom::frames::Point3::new(target.x, target.y, target.z));
    w.step(2.0);
    let f = YuyvFrame::new(w.frame()).unwrap();
    let area_occluded =
        find_saturated_blob(&f, BBox::FULL, 120, 1, &mut labeller).unwrap().map_or(0, |b| b.area);
    eprintln!("cube area free {area_free}, with the hand in front {area_occluded}");
    assert!(area_occluded < area_free, "the hand hides part of the cube");
    // white/grey pixels of the hand appear where the floor was
    let hand_px = w.project_room_point(w.frame_in_room("r_thumb_tip").unwrap().translation.vector);
    assert!(hand_px.is_some(), "the hand is in the bottom camera's view");
}

#[test]
fn cubes_of_every_colour_are_found_up_to_the_room_diagonal() {
    let mut labeller = Box::new(Labeller::new());
    for colour in ["blue", "red", "green", "yellow"] {
        for d in [0.3, 0.6, 1.0, 1.5, 2.3] {
            // robot in a corner looking along the diagonal
            let start = [-0.85, -0.85, std::f64::consts::FRAC_PI_4];
            let along = (d - 0.0f64).min(2.3) / 2f64.sqrt();
            let c = Vector3::new(-0.85 + along, -0.85 + along, 0.025);
            assert!(c.x <= 0.9 && c.y <= 0.9, "the cube at {d} m lies in the room");
            let mut w = World::new(
                3,
                start,
                vec![Cube { position: c, yaw: 0.0, colour: colour_rgb(colour).unwrap() }],
                SimParams::kinematic(),
                false,
            )
            .unwrap();
            // look at it: pitch so that the cube is near the image centre
            let h = 0.45;
            let pitch = (h / d).atan() - 0.6981;
            w.set_head(0.0, pitch.clamp(-0.67, 0.51));
            w.step(1.0);
            let f = YuyvFrame::new(w.frame()).unwrap();
            let blob = find_saturated_blob(&f, BBox::FULL, 100, 4, &mut labeller).unwrap();
            assert!(blob.is_some(), "{colour} cube at {d} m not found");
            // IoU of the found bbox with the projected cube's bbox
            let mut xs = vec![];
            let mut ys = vec![];
            for k in 0..8 {
                let o = Vector3::new(
                    if k & 1 == 0 { -0.025 } else { 0.025 },
                    if k & 2 == 0 { -0.025 } else { 0.025 },
                    if k & 4 == 0 { -0.025 } else { 0.025 },
                );
                if let Some((u, v)) = w.project_room_point(c + o) {
                    xs.push(u);
                    ys.push(v);
                }
            }
            assert_eq!(xs.len(), 8, "{colour} at {d} m: every corner of the cube is in view");
            let (x0, x1) = (
                xs.iter().cloned().fold(f64::INFINITY, f64::min),
                xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            );
            let (y0, y1) = (
                ys.iter().cloned().fold(f64::INFINITY, f64::min),
                ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
            );
            let truth = BBox::new(
                x0.round() as u16,
                y0.round() as u16,
                (x1 - x0).round().max(1.0) as u16,
                (y1 - y0).round().max(1.0) as u16,
            );
            let blob = blob.unwrap();
            let iou = blob.bbox.iou(&truth);
            // the tracker, specified from this frame, on the next frame (new sensor noise)
            let model =
                nao_vision::ObjectModel::from_patch(&f, blob.bbox, nao_vision::Mode::Separable).unwrap();
            let mut tracker = Box::new(nao_vision::Tracker::new(
                model,
                nao_vision::TrackerParams { delta: 0, min_area: 1 },
            ));
            w.step(1.0 / 15.0);
            let f2 = YuyvFrame::new(w.frame()).unwrap();
            let tracked = tracker.track(&f2).expect("tracked");
            // thresholding at the maximum keeps the best-matching part of the cube (§4.3.1):
            // the tracked box lies inside the cube's and covers a good part of it
            let inter = tracked.bbox.iou(&truth) * (tracked.bbox.area() as f64 + truth.area() as f64)
                / (1.0 + tracked.bbox.iou(&truth));
            let inside = inter / tracked.bbox.area() as f64;
            eprintln!(
                "{colour} at {d} m: IoU {iou:.2}; tracker box {:?} {:.0} % inside the cube's",
                tracked.bbox,
                100.0 * inside
            );
            assert!(iou >= 0.8, "{colour} at {d} m: IoU {iou}");
            assert!(inside >= 0.8, "{colour} at {d} m: the tracked blob lies on the cube");
            assert!(
                tracked.bbox.iou(&truth) >= 0.8,
                "{colour} at {d} m: tracker IoU {}",
                tracked.bbox.iou(&truth)
            );
        }
    }
}

#[test]
fn the_top_camera_sees_far_cubes_the_bottom_one_misses() {
    let mut labeller = Box::new(Labeller::new());
    let mut w =
        World::new(4, [-0.6, 0.0, 0.0], vec![cube(0.6, 0.0, "yellow")], SimParams::kinematic(), false)
            .unwrap();
    w.set_head(0.0, 0.25);
    w.step(1.0);
    let bottom = YuyvFrame::new(w.frame()).unwrap();
    let in_bottom = find_saturated_blob(&bottom, BBox::FULL, 100, 4, &mut labeller).unwrap();
    let top_bytes = w.render_top().to_vec();
    let top = YuyvFrame::new(&top_bytes).unwrap();
    let in_top = find_saturated_blob(&top, BBox::FULL, 100, 4, &mut labeller).unwrap();
    assert!(in_top.is_some(), "a cube 1.2 m ahead is in the top camera's view with the head slightly down");
    assert!(in_bottom.is_none(), "and outside the bottom camera's (it looks 40° down)");
}

/// Reusing the room's image while the camera rests changes no byte of any frame.
#[test]
fn room_reuse_gives_identical_frames() {
    let make = |reuse: bool| {
        let mut w =
            World::new(9, [0.0, 0.0, 0.0], vec![cube(0.35, -0.06, "blue")], SimParams::kinematic(), false)
                .unwrap();
        w.set_render_reuse(reuse);
        w
    };
    let (mut a, mut b) = (make(true), make(false));
    a.play_motion(nao_control::robot::Motion::BowDown);
    b.play_motion(nao_control::robot::Motion::BowDown);
    for _ in 0..60 {
        a.step(1.0 / 15.0);
        b.step(1.0 / 15.0);
        assert_eq!(a.frame(), b.frame());
    }
    assert_eq!(a.render_top(), b.render_top());
}

/// Walking animates the legs: in each step the stance sole stays (nearly) still on the floor
/// while the swing sole lifts by the step height and lands ahead. (Without the torso sway,
/// which rocks the whole body, feet included.)
#[test]
fn walking_legs_step_stance_still_swing_lifts() {
    let params = exact_gait();
    let mut w = World::new(2, [0.0, 0.0, 0.0], vec![], params, false).unwrap();
    w.walk_velocity(1.0, 0.0, 0.0);
    w.step(1.0);
    let (mut stance_drift, mut max_lift, mut swing_advance) = (0.0f64, 0.0f64, 0.0f64);
    let (mut prev_r, mut prev_l) = (
        w.frame_in_room("r_sole").unwrap().translation.vector,
        w.frame_in_room("l_sole").unwrap().translation.vector,
    );
    for _ in 0..200 {
        w.step(0.01);
        let (r, l) = (
            w.frame_in_room("r_sole").unwrap().translation.vector,
            w.frame_in_room("l_sole").unwrap().translation.vector,
        );
        // the lower sole stands: it must not slide
        let (stand, stand_prev, swing, swing_prev) =
            if r.z < l.z { (r, prev_r, l, prev_l) } else { (l, prev_l, r, prev_r) };
        if (r.z - l.z).abs() > 0.003 {
            stance_drift = stance_drift.max((stand.xy() - stand_prev.xy()).norm());
            swing_advance = swing_advance.max(swing.x - swing_prev.x);
        }
        max_lift = max_lift.max(r.z.max(l.z) - r.z.min(l.z));
        prev_r = r;
        prev_l = l;
    }
    eprintln!("stance drift per 10 ms {stance_drift:.5} m, lift {max_lift:.4} m, swing advance per 10 ms {swing_advance:.5} m");
    // the body moves 0.95 mm per 10 ms: the stance foot far less, the swing foot about twice
    assert!(stance_drift < 0.0003, "stance sole slides {stance_drift} m per step of 10 ms");
    assert!((max_lift - 0.02).abs() < 0.003, "swing lift {max_lift}");
    assert!(swing_advance > 0.0015, "the swing sole moves ahead ({swing_advance} m per 10 ms)");
}

#[test]
fn turning_in_place_the_stance_sole_stays_and_the_swing_sole_turns() {
    let params = exact_gait();
    let mut w = World::new(3, [0.0, 0.0, 0.0], vec![], params, false).unwrap();
    w.walk_velocity(0.0, 0.0, 1.0);
    w.step(1.0);
    let yaw = |w: &World, f: &str| {
        let x = w.frame_in_room(f).unwrap().rotation * Vector3::x();
        x.y.atan2(x.x)
    };
    let (mut stance_turn, mut stance_slide, mut swing_turn) = (0.0f64, 0.0f64, 0.0f64);
    let sole = |w: &World, f: &str| w.frame_in_room(f).unwrap().translation.vector;
    let (mut prev, mut prev_yaw) =
        ([sole(&w, "r_sole"), sole(&w, "l_sole")], [yaw(&w, "r_sole"), yaw(&w, "l_sole")]);
    for _ in 0..200 {
        w.step(0.01);
        let now = [sole(&w, "r_sole"), sole(&w, "l_sole")];
        let now_yaw = [yaw(&w, "r_sole"), yaw(&w, "l_sole")];
        if (now[0].z - now[1].z).abs() > 0.003 {
            let (st, sw) = if now[0].z < now[1].z { (0, 1) } else { (1, 0) };
            stance_turn = stance_turn.max((now_yaw[st] - prev_yaw[st]).abs());
            stance_slide = stance_slide.max((now[st].xy() - prev[st].xy()).norm());
            swing_turn = swing_turn.max((now_yaw[sw] - prev_yaw[sw]).abs());
        }
        prev = now;
        prev_yaw = now_yaw;
    }
    // the body turns 0.83 rad/s = 8.3 mrad per 10 ms
    eprintln!("per 10 ms: stance sole turns {stance_turn:.5} rad, slides {stance_slide:.5} m; swing sole turns {swing_turn:.5} rad");
    assert!(stance_turn < 0.0005, "the stance sole turns with the body: {stance_turn} rad per 10 ms");
    assert!(stance_slide < 0.0005, "the stance sole slides {stance_slide} m per 10 ms");
    assert!(swing_turn > 0.012, "the swing sole turns ahead of the body: {swing_turn} rad per 10 ms");
}
