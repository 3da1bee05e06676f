//! The dynamic robot's parameters ([`DynamicParams`], `[dynamic]` in the sim params).

use serde::Deserialize;

use super::{hand, DynamicError, ThermalParams};

/// Parameters of the dynamic robot. Every field says where its value comes from.
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicParams {
    /// Physics step, s. Ours, measured: 2 ms stands still (RUST_NOTES; re-measured in the
    /// report); 5 ms drifts 19 mm in 5 s. Must divide [`DynamicParams::cycle`].
    pub dt: f64,
    /// Solver iterations (rapier `num_solver_iterations`, its substeps). Ours, measured:
    /// 8 (4 drifts 11 mm in 5 s, RUST_NOTES).
    pub iterations: usize,
    /// rapier `num_internal_pgs_iterations`: Gauss–Seidel sweeps per solver iteration. Ours,
    /// measured: 4 sweeps bring a motor's static stiffness to its kp (`examples/motor_rig.rs`)
    /// but the standing robot drifts no less (60 s: 0.39 mm against 0.23 mm for 1 sweep in
    /// 30 s) at 1.4× the cost per step, and single support fails the same; 1 (rapier's default).
    pub pgs_iterations: usize,
    /// The robot's control cycle, s: 10 ms, the DCM cycle of NAOqi 1.x (SPEC §6's 10 ms).
    pub cycle: f64,
    /// Motor stiffness (position gain), N·m/rad, every joint. Ours, measured (standing 60 s at
    /// 2 ms / 8 iterations, torso drift after the first second): kp 100 / kd 0.5 drifts
    /// 0.85 mm, 200 / 0.5 drifts 0.42 mm and tilts 0.020 rad at most; 30 leans the robot
    /// 0.14 rad (RUST_NOTES). rapier's motor is softer than kp under a steady load: a hinge
    /// rig (`examples/motor_rig.rs`) sags as if kp 200 were about 125 N·m/rad at 8
    /// iterations (17 at 1 iteration; see [`DynamicParams::pgs_iterations`]).
    pub kp: f64,
    /// Motor damping (velocity gain), N·m·s/rad, every joint. Ours, measured with kp 200:
    /// rapier's implicit motor holds position worse as kd grows (kd enters the spring's
    /// denominator) — with kp 100, kd 1 drifts 4 mm in 30 s, kd 2 sags 18 mm and kd 3 topples
    /// the standing robot; with kp 200, kd 0.5 drifts 0.42 mm in 60 s, 0.2 drifts 0.25 mm and
    /// 0.1 drifts 0.24 mm, tilts 0.015 rad at most and settles after a 0.5 N·s push within
    /// 2 s (torso < 0.3 mm/s); 0.1 is the choice.
    pub kd: f64,
    /// Coulomb friction of the robot's colliders and of the floor [`super::room_world`] makes. Ours:
    /// 0.7, the value physics.rs uses for foam on a carpet-like floor (rapier averages the
    /// two colliders' coefficients).
    pub friction: f64,
    /// Linear damping of every robot body, 1/s (rapier's air drag). Ours: 0 (no drag).
    pub linear_damping: f64,
    /// Angular damping of every robot body, 1/s. Ours: 0 (joint damping is `kd`).
    pub angular_damping: f64,
    /// Thickness of the sole boxes, m. Ours: 4 mm (the FSR layer; the rest of the foot's
    /// URDF box sits above it).
    pub sole_thickness: f64,
    /// Torso tilt from the vertical (from the inertial unit's roll and pitch) beyond which the
    /// fall manager latches "fallen", rad. Ours: 0.75 rad (43°); NAOqi's own threshold was
    /// not found. A robot pushed with 0.5 N·s tilts < 0.1 rad and recovers (measured).
    pub fall_tilt: f64,
    /// Encoder noise, standard deviation, rad, before quantisation. Ours (an assumption):
    /// 0.5 LSB of the 12-bit encoder.
    pub encoder_noise: f64,
    /// Encoder resolution, rad per count: 2π/4096, the V3.3's 12-bit magnetic rotary encoders
    /// (Aldebaran's joint documentation, "12 bit precision, i.e. 4096 values per turn";
    /// not checked against NAO_FACTS — an assumption until it is).
    pub encoder_lsb: f64,
    /// Gyrometer noise, standard deviation, rad/s. Ours (an assumption).
    pub gyro_noise: f64,
    /// Accelerometer noise, standard deviation, m/s². Ours (an assumption).
    pub accel_noise: f64,
    /// Time constant of the inertial board's accelerometer–gyrometer fusion (NAOqi's
    /// `AngleX`/`AngleY`, [`super::sensors::InertialBoard`]), s. Ours (an assumption): 0.5. Aldebaran
    /// documents the algorithm ("accelerometer is the only absolute reference and give the
    /// good torso angle in static mode ... in dynamic mode, a fusion of compute angle from
    /// accelerometer and gyrometer is done", doc.aldebaran.com/2-4/family/robots/
    /// inertial_robot.html) but not its constants.
    pub board_fusion_time: f64,
    /// Gravity, m/s², along the room's −z [`super::room_world`] sets.
    pub gravity: f64,
    /// rapier `warmstart_joints`: joint impulses carried over between steps. Ours, measured:
    /// no effect on standing drift, +15 % cost; off.
    pub warmstart_joints: bool,
    /// The robot's motorised revolute joints solved four at a time on rapier's SIMD joint path
    /// (`vendor/rapier3d`'s patch: rapier `min_simd_color_joints` 2 instead of upstream's 64),
    /// instead of one by one. Ours, measured (session 17, the module doc of [`super::solver`]):
    /// the same rows in another Gauss–Seidel order, 18 / 9 / 12 % fewer instructions per
    /// simulated second standing / walking / kneeling at 2 ms / 8 / 1, but the closed loop
    /// (its grasp fit to the scalar order) loses trials; off.
    #[serde(default)]
    pub simd_joints: bool,
    /// rapier `FrictionModel::Coulomb` (one friction constraint per contact point) instead of
    /// the default simplified model. Ours, measured: no effect on standing drift; off.
    pub coulomb_friction: bool,
    /// rapier `contact_recycling` (reuse contacts while a pair barely moves). Ours, measured:
    /// turning it off does not stop the feet's creep; but with it on, a cube held in the hand
    /// drops the moment the hand stops (the recycled contacts of the resting pair lose the
    /// squeeze; `examples/hand_rig.rs 22 0 -31 0.05 0.7 25` lifts a 2.5 cm cube, which drops
    /// when the hand stops with `RECYCLE=1` and stays with it off, as `tests/dynamic_grasp.rs`
    /// checks), and with it off the kneeling bow of `tests/dynamic_motions.rs` no longer holds.
    /// So: on (rapier's default), and turned off by the robot while its right hand is closed
    /// (target below half open).
    pub contact_recycling: bool,
    /// rapier `friction_in_bias_pass`: friction also solved in the position-correcting pass.
    /// Ours, measured: without it the feet creep sideways (the left sole 3.7 mm in 30 s,
    /// whatever the friction coefficient); with it 0.6 mm in 60 s.
    pub friction_in_bias_pass: bool,
    /// Natural frequency of rapier's contacts against fixed bodies (the floor, the walls), Hz
    /// (`static_contact_softness`; rapier's default 60). Ours, measured (`FRONT=1 POSE=1
    /// LFINGERS=1 grasp_trace 1`): with 60 Hz the support hand's finger plate (the URDF's
    /// 10 g `l_fingers` box) sinks 19 mm into the floor once the kneeling bow's weight is on it
    /// (1.2 mm while lightly loaded), so the kneeling torso pitches 1.10 rad with the right
    /// shoulder 0.219 m up, against 1.01 rad and 0.234 m for the same joint angles resting on
    /// the shapes (the kinematic kneel, `world::body::nao_from_torso_kneeling`); with 240 Hz it
    /// sinks 0–3 mm and the torso pitches 1.02 rad, the shoulder 0.232 m up; the soles sink
    /// 0.12 mm instead of 1.9 mm (`dyn_probe` argument 12).
    pub static_contact_hz: f64,
    /// Joints as rapier multibody (reduced-coordinate) joints instead of impulse joints.
    /// Ours, measured: see the module documentation; false.
    pub multibody: bool,
    /// The right hand: its compliant finger motor and its friction ([`hand`]).
    pub hand: hand::HandParams,
    /// The motors' heating and thermal protection (`[dynamic.thermal]`; [`super::thermal`]).
    pub thermal: ThermalParams,
    /// A cheaper solver setting while the robot only stands or walks (`[dynamic.phase_solver]`,
    /// [`PhaseSolverParams`]).
    #[serde(default)]
    pub phase_solver: PhaseSolverParams,
}

/// A phase-adaptive solver (issue 12's speed): the physics step, iterations, PGS sweeps and
/// joint layout of [`PhaseSolverParams`] while the walking engine holds the legs (standing,
/// walking, the walk-to of fine positioning) and the right hand is open; the accurate ones of
/// [`DynamicParams`] (`dt`, `iterations`, `pgs_iterations`, `simd_joints`) while a recorded
/// motion plays (bow, sit-up, stand-up, and the grasp in the bow: the robot is off its feet),
/// while the hand is closed and, unless [`PhaseSolverParams::walk_to`], while a walk-to is under
/// way. The switch happens between two 10 ms cycles (the setting's step must divide
/// [`DynamicParams::cycle`]). Off ([`PhaseSolverParams::enabled`] false), the physics is the
/// accurate setting's bit for bit. Ours, measured (session 18, the module doc of
/// [`super::solver`]).
#[derive(Clone, Debug, Deserialize, serde::Serialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct PhaseSolverParams {
    /// Whether the cheap setting is used at all. Ours, measured (session 18, [`super::solver`]):
    /// off. 2.5 ms / 6 / 1 while standing and walking cuts a trial's instructions by 22 %
    /// (seed 1: 0.945 → 0.740 G a simulated second), but every variant tried (walk-to and
    /// standing cheap or not) succeeds in 13–14 of seeds 1–20 against 19 with it off.
    pub enabled: bool,
    /// The cheap phases' physics step, s (must divide [`DynamicParams::cycle`]). Ours: 2.5 ms,
    /// the cheapest setting measured that walks (session 15).
    pub dt: f64,
    /// The cheap phases' solver iterations. Ours: 6 (session 15: 2.5 ms / 6 / 1 is the best
    /// closed loop of the cheap settings).
    pub iterations: usize,
    /// The cheap phases' PGS sweeps per iteration. Ours: 1.
    pub pgs_iterations: usize,
    /// The cheap phases' joints on rapier's SIMD joint path ([`DynamicParams::simd_joints`]).
    pub simd_joints: bool,
    /// Whether a walk-to (fine positioning's footsteps) also runs cheap; false keeps it
    /// accurate (the bow starts from where it ends).
    pub walk_to: bool,
    /// Whether standing still (the walking engine holding the legs with no step planned) also
    /// runs cheap; false keeps it accurate, so a recorded motion starts from the accurate
    /// setting's stance.
    pub standing: bool,
    /// Whether walking (steps planned: the walk and, with [`Self::walk_to`], the walk-to) runs
    /// cheap; false keeps every step accurate, so that with [`Self::standing`] only standing
    /// still (the search's head scan, the wait in `Cool`) is cheap. Ours: true (session 18's
    /// variants all stepped cheap).
    pub stepping: bool,
}

impl Default for PhaseSolverParams {
    fn default() -> Self {
        Self {
            enabled: false,
            dt: 0.0025,
            iterations: 6,
            pgs_iterations: 1,
            simd_joints: false,
            walk_to: true,
            standing: true,
            stepping: true,
        }
    }
}

impl PhaseSolverParams {
    /// Checks the cheap setting against the robot's `cycle`; the error names the field.
    pub fn validate(&self, cycle: f64) -> Result<(), DynamicError> {
        super::error::check_positive(self.dt, "phase_solver.dt")?;
        if self.iterations == 0 {
            return Err(DynamicError::Param { field: "phase_solver.iterations", why: "must be >= 1" });
        }
        if self.pgs_iterations == 0 {
            return Err(DynamicError::Param { field: "phase_solver.pgs_iterations", why: "must be >= 1" });
        }
        super::error::check_divides_cycle(self.dt, cycle, "phase_solver.dt")?;
        Ok(())
    }
}

impl Default for DynamicParams {
    fn default() -> Self {
        Self {
            dt: 0.002,
            iterations: 8,
            pgs_iterations: 1,
            cycle: 0.010,
            kp: 200.0,
            kd: 0.1,
            friction: 0.7,
            linear_damping: 0.0,
            angular_damping: 0.0,
            sole_thickness: 0.004,
            fall_tilt: 0.75,
            encoder_noise: 0.5 * std::f64::consts::TAU / 4096.0,
            encoder_lsb: std::f64::consts::TAU / 4096.0,
            gyro_noise: 0.005,
            accel_noise: 0.05,
            board_fusion_time: 0.5,
            gravity: 9.81,
            warmstart_joints: false,
            simd_joints: false,
            coulomb_friction: false,
            contact_recycling: true,
            friction_in_bias_pass: true,
            static_contact_hz: 60.0,
            multibody: false,
            hand: hand::HandParams::default(),
            thermal: ThermalParams::default(),
            phase_solver: PhaseSolverParams::default(),
        }
    }
}

impl DynamicParams {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<(), DynamicError> {
        use super::error::{check_non_negative as non_negative, check_positive as positive};
        positive(self.dt, "dt")?;
        positive(self.cycle, "cycle")?;
        positive(self.sole_thickness, "sole_thickness")?;
        positive(self.fall_tilt, "fall_tilt")?;
        positive(self.encoder_lsb, "encoder_lsb")?;
        positive(self.board_fusion_time, "board_fusion_time")?;
        positive(self.static_contact_hz, "static_contact_hz")?;
        non_negative(self.kp, "kp")?;
        non_negative(self.kd, "kd")?;
        non_negative(self.friction, "friction")?;
        non_negative(self.linear_damping, "linear_damping")?;
        non_negative(self.angular_damping, "angular_damping")?;
        non_negative(self.encoder_noise, "encoder_noise")?;
        non_negative(self.gyro_noise, "gyro_noise")?;
        non_negative(self.accel_noise, "accel_noise")?;
        non_negative(self.gravity, "gravity")?;
        self.hand.validate()?;
        if self.iterations == 0 {
            return Err(DynamicError::Param { field: "iterations", why: "must be >= 1" });
        }
        if self.pgs_iterations == 0 {
            return Err(DynamicError::Param { field: "pgs_iterations", why: "must be >= 1" });
        }
        self.thermal.validate()?;
        self.phase_solver.validate(self.cycle)?;
        super::error::check_divides_cycle(self.dt, self.cycle, "dt")?;
        Ok(())
    }

    /// Physics substeps per robot cycle.
    pub fn substeps(&self) -> usize {
        (self.cycle / self.dt).round().max(1.0) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::DynamicParams;

    #[test]
    fn a_non_positive_static_contact_frequency_is_rejected_by_name() {
        let p = DynamicParams::default();
        assert!(p.validate().is_ok());
        for bad in [0.0, -60.0, f64::NAN, f64::INFINITY] {
            let e = DynamicParams { static_contact_hz: bad, ..p.clone() }.validate().unwrap_err();
            assert!(e.to_string().contains("static_contact_hz"), "{bad}: {e}");
        }
    }

    #[test]
    fn a_phase_solver_step_that_does_not_divide_the_cycle_is_rejected_by_name() {
        let p = DynamicParams::default();
        for dt in [0.003, 0.0, f64::NAN, 0.02] {
            let phase_solver = super::PhaseSolverParams { dt, ..p.phase_solver.clone() };
            let e = DynamicParams { phase_solver, ..p.clone() }.validate().unwrap_err();
            assert!(e.to_string().contains("phase_solver.dt"), "{dt}: {e}");
        }
        let phase_solver = super::PhaseSolverParams { iterations: 0, ..p.phase_solver.clone() };
        let e = DynamicParams { phase_solver, ..p.clone() }.validate().unwrap_err();
        assert!(e.to_string().contains("phase_solver.iterations"), "{e}");
    }
}
