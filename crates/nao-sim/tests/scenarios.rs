//! Every named scenario has its expected outcome (what `naopick scenario NAME` checks).

use nao_sim::scenario::{find, scenario_params, Expected, SCENARIOS};
use nao_sim::world::SimParams;

#[test]
fn every_scenario_has_its_expected_outcome() {
    let params = scenario_params().expect("the compiled-in parameter files parse");
    let sim = SimParams::default();
    let mut failed = Vec::new();
    for s in &SCENARIOS {
        let run = s.run(&params, &sim).unwrap();
        let r = &run.result;
        eprintln!(
            "{:<16} expected {:?}: success {} attempts {} {:?} {:.1} s",
            s.name,
            s.expected,
            r.success,
            r.attempts,
            r.failure_reason.map(|f| f.name()),
            r.duration_s
        );
        if !run.passed {
            failed.push(s.name);
        }
    }
    assert!(failed.is_empty(), "scenarios without their expected outcome: {failed:?}");
}

#[test]
fn judging_tells_the_expected_outcome_from_others() {
    let params = scenario_params().unwrap();
    let empty = find("empty-room").unwrap();
    let run = empty.run(&params, &SimParams::default()).unwrap();
    assert!(run.passed);
    // the same run judged against another expectation fails
    let mut other = empty.clone();
    other.expected = Expected::SuccessBy(3);
    assert!(!other.judge(&run.result));
    other.expected = Expected::Fails(nao_sim::trial::Failure::Fell);
    assert!(!other.judge(&run.result));
    // and against a shorter time budget
    let mut short = empty.clone();
    short.time_limit = run.result.duration_s - 1.0;
    assert!(!short.judge(&run.result));
    assert!(find("no-such-scenario").unwrap_err().to_string().contains("empty-room"));
}
