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
