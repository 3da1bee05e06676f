//! # nao-sim — the simulated Nao V3.3 in its room
//!
//! Planned (issues 5 and 6): the rapier rigid-body Nao loaded from `assets/nao_v33.urdf`,
//! rendered YUYV camera frames, walking, grasping, experiments and MCAP logs, implementing
//! nao-control's robot trait. Not built yet: today this crate only hosts the `naopick`
//! demo binary, which prints the thesis's camera geometry and runs the tracker on a
//! synthetic frame.
