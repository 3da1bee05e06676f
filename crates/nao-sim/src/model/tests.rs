use super::*;

/// The `side` ankle's frame (torso frame) with both HipYawPitch at `hip_yaw_pitch` and the
/// leg's other five joints (HipRoll … AnkleRoll) at `q`, after asserting that the ankle stands
/// at `target` from the hip joint (0, `hip_y`, −0.085) m within 1 nm.
fn ankle_at_target(
    m: &RobotModel,
    side: LegSide,
    hip_y: f64,
    hip_yaw_pitch: f64,
    q: [f64; 5],
    target: Vector3<f64>,
) -> Isometry3<f64> {
    let p = side.prefix();
    let mut angles = m.zero();
    angles[m.joint("LHipYawPitch").unwrap()] = hip_yaw_pitch;
    angles[m.joint("RHipYawPitch").unwrap()] = hip_yaw_pitch;
    for (name, v) in ["HipRoll", "HipPitch", "KneePitch", "AnklePitch", "AnkleRoll"].iter().zip(q) {
        angles[m.joint(&format!("{p}{name}")).unwrap()] = v;
    }
    let ankle = m.frame(&format!("{}_ankle", p.to_lowercase()), &angles).unwrap();
    let want = Vector3::new(0.0, hip_y, -0.085) + target;
    assert!(
        (ankle.translation.vector - want).norm() < 1e-9,
        "{side:?} {target:?} (HipYawPitch {hip_yaw_pitch}): {:?}",
        ankle.translation.vector
    );
    ankle
}

#[test]
fn zero_pose_reproduces_published_offsets() {
    let m = RobotModel::nao_v33();
    assert_eq!(m.root_name(), "torso");
    let q = m.zero();
    let t = |n: &str| m.frame(n, &q).unwrap().translation.vector;
    assert!((t("RShoulder") - Vector3::new(0.0, -0.098, 0.100)).norm() < 1e-12);
    assert!((t("Head") - Vector3::new(0.0, 0.0, 0.1265)).norm() < 1e-12);
    assert!((t("CameraBottom_frame") - Vector3::new(0.0488, 0.0, 0.1265 + 0.02381)).norm() < 1e-12);
    assert!((t("CameraTop_frame") - Vector3::new(0.0539, 0.0, 0.1265 + 0.0679)).norm() < 1e-12);
    // shoulder to hand frame: 105 + 55.95 + 57.75 mm along x, -15 mm in y, -12.31 mm in z
    assert!((t("r_gripper") - Vector3::new(0.21870, -0.113, 0.100 - 0.01231)).norm() < 1e-9);
    // sole: 85 + 100 + 102.9 + 45.19 mm below the torso
    assert!((t("r_sole") - Vector3::new(0.0, -0.05, -(0.085 + 0.1 + 0.1029 + 0.04519))).norm() < 1e-9);
    let bottom = m.frame("CameraBottom_frame", &q).unwrap();
    let axis = bottom.rotation * Vector3::x();
    assert!((axis.z + 0.6981f64.sin()).abs() < 1e-9, "bottom camera 40° down");
    assert_eq!(m.joint_names().len(), 26);
}

#[test]
fn leg_ik_round_trips_with_flat_feet() {
    let m = RobotModel::nao_v33();
    for (side, hip_y) in [(LegSide::Right, -0.05), (LegSide::Left, 0.05)] {
        for target in [
            Vector3::new(0.02, 0.0, -0.19),
            Vector3::new(-0.03, 0.01, -0.18),
            Vector3::new(0.04, -0.01, -0.17),
        ] {
            let q = m.ik_leg_flat(side, target).unwrap();
            let ankle = ankle_at_target(&m, side, hip_y, 0.0, q, target);
            assert!(ankle.rotation.angle() < 1e-9, "the sole stays flat");
        }
        assert!(matches!(
            m.ik_leg_flat(side, Vector3::new(0.0, 0.0, -0.25)),
            Err(ModelError::Unreachable(_))
        ));
    }
}

#[test]
fn leg_ik_with_hip_yaw_pitch_turns_flat_soles() {
    let m = RobotModel::nao_v33();
    for (side, hip_y) in [(LegSide::Right, -0.05), (LegSide::Left, 0.05)] {
        for yaw in [-0.2, -0.05, 0.1, 0.25] {
            let target = Vector3::new(0.03, 0.005, -0.185);
            let h = m.hip_yaw_pitch_for_sole_yaw(side, target, yaw).unwrap();
            let (q, got) = m.ik_leg(side, target, h).unwrap();
            assert!((got - yaw).abs() < 1e-6);
            let ankle = ankle_at_target(&m, side, hip_y, h, q, target);
            // flat (z up) and turned by the yaw
            let r = ankle.rotation;
            assert!((r * Vector3::z() - Vector3::z()).norm() < 1e-9, "the sole stays flat");
            let x = r * Vector3::x();
            assert!((x.y.atan2(x.x) - yaw).abs() < 1e-9, "{side:?}: sole yaw {} for {yaw}", x.y.atan2(x.x));
        }
        // the two legs share the joint: one HipYawPitch turns them in mirror image
        let h = m.hip_yaw_pitch_for_sole_yaw(LegSide::Left, Vector3::new(0.0, 0.0, -0.185), 0.15).unwrap();
        let (_, right_yaw) = m.ik_leg(LegSide::Right, Vector3::new(0.0, 0.0, -0.185), h).unwrap();
        assert!((right_yaw + 0.15).abs() < 1e-9, "mirror yaw {right_yaw}");
        assert!(matches!(
            m.hip_yaw_pitch_for_sole_yaw(side, Vector3::new(0.0, 0.0, -0.185), 1.5),
            Err(ModelError::Unreachable(_))
        ));
    }
}

#[test]
fn hip_yaw_pitch_is_coupled() {
    let m = RobotModel::nao_v33();
    let q = m.angles([("LHipYawPitch", -0.5)]).unwrap();
    let r = m.frame("RPelvis", &q).unwrap();
    let l = m.frame("LPelvis", &q).unwrap();
    // mirror images: the rotation angles are equal
    assert!((r.rotation.angle() - l.rotation.angle()).abs() < 1e-12 && r.rotation.angle() > 0.4);
}

#[test]
fn ik_round_trips_and_refuses_far_targets() {
    let m = RobotModel::nao_v33();
    let q = m
        .angles([("RShoulderPitch", 0.6), ("RShoulderRoll", -0.3), ("RElbowYaw", 1.0), ("RElbowRoll", 0.8)])
        .unwrap();
    let target = m.frame("r_thumb_tip", &q).unwrap().translation.vector;
    let sol = m.ik_right_thumb(target, &m.zero()).unwrap();
    let got = m.frame("r_thumb_tip", &sol).unwrap().translation.vector;
    assert!((got - target).norm() < 2e-3);
    for k in RIGHT_ARM {
        let (lo, hi) = m.limits(k).unwrap();
        let v = sol[m.joint(k).unwrap()];
        assert!(v >= lo && v <= hi);
    }
    assert!(matches!(
        m.ik_right_thumb(Vector3::new(0.6, -0.1, 0.1), &m.zero()),
        Err(ModelError::Unreachable(_))
    ));
    // with an orientation wish the position is still met
    let sol = m.ik_right_thumb_oriented(target, Some(Vector3::z()), &m.zero()).unwrap();
    assert!((m.frame("r_thumb_tip", &sol).unwrap().translation.vector - target).norm() < 2e-3);
}

#[test]
fn malformed_urdf_names_the_element() {
    let bad = NAO_V33_URDF.replace("<parent link=\"Neck\"/>", "<parent link=\"Nek\"/>");
    let e = RobotModel::from_urdf_str(&bad).unwrap_err();
    assert!(e.to_string().contains("HeadPitch") && e.to_string().contains("Nek"), "{e}");
    assert!(matches!(RobotModel::from_urdf_str("<robot"), Err(ModelError::Parse(_))));
}

/// The chain's forward kinematics places the links it leads to bit for bit as the whole
/// model's does (random arm and leg angles, seeded), and leaves the other links alone.
#[test]
fn the_chain_forward_matches_the_full_forward_bit_for_bit() {
    use rand::{Rng, SeedableRng};
    let m = RobotModel::nao_v33();
    let links = [m.link("r_thumb_tip").unwrap(), m.link("r_gripper").unwrap()];
    let chain = m.chain_to(&links);
    assert!(chain.len() < m.joints().len() / 2, "the arm's chain is short: {}", chain.len());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    for _ in 0..50 {
        let q: Vec<f64> = (0..m.joints().len()).map(|_| rng.random_range(-1.5..1.5)).collect();
        let (full, part) = (m.forward(&q), m.forward_chain(&q, &chain));
        for &l in &links {
            assert_eq!(full[l], part[l], "link {}", m.links()[l].name);
        }
        let head = m.link("Head").unwrap();
        assert_eq!(part[head], Isometry3::identity());
    }
}
