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
//! One `SUMMARY` line per trial: result, the cube's moves (`state:links:distance`) and the bow
//! starts' true cube minus p_o.
use nalgebra::Vector3;
use nao_control::machine::State;
use nao_control::robot::Robot;
use nao_control::{ControlParams, PickUp, StateKind, Transition};
use nao_sim::trial::{run_trial_in, world_of, Observer, RobotKind, TrialSetup};
use nao_sim::world::{PhysicsMode, SimEvent, SimParams, World};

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
    let (wd, ht) = (cam.width as i64, cam.height as i64);
    let mut put = |x: i64, y: i64, c: [u8; 3]| {
        if (0..wd).contains(&x) && (0..ht).contains(&y) {
            let i = 3 * (y * wd + x) as usize;
            rgb[i..i + 3].copy_from_slice(&c);
        }
    };
    if let Some(b) = m.last_blob() {
        let (x0, y0) = (b.bbox.x as i64, b.bbox.y as i64);
        let (x1, y1) = (x0 + b.bbox.w as i64 - 1, y0 + b.bbox.h as i64 - 1);
        for x in x0..=x1 {
            put(x, y0, [255; 3]);
            put(x, y1, [255; 3]);
        }
        for y in y0..=y1 {
            put(x0, y, [255; 3]);
            put(x1, y, [255; 3]);
        }
    }
    if let Some(px) = cube_px {
        for d in -3..=3 {
            put(px.x as i64 + d, px.y as i64, [255, 0, 0]);
            put(px.x as i64, px.y as i64 + d, [255, 0, 0]);
        }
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
    let mut physics = PhysicsMode::Dynamic;
    let mut params = ControlParams::default();
    let mut seeds = Vec::new();
    let mut looks = false;
    let mut frames = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--physics" => {
                physics = match args.next().as_deref() {
                    Some("kinematic") => PhysicsMode::Kinematic,
                    _ => PhysicsMode::Dynamic,
                }
            }
            "--params" => {
                let p = args.next().expect("--params FILE");
                params = ControlParams::load(std::path::Path::new(&p)).expect("control parameters");
            }
            "--looks" => looks = true,
            "--frames" => {
                let d = std::path::PathBuf::from(args.next().expect("--frames DIR"));
                std::fs::create_dir_all(&d).expect("frames directory");
                frames = Some(d);
            }
            s => seeds.push(s.parse::<u64>().expect("a seed")),
        }
    }
    if seeds.is_empty() {
        seeds.push(1);
    }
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
