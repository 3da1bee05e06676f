//! The dynamic grasp's servo measured step by step (issue 12): `servo_trace SEED [PARAMS.toml]`
//! runs the closed loop in the dynamic world with the robot at the room's origin and the cube at
//! p_o plus a seeded offset (as `FRONT=1 grasp_trace`), and, to take the bow's and the first
//! move's drag out of the measurement, carries the cube out of the room's way during the bow, puts
//! it back at its place when the grasp begins, carries it away again once s* is fixed (`PARK`, s
//! after the grasp begins, default 0.4) and back to its place once the hand is at the servo's
//! start (`RESTORE`, default 4.0); `NOPARK=1` leaves the cube alone, as in a trial; `KINEMATIC=1`
//! runs the kinematic world instead. It prints:
//! - when s* is fixed: s*, the true cube's projected bbox bottom centre (the 8 corners through
//!   the true camera), the floor point the true camera sees at s*, and the frame the tracker saw
//!   (`/tmp/servo_trace_SEED.png`, with the bbox the tracker found);
//! - per exploration and servo step: the controller's feature s (the virtual thumb from the
//!   sensed joints and the sensed floor), the true thumb's floor point projected with the true
//!   camera, the commanded thumb point (sole x, y) against the sensed thumb in the sole frame,
//!   and the true thumb's floor point against the room point s* stands for;
//! - L̂⁻¹ from the exploration, and the same estimate from the true projections;
//! - at the close: the cube centre in `r_gripper` and the thumb against the cube.
//!
//! Measured on main c54fa7f (`RESTORE=4.9 servo_trace N assets/params_sim.toml`, seeds 1-5, one
//! at a time; seed 1 with `RESTORE=2.9`):
//! - **s\*** lies right: its floor point is 32-43 mm behind the cube's centre (the near edge or
//!   corner, as `params_sim.toml`'s −5 px was tuned for). In seeds 1-3 the tracker's bbox is
//!   clipped by the image's bottom row (y 240; one true corner below it); the cube is not covered
//!   by the hand or arm in the frame s* is fixed from (`/tmp/servo_trace_N.png`).
//! - **s** (the sensed virtual thumb) differs from the true thumb's floor point in the true
//!   camera by −10..+4 px in x and −5..+2 px in y: sensed kinematics and floor are good.
//! - **the arm** reaches the commanded point: the sensed thumb is within 2-8 mm of it in the
//!   sole's x, y and 0-8 mm of the plane's 75 mm.
//! - **L̂⁻¹** from the exploration (seed 1: [[-0.0015, -0.0028], [-0.0016, 0.0008]]) is close to
//!   the one from the true projections ([[-0.0020, -0.0041], [-0.0015, 0.0008]]); its axes are
//!   swapped relative to the thesis's matrix, as the README says.
//! - **the servo** converges in 7-10 steps (seed 2: 40, GaveUp at 6 px, after the cube was
//!   pushed) with the thumb's floor point 9-18 mm from s*'s.
//! - **the −Φ roll** (Level) is what throws it away: at convergence Φ is 1.04-1.54 rad (the hand
//!   reaches the plane with its palm facing sideways, hand z·up −0.2..0.4, the open fingers
//!   pointing down), so the wrist turns 60-88°, the thumb (42 mm off the wrist's axis) swings
//!   40-90 mm (seeds 1, 3, 4, 5: from 9-18 mm to 82, 68, 89, 30 mm off s*'s floor point) and in
//!   seed 1 hits the cube at 1.1 m/s. The next `MoveHandTo` re-solves the arm's IK with the
//!   palm-down request and undoes most of the roll (seed 1: RWristYaw from −0.21 back to 0.38-1.82
//!   rad, Φ 0.8-0.9 again), so a roll before the servo (the exploration then records a moved
//!   thumb) did not work, and keeping the rolled orientation in the sim's later hand moves cost
//!   the kinematic world 36 of 50 (not kept).
//! - the kinematic world's roll moves the thumb too (`KINEMATIC=1 NOPARK=1`, seeds 1-3: Φ
//!   0.6-0.9 rad, the thumb 26-39 mm towards the robot and down to 44-56 mm); its 46 of 50 is
//!   with that shift (`params_sim.toml`'s offset was tuned with it).
//! - `grasp.servo_after_roll = true` (a second servo run after the roll, before the support arm
//!   lifts): the thumb ends 16-32 mm from s*'s floor point when the hand closes (seeds 1, 4;
//!   before 68-89 mm), but the roll's sweep still knocks the cube (seed 3: the second run then
//!   gives up with the hand blocked 12 cm up), and the kinematic world gets 44 of 50; so it
//!   stays off by default. The grasp alone (`FRONT=1 grasp_trace N`, seeds 1-10, one at a time)
//!   is 0/10 either way, the cube knocked away before the servo: off (the default, as main)
//!   fell 4, pushed the cube away 2, hand empty 2, lost 1, hand check false positive 1; on fell 6,
//!   pushed 1, fine positioning 1, lost 1, false positive 1.
//! - the exploration moves themselves touch the cube with the hanging fingers (seed 1:
//!   explore1/explore2 push it 50 mm), so `RESTORE` must fall after them.
use nalgebra::{Point3 as NaPoint3, Vector3};
use nao_control::machine::{GraspPhase, ServoStep, State};
use nao_control::StateKind;
use nao_control::{ControlParams, PickUp, Robot, Transition};
use nao_geom::camera::{Pixel, BOTTOM_CAMERA_V33};
use nao_geom::frames::Point3;
use nao_geom::plane::desired_plane;
use nao_geom::thumb::{virtual_thumb, virtual_thumb_pixel};
use nao_sim::dynamic::motion::P_O;
use nao_sim::faults::{Fault, FaultKind, Trigger};
use nao_sim::trial::{run_trial_faulted, world_of, Observer, RobotKind, TrialSetup, TrialTiming};
use nao_sim::world::{PhysicsMode, SimParams, World};

struct Trace {
    params: ControlParams,
    seed: u64,
    state: String,
    fixed: bool,
    last_key: String,
    seen: usize,
    /// RWristYaw's index
    wrist_yaw: usize,
    /// the room floor point the true camera sees at s*
    target_floor: Option<Vector3<f64>>,
    /// (commanded sole xy, s controller, s true) at the exploration points
    explore: Vec<([f64; 2], [f64; 2], [f64; 2])>,
}

/// The true thumb tip in the room (the hand frame `r_gripper` and the thumb vector in use).
fn true_thumb(w: &World, thumb: [f64; 3]) -> Option<Vector3<f64>> {
    let g = w.frame_in_room("r_gripper")?;
    Some((g * NaPoint3::new(thumb[0], thumb[1], thumb[2])).coords)
}

/// The floor point the true camera sees at `px`.
fn floor_at(w: &World, px: [f64; 2]) -> Option<Vector3<f64>> {
    let ray = w.true_camera().pixel_to_ray(Pixel { x: px[0], y: px[1] }).ok()?.inner;
    let cam = w.frame_in_room("CameraBottom_frame")?;
    let d = cam.rotation * Vector3::new(ray.z, -ray.x, -ray.y);
    let o = cam.translation.vector;
    (d.z < -1e-9).then(|| o + d * (-o.z / d.z))
}

/// The true cube's projected bbox (min x, min y, max x, max y), px, and how many corners are in view.
fn cube_bbox(w: &World, size: f64) -> Option<([f64; 4], usize)> {
    let pose = w.cube_pose(0)?;
    let h = size / 2.0;
    let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    let mut n = 0;
    for i in 0..8 {
        let c = Vector3::new(
            if i & 1 == 0 { -h } else { h },
            if i & 2 == 0 { -h } else { h },
            if i & 4 == 0 { -h } else { h },
        );
        if let Some((x, y)) = w.project_room_point((pose * NaPoint3::from(c)).coords) {
            n += 1;
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
        }
    }
    (n > 0).then_some((b, n))
}

impl Trace {
    /// The controller's feature s from the sensed state, as `grasp.rs` computes it.
    fn feature(&self, w: &World) -> Option<[f64; 2]> {
        let sensed = w.sensed();
        let floor = desired_plane(&sensed.torso_from_right_leg, 0.0).ok()?;
        let t = self.params.grasp.thumb_in_hand;
        let o = virtual_thumb(&sensed.torso_from_hand, &Point3::new(t[0], t[1], t[2]), &floor).ok()?;
        let px = virtual_thumb_pixel(&BOTTOM_CAMERA_V33, &sensed.torso_from_bottom_camera, &o).ok()?;
        Some([px.x, px.y])
    }

    /// The sensed thumb in the right sole's frame (the frame of the servo's commanded x, y).
    fn sensed_thumb_in_sole(&self, w: &World) -> Vector3<f64> {
        let sensed = w.sensed();
        let t = self.params.grasp.thumb_in_hand;
        let p = sensed.torso_from_right_leg.inner.inverse()
            * (sensed.torso_from_hand.inner * NaPoint3::new(t[0], t[1], t[2]));
        p.coords
    }

    /// The true thumb's floor point (straight below the tip) and its pixel in the true camera.
    fn true_feature(&self, w: &World) -> Option<(Vector3<f64>, [f64; 2])> {
        let mut p = true_thumb(w, self.params.grasp.thumb_in_hand)?;
        p.z = 0.0;
        let cam = w.frame_in_room("CameraBottom_frame")?;
        let c = cam.inverse() * NaPoint3::from(p);
        let optical = Point3::<nao_geom::frames::Optical>::new(-c.y, -c.z, c.x);
        let px = w.true_camera().project(&optical).ok()?;
        Some((p, [px.x, px.y]))
    }

    fn step_line(&mut self, w: &World, what: &str, commanded: [f64; 2], target: [f64; 2]) {
        let s = self.feature(w).unwrap_or([f64::NAN; 2]);
        let (floor, st) = self.true_feature(w).unwrap_or((Vector3::repeat(f64::NAN), [f64::NAN; 2]));
        let sole = self.sensed_thumb_in_sole(w);
        let goal = self.target_floor.unwrap_or(Vector3::repeat(f64::NAN));
        let cube = w.cube_position(0).unwrap_or_default();
        let up = w.frame_in_room("r_gripper").map(|p| (p.rotation * Vector3::z()).z).unwrap_or_default();
        let fx = w.frame_in_room("r_fingers").map(|p| (p.rotation * Vector3::x()).z).unwrap_or_default();
        println!(
            "t {:6.2} {what:<10} hand z·up {up:.2} fingers x·up {fx:.2}, cube ({:.3}, {:.3})",
            w.time(),
            cube.x,
            cube.y
        );
        println!(
            "t {:6.2} {what:<10} s ({:6.1}, {:6.1}) true ({:6.1}, {:6.1}) d ({:5.1}, {:5.1}) | e ({:6.1}, {:6.1}) | cmd sole ({:.3}, {:.3}) sensed ({:.3}, {:.3}, {:.3}) | thumb floor - s* floor ({:4.0}, {:4.0}) mm, - cube ({:4.0}, {:4.0}) mm",
            w.time(),
            s[0],
            s[1],
            st[0],
            st[1],
            s[0] - st[0],
            s[1] - st[1],
            s[0] - target[0],
            s[1] - target[1],
            commanded[0],
            commanded[1],
            sole.x,
            sole.y,
            sole.z,
            (floor.x - goal.x) * 1e3,
            (floor.y - goal.y) * 1e3,
            (floor.x - cube.x) * 1e3,
            (floor.y - cube.y) * 1e3,
        );
        if what.starts_with("explore") {
            self.explore.push((commanded, s, st));
        }
    }
}

/// Eq. 2.29 from three (position, feature) samples.
fn l_inv_of(samples: &[([f64; 2], [f64; 2])], dt: f64) -> Option<[[f64; 2]; 2]> {
    let dv: Vec<[f64; 2]> = samples[1..]
        .iter()
        .map(|(p, _)| [(p[0] - samples[0].0[0]) / dt, (p[1] - samples[0].0[1]) / dt])
        .collect();
    let ds: Vec<[f64; 2]> =
        samples[1..].iter().map(|(_, s)| [s[0] - samples[0].1[0], s[1] - samples[0].1[1]]).collect();
    nao_control::ibvs::estimate_interaction_inverse(&dv, &ds).ok()
}

impl Observer for Trace {
    fn cycle(&mut self, w: &World, m: &PickUp, _t: Option<&Transition>) {
        let state = m.state().name().to_string();
        if state != self.state {
            let cube = w.cube_position(0).unwrap_or_default();
            println!("t {:6.2} -> {state:<12} cube ({:.3}, {:.3}, {:.3})", w.time(), cube.x, cube.y, cube.z);
            if state == "SitUp" && self.state == "Grasp" {
                let in_hand = w
                    .frame_in_room("r_gripper")
                    .map(|g| (g.inverse() * NaPoint3::from(cube)).coords * 1e3)
                    .unwrap_or_default();
                let thumb = true_thumb(w, self.params.grasp.thumb_in_hand).unwrap_or_default();
                let goal = self.target_floor.unwrap_or_default();
                println!(
                    "closed: RWristYaw {:.2}, thumb tip z {:.0} mm, floor point - s* floor ({:.0}, {:.0}) mm, reachable {}",
                    w.joint_angles()[self.wrist_yaw],
                    thumb.z * 1e3,
                    (thumb.x - goal.x) * 1e3,
                    (thumb.y - goal.y) * 1e3,
                    w.sensed().last_hand_target_reachable
                );
                println!(
                    "closed: cube centre in r_gripper ({:.0}, {:.0}, {:.0}) mm; thumb tip - cube centre ({:.0}, {:.0}, {:.0}) mm",
                    in_hand.x,
                    in_hand.y,
                    in_hand.z,
                    (thumb.x - cube.x) * 1e3,
                    (thumb.y - cube.y) * 1e3,
                    (thumb.z - cube.z) * 1e3
                );
                if self.explore.len() == 3 {
                    let dt = self.params.grasp.period_s;
                    let c: Vec<_> = self.explore.iter().map(|(p, s, _)| (*p, *s)).collect();
                    let t: Vec<_> = self.explore.iter().map(|(p, _, s)| (*p, *s)).collect();
                    println!(
                        "L̂⁻¹ from s: {:?}\nL̂⁻¹ from the true projection: {:?}",
                        l_inv_of(&c, dt),
                        l_inv_of(&t, dt)
                    );
                }
                self.explore.clear();
            }
            if state == "Grasp" {
                self.fixed = false;
            }
            self.state = state.clone();
        }
        let events = w.events();
        for e in &events[self.seen.min(events.len())..] {
            if let (nao_sim::world::SimEvent::Contact { t, cube: 0, links, velocity }, true) =
                (e, matches!(state.as_str(), "Grasp" | "SitUp"))
            {
                let cube = w.cube_position(0).unwrap_or_default();
                println!(
                    "t {t:6.2} {:<10} touching {links:?} v {:.3} m/s, cube ({:.3}, {:.3})",
                    self.last_key,
                    Vector3::from(*velocity).norm(),
                    cube.x,
                    cube.y
                );
            }
        }
        self.seen = events.len();
        let State::Grasp(g) = m.current() else { return };
        let GraspPhase::Servoing { servo, step } = g.phase() else { return };
        if !self.fixed {
            self.fixed = true;
            let off = self.params.grasp.target_offset_px;
            let bbox = [servo.target[0] - off[0], servo.target[1] - off[1]];
            self.target_floor = floor_at(w, servo.target);
            let cube = w.cube_position(0).unwrap_or_default();
            let goal = self.target_floor.unwrap_or_default();
            match cube_bbox(w, w.params.cubes.size) {
                Some((b, n)) => println!(
                    "s* fixed t {:.2}: s* ({:.1}, {:.1}), tracker bbox bottom centre ({:.1}, {:.1}); true cube bbox x {:.0}-{:.0} y {:.0}-{:.0} ({n}/8 corners in view), bottom centre ({:.1}, {:.1}); s* on the floor ({:.3}, {:.3}) = cube + ({:.0}, {:.0}) mm",
                    w.time(),
                    servo.target[0],
                    servo.target[1],
                    bbox[0],
                    bbox[1],
                    b[0],
                    b[2],
                    b[1],
                    b[3],
                    (b[0] + b[2]) / 2.0,
                    b[3],
                    goal.x,
                    goal.y,
                    (goal.x - cube.x) * 1e3,
                    (goal.y - cube.y) * 1e3
                ),
                None => println!("s* fixed t {:.2}: s* {:?}; the true cube is not in view", w.time(), servo.target),
            }
            let path = format!("/tmp/servo_trace_{}.png", self.seed);
            let mut rgb = nao_sim::render::yuyv_to_rgb8(w.frame());
            // the tracker's bbox bottom centre (red) and the true cube's bbox (green)
            let mut dot = |x: f64, y: f64, c: [u8; 3]| {
                let (x, y) = (x.round() as i64, y.round() as i64);
                if (0..320).contains(&x) && (0..240).contains(&y) {
                    let i = (y as usize * 320 + x as usize) * 3;
                    rgb[i..i + 3].copy_from_slice(&c);
                }
            };
            for d in -3..=3 {
                dot(bbox[0] + d as f64, bbox[1], [255, 0, 0]);
                dot(bbox[0], bbox[1] + d as f64, [255, 0, 0]);
            }
            if let Some((b, _)) = cube_bbox(w, w.params.cubes.size) {
                for x in b[0] as i64..=b[2] as i64 {
                    dot(x as f64, b[1], [0, 255, 0]);
                    dot(x as f64, b[3], [0, 255, 0]);
                }
                for y in b[1] as i64..=b[3] as i64 {
                    dot(b[0], y as f64, [0, 255, 0]);
                    dot(b[2], y as f64, [0, 255, 0]);
                }
            }
            if let Err(e) = nao_sim::render::save_png(std::path::Path::new(&path), &rgb) {
                println!("could not save {path}: {e}");
            } else {
                println!("frame at s*: {path}");
            }
        }
        let key = match step {
            ServoStep::Explore { k, .. } => format!("explore{k}"),
            ServoStep::Servo { .. } => format!("servo{}", servo.steps),
            other => format!("{other:?}").chars().take(8).collect(),
        };
        if key != self.last_key && !key.starts_with("explore") && !key.starts_with("servo") {
            let sensed = w.sensed();
            let phi = desired_plane(&sensed.torso_from_right_leg, 0.0)
                .and_then(|f| nao_geom::object::arm_roll(&f, &sensed.torso_from_hand));
            let yaw = w.joint_angles()[self.wrist_yaw];
            let thumb = true_thumb(w, self.params.grasp.thumb_in_hand).unwrap_or_default();
            let goal = self.target_floor.unwrap_or_default();
            println!(
                "t {:6.2} {key:<10} Φ {:?} RWristYaw {yaw:.2} thumb tip z {:.0} mm, floor point - s* floor ({:.0}, {:.0}) mm",
                w.time(),
                phi.map(|p| (p * 1e2).round() / 1e2),
                thumb.z * 1e3,
                (thumb.x - goal.x) * 1e3,
                (thumb.y - goal.y) * 1e3
            );
        }
        if key != self.last_key {
            if let ServoStep::Servo { l_inv, .. } = step {
                if !self.last_key.starts_with("servo") {
                    println!("L̂⁻¹ in use {l_inv:?}");
                }
            }
            // the step's feature is recorded when the next is commanded: print what the
            // controller measured now, at the position the previous step commanded
            let prev = std::mem::replace(&mut self.last_key, key.clone());
            if prev.starts_with("explore") || prev.starts_with("servo") || key == "Level" {
                let start = self.params.grasp.start_xy;
                let cmd = match prev.as_str() {
                    "explore1" => [start[0] + 0.02, start[1]],
                    "explore2" => [start[0], start[1] + 0.02],
                    "explore0" => start,
                    _ => servo.position,
                };
                self.step_line(w, &prev, cmd, servo.target);
            }
        }
    }
}

fn main() {
    let seed: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(1);
    let params = std::env::args()
        .nth(2)
        .map(|p| ControlParams::load(std::path::Path::new(&p)).expect("parameters"))
        .unwrap_or_default();
    let env = |k: &str, d: f64| std::env::var(k).ok().and_then(|v| v.parse().ok()).unwrap_or(d);
    let mut setup = TrialSetup::random(seed, RobotKind::Nominal);
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0xF0F0);
    let (dx, dy): (f64, f64) = (rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02));
    setup.robot_pose = [0.0, 0.0, 0.0];
    setup.cube = (P_O[0] + dx, P_O[1] + dy, "blue".into());
    setup.cube_yaw = Some(rng.random_range(0.0..std::f64::consts::FRAC_PI_2));
    setup.time_limit = env("LIMIT", 40.0);
    // `KINEMATIC=1`: the kinematic world instead
    let physics =
        if std::env::var_os("KINEMATIC").is_some() { PhysicsMode::Kinematic } else { PhysicsMode::Dynamic };
    let sim = SimParams { physics, ..SimParams::default() };
    let mut w = world_of(&setup, &sim).expect("world");
    let mut trace = Trace {
        params,
        seed,
        state: String::new(),
        fixed: false,
        last_key: String::new(),
        seen: 0,
        wrist_yaw: nao_sim::model::RobotModel::nao_v33().joint("RWristYaw").expect("RWristYaw"),
        target_floor: None,
        explore: Vec::new(),
    };
    // the cube where it lies when the grasp begins: carried away once s* is fixed and back
    // (at rest) once the hand is at the start
    let (x, y) = (setup.cube.0, setup.cube.1);
    let mut faults = Vec::new();
    if std::env::var_os("NOPARK").is_none() {
        let park = FaultKind::MoveCube { cube: 0, x: -0.6, y: 0.6 };
        let back = FaultKind::MoveCube { cube: 0, x, y };
        // out of the bow's way, back for s*, away from the first move, back at the start
        faults.push(Fault { at: Trigger::After(StateKind::BowDown, 0.0), kind: park });
        faults.push(Fault { at: Trigger::After(StateKind::Grasp, 0.0), kind: back });
        faults.push(Fault { at: Trigger::After(StateKind::Grasp, env("PARK", 0.4)), kind: park });
        faults.push(Fault { at: Trigger::After(StateKind::Grasp, env("RESTORE", 4.0)), kind: back });
    }
    let r = run_trial_faulted(
        &mut w,
        &params,
        Some(&mut trace),
        setup.time_limit,
        &TrialTiming::default(),
        &faults,
    );
    println!(
        "seed {seed} success {} attempts {} {:?} {:.1} s",
        r.success, r.attempts, r.failure_reason, r.duration_s
    );
}
