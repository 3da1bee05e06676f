//! Each controller task run `N` times on representative inputs from a simulated trial, for
//! instruction counting under callgrind (`scripts/instructions.sh`, which counts only inside
//! the `measure_*` functions and divides by `N`).
//!
//! `task_cost [--dump DIR] [setup seed]` (default: trial 47 of the seed-2012 experiment, a
//! first-attempt pick-up); `TASK_COST_N` overrides `N` (the script's `--cache` run uses 1 and
//! 2). `--dump DIR` writes the Specify frame, its blob's box, the Walk frame and the Search
//! frame for `crates/nao-vision/count32` (the 32-bit count on the same frames).
//!
//! `task_cost --report FILE`: no trial; reads the counts the script measured (FILE, in the
//! format of `assets/instructions.txt`), prints them with the derived figures
//! ([`nao_control::budget::Counts`]) and the Geode utilisation as the last line, and exits
//! with 1 when a count drifted from the committed one by more than the budgets' margin, or
//! when a 32-bit count exceeds the conversion's factor. The trial runs under the executive's
//! timing (frames at the 15 Hz instants, the IBVS every 300 ms) and keeps: the last Search
//! frame (the cube in view: the blob search's worst case seen), the first Specify frame, the
//! 20th Walk frame (tracking), the first Check frame with its hand region, the machine and its
//! inputs at the 10th step with a frame in every state (the state machine, on the laws task's
//! outputs) and at its first IBVS release (the IBVS step), and the machine with the 20th Walk
//! frame's vision and sensed state (the laws task). Then every task runs `N` times on them;
//! the first search (`blob_first`)
//! runs once on each of `N` fresh labellers (no luma windows yet).

use nao_control::executive::{pickup_schedule, Clock, IBVS_TICKS, TASKS, TICKS_PER_FRAME};
use nao_control::machine::{apply_command, CycleInputs, FrameInfo, Vision, VisionRequest};
use nao_control::robot::{CameraId, Robot, SensedState};
use nao_control::scheduler::Executive;
use nao_control::{ControlParams, PickUp, StateKind};
use nao_geom::camera::BOTTOM_CAMERA_V33;
use nao_sim::trial::{trial_seed, world_of, RobotKind, TrialSetup};
use nao_sim::world::SimParams;
use nao_vision::frame::YUYV_BYTES;
use nao_vision::histogram::BINS;
use nao_vision::YuyvFrame;
use nao_vision::{
    find_saturated_blob, hand_check, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams,
};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};

mod report;

/// Runs of each task (default; `TASK_COST_N` overrides it).
const N_DEFAULT: usize = 20;

#[derive(Clone)]
struct Snap {
    machine: PickUp,
    inputs: CycleInputs,
}

#[inline(never)]
fn measure_track(tracker: &mut Tracker, frame: &[u8]) -> usize {
    let frame = YuyvFrame::new(frame).expect("frame");
    (0..n()).map(|_| tracker.track(black_box(&frame)).map_or(0, |b| b.area as usize)).sum()
}

#[inline(never)]
fn measure_blob(labeller: &mut Labeller, frame: &[u8], p: &ControlParams) -> usize {
    let frame = YuyvFrame::new(frame).expect("frame");
    let s = &p.search;
    (0..n())
        .map(|_| {
            find_saturated_blob(black_box(&frame), BBox::FULL, s.min_saturation, s.min_area, labeller)
                .ok()
                .flatten()
                .map_or(0, |b| b.area as usize)
        })
        .sum()
}

/// The first search of a threshold: each labeller is fresh, so each run builds the windows.
#[inline(never)]
fn measure_blob_first(labellers: &mut [Box<Labeller>], frame: &[u8], p: &ControlParams) -> usize {
    let frame = YuyvFrame::new(frame).expect("frame");
    let s = &p.search;
    labellers
        .iter_mut()
        .map(|l| {
            find_saturated_blob(black_box(&frame), BBox::FULL, s.min_saturation, s.min_area, l)
                .ok()
                .flatten()
                .map_or(0, |b| b.area as usize)
        })
        .sum()
}

#[inline(never)]
fn measure_hand_check(labeller: &mut Labeller, frame: &[u8], region: BBox, p: &ControlParams) -> usize {
    let frame = YuyvFrame::new(frame).expect("frame");
    let h = &p.hand_check;
    (0..n())
        .map(|_| {
            hand_check(black_box(&frame), region, h.min_saturation, h.min_area, labeller)
                .map_or(0, |c| c.held as usize)
        })
        .sum()
}

#[inline(never)]
fn measure_specify(tracker: &mut Tracker, labeller: &mut Labeller, frame: &[u8], p: &ControlParams) -> usize {
    let frame = YuyvFrame::new(frame).expect("frame");
    let s = &p.search;
    let mut ok = 0;
    for _ in 0..n() {
        if let Ok(Some(b)) =
            find_saturated_blob(black_box(&frame), BBox::FULL, s.min_saturation, s.min_area, labeller)
        {
            ok += tracker.specify(&frame, b.bbox, Mode::Separable).is_ok() as usize;
        }
    }
    ok
}

/// The laws task as the executive runs it ([`PickUp::run_laws`]) on a Walk frame's vision.
#[inline(never)]
fn measure_laws(machine: &PickUp, vision: &Vision, sensed: &SensedState) -> f64 {
    (0..n())
        .filter_map(|_| black_box(machine).run_laws(black_box(vision), black_box(sensed)))
        .map(|l| l.head.0 + l.walk.0)
        .sum()
}

fn steps(snaps: &mut [Snap]) -> usize {
    snaps.iter_mut().map(|s| black_box(s.machine.step(black_box(&s.inputs))).commands.len()).sum()
}

#[inline(never)]
fn measure_ibvs(snaps: &mut [Snap]) -> usize {
    steps(snaps) + black_box(7)
}

// distinct bodies (the tag), so that the linker does not fold them into one function
macro_rules! measure_state {
    ($($f:ident $tag:literal),*) => {$(
        #[inline(never)]
        fn $f(snaps: &mut [Snap]) -> usize {
            steps(snaps) + black_box($tag)
        }
    )*};
}
measure_state!(
    measure_machine_search 1,
    measure_machine_specify 2,
    measure_machine_walk 3,
    measure_machine_fineposition 4,
    measure_machine_grasp 5,
    measure_machine_check 6
);

#[inline(never)]
fn measure_executive(ex: &mut Executive<TASKS>) -> u64 {
    (0..n()).map(|_| ex.tick(|i| black_box(i as u64 * 1000))).sum()
}

#[inline(never)]
fn measure_camera(from: &[u8], to: &mut [u8]) -> u8 {
    for _ in 0..n() {
        to.copy_from_slice(black_box(from));
    }
    to[YUYV_BYTES / 2]
}

/// Runs of each task, set once at the start (a load, so that the counted code stays the task's).
static RUNS: AtomicUsize = AtomicUsize::new(N_DEFAULT);

#[inline(always)]
fn n() -> usize {
    RUNS.load(Ordering::Relaxed)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned();
    if let Some(file) = flag("--report") {
        std::process::exit(report::report(std::path::Path::new(&file)));
    }
    let runs = std::env::var("TASK_COST_N").ok().and_then(|s| s.parse().ok()).filter(|&n| n > 0);
    RUNS.store(runs.unwrap_or(N_DEFAULT), Ordering::Relaxed);
    let dump = flag("--dump");
    let seed = args
        .iter()
        .filter(|a| !a.starts_with("--") && Some(*a) != dump.as_ref())
        .find_map(|s| s.parse().ok())
        .unwrap_or(trial_seed(2012, 47));
    let params = ControlParams::load(std::path::Path::new("assets/params_sim.toml")).unwrap_or_default();
    let setup = TrialSetup::random(seed, RobotKind::Nominal);
    let mut world = world_of(&setup, &SimParams::kinematic()).expect("valid set-up");
    world.params.camera.render_frames = false;
    let mut hue = [0.0f32; BINS];
    hue[0] = 1.0;
    let placeholder =
        ObjectModel::from_counts(hue, hue, [[1.0; BINS]; BINS], Mode::Separable).expect("model");
    let mut tracker = Box::new(Tracker::new(placeholder, TrackerParams::default()));
    let mut labeller = Box::new(Labeller::new());
    let mut machine = PickUp::new(params, BOTTOM_CAMERA_V33, Mode::Separable, world.time());
    let (mut search_frame, mut walk_frame, mut hand, mut specify_frame) = (None, None, None, None);
    let mut laws = None;
    let mut ibvs_snap = None;
    let mut state_snaps: Vec<(StateKind, u32, Snap)> = Vec::new();
    let step_us = (world.params.timing.dt * 1e6).round() as u64;
    let mut done = 0u64;
    let mut walk_frames = 0;
    for k in 0u64..400 * 30 {
        while done < Clock::nearest_step(k, step_us) {
            world.step(world.params.timing.dt);
            done += 1;
        }
        if machine.finished() {
            break;
        }
        let frame_tick = Clock::released(k, TICKS_PER_FRAME, 0);
        let ibvs = Clock::released(k, IBVS_TICKS, 0) && machine.servoing();
        if !frame_tick && !ibvs {
            continue;
        }
        let (time, sensed) = (world.time(), world.sensed());
        let state = machine.state();
        let (frame, vision) = if frame_tick {
            world.render_bottom();
            let bytes = world.frame().to_vec();
            let f = world.camera_frame(CameraId::Bottom).expect("a frame");
            let info = FrameInfo { timestamp: f.timestamp, sequence: f.sequence };
            let request = machine.vision_request(time, &sensed, Some(&info));
            match request {
                VisionRequest::SaturatedBlob => search_frame = Some(bytes),
                VisionRequest::Specify if specify_frame.is_none() => specify_frame = Some(bytes),
                VisionRequest::Track if state == StateKind::Walk => {
                    walk_frames += 1;
                    if walk_frames == 20 {
                        walk_frame = Some(bytes);
                    }
                }
                VisionRequest::HandCheck(region) if hand.is_none() => hand = Some((bytes, region)),
                _ => {}
            }
            (Some(info), machine.run_vision(request, &f.image, &mut tracker, &mut labeller))
        } else {
            (None, Vision::None)
        };
        let laws_out = machine.run_laws(&vision, &sensed);
        let inputs = CycleInputs { time, sensed, frame, vision, ibvs, laws: laws_out };
        if ibvs && ibvs_snap.is_none() {
            ibvs_snap = Some(Snap { machine: machine.clone(), inputs });
        }
        if vision != Vision::None {
            match state_snaps.iter_mut().find(|(s, _, _)| *s == state) {
                Some((_, n, snap)) if *n < 10 => {
                    *n += 1;
                    *snap = Snap { machine: machine.clone(), inputs };
                }
                Some(_) => {}
                None => state_snaps.push((state, 1, Snap { machine: machine.clone(), inputs })),
            }
        }
        if let (StateKind::Walk, Some(_), 20) = (state, laws_out, walk_frames) {
            laws = Some((machine.clone(), vision, sensed));
        }
        let out = machine.step(&inputs);
        out.commands.iter().for_each(|c| apply_command(&mut world, c));
    }
    println!("trial seed {seed}: ended in {:?} after {:.1} s; N = {}", machine.state(), world.time(), n());
    if let Some(dir) = &dump {
        dump_frames(std::path::Path::new(dir), &specify_frame, &walk_frame, &search_frame, &params);
    }
    // fresh labellers for the first search, built before counting starts
    let mut fresh: Vec<Box<Labeller>> = (0..n()).map(|_| Box::new(Labeller::new())).collect();
    let mut sink = 0usize;
    if let Some(f) = &walk_frame {
        sink += measure_track(&mut tracker, f);
    }
    if let Some(f) = &search_frame {
        sink += measure_blob(&mut labeller, f, &params);
        sink += measure_blob_first(&mut fresh, f, &params);
    }
    if let Some((f, region)) = &hand {
        sink += measure_hand_check(&mut labeller, f, *region, &params);
    }
    if let Some(f) = &specify_frame {
        sink += measure_specify(&mut tracker, &mut labeller, f, &params);
    }
    if let Some((m, v, s)) = &laws {
        black_box(measure_laws(m, v, s));
    }
    if let Some(s) = &ibvs_snap {
        sink += measure_ibvs(&mut vec![s.clone(); n()]);
    }
    for (state, _, snap) in &state_snaps {
        let mut v = vec![snap.clone(); n()];
        sink += match state {
            StateKind::Search => measure_machine_search(&mut v),
            StateKind::Specify => measure_machine_specify(&mut v),
            StateKind::Walk => measure_machine_walk(&mut v),
            StateKind::FinePosition => measure_machine_fineposition(&mut v),
            StateKind::Grasp => measure_machine_grasp(&mut v),
            StateKind::Check => measure_machine_check(&mut v),
            _ => 0,
        };
    }
    let mut ex = Executive::new(pickup_schedule(1).expect("feasible"));
    black_box(measure_executive(&mut ex));
    let mut to = vec![0u8; YUYV_BYTES];
    black_box(measure_camera(world.frame(), &mut to));
    black_box(sink);
}

/// The frames of `crates/nao-vision/count32`: `specify.yuyv` and `box` (the Specify blob's
/// `x y w h`, the model's patch), `walk.yuyv` (tracked), `search.yuyv` (searched).
fn dump_frames(
    dir: &std::path::Path,
    specify: &Option<Vec<u8>>,
    walk: &Option<Vec<u8>>,
    search: &Option<Vec<u8>>,
    p: &ControlParams,
) {
    let (Some(specify), Some(walk), Some(search)) = (specify, walk, search) else {
        eprintln!("--dump: the trial lacked a Specify, Walk or Search frame");
        return;
    };
    let frame = YuyvFrame::new(specify).expect("frame");
    let mut labeller = Box::new(Labeller::new());
    let s = &p.search;
    let Ok(Some(b)) = find_saturated_blob(&frame, BBox::FULL, s.min_saturation, s.min_area, &mut labeller)
    else {
        eprintln!("--dump: no blob in the Specify frame");
        return;
    };
    let write = |name: &str, bytes: &[u8]| std::fs::write(dir.join(name), bytes).expect("--dump: write");
    write("specify.yuyv", specify);
    write("walk.yuyv", walk);
    write("search.yuyv", search);
    write("box", format!("{} {} {} {}", b.bbox.x, b.bbox.y, b.bbox.w, b.bbox.h).as_bytes());
}
