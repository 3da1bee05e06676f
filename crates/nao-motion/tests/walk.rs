//! The walking engine against NAO_FACTS §4: speeds at command 1, the ZMP reference inside the
//! support polygon, the CoM tracking it, feet that never cross, stopping with the feet together.

use nao_motion::leg_ik::{forward, sole_yaw_error, LegSide};
use nao_motion::walk::{
    CommandStatus, FootState, StepParams, Support, WalkCommand, WalkEngine, WalkInput, WalkOutput, WalkParams,
};

fn engine(period: f64) -> WalkEngine {
    let mut p = WalkParams::default();
    p.steps.step_period = period;
    WalkEngine::new(p).expect("engine")
}

fn cmd(vx: f64, vy: f64, vt: f64) -> WalkInput {
    WalkInput { command: WalkCommand::new(vx, vy, vt), ..WalkInput::default() }
}

/// Runs `seconds` of cycles with `input`, checking every cycle, and returns the outputs.
fn run(e: &mut WalkEngine, input: WalkInput, seconds: f64, stats: &mut Stats) -> Vec<WalkOutput> {
    let n = (seconds / 0.01).round() as usize;
    (0..n)
        .map(|_| {
            let o = e.cycle(&input).unwrap_or_else(|err| panic!("cycle failed: {err:?}"));
            stats.check(e.params().steps, &o);
            o
        })
        .collect()
}

#[derive(Default, Debug)]
struct Stats {
    max_zmp_error: f64,
    min_zmp_margin: f64,
    min_foot_gap: f64,
    max_right_yaw_error: f64,
    max_separation: f64,
    max_ik_clamp: f64,
    max_reach_clamp: f64,
    clamped_cycles: usize,
    cycles: usize,
}

fn corners(p: &StepParams, side: LegSide, f: &FootState) -> [[f64; 2]; 4] {
    p.foot.corners(side, &f.pose)
}

/// Convex hull (Andrew's monotone chain), counter-clockwise.
fn hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let cross =
        |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut h: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], p) <= 0.0 {
                h.pop();
            }
            h.push(p);
        }
        h.pop();
    }
    h
}

/// Signed distance of `q` inside the convex counter-clockwise polygon (negative: outside).
fn margin(poly: &[[f64; 2]], q: [f64; 2]) -> f64 {
    let mut m = f64::INFINITY;
    for k in 0..poly.len() {
        let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = (ex * ex + ey * ey).sqrt();
        m = m.min((ex * (q[1] - a[1]) - ey * (q[0] - a[0])) / len);
    }
    m
}

/// Least separation of two convex polygons along their edge normals (negative: overlap).
fn gap(a: &[[f64; 2]; 4], b: &[[f64; 2]; 4]) -> f64 {
    let mut best = f64::NEG_INFINITY;
    for poly in [a, b] {
        for k in 0..4 {
            let (p, q) = (poly[k], poly[(k + 1) % 4]);
            let n = [q[1] - p[1], p[0] - q[0]];
            let len = (n[0] * n[0] + n[1] * n[1]).sqrt();
            let proj = |v: &[f64; 2]| (v[0] * n[0] + v[1] * n[1]) / len;
            let (amin, amax) =
                a.iter().map(proj).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
            let (bmin, bmax) =
                b.iter().map(proj).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
            best = best.max((bmin - amax).max(amin - bmax));
        }
    }
    best
}

impl Stats {
    fn new() -> Self {
        Stats { min_zmp_margin: f64::INFINITY, min_foot_gap: f64::INFINITY, ..Stats::default() }
    }

    fn check(&mut self, p: StepParams, o: &WalkOutput) {
        self.cycles += 1;
        self.max_ik_clamp = self.max_ik_clamp.max(o.ik_clamped.joint);
        self.max_reach_clamp = self.max_reach_clamp.max(o.ik_clamped.reach);
        self.clamped_cycles += usize::from(!o.ik_clamped.is_exact());
        assert!(o.joints().iter().all(|q| q.is_finite()));
        assert_eq!(o.left.hip_yaw_pitch, o.right.hip_yaw_pitch, "one HipYawPitch motor");
        let (l, r) = (corners(&p, LegSide::Left, &o.left_foot), corners(&p, LegSide::Right, &o.right_foot));
        let poly = match o.support {
            Support::Left => {
                assert!(o.left_foot.lift == 0.0);
                hull(l.to_vec())
            }
            Support::Right => {
                assert!(o.right_foot.lift == 0.0);
                hull(r.to_vec())
            }
            Support::Double => {
                assert!(o.left_foot.lift == 0.0 && o.right_foot.lift == 0.0);
                hull(l.iter().chain(r.iter()).copied().collect())
            }
        };
        self.min_zmp_margin = self.min_zmp_margin.min(margin(&poly, o.zmp_reference));
        self.min_foot_gap = self.min_foot_gap.min(gap(&l, &r));
        // MaxStepY is the largest foot separation: with both feet down, in the frame of the
        // foot that was placed relative to the other (the smaller of the two readings)
        let sep = match o.support {
            Support::Double => {
                let (l, r) = (o.left_foot.pose, o.right_foot.pose);
                l.inverse().compose(&r).y.abs().min(r.inverse().compose(&l).y.abs())
            }
            _ => 0.0,
        };
        self.max_separation = self.max_separation.max(sep);
        let e = ((o.cart_zmp[0] - o.zmp_reference[0]).powi(2) + (o.cart_zmp[1] - o.zmp_reference[1]).powi(2))
            .sqrt();
        self.max_zmp_error = self.max_zmp_error.max(e);
        // the right leg uses the left's HipYawPitch: how far its sole's yaw is off
        let h = p.step_height; // silence: the height is checked via lift above
        let _ = h;
        let torso = nalgebra::Isometry3::new(
            nalgebra::Vector3::new(o.odometry.x, o.odometry.y, 0.315),
            nalgebra::Vector3::z() * o.odometry.theta,
        );
        let f = &o.right_foot;
        let want = torso.inverse()
            * nalgebra::Isometry3::new(
                nalgebra::Vector3::new(f.pose.x, f.pose.y, f.lift),
                nalgebra::Vector3::z() * f.pose.theta,
            );
        // the balance feedback changes the support ankle; without sensors it is off
        let yaw = sole_yaw_error(LegSide::Right, &o.right, &want);
        self.max_right_yaw_error = self.max_right_yaw_error.max(yaw.abs());
        if o.ik_clamped.is_exact() {
            let got = forward(LegSide::Right, &o.right);
            assert!(
                (got.translation.vector - want.translation.vector).norm() < 1e-9,
                "right sole placed exactly"
            );
        }
    }

    fn assert_walk_ok(&self) {
        assert!(
            self.min_zmp_margin >= -1e-9,
            "ZMP reference outside the support polygon by {}",
            -self.min_zmp_margin
        );
        assert!(self.min_foot_gap > 0.0, "feet overlap by {}", -self.min_foot_gap);
        assert!(self.max_separation <= 0.14 + 1e-9, "feet opened to {} m", self.max_separation);
        assert!(self.max_zmp_error < 0.01, "cart-table ZMP off the reference by {} m", self.max_zmp_error);
    }

    fn assert_no_clamping(&self) {
        assert_eq!(self.clamped_cycles, 0, "IK clamped: {self:?}");
    }
}

#[test]
fn straight_at_full_speed_is_0_0952_m_per_s() {
    // NAO_FACTS §4: MaxStepX 0.04 m at the fastest step (2.38 Hz, 0.42 s) = 0.0952 m/s
    let mut e = engine(0.42);
    let mut st = Stats::new();
    let out = run(&mut e, cmd(1.0, 0.0, 0.0), 10.0, &mut st);
    let (a, b) = (&out[299], &out[999]);
    let speed = (b.odometry.x - a.odometry.x) / (b.time - a.time);
    println!("straight: {speed:.5} m/s, {st:?}");
    st.assert_walk_ok();
    st.assert_no_clamping();
    assert!((speed - 0.0952).abs() < 0.05 * 0.0952, "speed {speed}");
    assert!(b.odometry.y.abs() < 0.01 && b.odometry.theta.abs() < 1e-9, "{:?}", b.odometry);
    assert!(out.iter().all(|o| o.walking));
}

#[test]
fn straight_at_the_default_period_is_max_step_x_per_half_second() {
    let mut e = engine(0.5);
    let mut st = Stats::new();
    let out = run(&mut e, cmd(1.0, 0.0, 0.0), 10.0, &mut st);
    let (a, b) = (&out[299], &out[999]);
    let speed = (b.odometry.x - a.odometry.x) / (b.time - a.time);
    println!("straight at 0.5 s: {speed:.5} m/s");
    assert!((speed - 0.08).abs() < 0.05 * 0.08, "speed {speed}");
    st.assert_walk_ok();
}

#[test]
fn backwards_at_full_speed() {
    let mut e = engine(0.42);
    let mut st = Stats::new();
    let out = run(&mut e, cmd(-1.0, 0.0, 0.0), 6.0, &mut st);
    let (a, b) = (&out[199], &out[599]);
    let speed = (b.odometry.x - a.odometry.x) / (b.time - a.time);
    assert!((speed + 0.0952).abs() < 0.05 * 0.0952, "speed {speed}");
    st.assert_walk_ok();
    st.assert_no_clamping();
}

#[test]
fn turning_at_full_rate_is_0_831_rad_per_s() {
    // NAO_FACTS §4: MaxStepTheta 0.349 rad at 2.38 Hz = 47.6°/s = 0.831 rad/s
    let mut e = engine(0.42);
    let mut st = Stats::new();
    let out = run(&mut e, cmd(0.0, 0.0, 1.0), 10.0, &mut st);
    let (a, b) = (&out[299], &out[999]);
    let rate = (b.odometry.theta - a.odometry.theta) / (b.time - a.time);
    println!("turning: {rate:.5} rad/s, {st:?}");
    assert!((rate - 0.831).abs() < 0.05 * 0.831, "rate {rate}");
    // turning on the spot: the torso stays near where it started
    assert!(b.odometry.x.hypot(b.odometry.y) < 0.05, "{:?}", b.odometry);
    st.assert_walk_ok();
    st.assert_no_clamping();
    assert!(st.max_right_yaw_error < 0.05, "shared HipYawPitch costs {} rad", st.max_right_yaw_error);
    // and to the right
    let mut e = engine(0.42);
    let out = run(&mut e, cmd(0.0, 0.0, -1.0), 6.0, &mut Stats::new());
    assert!(out[599].odometry.theta < -3.0, "{:?}", out[599].odometry);
}

#[test]
fn sideways_opens_to_max_step_y_and_closes() {
    let mut e = engine(0.42);
    let mut st = Stats::new();
    let out = run(&mut e, cmd(0.0, 1.0, 0.0), 10.0, &mut st);
    // a whole number of step pairs (the body moves sideways on every other step)
    let (a, b) = (&out[299], &out[299 + 8 * 84]);
    let speed = (b.odometry.y - a.odometry.y) / (b.time - a.time);
    // (MaxStepY − separation) per two steps: 0.045 / 0.84 s
    let want = (0.14 - 0.095) / (2.0 * 0.42);
    println!("sideways: {speed:.5} m/s (planned {want:.5}), {st:?}");
    assert!((speed - want).abs() < 0.05 * want, "speed {speed}");
    let widest = out.iter().map(|o| (o.left_foot.pose.y - o.right_foot.pose.y).abs()).fold(0.0, f64::max);
    assert!(widest <= 0.14 + 1e-9 && widest > 0.139, "widest {widest}");
    st.assert_walk_ok();
    st.assert_no_clamping();
}

#[test]
fn stop_brings_the_feet_together_in_double_support() {
    let mut e = engine(0.5);
    let mut st = Stats::new();
    run(&mut e, cmd(1.0, 0.3, 0.5), 4.0, &mut st);
    let out = run(&mut e, cmd(0.0, 0.0, 0.0), 4.0, &mut st);
    let last = out.last().unwrap();
    assert!(!last.walking, "still walking");
    assert_eq!(last.support, Support::Double);
    // feet parallel at the reference separation, side by side
    let (l, r) = (last.left_foot.pose, last.right_foot.pose);
    assert!((l.theta - r.theta).abs() < 1e-12, "not parallel");
    let rel = r.inverse().compose(&l);
    assert!(rel.x.abs() < 1e-12 && (rel.y - 0.095).abs() < 1e-12, "{rel:?}");
    // the CoM at rest over their midpoint
    let mid = [(l.x + r.x) / 2.0, (l.y + r.y) / 2.0];
    assert!((last.com[0] - mid[0]).hypot(last.com[1] - mid[1]) < 2e-3, "{:?} vs {mid:?}", last.com);
    // the stop began with a closing step and ended with 0.4 s of double support
    let tail: Vec<_> = out.iter().rev().take_while(|o| o.support == Support::Double).collect();
    assert!(tail.len() >= 40, "{} cycles of double support at the end", tail.len());
    st.assert_walk_ok();
    st.assert_no_clamping();
    // and it starts again
    let again = run(&mut e, cmd(1.0, 0.0, 0.0), 2.0, &mut st);
    assert!(again.last().unwrap().walking);
}

#[test]
fn non_finite_commands_stop_the_walk() {
    let mut e = engine(0.5);
    let mut st = Stats::new();
    run(&mut e, cmd(1.0, 0.0, 0.0), 3.0, &mut st);
    let out = run(&mut e, cmd(f64::NAN, 0.0, 0.0), 4.0, &mut st);
    assert!(out.iter().all(|o| o.command_status == CommandStatus::NonFiniteZeroed));
    assert!(!out.last().unwrap().walking);
    st.assert_walk_ok();
    // out of range: clamped, so the speed is that of 1.0
    let mut e = engine(0.42);
    let out = run(&mut e, cmd(5.0, 0.0, 0.0), 8.0, &mut Stats::new());
    assert!(out.iter().all(|o| o.command_status == CommandStatus::Clamped));
    let speed = (out[799].odometry.x - out[299].odometry.x) / 5.0;
    assert!((speed - 0.0952).abs() < 0.05 * 0.0952);
}

#[test]
fn changing_commands_keep_every_invariant() {
    // a deterministic sequence of commands over every combination of signs, at both periods
    for period in [0.42, 0.5, 0.6] {
        let mut e = engine(period);
        let mut st = Stats::new();
        let mut seed = 12345u64;
        for _ in 0..20 {
            let mut next = || {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            };
            let c = cmd(next(), next(), next());
            run(&mut e, c, 1.5, &mut st);
        }
        run(&mut e, cmd(0.0, 0.0, 0.0), 3.0, &mut st);
        println!("period {period}: {st:?}");
        st.assert_walk_ok();
        // with the feet kept within MaxStepY no joint leaves its range
        st.assert_no_clamping();
        assert!(e.last_cycle_work() <= nao_motion::walk::MAX_CYCLE_WORK);
    }
}
