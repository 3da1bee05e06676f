//! The bow's displacement of the Nao frame on the floor (issue 12 step 3, thesis §5.3 and
//! Fig. 5.3): `bow_slip [n]` bows the dynamic robot n times (default 50), each from the standing
//! posture with seeded variations of the starting joint angles (uniform ±0.01 rad) and of the
//! bow's duration (±2 %), and reports e = p_down − p_up: the cube's position (p_o from the
//! standing Nao frame) in the Nao frame bowed (1 s into the hold) less that standing — the Nao
//! frame on the floor midway between the two soles (ground truth), x along the soles' mean
//! heading. No noise is drawn on the result: what varies is the physics' response.
//! `bow_slip n kneel` measures the kneeling bow ([`motion::kneel_down`]'s keyframes) instead;
//! the soles point backwards then, so the bowed frame is the torso's floor frame (its x, y,
//! the heading of its x axis) times the standing Nao frame in the standing torso's floor frame.
//! Measured kneeling (50 bows): σ (4.2, 6.7) mm, mean (−205.6, +4.8) mm (a constant offset).
//! Measured (50 bows): mean e (+5.2, +4.9) mm, σ (1.5, 5.8) mm; x 2.1..8.8 mm, y −7.1..15.7 mm.
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use nao_sim::dynamic::motion::{self, Motion};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn nao_frame(model: &RobotModel, poses: &[Isometry3<f64>]) -> Isometry3<f64> {
    let (l, r) = (&poses[model.link("l_sole").unwrap()], &poses[model.link("r_sole").unwrap()]);
    let mid = (l.translation.vector + r.translation.vector) / 2.0;
    let hx = (l.rotation * Vector3::x() + r.rotation * Vector3::x()).xy();
    Isometry3::from_parts(
        Translation3::new(mid.x, mid.y, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), hx.y.atan2(hx.x)),
    )
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(50);
    let kneel = std::env::args().nth(2).as_deref() == Some("kneel");
    let model = RobotModel::nao_v33();
    let mut es = Vec::new();
    let mut worst_margin = f64::INFINITY;
    for k in 0..n {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + k as u64);
        let params = DynamicParams::default();
        let mut world = room_world(&params, 2.0).unwrap();
        let q = standing(&model);
        let q0: Vec<f64> = q.iter().map(|v| v + rng.random_range(-0.01..0.01)).collect();
        let mut nao =
            DynamicNao::insert(&mut world, &model, params, &q0, &Isometry3::identity(), k as u64).unwrap();
        nao.set_fall_manager(false);
        motion::play(&mut world, &mut nao, &Motion::new(q.clone(), vec![]), 1.0, |_, _| {}).unwrap();
        let up = nao_frame(&model, &nao.link_poses(&world).unwrap());
        // kneeling: the standing Nao frame in the standing torso's floor frame, carried along
        let up_torso = {
            let t = nao.torso_pose(&world).unwrap();
            let x = (t.rotation * Vector3::x()).xy();
            let tf = Isometry3::from_parts(
                Translation3::new(t.translation.x, t.translation.y, 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), x.y.atan2(x.x)),
            );
            Some(tf.inverse() * up)
        };
        let cube = up * Point3::new(0.35, -0.06, 0.0);
        let scale = 1.0 + rng.random_range(-0.02..0.02);
        let names: &[(f64, &str)] = if kneel {
            &[
                (1.5, "crouch"),
                (1.0, "kn_tip"),
                (1.0, "kn_tip"),
                (1.0, "kn_lean"),
                (1.5, "kn_lean"),
                (1.5, "kn_knees"),
                (1.5, "kn_knees"),
                (1.0, "kneeling_bowed"),
            ]
        } else {
            &[(1.5, "crouch"), (1.0, "deep"), (1.5, "bowed")]
        };
        let frames: Vec<(f64, Vec<f64>)> =
            names.iter().map(|(d, name)| (d * scale, motion::keyframe(&model, name).unwrap())).collect();
        let bow = Motion::new(nao.setpoints(), frames);
        let mut hold_worst = f64::INFINITY;
        let dur = bow.duration();
        motion::play(&mut world, &mut nao, &bow, 1.0, |t, s| {
            if t > dur {
                hold_worst = hold_worst.min(s.margin);
            }
        })
        .unwrap();
        worst_margin = worst_margin.min(hold_worst);
        let down = if kneel {
            // the soles point backwards kneeling: the torso's floor frame instead (its x, y on
            // the floor, the heading of its x axis); e's mean then holds a constant offset
            let t = nao.torso_pose(&world).unwrap();
            let x = (t.rotation * Vector3::x()).xy();
            let up_t = up_torso.unwrap();
            Isometry3::from_parts(
                Translation3::new(t.translation.x, t.translation.y, 0.0),
                UnitQuaternion::from_axis_angle(&Vector3::z_axis(), x.y.atan2(x.x)),
            ) * up_t
        } else {
            nao_frame(&model, &nao.link_poses(&world).unwrap())
        };
        let p_up = up.inverse() * cube;
        let p_down = down.inverse() * cube;
        let e = p_down - p_up;
        println!("bow {k}: e = ({:+.5}, {:+.5}) m, hold margin {hold_worst:.4}", e.x, e.y);
        es.push(e.xy());
    }
    let nf = es.len() as f64;
    let mean = es.iter().sum::<nalgebra::Vector2<f64>>() / nf;
    let var =
        es.iter().map(|e| (e - mean).component_mul(&(e - mean))).sum::<nalgebra::Vector2<f64>>() / (nf - 1.0);
    println!(
        "{n} bows: mean e ({:+.5}, {:+.5}) m, sigma ({:.5}, {:.5}) m (thesis Fig. 5.3: sigma (0.0077, 0.0312)); worst hold margin {worst_margin:.4} m",
        mean.x,
        mean.y,
        var.x.sqrt(),
        var.y.sqrt()
    );
}
