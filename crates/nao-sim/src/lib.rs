//! # nao-sim — the simulated Nao V3.3 in its room
//!
//! The robot model (`assets/nao_v33.urdf`, loaded with urdf-rs; forward kinematics of every
//! frame; right-arm IK), the camera renderer (YUYV frames through the calibrated lens), the
//! rapier3d contacts (cubes dynamic, feet and hand kinematic), the
//! simulated world implementing nao-control's `Robot` trait, and trials/experiments.
//! See the README for what is simulated and what is still simplified.

#![deny(missing_docs)]

pub mod dynamic;
pub mod experiment;
pub mod faults;
pub mod fuzzing;
pub mod model;
pub mod physics;
pub mod protocol;
pub mod record;
pub mod render;
pub mod scenario;
pub mod trial;
pub mod world;
