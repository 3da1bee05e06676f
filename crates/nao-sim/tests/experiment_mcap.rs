//! `naopick experiment --mcap`: one finished MCAP per finished trial beside `trials.jsonl`,
//! read back with the `mcap` crate; an interrupted run's MCAPs are finished or absent, and the
//! resumed run completes the set.

use nao_control::ControlParams;
use nao_sim::experiment::{run_experiment_trial, ExperimentSpec, ResultsDir};
use nao_sim::record::{record_to, PART_SUFFIX};
use nao_sim::trial::RobotKind;
use nao_sim::world::SimParams;

mod common;

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp("mcap", name)
}

/// The topics and message count of a finished MCAP (its summary and every message read back).
fn read_back(path: &std::path::Path) -> (Vec<String>, usize) {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a finished MCAP has a summary");
    let mut topics: Vec<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    topics.sort();
    let mut messages = 0;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        assert!(!m.expect("a valid message").data.is_empty());
        messages += 1;
    }
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count as usize, messages);
    (topics, messages)
}

fn parts_in(dir: &std::path::Path) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(PART_SUFFIX))
        .count()
}

#[test]
fn an_interrupted_recorded_experiment_resumes_with_every_mcap_finished() {
    let (p, s) = (ControlParams::default(), SimParams::kinematic());
    let spec = ExperimentSpec { mcap: true, ..ExperimentSpec::new(3, 5, RobotKind::Nominal, &p, &s) };
    let d = tmp("resume");
    let run = |dir: &ResultsDir, stop_after| {
        let trial = |i: usize, setup: &_| run_experiment_trial(setup, &p, &s, Some(&dir.mcap_path(i)));
        common::run_into(dir, &spec, &trial, 1, stop_after)
    };
    let dir = ResultsDir::open(&d, &spec, &p, &s).unwrap();
    let first = run(&dir, Some(1));
    assert!(first.interrupted && first.records.len() == 1);
    assert!(dir.mcap_path(0).exists() && !dir.mcap_path(1).exists());
    // a killed run's unfinished recording is removed when the folder is opened again
    std::fs::write(d.join(format!("trial-0001.mcap{PART_SUFFIX}")), b"\x89MCAP0\r\n").unwrap();
    let again = ResultsDir::open(&d, &spec, &p, &s).unwrap();
    assert_eq!(parts_in(&d), 0);
    let rest = run(&again, None);
    assert!(!rest.interrupted && rest.records.len() == 3);
    for (i, r) in rest.records.iter().enumerate() {
        assert!(r.error.is_none(), "{:?}", r.error);
        let (topics, messages) = read_back(&again.mcap_path(i));
        assert_eq!(topics, ["/camera/bottom", "/events", "/sim/events", "/state", "/tf"]);
        // one /state and one /tf message at least every camera period of the trial
        assert!(messages as f64 > 2.0 * r.duration_s * 15.0, "trial {i}: {messages} messages");
        // and the project's reader gives the trial back: its transitions and its end
        let log = nao_sim::record::read_log(&std::fs::read(again.mcap_path(i)).unwrap()).unwrap();
        assert_eq!(log.transitions, r.transitions);
        let last = log.states.last().expect("states");
        assert!((last.t - r.duration_s).abs() < 0.2, "last state at {} of {}", last.t, r.duration_s);
        assert!(log.images >= 1);
    }
    assert_eq!(parts_in(&d), 0);
    // a folder made without --mcap is another experiment
    let plain = ExperimentSpec::new(3, 5, RobotKind::Nominal, &p, &s);
    assert!(ResultsDir::open(&d, &plain, &p, &s).is_err());
}

#[test]
fn a_recording_that_panics_or_fails_leaves_no_file() {
    let d = tmp("panic");
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join("trial-0000.mcap");
    let prev = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let caught = std::panic::catch_unwind(|| {
        record_to(&path, |_rec| {
            assert_eq!(parts_in(&d), 1, "the recording is written as .part");
            panic!("injected fault in the trial");
        })
    });
    std::panic::set_hook(prev);
    assert!(caught.is_err());
    assert!(!path.exists() && parts_in(&d) == 0, "no MCAP, finished or not");
    // a recording that cannot be created is an error, not a panic
    let e = record_to(&d.join("no-such-dir").join("x.mcap"), |_| ()).unwrap_err();
    assert!(e.contains("no-such-dir"), "{e}");
    // and a finished one is renamed into place
    record_to(&path, |_| ()).unwrap();
    assert!(path.exists() && parts_in(&d) == 0);
    assert_eq!(read_back(&path).1, 0);
    // what is not an MCAP, or is cut short, is an error of the reader, not a panic
    let bytes = std::fs::read(&path).unwrap();
    assert!(nao_sim::record::read_log(b"not an mcap").is_err());
    assert!(nao_sim::record::read_log(&bytes[..bytes.len() / 2]).is_err());
}
