//! The fuzz targets' bodies on stable: every file of `fuzz/corpus/TARGET/` (the seeds) and
//! `fuzz/regressions/TARGET/` (every input that once crashed, kept after its fix) goes through
//! `nao_sim::fuzzing::TARGET`, exactly what `cargo fuzz run TARGET` runs. A panic is a crash.

use nao_sim::fuzzing::TARGETS;
use std::path::PathBuf;

fn fuzz_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz")
}

/// The files of `fuzz/KIND/TARGET`, sorted (hidden files skipped).
fn inputs(kind: &str, target: &str) -> Vec<PathBuf> {
    let dir = fuzz_dir().join(kind).join(target);
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(&dir).map(|d| d.flatten().map(|e| e.path()).collect()).unwrap_or_default();
    files.retain(|p| p.is_file() && !p.file_name().is_some_and(|n| n.to_string_lossy().starts_with('.')));
    files.sort();
    files
}

#[test]
fn every_corpus_and_regression_input_runs_without_a_crash() {
    // the tracker's and labeller's fixed buffers are built on the stack first: a large one
    let worker = std::thread::Builder::new().stack_size(64 << 20).spawn(|| {
        let mut ran = Vec::new();
        for (name, body) in TARGETS {
            let files = [inputs("corpus", name), inputs("regressions", name)].concat();
            assert!(!files.is_empty(), "fuzz/corpus/{name} has seeds");
            for f in &files {
                let data = std::fs::read(f).unwrap();
                body(&data);
            }
            ran.push((name, files.len()));
        }
        ran
    });
    let ran = worker.unwrap().join().expect("no input crashes its target");
    eprintln!("inputs run per target: {ran:?}");
    assert_eq!(ran.len(), TARGETS.len());
}

#[test]
fn every_target_has_a_cargo_fuzz_file() {
    for (name, _) in TARGETS {
        let file = fuzz_dir().join("fuzz_targets").join(format!("{name}.rs"));
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        assert!(text.contains(&format!("nao_sim::fuzzing::{name}(data)")), "{}", file.display());
    }
}

/// Writes the MCAP seed `fuzz/corpus/mcap/seed-trial-1s.mcap`: the first second of a trial
/// (`cargo test --release -p nao-sim --test fuzz_regressions -- --ignored`).
#[test]
#[ignore]
fn write_the_mcap_seed() {
    use nao_sim::trial::{run_trial_in, world_of, RobotKind, TrialSetup};
    let setup = TrialSetup::random(1, RobotKind::Nominal);
    let mut world = world_of(&setup, &nao_sim::world::SimParams::kinematic()).unwrap();
    let path = fuzz_dir().join("corpus/mcap/seed-trial-1s.mcap");
    let params = nao_control::ControlParams::default();
    nao_sim::record::record_to(&path, |rec| {
        rec.image_period = 1e9;
        run_trial_in(&mut world, &params, Some(rec), 1.0)
    })
    .unwrap();
    let log = nao_sim::record::read_log(&std::fs::read(&path).unwrap()).unwrap();
    assert!(!log.states.is_empty());
}
