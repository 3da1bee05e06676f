//! The torque the heat model heats with against the torque rapier's motors apply, for the
//! standing robot: `cargo run --release -p nao-sim --example motor_torque -- [dt] [iterations]
//! [pgs]`. Stands 4 s, then averages over the 5th second, per joint: the controller's
//! commanded torque `kp·error + kd·(rate error)` ([`DynamicNao::motor_torques`]), the heat
//! model's estimate (the same with `solver_stiffness_share`·kp) and the torque the motor's
//! row applied (its impulse over the solver substep, [`DynamicNao::applied_motor_torques`],
//! sampled after every physics step), and the RMS of the three over the joints.

use nalgebra::Isometry3;
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;

fn main() {
    let a: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let get = |i: usize, d: f64| a.get(i).copied().unwrap_or(d);
    let params = DynamicParams {
        dt: get(0, 0.002),
        iterations: get(1, 8.0) as usize,
        pgs_iterations: get(2, 1.0) as usize,
        ..DynamicParams::default()
    };
    let share = params.thermal.solver_stiffness_share;
    let model = RobotModel::nao_v33();
    let q = standing(&model);
    let mut world = room_world(&params, 1.0).expect("world");
    let mut nao =
        DynamicNao::insert(&mut world, &model, params.clone(), &q, &Isometry3::identity(), 1).expect("nao");
    nao.set_targets(&q).expect("targets");
    for _ in 0..400 {
        nao.cycle(&mut world).expect("cycle");
    }
    let n = model.joints().len();
    let (mut cmd, mut applied) = (vec![0.0; n], vec![0.0; n]);
    let hooks = nao.contact_hooks();
    let (mut cycles, mut steps) = (0.0, 0.0);
    for _ in 0..100 {
        for _ in 0..nao.substeps() {
            nao.before_step(&mut world).expect("motors");
            world.step_with_events(&hooks, &());
            nao.after_step(&world);
            for (s, t) in applied.iter_mut().zip(nao.applied_motor_torques(&world)) {
                *s += t;
            }
            steps += 1.0;
        }
        nao.end_cycle(&world).expect("cycle");
        for (s, t) in cmd.iter_mut().zip(nao.motor_torques()) {
            *s += t;
        }
        cycles += 1.0;
    }
    println!(
        "dt {} s, {} iterations, {} sweeps; mean over 1 s standing, N·m",
        params.dt, params.iterations, params.pgs_iterations
    );
    println!("{:<16} {:>10} {:>10} {:>10}", "joint", "commanded", "estimate", "applied");
    let (mut sc, mut se, mut sa) = (0.0, 0.0, 0.0);
    for (k, j) in model.joints().iter().enumerate() {
        let (c, ap) = (cmd[k] / cycles, applied[k] / steps);
        if c == 0.0 && ap == 0.0 {
            continue;
        }
        // at rest the rate errors vanish: the estimate is the share of the commanded torque
        let e = share * c;
        sc += c * c;
        se += e * e;
        sa += ap * ap;
        println!("{:<16} {c:>10.4} {e:>10.4} {ap:>10.4}", j.name);
    }
    println!("{:<16} {:>10.4} {:>10.4} {:>10.4}", "RMS", sc.sqrt(), se.sqrt(), sa.sqrt());
}
