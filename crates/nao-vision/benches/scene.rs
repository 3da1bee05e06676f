//! The room-like scene shared by the criterion bench and the callgrind example.

use nao_vision::frame::YUYV_BYTES;

/// A scene like the room: textured unsaturated floor, white wall band, one blue cube.
pub fn scene() -> Vec<u8> {
    let mut b = vec![0u8; YUYV_BYTES];
    let mut state = 12345u32;
    for y in 0..240usize {
        for x in (0..320usize).step_by(2) {
            state = state.wrapping_mul(1664525).wrapping_add(1013904223);
            let n = (state >> 28) as u8;
            let i = y * 640 + x * 2;
            let px = if y < 30 {
                [200 + n, 127, 201 + n, 129]
            } else if (180..220).contains(&x) && (130..165).contains(&y) {
                [60 + n, 200 + (n & 3), 62 + n, 110]
            } else {
                [118 + n, 122, 120 + n, 134]
            };
            b[i..i + 4].copy_from_slice(&px);
        }
    }
    b
}
