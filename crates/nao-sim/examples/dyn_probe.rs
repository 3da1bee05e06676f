//! Measures the dynamic Nao standing: `cargo run --release -p nao-sim --example dyn_probe --
//! [seconds] [dt] [iterations] [kp] [kd] [push N·s]`. Prints drift, tilt, end velocities, the
//! FSR sum against the weight, and the cost per physics step. `DT`, `IT` and `PGS` in the
//! environment override the solver settings (`common::solver_from_env`).

mod common;

use nalgebra::{Isometry3, Vector3};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;
use std::time::Instant;

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let get = |i: usize, d: f64| a.get(i).copied().unwrap_or(d);
    let secs = get(0, 10.0);
    let mut params = DynamicParams {
        dt: get(1, 0.002),
        iterations: get(2, 8.0) as usize,
        kp: get(3, 200.0),
        kd: get(4, 0.1),
        friction: get(6, 0.7),
        warmstart_joints: get(7, 0.0) > 0.5,
        coulomb_friction: get(8, 0.0) > 0.5,
        contact_recycling: get(9, 1.0) > 0.5,
        friction_in_bias_pass: get(10, 1.0) > 0.5,
        multibody: get(11, 0.0) > 0.5,
        pgs_iterations: get(13, 1.0) as usize,
        ..DynamicParams::default()
    };
    common::solver_from_env(&mut params);
    let push = get(5, 0.0);
    let model = RobotModel::nao_v33();
    let q = standing(&model);
    let mut world = room_world(&params, 1.0).expect("world");
    if let Some(f) = a.get(12) {
        world.integration_parameters.static_contact_softness.natural_frequency = *f as f32;
        world.integration_parameters.contact_softness.natural_frequency = *f as f32 / 2.0;
    }
    let mut nao =
        DynamicNao::insert(&mut world, &model, params.clone(), &q, &Isometry3::identity(), 1).expect("nao");
    nao.set_targets(&q).expect("targets");
    let cycles = (secs / params.cycle).round() as usize;
    let settle = (1.0 / params.cycle) as usize;
    let mut start = None;
    let mut sole0 = None;
    let mut max_v_last: f64 = 0.0;
    let mut max_tilt: f64 = 0.0;
    let t0 = Instant::now();
    for c in 0..cycles {
        if c == settle {
            start = Some(nao.torso_pose(&world).expect("pose"));
            sole0 = Some(nao.link_poses(&world).expect("links")[model.link("l_sole").expect("sole")]);
            if push > 0.0 {
                nao.push(&mut world, Vector3::new(push, 0.0, 0.0)).expect("push");
            }
        }
        nao.cycle(&mut world).expect("cycle");
        if c > settle && ((c - settle).is_multiple_of(1000) || (c < 600 && c.is_multiple_of(50))) {
            if let (Some(s0), Some(t0)) = (sole0, start) {
                let sl = nao.link_poses(&world).expect("links")[model.link("l_sole").expect("sole")];
                let t = nao.torso_pose(&world).expect("pose");
                println!(
                    "  t {:.0} s: sole {:.3?} torso {:.3?} mm",
                    c as f64 * params.cycle,
                    ((sl.translation.vector - s0.translation.vector) * 1e3).as_slice(),
                    ((t.translation.vector - t0.translation.vector) * 1e3).as_slice()
                );
            }
        }
        let s = nao.sensors();
        max_tilt = max_tilt.max((s.roll.cos() * s.pitch.cos()).acos());
        if c + 200 >= cycles {
            let (v, w) = nao.torso_velocity(&world).expect("vel");
            max_v_last = max_v_last.max(v.norm() + 0.1 * w.norm());
        }
    }
    let el = t0.elapsed().as_secs_f64();
    let robot = nao.bodies().colliders();
    let self_contacts = world
        .contact_pairs()
        .filter(|p| {
            p.has_any_active_contact() && robot.contains(&p.collider1) && robot.contains(&p.collider2)
        })
        .count();
    println!("robot self-contacts at the end: {self_contacts}");
    let name = |c: rapier3d::prelude::ColliderHandle| {
        let b = world.colliders[c].parent().expect("attached");
        let k = nao.bodies().handles().iter().position(|h| *h == b).expect("robot body");
        model.links()[nao.bodies().body_links()[k]].name.clone()
    };
    for p in world.contact_pairs().filter(|p| p.has_any_active_contact()) {
        if robot.contains(&p.collider1) && robot.contains(&p.collider2) {
            let (mut dist, mut impulse) = (f32::INFINITY, 0.0f32);
            for m in p.solver_manifolds() {
                for c in &m.points {
                    dist = dist.min(c.dist);
                    impulse += c.data.impulse;
                }
            }
            println!(
                "  {} – {}: min distance {:.4} m, normal force {:.3} N",
                name(p.collider1),
                name(p.collider2),
                dist,
                impulse / params.dt as f32
            );
        }
    }
    let steps = cycles * params.substeps();
    let end = nao.torso_pose(&world).expect("pose");
    let start = start.unwrap_or(end);
    let (com, mass) = nao.center_of_mass(&world).expect("com");
    let sole1 = nao.link_poses(&world).expect("links")[model.link("l_sole").expect("sole")];
    if let Some(s0) = sole0 {
        let d = sole1.translation.vector - s0.translation.vector;
        let dt = end.translation.vector - start.translation.vector;
        let r1 = nao.link_poses(&world).expect("links")[model.link("r_sole").expect("sole")];
        println!(
            "left sole moved {:.3?} mm, right sole at {:.3?} mm, torso moved {:.3?} mm",
            (d * 1e3).as_slice(),
            (r1.translation.vector * 1e3).as_slice(),
            (dt * 1e3).as_slice()
        );
    }
    let s = nao.sensors();
    let enc_err = nao
        .joint_angles(&world)
        .expect("angles")
        .iter()
        .zip(&s.encoders)
        .map(|(a, e)| (a - e).abs())
        .fold(0.0, f64::max);
    let track = nao
        .joint_angles(&world)
        .expect("angles")
        .iter()
        .zip(&q)
        .map(|(a, e)| (a - e).abs())
        .fold(0.0, f64::max);
    println!(
        "{secs} s dt {} it {} kp {} kd {}: drift {:.3} mm (z {:.3} mm), torso z {:.4}, max tilt {:.4}, \
         max v last 2 s {:.2e}, fsr {:.3} N (L {:.2} R {:.2}) vs weight {:.3} N, com z {:.4}, \
         enc err {:.2e}, track err {:.4}, fallen {}, {:.1} µs/step, RTF {:.1}",
        params.dt,
        params.iterations,
        params.kp,
        params.kd,
        (end.translation.vector - start.translation.vector).norm() * 1e3,
        (end.translation.z - start.translation.z) * 1e3,
        end.translation.z,
        max_tilt,
        max_v_last,
        s.fsr_total(),
        s.foot_total(0),
        s.foot_total(1),
        mass * params.gravity,
        com.z,
        enc_err,
        track,
        nao.fallen(),
        el / steps as f64 * 1e6,
        secs / el
    );
}
