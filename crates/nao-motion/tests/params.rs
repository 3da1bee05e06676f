//! The parameter structs load from TOML with the `serde` feature (as nao-sim will load them
//! from `assets/*.toml`). Run with `cargo test -p nao-motion --features serde`.
#![cfg(feature = "serde")]

use nao_motion::keyframes::Keyframe;
use nao_motion::walk::{WalkEngine, WalkParams};

#[test]
fn walk_params_round_trip_through_toml() {
    let p = WalkParams::default();
    let text = toml::to_string(&p).expect("serialize");
    assert!(text.contains("step_period = 0.5"), "{text}");
    let back: WalkParams = toml::from_str(&text).expect("deserialize");
    assert_eq!(back, p);
    // an edited file builds an engine, and a bad value is named
    let fast: WalkParams = toml::from_str(&text.replace("step_period = 0.5", "step_period = 0.42")).unwrap();
    assert!(WalkEngine::new(fast).is_ok());
    let bad: WalkParams = toml::from_str(&text.replace("step_period = 0.5", "step_period = 0.9")).unwrap();
    assert!(format!("{:?}", WalkEngine::new(bad).err()).contains("step_period"));
}

#[test]
fn keyframes_of_26_joints_round_trip() {
    let k = Keyframe { time: 1.5, positions: [0.25; 26] };
    let text = toml::to_string(&k).expect("serialize");
    let back: Keyframe<26> = toml::from_str(&text).expect("deserialize");
    assert_eq!(back, k);
}
