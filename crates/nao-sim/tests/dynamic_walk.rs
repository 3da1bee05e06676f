//! The rigid-body Nao walks with the nao-motion engine ([`Walker`]): physics decides where it
//! goes (no scripted base motion). Run in release (`cargo test --release -p nao-sim --test
//! dynamic_walk`).
//!
//! `WALK_BREAK` (for checking that these tests can fail; unset normally) breaks the walker:
//! `gyro` flips the gyro feedback's sign and raises it 6× (0.3 rad per rad/s), `height` lifts
//! the swing foot 4 cm (the engine's limit) with 0.42 s steps, `gyro_on` turns the engine's gyro
//! feedback on at its default gains, `slip` lowers the feet's and the floor's friction to 0.03 (0.15 still passes),
//! `walk_to` walks a fine-positioning step as a converted velocity.

use nalgebra::{Isometry3, Vector3};
use nao_motion::walk::{Pose2, WalkCommand};
use nao_sim::dynamic::sensors::ImuErrors;
use nao_sim::dynamic::walker::{Walker, WalkerOutput, WalkerParams};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;
use rapier3d::prelude::PhysicsWorld;

fn params() -> WalkerParams {
    let mut p = WalkerParams::default();
    match std::env::var("WALK_BREAK").as_deref() {
        Ok("gyro") => {
            p.use_gyro = true;
            p.walk.balance.ankle_pitch_per_pitch_rate = -0.3;
            p.walk.balance.ankle_roll_per_roll_rate = -0.3;
            p.walk.balance.max_correction = 0.3;
        }
        Ok("height") => {
            p.walk.steps.step_height = 0.04;
            p.walk.steps.step_period = 0.42;
        }
        Ok("gyro_on") => p.use_gyro = true,
        _ => {}
    }
    p
}

struct Rig {
    world: PhysicsWorld,
    nao: DynamicNao,
    walker: Walker,
    start: Isometry3<f64>,
}

/// A robot settled in the engine's standing posture (1.5 s).
fn rig(seed: u64) -> Rig {
    rig_with(seed, params())
}

/// [`rig`] with these walker parameters.
fn rig_with(seed: u64, walker_params: WalkerParams) -> Rig {
    let model = RobotModel::nao_v33();
    let friction = if std::env::var("WALK_BREAK").as_deref() == Ok("slip") { 0.03 } else { 0.7 };
    let dp = DynamicParams { friction, ..DynamicParams::default() };
    let mut world = room_world(&dp, 5.0).unwrap();
    let q = standing(&model);
    let mut nao = DynamicNao::insert(&mut world, &model, dp, &q, &Isometry3::identity(), seed).unwrap();
    let mut walker = Walker::new(&model, walker_params, &q).unwrap();
    for _ in 0..150 {
        walker.cycle(&mut nao, &mut world, WalkCommand::default()).unwrap();
    }
    let start = nao.torso_pose(&world).unwrap();
    Rig { world, nao, walker, start }
}

impl Rig {
    fn cycle(&mut self, c: WalkCommand) -> WalkerOutput {
        let o = self.walker.cycle(&mut self.nao, &mut self.world, c).unwrap();
        assert!(!self.nao.fallen(), "the robot fell at {:.2} s of the engine's time", o.engine.time);
        o
    }

    /// The torso's ground pose relative to the start: (x, y, yaw).
    fn moved(&self) -> (f64, f64, f64) {
        let rel = self.start.inverse() * self.nao.torso_pose(&self.world).unwrap();
        let x = rel.rotation * Vector3::x();
        (rel.translation.x, rel.translation.y, x.y.atan2(x.x))
    }

    /// Stop and wait until the engine has stopped, plus `rest` s; the engine's final planned
    /// odometry relative to `from`.
    fn stop(&mut self, rest: f64, from: Pose2) -> Pose2 {
        let mut k = 0;
        let mut o = self.cycle(WalkCommand::default());
        while o.walking {
            k += 1;
            assert!(k < 500, "the walk does not stop");
            o = self.cycle(WalkCommand::default());
        }
        for _ in 0..(rest / 0.01) as usize {
            self.cycle(WalkCommand::default());
        }
        from.inverse().compose(&o.odometry)
    }
}

/// 1 m commanded straight ahead at vx = 1 (then stop; the closing step adds to the plan):
/// never falls, and ends where the measured spread of `examples/walk_accuracy.rs` says
/// (0.974 ± 0.004 of the planned distance over 6 seeds; here 0.93–1.01, within 0.15 m
/// sideways and 0.2 rad of heading).
#[test]
fn straight_one_metre_never_falls() {
    let mut r = rig(11);
    let o0 = r.cycle(WalkCommand::new(1.0, 0.0, 0.0)).odometry;
    loop {
        let o = r.cycle(WalkCommand::new(1.0, 0.0, 0.0));
        if o.odometry.x - o0.x >= 1.0 {
            break;
        }
        assert!(o.engine.time < 20.0, "1 m takes too long");
    }
    let planned = r.stop(1.0, o0);
    let (x, y, yaw) = r.moved();
    eprintln!(
        "straight: walked ({x:.4} {y:.4} {yaw:.4}), planned ({:.4} {:.4} {:.4})",
        planned.x, planned.y, planned.theta
    );
    let ratio = x / planned.x;
    assert!((0.93..1.01).contains(&ratio), "walked {x:.3} m of {:.3} planned", planned.x);
    assert!(y.abs() < 0.15, "lateral drift {y:.3} m");
    assert!(yaw.abs() < 0.2, "heading error {yaw:.3} rad");
}

/// Turning in place by 90° (vθ = 1, then stop: the closing step turns on): never falls, and
/// turns what the engine planned within 0.35 rad.
#[test]
fn turning_in_place_90_degrees_never_falls() {
    let mut r = rig(12);
    let c = WalkCommand::new(0.0, 0.0, 1.0);
    let o0 = r.cycle(c).odometry;
    while r.cycle(c).odometry.theta - o0.theta < std::f64::consts::FRAC_PI_2 {}
    let planned = r.stop(0.5, o0);
    let (x, y, yaw) = r.moved();
    eprintln!(
        "turn: turned ({x:.4} {y:.4} {yaw:.4}), planned ({:.4} {:.4} {:.4})",
        planned.x, planned.y, planned.theta
    );
    assert!((planned.theta - yaw).abs() < 0.35, "turned {yaw:.3} rad of {:.3} planned", planned.theta);
    assert!(x.hypot(y) < 0.1, "moved {x:.3}, {y:.3} m while turning in place");
}

/// Walk, stop, and stand still afterwards: both feet carry the robot and the torso is at
/// rest.
#[test]
fn stop_then_standing_still() {
    let mut r = rig(13);
    for _ in 0..300 {
        r.cycle(WalkCommand::new(1.0, 0.3, 0.2));
    }
    r.stop(2.0, Pose2::default());
    let before = r.nao.torso_pose(&r.world).unwrap();
    for k in 0..100 {
        let o = r.cycle(WalkCommand::default());
        if k % 20 == 0 {
            let t = r.nao.torso_pose(&r.world).unwrap();
            eprintln!(
                "still {k}: torso {:.4} {:.4} {:.4} com {:?} roll {:.4} pitch {:.4}",
                t.translation.x,
                t.translation.y,
                t.translation.z,
                o.engine.com,
                r.nao.sensors().roll,
                r.nao.sensors().pitch
            );
        }
        assert!(!o.walking);
    }
    let after = r.nao.torso_pose(&r.world).unwrap();
    let moved = (after.translation.vector - before.translation.vector).norm();
    assert!(moved < 0.002, "the torso moved {moved:.4} m in 1 s of standing");
    let s = r.nao.sensors();
    let share = s.foot_total(0) / s.fsr_total();
    assert!((0.2..0.8).contains(&share), "left foot carries {share:.2} of the weight");
    assert!(s.roll.abs() < 0.05 && s.pitch.abs() < 0.05, "tilted {:.3} {:.3}", s.roll, s.pitch);
}

/// The walker levels its measured ZMP by the inertial board's torso angles, not the truth:
/// two robots that stand identically (same seed, the engine's ZMP gains 0 so the measured ZMP
/// changes nothing) but whose boards are mounted 0.1 rad apart in pitch measure ZMPs about
/// `torso height · sin 0.1` (≈ 3 cm) apart in x, and the gyrometer the walker would feed the
/// engine is the board's (noise and all), not the torso's true rate.
#[test]
fn the_walker_reads_the_board() {
    let mut exact = rig(4);
    let mut tilted = rig(4);
    let torso_from_board = nalgebra::UnitQuaternion::from_euler_angles(0.0, 0.1, 0.0);
    tilted.nao.set_imu_errors(ImuErrors { torso_from_board, ..ImuErrors::EXACT });
    let (mut a, mut b) = (None, None);
    for _ in 0..20 {
        a = exact.cycle(WalkCommand::default()).measured_zmp;
        b = tilted.cycle(WalkCommand::default()).measured_zmp;
    }
    let (a, b) = (a.expect("on its feet"), b.expect("on its feet"));
    let same_physics = exact.nao.torso_pose(&exact.world).unwrap().translation.vector
        - tilted.nao.torso_pose(&tilted.world).unwrap().translation.vector;
    eprintln!(
        "measured ZMP exact board {a:?}, board pitched 0.1 rad {b:?}; torsos {:.1e} m apart",
        same_physics.norm()
    );
    assert!(same_physics.norm() < 1e-9, "the board changed the physics");
    let dx = a[0] - b[0];
    assert!(dx.abs() > 0.02 && dx.abs() < 0.045, "measured ZMPs {a:?} vs {b:?}");
    // the gyrometer as read: the board's noise is there (the truth would be ≈ 0 at rest)
    let (_, w) = exact.nao.torso_velocity(&exact.world).unwrap();
    let g = exact.nao.sensors().gyro;
    assert!(
        g != Vector3::zeros() && (g - w).norm() < 5.0 * exact.nao.params().gyro_noise,
        "gyro {g:?} vs {w:?}"
    );
}

/// A fine-positioning step (§5.3.2: at most `fine.max_step` = 6 cm) is walked by the engine's
/// footstep-exact walk-to ([`Walker::walk_to`]): the robot stands again within 1 cm of the goal
/// and reports walking until its last step is down. `WALK_BREAK=walk_to` sends the step as
/// the velocity the kinematic gait converts a walk-to to (the remaining way over 0.5 s of
/// full speed, 0.0952 m/s, until within 2 mm), as before: the steps planned for the 0.8 s
/// preview carry it past the goal.
#[test]
fn a_fine_positioning_step_ends_at_its_goal() {
    let converted = std::env::var("WALK_BREAK").as_deref() == Ok("walk_to");
    for goal in [(0.06, 0.0), (0.03, -0.03), (-0.045, 0.0)] {
        let mut r = rig(3);
        let mut rem = [goal.0, goal.1];
        if !converted {
            r.walker.walk_to(goal.0, goal.1, 0.0).unwrap();
            assert!(r.walker.walking(), "a walk-to under way is walking");
        }
        for k in 0.. {
            assert!(k < 800, "{goal:?}: the walk-to does not end");
            let c = if converted && (rem[0].abs() > 0.002 || rem[1].abs() > 0.002) {
                let c = [(rem[0] / 0.0476).clamp(-1.0, 1.0), (rem[1] / 0.025).clamp(-1.0, 1.0)];
                rem = [rem[0] - c[0] * 0.000952, rem[1] - c[1] * 0.0005];
                WalkCommand::new(c[0], c[1], 0.0)
            } else {
                WalkCommand::default()
            };
            r.cycle(c);
            if !r.walker.walking() && k > 10 {
                break;
            }
        }
        for _ in 0..50 {
            r.cycle(WalkCommand::default());
        }
        let (x, y, _) = r.moved();
        eprintln!("walk-to {goal:?}: walked ({x:.4}, {y:.4})");
        assert!((x - goal.0).hypot(y - goal.1) < 0.01, "{goal:?}: walked ({x:.3}, {y:.3})");
    }
}

/// Standing after a walk, the legs stop squeezing each other through the floor
/// ([`WalkerParams::relax_time`]): the feet stand where the steps put them and the engine's
/// targets ask for its own stance, so without the relaxation the roll joints hold errors of
/// opposite sign and their motors heat while the robot only stands. After a walk with turning
/// and 40 s of standing, the hip rolls' errors (target − angle) are within 4 mrad and their
/// windings cool over the last 20 s (measured −0.06 K/s, errors < 1 mrad); with the
/// relaxation off (0) they do not (`RELAX_BREAK=1`: LHipRoll +11 mrad, +0.05 K/s). The
/// torso does not move while the legs relax.
#[test]
fn standing_after_a_walk_the_legs_stop_squeezing() {
    let model = RobotModel::nao_v33();
    let hips = ["LHipRoll", "RHipRoll"].map(|n| model.joint(n).unwrap());
    let off = std::env::var("RELAX_BREAK").is_ok();
    let relax_time = if off { 0.0 } else { WalkerParams::default().relax_time };
    let mut r = rig_with(13, WalkerParams { relax_time, ..params() });
    for _ in 0..300 {
        r.cycle(WalkCommand::new(1.0, 0.3, 0.2));
    }
    r.stop(0.0, Pose2::default());
    let mut out = None;
    for _ in 0..2000 {
        out = Some(r.cycle(WalkCommand::default()));
    }
    let (w0, _) = r.nao.motor_heat();
    let torso0 = r.nao.torso_pose(&r.world).unwrap();
    for _ in 0..2000 {
        out = Some(r.cycle(WalkCommand::default()));
    }
    let (w1, _) = r.nao.motor_heat();
    let q = r.nao.joint_angles(&r.world).unwrap();
    let targets = out.unwrap().targets;
    let moved = (r.nao.torso_pose(&r.world).unwrap().translation.vector - torso0.translation.vector).norm();
    for j in hips {
        let (error, rate) = (targets[j] - q[j], (w1[j] - w0[j]) / 20.0);
        eprintln!(
            "{}: error {error:+.4} rad, winding {:.1} °C, {rate:+.4} K/s",
            model.joints()[j].name,
            w1[j]
        );
        assert!(error.abs() < 0.004, "{}: error {error:+.4} rad", model.joints()[j].name);
        assert!(rate < 0.0, "{}: {rate:+.4} K/s", model.joints()[j].name);
    }
    assert!(moved < 0.002, "the torso moved {moved:.4} m while standing");
}
