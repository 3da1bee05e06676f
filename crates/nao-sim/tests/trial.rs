//! Closed-loop trials: the controller of nao-control drives the simulated Nao through the
//! Robot trait, seeing only rendered frames.

use nao_control::ControlParams;
use nao_sim::trial::{run_trial, RobotKind, TrialSetup};

#[test]
fn a_cube_in_front_is_picked_up() {
    let setup = TrialSetup { seed: 3, robot: RobotKind::Nominal, robot_pose: [0.0, 0.0, 0.0], cube: (0.6, 0.1, "blue".into()), time_limit: 300.0 };
    let r = run_trial(&setup, &ControlParams::default(), None);
    for t in &r.transitions {
        eprintln!("{:7.2} s  {:?} -> {:?} (attempt {})", t.time, t.from, t.to, t.attempt);
    }
    eprintln!("{r:?}");
    assert!(r.success, "{:?}", r.failure_reason);
}
