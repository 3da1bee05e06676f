//! Every constant of the thesis's control (spec §5), once, with its source.
//!
//! In `std` builds (`feature = "std"`) the parameters load from and save to TOML
//! (`assets/params_thesis.toml`); [`ControlParams::validate`] rejects out-of-range values with a
//! message naming the field, and unknown fields are rejected by the parser.

#[cfg(feature = "std")]
use serde::{Deserialize, Serialize};

/// A parameter that failed validation.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The field's path, e.g. `walk.c_x`.
    pub field: &'static str,
    /// What is wrong.
    pub reason: &'static str,
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "parameter {}: {}", self.field, self.reason)
    }
}

/// Head tracking (§4.3.2, eq. 4.1) and the head's joint limits (§4.3.3).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct HeadParams {
    /// Yaw gain `yaw_c` of eq. 4.1 (§4.3.2: 0.9).
    pub gain_yaw: f64,
    /// Pitch gain `pitch_c` of eq. 4.1 (§4.3.2: 0.4).
    pub gain_pitch: f64,
    /// Target pixel `t_c` (§4.3.2: (160, 80)).
    pub target_px: [f64; 2],
    /// HeadYaw limits, rad (§4.3.3: ±2.0857).
    pub yaw_limits: [f64; 2],
    /// HeadPitch limits, rad, positive down (§4.3.3: −0.6720 … 0.5149).
    pub pitch_limits: [f64; 2],
    /// The longest head change one law step (one frame, 1/15 s) commands, rad, as the length
    /// of (d_yaw, d_pitch): a longer change of eq. 4.1 is scaled down to it, its direction
    /// kept, and the rest is corrected on the next frames ([`crate::laws::bound_step`]). Ours:
    /// the thesis applies the whole change at once (§4.3.2) and gives no head speed. See
    /// [`HeadParams::default_max_step`]; `inf`: no fixed bound.
    #[cfg_attr(feature = "std", serde(default = "HeadParams::default_max_step"))]
    pub max_step: f64,
    /// A second bound on one law step's change, in widths of the object as specified (the
    /// square root of the specified blob's area, turned into an angle by the camera's focal
    /// length): the step moves the object's image by at most this many of its own widths
    /// ([`crate::laws::step_bound`]). Ours; see [`HeadParams::default_max_step_widths`];
    /// `inf`: no such bound.
    #[cfg_attr(feature = "std", serde(default = "HeadParams::default_max_step_widths"))]
    pub max_step_widths: f64,
}

impl HeadParams {
    /// [`HeadParams::max_step`]'s default (for parameter files without it): no fixed bound;
    /// [`HeadParams::max_step_widths`] bounds the step.
    pub const fn default_max_step() -> f64 {
        f64::INFINITY
    }
    /// [`HeadParams::max_step_widths`]'s default (for parameter files without it): 0.5, ours.
    ///
    /// Why a bound: the search leaves the cube anywhere in the image (up to about 0.35 rad off
    /// the target pixel), and eq. 4.1 corrected 0.9 of that in the first walk frame. The
    /// camera turned 0.20–0.32 rad in one frame, and a frame taken while walking blends two
    /// views of the cube (the simulator's exposure is the mean of the frame's start and end).
    /// They no longer overlapped, the tracker's maximum fell on the floor, and the walk
    /// followed floor blobs (`examples/walk_lost.rs`, dynamic seeds 4, 7 and 17).
    ///
    /// Why half a width: the two views then still overlap by half the cube. For the cube at
    /// the walk's usual start (blobs of 1517–1560 px at 0.55 m, 39 px wide) the bound is
    /// 0.052 rad a frame (0.78 rad/s).
    ///
    /// Measured with `walk_lost`, seeds 1–20, `params_sim.toml`. The count is of frames in
    /// the first second after a walk's first command whose blob lay more than 20 px off the
    /// cube:
    /// - no bound: dynamic 92/477, kinematic 42/308;
    /// - 0.5: dynamic 12/461, kinematic 10/297;
    /// - 0.8: kinematic 14/295;
    /// - 0.3: kinematic 2/299, but the dynamic walk lost the cube in 2 of 12 seeds (the head
    ///   too slow for the torso's turns).
    pub const fn default_max_step_widths() -> f64 {
        0.5
    }
}

/// Walking velocity from the head angles (§4.3.3, eq. 4.2–4.3) and the stop rule (§4.3.4).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct WalkParams {
    /// `c_Θ` of eq. 4.2 (§4.3.4: 0.8).
    pub c_theta: f64,
    /// `c_x` of eq. 4.3 (§4.3.4: 5.0).
    pub c_x: f64,
    /// `c_MD` of eq. 4.3, the most-downward head pitch (§4.3.3: 0.43 rad).
    pub c_md: f64,
    /// Stop when |v_Θ| is below this (§4.3.4: 0.02) ...
    pub stop_theta: f64,
    /// ... and v_x is below this (§4.3.4: 0.21) ...
    pub stop_x: f64,
    /// ... for this many consecutive steps (§4.3.4: 10).
    pub stop_steps: u32,
}

/// The tracked frames' use in the states that look at rest (§4.3.1; ours).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct TrackParams {
    /// A tracked frame taken at rest (fine positioning's looks, the grasp's target look) whose
    /// maximum back projection is below this is taken as showing no object (ours; the thesis
    /// thresholds at the frame's maximum whatever it is, §4.3.1). The model's largest bin is
    /// 255, so the cube in view peaks at 255; with the cube out of view the maximum falls on
    /// the floor's best match (2–41 measured), whose "largest blob" fine positioning would
    /// otherwise step to (rigid-body robot seed 7). The walk keeps the thesis's rule: its
    /// frames are smeared by the robot's motion and a smeared cube in view peaks low (22
    /// measured, kinematic scenario `cube-ahead`). 0 turns the rule off. Older parameter files
    /// name it `walk.min_peak`; they still load (the value moves here).
    #[cfg_attr(feature = "std", serde(default = "TrackParams::default_min_peak_at_rest"))]
    pub min_peak_at_rest: u8,
}

impl TrackParams {
    /// [`TrackParams::min_peak_at_rest`]'s default (for parameter files without it).
    pub const fn default_min_peak_at_rest() -> u8 {
        128
    }
}

impl Default for TrackParams {
    fn default() -> Self {
        Self { min_peak_at_rest: Self::default_min_peak_at_rest() }
    }
}

/// The search pattern (§5.1).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct SearchParams {
    /// Head pitches, rad (§5.1: −0.4363, 0.0, 0.4363).
    pub pitches: [f64; 3],
    /// Head yaws, rad (§5.1: −1.047, −0.524, 0, 0.524, 1.047).
    pub yaws: [f64; 5],
    /// Body rotations between sweeps, rad (§5.1: 2, 2, 0).
    pub body_rotations: [f64; 3],
    /// Minimum blob area, px (§5.1: th = 500).
    pub min_area: u32,
    /// Minimum saturation of an object pixel (ours: 120; the thesis names no value).
    pub min_saturation: u8,
    /// Seconds to let the head settle at a search pose before looking (ours: 0.3 s).
    pub settle_s: f64,
}

/// Fine positioning (§5.3).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct FinePositionParams {
    /// Target object position `p_o` in the Nao frame, m (§5.3.2: (0.35, −0.06)).
    pub target: [f64; 2],
    /// Accept when the object is within this distance of `p_o`, m (ours: 0.015 m; the thesis
    /// names none; bowing itself displaces the robot by σ_y = 0.031 m, §5.3.2).
    pub tolerance: f64,
    /// Largest single corrective step, m (ours: 0.06 m).
    pub max_step: f64,
    /// Give up after this many corrective steps (ours: 12).
    pub max_iterations: u32,
    /// Head pitch for looking at the cube at the feet, rad (ours: 0.5, near the 0.5149 limit).
    pub head_pitch: f64,
}

/// Grasping by IBVS of the virtual thumb (§3.4, §5.5).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct GraspParams {
    /// Gain λ (§5.5: 0.25).
    pub lambda: f64,
    /// Control period = the integration step Δt of eq. 3.17, s (§5.5: 0.3 s). The executive
    /// releases the IBVS at this period (9 ticks), so it must be 0.3.
    pub period_s: f64,
    /// Converged when ‖e‖ ≤ this, px (§5.5: f_Th = 5).
    pub error_threshold_px: f64,
    /// Give up after this many control steps (§5.5: 40).
    pub max_steps: u32,
    /// Motion plane height above the floor, m (§5.5: 0.075).
    pub motion_plane_height: f64,
    /// (x_offset, y_offset) added to the bbox bottom centre for s*, px (§5.5: (3, 40)).
    pub target_offset_px: [f64; 2],
    /// L̂⁻¹ row-major, m/px (§5.5: [[−0.001291, 0.0004441], [−0.0003545, −0.0007072]]).
    pub interaction_inverse: [[f64; 2]; 2],
    /// Lift of the left (support) arm after convergence, m (§5.5: 0.025).
    pub support_arm_lift: f64,
    /// Final move along the plane normal towards the object, m (§5.5: 0.030).
    pub approach: f64,
    /// The closed hand raised along the plane normal before sitting up, m. Ours: 0 (the
    /// thesis sits up at once). The rigid-body robot's kneeling sit-up swings the hand
    /// forward along the floor and drags a held cube out of it (`assets/params.toml`).
    #[cfg_attr(feature = "std", serde(default))]
    pub raise_after_close: f64,
    /// The thumb tip in the hand frame, m (Table 2.3, mean of experiments 1–4).
    pub thumb_in_hand: [f64; 3],
    /// Start of the servo in the motion plane, as (x, y) along the right sole's axes from the
    /// right sole, m (ours: (0.27, −0.01), 8 cm behind where p_o puts the cube).
    pub start_xy: [f64; 2],
    /// Servo the thumb again after §5.5's roll by −Φ, before the support arm lifts (ours:
    /// false, the thesis's one servo run). The roll turns the thumb about the wrist's axis, by
    /// 26–39 mm in the kinematic world and 40–90 mm in the dynamic one, whose bowed arm reaches
    /// the motion plane with Φ of 1.0–1.5 rad (`crates/nao-sim/examples/servo_trace.rs`); a
    /// second run from the same s* and L̂⁻¹ brings it back (measured: the thumb ends 16–32 mm
    /// from s*'s floor point instead of 40–90 mm; the kinematic world, tuned with the roll's
    /// shift in `params_sim.toml`'s offset, then gets 44 of 50 instead of 46).
    #[cfg_attr(feature = "std", serde(default))]
    pub servo_after_roll: bool,
}

/// Checking the hand after sitting up (§5.5).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct HandCheckParams {
    /// Minimum saturation of a cube pixel (ours: 120).
    pub min_saturation: u8,
    /// Minimum blob area inside the hand region, px (ours: 150; §5.7 lowered it after
    /// "hand is empty" misdetections).
    pub min_area: u32,
    /// Half-size of the image region around the projected hand, px (ours: 60), used when
    /// `region_cube_sizes` is 0.
    pub region_half_size: u16,
    /// Edge of the cube, m (ours: 0.05, the simulated cube, `assets/sim.toml` `[cubes] size`;
    /// the thesis gives no size). With the thumb tip's depth it gives the apparent size a cube
    /// held at the hand must have (`fx · cube_size / depth` px), which scales the two below.
    #[cfg_attr(feature = "std", serde(default = "HandCheckParams::default_cube_size"))]
    pub cube_size: f64,
    /// When > 0, the region's half-size is this many apparent cube edges at the thumb tip's
    /// depth instead of `region_half_size` (ours: 0.6, 58 px at both sit-ups' 0.19–0.20 m):
    /// the region follows the hand's own extent in the image, not a fixed box.
    #[cfg_attr(feature = "std", serde(default = "HandCheckParams::default_region_cube_sizes"))]
    pub region_cube_sizes: f64,
    /// A held cube's blob covers at least this fraction of one cube face's apparent area at
    /// the thumb tip's depth, `(fx · cube_size / depth)²` (ours: 0.2). Measured in the region
    /// above (kinematic sit-ups, flat and kneeling): a held cube 0.6–0.7 of a face, a missed
    /// cube lying on the floor below the hand 0.02–0.07 (it lies farther and mostly outside
    /// the region). 0: `min_area` alone, the thesis's check.
    #[cfg_attr(feature = "std", serde(default = "HandCheckParams::default_min_face_fraction"))]
    pub min_face_fraction: f64,
    /// A held cube's blob centroid lies within this many apparent cube edges of the thumb
    /// tip's pixel (ours: 0.45; measured: a held cube 0.28–0.36 in the kinematic sit-ups; a
    /// missed cube on the floor, its part inside the region, 0.6–0.75 below the hand there and
    /// 0.55 beyond it in the rigid-body kneel, seed 4, where its 2322 px pass the area). The
    /// cube touches the thumb tip, so its centre lies within about half an edge of it. 0: no
    /// limit.
    #[cfg_attr(feature = "std", serde(default = "HandCheckParams::default_max_centroid_offset"))]
    pub max_centroid_offset: f64,
    /// When > 0, a held cube must also keep the closed hand at least this open, from the
    /// hand's position sensor (`RHand`, 0 closed, 1 open; [`crate::robot::SensedState`]).
    /// Ours (the thesis's check is the image alone): the fingers of a hand closed on a cube
    /// stop on it, while a hand that closed on nothing reaches its closed stop, whatever the
    /// camera sees beside it (a missed cube lying at the hand, or on the floor beyond it,
    /// passes the image tests: issue 12, session 15). 0 (the default): not used; the
    /// kinematic world's hand closes fully around its box-test grasp, so it needs 0.
    #[cfg_attr(feature = "std", serde(default))]
    pub min_hand_opening: f64,
}

impl HandCheckParams {
    /// [`HandCheckParams::cube_size`]'s default (for parameter files without it).
    pub const fn default_cube_size() -> f64 {
        0.05
    }
    /// [`HandCheckParams::region_cube_sizes`]'s default.
    pub const fn default_region_cube_sizes() -> f64 {
        0.6
    }
    /// [`HandCheckParams::min_face_fraction`]'s default.
    pub const fn default_min_face_fraction() -> f64 {
        0.2
    }
    /// [`HandCheckParams::max_centroid_offset`]'s default.
    pub const fn default_max_centroid_offset() -> f64 {
        0.45
    }
}

/// Retries and time bounds of the state machine (§5.7; the bounds are ours).
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct MachineParams {
    /// Grasp attempts before giving up (§5.7: 3).
    pub max_attempts: u32,
    /// Frames without the cube before it counts as lost while walking (ours: 20, ≈ 1.3 s at 15 Hz).
    pub lost_frames: u32,
    /// Searches (§5.1, from its first pose) after the cube is lost while walking or fine
    /// positioning (§5.3, e.g. after a failed grasp knocked it away: ch. 5 repeats "the whole
    /// pick up procedure"); once they are used up, a loss — or a search after one that finds
    /// no cube — fails the trial as "lost cube during walking" (Table 5.2). Assumption (ours:
    /// 1): the thesis does not say what its walk did on losing the cube; Table 5.2 only counts
    /// the trials it ended.
    pub walk_searches: u32,
    /// Longest walk before the cube counts as pushed away — the thesis's "never ending walk" (ours: 90 s).
    pub walk_timeout_s: f64,
    /// Longest recorded motion (bow down, sit up, stand up) or walk-to step (ours: 20 s).
    pub motion_timeout_s: f64,
    /// Longest search, including body turns (ours: 120 s).
    pub search_timeout_s: f64,
    /// The cube counts as pushed away when its measured position jumps by more than this
    /// between two fine-positioning looks, m (ours: 0.10 m).
    pub pushed_jump: f64,
    /// The hottest joint's temperature ([`SensedState::max_joint_temperature`], °C) above
    /// which the robot does not start a bow: once fine positioning has reached `p_o` it stands
    /// in [`StateKind::Cool`] until its joints have cooled to this, then bows. §5.7's remedy for
    /// its fall ("The case where Nao fell should be overcome by paying attention, that the
    /// temperature of Nao's joints is not too hot"), which its controller did not have: 0 = no
    /// check, the thesis's (files without the key get 0).
    ///
    /// [`SensedState::max_joint_temperature`]: crate::robot::SensedState::max_joint_temperature
    /// [`StateKind::Cool`]: crate::machine::StateKind::Cool
    #[cfg_attr(feature = "std", serde(default))]
    pub max_bow_temperature: f64,
    /// Longest wait in [`StateKind::Cool`], s (ours: 600 s, longer than the housing's cooling
    /// time constant, so that only a robot that cannot cool — a room hotter than the limit —
    /// times out).
    ///
    /// [`StateKind::Cool`]: crate::machine::StateKind::Cool
    #[cfg_attr(feature = "std", serde(default = "MachineParams::default_cool_timeout_s"))]
    pub cool_timeout_s: f64,
}

impl MachineParams {
    /// [`MachineParams::cool_timeout_s`]'s default (for parameter files without it).
    pub fn default_cool_timeout_s() -> f64 {
        600.0
    }
}

/// All control parameters.
#[derive(Copy, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "std", derive(Serialize, Deserialize), serde(deny_unknown_fields))]
pub struct ControlParams {
    /// Head tracking.
    pub head: HeadParams,
    /// Walk velocity and stopping.
    pub walk: WalkParams,
    /// Tracked frames at rest (a table older files lack: its defaults then).
    #[cfg_attr(feature = "std", serde(default))]
    pub track: TrackParams,
    /// Search.
    pub search: SearchParams,
    /// Fine positioning.
    pub fine: FinePositionParams,
    /// Grasp.
    pub grasp: GraspParams,
    /// Hand check.
    pub hand_check: HandCheckParams,
    /// State machine.
    pub machine: MachineParams,
}

impl Default for ControlParams {
    fn default() -> Self {
        Self {
            head: HeadParams {
                gain_yaw: 0.9,
                gain_pitch: 0.4,
                target_px: [160.0, 80.0],
                yaw_limits: [-2.0857, 2.0857],
                pitch_limits: [-0.6720, 0.5149],
                max_step: HeadParams::default_max_step(),
                max_step_widths: HeadParams::default_max_step_widths(),
            },
            walk: WalkParams {
                c_theta: 0.8,
                c_x: 5.0,
                c_md: 0.43,
                stop_theta: 0.02,
                stop_x: 0.21,
                stop_steps: 10,
            },
            track: TrackParams::default(),
            search: SearchParams {
                pitches: [-0.4363, 0.0, 0.4363],
                yaws: [-1.047, -0.524, 0.0, 0.524, 1.047],
                body_rotations: [2.0, 2.0, 0.0],
                min_area: 500,
                min_saturation: 120,
                settle_s: 0.3,
            },
            fine: FinePositionParams {
                target: [0.35, -0.06],
                tolerance: 0.015,
                max_step: 0.06,
                max_iterations: 12,
                head_pitch: 0.5,
            },
            grasp: GraspParams {
                lambda: 0.25,
                period_s: 0.3,
                error_threshold_px: 5.0,
                max_steps: 40,
                motion_plane_height: 0.075,
                target_offset_px: [3.0, 40.0],
                interaction_inverse: [[-0.001291, 0.0004441], [-0.0003545, -0.0007072]],
                support_arm_lift: 0.025,
                approach: 0.030,
                raise_after_close: 0.0,
                thumb_in_hand: [0.00295, -0.00305, -0.04205],
                start_xy: [0.27, -0.01],
                servo_after_roll: false,
            },
            hand_check: HandCheckParams {
                min_saturation: 120,
                min_area: 150,
                region_half_size: 60,
                cube_size: HandCheckParams::default_cube_size(),
                region_cube_sizes: HandCheckParams::default_region_cube_sizes(),
                min_face_fraction: HandCheckParams::default_min_face_fraction(),
                max_centroid_offset: HandCheckParams::default_max_centroid_offset(),
                min_hand_opening: 0.0,
            },
            machine: MachineParams {
                max_attempts: 3,
                lost_frames: 20,
                walk_searches: 1,
                walk_timeout_s: 90.0,
                motion_timeout_s: 20.0,
                search_timeout_s: 120.0,
                pushed_jump: 0.10,
                max_bow_temperature: 0.0,
                cool_timeout_s: MachineParams::default_cool_timeout_s(),
            },
        }
    }
}

mod validate;

#[cfg(feature = "std")]
mod io;

#[cfg(test)]
mod tests;
