//! # nao-control — the controllers of the thesis, allocation-free
//!
//! Head tracking (eq. 4.1), the walk velocity law (eq. 4.2–4.3) and stop rule (§4.3.4), the
//! search pattern (§5.1), fine positioning (§5.3), IBVS of the virtual thumb (§3.4, §5.5,
//! eq. 2.28–2.29, 3.14–3.17), the pick-up state machine (§5, Fig. 5.1) and a fixed-period
//! cyclic executive with budgets sized for the Nao's 500 MHz Geode.
//!
//! The controller talks to a robot only through the [`robot::Robot`] trait, so the same code
//! drives nao-sim or a real Nao. The machine's cycle is a pure step from one context to its
//! outputs ([`PickUp::step`]: commands, transition, [`Event`]s with typed [`ControlError`]s);
//! [`PickUp::cycle`] runs it on a robot; [`executive::Controller`] runs it under the
//! fixed-period executive, as the trials do. `#![no_std]`, no `alloc`; the `std` feature adds TOML
//! loading of [`params::ControlParams`].
#![no_std]
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used)]

pub mod budget;
pub mod executive;
pub mod ibvs;
pub mod laws;
pub mod machine;
pub mod params;
pub mod robot;
pub mod scheduler;

pub use machine::{ControlError, Event, FailureReason, PickUp, StateKind, Transition};
pub use params::ControlParams;
pub use robot::{CameraFrame, CameraId, Motion, Robot, SensedState};
