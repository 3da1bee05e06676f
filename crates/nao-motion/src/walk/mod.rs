//! Walk.
pub mod preview;
