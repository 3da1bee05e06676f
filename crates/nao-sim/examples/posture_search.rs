//! Explores bowed postures (knee and ankle pitch, hip at its limit): for each, the right hand's
//! best palm-down orientation with the thumb 75 mm above p_o, and whether p_o is in view.
use nalgebra::{Isometry3, Point3, Translation3, Vector3};
use nao_sim::model::RobotModel;
use nao_sim::world::bowed;

fn main() {
    let m = RobotModel::nao_v33();
    let cam = nao_geom::camera::BOTTOM_CAMERA_V33;
    for knee in [1.0, 1.2, 1.4, 1.6, 1.8, 2.0] {
        for ankle in [-0.7, -0.9, -1.07, -1.18] {
            for hip in [-1.53, -1.3, -1.1] {
                let mut q = bowed(&m);
                for (n, v) in [
                    ("LKneePitch", knee),
                    ("RKneePitch", knee),
                    ("LAnklePitch", ankle),
                    ("RAnklePitch", ankle),
                    ("LHipPitch", hip),
                    ("RHipPitch", hip),
                ] {
                    q[m.joint(n).unwrap()] = v;
                }
                let poses = m.forward(&q);
                let (r, l) = (m.link("r_sole").unwrap(), m.link("l_sole").unwrap());
                let mid = (poses[r].translation.vector + poses[l].translation.vector) / 2.0;
                let torso_from_nao = Isometry3::from_parts(Translation3::from(mid), poses[r].rotation);
                let target = torso_from_nao * Point3::new(0.35, -0.06, 0.075);
                let up = torso_from_nao.rotation * Vector3::z();
                let shoulder = torso_from_nao.inverse()
                    * Point3::from(poses[m.link("RBicep").unwrap()].translation.vector);
                let tilt = torso_from_nao.inverse() * poses[m.link("torso").unwrap()].rotation * Vector3::z();
                let palm = |target: Point3<f64>| match m.ik_right_thumb_oriented(target.coords, Some(up), &q)
                {
                    Ok(s) => {
                        let p = m.forward(&s);
                        let hz = p[m.link("r_gripper").unwrap()].rotation * Vector3::z();
                        (
                            hz.dot(&up),
                            (p[m.link("r_thumb_tip").unwrap()].translation.vector - target.coords).norm(),
                        )
                    }
                    Err(_) => (f64::NAN, f64::NAN),
                };
                let (dot, err) = palm(target);
                let (low, _) = palm(torso_from_nao * Point3::new(0.35, -0.06, 0.045));
                let (near, _) = palm(torso_from_nao * Point3::new(0.32, -0.03, 0.045));
                let c = poses[m.link("CameraBottom_frame").unwrap()].inverse()
                    * torso_from_nao
                    * Point3::new(0.35, -0.06, 0.025);
                let px = cam
                    .project_in_domain(&nao_geom::frames::Point3::<nao_geom::frames::Optical>::new(
                        -c.y, -c.z, c.x,
                    ))
                    .ok()
                    .filter(|p| cam.contains(*p));
                if std::env::var_os("NAOPICK_TORSO").is_some() {
                    println!("p_o + 75 mm in the torso frame {:.3?}", target.coords.as_slice());
                }
                println!("knee {knee:.2} ankle {ankle:.2} hip {hip:.2}: shoulder z {:.3} x {:.3}, torso tilt {:.2}, palm·up {dot:.2} (thumb err {err:.4}) lowered {low:.2} nearer {near:.2}, p_o px {:?}", shoulder.z, shoulder.x, tilt.z.acos(), px.map(|p| (p.x as i32, p.y as i32)));
            }
        }
    }
}
