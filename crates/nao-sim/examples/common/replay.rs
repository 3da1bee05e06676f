//! Replaying a trial of a `naopick experiment` run from its `trials.jsonl`
//! (`session_trial`, `grasp_attempts`): the set-up of trial I as the experiment made it, the
//! session's robot starting from trial I−1's recorded end temperatures.

use nao_sim::protocol::Protocol;
use nao_sim::trial::{RobotKind, TrialSetup};
use nao_sim::world::Temperatures;
use serde_json::Value;

/// The records of a `trials.jsonl` (a panic naming the file when it cannot be read or a line is
/// not a record).
pub fn read_trials(path: &str) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines().map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{path}: {e}"))).collect()
}

/// Trial `trial`'s record, the experiment's seed and the trial's set-up (`None` when the file
/// has no such trial): the experiment's seed from `trial_seed(seed, i) = seed·1 000 003 + i`,
/// the start temperatures from the previous record's `end_temperatures` as written (one node per
/// motor before 2026-12-18, two after), cooled over the protocol's rest by the world.
pub fn session_setup(records: &[Value], trial: usize) -> Option<(&Value, u64, TrialSetup)> {
    let find = |i: u64| records.iter().find(|v| v["trial"].as_u64() == Some(i));
    let this = find(trial as u64)?;
    let seed = this["seed"].as_u64()?;
    let experiment = (seed - trial as u64) / 1_000_003;
    let previous = (trial as u64).checked_sub(1).and_then(find);
    let temps =
        previous.and_then(|v| serde_json::from_value::<Temperatures>(v["end_temperatures"].clone()).ok());
    let setup = Protocol::default().setup(experiment, trial, RobotKind::Nominal, temps.as_ref());
    assert_eq!(setup.seed, seed, "trial {trial}: the protocol's seed is not the record's");
    Some((this, experiment, setup))
}
