//! Set-up shared by the dynamic robot's tests (`tests/dynamic/`): a standing robot in the
//! room, cycles for a time, its tilt, and checks of its state.

use nalgebra::{Isometry3, Vector3};
use nao_sim::dynamic::{room_world, DynamicNao, DynamicParams};
use nao_sim::model::RobotModel;
use nao_sim::world::standing;
use rapier3d::prelude::PhysicsWorld;

/// The model, a room world, the robot inserted at the standing posture (sensor noise seed 3), its
/// targets there, and that posture.
pub fn setup(params: DynamicParams) -> (RobotModel, PhysicsWorld, DynamicNao, Vec<f64>) {
    let model = RobotModel::nao_v33();
    let q = standing(&model);
    let mut world = room_world(&params, 1.0).unwrap();
    let mut nao = DynamicNao::insert(&mut world, &model, params, &q, &Isometry3::identity(), 3).unwrap();
    nao.set_targets(&q).unwrap();
    (model, world, nao, q)
}

/// Cycles the robot for `seconds` (whole control cycles).
pub fn run(nao: &mut DynamicNao, world: &mut PhysicsWorld, seconds: f64) {
    for _ in 0..(seconds / nao.params().cycle).round() as usize {
        nao.cycle(world).unwrap();
    }
}

/// The torso's tilt from upright the inertial board reads, rad.
pub fn tilt(nao: &DynamicNao) -> f64 {
    let s = nao.sensors();
    (s.roll.cos() * s.pitch.cos()).acos()
}

/// True when every sensor reading and every link pose is finite.
pub fn all_finite(nao: &DynamicNao, world: &PhysicsWorld) -> bool {
    let s = nao.sensors();
    let poses = nao.link_poses(world).unwrap();
    s.encoders.iter().all(|v| v.is_finite())
        && s.gyro.iter().chain(s.accel.iter()).all(|v| v.is_finite())
        && s.roll.is_finite()
        && s.pitch.is_finite()
        && s.fsr.iter().flatten().all(|v| v.is_finite())
        && poses
            .iter()
            .all(|p| p.translation.vector.iter().chain(p.rotation.coords.iter()).all(|v| v.is_finite()))
}

/// The whole-body centre of mass in the torso frame at joint angles `q` (kinematics only).
pub fn model_com(model: &RobotModel, q: &[f64]) -> Vector3<f64> {
    let fk = model.forward(q);
    let (mut sum, mut mass) = (Vector3::zeros(), 0.0);
    for (l, link) in model.links().iter().enumerate() {
        sum += (fk[l] * link.link_from_inertial).translation.vector * link.mass;
        mass += link.mass;
    }
    sum / mass
}

/// The centre of pressure the FSRs give (room x, y), from both feet.
pub fn center_of_pressure(model: &RobotModel, nao: &DynamicNao, world: &PhysicsWorld) -> (f64, f64) {
    let poses = nao.link_poses(world).unwrap();
    let s = nao.sensors();
    let mut sum = Vector3::zeros();
    for (side, sole) in ["l_sole", "r_sole"].iter().enumerate() {
        let pose = poses[model.link(sole).unwrap()];
        for (f, p) in s.fsr[side].iter().zip(nao.bodies().fsr_positions()[side]) {
            sum += (pose * nalgebra::Point3::new(p.x, p.y, 0.0)).coords * *f;
        }
    }
    (sum.x / s.fsr_total(), sum.y / s.fsr_total())
}
