//! Inverse kinematics of the model: analytic leg IK (flat soles, a given HipYawPitch, the
//! HipYawPitch for a sole's yaw) and the right arm's thumb-tip IK (optionally palm-down).

use super::{JointAngles, LegSide, ModelError, RobotModel, RIGHT_ARM};
use nalgebra::Vector3;

impl RobotModel {
    /// Analytic leg IK with HipYawPitch at 0 and the sole kept parallel to the torso (flat
    /// feet): HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll placing the ankle at
    /// `ankle_from_hip` (torso axes, metres, from the hip joint). Thigh and tibia lengths are
    /// read from the model (knee and ankle joint offsets). Targets beyond the stretched leg or
    /// closer than the folded one are [`ModelError::Unreachable`] with the excess distance.
    pub fn ik_leg_flat(&self, side: LegSide, ankle_from_hip: Vector3<f64>) -> Result<[f64; 5], ModelError> {
        self.ik_leg(side, ankle_from_hip, 0.0).map(|(q, _)| q)
    }

    /// The joint indices of a leg's chain, in [`LEG_CHAIN`](super::LEG_CHAIN) order (HipYawPitch … AnkleRoll),
    /// resolved when the model was loaded.
    pub fn leg_joints(&self, side: LegSide) -> Result<[usize; 6], ModelError> {
        self.leg_joints[side as usize]
            .ok_or_else(|| ModelError::Unknown(format!("{}HipYawPitch (a leg)", side.prefix())))
    }

    /// Analytic leg IK for a given HipYawPitch `hip_yaw_pitch` (the joint both legs share,
    /// turning the pelvis about its 45° axis): HipRoll, HipPitch, KneePitch, AnklePitch and
    /// AnkleRoll placing the ankle at `ankle_from_hip` (torso axes, from the hip joint) with the
    /// sole flat — parallel to the torso's xy plane — and the sole's yaw relative to the torso
    /// that this HipYawPitch gives (returned second; 0 when `hip_yaw_pitch` is 0). The five
    /// joints are a roll–pitch–pitch–pitch–roll chain, so a flat sole's yaw is fixed by the
    /// pelvis: see [`RobotModel::hip_yaw_pitch_for_sole_yaw`] for the inverse.
    pub fn ik_leg(
        &self,
        side: LegSide,
        ankle_from_hip: Vector3<f64>,
        hip_yaw_pitch: f64,
    ) -> Result<([f64; 5], f64), ModelError> {
        if !ankle_from_hip.iter().all(|v| v.is_finite()) || !hip_yaw_pitch.is_finite() {
            return Err(ModelError::NonFinite("ankle target"));
        }
        let chain = self.leg_joints(side)?;
        let hyp = &self.joints[chain[0]];
        let (lo, hi) = hyp.limits;
        if hip_yaw_pitch < lo - 1e-9 || hip_yaw_pitch > hi + 1e-9 {
            return Err(ModelError::Unreachable(if hip_yaw_pitch < lo {
                lo - hip_yaw_pitch
            } else {
                hip_yaw_pitch - hi
            }));
        }
        // the pelvis turned about the joint's axis (in torso axes: the joint has no rotation)
        let axis = hyp.origin.rotation * hyp.axis.unwrap_or_else(Vector3::z);
        let pelvis =
            nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), hip_yaw_pitch);
        let target = pelvis.inverse() * ankle_from_hip;
        let l1 = self.joints[chain[3]].origin.translation.vector.norm();
        let l2 = self.joints[chain[4]].origin.translation.vector.norm();
        let (ax, ay, az) = (target.x, target.y, target.z);
        // roll puts the leg's plane through the ankle; then a two-link chain in that plane
        let roll = ay.atan2(-az);
        let zp = (ay * ay + az * az).sqrt();
        let d = (ax * ax + zp * zp).sqrt();
        if d > l1 + l2 || d < (l1 - l2).abs() {
            return Err(ModelError::Unreachable(if d > l1 + l2 { d - l1 - l2 } else { (l1 - l2).abs() - d }));
        }
        let knee = ((d * d - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0).acos();
        let hip_pitch = (-ax).atan2(zp) - (l2 * knee.sin()).atan2(l1 + l2 * knee.cos());
        // the chain's rotation is Rx(roll) Ry(Σ) Rx(ankle roll), Σ the three pitches; a flat
        // sole of yaw ψ needs Ry(Σ) Rx(ankle roll) = Rx(−roll) Pᵀ Rz(ψ) =: M, whose (1, 0)
        // entry must vanish: that fixes ψ, then M gives Σ and the ankle roll
        let a = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), -roll) * pelvis.inverse();
        let a = a.matrix();
        let yaw = (-a[(1, 0)]).atan2(a[(1, 1)]);
        let m = a * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), yaw).matrix();
        let sum = (-m[(2, 0)]).atan2(m[(0, 0)]);
        let ankle_roll = (-m[(1, 2)]).atan2(m[(1, 1)]);
        let q = [roll, hip_pitch, knee, sum - hip_pitch - knee, ankle_roll];
        for (&j, v) in chain[1..].iter().zip(q) {
            let (lo, hi) = self.joints[j].limits;
            if v < lo - 1e-9 || v > hi + 1e-9 {
                return Err(ModelError::Unreachable(if v < lo { lo - v } else { v - hi }));
            }
        }
        Ok((q, yaw))
    }

    /// The HipYawPitch that turns a flat sole of leg `side`, with its ankle at
    /// `ankle_from_hip`, by `sole_yaw` (rad, about the torso's z) — the joint Nao turns with
    /// while walking. Newton's method on [`RobotModel::ik_leg`]'s yaw (at most 20 steps, to
    /// 1e-9 rad); a yaw beyond the joint's range is [`ModelError::Unreachable`].
    pub fn hip_yaw_pitch_for_sole_yaw(
        &self,
        side: LegSide,
        ankle_from_hip: Vector3<f64>,
        sole_yaw: f64,
    ) -> Result<f64, ModelError> {
        if !sole_yaw.is_finite() {
            return Err(ModelError::NonFinite("sole yaw"));
        }
        let chain = self.leg_joints(side)?;
        let (lo, hi) = self.joints[chain[0]].limits;
        let yaw_of = |h: f64| self.ik_leg(side, ankle_from_hip, h).map(|(_, y)| y);
        let mut h = 0.0;
        for _ in 0..20 {
            let err = yaw_of(h)? - sole_yaw;
            if err.abs() < 1e-9 {
                return Ok(h);
            }
            let slope = (yaw_of((h + 1e-6).min(hi))? - yaw_of((h - 1e-6).max(lo))?)
                / ((h + 1e-6).min(hi) - (h - 1e-6).max(lo));
            if slope.abs() < 1e-9 {
                break;
            }
            h = (h - err / slope).clamp(lo, hi);
        }
        let err = yaw_of(h)? - sole_yaw;
        if err.abs() < 1e-6 {
            Ok(h)
        } else {
            Err(ModelError::Unreachable(err.abs()))
        }
    }

    /// Right-arm IK: joint angles (RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll,
    /// RWristYaw) placing `r_thumb_tip` at `target` (torso frame), starting from `q0`, within
    /// joint limits (damped least squares). Unreachable targets are an error carrying the
    /// closest distance; the tolerance is 2 mm.
    pub fn ik_right_thumb(&self, target: Vector3<f64>, q0: &[f64]) -> Result<JointAngles, ModelError> {
        self.ik_right_thumb_oriented(target, None, q0)
    }

    /// As [`RobotModel::ik_right_thumb`], and with `hand_up` (a unit direction in the torso
    /// frame) also turning the hand's z axis towards it as far as the five joints allow —
    /// position first (weight 1 m), orientation second (weight 0.05 m per unit of axis error).
    /// Used to keep the palm facing the floor while servoing (§5.5).
    pub fn ik_right_thumb_oriented(
        &self,
        target: Vector3<f64>,
        hand_up: Option<Vector3<f64>>,
        q0: &[f64],
    ) -> Result<JointAngles, ModelError> {
        if !target.iter().all(|v| v.is_finite()) || hand_up.is_some_and(|u| !u.iter().all(|v| v.is_finite()))
        {
            return Err(ModelError::NonFinite("target"));
        }
        let arm: Vec<usize> = RIGHT_ARM.iter().map(|n| self.joint(n)).collect::<Result<_, _>>()?;
        let tip = self.link("r_thumb_tip")?;
        let hand = self.link("r_gripper")?;
        let chain = self.chain_to(&[tip, hand]);
        let mut q = q0.to_vec();
        q.resize(self.joints.len(), 0.0);
        let w_orient = 0.05;
        let residual = |q: &[f64]| -> (nalgebra::SVector<f64, 6>, f64) {
            let poses = self.forward_chain(q, &chain);
            let e = target - poses[tip].translation.vector;
            let o = match hand_up {
                Some(u) => (u.normalize() - poses[hand].rotation * Vector3::z()) * w_orient,
                None => Vector3::zeros(),
            };
            (nalgebra::SVector::<f64, 6>::from_column_slice(&[e.x, e.y, e.z, o.x, o.y, o.z]), e.norm())
        };
        let mut best = (f64::INFINITY, q.clone());
        for _ in 0..200 {
            let (r, err) = residual(&q);
            if err < best.0 - 1e-9 || (err < 2e-3 && best.0 < 2e-3) {
                best = (err, q.clone());
            }
            if r.norm() < 1e-4 {
                break;
            }
            let mut jac = nalgebra::SMatrix::<f64, 6, 5>::zeros();
            for (c, &k) in arm.iter().enumerate() {
                let mut qq = q.clone();
                qq[k] += 1e-6;
                // the residual decreases as the tip approaches: J = −d r / d q
                jac.set_column(c, &((r - residual(&qq).0) / 1e-6));
            }
            let jtj = jac.transpose() * jac + nalgebra::SMatrix::<f64, 5, 5>::identity() * 1e-5;
            let Some(inv) = jtj.try_inverse() else { break };
            let dq = inv * jac.transpose() * r;
            for (c, &k) in arm.iter().enumerate() {
                let (lo, hi) = self.joints[k].limits;
                q[k] = (q[k] + dq[c].clamp(-0.3, 0.3)).clamp(lo, hi);
            }
        }
        if best.0 <= 2e-3 {
            Ok(best.1)
        } else if hand_up.is_some() {
            // orientation and position compete: keep the oriented posture as the start and
            // meet the position exactly
            self.ik_right_thumb_oriented(target, None, &q)
        } else {
            Err(ModelError::Unreachable(best.0))
        }
    }
}
