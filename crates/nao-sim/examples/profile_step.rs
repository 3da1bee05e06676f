//! Renders 30 frames of the bowed view (for profiling with callgrind). With the argument
//! `moving`, the room is re-rendered every frame as for a moving camera (no reuse).
use nalgebra::Vector3;
use nao_control::robot::{Motion, Robot};
use nao_sim::world::{colour_rgb, Cube, SimParams, World};
fn main() {
    let cube =
        Cube { position: Vector3::new(0.35, -0.06, 0.025), yaw: 0.0, colour: colour_rgb("blue").unwrap() };
    let mut w = World::new(
        1,
        [0.0, 0.0, 0.0],
        vec![cube],
        {
            let mut p = SimParams::default();
            p.camera.render_frames = false;
            p
        },
        false,
    )
    .unwrap();
    w.play_motion(Motion::BowDown);
    w.step(4.0);
    if std::env::args().any(|a| a == "moving") {
        w.set_render_reuse(false);
    }
    for _ in 0..30 {
        w.render_bottom();
    }
}
