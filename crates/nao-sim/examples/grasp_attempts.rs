//! Per grasp attempt, where the hand closes relative to the cube (issue 12, "hand is empty"):
//! replays trials of a `naopick experiment` run from its `trials.jsonl` as
//! `session_trial.rs` does (trial I from trial I−1's recorded end temperatures) and prints one
//! line per attempt that reached the bow:
//! - `fp`: where fine positioning left the robot: the cube's centre in the Nao frame minus p_o
//!   (mm) and the cube's yaw relative to the robot's heading (deg, folded to [−45°, 45°));
//! - `bow`: how far the bow moved the cube (mm, in the floor plane);
//! - `servo`: the steps and the final ‖e‖ (px) of the IBVS run, the commanded thumb position
//!   (the right sole's x, y, mm) and L̂⁻¹ as estimated;
//! - `close`: at the close command, the cube's centre in `r_gripper` (mm), its yaw relative to
//!   the fingers' direction on the floor (deg, folded), the hand's z·up, how far the grasp moved
//!   the cube before the close (mm);
//! - `grip`: 1 s after the close, the contacts (wrist/thumb, fingers, a fixed body) and the
//!   fingers' squeeze; `held`: held when the sit-up ended; the hottest motor at the close;
//! - `hand low`: the lowest point of the open finger and thumb boxes over the moves before the
//!   approach (room z, mm) and the thumb's height above it then; `servo end`: the thumb's height
//!   and the lowest point's depth below it as the servo ends; `approach low`: the lowest point
//!   over the approach and the close.
//!
//! `grasp_attempts <trials.jsonl> <params.toml> <sim.toml> TRIAL...`
//!
//! Measured (session 19, main 400a041, /tmp/lead19/exp{7171,8080,6061,4242}: the 20 trials ending
//! "hand is empty" or "false positive" and 18 successful ones, 79 attempts; every replay reproduced
//! its recorded outcome): the servo converges in every attempt (6-12 steps, ‖e‖ 0.6-5.0 px); fine
//! positioning leaves the cube 4-49 mm short of p_o; the bow moves it ≤ 2 mm (76 of 79); the hand
//! first touches the cube during the exploration moves in 72 of 79 attempts (5 more in the servo)
//! and drags it 2-87 mm before the close. What separates holds from misses is where the drag leaves
//! the cube across the hand: its centre's y in `r_gripper` at the close, median −0.5 mm in the 16
//! first attempts that held, +9.5 mm in the 12 that caught it (6.5-11.4 N) and lost it 0.4-3.6 s
//! later as it slid out along +y, +14.5 mm in the 10 that never caught it; with it the drag (17.5 /
//! 25.5 / 30 mm) and the hand's z·up (0.42 / 0.35 / 0.32). Not separating: the servo's steps or
//! error, the cube's yaw (to the robot or to the fingers), the hottest motor (38-68 °C in every
//! class), and, among first attempts, the fine positioning's shortfall (−14 / −16.5 /
//! −13.5 mm). Retries stop 7 mm nearer (median −22 against −15 mm) and drag the cube further
//! (median 36 mm in the retries that miss). Tried, not kept: `[fine] target` 17 mm further out (the
//! cube at p_o by the truth), seeds 1-20 single trials: 14/20 against 17/20.
//!
//! Session 20 (`grasp.descent`, the motion plane raised; /tmp/hover_runs, seed 4242's trials 1 2 3 4
//! 7 41 42 46): on main's 75 mm plane the hand first touches the cube in the exploration moves in
//! all 17 attempts (drag there median 10 mm, then 19 mm in the servo). Plane 85 mm + descent 10 mm:
//! the exploration still touches it in 12 of 14 (drag there 0 mm median, servo 22 mm), the hand's
//! lowest point 36-60 mm up, 23-46 mm below the thumb. Plane 100 mm + descent 25 mm: the
//! exploration leaves the cube alone (0 of 19 first touches), but the servo drags it (median
//! 27 mm): the raised hand hangs 34-66 mm below its thumb (z·up at the close median 0.10, main
//! 0.3), and 2 of 19 attempts hold (main 4 of 17).
mod common;

use nalgebra::{Point3, Vector3};
use nao_control::{ControlParams, PickUp, StateKind, Transition};
use nao_sim::dynamic::motion::P_O;
use nao_sim::trial::{run_trial_in, world_of, Observer};
use nao_sim::world::{SimParams, World};

/// An angle folded to [−45°, 45°) (a cube looks the same every quarter turn), deg.
fn fold(a: f64) -> f64 {
    let q = std::f64::consts::FRAC_PI_2;
    (a + q / 2.0).rem_euclid(q).to_degrees() - 45.0
}

/// The yaw of a frame's x axis on the floor, rad.
fn yaw_of(r: &nalgebra::UnitQuaternion<f64>) -> f64 {
    let x = r * Vector3::x();
    x.y.atan2(x.x)
}

#[derive(Default)]
struct Attempt {
    n: u32,
    fp: Option<(f64, f64, f64)>,
    bow_start: Option<Vector3<f64>>,
    bow_moved: f64,
    grasp_start: Option<Vector3<f64>>,
    servo: Option<(u32, f64, [f64; 2])>,
    close: Option<String>,
    close_t: f64,
    grip: String,
    /// the cube's travel since the grasp began at each change of the grasp's step, mm
    phases: Vec<(String, f64)>,
    /// the first links that touched the cube after the grasp began, with the step
    touched: Option<String>,
    /// after the close: each change of the truth's held cube (time after the close, state,
    /// the cube's centre in `r_gripper` and the fingers' squeeze then)
    held_log: Vec<String>,
    was_held: bool,
    held: Option<bool>,
    end: String,
    /// the hand's heights over the moves before the approach (Start, Explore, Servo, Level,
    /// Lift): the lowest point of the open finger and thumb boxes (room z, m), and at that
    /// cycle the thumb (the controller's `grasp.thumb_in_hand`) minus it
    low: Option<(f64, f64)>,
    /// at the end of the servo: the thumb's height and the thumb minus the lowest hand point, m
    servo_end: Option<(f64, f64)>,
    /// the lowest hand point over the approach (room z, m)
    approach_low: Option<f64>,
}

#[derive(Default)]
struct Trace {
    attempts: Vec<Attempt>,
    cur: Attempt,
    l_inv: String,
    seen: usize,
    thumb_in_hand: [f64; 3],
}

/// The grasp's step, by name.
fn step_name(m: &PickUp) -> String {
    match m.current() {
        nao_control::machine::State::Grasp(g) => match g.phase() {
            nao_control::machine::GraspPhase::Target { .. } => "Target".into(),
            nao_control::machine::GraspPhase::Servoing { step, .. } => {
                let d = format!("{step:?}");
                d.split([' ', '{', '(']).next().unwrap_or("").to_string()
            }
        },
        _ => m.state().name().to_string(),
    }
}

impl Trace {
    fn flush(&mut self, end: String) {
        if self.cur.fp.is_some() || self.cur.close.is_some() {
            let mut a = std::mem::take(&mut self.cur);
            a.end = end;
            self.attempts.push(a);
        }
    }
}

impl Trace {
    /// The close: where the cube is in the hand.
    fn close(&mut self, w: &World, cube: Vector3<f64>) {
        let hand = w.frame_in_room("r_gripper").unwrap_or_else(nalgebra::Isometry3::identity);
        let in_hand = (hand.inverse() * Point3::from(cube)).coords * 1e3;
        let cy = w.cube_pose(0).map(|p| yaw_of(&p.rotation)).unwrap_or_default();
        let up = (hand.rotation * Vector3::z()).z;
        let moved = self.cur.grasp_start.map_or(f64::NAN, |s| (cube - s).xy().norm() * 1e3);
        self.cur.close = Some(format!(
            "({:4.0}, {:4.0}, {:4.0}) mm yaw {:5.1}° z·up {:.2} moved {:3.0} mm {:.0} °C",
            in_hand.x,
            in_hand.y,
            in_hand.z,
            fold(cy - yaw_of(&hand.rotation)),
            up,
            moved,
            w.temperatures().max()
        ));
        self.cur.close_t = w.time();
    }
}

/// The thumb's height (the controller's thumb point in `r_gripper`) and the lowest corner of the
/// right hand's finger and thumb boxes (room z, m).
fn hand_heights(w: &World, thumb_in_hand: [f64; 3]) -> Option<(f64, f64)> {
    use nao_sim::dynamic::hand::{hand_boxes, FINGERS_LINK, THUMB_LINK};
    let links = w.links_in_room();
    let pose = |name: &str| w.model.link(name).ok().and_then(|l| links.get(l).copied());
    let thumb = (pose("r_gripper")? * Point3::from(Vector3::from(thumb_in_hand))).z;
    let mut low = f64::INFINITY;
    for link in [FINGERS_LINK, THUMB_LINK] {
        let room_from_link = pose(link)?;
        for b in hand_boxes(link)? {
            for i in 0..8 {
                let sign = |k: usize| if i >> k & 1 == 1 { 1.0 } else { -1.0 };
                let c = Point3::new(sign(0) * b.half.x, sign(1) * b.half.y, sign(2) * b.half.z);
                low = low.min((room_from_link * (b.link_from_box * c)).z);
            }
        }
    }
    Some((thumb, low))
}

impl Observer for Trace {
    fn cycle(&mut self, w: &World, m: &PickUp, t: Option<&Transition>) {
        let cube = w.cube_position(0).unwrap_or_default();
        if m.state() == StateKind::Grasp {
            if let Some(s) = m.servo() {
                self.cur.servo = Some((s.steps, s.last_error, s.position));
            }
            let name = step_name(m);
            if let Some((thumb, low)) = hand_heights(w, self.thumb_in_hand) {
                match name.as_str() {
                    "Start" | "Explore" | "Servo" | "Level" | "Lift" => {
                        if self.cur.low.is_none_or(|(l, _)| low < l) {
                            self.cur.low = Some((low, thumb - low));
                        }
                        if name == "Servo" {
                            self.cur.servo_end = Some((thumb, thumb - low));
                        }
                    }
                    "Approach" | "Close" => {
                        self.cur.approach_low = Some(self.cur.approach_low.map_or(low, |l: f64| l.min(low)));
                    }
                    _ => {}
                }
            }
            if self.cur.phases.last().map(|p| &p.0) != Some(&name) {
                let moved = self.cur.grasp_start.map_or(f64::NAN, |s| (cube - s).xy().norm() * 1e3);
                self.cur.phases.push((name.clone(), moved));
                if name == "Raise" {
                    // the hand has just been told to close
                    self.close(w, cube);
                }
            }
            let events = w.events();
            for e in &events[self.seen.min(events.len())..] {
                if let nao_sim::world::SimEvent::Contact { cube: 0, links, .. } = e {
                    if self.cur.touched.is_none() && !links.is_empty() {
                        self.cur.touched = Some(format!("{name}:{}", links.join("+")));
                    }
                }
            }
        }
        self.seen = w.events().len();
        if let Some(e) = m.events().iter().find_map(|e| match e {
            nao_control::Event::InteractionInverse { l_inv, estimated, .. } => Some((*l_inv, *estimated)),
            _ => None,
        }) {
            let (l, est) = e;
            self.l_inv = format!(
                "[{:.4} {:.4}; {:.4} {:.4}]{}",
                l[0][0] * 1e3,
                l[0][1] * 1e3,
                l[1][0] * 1e3,
                l[1][1] * 1e3,
                if est { "" } else { " (file)" }
            );
        }
        if self.cur.close.is_some() && self.cur.grip.is_empty() && w.time() - self.cur.close_t >= 1.0 {
            let g = w.cube_grip(0).unwrap_or_default();
            let in_hand = w
                .frame_in_room("r_gripper")
                .map(|h| (h.inverse() * Point3::from(cube)).coords * 1e3)
                .unwrap_or_default();
            self.cur.grip = format!(
                "w{} f{} s{} {:.1} N at ({:.0}, {:.0}, {:.0})",
                u8::from(g.wrist),
                u8::from(g.fingers),
                u8::from(g.supported),
                g.squeeze,
                in_hand.x,
                in_hand.y,
                in_hand.z
            );
        }
        if self.cur.close.is_some() {
            let now = w.held_cube() == Some(0);
            if now != self.cur.was_held {
                self.cur.was_held = now;
                let in_hand = w
                    .frame_in_room("r_gripper")
                    .map(|h| (h.inverse() * Point3::from(cube)).coords * 1e3)
                    .unwrap_or_default();
                let g = w.cube_grip(0).unwrap_or_default();
                self.cur.held_log.push(format!(
                    "{}@{:.2}s {}/{} ({:.0},{:.0},{:.0}) {:.1}N s{}",
                    if now { "held" } else { "lost" },
                    w.time() - self.cur.close_t,
                    m.state().name(),
                    step_name(m),
                    in_hand.x,
                    in_hand.y,
                    in_hand.z,
                    g.squeeze,
                    u8::from(g.supported)
                ));
            }
        }
        let Some(t) = t else { return };
        match (t.from, t.to) {
            (_, StateKind::BowDown) => {
                let [x, y, th] = w.robot_pose();
                let d = cube.xy() - nalgebra::Vector2::new(x, y);
                let (c, s) = (th.cos(), th.sin());
                let nao = nalgebra::Vector2::new(c * d.x + s * d.y, -s * d.x + c * d.y);
                let cy = w.cube_pose(0).map(|p| yaw_of(&p.rotation)).unwrap_or_default();
                self.cur.n = t.attempt;
                self.cur.fp = Some(((nao.x - P_O[0]) * 1e3, (nao.y - P_O[1]) * 1e3, fold(cy - th)));
                self.cur.bow_start = Some(cube);
            }
            (StateKind::BowDown, StateKind::Grasp) => {
                self.cur.bow_moved = self.cur.bow_start.map_or(f64::NAN, |s| (cube - s).xy().norm() * 1e3);
                self.cur.grasp_start = Some(cube);
            }
            (StateKind::Grasp, StateKind::SitUp) if self.cur.close.is_none() => self.close(w, cube),
            (StateKind::Grasp, StateKind::SitUp) => {}
            (StateKind::SitUp, to) => {
                self.cur.held = Some(w.held_cube() == Some(0));
                self.flush(format!("{to:?}"));
            }
            (StateKind::Grasp, to) | (StateKind::BowDown, to) => self.flush(format!("{to:?} (no close)")),
            _ => {}
        }
    }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 5 {
        eprintln!("grasp_attempts <trials.jsonl> <params.toml> <sim.toml> TRIAL...");
        std::process::exit(2);
    }
    let params = ControlParams::load(std::path::Path::new(&a[2])).expect("control parameters");
    let sim = SimParams::load(std::path::Path::new(&a[3])).expect("simulator parameters");
    let records = common::replay::read_trials(&a[1]);
    for trial in a[4..].iter().filter_map(|s| s.parse::<usize>().ok()) {
        let Some((this, experiment, setup)) = common::replay::session_setup(&records, trial) else {
            continue;
        };
        let mut w = world_of(&setup, &sim).expect("world");
        let mut tr =
            Trace { seen: w.events().len(), thumb_in_hand: params.grasp.thumb_in_hand, ..Trace::default() };
        let r = run_trial_in(&mut w, &params, Some(&mut tr), setup.time_limit);
        tr.flush("end".into());
        println!(
            "== {experiment} trial {trial}: {} attempts {} {:?} (recorded {} {} {}) L̂⁻¹ {}",
            r.success,
            r.attempts,
            r.failure_reason.map(|f| f.name()),
            this["success"],
            this["attempts"],
            this["failure_reason"],
            tr.l_inv
        );
        for at in &tr.attempts {
            let (fx, fy, fyaw) = at.fp.unwrap_or((f64::NAN, f64::NAN, f64::NAN));
            let (st, err, pos) = at.servo.unwrap_or((0, f64::NAN, [f64::NAN; 2]));
            println!(
                "{experiment} {trial} a{} fp ({fx:4.0}, {fy:4.0}) mm yaw {fyaw:5.1}° | bow {:3.0} mm | servo {st:2} steps e {err:5.1} px at ({:.0}, {:.0}) | close {} | grip {} | held {:?} -> {} | hand low {} | servo end {} | approach low {} | travel {} | first touch {} | {}",
                at.n,
                at.bow_moved,
                pos[0] * 1e3,
                pos[1] * 1e3,
                at.close.as_deref().unwrap_or("-"),
                at.grip,
                at.held,
                at.end,
                at.low.map_or("-".into(), |(l, d)| format!("{:.0} mm (thumb +{:.0})", l * 1e3, d * 1e3)),
                at.servo_end
                    .map_or("-".into(), |(t, d)| format!("thumb {:.0} mm, lowest {:.0} below", t * 1e3, d * 1e3)),
                at.approach_low.map_or("-".into(), |l| format!("{:.0} mm", l * 1e3)),
                at.phases.iter().map(|(n, d)| format!("{n} {d:.0}")).collect::<Vec<_>>().join(", "),
                at.touched.as_deref().unwrap_or("-"),
                at.held_log.join(" ")
            );
        }
    }
}
