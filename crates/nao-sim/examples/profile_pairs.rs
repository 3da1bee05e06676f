//! Which collider pairs of the dynamic world ever come near each other (issue 12's speed):
//! the pairs the narrow phase tests but that never touch are the candidates for collision
//! filtering. `profile_pairs [SEED...]` (default seeds 1–3) runs the closed-loop trials of
//! `naopick trial --seed N --physics dynamic --params assets/params_sim.toml` and, at every
//! observation of the trial (every control step, at least every 2 ticks), reads for every
//! pair of colliders that the collision groups let interact (bodies not both fixed, not the
//! same body): whether rapier's narrow phase holds the pair, whether the pair has contact
//! points (within the prediction distance) or an active contact, and the two shapes' true
//! distance (parry's `distance`). It prints one row per pair of labels (model link, `floor`,
//! `wall`, `cube`), sorted by how often the narrow phase held it: observations held, with
//! points, touching, and the smallest distance seen over all trials (m).
//!
//! The observations are ~33 ms apart, so a pair could touch between two of them; a pair whose
//! smallest distance stays well above what a body moves in that time is far from contact.
//! `cargo run --release -p nao-sim --example profile_pairs -- 1 2 3`.
use std::collections::BTreeMap;

use nao_control::{ControlParams, PickUp, Transition};
use nao_sim::model::RobotModel;
use nao_sim::trial::{run_trial_in, world_of, Observer, RobotKind, TrialSetup};
use nao_sim::world::{PhysicsMode, SimParams, World};
use rapier3d::parry::query::distance;
use rapier3d::prelude::*;

#[derive(Default, Clone, Copy)]
struct PairStats {
    held: u64,
    points: u64,
    touching: u64,
    min_distance: f32,
    observed: u64,
}

struct Pairs {
    names: Vec<String>,
    stats: BTreeMap<(String, String), PairStats>,
}

fn label(w: &World, names: &[String], c: ColliderHandle) -> String {
    let p = w.physics();
    if let Some((_, l)) = p.robot_collider_links().iter().find(|(h, _)| *h == c) {
        return names[*l].clone();
    }
    let world = p.world();
    let parent = world.colliders.get(c).and_then(|c| c.parent()).and_then(|b| world.bodies.get(b));
    match parent {
        Some(b) if b.is_fixed() => {
            if world.colliders.get(c).is_some_and(|c| c.position().translation.z < 0.0) {
                "floor".into()
            } else {
                "wall".into()
            }
        }
        _ => "cube".into(),
    }
}

impl Observer for Pairs {
    fn cycle(&mut self, w: &World, _m: &PickUp, _t: Option<&Transition>) {
        let world = w.physics().world();
        let colliders: Vec<(ColliderHandle, &Collider)> = world.colliders.iter().collect();
        for (i, (h1, c1)) in colliders.iter().enumerate() {
            for (h2, c2) in &colliders[i + 1..] {
                if c1.parent() == c2.parent() || !c1.collision_groups().test(c2.collision_groups()) {
                    continue;
                }
                let fixed =
                    |c: &Collider| c.parent().and_then(|b| world.bodies.get(b)).is_some_and(|b| b.is_fixed());
                if fixed(c1) && fixed(c2) {
                    continue;
                }
                let (a, b) = (label(w, &self.names, *h1), label(w, &self.names, *h2));
                let key = if a <= b { (a, b) } else { (b, a) };
                let e = self
                    .stats
                    .entry(key)
                    .or_insert(PairStats { min_distance: f32::INFINITY, ..Default::default() });
                e.observed += 1;
                if let Some(pair) = world.narrow_phase.contact_pair(*h1, *h2) {
                    e.held += 1;
                    if pair.manifolds().iter().any(|m| !m.points.is_empty()) {
                        e.points += 1;
                    }
                    if pair.has_any_active_contact() {
                        e.touching += 1;
                    }
                }
                if let Ok(d) = distance(c1.position(), c1.shape(), c2.position(), c2.shape()) {
                    e.min_distance = e.min_distance.min(d.distance);
                }
            }
        }
    }
}

fn main() {
    let seeds: Vec<u64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let seeds = if seeds.is_empty() { vec![1, 2, 3] } else { seeds };
    let sim = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    let params = ControlParams::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/params_sim.toml"
    )))
    .expect("assets/params_sim.toml loads");
    let names = RobotModel::nao_v33().links().iter().map(|l| l.name.clone()).collect();
    let mut pairs = Pairs { names, stats: BTreeMap::new() };
    for &seed in &seeds {
        let setup = TrialSetup::random(seed, RobotKind::Nominal);
        let mut world = world_of(&setup, &sim).expect("the trial's world builds");
        let r = run_trial_in(&mut world, &params, Some(&mut pairs), setup.time_limit);
        println!("seed {seed}: {:.2} s, success {}, failure {:?}", r.duration_s, r.success, r.failure_reason);
    }
    let mut rows: Vec<_> = pairs.stats.iter().collect();
    rows.sort_by_key(|r| std::cmp::Reverse(r.1.held));
    println!(
        "{:<22} {:<22} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "a", "b", "observed", "held", "points", "touching", "min d"
    );
    for ((a, b), s) in rows {
        println!(
            "{a:<22} {b:<22} {:>9} {:>9} {:>9} {:>9} {:>8.4}",
            s.observed, s.held, s.points, s.touching, s.min_distance
        );
    }
}
