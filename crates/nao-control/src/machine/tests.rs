use super::test_support::{inputs, machine_in, standing};
use super::*;

#[test]
fn a_fall_ends_any_state_and_stops_the_walk() {
    let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
    let mut sensed = standing(0.0, 0.0);
    sensed.fallen = true;
    let frame = FrameInfo { timestamp: 1.0, sequence: 1 };
    assert_eq!(m.vision_request(1.0, &sensed, Some(&frame)), VisionRequest::None);
    let out = m.step(&inputs(1.0, sensed, 1, Vision::None));
    assert_eq!(out.commands.get(0), Some(&Command::WalkVelocity { vx: 0.0, vy: 0.0, vtheta: 0.0 }));
    assert_eq!(
        out.transition,
        Some(Transition {
            from: StateKind::Walk,
            to: StateKind::Failed(FailureReason::Fell),
            time: 1.0,
            attempt: 1
        })
    );
    assert!(m.finished());
    assert_eq!(m.step(&inputs(2.0, sensed, 2, Vision::None)), CycleOutputs::default());
}

#[test]
fn time_bounds_fail_a_state_a_walk_counts_as_pushing_the_cube() {
    let walk_bound = ControlParams::default().machine.walk_timeout_s + 1.0;
    let mut m = machine_in(State::Walk(WalkState::new()), 0.0);
    let out = m.step(&inputs(walk_bound + 0.01, standing(0.0, 0.0), 1, Vision::None));
    assert_eq!(out.transition.map(|t| t.to), Some(StateKind::Failed(FailureReason::PushedCubeAway)));
    let motion_bound = ControlParams::default().machine.motion_timeout_s;
    let mut m = machine_in(State::SitUp, 0.0);
    assert_eq!(m.step(&inputs(motion_bound, standing(0.0, 0.0), 1, Vision::None)).transition, None);
    let out = m.step(&inputs(motion_bound + 0.01, standing(0.0, 0.0), 2, Vision::None));
    assert_eq!(out.transition.map(|t| t.to), Some(StateKind::Failed(FailureReason::Timeout("SitUp"))));
}
