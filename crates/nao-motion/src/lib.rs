//! # nao-motion — the Nao V3.3's motion layer, allocation-free
//!
//! What ALMotion did on the thesis's Nao (DESIGN.md, "The robot's motion layer"): a walking
//! engine that turns a normalized walk velocity (vx, vy, vθ) ∈ [−1, 1]³ into leg joint targets
//! every 10 ms, with its own balance feedback, and a keyframe player for recorded motions.
//!
//! - [`dimensions`]: link offsets and leg joint ranges of the V3.3 (checked against the URDF).
//! - [`leg_ik`]: closed-form leg inverse and forward kinematics.
//! - [`walk`]: the walking engine (step planner, ZMP reference, cart-table preview control
//!   after Kajita et al. 2003, swing-foot trajectories, balance feedback).
//! - [`keyframes`]: a fixed-capacity keyframe player.
//!
//! `#![no_std]` and no `alloc`: all state is fixed-size; the per-cycle work is a fixed count of
//! operations (the preview gains come from a Riccati equation iterated a fixed number of times
//! at construction). Fallible functions return typed errors; none panics or returns NaN.
//! Parameter structs implement `serde` traits with the optional `serde` feature.
//!
//! ```
//! use nao_motion::walk::{WalkCommand, WalkEngine, WalkInput, WalkParams};
//! let mut params = WalkParams::default();
//! params.steps.step_period = 0.42; // the fastest step: 0.0952 m/s at vx = 1
//! let mut engine = WalkEngine::new(params).unwrap(); // solves the preview gains once
//! let input = WalkInput { command: WalkCommand::new(1.0, 0.0, 0.0), ..WalkInput::default() };
//! let mut out = engine.cycle(&input).unwrap();
//! for _ in 0..500 {
//!     out = engine.cycle(&input).unwrap(); // every 10 ms
//! }
//! assert!(out.walking && out.odometry.x > 0.3); // 5 s, less the 0.8 s start
//! let targets: [f64; 12] = out.joints(); // LHipYawPitch … RAnkleRoll
//! assert!(targets.iter().all(|q| q.is_finite()));
//! ```
#![cfg_attr(not(test), no_std)]
#![deny(missing_docs)]

pub mod dimensions;
pub mod keyframes;
pub mod leg_ik;
pub mod walk;

pub use leg_ik::{IkError, LegJoints, LegSide};
