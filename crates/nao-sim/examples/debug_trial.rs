//! Prints a trial's state once a second (debugging aid): `debug_trial <seed> [another]`, or
//! `debug_trial <experiment seed>:<trial index> [another]` for a trial of an experiment, with the
//! parameters of `NAOPICK_PARAMS` (a TOML file) if set.
use nao_control::robot::Robot;
use nao_control::{ControlParams, PickUp, Transition};
use nao_sim::trial::{run_trial_in, world_of, Observer, RobotKind, TrialSetup};
use nao_sim::world::World;
struct P(f64, Option<Box<nao_vision::Tracker>>);
impl Observer for P {
    fn cycle(&mut self, w: &World, m: &PickUp, _t: Option<&Transition>) {
        if (w.time() - 5.0).abs() < 0.034 {
            let _ = nao_sim::render::save_png(
                std::path::Path::new("/tmp/walk5.png"),
                &nao_sim::render::yuyv_to_rgb8(w.frame()),
            );
        }
        let f = nao_vision::YuyvFrame::new(w.frame()).unwrap();
        if m.state().name() == "Specify" && self.1.is_none() {
            let mut l = Box::new(nao_vision::Labeller::new());
            let b = nao_vision::find_saturated_blob(&f, nao_vision::BBox::FULL, 120, 500, &mut l).unwrap();
            eprintln!("specify blob {b:?}");
            if let Some(b) = b {
                let model =
                    nao_vision::ObjectModel::from_patch(&f, b.bbox, nao_vision::Mode::Separable).unwrap();
                self.1 = Some(Box::new(nao_vision::Tracker::new(model, Default::default())));
            }
        }
        if m.state().name() == "Walk" && w.time() < 3.5 {
            if let Some(t) = self.1.as_mut() {
                eprintln!("t {:.2} track {:?}", w.time(), t.track(&f).map(|b| (b.bbox, b.area, b.center)));
            }
        }
        if w.time() - self.0 >= 1.0 {
            self.0 = w.time();
            let p = w.robot_pose();
            let c = w.cube_position(0).unwrap();
            let (dx, dy) = (c.x - p[0], c.y - p[1]);
            let (s, co) = p[2].sin_cos();
            let rel = (co * dx + s * dy, -s * dx + co * dy);
            let sensed = w.sensed();
            eprintln!(
                "t {:6.1} {:<13} cube in Nao frame ({:.3}, {:.3}) head ({:.2}, {:.2})",
                w.time(),
                m.state().name(),
                rel.0,
                rel.1,
                sensed.head_yaw,
                sensed.head_pitch
            );
        }
    }
}
fn main() {
    let arg = std::env::args().nth(1).unwrap_or_else(|| "1".into());
    let seed: u64 = match arg.split_once(':') {
        Some((e, i)) => nao_sim::trial::trial_seed(e.parse().unwrap_or(2012), i.parse().unwrap_or(0)),
        None => arg.parse().unwrap_or(1),
    };
    let params = std::env::var("NAOPICK_PARAMS")
        .ok()
        .map(|p| ControlParams::load(std::path::Path::new(&p)).expect("parameters"))
        .unwrap_or_default();
    let kind: RobotKind =
        std::env::args().nth(2).as_deref().unwrap_or("nominal").parse().expect("robot kind");
    let setup = TrialSetup::random(seed, kind);
    let mut w = world_of(&setup, &nao_sim::world::SimParams::kinematic()).unwrap();
    let r = run_trial_in(&mut w, &params, Some(&mut P(0.0, None)), 60.0);
    eprintln!("{:?}", r.failure_reason);
}
