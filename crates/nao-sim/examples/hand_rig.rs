//! The dynamic hand on the table rig ([`nao_sim::dynamic::rig`], as `tests/dynamic_grasp.rs`):
//! the standing robot holds its right arm forward, palm down; a foam cube of edge SIZE mm is
//! placed on a table at (CX, CY, CZ) mm in the open hand's `r_gripper` frame; optionally the
//! open hand first descends DESCEND mm onto it; the hand closes; then the thumb tip rises LIFT
//! m (palm down, 1 s), or with DROP = 1 the table is removed instead.
//! `cargo run --release -p nao-sim --example hand_rig -- CX CY CZ [LIFT] [HAND_FRICTION]
//! [SIZE] [HAND_KP] [CUBE_FRICTION] [DESCEND] [DROP] [FOAM_MODULUS]` (Pa; 0 makes the
//! cube rigid).
//!
//! Measured 2026-12-16 (defaults): `38 0 -28` (the 5 cm foam cube) stops the fingers at
//! RHand 0.36 with 8.7 N of squeeze and 6 mm of indentation, is lifted 4.1 cm and held (4.3 cm
//! 1 s later); `... 0 0 0` (rigid) slips out; `38 0 -65` (the hand too high) and `38 35 -28`
//! (sideways) are not held; with DROP the foam cube hangs in the hand.

use nalgebra::Vector3;
use nao_sim::dynamic::rig::{RigCube, RigError, TableRig};
use nao_sim::dynamic::DynamicParams;

fn main() -> Result<(), RigError> {
    let a: Vec<f64> = std::env::args().skip(1).filter_map(|s| s.parse().ok()).collect();
    let get = |i: usize, d: f64| a.get(i).copied().unwrap_or(d);
    let (cx, cy, cz, lift) = (get(0, 30.0) / 1e3, get(1, 0.0) / 1e3, get(2, -30.0) / 1e3, get(3, 0.05));
    let mut params = DynamicParams::default();
    params.hand.friction = get(4, params.hand.friction);
    params.hand.kp = get(6, params.hand.kp);
    let mut cube = RigCube::foam(get(5, 50.0) / 1e3);
    cube.friction = get(7, cube.friction);
    let e = get(10, cube.foam.modulus);
    cube.foam.enabled = e > 0.0;
    cube.foam.modulus = e.max(1.0);
    let mut rig = TableRig::new([cx, cy, cz], cube, params)?;
    let g = rig.room_from_gripper;
    println!(
        "gripper {:.3?} rpy {:.3?} hand q {:.3}",
        g.translation.vector,
        g.rotation.euler_angles(),
        rig.hand_angle()?
    );
    let descend = get(8, 0.0) / 1e3;
    if descend > 0.0 {
        rig.move_thumb(Vector3::new(0.0, 0.0, -descend), 0.5)?;
        println!(
            "descended: {:?} cube {:.4?} indentation {:.4}",
            rig.grip(),
            rig.cube_position(),
            rig.indentation()
        );
    }
    let start = rig.cube_position();
    let j = rig.model.joint("RHand")?;
    rig.q[j] = 0.0;
    let q = rig.q.clone();
    rig.nao.set_targets(&q)?;
    let mut vmax: f64 = 0.0;
    for k in 0..100 {
        rig.run(0.01)?;
        vmax = vmax.max(rig.cube_speed());
        if k % 20 == 19 {
            println!(
                "close t+{:.2} hand q {:.3} {:?} moved {:.4?} (gripper frame) indentation {:.4}",
                (k + 1) as f64 * 0.01,
                rig.hand_angle()?,
                rig.grip(),
                g.rotation.inverse() * (rig.cube_position() - start),
                rig.indentation()
            );
        }
    }
    println!("max cube speed while closing {vmax:.3} m/s");
    if get(9, 0.0) > 0.0 {
        rig.remove_table();
        for k in 0..5 {
            rig.run(0.2)?;
            let gr = rig.grip();
            println!(
                "no table t+{:.1} {gr:?} cube dz {:.4} holds {}",
                (k + 1) as f64 * 0.2,
                rig.rise(),
                gr.holds()
            );
        }
        return Ok(());
    }
    if std::env::var("STEPS").is_ok() {
        for k in 0..10 {
            rig.move_thumb(Vector3::new(0.0, 0.0, lift / 10.0), 0.05)?;
            let p = rig.room_from_gripper.inverse() * nalgebra::Point3::from(rig.cube_position());
            println!(
                "lift {k} {:?} rise {:.4} cube in gripper0 {:.4?} ind {:.4} hand {:.3}",
                rig.grip(),
                rig.rise(),
                p.coords,
                rig.indentation(),
                rig.hand_angle()?
            );
        }
    } else {
        rig.move_thumb(Vector3::new(0.0, 0.0, lift), 1.0)?;
    }
    let gr = rig.grip();
    println!(
        "lifted {gr:?} rise {:.4} indentation {:.4} holds {}",
        rig.rise(),
        rig.indentation(),
        gr.holds()
    );
    rig.run(1.0)?;
    let gr = rig.grip();
    println!(
        "1 s later {gr:?} rise {:.4} indentation {:.4} holds {}",
        rig.rise(),
        rig.indentation(),
        gr.holds()
    );
    println!("fallen {}", rig.nao.fallen());
    Ok(())
}
