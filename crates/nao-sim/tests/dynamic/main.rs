//! The dynamic Nao (issue 12, step 1): standing still, pushes, foot force sensors, encoders.
//! Run in release: `cargo test --release -p nao-sim --test dynamic`.

#[path = "../common/mod.rs"]
mod common;

mod body;
mod pushes;
mod single_support;
mod standing;
