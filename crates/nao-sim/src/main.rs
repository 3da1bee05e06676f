//! `naopick`: the project's runnable entry point. Until the simulator exists it prints the
//! thesis's camera geometry (Tables 2.1/2.2, eq. 2.8–2.10, eq. 5.1–5.2) and runs the tracker
//! of §4.3 on a synthetic YUYV frame.

use clap::Parser;
use nao_geom::camera::{CameraModel, Pixel, BOTTOM_CAMERA_V33, TOP_CAMERA_V33};
use nao_geom::frames::{Camera, Isometry, Nao, Point3, Torso};
use nao_geom::object::object_position_in_nao;
use nao_geom::plane::Plane;
use nao_vision::frame::YUYV_BYTES;
use nao_vision::{find_saturated_blob, BBox, Labeller, Mode, ObjectModel, Tracker, TrackerParams, YuyvFrame};

#[derive(Parser)]
#[command(name = "naopick", about = "naopick: the thesis's camera geometry and tracker (simulator: not built yet)")]
struct Args {
    /// Head pitch in radians for the floor-intersection example (positive looks down).
    #[arg(long, default_value_t = 0.3)]
    head_pitch: f64,
}

fn describe(name: &str, cam: &CameraModel) {
    let i = cam.intrinsics;
    println!("{name}: fx {:.5} fy {:.5} px {:.5} py {:.5} dist (k1,k2,p1,p2,k3) {:?}", i.fx, i.fy, i.px, i.py, cam.distortion.to_opencv());
    let (l, _) = cam.pixel_to_angles(Pixel::new(0.0, i.py)).unwrap_or((f64::NAN, 0.0));
    let (r, _) = cam.pixel_to_angles(Pixel::new(319.0, i.py)).unwrap_or((f64::NAN, 0.0));
    let (_, t) = cam.pixel_to_angles(Pixel::new(i.px, 0.0)).unwrap_or((0.0, f64::NAN));
    let (_, b) = cam.pixel_to_angles(Pixel::new(i.px, 239.0)).unwrap_or((0.0, f64::NAN));
    println!("  horizontal FOV {:.1}°, vertical FOV {:.1}° (through the lens model)", (l - r).to_degrees(), (b - t).to_degrees());
    for corner in [Pixel::new(0.0, 0.0), Pixel::new(319.0, 239.0)] {
        if let Ok(ideal) = cam.undistort(corner) {
            println!("  corner ({}, {}) undistorts to ({:.2}, {:.2})", corner.x, corner.y, ideal.x, ideal.y);
        }
    }
}

fn main() {
    let args = Args::parse();
    println!("== Camera calibrations (Tables 2.1, 2.2) ==");
    describe("bottom", &BOTTOM_CAMERA_V33);
    describe("top", &TOP_CAMERA_V33);

    println!("\n== Object on the floor (eq. 5.1-5.2), bottom camera, head pitch {:.2} rad ==", args.head_pitch);
    // Bottom camera: 0.0488 m ahead, 0.02381 m above HeadPitch, tilted 40° (NAO_FACTS §3.1);
    // HeadPitch 0.1265 m above the torso; torso 0.33 m above the floor, upright.
    let head_from_camera = Isometry::<Camera, Torso>::from_xyz_rpy([0.0488, 0.0, 0.02381], [0.0, 0.6981, 0.0]);
    let torso_from_head = Isometry::<Torso, Torso>::from_xyz_rpy([0.0, 0.0, 0.1265], [0.0, args.head_pitch, 0.0]);
    let torso_from_camera = torso_from_head * head_from_camera;
    let floor = Plane::<Torso>::new(0.0, 0.0, 1.0, 0.33).expect("valid plane");
    let nao_from_torso = Isometry::<Torso, Nao>::from_translation(0.0, 0.0, 0.33);
    for px in [Pixel::new(160.0, 120.0), Pixel::new(160.0, 80.0), Pixel::new(40.0, 200.0), Pixel::new(160.0, 0.0)] {
        match object_position_in_nao(&BOTTOM_CAMERA_V33, px, &floor, &torso_from_camera, &nao_from_torso) {
            Ok(p) => println!("  pixel ({:>5.1}, {:>5.1}) -> floor point ({:.3}, {:.3}) m in the Nao frame", px.x, px.y, p.x(), p.y()),
            Err(e) => println!("  pixel ({:>5.1}, {:>5.1}) -> {e}", px.x, px.y),
        }
    }
    let _ = Point3::<Nao>::origin();

    println!("\n== Tracker (§4.2-4.3) on a synthetic frame ==");
    let mut bytes = vec![0u8; YUYV_BYTES];
    for y in 0..240usize {
        for x in (0..320usize).step_by(2) {
            let i = y * 640 + x * 2;
            let cube = (180..220).contains(&x) && (130..165).contains(&y);
            let floor_y = 118 + ((x * 7 + y * 13) % 9) as u8;
            bytes[i..i + 4].copy_from_slice(&if cube { [62, 205, 64, 112] } else { [floor_y, 124, floor_y + 2, 133] });
        }
    }
    let frame = YuyvFrame::new(&bytes).expect("frame size");
    let mut labeller = Box::new(Labeller::new());
    match find_saturated_blob(&frame, BBox::FULL, 120, 500, &mut labeller) {
        Ok(Some(blob)) => {
            println!("  specified object: bbox {:?}, area {}", blob.bbox, blob.area);
            match ObjectModel::from_patch(&frame, blob.bbox, Mode::Separable) {
                Ok(model) => {
                    let mut tracker = Box::new(Tracker::new(model, TrackerParams::default()));
                    println!("  ambiguous table cells: {:.2} %", 100.0 * tracker.ambiguous_cell_fraction());
                    println!("  track(): {:?}", tracker.track(&frame));
                }
                Err(e) => println!("  model: {e}"),
            }
        }
        Ok(None) => println!("  no saturated blob"),
        Err(e) => println!("  error: {e}"),
    }
    println!("\n(The simulator — rapier Nao, rendered frames, experiments — is not built yet.)");
}
