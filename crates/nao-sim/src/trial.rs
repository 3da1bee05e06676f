//! Trials and experiments: the pick-up state machine of nao-control, under its fixed-period
//! executive, driving the simulated world through the `Robot` trait, with results in the
//! form of Tables 5.1–5.4.

use crate::world::{colour_rgb, Cube, SimEvent, SimParams, Temperatures, World, WorldError};
use nalgebra::Vector3;
use nao_control::executive::{Clock, Controller, CostModel, Latency, TICKS_PER_FRAME};
use nao_control::machine::{apply_command, Commands};
use nao_control::{ControlError, ControlParams, Event, PickUp, Transition};
use nao_geom::camera::BOTTOM_CAMERA_V33;
use nao_vision::histogram::BINS;
use nao_vision::{Labeller, Mode, ObjectModel, Tracker, TrackerParams};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

mod names;

pub use names::{Failure, RobotKind, UnknownName};
/// The set-up of one trial.
#[derive(Clone, Debug)]
pub struct TrialSetup {
    /// Seed of everything random in the trial.
    pub seed: u64,
    /// Which robot.
    pub robot: RobotKind,
    /// The Nao frame in the room (x, y, θ).
    pub robot_pose: [f64; 3],
    /// The cube's centre (x, y) and colour name.
    pub cube: (f64, f64, String),
    /// The cube's yaw, rad (None: the simulator's `cubes.setup_yaw`).
    pub cube_yaw: Option<f64>,
    /// Simulated-time limit, s ([`TrialSetup::random`]: 900 s, room for three attempts of a
    /// robot that waits for its joints to cool before each bow, `machine.max_bow_temperature`;
    /// a trial without those waits takes at most ~190 s).
    pub time_limit: f64,
    /// The seed the robot is drawn from ([`crate::world::variation`]): `seed` for a trial on
    /// its own, the session's first trial's seed for the trials of one session of §5.7's
    /// protocol ([`crate::protocol`]), which share one robot.
    pub robot_seed: u64,
    /// The joints' temperatures at the start (None: the simulator's start temperature,
    /// `hazards.start_temperature` / `dynamic.thermal.start_temperature`): the previous
    /// trial's end within a session, cooled over `rest_before_s` by the world.
    pub start_temperatures: Option<Temperatures>,
    /// The rest the joints had since `start_temperatures`, s: [`world_of`] cools them over
    /// it ([`Temperatures::cooled`]).
    pub rest_before_s: f64,
    /// (session, index in it) when the trial is one of an experiment's sessions
    /// ([`crate::protocol::Protocol::setup`]); None for a trial on its own.
    pub session: Option<(usize, usize)>,
}

impl TrialSetup {
    /// A random set-up from a seed (§5.7): the robot near the room centre with a random
    /// heading, one blue cube ≥ 0.30 m from the border and ≥ 0.25 m from the robot, at a random
    /// orientation (uniform over the cube's quarter turn, §5.7 "random position").
    // the heading's range is kept at ±3.14159 so that seeded set-ups stay those published
    #[allow(clippy::approx_constant)]
    pub fn random(seed: u64, robot: RobotKind) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xC0FFEE);
        let robot_pose: [f64; 3] =
            [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2), rng.random_range(-3.14159..3.14159)];
        let cube = loop {
            let (x, y): (f64, f64) = (rng.random_range(-0.7..0.7), rng.random_range(-0.7..0.7));
            if (x - robot_pose[0]).hypot(y - robot_pose[1]) > 0.25 {
                break (x, y, "blue".to_string());
            }
        };
        let cube_yaw = Some(rng.random_range(0.0..std::f64::consts::FRAC_PI_2));
        Self {
            seed,
            robot,
            robot_pose,
            cube,
            cube_yaw,
            time_limit: 900.0,
            robot_seed: seed,
            start_temperatures: None,
            rest_before_s: 0.0,
            session: None,
        }
    }
}

/// The outcome of one trial.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrialResult {
    /// The cube really is in the hand and the robot said Done.
    pub success: bool,
    /// Grasp attempts made.
    pub attempts: u32,
    /// Why it failed, or None.
    pub failure_reason: Option<Failure>,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Every state transition, for logs.
    pub transitions: Vec<Transition>,
    /// What the simulator observed (contacts, grasp checks, falls), for logs.
    pub events: Vec<SimEvent>,
    /// Every control error the machine reported, with its robot time (s), for logs. What the
    /// machine did about each is documented on [`ControlError`].
    pub control_errors: Vec<(f64, ControlError)>,
    /// Executive ticks run (1/30 s each).
    pub ticks: u64,
    /// Camera frames the vision task processed.
    pub frames: u64,
    /// Task runs that cost more than their declared budget.
    pub overruns: u64,
    /// Task runs dropped because their tick had run out of cycles (degraded mode).
    pub dropped: u64,
    /// When the first grasp started: the angle between the controller's estimated floor (its
    /// desired plane with o = 0, §3.2) and the true floor, degrees (the thesis measured
    /// 4.4° ± 1.9°, Table 3.1). None if no grasp started.
    pub plane_error_deg: Option<f64>,
    /// When the first grasp started: the distance between the controller's virtual thumb
    /// (the thumb tip projected on its floor, eq. 3.4–3.9) and the true thumb tip projected
    /// on the true floor, mm. None if no grasp started.
    pub thumb_error_mm: Option<f64>,
    /// The joints' temperatures when the trial started (None: not recorded, e.g. a trial
    /// that could not run).
    pub start_temperatures: Option<Temperatures>,
    /// The joints' temperatures when the trial ended: the next trial of the session starts
    /// from them ([`crate::protocol`]).
    pub end_temperatures: Option<Temperatures>,
    /// The first L̂⁻¹ the controller estimated from its exploration moves (eq. 2.29), in the
    /// thesis's convention (the torso's x, y, eq. 3.16–3.17; [`Event::InteractionInverse`]),
    /// (m/s) per px, row-major: the fingerprint of the bowed view's geometry, to compare with
    /// the thesis's [[−0.001291, 0.0004441], [−0.0003545, −0.0007072]] (§5.5). None when no
    /// estimate succeeded.
    pub interaction_inverse: Option<[[f64; 2]; 2]>,
}

impl TrialResult {
    /// The first fall: its time, s, and the controller's state then. The simulator's fall
    /// ([`SimEvent::Fell`], the truth) with the state the last transition before it entered
    /// (`Search`, the first state, before any); else the robot's own fall manager's, when the
    /// controller gave up for a fall that the truth does not count (a tilt past the threshold
    /// that did not end on the floor): the state it left. None when neither happened. Which
    /// phase the falls come in (the bow, the grasp, the stand-up) tells heat falls from others.
    pub fn first_fall(&self) -> Option<(f64, nao_control::StateKind)> {
        let truth = self.events.iter().find_map(|e| match e {
            SimEvent::Fell { t, .. } => Some(*t),
            _ => None,
        });
        if let Some(t) = truth {
            let state = self
                .transitions
                .iter()
                .take_while(|tr| tr.time < t)
                .last()
                .map_or(nao_control::StateKind::Search, |tr| tr.to);
            return Some((t, state));
        }
        let fell = nao_control::StateKind::Failed(nao_control::FailureReason::Fell);
        self.transitions.iter().find(|tr| tr.to == fell).map(|tr| (tr.time, tr.from))
    }
}

/// The errors of the controller's estimates at a grasp's start against the truth: (plane
/// angle in degrees, virtual-thumb distance in mm); see [`TrialResult::plane_error_deg`].
pub fn grasp_start_errors(
    world: &World,
    floor_normal_in_torso: [f64; 3],
    virtual_thumb_in_torso: [f64; 3],
) -> Option<(f64, f64)> {
    let room_from_torso = world.torso_in_room();
    let n_true = room_from_torso.rotation.inverse() * nalgebra::Vector3::z();
    let n_est = nalgebra::Vector3::from(floor_normal_in_torso);
    let cos = n_est.dot(&n_true) / n_est.norm();
    let plane = cos.abs().clamp(-1.0, 1.0).acos().to_degrees();
    let tip = world.frame_in_room("r_thumb_tip")?.translation.vector;
    let on_floor = nalgebra::Point3::new(tip.x, tip.y, 0.0);
    let true_in_torso = room_from_torso.inverse() * on_floor;
    let thumb = (true_in_torso.coords - nalgebra::Vector3::from(virtual_thumb_in_torso)).norm() * 1e3;
    (plane.is_finite() && thumb.is_finite()).then_some((plane, thumb))
}

/// The errors of the controller's estimates against the truth now ([`grasp_start_errors`]):
/// the floor (eq. 3.1–3.3, from the sensed right-leg frame, o = 0) and the virtual thumb
/// (eq. 3.4–3.9 with `thumb_in_hand`, the controller's thumb vector) computed from what the
/// robot senses, as the pick-up machine does when BowDown ends. None when the estimate fails.
pub fn estimate_errors(world: &World, thumb_in_hand: [f64; 3]) -> Option<(f64, f64)> {
    use nao_control::robot::Robot;
    let sensed = world.sensed();
    let floor = nao_geom::plane::desired_plane(&sensed.torso_from_right_leg, 0.0).ok()?;
    let [x, y, z] = thumb_in_hand;
    let thumb = nao_geom::frames::Point3::new(x, y, z);
    let o = nao_geom::thumb::virtual_thumb(&sensed.torso_from_hand, &thumb, &floor).ok()?;
    let n = floor.normal().inner;
    grasp_start_errors(world, [n.x, n.y, n.z], [o.x(), o.y(), o.z()])
}

/// [`estimate_errors`] of a robot that bows on its own: BowDown played to its end (within
/// 30 s), the moment a trial's first grasp starts.
pub fn bowed_estimate_errors(
    world: &mut World,
    thumb_in_hand: [f64; 3],
) -> Result<Option<(f64, f64)>, WorldError> {
    world.play_motion_until_done(nao_control::robot::Motion::BowDown, 30.0)?;
    Ok(estimate_errors(world, thumb_in_hand))
}

/// An observer of a running trial (e.g. an MCAP recorder).
pub trait Observer {
    /// Called after every control step, and at least once a camera period (2 ticks) while
    /// the machine does not step.
    fn cycle(&mut self, world: &World, machine: &PickUp, transition: Option<&Transition>);
}

/// The world of a set-up with the simulator's parameters: the one place a trial's world is
/// built (the CLI, the experiment and Python use it).
pub fn world_of(setup: &TrialSetup, sim: &SimParams) -> Result<World, WorldError> {
    let mut sim = sim.clone();
    if let Some(yaw) = setup.cube_yaw {
        sim.cubes.setup_yaw = yaw;
    }
    let cubes = std::slice::from_ref(&setup.cube);
    let mut world = scene(setup.seed, setup.robot_seed, setup.robot, setup.robot_pose, cubes, &sim)?;
    if let Some(t) = &setup.start_temperatures {
        world.set_temperatures(&t.cooled(setup.rest_before_s, &sim))?;
    }
    Ok(world)
}

/// A world of any scene in the room: the robot at `robot_pose`, the cubes `(x, y, colour
/// name)` (none, one or several; each on the floor, clear of the walls and of the robot's feet,
/// at the set-up's yaw). An unknown colour or a cube off the floor is an error.
pub fn world_of_scene(
    seed: u64,
    robot: RobotKind,
    robot_pose: [f64; 3],
    cubes: &[(f64, f64, String)],
    sim: &SimParams,
) -> Result<World, WorldError> {
    scene(seed, seed, robot, robot_pose, cubes, sim)
}

/// [`world_of_scene`] with the robot drawn from `robot_seed`.
fn scene(
    seed: u64,
    robot_seed: u64,
    robot: RobotKind,
    robot_pose: [f64; 3],
    cubes: &[(f64, f64, String)],
    sim: &SimParams,
) -> Result<World, WorldError> {
    let z = sim.cubes.size / 2.0;
    let mut placed = Vec::with_capacity(cubes.len());
    for (index, (x, y, colour)) in cubes.iter().enumerate() {
        let Some(rgb) = colour_rgb(colour) else {
            return Err(WorldError::Cube {
                index,
                x: *x,
                y: *y,
                why: "colour must be blue, red, green or yellow",
            });
        };
        placed.push(Cube { position: Vector3::new(*x, *y, z), yaw: sim.cubes.setup_yaw, colour: rgb });
    }
    World::with_robot_seed(seed, robot_seed, robot_pose, placed, sim.clone(), robot == RobotKind::Another)
}

/// Runs one trial to its end (or its time limit).
pub fn run_trial(
    setup: &TrialSetup,
    params: &ControlParams,
    sim: &SimParams,
    observer: Option<&mut dyn Observer>,
) -> Result<TrialResult, WorldError> {
    let mut world = world_of(setup, sim)?;
    Ok(run_trial_in(&mut world, params, observer, setup.time_limit))
}

/// How a trial's controller is timed: the delays of frames and commands, and the cost of
/// each task on the Geode (the measured one, or an injected one).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct TrialTiming {
    /// Frame and command delays.
    pub latency: Latency,
    /// The tasks' costs.
    pub costs: CostModel,
}

impl Default for TrialTiming {
    /// As on the robot: [`Latency::ROBOT`] and the measured costs.
    fn default() -> Self {
        Self { latency: Latency::ROBOT, costs: CostModel::MEASURED }
    }
}

/// Runs the pick-up machine on an existing world until it ends or `time_limit` (simulated
/// s), under its executive with the robot's delays ([`TrialTiming::default`]).
pub fn run_trial_in(
    world: &mut World,
    params: &ControlParams,
    observer: Option<&mut dyn Observer>,
    time_limit: f64,
) -> TrialResult {
    run_trial_timed(world, params, observer, time_limit, &TrialTiming::default())
}

/// [`run_trial_in`] with this timing. The loop is the executive's: for tick k (see
/// [`nao_control::executive`]) the world's physics is stepped, one `timing.dt` step at a time,
/// to the step nearest k/30 s ([`Clock::nearest_step`]), applying the commands of earlier ticks
/// at the step where they take effect; then the tick runs, its camera task rendering the bottom
/// camera's frame at that instant (the world's own 70 ms frame timer is off during the trial).
/// With [`Latency::commands`], a tick's commands take effect at the first physics step
/// (the robot's 10 ms DCM cycle) after the tick's estimated Geode execution time; otherwise at
/// once.
pub fn run_trial_timed(
    world: &mut World,
    params: &ControlParams,
    observer: Option<&mut dyn Observer>,
    time_limit: f64,
    timing: &TrialTiming,
) -> TrialResult {
    run_trial_faulted(world, params, observer, time_limit, timing, &[])
}

/// [`run_trial_timed`] under a fault schedule ([`crate::faults`]): before each tick the
/// faults due fire (room faults act on the world); the controller sees the world through
/// [`crate::faults::FaultyRobot`]; a stalled tick is not run. An empty schedule is
/// [`run_trial_timed`].
pub fn run_trial_faulted(
    world: &mut World,
    params: &ControlParams,
    observer: Option<&mut dyn Observer>,
    time_limit: f64,
    timing: &TrialTiming,
    faults: &[crate::faults::Fault],
) -> TrialResult {
    let mut faults = crate::faults::FaultRun::new(faults, 0, world);
    let (mut tracker, mut labeller) = vision_workspace();
    let start = world.time();
    let machine = PickUp::new(*params, BOTTOM_CAMERA_V33, Mode::Separable, start);
    let mut ctl =
        Controller::new(machine, timing.latency, timing.costs).expect("the pick-up schedule is feasible");
    let mut transitions = Vec::new();
    let mut control_errors = Vec::new();
    let mut grasp_errors = None;
    let mut interaction_inverse = None;
    let start_temperatures = world.temperatures();
    let mut observer = observer;
    let dt = world.params.timing.dt;
    let step_us = ((dt * 1e6).round() as u64).max(1);
    let limit_us = (time_limit * 1e6).round() as u64;
    let render = world.params.camera.render_frames;
    world.params.camera.render_frames = false;
    // (physics step at which they take effect, commands), in the order they were computed
    let mut pending: std::collections::VecDeque<(u64, Commands)> = Default::default();
    let mut steps = 0u64;
    let mut observed = 0u64;
    let apply_due = |world: &mut World, pending: &mut std::collections::VecDeque<(u64, Commands)>, steps| {
        while pending.front().is_some_and(|(at, _)| *at <= steps) {
            if let Some((_, commands)) = pending.pop_front() {
                commands.iter().for_each(|c| apply_command(world, c));
            }
        }
    };
    for k in 0u64.. {
        let target = Clock::nearest_step(k, step_us);
        while steps < target {
            apply_due(world, &mut pending, steps);
            world.step(dt);
            steps += 1;
        }
        apply_due(world, &mut pending, steps);
        if Clock::tick_us(k) >= limit_us || ctl.machine().finished() {
            break;
        }
        let now = world.time();
        if !faults.before_tick(world, ctl.machine().state()) {
            continue;
        }
        let mut robot = faults.robot(world);
        let out = ctl.tick(&mut robot, &mut tracker, &mut labeller, |r| r.capture(render));
        if !out.stepped {
            // the observer still sees the world once a frame period while the machine does
            // not step (e.g. while Specify's model build holds the CPU)
            if k >= observed + u64::from(TICKS_PER_FRAME) {
                observed = k;
                if let Some(obs) = observer.as_deref_mut() {
                    obs.cycle(world, ctl.machine(), None);
                }
            }
            continue;
        }
        observed = k;
        let at =
            if timing.latency.commands { steps + out.execution_us().div_ceil(step_us).max(1) } else { steps };
        pending.push_back((at, out.outputs.commands));
        apply_due(world, &mut pending, steps);
        control_errors.extend(out.outputs.events.iter().filter_map(Event::error).map(|e| (now, e)));
        for e in out.outputs.events.iter() {
            match (e, grasp_errors, interaction_inverse) {
                (Event::GraspStarted { floor_normal_in_torso, virtual_thumb_in_torso }, None, _) => {
                    grasp_errors = grasp_start_errors(world, *floor_normal_in_torso, *virtual_thumb_in_torso);
                }
                (Event::InteractionInverse { l_inv_torso_xy, estimated: true, .. }, _, None) => {
                    interaction_inverse = Some(*l_inv_torso_xy);
                }
                _ => {}
            }
        }
        let t = out.outputs.transition;
        if let Some(obs) = observer.as_deref_mut() {
            obs.cycle(world, ctl.machine(), t.as_ref());
        }
        if let Some(t) = t {
            transitions.push(t);
        }
    }
    world.params.camera.render_frames = render;
    let machine = ctl.machine();
    let failure = Failure::score(machine.state(), world.held_cube().is_some());
    TrialResult {
        success: failure.is_none(),
        attempts: machine.attempt(),
        failure_reason: failure,
        events: world.take_events(),
        duration_s: world.time() - start,
        transitions,
        control_errors,
        ticks: ctl.ticks(),
        frames: ctl.frames(),
        overruns: ctl.overruns(),
        dropped: ctl.dropped(),
        plane_error_deg: grasp_errors.map(|e| e.0),
        thumb_error_mm: grasp_errors.map(|e| e.1),
        start_temperatures: Some(start_temperatures),
        end_temperatures: Some(world.temperatures()),
        interaction_inverse,
    }
}

/// The vision's fixed buffers (the tracker's tables, 0.84 MB; the labeller's, 0.4 MB), built
/// in place on the heap (`init_in` on a `Box::new_uninit()`), so no thread needs a large
/// stack and the allocation-free core needs no `alloc`.
fn vision_workspace() -> (Box<Tracker>, Box<Labeller>) {
    let mut hue = [0.0f32; BINS];
    hue[0] = 1.0;
    let placeholder = ObjectModel::from_counts(hue, hue, [[1.0; BINS]; BINS], Mode::Separable)
        .expect("a one-bin histogram is a valid model");
    let mut tracker = Box::<Tracker>::new_uninit();
    Tracker::init_in(&mut tracker, placeholder, TrackerParams::default());
    let mut labeller = Box::<Labeller>::new_uninit();
    Labeller::init_in(&mut labeller);
    // SAFETY: `init_in` initialises every field of the slot it is given.
    unsafe { (tracker.assume_init(), labeller.assume_init()) }
}

/// A trial result as a JSON object: `success`, `attempts`, `failure_reason` (its name, or
/// null), `duration_s`, `ticks`, `frames`, `overruns`, `dropped`, `plane_error_deg` and
/// `thumb_error_mm` (null when no grasp started), `start_temperature_c` and
/// `end_temperature_c` (the hottest joint), `interaction_inverse` (the first estimated L̂⁻¹ in
/// the thesis's convention, or null), and `transitions`
/// (`[time, from, to, attempt]`).
pub fn result_json(r: &TrialResult) -> serde_json::Value {
    serde_json::json!({
        "success": r.success,
        "attempts": r.attempts,
        "failure_reason": r.failure_reason.map(|f| f.name()),
        "duration_s": r.duration_s,
        "ticks": r.ticks,
        "frames": r.frames,
        "overruns": r.overruns,
        "dropped": r.dropped,
        "plane_error_deg": r.plane_error_deg,
        "thumb_error_mm": r.thumb_error_mm,
        "start_temperature_c": r.start_temperatures.as_ref().map(Temperatures::max),
        "end_temperature_c": r.end_temperatures.as_ref().map(Temperatures::max),
        "interaction_inverse": r.interaction_inverse,
        "transitions": r
            .transitions
            .iter()
            .map(|t| serde_json::json!([t.time, t.from.name(), t.to.name(), t.attempt]))
            .collect::<Vec<_>>(),
    })
}

/// The seed of trial `i` of an experiment with seed `seed`: `seed * 1_000_003 + i`.
pub fn trial_seed(seed: u64, i: u64) -> u64 {
    seed.wrapping_mul(1_000_003).wrapping_add(i)
}

pub use crate::experiment::{run_experiment, table};
