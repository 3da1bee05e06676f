//! When and by what the cube moves before and around the grasp (issue 12's closed loop): runs
//! trials and prints, per trial, every stretch in which the cube moved more than 5 mm with the
//! state it happened in and the robot links that touched it, every fine-positioning look (the
//! controller's measured cube against the true one, both in the Nao frame) and, at each bow,
//! the true cube in the Nao frame against the fine-positioning target p_o (§5.3.2).
//!
//! `cargo run --release -p nao-sim --example approach_probe -- [--physics dynamic|kinematic]
//! [--params FILE] [--looks] [--frames DIR] SEED...` (defaults dynamic and the default control
//! parameters). With `--frames`, every fine-positioning look's bottom-camera frame is saved as
//! `DIR/look_<seed>_<time>.png` with the tracked blob's box (white) and the true cube's centre
//! (red) drawn on it.
//! With `--looks`, each look is also taken apart: its error split into shares (the method's, the
//! camera intrinsics', the rigid links' give, the model's, the encoder offsets', the encoder
//! noise's, the feet's; `look_parts`).
//! One `SUMMARY` line per trial: result, the cube's moves (`state:links:distance`) and the bow
//! starts' true cube minus p_o.
mod common;

use nalgebra::Vector3;
use nao_control::machine::State;
use nao_control::robot::Robot;
use nao_control::{PickUp, StateKind, Transition};
use nao_sim::trial::{run_trial_in, world_of, Observer, RobotKind, TrialSetup};
use nao_sim::world::{SimEvent, SimParams, World};

/// The cube in the Nao frame (x forward, y left of the feet's midpoint on the floor), m.
fn cube_in_nao(w: &World) -> [f64; 2] {
    let p = w.robot_pose();
    let c = w.cube_position(0).unwrap_or_else(Vector3::zeros);
    let (dx, dy) = (c.x - p[0], c.y - p[1]);
    let (s, co) = p[2].sin_cos();
    [co * dx + s * dy, -s * dx + co * dy]
}

/// A stretch of cube motion: from its start until the cube rests again.
struct Move {
    state: &'static str,
    t0: f64,
    from: Vector3<f64>,
    links: Vec<String>,
}

struct Probe {
    target: [f64; 2],
    looks: bool,
    events_seen: usize,
    rest: Vector3<f64>,
    moving: Option<Move>,
    moves: Vec<String>,
    bows: Vec<String>,
    last_fine: Option<[f64; 2]>,
    frames: Option<std::path::PathBuf>,
    seed: u64,
    /// A copy of the machine's object model (specified from the same blob), for the frame's
    /// peak back projection at each look.
    tracker: Option<Box<nao_vision::Tracker>>,
}

/// The frame's maximum back projection under `t`'s model (the level the tracker thresholds at).
fn peak(t: &nao_vision::Tracker, w: &World) -> u8 {
    let mut bp = vec![0u8; nao_vision::frame::PIXELS];
    match nao_vision::YuyvFrame::new(w.frame()) {
        Ok(f) if t.back_project(&f, &mut bp).is_ok() => bp.iter().copied().max().unwrap_or(0),
        _ => 0,
    }
}

/// Camera height above the floor (m) and its optical axis's angle below the horizontal
/// (rad) for a Nao-from-camera pose.
fn height_and_dip(nao_from_camera: &nalgebra::Isometry3<f64>) -> (f64, f64) {
    let x = nao_from_camera.rotation * Vector3::x();
    (nao_from_camera.translation.z, (-x.z).atan2(x.xy().norm()))
}

/// One look taken apart (two lines): the error of §5.3.1's floor point of the blob centre
/// `pixel` split into shares (see below), and that floor point through the true camera pose (in
/// the true Nao frame) and through the sensed one, with both poses' camera height and dip.
fn look_parts(w: &World, pixel: (f64, f64)) {
    use nao_geom::camera::{CameraModel, Pixel, BOTTOM_CAMERA_V33};
    use nao_geom::frames::{Camera, Isometry, Nao};
    use nao_geom::plane::{intersect_pixel_with_plane, Plane};
    let Some(room_from_camera) = w.frame_in_room("CameraBottom_frame") else { return };
    let p = w.robot_pose();
    let room_from_nao = nalgebra::Isometry3::new(Vector3::new(p[0], p[1], 0.0), Vector3::new(0.0, 0.0, p[2]));
    let truth = room_from_nao.inverse() * room_from_camera;
    let s = w.sensed();
    let sensed = s.nao_from_torso.inner * s.torso_from_bottom_camera.inner;
    // the floor point (x, y in the Nao frame) of a pixel seen through a camera at a pose
    let floor_with = |cam: &CameraModel, nao_from_camera: &nalgebra::Isometry3<f64>, px: (f64, f64)| {
        let Ok(plane) = Plane::<Nao>::new(0.0, 0.0, 1.0, 0.0) else { return [f64::NAN; 2] };
        let pose = Isometry::<Camera, Nao>::wrap(*nao_from_camera);
        intersect_pixel_with_plane(cam, Pixel::new(px.0, px.1), &pose, &plane)
            .map_or([f64::NAN; 2], |h| [h.x(), h.y()])
    };
    // through the controller's (nominal) intrinsics
    let floor = |pose: &nalgebra::Isometry3<f64>, px: (f64, f64)| floor_with(&BOTTOM_CAMERA_V33, pose, px);
    let cube = w.cube_position(0).and_then(|c| w.project_room_point(c));
    let centre = cube.map_or([f64::NAN; 2], |c| floor(&truth, c));
    let (ht, dt) = height_and_dip(&truth);
    let (hs, ds) = height_and_dip(&sensed);
    let (bt, bs) = (floor(&truth, pixel), floor(&sensed, pixel));
    // The error taken apart, each share the change of the floor point of `pixel` (x, y) when
    // one more part of the truth is replaced by what the controller uses: the method (the
    // cube's centre 2.5 cm above the floor, true pose and intrinsics), the intrinsics (nominal
    // for true), the rigid links' give (the physics' link poses against the true model's
    // forward kinematics of the true angles), the model (nominal links and camera mounting),
    // the encoder offsets, the encoder noise, and the feet (the sensed Nao frame takes the
    // soles flat, side by side).
    if let (Some(room_from_sole), Ok(sole), Ok(camera)) =
        (w.frame_in_room("r_sole"), w.nominal.link("r_sole"), w.nominal.link("CameraBottom_frame"))
    {
        let nao_from_sole = room_from_nao.inverse() * room_from_sole;
        let chain = |m: &nao_sim::model::RobotModel, q: &[f64]| {
            let f = m.forward(q);
            nao_from_sole * f[sole].inverse() * f[camera]
        };
        let q = w.joint_angles();
        let offset: Vec<f64> = q.iter().zip(w.body().encoder_offsets()).map(|(a, o)| a + o).collect();
        let sensed_chain =
            nao_from_sole * s.torso_from_right_leg.inner.inverse() * s.torso_from_bottom_camera.inner;
        let steps = [
            cube_in_nao(w),
            floor_with(w.true_camera(), &truth, pixel),
            floor(&truth, pixel),
            floor(&chain(&w.model, q), pixel),
            floor(&chain(&w.nominal, q), pixel),
            floor(&chain(&w.nominal, &offset), pixel),
            floor(&sensed_chain, pixel),
            floor(&sensed, pixel),
        ];
        let names = ["method", "intrinsics", "links' give", "model", "offsets", "noise", "feet"];
        let shares: Vec<String> = names
            .iter()
            .zip(steps.windows(2))
            .map(|(n, p)| {
                format!("{n} ({:+.1},{:+.1})", 1e3 * (p[1][0] - p[0][0]), 1e3 * (p[1][1] - p[0][1]))
            })
            .collect();
        let tilt = |name: &str| {
            w.frame_in_room(name).map_or([f64::NAN; 2], |f| {
                let z = room_from_nao.rotation.inverse() * (f.rotation * Vector3::z());
                [z.x.atan2(z.z), (-z.y).atan2(z.z)]
            })
        };
        let (rs, ls) = (tilt("r_sole"), tilt("l_sole"));
        println!(
            "    shares, mm: {}; sum ({:+.1},{:+.1}); sole (pitch, roll) right ({:+.4},{:+.4}) left ({:+.4},{:+.4}) rad",
            shares.join(" "),
            1e3 * (steps[7][0] - steps[0][0]),
            1e3 * (steps[7][1] - steps[0][1]),
            rs[0],
            rs[1],
            ls[0],
            ls[1]
        );
    }
    println!(
        "    parts: blob px ({:.1},{:.1}) cube px {:?}; floor pt via true camera ({:+.3},{:+.3}) via sensed ({:+.3},{:+.3}); \
         cube-centre px via true ({:+.3},{:+.3}); camera height true {:.4} sensed {:.4} m, dip true {:.4} sensed {:.4} rad",
        pixel.0,
        pixel.1,
        cube.map(|c| ((c.0 * 10.0).round() / 10.0, (c.1 * 10.0).round() / 10.0)),
        bt[0],
        bt[1],
        bs[0],
        bs[1],
        centre[0],
        centre[1],
        ht,
        hs,
        dt,
        ds
    );
}

/// Saves the bottom camera's current frame with the tracked blob's box (white) and the true
/// cube's centre (red) drawn on it.
fn save_look(dir: &std::path::Path, name: &str, w: &World, m: &PickUp) {
    use nao_geom::camera::BOTTOM_CAMERA_V33;
    use nao_geom::frames::{optical_from_camera, Point3};
    let cam = BOTTOM_CAMERA_V33;
    let s = w.sensed();
    let cube_room = w.cube_position(0).unwrap_or_else(Vector3::zeros);
    let c = w.torso_in_room().inverse_transform_point(&nalgebra::Point3::from(cube_room));
    let cube_opt =
        optical_from_camera() * (s.torso_from_bottom_camera.inverse() * Point3::new(c.x, c.y, c.z));
    let cube_px = cam.project(&cube_opt).ok();
    let mut rgb = nao_sim::render::yuyv_to_rgb8(w.frame());
    let mut canvas =
        common::draw::Canvas { rgb: &mut rgb, width: cam.width as i64, height: cam.height as i64 };
    if let Some(b) = m.last_blob() {
        let (x0, y0) = (b.bbox.x as i64, b.bbox.y as i64);
        canvas.rect((x0, y0), (x0 + b.bbox.w as i64 - 1, y0 + b.bbox.h as i64 - 1), [255; 3]);
    }
    if let Some(px) = cube_px {
        canvas.cross(px.x, px.y, [255, 0, 0]);
    }
    let _ = nao_sim::render::save_png(&dir.join(name), &rgb);
}

impl Probe {
    fn finish_move(&mut self, w: &World, now: Vector3<f64>) {
        if let Some(m) = self.moving.take() {
            let d = (now - m.from).xy().norm();
            println!(
                "  move {:6.2}-{:6.2} s in {:<12} {:.3} m by [{}]",
                m.t0,
                w.time(),
                m.state,
                d,
                m.links.join(" ")
            );
            let mut links: Vec<&str> = m.links.iter().map(|s| s.as_str()).collect();
            links.dedup();
            self.moves.push(format!("{}:{}:{:.3}", m.state, links.join("+"), d));
        }
        self.rest = now;
    }
}

impl Observer for Probe {
    fn cycle(&mut self, w: &World, m: &PickUp, tr: Option<&Transition>) {
        let state = m.state().name();
        let now = w.cube_position(0).unwrap_or_else(Vector3::zeros);
        for e in &w.events()[self.events_seen..] {
            if let (SimEvent::Contact { links, .. }, Some(mv)) = (e, self.moving.as_mut()) {
                for l in links {
                    if !mv.links.contains(l) {
                        mv.links.push(l.clone());
                    }
                }
            }
            if let (SimEvent::Contact { links, t, .. }, None) = (e, self.moving.as_ref()) {
                if !links.is_empty() && self.looks {
                    println!("  touch {t:6.2} s in {state:<12} [{}]", links.join(" "));
                }
            }
        }
        self.events_seen = w.events().len();
        let speed = w.cube_velocity(0).map_or(0.0, |v| v.xy().norm());
        let held = w.held_cube().is_some();
        match (&self.moving, (now - self.rest).xy().norm() > 0.005 && !held) {
            (None, true) => {
                let links = match w.events().last() {
                    Some(SimEvent::Contact { links, .. }) => links.clone(),
                    _ => Vec::new(),
                };
                self.moving = Some(Move { state, t0: w.time(), from: self.rest, links });
            }
            (Some(_), _) if speed < 0.002 || held => self.finish_move(w, now),
            _ => {}
        }
        if held {
            self.rest = now;
        }
        if let State::FinePosition(f) = m.current() {
            if f.last_object() != self.last_fine {
                self.last_fine = f.last_object();
                if let (Some(o), true) = (f.last_object(), self.looks) {
                    let t = cube_in_nao(w);
                    println!(
                        "  look {:6.2} s #{} measured ({:+.3},{:+.3}) true ({:+.3},{:+.3}) blob {:?} peak {}",
                        w.time(),
                        f.iterations(),
                        o[0],
                        o[1],
                        t[0],
                        t[1],
                        m.last_blob().map(|b| (b.bbox, b.area)),
                        self.tracker.as_ref().map_or(0, |t| peak(t, w))
                    );
                    if let Some(b) = m.last_blob() {
                        look_parts(w, b.center);
                    }
                }
                if let (Some(dir), Some(_)) = (&self.frames, f.last_object()) {
                    save_look(dir, &format!("look_{}_{:06.2}.png", self.seed, w.time()), w, m);
                }
            }
        } else {
            self.last_fine = None;
        }
        let Some(tr) = tr else { return };
        if tr.from == StateKind::Specify {
            if let (Some(b), Ok(f)) = (m.last_blob(), nao_vision::YuyvFrame::new(w.frame())) {
                let model = nao_vision::ObjectModel::from_patch(&f, b.bbox, nao_vision::Mode::Separable);
                if let Ok(model) = model {
                    self.tracker =
                        Some(Box::new(nao_vision::Tracker::new(model, nao_vision::TrackerParams::default())));
                    println!("  specified peak {}", self.tracker.as_ref().map_or(0, |t| peak(t, w)));
                }
            }
        }
        let c = cube_in_nao(w);
        println!(
            "  [{:6.2}] {} -> {} (attempt {}) cube in Nao ({:+.3},{:+.3})",
            tr.time,
            tr.from.name(),
            tr.to.name(),
            tr.attempt,
            c[0],
            c[1]
        );
        if tr.to == StateKind::BowDown {
            self.bows.push(format!("({:+.3},{:+.3})", c[0] - self.target[0], c[1] - self.target[1]));
        }
    }
}

fn main() {
    let mut looks = false;
    let mut frames = None;
    let common::args::ProbeArgs { physics, params, seeds } = common::args::ProbeArgs::parse(|flag, args| {
        match flag {
            "--looks" => looks = true,
            "--frames" => {
                let d = std::path::PathBuf::from(args.next().expect("--frames DIR"));
                std::fs::create_dir_all(&d).expect("frames directory");
                frames = Some(d);
            }
            _ => return false,
        }
        true
    });
    let sim = SimParams { physics, ..SimParams::default() };
    for seed in seeds {
        println!("seed {seed}");
        let setup = TrialSetup::random(seed, RobotKind::Nominal);
        let mut w = world_of(&setup, &sim).expect("world");
        let rest = w.cube_position(0).unwrap_or_else(Vector3::zeros);
        let mut probe = Probe {
            target: params.fine.target,
            looks,
            events_seen: 0,
            rest,
            moving: None,
            moves: Vec::new(),
            bows: Vec::new(),
            last_fine: None,
            frames: frames.clone(),
            seed,
            tracker: None,
        };
        let r = run_trial_in(&mut w, &params, Some(&mut probe), setup.time_limit);
        let end = w.cube_position(0).unwrap_or_else(Vector3::zeros);
        probe.finish_move(&w, end);
        println!(
            "SUMMARY seed {seed} success {} attempts {} reason {:?} moves [{}] bow cube-p_o [{}]",
            r.success,
            r.attempts,
            r.failure_reason.map(|f| f.name()),
            probe.moves.join(", "),
            probe.bows.join(" ")
        );
    }
}
