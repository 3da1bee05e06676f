use super::*;

#[test]
fn defaults_are_valid_and_the_thesis_values() {
    let p = ControlParams::default();
    p.validate().unwrap();
    assert_eq!(p.head.gain_yaw, 0.9);
    assert_eq!(p.walk.c_md, 0.43);
    assert_eq!(p.grasp.lambda, 0.25);
}

#[test]
fn bad_values_name_the_field() {
    let mut p = ControlParams::default();
    p.grasp.lambda = -1.0;
    assert_eq!(p.validate().unwrap_err().field, "grasp.lambda");
    let mut p = ControlParams::default();
    p.walk.c_x = f64::NAN;
    assert_eq!(p.validate().unwrap_err().field, "walk.c_x");
}

/// Every error names the exact dotted key of the bad field (as in `assets/params.toml`),
/// never just its section, also where one check covers several fields.
#[test]
fn bad_values_name_the_exact_key() {
    type Spoil = fn(&mut ControlParams);
    let cases: [(Spoil, &str); 18] = [
        (|p| p.head.gain_yaw = f64::NAN, "head.gain_yaw"),
        (|p| p.head.gain_pitch = f64::INFINITY, "head.gain_pitch"),
        (|p| p.walk.c_theta = f64::NAN, "walk.c_theta"),
        (|p| p.walk.c_x = f64::NAN, "walk.c_x"),
        (|p| p.walk.c_md = f64::NAN, "walk.c_md"),
        (|p| p.walk.stop_theta = f64::NAN, "walk.stop_theta"),
        (|p| p.walk.stop_x = f64::NAN, "walk.stop_x"),
        (|p| p.walk.stop_theta = 0.0, "walk.stop_theta"),
        (|p| p.walk.stop_x = -1.0, "walk.stop_x"),
        (|p| p.grasp.support_arm_lift = f64::NAN, "grasp.support_arm_lift"),
        (|p| p.grasp.approach = f64::NAN, "grasp.approach"),
        (|p| p.fine.tolerance = 0.0, "fine.tolerance"),
        (|p| p.machine.pushed_jump = f64::NAN, "machine.pushed_jump"),
        (|p| p.hand_check.region_half_size = 0, "hand_check.region_half_size"),
        (|p| p.hand_check.cube_size = 0.0, "hand_check.cube_size"),
        (|p| p.hand_check.region_cube_sizes = f64::NAN, "hand_check.region_cube_sizes"),
        (|p| p.hand_check.min_face_fraction = -0.1, "hand_check.min_face_fraction"),
        (|p| p.hand_check.max_centroid_offset = f64::INFINITY, "hand_check.max_centroid_offset"),
    ];
    for (spoil, key) in cases {
        let mut p = ControlParams::default();
        spoil(&mut p);
        assert_eq!(p.validate().map_err(|e| e.field), Err(key));
    }
}

#[cfg(feature = "std")]
#[test]
fn toml_round_trip_and_unknown_keys() {
    let p = ControlParams::default();
    let text = p.to_toml();
    assert_eq!(ControlParams::from_toml(&text).unwrap(), p);
    let bad = text.replace("[walk]", "[walk]\nspeed = 3.0");
    assert!(ControlParams::from_toml(&bad).unwrap_err().contains("speed"));
    let bad = text.replace("lambda = 0.25", "lambda = 7.0");
    assert!(ControlParams::from_toml(&bad).unwrap_err().contains("grasp.lambda"));
}

#[cfg(feature = "std")]
mod asset_tests {
    extern crate std;
    use super::ControlParams;

    /// `assets/params.toml` holds exactly the documented defaults (it cannot drift).
    #[test]
    fn assets_params_toml_equals_the_defaults() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/params.toml");
        let loaded = ControlParams::load(&path).unwrap();
        assert_eq!(loaded, ControlParams::default());
    }
}
