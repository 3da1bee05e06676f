//! The robot's two cameras: each one's true calibration (perturbed for "another robot"), its
//! renderer and its latest YUYV frame with time and sequence number; what the world draws
//! (cubes and the links' shapes) and when it renders.

use super::{link_role, World};
use crate::render::{Renderer, Room, Solid, H, W};
use nalgebra::{Isometry3, Point3, Vector3};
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
    /// Extra boxes this camera draws (injected occluders; see `World::set_occluders`).
    pub occluders: Vec<Solid>,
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
            occluders: Vec::new(),
        }
    }

    /// Replaces the true calibration (and the renderer built for it).
    pub fn set_model(&mut self, model: CameraModel) {
        self.renderer = Renderer::new(&model);
        self.model = model;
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
    /// How many times the room was rendered (not reused) for this camera.
    pub fn room_renders(&self) -> u64 {
        self.renderer.room_renders()
    }
}

impl World {
    pub(super) fn solids(&self) -> Vec<Solid> {
        let half = Vector3::repeat(self.params.cubes.size / 2.0);
        let mut out: Vec<Solid> = (0..self.cube_count())
            .filter_map(|i| Some(Solid { pose: self.cube_pose(i)?, half, colour: self.colours[i] }))
            .collect();
        let poses = self.links_in_room();
        for (i, link) in self.model.links().iter().enumerate() {
            if !link_role(&link.name).drawn {
                continue;
            }
            for s in &link.shapes {
                out.push(Solid {
                    pose: poses[i] * s.link_from_shape,
                    half: s.kind.box_half_extents(),
                    colour: self.room.robot,
                });
            }
        }
        out
    }

    pub(super) fn render(&mut self) {
        let Some(cam) = self.frame_in_room("CameraBottom_frame") else { return };
        let mut solids = self.solids();
        solids.extend(self.bottom.occluders.iter().cloned());
        let blur = self.gait.walking();
        self.bottom.capture(
            self.t,
            &cam,
            blur,
            &self.room,
            &solids,
            self.params.camera.pixel_noise,
            &mut self.rng,
        );
    }

    /// Whether the renderers reuse the room's image while a camera is at rest or has moved
    /// less than [`crate::render::ROOM_REUSE_PX`] (default on; a bit-equal pose gives the
    /// same frame either way, a sub-threshold move a room image up to that many pixels stale).
    pub fn set_render_reuse(&mut self, on: bool) {
        self.bottom.set_room_reuse(on);
        self.top.set_room_reuse(on);
    }

    /// How many of the bottom camera's frames rendered the room anew (the others reused it,
    /// the camera having moved less than [`crate::render::ROOM_REUSE_PX`]), and how many
    /// frames it captured.
    pub fn bottom_room_renders(&self) -> (u64, u64) {
        (self.bottom.room_renders(), self.bottom.sequence())
    }

    /// Renders the bottom camera's view now (between its 15 Hz frames) and returns it; it
    /// becomes the latest frame.
    pub fn render_bottom(&mut self) -> &[u8] {
        self.render();
        self.bottom.frame()
    }

    /// Renders the top camera's view now (the controller only streams the bottom camera, so
    /// the top one is rendered on request) and returns the frame.
    pub fn render_top(&mut self) -> &[u8] {
        if let Some(cam) = self.frame_in_room("CameraTop_frame") {
            let solids = self.solids();
            let noise = self.params.camera.pixel_noise;
            self.top.capture(self.t, &cam, false, &self.room, &solids, noise, &mut self.rng);
        }
        self.top.frame()
    }

    /// The pixel where a room point appears in the bottom camera, if in view.
    pub fn project_room_point(&self, p: Vector3<f64>) -> Option<(f64, f64)> {
        let cam = self.frame_in_room("CameraBottom_frame")?;
        let c = cam.inverse() * Point3::from(p);
        let optical = nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(-c.y, -c.z, c.x);
        let px = self.bottom.model.project_in_domain(&optical).ok()?;
        self.bottom.model.contains(px).then_some((px.x, px.y))
    }
}
