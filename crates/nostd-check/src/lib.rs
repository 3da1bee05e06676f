//! No-alloc proof: calls into the core crates from a `#![no_std]` staticlib that has no
//! global allocator. Any `alloc` use in the core crates makes this fail to link.
#![no_std]

use core::panic::PanicInfo;

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    loop {}
}

/// Keeps the geometry code reachable so it is compiled and linked.
#[no_mangle]
pub extern "C" fn naopick_check_geom(u: f64, v: f64) -> f64 {
    use nao_geom::camera::{Pixel, BOTTOM_CAMERA_V33};
    match BOTTOM_CAMERA_V33.pixel_to_angles(Pixel::new(u, v)) {
        Ok((yaw, pitch)) => yaw + pitch,
        Err(_) => 0.0,
    }
}

/// Keeps the motion layer reachable: builds the walking engine (the Riccati solve), runs one
/// 10 ms cycle and samples a keyframe motion, all without an allocator.
#[no_mangle]
pub extern "C" fn naopick_check_motion(vx: f64) -> f64 {
    use nao_motion::keyframes::KeyframeMotion;
    use nao_motion::walk::{WalkCommand, WalkEngine, WalkInput, WalkParams};
    let mut engine = match WalkEngine::new(WalkParams::default()) {
        Ok(e) => e,
        Err(_) => return 0.0,
    };
    let input = WalkInput { command: WalkCommand::new(vx, 0.0, 0.0), ..WalkInput::default() };
    let walk = match engine.cycle(&input) {
        Ok(o) => o.joints().iter().sum::<f64>(),
        Err(_) => 0.0,
    };
    let motion = KeyframeMotion::<26, 8>::from_frames(&[(1.0, [vx; 26])]);
    let key = motion.ok().and_then(|m| m.sample(0.5, Some(&[0.0; 26]))).map_or(0.0, |q| q[0]);
    walk + key
}
