//! §5.7's remedy for its fall on the rigid-body robot (`machine.max_bow_temperature`, the
//! robot's file): a robot whose hottest joint reads above the limit at `p_o` stands in Cool
//! until its joints have cooled to it, then bows — the cooling is the motors' own, while the
//! robot stands; with the thesis's controller (no check) the same robot bows at once.
//! `cargo test --release -p nao-sim --test cool_before_bow`.

use nao_control::robot::Robot;
use nao_control::{ControlParams, PickUp, StateKind, Transition};
use nao_sim::trial::{run_trial, Observer, RobotKind, TrialSetup};
use nao_sim::world::{SimParams, Temperatures, World};

/// The sensed hottest joint at every transition, °C.
#[derive(Default)]
struct AtTransitions(Vec<(StateKind, StateKind, f64, f64)>);
impl Observer for AtTransitions {
    fn cycle(&mut self, w: &World, _m: &PickUp, t: Option<&Transition>) {
        if let Some(t) = t {
            self.0.push((t.from, t.to, t.time, w.sensed().max_joint_temperature));
        }
    }
}

fn trial(params: &ControlParams, start: f64) -> (nao_sim::trial::TrialResult, AtTransitions) {
    let mut setup = TrialSetup::random(3, RobotKind::Nominal);
    setup.start_temperatures = Some(Temperatures::All(start));
    let mut seen = AtTransitions::default();
    let r = run_trial(&setup, params, &SimParams::default(), Some(&mut seen)).unwrap();
    (r, seen)
}

#[test]
fn a_hot_robot_cools_standing_before_it_bows() {
    let robot = ControlParams::robot().unwrap();
    let limit = robot.machine.max_bow_temperature;
    assert!(limit > 0.0, "the robot's file checks the temperature");
    let (r, seen) = trial(&robot, limit + 4.0);
    let cool = seen.0.iter().find(|t| t.1 == StateKind::Cool).expect("a hot robot cools first");
    let bow = seen.0.iter().find(|t| t.1 == StateKind::BowDown).expect("then bows");
    eprintln!("into Cool at {:.1} s, {:.1} °C; BowDown at {:.1} s, {:.1} °C", cool.2, cool.3, bow.2, bow.3);
    assert_eq!((cool.0, bow.0), (StateKind::FinePosition, StateKind::Cool));
    assert!(cool.3 > limit && bow.3 <= limit, "{cool:?} {bow:?}");
    // the motors cool by their own physics: ~4 K from limit + 4 takes tens of seconds
    assert!(bow.2 - cool.2 > 20.0, "cooled in {:.1} s", bow.2 - cool.2);
    assert!(r.success, "{:?}", r.failure_reason);
    // the thesis's controller bows at once
    let (_, seen) = trial(&ControlParams::default(), limit + 4.0);
    assert!(seen.0.iter().all(|t| t.1 != StateKind::Cool));
}
