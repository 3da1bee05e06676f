//! Designs the dynamic robot's bowed posture by forward kinematics (issue 12 step 3): for the
//! bowed posture of `assets/postures_dynamic.toml` (or the kinematic `[bowed]` with argument
//! `kinematic`), with optional overrides `Joint=value`, prints in the Nao frame (soles flat):
//! the centre of mass and its margin in the feet's hull and in the feet-plus-left-hand hull,
//! the left arm's lowest point, the torso's angle to the floor, the bottom camera's pixels of
//! p_o and of the right thumb, and whether the right thumb reaches the motion plane (75 mm)
//! around p_o.
use nao_sim::dynamic::motion;
use nao_sim::model::RobotModel;
use nao_sim::world::motions::Postures;

fn main() {
    let m = RobotModel::nao_v33();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut q = if args.first().map(|s| s.as_str()) == Some("kinematic") {
        nao_sim::world::bowed(&m)
    } else {
        Postures::angles(&m, &motion::postures().bowed)
    };
    for a in &args {
        if let Some((n, v)) = a.split_once('=') {
            for n in n.split(',') {
                q[m.joint(n).unwrap()] = v.parse().unwrap();
            }
        }
    }
    if args.first().map(|s| s.as_str()) == Some("search") {
        search(&m);
        return;
    }
    let r = motion::bowed_report(&m, &q);
    println!("{r:#?}");
}

/// `bow_design search`: a grid over the legs and the left arm for bowed postures whose left
/// hand presses 2–6 mm into the floor; prints the candidates that pass every check, best
/// supported margin last.
#[allow(dead_code)]
fn search(m: &RobotModel) {
    let base = Postures::angles(m, &motion::postures().bowed);
    let j = |n: &str| m.joint(n).unwrap();
    let mut found = Vec::new();
    for hip in [-1.53, -1.45, -1.35, -1.25] {
        for knee in [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.7, 1.9, 2.05] {
            for ankle in [-1.18, -1.1, -1.0, -0.9, -0.8, -0.7, -0.6, -0.5, -0.4] {
                for lsp in [0.0] {
                    let _ = lsp;
                    for lsr in [-0.2, 0.0, 0.2, 0.4, 0.6] {
                        let mut q = base.clone();
                        for (n, v) in [("HipPitch", hip), ("KneePitch", knee), ("AnklePitch", ankle)] {
                            q[j(&format!("L{n}"))] = v;
                            q[j(&format!("R{n}"))] = v;
                        }
                        q[j("LShoulderPitch")] = lsp;
                        q[j("LShoulderRoll")] = lsr;
                        q[j("LElbowRoll")] = -0.05;
                        q[j("LElbowYaw")] = -1.2;
                        let t = motion::torso_from_nao(m, &q).inverse();
                        let z = |v: f64, q: &mut Vec<f64>| {
                            q[j("LShoulderPitch")] = v;
                            motion::lowest_point(m, q, &t, motion::LEFT_ARM_LINKS).unwrap().z
                        };
                        // the arm pointing lowest, then raised forward until the hand is 4 mm in
                        let steps: Vec<f64> = (0..=155).map(|k| 2.0 - 0.02 * k as f64).collect();
                        let (kmin, zmin) = steps
                            .iter()
                            .enumerate()
                            .map(|(k, &v)| (k, z(v, &mut q)))
                            .min_by(|a, b| a.1.total_cmp(&b.1))
                            .unwrap();
                        if std::env::var_os("DBG").is_some() {
                            println!(
                                "hip {hip} knee {knee} ankle {ankle} lsr {lsr}: zmin {zmin:.3} at {:.2}",
                                steps[kmin]
                            );
                        }
                        if zmin > -0.004 {
                            continue;
                        }
                        let Some(k) = (kmin..steps.len()).find(|&k| z(steps[k], &mut q) > -0.004 - lsp * 0.0)
                        else {
                            continue;
                        };
                        let v = steps[k - 1];
                        z(v, &mut q);
                        let r = motion::bowed_report(m, &q);
                        if std::env::var_os("ALL").is_none()
                            && (r.torso_z_to_floor
                                < std::env::var("TZ").ok().and_then(|s| s.parse().ok()).unwrap_or(0.4)
                                || r.supported_margin < 0.01
                                || r.po_pixel.is_none()
                                || r.shoulder_to_target > 0.2)
                        {
                            continue;
                        }
                        found.push((r.supported_margin, hip, knee, ankle, v, lsr, r));
                    }
                }
            }
        }
    }
    found.sort_by(|a, b| a.6.torso_z_to_floor.total_cmp(&b.6.torso_z_to_floor));
    for (s, hip, knee, ankle, lsp, lsr, r) in found.iter().rev().take(15).rev() {
        println!(
            "margin {s:.3} hip {hip} knee {knee} ankle {ankle} LSP {lsp:.3} LSR {lsr}: feet {:.3} torso-floor {:.2} reach {} shoulder {:.3} hand {:.3?} po {:?}",
            r.feet_margin, r.torso_z_to_floor, r.reached, r.shoulder_to_target, r.left_hand.coords.as_slice(), r.po_pixel
        );
    }
}
