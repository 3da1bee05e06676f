//! Replays one trial of a `naopick experiment` run from its `trials.jsonl` (issue 12 §3–4:
//! why a warm robot fails late in a session): trial I of experiment SEED starts from trial
//! I−1's recorded end temperatures (cooled over the protocol's rest, as the experiment does),
//! and the replay prints every transition with the hottest motors, and — at the first true
//! fall — the state, the time into it, and the five hottest motors with their derating.
//!
//! `session_trial <trials.jsonl> <trial index> <params.toml> <sim.toml>`
mod common;

use nalgebra::Vector3;
use nao_control::{ControlParams, PickUp, Transition};
use nao_sim::trial::{run_trial_in, world_of, Observer};
use nao_sim::world::{SimParams, World};

struct Replay {
    entered: f64,
    fell: bool,
    names: Vec<String>,
    derate: nao_sim::dynamic::ThermalParams,
}

impl Replay {
    fn hottest(&self, w: &World, n: usize) -> String {
        let Some(t) = w.body().motor_temperatures() else { return String::new() };
        let mut i: Vec<usize> = (0..t.len()).collect();
        i.sort_by(|a, b| t[*b].total_cmp(&t[*a]));
        i.iter()
            .take(n)
            .map(|&k| format!("{} {:.1} °C (×{:.2})", self.names[k], t[k], self.derate.derate(t[k])))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Observer for Replay {
    fn cycle(&mut self, w: &World, m: &PickUp, t: Option<&Transition>) {
        if let Some(t) = t {
            self.entered = t.time;
            println!(
                "{:7.2} {:?} -> {:?} (attempt {}); {}",
                t.time,
                t.from,
                t.to,
                m.attempt(),
                self.hottest(w, 3)
            );
        }
        if !self.fell && w.fallen() {
            self.fell = true;
            let p = w.torso_in_room();
            let tilt = (p.rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos();
            println!(
                "FELL at {:.2} s in {} (attempt {}), {:.2} s after entering it, tilt {tilt:.3} rad; {}",
                w.time(),
                m.state().name(),
                m.attempt(),
                w.time() - self.entered,
                self.hottest(w, 5)
            );
        }
    }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (Some(jsonl), Some(trial)) = (a.get(1), a.get(2).and_then(|s| s.parse::<usize>().ok())) else {
        eprintln!("session_trial <trials.jsonl> <trial index> <params.toml> <sim.toml>");
        std::process::exit(2);
    };
    let params = a.get(3).map(|p| ControlParams::load(std::path::Path::new(p)).unwrap()).unwrap_or_default();
    let sim = a.get(4).map(|p| SimParams::load(std::path::Path::new(p)).unwrap()).unwrap_or_default();
    let records = common::replay::read_trials(jsonl);
    let (this, experiment, setup) =
        common::replay::session_setup(&records, trial).expect("trial in the file");
    let mut w = world_of(&setup, &sim).unwrap();
    let names = w.model.joints().iter().map(|j| j.name.clone()).collect();
    let mut obs = Replay { entered: 0.0, fell: false, names, derate: sim.dynamic.thermal.clone() };
    println!("experiment {experiment} trial {trial}: start {:.1} °C", w.temperatures().max());
    let r = run_trial_in(&mut w, &params, Some(&mut obs), setup.time_limit);
    println!(
        "success {} attempts {} reason {:?} (recorded: {} {} {:?})",
        r.success,
        r.attempts,
        r.failure_reason.map(|f| f.name()),
        this["success"],
        this["attempts"],
        this["failure_reason"]
    );
}
