//! The engine's walk-to (ALMotion's `moveTo`): footsteps planned from the remaining way end the
//! walk at the goal, whatever the preview's latency, with the feet together; a velocity command
//! converted from the same distance over a fixed time overshoots by the steps already planned.

use nao_motion::walk::{
    Pose2, Support, WalkCommand, WalkEngine, WalkError, WalkInput, WalkOutput, WalkParams,
};

fn standing() -> WalkInput {
    WalkInput::default()
}

/// The feet's midpoint and mean yaw.
fn midpoint(o: &WalkOutput) -> Pose2 {
    let (l, r) = (o.left_foot.pose, o.right_foot.pose);
    Pose2::new((l.x + r.x) / 2.0, (l.y + r.y) / 2.0, (l.theta + r.theta) / 2.0)
}

/// Runs until the engine stands again (at most `seconds`), returning the last output.
fn until_standing(e: &mut WalkEngine, seconds: f64) -> WalkOutput {
    let mut last = e.cycle(&standing()).expect("cycle");
    for _ in 0..(seconds / 0.01) as usize {
        last = e.cycle(&standing()).expect("cycle");
        if !last.walking && !e.walking_to() {
            break;
        }
    }
    last
}

#[test]
fn a_walk_to_ends_at_its_goal_with_the_feet_together() {
    for goal in [
        Pose2::new(0.06, 0.0, 0.0),
        Pose2::new(0.013, 0.0, 0.0),
        Pose2::new(-0.05, 0.0, 0.0),
        Pose2::new(0.03, -0.025, 0.0),
        Pose2::new(0.02, 0.04, 0.3),
    ] {
        let mut e = WalkEngine::new(WalkParams::default()).expect("engine");
        for _ in 0..50 {
            e.cycle(&standing()).expect("cycle");
        }
        let start = midpoint(&e.cycle(&standing()).expect("cycle"));
        e.walk_to(goal).expect("a finite goal");
        assert!(e.walking_to());
        let last = until_standing(&mut e, 10.0);
        assert!(!last.walking && last.support == Support::Double, "{goal:?}: still walking");
        let got = start.inverse().compose(&midpoint(&last));
        let err = (got.x - goal.x).hypot(got.y - goal.y);
        assert!(err < 0.003 && (got.theta - goal.theta).abs() < 0.011, "{goal:?}: walked {got:?}");
        let (l, r) = (last.left_foot.pose, last.right_foot.pose);
        assert!((r.inverse().compose(&l).y - 0.095).abs() < 1e-9, "{goal:?}: feet apart");
    }
}

#[test]
fn a_converted_velocity_overshoots_where_the_walk_to_does_not() {
    // the velocity a walk-to of 6 cm converts to, for the time it takes at full speed: the
    // plan already holds the steps of the next 0.8 s when the command stops
    let mut e = WalkEngine::new(WalkParams::default()).expect("engine");
    let start = midpoint(&e.cycle(&standing()).expect("cycle"));
    let go = WalkInput { command: WalkCommand::new(1.0, 0.0, 0.0), ..WalkInput::default() };
    for _ in 0..((0.06 / 0.08) / 0.01) as usize {
        e.cycle(&go).expect("cycle");
    }
    let got = start.inverse().compose(&midpoint(&until_standing(&mut e, 10.0)));
    assert!(got.x > 0.075, "the converted velocity walked {got:?}");
}

#[test]
fn a_non_finite_goal_is_refused_and_a_cancel_stops_the_walk() {
    let mut e = WalkEngine::new(WalkParams::default()).expect("engine");
    assert_eq!(e.walk_to(Pose2::new(f64::NAN, 0.0, 0.0)), Err(WalkError::InvalidParameter("walk_to goal")));
    assert!(!e.walking_to());
    e.walk_to(Pose2::new(1.0, 0.0, 0.0)).expect("goal");
    for _ in 0..100 {
        e.cycle(&standing()).expect("cycle");
    }
    e.cancel_walk_to();
    let last = until_standing(&mut e, 10.0);
    let got = midpoint(&last);
    assert!(!last.walking && got.x < 0.2, "cancelled at {got:?}");
}
