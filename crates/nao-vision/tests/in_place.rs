//! The large workspaces are built in place: `Tracker::init_in` and `Labeller::init_in` fill a
//! heap slot on a thread whose whole stack (64 KiB) is far smaller than the tracker (0.87 MB)
//! or the labeller (0.4 MB), and the result tracks exactly like `Tracker::new`'s.

mod scenes;

use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};
use std::mem::MaybeUninit;

/// Runs `f` on a thread with a 64 KiB stack.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(64 << 10).spawn(f).unwrap().join().unwrap()
}

#[test]
fn init_in_builds_on_a_small_stack_and_tracks_like_new() {
    let scene = scenes::scene(11, 0);
    let f0 = YuyvFrame::new(&scene.yuyv).unwrap();
    let mut labeller = Box::new(Labeller::new());
    let blob = find_saturated_blob(&f0, BBox::FULL, 120, 100, &mut labeller).unwrap().unwrap();
    let model = ObjectModel::from_patch(&f0, blob.bbox, Mode::Separable).unwrap();
    let params = TrackerParams { delta: 3, min_area: 20 };
    let frames: Vec<Vec<u8>> = (1..5).map(|n| scenes::scene(11, n).yuyv).collect();

    // built in place, on a stack a sixteenth of the tracker's size, and used there
    let (m, fr) = (model.clone(), frames.clone());
    let (in_place, searched) = on_small_stack(move || {
        let mut slot: Box<MaybeUninit<Tracker>> = Box::new_uninit();
        let tracker = Tracker::init_in(&mut slot, m, params);
        let blobs: Vec<_> = fr.iter().map(|b| tracker.track(&YuyvFrame::new(b).unwrap())).collect();
        let mut lslot: Box<MaybeUninit<Labeller>> = Box::new_uninit();
        let labeller = Labeller::init_in(&mut lslot);
        let f = YuyvFrame::new(&fr[0]).unwrap();
        (blobs, find_saturated_blob(&f, BBox::FULL, 120, 100, labeller).unwrap())
    });

    let mut tracker = Box::new(Tracker::new(model, params));
    let by_value: Vec<_> = frames.iter().map(|b| tracker.track(&YuyvFrame::new(b).unwrap())).collect();
    assert!(by_value.iter().all(Option::is_some), "the cube must be found in every frame");
    assert_eq!(in_place, by_value);
    let f = YuyvFrame::new(&frames[0]).unwrap();
    assert_eq!(searched, find_saturated_blob(&f, BBox::FULL, 120, 100, &mut labeller).unwrap());
}

/// Built in a heap slot (`Box::new_uninit()`, as nao-sim does), no big stack is needed either.
#[test]
fn boxed_constructors_build_on_a_small_stack() {
    let scene = scenes::scene(12, 0);
    let f0 = YuyvFrame::new(&scene.yuyv).unwrap();
    let mut lslot = Box::<Labeller>::new_uninit();
    let labeller = Labeller::init_in(&mut lslot);
    let blob = find_saturated_blob(&f0, BBox::FULL, 120, 100, labeller).unwrap().unwrap();
    let model = ObjectModel::from_patch(&f0, blob.bbox, Mode::Separable).unwrap();
    let bytes = scenes::scene(12, 1).yuyv;
    let mut by_value = Box::new(Tracker::new(model.clone(), TrackerParams::default()));
    let want = by_value.track(&YuyvFrame::new(&bytes).unwrap());
    let got = on_small_stack(move || {
        let mut slot = Box::<Tracker>::new_uninit();
        let t = Tracker::init_in(&mut slot, model, TrackerParams::default());
        let mut lslot = Box::<Labeller>::new_uninit();
        let _labeller = Labeller::init_in(&mut lslot);
        t.track(&YuyvFrame::new(&bytes).unwrap())
    });
    assert!(want.is_some());
    assert_eq!(got, want);
}
