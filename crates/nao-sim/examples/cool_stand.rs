//! Measurement: what heats while the robot stands at `p_o` waiting for its joints to cool
//! (state Cool, `machine.max_bow_temperature`). `cool_stand [SEED] [SECONDS]` (defaults 3, 120)
//! runs a trial of the rigid-body robot with the robot's parameters and a bow limit below the
//! start temperature, so that it stands in Cool from the first `p_o` on, and prints every 10 s
//! the six hottest motors (housing, winding, °C) and their target − angle, rad.
use nao_control::robot::Robot;
use nao_control::{ControlParams, PickUp, StateKind, Transition};
use nao_sim::trial::{run_trial_in, world_of, Observer, RobotKind, TrialSetup};
use nao_sim::world::{SimParams, Temperatures, World};

struct Print(f64);
impl Observer for Print {
    fn cycle(&mut self, w: &World, m: &PickUp, _t: Option<&Transition>) {
        if m.state() != StateKind::Cool || w.time() - self.0 < 10.0 {
            return;
        }
        self.0 = w.time();
        let Temperatures::Nodes { winding, housing, .. } = w.temperatures() else { return };
        let names: Vec<&str> = w.model.joints().iter().map(|j| j.name.as_str()).collect();
        let (q, target) = (w.body().joint_angles(), w.body().targets());
        let mut order: Vec<usize> = (0..housing.len()).collect();
        order.sort_by(|&a, &b| housing[b].total_cmp(&housing[a]));
        let row: Vec<String> = order[..6]
            .iter()
            .map(|&k| format!("{} {:.1}/{:.1} {:+.4}", names[k], housing[k], winding[k], target[k] - q[k]))
            .collect();
        println!("t {:6.1} max {:.1}  {}", w.time(), w.sensed().max_joint_temperature, row.join(" | "));
    }
}

fn main() {
    let arg = |i: usize, d: f64| std::env::args().nth(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (seed, seconds) = (arg(1, 3.0) as u64, arg(2, 120.0));
    let mut params = ControlParams::robot().expect("assets/params.toml");
    params.machine.max_bow_temperature = 30.0;
    params.machine.cool_timeout_s = seconds;
    let setup = TrialSetup::random(seed, RobotKind::Nominal);
    let mut w = world_of(&setup, &SimParams::default()).expect("world");
    let r = run_trial_in(&mut w, &params, Some(&mut Print(0.0)), seconds + 120.0);
    println!("{:?} after {:.1} s", r.failure_reason, r.duration_s);
}
