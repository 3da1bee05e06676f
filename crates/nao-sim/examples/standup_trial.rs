//! Traces a closed-loop trial in `--physics dynamic` through the bow, sit-up and stand-up:
//! `standup_trial SEED [PARAMS]` prints every 0.1 s from BowDown on the state, the torso's true
//! tilt and position, the cube, and whether the World reports a fall.
mod common;

use nalgebra::Vector3;
use nao_control::{PickUp, Transition};
use nao_sim::trial::{run_trial_in, Observer};
use nao_sim::world::{PhysicsMode, SimParams, World};

struct Trace(f64, bool);
impl Observer for Trace {
    fn cycle(&mut self, w: &World, m: &PickUp, t: Option<&Transition>) {
        if let Some(t) = t {
            println!("{:7.2} {:?} -> {:?}", t.time, t.from, t.to);
        }
        let s = m.state().name();
        self.1 |= s == "BowDown";
        if self.1 && w.time() - self.0 >= 0.1 {
            self.0 = w.time();
            let p = w.torso_in_room();
            let tilt = (p.rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos();
            let c = w.cube_position(0).unwrap_or_default();
            println!(
                "{:6.2} {s:<10} tilt {tilt:.3} torso ({:+.3},{:+.3},{:.3}) cube ({:+.3},{:+.3},{:.3}) fallen {}",
                w.time(),
                p.translation.x,
                p.translation.y,
                p.translation.z,
                c.x,
                c.y,
                c.z,
                nao_control::robot::Robot::sensed(w).fallen
            );
        }
    }
}

/// `standup_trial world SEED`: the World's robot at the room's origin, the cube at p_o:
/// BowDown, the thumb to a motion-plane point, the support arm lifted 25 mm, SitUp, StandUp,
/// printing the torso's tilt every 0.1 s and how far the cube is from p_o after each motion.
/// `NOSIT=1`: StandUp straight from the grasp, as the controller does when a grasp attempt
/// fails in the Grasp state (`Grasp -> StandUp`).
/// `standup_trial world SEED still`: no arm move after the bow (a failed grasp that left the
/// cube at p_o), to see whether sitting up and standing up touch it.
fn world_sequence(seed: u64, grasp: bool) {
    use nao_control::robot::{Motion, Robot};
    use nao_sim::dynamic::motion::P_O;
    let mut p = SimParams { physics: PhysicsMode::Dynamic, ..SimParams::default() };
    p.camera.render_frames = false;
    let cube = nao_sim::world::Cube {
        position: Vector3::new(P_O[0], P_O[1], 0.025),
        yaw: 0.0,
        colour: nao_sim::world::colour_rgb("blue").unwrap(),
    };
    let mut w = World::new(seed, [0.0, 0.0, 0.0], vec![cube], p, false).unwrap();
    w.step(1.5);
    let tilt = |w: &World| (w.torso_in_room().rotation * Vector3::z()).z.clamp(-1.0, 1.0).acos();
    let run = |w: &mut World, m: Motion| {
        w.play_motion(m);
        let t0 = w.time();
        let mut k = 0;
        let done = w.step_until_done(30.0, |w| {
            if k % 10 == 0 {
                let p = w.torso_in_room().translation;
                let c = w.cube_position(0).unwrap_or_default();
                println!(
                    "{m:?} {:5.2} tilt {:.3} torso ({:+.3},{:+.3},{:.3}) cube ({:+.3},{:+.3},{:.3}) fallen {}",
                    w.time() - t0,
                    tilt(w),
                    p.x,
                    p.y,
                    p.z,
                    c.x,
                    c.y,
                    c.z,
                    w.fallen()
                );
            }
            k += 1;
        });
        if let Err(e) = done {
            println!("{m:?}: {e}");
        }
    };
    let moved = |w: &World| {
        let c = w.cube_position(0).unwrap_or_default();
        ((c.x - P_O[0]).powi(2) + (c.y - P_O[1]).powi(2)).sqrt() * 1e3
    };
    run(&mut w, Motion::BowDown);
    println!("after the bow the cube is {:.1} mm from p_o", moved(&w));
    if !grasp {
        // a failed grasp that left the cube at p_o (+ CUBE_DX, CUBE_DY m): no arm move, the
        // cube carried there (the bow itself pushes it 2-5 cm)
        let off = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
        let (x, y) = (P_O[0] + off("CUBE_DX"), P_O[1] + off("CUBE_DY"));
        if !w.move_cube(0, x, y) {
            println!("could not move the cube to ({x}, {y})");
        }
        w.step(1.0);
        let c = w.cube_position(0).unwrap_or_default();
        println!("the cube placed at ({x:+.3}, {y:+.3}) rests at ({:+.3}, {:+.3}, {:.3})", c.x, c.y, c.z);
        let moved = |w: &World| {
            let d = w.cube_position(0).unwrap_or_default();
            ((d.x - x).powi(2) + (d.y - y).powi(2)).sqrt() * 1e3
        };
        run(&mut w, Motion::SitUp);
        w.step(0.5);
        println!("sitting up moved the cube {:.1} mm", moved(&w));
        run(&mut w, Motion::StandUp);
        w.step(1.0);
        println!(
            "standing up: the cube moved {:.1} mm in all, tilt {:.3}, fallen {}",
            moved(&w),
            tilt(&w),
            w.fallen()
        );
        return;
    } else {
        common::kneel::grasp_and_lift(&mut w);
    }
    println!("before sitting up the cube is {:.1} mm from p_o", moved(&w));
    println!("grasping: tilt {:.3}", tilt(&w));
    if std::env::var("NOSIT").is_err() {
        run(&mut w, Motion::SitUp);
        w.step(0.5);
    }
    println!("after sitting up the cube is {:.1} mm from p_o", moved(&w));
    run(&mut w, Motion::StandUp);
    w.step(1.0);
    let c = w.cube_position(0).unwrap_or_default();
    println!(
        "end: tilt {:.3} fallen {}, the cube moved {:.1} mm from p_o",
        tilt(&w),
        w.fallen(),
        ((c.x - P_O[0]).powi(2) + (c.y - P_O[1]).powi(2)).sqrt() * 1e3
    );
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("world") {
        let still = std::env::args().nth(3).as_deref() == Some("still");
        world_sequence(std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(3), !still);
        return;
    }
    let (setup, params, mut w) = common::dynamic_trial_from_args(5);
    let r = run_trial_in(&mut w, &params, Some(&mut Trace(0.0, false)), setup.time_limit);
    println!("success {} reason {:?}", r.success, r.failure_reason);
}
