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
    let cases: [(Spoil, &str); 23] = [
        (|p| p.head.gain_yaw = f64::NAN, "head.gain_yaw"),
        (|p| p.head.max_step = 0.0, "head.max_step"),
        (|p| p.head.max_step = f64::NAN, "head.max_step"),
        (|p| p.head.max_step_widths = -1.0, "head.max_step_widths"),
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
        (|p| p.hand_check.min_hand_opening = 1.0, "hand_check.min_hand_opening"),
        (|p| p.hand_check.min_hand_opening = f64::NAN, "hand_check.min_hand_opening"),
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
mod legacy {
    extern crate std;
    use super::ControlParams;
    use std::string::ToString;

    /// A file of the form written before `walk.min_peak` became `track.min_peak_at_rest`: the
    /// defaults' TOML with `min_peak = value` in `[walk]` and no `[track]` table.
    fn older_file(value: u8) -> std::string::String {
        let text = ControlParams::default().to_toml();
        let track = "[track]\nmin_peak_at_rest = 128\n";
        assert!(text.contains(track), "the defaults' TOML has the [track] table");
        text.replace(track, "")
            .replace("stop_steps = 10\n", &std::format!("stop_steps = 10\nmin_peak = {value}\n"))
    }

    /// Older parameter files name `track.min_peak_at_rest` `walk.min_peak`: they load with the
    /// same value, by every path (`from_toml`, `from_toml_over` both ways, `load` through
    /// `extends`); a file that gives both names with different values is an error naming both.
    #[test]
    fn an_older_file_with_walk_min_peak_loads_to_the_same_value() {
        for value in [0u8, 77, 128] {
            let old = older_file(value);
            let p = ControlParams::from_toml(&old).unwrap();
            assert_eq!(p.track.min_peak_at_rest, value, "from_toml, walk.min_peak = {value}");
            assert_eq!(
                ControlParams { track: ControlParams::default().track, ..p },
                ControlParams::default()
            );
            let new = ControlParams::default().to_toml();
            let overlay = std::format!("[walk]\nmin_peak = {value}\n");
            assert_eq!(ControlParams::from_toml_over(&new, &overlay).unwrap().track.min_peak_at_rest, value);
            let overlay = std::format!("[track]\nmin_peak_at_rest = {value}\n");
            assert_eq!(ControlParams::from_toml_over(&old, &overlay).unwrap().track.min_peak_at_rest, value);
            let over_old = ControlParams::from_toml_over(&old, "[walk]\nc_x = 4.0\n").unwrap();
            assert_eq!((over_old.track.min_peak_at_rest, over_old.walk.c_x), (value, 4.0));
            // load: an older file extending a newer one, and a newer one extending an older one
            let dir = std::env::temp_dir()
                .join(std::format!("naopick-params-legacy-{}-{value}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(dir.join("new.toml"), &new).unwrap();
            std::fs::write(dir.join("old.toml"), &old).unwrap();
            std::fs::write(
                dir.join("old_over_new.toml"),
                std::format!("extends = \"new.toml\"\n[walk]\nmin_peak = {value}\n"),
            )
            .unwrap();
            std::fs::write(dir.join("new_over_old.toml"), "extends = \"old.toml\"\n[grasp]\nlambda = 0.5\n")
                .unwrap();
            for name in ["old.toml", "old_over_new.toml", "new_over_old.toml"] {
                let p = ControlParams::load(&dir.join(name)).unwrap();
                assert_eq!(p.track.min_peak_at_rest, value, "load {name}");
            }
            std::fs::remove_dir_all(&dir).unwrap();
        }
        // a file without either name (older still) gets the default
        let older = older_file(5).replace("min_peak = 5\n", "");
        assert_eq!(ControlParams::from_toml(&older).unwrap(), ControlParams::default());
        // both names: the same value loads, different values are an error naming both
        let both = older_file(128) + "\n[track]\nmin_peak_at_rest = 128\n";
        assert_eq!(ControlParams::from_toml(&both).unwrap(), ControlParams::default());
        let err =
            ControlParams::from_toml(&(older_file(64) + "\n[track]\nmin_peak_at_rest = 128\n")).unwrap_err();
        assert!(err.contains("walk.min_peak") && err.contains("track.min_peak_at_rest"), "{err}");
        // other unknown keys stay errors, with the parser's message
        let bad = older_file(64).replace("[walk]", "[walk]\nspeed = 3.0");
        assert!(ControlParams::from_toml(&bad).unwrap_err().contains("speed"));
        let bad = ControlParams::default().to_toml().replace("[walk]", "[walk]\nspeed = 3.0");
        assert_eq!(
            ControlParams::from_toml(&bad).unwrap_err(),
            toml::from_str::<ControlParams>(&bad).unwrap_err().to_string()
        );
    }
}

#[cfg(feature = "std")]
mod asset_tests {
    extern crate std;
    use super::ControlParams;

    fn asset(name: &str) -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)
    }

    /// `assets/params_thesis.toml` holds exactly the documented defaults, the thesis's values
    /// (it cannot drift).
    #[test]
    fn assets_params_thesis_toml_equals_the_defaults() {
        let loaded = ControlParams::load(&asset("params_thesis.toml")).unwrap();
        assert_eq!(loaded, ControlParams::default());
    }

    /// `assets/params.toml`, the robot's file, is the thesis's but the five keys it documents
    /// as CHANGED, and [`ControlParams::robot`] is that file.
    #[test]
    fn the_robots_file_is_the_thesis_file_but_five_keys() {
        let text = std::fs::read_to_string(asset("params.toml")).unwrap();
        assert_eq!(text.matches("# CHANGED").count(), 5);
        let robot = ControlParams::load(&asset("params.toml")).unwrap();
        assert_eq!(ControlParams::robot().unwrap(), robot);
        let mut expected = ControlParams::default();
        expected.grasp.target_offset_px = [35.0, -25.0];
        expected.grasp.start_xy = [0.335, -0.05];
        expected.grasp.raise_after_close = 0.05;
        expected.hand_check.min_hand_opening = 0.05;
        expected.machine.max_bow_temperature = 65.0;
        assert_eq!(robot, expected);
    }
}
