//! The simulated world: a Nao V3.3 (the URDF model, joints tracking their targets with
//! velocity limits) in its room with foam cubes, implementing nao-control's [`Robot`] trait.
//!
//! What is modelled, and how (all randomness from one seeded generator per world):
//! - **Walking** (§4.1): the normalized command times the published maxima (0.0952 m/s,
//!   0.05 m/s sideways, 0.83 rad/s), with per-step slip: the distance walked differs from the
//!   command (σ 6 % along, more while turning), a lateral drift proportional to turning, and a
//!   torso sway at the step frequency that shakes the camera (and blurs its frames).
//! - **Contacts** (rapier3d, [`crate::physics`]): the cubes are dynamic bodies on the floor
//!   between fixed walls; every link with a collision shape except the (compliant) fingers is
//!   a kinematic body following forward kinematics of the animated body, so a stepping foot
//!   or a moving hand pushes a cube through real contacts; a held cube is carried by the
//!   hand and falls when released.
//! - **Recorded motions** as joint keyframe interpolation: bow down (left arm supporting,
//!   §5.4), the feet slipping during it by σ_x = 0.0077 m, σ_y = 0.0312 m (Fig. 5.3); sit up;
//!   stand up (§5.6).
//! - **Joint temperature** rising with load and cooling at rest; the fall probability of a
//!   bow grows with it (§5.7).
//! - **Grasping**: the closing hand holds the cube when the cube's centre lies between thumb
//!   and fingers (a box in the hand frame, from the finger/thumb frames of NAO_FACTS §5); a held
//!   cube follows the hand.
//! - **Sensing**: joint encoders with noise (and, for "another robot", fixed offsets); the
//!   transforms the controller gets are forward kinematics of the *sensed* angles.

use crate::model::{JointAngles, LegSide, RobotModel, RIGHT_ARM};
use crate::render::{Renderer, Room, Solid};
use nalgebra::{Isometry3, Point3 as NPoint3, Translation3, UnitQuaternion, Vector3};
use nao_control::robot::{CameraFrame, CameraId, Motion, Robot, SensedState};
use nao_geom::camera::{CameraModel, Distortion, Intrinsics, BOTTOM_CAMERA_V33, ROBOT_TO_ROBOT_SIGMA};
use nao_geom::frames::{Camera, Hand, Isometry, Nao, Point3, RightLeg, Torso};
use nao_vision::YuyvFrame;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Cube colours (saturated RGB).
pub fn colour_rgb(name: &str) -> Option<[f32; 3]> {
    Some(match name {
        "blue" => [25.0, 55.0, 190.0],
        "red" => [200.0, 28.0, 32.0],
        "green" => [30.0, 150.0, 45.0],
        "yellow" => [215.0, 190.0, 25.0],
        _ => return None,
    })
}

/// Simulation parameters (our choices, documented; the thesis numbers are cited).
#[derive(Clone, Debug)]
pub struct SimParams {
    /// Physics step, s.
    pub dt: f64,
    /// Camera frame period, s (15 Hz).
    pub camera_period: f64,
    /// Forward speed at command 1.0, m/s (NAO_FACTS §4: 0.0952).
    pub max_vx: f64,
    /// Sideways speed at command 1.0, m/s (unknown for V3; ours: 0.05).
    pub max_vy: f64,
    /// Turn rate at command 1.0, rad/s (NAO_FACTS §4: 0.83).
    pub max_vtheta: f64,
    /// Step frequency, Hz (NAO_FACTS §4: 1.67–2.38; ours 2.0).
    pub step_hz: f64,
    /// Relative slip of the distance walked, σ (ours: 0.06).
    pub slip_sigma: f64,
    /// Extra relative slip while turning, σ per unit |v_θ| (ours: 0.25).
    pub turn_slip_sigma: f64,
    /// Torso sway amplitude while walking, rad (ours: 0.03).
    pub sway: f64,
    /// Swing-foot lift while walking, m (ALMotion's default StepHeight: 0.02).
    pub step_height: f64,
    /// Bow-down displacement σ_x, σ_y, m (Fig. 5.3: 0.0077, 0.0312).
    pub bow_sigma: [f64; 2],
    /// Encoder noise, rad.
    pub encoder_sigma: f64,
    /// Sensor noise, RGB units.
    pub pixel_noise: f32,
    /// Cube edge, m (ours: 0.05 — a foam cube the V3.3 hand can close on).
    pub cube_size: f64,
    /// Joint temperature at the start, °C (§5.7 kept it below 40).
    pub start_temperature: f64,
    /// Render camera frames (off only for tests of the mechanics).
    pub render_frames: bool,
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            dt: 0.01,
            camera_period: 1.0 / 15.0,
            max_vx: 0.0952,
            max_vy: 0.05,
            max_vtheta: 0.83,
            step_hz: 2.0,
            slip_sigma: 0.06,
            turn_slip_sigma: 0.25,
            sway: 0.03,
            step_height: 0.02,
            bow_sigma: [0.0077, 0.0312],
            encoder_sigma: 0.002,
            pixel_noise: 2.0,
            cube_size: 0.05,
            start_temperature: 35.0,
            render_frames: true,
        }
    }
}

/// A foam cube.
#[derive(Clone, Debug)]
pub struct Cube {
    /// Centre in the room, m.
    pub position: Vector3<f64>,
    /// Yaw, rad.
    pub yaw: f64,
    /// RGB.
    pub colour: [f32; 3],
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Posture {
    Standing,
    Bowed,
    Sitting,
}

#[derive(Clone, Debug)]
struct Playback {
    from: JointAngles,
    to: JointAngles,
    start: f64,
    duration: f64,
    motion: Motion,
    /// Displacement of the Nao frame over the motion (x, y in the Nao frame at its start, m):
    /// the feet slip while bowing (Fig. 5.3). Applied along the motion's progress, so the
    /// body's kinematic parts move continuously and push what they meet instead of jumping.
    slip: [f64; 2],
}

/// The simulated robot and room.
pub struct World {
    /// The kinematic model.
    pub model: RobotModel,
    /// Parameters.
    pub params: SimParams,
    /// The room.
    pub room: Room,
    /// Cubes.
    pub cubes: Vec<Cube>,
    rng: ChaCha8Rng,
    t: f64,
    /// Room-from-Nao pose: (x, y, θ).
    base: [f64; 3],
    q: JointAngles,
    q_target: JointAngles,
    /// Fixed encoder offsets ("another robot").
    q_bias: JointAngles,
    posture: Posture,
    playback: Option<Playback>,
    walk_cmd: [f64; 3],
    walk_to: Option<([f64; 3], f64)>,
    step_slip: [f64; 2],
    next_step: f64,
    /// The leg swinging in the current step (the other stands).
    swing_left: bool,
    /// Joint angles as the body really is: `q` with the walking legs animated by leg IK
    /// (the stance sole stays put on the floor, the swing sole lifts and moves ahead).
    q_shown: Option<JointAngles>,
    support_lift: f64,
    held: Option<usize>,
    /// Hand-from-cube pose of the held cube, fixed when the hand closed on it.
    hand_from_held: Isometry3<f64>,
    /// Full orientation of each cube in the room (a pushed cube may tip over).
    cube_rotation: Vec<UnitQuaternion<f64>>,
    physics: crate::physics::Physics,
    /// Indices resolved once: the hand frame; per leg (left, right) the pelvis and ankle
    /// links and the chain's joints (`RobotModel::leg_joints`, HipYawPitch … AnkleRoll).
    hand_link: usize,
    legs: [(usize, usize, [usize; 6]); 2],
    /// `NAOPICK_DEBUG` set: print contacts and grasp checks to stderr.
    debug: bool,
    hand_open: bool,
    reachable: bool,
    fallen: bool,
    temperature: f64,
    /// The camera the renderer uses (the true calibration; perturbed for "another robot").
    pub true_camera: CameraModel,
    renderer: Renderer,
    /// The top camera's true calibration and renderer (Table 2.2), rendered on demand.
    pub true_top_camera: CameraModel,
    top_renderer: Renderer,
    top_frame: Vec<u8>,
    top_time: f64,
    top_seq: u64,
    frame: Vec<u8>,
    seq: u64,
    frame_time: f64,
    last_camera_pose: Option<Isometry3<f64>>,
}

fn pose2(x: f64, y: f64, th: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, th))
}

impl World {
    /// A world: the robot's Nao frame at `robot_pose` (x, y, θ) in the room, and the cubes.
    /// `another_robot` perturbs the camera calibration (Table 5.5 spread) and the joint
    /// encoders (fixed offsets, σ 0.01 rad) (§5.8).
    pub fn new(
        seed: u64,
        robot_pose: [f64; 3],
        cubes: Vec<Cube>,
        params: SimParams,
        another_robot: bool,
    ) -> Self {
        let model = RobotModel::nao_v33();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let q = standing(&model);
        let mut q_bias = model.zero();
        let mut true_camera = BOTTOM_CAMERA_V33;
        if another_robot {
            let n = Normal::new(0.0, 1.0).expect("unit normal");
            for b in q_bias.iter_mut() {
                *b = 0.01 * n.sample(&mut rng);
            }
            let s = ROBOT_TO_ROBOT_SIGMA;
            let i = true_camera.intrinsics;
            let d = true_camera.distortion;
            let intr = Intrinsics {
                fx: i.fx + s.intrinsics.fx * n.sample(&mut rng),
                fy: i.fy + s.intrinsics.fy * n.sample(&mut rng),
                px: i.px + s.intrinsics.px * n.sample(&mut rng),
                py: i.py + s.intrinsics.py * n.sample(&mut rng),
            };
            let dist = Distortion {
                k1: d.k1 + s.distortion.k1 * n.sample(&mut rng),
                k2: d.k2 + s.distortion.k2 * n.sample(&mut rng),
                p1: d.p1 + s.distortion.p1 * n.sample(&mut rng),
                p2: d.p2 + s.distortion.p2 * n.sample(&mut rng),
                k3: 0.0,
            };
            true_camera = CameraModel::qvga(intr, dist).unwrap_or(BOTTOM_CAMERA_V33);
        }
        let renderer = Renderer::new(&true_camera);
        let true_top_camera = nao_geom::camera::TOP_CAMERA_V33;
        let top_renderer = Renderer::new(&true_top_camera);
        let temperature = params.start_temperature;
        let cube_rotation: Vec<UnitQuaternion<f64>> =
            cubes.iter().map(|c| UnitQuaternion::from_euler_angles(0.0, 0.0, c.yaw)).collect();
        let physics = {
            let room = Room::default();
            let poses: Vec<Isometry3<f64>> = cubes
                .iter()
                .zip(&cube_rotation)
                .map(|(c, r)| Isometry3::from_parts(Translation3::from(c.position), *r))
                .collect();
            // every link with a collision shape is a kinematic body, except the fingers: they
            // are under-actuated and spring-loaded on the real hand, and yield on a cube
            let mut parts = Vec::new();
            for (l, link) in model.links().iter().enumerate() {
                if COMPLIANT_LINKS.contains(&link.name.as_str()) {
                    continue;
                }
                for s in &link.shapes {
                    parts.push((l, s.link_from_shape, s.kind.box_half_extents()));
                }
            }
            crate::physics::Physics::new(
                room.half_size,
                room.wall_height,
                params.dt,
                params.cube_size,
                crate::physics::Materials::default(),
                &poses,
                &parts,
            )
        };
        let link = |n: &str| model.link(n).unwrap_or(0);
        let legs = [LegSide::Left, LegSide::Right].map(|side| {
            let p = side.prefix();
            (
                link(&format!("{p}Pelvis")),
                link(&format!("{}_ankle", p.to_lowercase())),
                model.leg_joints(side).unwrap_or([0; 6]),
            )
        });
        let hand_link = link("r_gripper");
        let mut w = Self {
            model,
            params,
            room: Room::default(),
            cubes,
            rng,
            t: 0.0,
            base: robot_pose,
            q_target: q.clone(),
            q,
            q_bias,
            posture: Posture::Standing,
            playback: None,
            walk_cmd: [0.0; 3],
            walk_to: None,
            step_slip: [1.0, 0.0],
            next_step: 0.0,
            swing_left: false,
            q_shown: None,
            support_lift: 0.0,
            held: None,
            hand_from_held: Isometry3::identity(),
            cube_rotation,
            physics,
            hand_link,
            legs,
            debug: std::env::var_os("NAOPICK_DEBUG").is_some(),
            hand_open: true,
            reachable: true,
            fallen: false,
            temperature,
            true_camera,
            renderer,
            true_top_camera,
            top_renderer,
            top_frame: vec![0; crate::render::W * crate::render::H * 2],
            top_time: -1.0,
            top_seq: 0,
            frame: vec![0; crate::render::W * crate::render::H * 2],
            seq: 0,
            frame_time: 0.0,
            last_camera_pose: None,
        };
        let links = w.links_in_room();
        w.physics.place(&links);
        w.render();
        w
    }

    /// Every link's true pose in the room (the animated body).
    fn links_in_room(&self) -> Vec<Isometry3<f64>> {
        let room_from_torso = self.room_from_torso();
        self.model.forward(self.body_angles()).into_iter().map(|p| room_from_torso * p).collect()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.t
    }
    /// The robot's Nao frame in the room (x, y, θ): the truth.
    pub fn robot_pose(&self) -> [f64; 3] {
        self.base
    }
    /// True joint angles.
    pub fn joint_angles(&self) -> &[f64] {
        &self.q
    }
    /// Index of the held cube, if any (the truth).
    pub fn held_cube(&self) -> Option<usize> {
        self.held
    }
    /// True when the robot has fallen.
    pub fn fallen(&self) -> bool {
        self.fallen
    }
    /// Joint temperature, °C.
    pub fn temperature(&self) -> f64 {
        self.temperature
    }
    /// The latest bottom-camera frame.
    pub fn frame(&self) -> &[u8] {
        &self.frame
    }

    /// The body's true joint angles, walking legs included.
    fn body_angles(&self) -> &[f64] {
        self.q_shown.as_deref().unwrap_or(&self.q)
    }

    /// Animates the legs for walking at `stride` (m per step, Nao x and y) and `turn` (rad
    /// per step): phase φ of the step, the stance ankle moving from +stride/2 to −stride/2
    /// and turning from +turn/2 to −turn/2 about the Nao frame's origin relative to its
    /// standing place (so its sole stays still on the floor while the body advances and
    /// turns), the swing ankle the other way and lifted by `step_height`·sin(πφ). The turn is
    /// made by HipYawPitch, the joint both legs share (solved for the stance sole's yaw; the
    /// swing sole turns in mirror image), the rest by analytic leg IK with flat feet.
    fn animate_legs(&mut self, stride: [f64; 2], turn: f64) {
        let phase = (1.0 - (self.next_step - self.t) * self.params.step_hz).clamp(0.0, 1.0);
        let poses = self.model.forward(&self.q);
        let Some(centre) = self
            .model
            .link("r_sole")
            .ok()
            .zip(self.model.link("l_sole").ok())
            .map(|(r, l)| (poses[r].translation.vector + poses[l].translation.vector) / 2.0)
        else {
            return;
        };
        let mut shown = self.q.clone();
        let sides = [LegSide::Left, LegSide::Right];
        let targets: Vec<(Vector3<f64>, f64)> = sides
            .iter()
            .zip(self.legs)
            .map(|(&side, (hip, ankle, _))| {
                let swinging = (side == LegSide::Left) == self.swing_left;
                let k = if swinging { -(1.0 - 2.0 * phase) } else { 1.0 - 2.0 * phase };
                let lift = if swinging {
                    self.params.step_height * (std::f64::consts::PI * phase).sin()
                } else {
                    0.0
                };
                let yaw = 0.5 * turn * k;
                let standing = poses[ankle].translation.vector;
                let mut from_centre = standing - centre;
                from_centre.z = 0.0;
                let turned = centre
                    + nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), yaw) * from_centre
                    + Vector3::new(0.0, 0.0, standing.z - centre.z);
                (
                    turned + Vector3::new(0.5 * stride[0] * k, 0.5 * stride[1] * k, lift)
                        - poses[hip].translation.vector,
                    yaw,
                )
            })
            .collect();
        let stance = usize::from(self.swing_left); // index into `sides`: Left 0, Right 1
        let Ok(h) =
            self.model.hip_yaw_pitch_for_sole_yaw(sides[stance], targets[stance].0, targets[stance].1)
        else {
            return;
        };
        for ((&side, (_, _, joints)), (target, _)) in sides.iter().zip(self.legs).zip(&targets) {
            let Ok((q, _)) = self.model.ik_leg(side, *target, h) else { return };
            // HipYawPitch is shared (the right one mimics the left); then the five IK joints
            shown[joints[0]] = h;
            for (&j, v) in joints[1..].iter().zip(q) {
                shown[j] = v;
            }
        }
        self.q_shown = Some(shown);
    }

    fn walking(&self) -> bool {
        self.walk_to.is_some() || self.walk_cmd.iter().any(|v| v.abs() > 1e-6)
    }

    /// Nao-from-torso from leg kinematics: the Nao frame is midway between the soles, on the
    /// floor, oriented like the right sole (feet flat). Plus the walking sway.
    fn nao_from_torso_of(&self, q: &[f64], with_sway: bool) -> Isometry3<f64> {
        let poses = self.model.forward(q);
        let (Ok(r), Ok(l)) = (self.model.link("r_sole"), self.model.link("l_sole")) else {
            return Isometry3::identity();
        };
        let mid = (poses[r].translation.vector + poses[l].translation.vector) / 2.0;
        let torso_from_nao = Isometry3::from_parts(Translation3::from(mid), poses[r].rotation);
        let mut iso = torso_from_nao.inverse();
        if with_sway && self.walking() && self.posture == Posture::Standing {
            let phase = 2.0 * std::f64::consts::PI * self.params.step_hz * self.t;
            let roll = self.params.sway * phase.sin();
            let pitch = 0.3 * self.params.sway * (2.0 * phase).sin();
            iso = iso * Isometry3::rotation(Vector3::new(roll, pitch, 0.0));
        }
        if self.posture == Posture::Bowed {
            // leaning on the support arm: lifting it tilts the robot forward (§5.5)
            iso = Isometry3::rotation(Vector3::new(0.0, 0.6 * self.support_lift, 0.0)) * iso;
        }
        iso
    }

    fn room_from_torso(&self) -> Isometry3<f64> {
        pose2(self.base[0], self.base[1], self.base[2]) * self.nao_from_torso_of(&self.q, true)
    }

    /// The true pose of a frame in the room.
    pub fn frame_in_room(&self, name: &str) -> Option<Isometry3<f64>> {
        let l = self.model.link(name).ok()?;
        Some(self.room_from_torso() * self.model.forward(self.body_angles())[l])
    }

    fn solids(&self) -> Vec<Solid> {
        let mut out: Vec<Solid> = self
            .cubes
            .iter()
            .zip(&self.cube_rotation)
            .map(|(c, r)| Solid {
                pose: Isometry3::from_parts(Translation3::from(c.position), *r),
                half: Vector3::repeat(self.params.cube_size / 2.0),
                colour: c.colour,
            })
            .collect();
        let room_from_torso = self.room_from_torso();
        let poses = self.model.forward(self.body_angles());
        for (i, link) in self.model.links().iter().enumerate() {
            if link.name == "Head" || link.name == "torso" {
                continue; // the camera sits inside these
            }
            for s in &link.shapes {
                out.push(Solid {
                    pose: room_from_torso * poses[i] * s.link_from_shape,
                    half: s.kind.box_half_extents(),
                    colour: [215.0, 215.0, 212.0],
                });
            }
        }
        out
    }

    fn render(&mut self) {
        let Some(cam) = self.frame_in_room("CameraBottom_frame") else { return };
        let solids = self.solids();
        let blur = if self.walking() { self.last_camera_pose } else { None };
        let mut frame = std::mem::take(&mut self.frame);
        self.renderer.render(
            &cam,
            blur.as_ref(),
            &self.room,
            &solids,
            self.params.pixel_noise,
            &mut self.rng,
            &mut frame,
        );
        self.frame = frame;
        self.last_camera_pose = Some(cam);
        self.seq += 1;
        self.frame_time = self.t;
    }

    /// Advances the world by `seconds` (physics at `params.dt`, frames at the camera rate).
    pub fn step(&mut self, seconds: f64) {
        let n = (seconds / self.params.dt).round().max(1.0) as usize;
        for _ in 0..n {
            self.physics_step();
            if self.params.render_frames && self.t - self.frame_time >= self.params.camera_period - 1e-9 {
                self.render();
            }
        }
    }

    fn physics_step(&mut self) {
        let dt = self.params.dt;
        self.t += dt;
        // recorded motion playback
        if let Some(p) = self.playback.clone() {
            let progress = |t: f64| {
                let a = ((t - p.start) / p.duration).clamp(0.0, 1.0);
                a * a * (3.0 - 2.0 * a)
            };
            let a = ((self.t - p.start) / p.duration).clamp(0.0, 1.0);
            let s = progress(self.t);
            let ds = s - progress(self.t - dt);
            let (sin, cos) = self.base[2].sin_cos();
            self.base[0] += ds * (p.slip[0] * cos - p.slip[1] * sin);
            self.base[1] += ds * (p.slip[0] * sin + p.slip[1] * cos);
            for k in 0..self.q_target.len() {
                self.q_target[k] = p.from[k] + s * (p.to[k] - p.from[k]);
            }
            if a >= 1.0 {
                self.finish_motion(p.motion);
                self.playback = None;
            }
        }
        // joints track their targets within their velocity limits
        for (k, j) in self.model.joints().iter().enumerate() {
            if j.axis.is_none() {
                continue;
            }
            let max = j.velocity.min(4.0) * dt;
            // joint controllers servo the (offset) encoder reading to the command, so the true
            // angle settles at command − offset ("another robot", §5.8)
            let d = (self.q_target[k] - self.q_bias[k] - self.q[k]).clamp(-max, max);
            self.q[k] += d;
        }
        // walking
        if self.posture == Posture::Standing && !self.fallen {
            let mut cmd = self.walk_cmd;
            if let Some((rem, _)) = self.walk_to {
                cmd = [
                    (rem[0] / (self.params.max_vx * 0.5)).clamp(-1.0, 1.0),
                    (rem[1] / (self.params.max_vy * 0.5)).clamp(-1.0, 1.0),
                    (rem[2] / (self.params.max_vtheta * 0.5)).clamp(-1.0, 1.0),
                ];
            }
            if cmd.iter().any(|v| v.abs() > 1e-6) {
                if self.t >= self.next_step {
                    self.next_step = self.t + 1.0 / self.params.step_hz;
                    self.swing_left = !self.swing_left;
                    let n = Normal::new(0.0, 1.0).expect("unit normal");
                    let turn = cmd[2].abs();
                    let sigma = self.params.slip_sigma + self.params.turn_slip_sigma * turn;
                    self.step_slip =
                        [1.0 - 0.04 + sigma * n.sample(&mut self.rng), 0.02 * turn * n.sample(&mut self.rng)];
                }
                let v = [
                    cmd[0] * self.params.max_vx,
                    cmd[1] * self.params.max_vy,
                    cmd[2] * self.params.max_vtheta,
                ];
                let (dx, dy, dth) = (
                    v[0] * self.step_slip[0] * dt,
                    v[1] * self.step_slip[0] * dt + self.step_slip[1] * dt,
                    v[2] * (1.0 + 0.5 * (self.step_slip[0] - 1.0)) * dt,
                );
                let th = self.base[2];
                self.base[0] += dx * th.cos() - dy * th.sin();
                self.base[1] += dx * th.sin() + dy * th.cos();
                self.base[2] += dth;
                self.temperature += 0.01 * dt;
                if let Some((rem, _)) = self.walk_to.as_mut() {
                    rem[0] -= v[0] * dt;
                    rem[1] -= v[1] * dt;
                    rem[2] -= v[2] * dt;
                    if rem[0].abs() < 0.002 && rem[1].abs() < 0.002 && rem[2].abs() < 0.01 {
                        self.walk_to = None;
                    }
                }
                let per_step = 1.0 / (dt * self.params.step_hz);
                self.animate_legs([dx * per_step, dy * per_step], dth * per_step);
            } else {
                self.q_shown = None;
            }
        } else {
            self.q_shown = None;
        }
        // heat: bowing is heavy, rest cools
        let load = if self.posture == Posture::Bowed { 0.15 } else { 0.0 };
        self.temperature += (load - (self.temperature - 30.0) / 400.0) * dt;
        // contacts: the feet and the hand push cubes; a held cube is carried by the hand
        let links = self.links_in_room();
        let held = self.held.and_then(|i| Some((i, links.get(self.hand_link)? * self.hand_from_held)));
        self.physics.step(&links, held);
        let debug = self.debug;
        for (i, (c, r)) in self.cubes.iter_mut().zip(self.cube_rotation.iter_mut()).enumerate() {
            if debug {
                let touching = self.physics.links_touching(i);
                if !touching.is_empty() {
                    let names: Vec<&str> =
                        touching.iter().map(|&l| self.model.links()[l].name.as_str()).collect();
                    eprintln!(
                        "t {:.2}: cube {i} touched by {names:?}, velocity {:.3?}",
                        self.t,
                        self.physics.cube_velocity(i).unwrap_or_default().as_slice()
                    );
                }
            }
            if let Some(p) = self.physics.cube_pose(i) {
                c.position = p.translation.vector;
                c.yaw = p.rotation.euler_angles().2;
                *r = p.rotation;
            }
        }
    }

    fn finish_motion(&mut self, motion: Motion) {
        match motion {
            Motion::BowDown => {
                self.posture = Posture::Bowed;
                self.temperature += 4.0;
                // the hotter the joints, the likelier a fall while bowing (§5.7)
                let p_fall = 0.003 + 0.5 / (1.0 + (-(self.temperature - 58.0) / 3.0).exp());
                if self.rng.random::<f64>() < p_fall {
                    self.fallen = true;
                }
            }
            Motion::SitUp => self.posture = Posture::Sitting,
            Motion::StandUp => {
                self.posture = Posture::Standing;
                self.support_lift = 0.0;
            }
        }
    }

    fn angles_for(&self, motion: Motion) -> JointAngles {
        match motion {
            Motion::BowDown => bowed(&self.model),
            Motion::SitUp => sitting(&self.model),
            Motion::StandUp => standing(&self.model),
        }
    }

    fn sensed_angles(&mut self) -> JointAngles {
        // `body_angles()` by field, so the generator can be borrowed mutably beside it
        encoder_reading(
            self.q_shown.as_deref().unwrap_or(&self.q),
            &self.q_bias,
            self.params.encoder_sigma,
            &mut self.rng,
        )
    }

    fn grasp_check(&mut self) {
        let Some(hand) = self.frame_in_room("r_gripper") else { return };
        let inv = hand.inverse();
        let half = self.params.cube_size / 2.0;
        for (i, c) in self.cubes.iter().enumerate() {
            let p = inv * NPoint3::from(c.position);
            if self.debug {
                eprintln!(
                    "grasp check: cube in hand frame {:.3?}; hand at {:.3?} x {:.2?} z {:.2?}; thumb {:.3?}",
                    p.coords,
                    hand.translation.vector,
                    hand.rotation * Vector3::x(),
                    hand.rotation * Vector3::z(),
                    self.frame_in_room("r_thumb_tip").map(|t| t.translation.vector)
                );
            }
            // Caught by the closing hand: the centre must lie in the volume swept between the thumb
            // tip (hand frame (3, −3, −42) mm, Table 2.3) and the open finger tips (finger base
            // (11, 0, 9) mm + 3 phalanges of 14.36 mm along x, NAO_FACTS §5), widened by 60 % of
            // the cube's half edge, and within the fingers' spread (±35 mm) sideways; and the
            // cube must fit the opening.
            let (thumb, tips) = (Vector3::new(0.003, -0.003, -0.042), Vector3::new(0.054, 0.0, 0.009));
            let m = 0.6 * half;
            let inside = p.x >= thumb.x - m
                && p.x <= tips.x + m
                && p.z >= thumb.z - m
                && p.z <= tips.z + m
                && p.y.abs() <= 0.035;
            let opening = (tips - thumb).norm();
            if inside && half * 2.0 <= opening {
                // the pincer centres the cube between thumb and fingers, keeping its turn
                let rotation =
                    hand.rotation.inverse() * self.cube_rotation.get(i).copied().unwrap_or_default();
                self.hand_from_held = Isometry3::from_parts(Translation3::new(0.03, 0.0, -0.025), rotation);
                self.held = Some(i);
                return;
            }
        }
    }
}

/// What the joint encoders read for the true angles `q`: plus the fixed offsets `bias`
/// ("another robot") and Gaussian noise of `sigma` rad drawn from `rng`.
fn encoder_reading(q: &[f64], bias: &[f64], sigma: f64, rng: &mut impl Rng) -> JointAngles {
    let n = Normal::new(0.0, sigma.max(1e-9)).expect("valid sigma");
    q.iter().zip(bias).map(|(q, b)| q + b + n.sample(rng)).collect()
}

/// Links that are not contact bodies: the fingers yield instead of pushing (see the README).
const COMPLIANT_LINKS: [&str; 2] = ["r_fingers", "l_fingers"];

fn set(model: &RobotModel, q: &mut JointAngles, values: &[(&str, f64)]) {
    for (n, v) in values {
        if let Ok(k) = model.joint(n) {
            q[k] = *v;
        }
    }
}

/// The standing posture (legs slightly bent, arms down).
pub fn standing(model: &RobotModel) -> JointAngles {
    let mut q = model.zero();
    set(
        model,
        &mut q,
        &[
            ("LHipPitch", -0.45),
            ("RHipPitch", -0.45),
            ("LKneePitch", 0.7),
            ("RKneePitch", 0.7),
            ("LAnklePitch", -0.25),
            ("RAnklePitch", -0.25),
            ("LShoulderPitch", 1.45),
            ("RShoulderPitch", 1.45),
            ("LShoulderRoll", 0.2),
            ("RShoulderRoll", -0.2),
            ("LElbowRoll", -0.4),
            ("RElbowRoll", 0.4),
            ("LElbowYaw", -1.2),
            ("RElbowYaw", 1.2),
            ("RHand", 1.0),
        ],
    );
    q
}

/// The bowed posture of §5.4: hips at their −1.53 limit, knees bent and ankles flexed so
/// that the torso leans 1.4 rad forward with the right shoulder at about (0.26, −0.10, 0.23) m
/// in the Nao frame — 0.18 m from a cube at p_o, inside the arm's 0.219 m reach — the left arm
/// supporting, and the head turned to keep p_o in the bottom camera's view (checked by
/// `tests/posture.rs`).
pub fn bowed(model: &RobotModel) -> JointAngles {
    let mut q = model.zero();
    set(
        model,
        &mut q,
        &[
            ("LHipPitch", -1.53),
            ("RHipPitch", -1.53),
            ("LKneePitch", 1.2),
            ("RKneePitch", 1.2),
            ("LAnklePitch", -1.07),
            ("RAnklePitch", -1.07),
            ("LShoulderPitch", 0.35),
            ("LShoulderRoll", 0.25),
            ("LElbowRoll", -0.1),
            ("RShoulderPitch", 0.2),
            ("RShoulderRoll", -0.25),
            ("RElbowYaw", 1.5),
            ("RElbowRoll", 0.6),
            ("RHand", 1.0),
            ("HeadPitch", -0.55),
            ("HeadYaw", -0.25),
        ],
    );
    q
}

/// Sitting up to look at the hand (§5.5): torso upright on bent legs, the right hand raised in
/// front of the bottom camera.
pub fn sitting(model: &RobotModel) -> JointAngles {
    let mut q = model.zero();
    set(
        model,
        &mut q,
        &[
            ("LHipPitch", -0.8),
            ("RHipPitch", -0.8),
            ("LKneePitch", 1.6),
            ("RKneePitch", 1.6),
            ("LAnklePitch", -0.8),
            ("RAnklePitch", -0.8),
            ("RShoulderPitch", 0.6),
            ("RShoulderRoll", -0.05),
            ("RElbowYaw", 1.5),
            ("RElbowRoll", 0.9),
            ("LShoulderPitch", 1.4),
            ("LShoulderRoll", 0.2),
            ("HeadPitch", -0.3),
            ("HeadYaw", -0.35),
        ],
    );
    q
}

fn typed<A, B>(iso: Isometry3<f64>) -> Isometry<A, B> {
    Isometry::wrap(iso)
}

impl Robot for World {
    fn time(&self) -> f64 {
        self.t
    }
    fn camera_frame(&self, camera: CameraId) -> Option<CameraFrame<'_>> {
        if camera == CameraId::Top {
            // rendered on demand by `render_top` (the controller uses the bottom camera only)
            if self.top_time < 0.0 {
                return None;
            }
            return Some(CameraFrame {
                image: YuyvFrame::new(&self.top_frame).ok()?,
                timestamp: self.top_time,
                sequence: self.top_seq,
            });
        }
        Some(CameraFrame {
            image: YuyvFrame::new(&self.frame).ok()?,
            timestamp: self.frame_time,
            sequence: self.seq,
        })
    }
    fn sensed(&self) -> SensedState {
        // Sensing draws noise, but the trait's sensed() takes &self: use a derived generator
        // seeded from the world's state so the run stays deterministic.
        let mut me = ChaCha8Rng::seed_from_u64(self.seq.wrapping_mul(0x9E37_79B9) ^ (self.t * 1e4) as u64);
        let qs = encoder_reading(self.body_angles(), &self.q_bias, self.params.encoder_sigma, &mut me);
        let poses = self.model.forward(&qs);
        let link =
            |name: &str| self.model.link(name).map(|l| poses[l]).unwrap_or_else(|_| Isometry3::identity());
        let (yaw, pitch) = (
            self.model.joint("HeadYaw").map(|k| qs[k]).unwrap_or(0.0),
            self.model.joint("HeadPitch").map(|k| qs[k]).unwrap_or(0.0),
        );
        SensedState {
            head_yaw: yaw,
            head_pitch: pitch,
            torso_from_bottom_camera: typed::<Camera, Torso>(link("CameraBottom_frame")),
            torso_from_hand: typed::<Hand, Torso>(link("r_gripper")),
            torso_from_right_leg: typed::<RightLeg, Torso>(link("r_sole")),
            nao_from_torso: typed::<Torso, Nao>(self.nao_from_torso_of(&qs, false)),
            moving: self.playback.is_some() || self.walk_to.is_some() || self.arm_moving(),
            fallen: self.fallen,
            last_hand_target_reachable: self.reachable,
        }
    }
    fn set_head(&mut self, yaw: f64, pitch: f64) {
        for (n, v) in [("HeadYaw", yaw), ("HeadPitch", pitch)] {
            if let (Ok(k), true) = (self.model.joint(n), v.is_finite()) {
                let (lo, hi) = self.model.joints()[k].limits;
                self.q_target[k] = v.clamp(lo, hi);
            }
        }
    }
    fn walk_velocity(&mut self, vx: f64, vy: f64, vtheta: f64) {
        let c = |v: f64| if v.is_finite() { v.clamp(-1.0, 1.0) } else { 0.0 };
        self.walk_cmd = [c(vx), c(vy), c(vtheta)];
    }
    fn walk_to(&mut self, dx: f64, dy: f64, dtheta: f64) {
        if [dx, dy, dtheta].iter().all(|v| v.is_finite()) && self.posture == Posture::Standing {
            self.walk_to = Some(([dx, dy, dtheta], self.t));
            self.next_step = self.t;
        }
    }
    fn move_hand_to(&mut self, target: Point3<Torso>) {
        // keep the palm towards the floor: the hand's z axis along the room's up, in the torso frame
        let up = self.room_from_torso().rotation.inverse() * Vector3::z();
        let sol = self
            .model
            .ik_right_thumb_oriented(target.coords, Some(up), &self.q_target)
            .or_else(|_| self.model.ik_right_thumb(target.coords, &self.q_target));
        match sol {
            Ok(sol) => {
                for n in RIGHT_ARM {
                    if let Ok(k) = self.model.joint(n) {
                        self.q_target[k] = sol[k];
                    }
                }
                self.reachable = true;
            }
            Err(_) => self.reachable = false,
        }
    }
    fn roll_hand(&mut self, angle: f64) {
        if let (Ok(k), true) = (self.model.joint("RWristYaw"), angle.is_finite()) {
            let (lo, hi) = self.model.joints()[k].limits;
            self.q_target[k] = (self.q_target[k] + angle).clamp(lo, hi);
        }
    }
    fn lift_support_arm(&mut self, dz: f64) {
        if self.posture == Posture::Bowed && dz.is_finite() {
            self.support_lift = (self.support_lift + dz).clamp(0.0, 0.05);
        }
    }
    fn set_hand_open(&mut self, open: bool) {
        if let Ok(k) = self.model.joint("RHand") {
            self.q_target[k] = if open { 1.0 } else { 0.0 };
        }
        if open {
            if self.held.take().is_some() {
                // released: drop onto the floor
            }
        } else if self.held.is_none() && self.hand_open {
            self.grasp_check();
        }
        self.hand_open = open;
    }
    fn play_motion(&mut self, motion: Motion) {
        if self.fallen {
            return;
        }
        self.walk_cmd = [0.0; 3];
        self.walk_to = None;
        let to = self.angles_for(motion);
        // the recorded motions leave the right arm where the controller put it only when bowed
        let duration = match motion {
            Motion::BowDown => 3.0,
            Motion::SitUp => 2.0,
            Motion::StandUp => 3.0,
        };
        let slip = if motion == Motion::BowDown {
            let n = Normal::new(0.0, 1.0).expect("unit normal");
            [
                self.params.bow_sigma[0] * n.sample(&mut self.rng),
                self.params.bow_sigma[1] * n.sample(&mut self.rng),
            ]
        } else {
            [0.0; 2]
        };
        self.playback =
            Some(Playback { from: self.q_target.clone(), to, start: self.t, duration, motion, slip });
    }
}

impl World {
    fn arm_moving(&self) -> bool {
        RIGHT_ARM
            .iter()
            .filter_map(|n| self.model.joint(n).ok())
            .any(|k| (self.q_target[k] - self.q_bias[k] - self.q[k]).abs() > 0.01)
    }

    /// Sensed joint angles (with encoder noise and bias), advancing the world's generator.
    pub fn read_encoders(&mut self) -> JointAngles {
        self.sensed_angles()
    }

    /// Whether the renderers reuse the room's image while a camera is at rest (default on;
    /// the frames are the same either way).
    pub fn set_render_reuse(&mut self, on: bool) {
        self.renderer.set_room_reuse(on);
        self.top_renderer.set_room_reuse(on);
    }

    /// Renders the bottom camera's view now (between its 15 Hz frames) and returns it; it
    /// becomes the latest frame.
    pub fn render_bottom(&mut self) -> &[u8] {
        self.render();
        &self.frame
    }

    /// Renders the top camera's view now (the controller only streams the bottom camera, so
    /// the top one is rendered on request) and returns the frame.
    pub fn render_top(&mut self) -> &[u8] {
        if let Some(cam) = self.frame_in_room("CameraTop_frame") {
            let solids = self.solids();
            let mut frame = std::mem::take(&mut self.top_frame);
            self.top_renderer.render(
                &cam,
                None,
                &self.room,
                &solids,
                self.params.pixel_noise,
                &mut self.rng,
                &mut frame,
            );
            self.top_frame = frame;
            self.top_time = self.t;
            self.top_seq += 1;
        }
        &self.top_frame
    }

    /// Drops the cubes on the floor again (for tests).
    pub fn cube_on_floor(&self, i: usize) -> bool {
        self.cubes.get(i).is_some_and(|c| c.position.z < self.params.cube_size)
    }

    /// The pixel where a room point appears in the bottom camera, if in view.
    pub fn project_room_point(&self, p: Vector3<f64>) -> Option<(f64, f64)> {
        let cam = self.frame_in_room("CameraBottom_frame")?;
        let c = cam.inverse() * NPoint3::from(p);
        let px = self
            .true_camera
            .project_in_domain(&nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-c.y, -c.z, c.x))
            .ok()?;
        self.true_camera.contains(px).then_some((px.x, px.y))
    }
}
