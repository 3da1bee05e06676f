//! Plays bow → hold → sit up → stand up on the dynamic robot and logs the centre of mass's
//! margin in the support polygon (issue 12 step 3). `dyn_bow [cycles] [kinematic]`.
use nalgebra::Isometry3;
use nao_sim::dynamic::motion::{self, Motion};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cycles: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(1);
    let kinematic = args.iter().any(|a| a == "kinematic");
    let model = RobotModel::nao_v33();
    let params = DynamicParams::default();
    let mut world = room_world(&params, 2.0).unwrap();
    let q = standing(&model);
    let mut nao = DynamicNao::insert(&mut world, &model, params, &q, &Isometry3::identity(), 1).unwrap();
    nao.set_targets(&q).unwrap();
    motion::play(&mut world, &mut nao, &Motion::new(q.clone(), vec![]), 1.0, |_, _| {}).unwrap();
    let start = nao.torso_pose(&world).unwrap();
    nao.set_fall_manager(false);
    let verbose = args.iter().any(|a| a == "v");
    for c in 0..cycles {
        for (name, hold) in [("bow", 5.0), ("sit", 1.0), ("stand", 1.0)] {
            let from = nao.setpoints();
            let m = match name {
                "bow" if kinematic => Motion::new(from, vec![(4.0, nao_sim::world::bowed(&model))]),
                "bow" => motion::bow_down(&model, from),
                "sit" => motion::sit_up(&model, from),
                _ => motion::stand_up(&model, from),
            };
            let mut worst = (f64::INFINITY, 0.0);
            let mut last = None;
            let names = |s: &nao_sim::dynamic::support::Support,
                         world: &rapier3d::prelude::PhysicsWorld,
                         nao: &DynamicNao| {
                let mut v: Vec<String> = s
                    .contacts
                    .iter()
                    .map(|k| {
                        let l = nao_sim::dynamic::support::collider_link(world, nao, k.collider).unwrap_or(0);
                        model.links()[l].name.clone()
                    })
                    .collect();
                v.sort();
                v.dedup();
                v.join(",")
            };
            let mut log = Vec::new();
            motion::play(&mut world, &mut nao, &m, hold, |t, s| {
                if verbose && ((t * 100.0).round() as usize).is_multiple_of(25) {
                    log.push((t, s.margin, s.com));
                }
                if s.margin < worst.0 {
                    worst = (s.margin, t);
                }
                last = Some(s.clone());
            })
            .unwrap();
            let s = last.unwrap();
            for (t, m, com) in &log {
                println!("  {t:.2} s margin {m:.4} com ({:.3}, {:.3}, {:.3})", com.x, com.y, com.z);
            }
            if verbose {
                println!("  contacts: {}", names(&s, &world, &nao));
            }
            let tp = nao.torso_pose(&world).unwrap();
            let nonsole: f64 = s
                .contacts
                .iter()
                .filter(|k| !nao.bodies().sole_colliders().contains(&k.collider))
                .map(|k| k.force)
                .sum();
            let total: f64 = s.contacts.iter().map(|k| k.force).sum();
            println!(
                "cycle {c} {name}: worst margin {:.4} m at {:.2} s, end margin {:.4}, fallen {}, torso ({:.3}, {:.3}, {:.3}), non-sole load {:.1} of {:.1} N, {} contacts",
                worst.0, worst.1, s.margin, nao.fallen(), tp.translation.x, tp.translation.y, tp.translation.z, nonsole, total, s.contacts.len()
            );
        }
    }
    let end = nao.torso_pose(&world).unwrap();
    println!("torso moved {:.4} m", (end.translation.vector - start.translation.vector).xy().norm());
}
