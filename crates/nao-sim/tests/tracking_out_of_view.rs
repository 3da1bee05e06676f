//! The tracker with the cube out of view (issue 12): §4.3.1 thresholds each frame at its
//! maximum back projection, so a frame without the cube still gives a "largest blob", the
//! floor's best match. The machine's vision stage drops such a blob when a frame taken at
//! rest peaks below `track.min_peak_at_rest`, so fine positioning counts the frame as lost instead
//! of stepping to the floor (seed 7 of the rigid-body robot did, and ended as "pushed").
use nalgebra::Vector3;
use nao_control::machine::{Vision, VisionRequest};
use nao_control::robot::Robot;
use nao_control::{ControlParams, PickUp};
use nao_geom::camera::BOTTOM_CAMERA_V33;
use nao_sim::world::{colour_rgb, Cube, SimParams, World};
use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};

#[test]
fn a_frame_without_the_cube_tracks_no_blob() {
    let mut labeller = Box::new(Labeller::new());
    for colour in ["blue", "red", "green", "yellow"] {
        let cube =
            Cube { position: Vector3::new(0.45, 0.0, 0.025), yaw: 0.3, colour: colour_rgb(colour).unwrap() };
        let mut w = World::new(3, [0.0, 0.0, 0.0], vec![cube], SimParams::kinematic(), false).unwrap();
        w.set_head(0.0, 0.4);
        w.step(1.0);
        let f = YuyvFrame::new(w.frame()).unwrap();
        let blob =
            find_saturated_blob(&f, BBox::FULL, 120, 500, &mut labeller).unwrap().expect("the cube in view");
        let model = ObjectModel::from_patch(&f, blob.bbox, Mode::Separable).unwrap();
        let mut tracker = Box::new(Tracker::new(model, TrackerParams::default()));
        let m = PickUp::new(ControlParams::default(), BOTTOM_CAMERA_V33, Mode::Separable, 0.0);
        assert!(m.params().track.min_peak_at_rest > 0, "the rule is on by default");
        w.step(1.0 / 15.0);
        let f = YuyvFrame::new(w.frame()).unwrap();
        let seen = m.run_vision(VisionRequest::Track, &f, &mut tracker, &mut labeller);
        assert!(matches!(seen, Vision::Tracked(Some(_))), "{colour}: the cube in view is tracked");
        let in_view = tracker.last_peak();
        // the head turned away: the cube is out of the bottom camera's view
        w.set_head(1.2, 0.4);
        w.step(1.5);
        let f = YuyvFrame::new(w.frame()).unwrap();
        let raw = tracker.track(&f);
        let away = tracker.last_peak();
        eprintln!("{colour}: peak {in_view} with the cube in view, {away} without; raw blob {raw:?}");
        assert!(raw.is_some(), "{colour}: the thesis's threshold at the maximum still finds a blob");
        assert!(in_view >= m.params().track.min_peak_at_rest && away < m.params().track.min_peak_at_rest);
        let seen = m.run_vision(VisionRequest::Track, &f, &mut tracker, &mut labeller);
        assert_eq!(seen, Vision::Tracked(None), "{colour}: no cube tracked on the floor");
    }
}
