//! The robot's two cameras: each one's true calibration (perturbed for "another robot"), its
//! renderer and its latest YUYV frame with time and sequence number.

use crate::render::{Renderer, Room, Solid, H, W};
use nalgebra::Isometry3;
use nao_geom::camera::CameraModel;
use rand::Rng;

/// One camera: its true calibration, renderer and latest frame.
pub struct CameraStream {
    /// The true calibration the renderer uses.
    pub model: CameraModel,
    renderer: Renderer,
    frame: Vec<u8>,
    /// Capture time of `frame`, s (negative: none yet).
    time: f64,
    seq: u64,
    last_pose: Option<Isometry3<f64>>,
}

impl CameraStream {
    /// A camera with this true calibration and no frame yet.
    pub fn new(model: CameraModel) -> Self {
        Self {
            renderer: Renderer::new(&model),
            model,
            frame: vec![0; W * H * 2],
            time: -1.0,
            seq: 0,
            last_pose: None,
        }
    }

    /// Renders a frame at time `t` from the camera's room pose; `blur` blends it with the
    /// previous frame's pose (motion blur while walking).
    #[allow(clippy::too_many_arguments)]
    pub fn capture(
        &mut self,
        t: f64,
        room_from_camera: &Isometry3<f64>,
        blur: bool,
        room: &Room,
        solids: &[Solid],
        noise: f32,
        rng: &mut impl Rng,
    ) {
        let from = if blur { self.last_pose } else { None };
        self.renderer.render(room_from_camera, from.as_ref(), room, solids, noise, rng, &mut self.frame);
        self.last_pose = Some(*room_from_camera);
        self.seq += 1;
        self.time = t;
    }

    /// The latest frame (YUYV, 320x240).
    pub fn frame(&self) -> &[u8] {
        &self.frame
    }
    /// Capture time of the latest frame, s; `None` before the first.
    pub fn time(&self) -> Option<f64> {
        (self.time >= 0.0).then_some(self.time)
    }
    /// Frames captured so far.
    pub fn sequence(&self) -> u64 {
        self.seq
    }
    /// Whether the renderer reuses the room's image while the camera rests.
    pub fn set_room_reuse(&mut self, on: bool) {
        self.renderer.set_room_reuse(on);
    }
}
