//! Hand-built contexts for the states' unit tests: sensed states of a standing and a bowed
//! robot (the geometry of `tests/machine.rs`'s fake robot), blobs and machines in any state.

use super::context::{CycleInputs, FrameInfo, Vision};
use super::{PickUp, State};
use crate::params::ControlParams;
use crate::robot::SensedState;
use nao_geom::camera::BOTTOM_CAMERA_V33;
use nao_geom::frames::{Camera, Hand, Isometry, Nao, RightLeg, Torso};
use nao_vision::{BBox, Blob, Mode};

/// A machine in `state`, entered at `now`.
pub(super) fn machine_in(state: State, now: f64) -> PickUp {
    let mut m = PickUp::new(ControlParams::default(), BOTTOM_CAMERA_V33, Mode::Separable, now);
    m.state = state;
    m
}

/// The inputs of a cycle at `time` with a new frame `sequence` captured at `time`.
pub(super) fn inputs(time: f64, sensed: SensedState, sequence: u64, vision: Vision) -> CycleInputs {
    let frame = Some(FrameInfo { timestamp: time, sequence });
    CycleInputs { time, sensed, frame, vision, ibvs: true, laws: None }
}

/// One step of `m` on `i` with the laws task run first ([`PickUp::run_laws`]), as the
/// executive runs them.
pub(super) fn step_with_laws(m: &mut PickUp, mut i: CycleInputs) -> super::CycleOutputs {
    i.laws = m.run_laws(&i.vision, &i.sensed);
    m.step(&i)
}

/// A 30 × 30 px blob centred on (x, y) with this area.
pub(super) fn blob_at(x: f64, y: f64, area: u32) -> Blob {
    let bbox = BBox::new((x - 15.0) as u16, (y - 15.0) as u16, 30, 30);
    Blob { bbox, area, center: (x, y), centroid: (x, y) }
}

fn torso_from_camera(yaw: f64, pitch: f64) -> Isometry<Camera, Torso> {
    let neck = Isometry::<Torso, Torso>::from_xyz_rpy([0.0, 0.0, 0.1265], [0.0, 0.0, yaw]);
    let tilt = Isometry::<Torso, Torso>::from_xyz_rpy([0.0, 0.0, 0.0], [0.0, pitch, 0.0]);
    let cam = Isometry::<Camera, Torso>::from_xyz_rpy([0.0488, 0.0, 0.02381], [0.0, 0.6981, 0.0]);
    neck * tilt * cam
}

fn sensed(yaw: f64, pitch: f64, nao_from_torso: Isometry<Torso, Nao>, hand: [f64; 3]) -> SensedState {
    let torso_from_right_leg =
        nao_from_torso.inverse() * Isometry::<RightLeg, Nao>::from_translation(0.0, -0.05, 0.0);
    SensedState {
        head_yaw: yaw,
        head_pitch: pitch,
        torso_from_bottom_camera: torso_from_camera(yaw, pitch),
        torso_from_hand: Isometry::<Hand, Torso>::from_translation(hand[0], hand[1], hand[2]),
        torso_from_right_leg,
        nao_from_torso,
        moving: false,
        fallen: false,
        last_hand_target_reachable: true,
        right_hand_opening: 1.0,
        max_joint_temperature: 0.0,
    }
}

/// Standing upright (torso 0.33 m above the floor) with the head at (yaw, pitch).
pub(super) fn standing(yaw: f64, pitch: f64) -> SensedState {
    sensed(yaw, pitch, Isometry::from_translation(0.0, 0.0, 0.33), [0.15, -0.1, -0.2])
}

/// Bowed down (§5.4): torso lowered and pitched 1 rad forward, head pitched up 0.5 rad, the
/// hand in front of the feet.
pub(super) fn bowed() -> SensedState {
    let nao_from_torso = Isometry::from_xyz_rpy([0.05, 0.0, 0.20], [0.0, 1.0, 0.0]);
    // the hand frame's origin where the thumb tip is at (0.27, −0.06, 0.075) from the right sole
    let p = nao_from_torso.inverse() * nao_geom::frames::Point3::<Nao>::new(0.27, -0.06, 0.075);
    let d = ControlParams::default().grasp.thumb_in_hand;
    sensed(0.0, -0.5, nao_from_torso, [p.x() - d[0], p.y() - d[1], p.z() - d[2]])
}
