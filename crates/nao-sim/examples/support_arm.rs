//! How hard the kneeling robot's motors work holding the sit-up's posture, per posture variant
//! (issue 12 §3, §5.7 heat): `support_arm [JOINT=RAD,JOINT=RAD ...]...`. Each argument is one
//! variant of `kneel_look` (`assets/postures_dynamic.toml`, the posture SitUp, Check and the
//! stand-up's first keyframe hold) with the listed joints' targets replaced; no argument: the
//! file's posture alone. For each: the kneeling bow (`kneel_down`), `kneel_look` (1.5 s), then
//! 3 s held with every motor at 35 °C: the torso's tilt, its roll, pitch and yaw (rad) and
//! position (mm) in the room (the bottom camera's view of the floor follows them), and the
//! motors that heat fastest
//! (K/s over the hold, from the thermal model), with their mean commanded torque (N·m) and
//! their angle minus setpoint (mrad). The posture file is not changed.
mod common;

use nao_sim::dynamic::motion;
use nao_sim::model::RobotModel;

fn main() {
    let mut variants: Vec<String> = std::env::args().skip(1).collect();
    if variants.is_empty() {
        variants.push(String::new());
    }
    let model = RobotModel::nao_v33();
    for variant in &variants {
        let mut overrides = Vec::new();
        for pair in variant.split(',').filter(|s| !s.is_empty()) {
            let Some((name, value)) = pair.split_once('=') else {
                eprintln!("expected JOINT=RAD, got {pair}");
                return;
            };
            let (Ok(j), Ok(v)) = (model.joint(name), value.parse::<f64>()) else {
                eprintln!("unknown joint or bad value: {pair}");
                return;
            };
            overrides.push((j, v));
        }
        let (mut world, mut nao) = common::kneeling::kneeling_nao(&model, 0.5);
        let mut look = motion::keyframe(&model, "kneel_look").unwrap();
        for &(j, v) in &overrides {
            look[j] = v;
        }
        let m = motion::Motion::new(nao.setpoints(), vec![(1.5, look)]);
        motion::play(&mut world, &mut nao, &m, 0.5, |_, _| {}).unwrap();
        nao.set_all_temperatures(35.0).unwrap();
        let n = model.joints().len();
        let (mut tau, mut err, mut k) = (vec![0.0; n], vec![0.0; n], 0.0);
        let hold = 3.0;
        for _ in 0..(hold / nao.params().cycle).round() as usize {
            nao.cycle(&mut world).unwrap();
            let (t, a, s) = (nao.motor_torques(), nao.joint_angles(&world).unwrap(), nao.setpoints());
            for j in 0..n {
                tau[j] += t[j];
                err[j] += a[j] - s[j];
            }
            k += 1.0;
        }
        let temps = nao.temperatures();
        let pose = nao.torso_pose(&world).unwrap();
        let tilt = (pose.rotation * nalgebra::Vector3::z()).z.acos();
        let (roll, pitch, yaw) = pose.rotation.euler_angles();
        let p = pose.translation.vector * 1e3;
        let mut order: Vec<usize> = (0..n).filter(|&j| temps[j] != 0.0).collect();
        order.sort_by(|a, b| temps[*b].total_cmp(&temps[*a]));
        let row: Vec<String> = order
            .iter()
            .take(5)
            .map(|&j| {
                format!(
                    "{} {:+.2} K/s ({:+.2} N·m, {:+.0} mrad)",
                    model.joints()[j].name,
                    (temps[j] - 35.0) / hold,
                    tau[j] / k,
                    err[j] / k * 1e3
                )
            })
            .collect();
        let label = if variant.is_empty() { "kneel_look" } else { variant };
        println!(
            "{label}: tilt {tilt:.3} rad (roll {roll:+.3} pitch {pitch:+.3} yaw {yaw:+.3}, at {:.0} {:.0} {:.0} mm) | {}",
            p.x,
            p.y,
            p.z,
            row.join(", ")
        );
    }
}
