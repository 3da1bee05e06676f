//! Motor heating and NAOqi's thermal protection (§5.7: "the reason for that could be found in
//! the temperature of Nao's joints").
//!
//! **Two nodes per motor** ([`nodes`], since 2026-12-18; one node with a 600 s time constant
//! before). Each joint motor is a winding and a housing, as maxon's datasheets give a motor's
//! thermal data ("thermal resistance winding-housing", "housing-ambient", "thermal time constant
//! winding", "motor") and as two-node motor estimators model it (JSK's `MotorTemperatureEstimator`
//! in `multicontact_controller`: `Qin = Re·(τ/K)²` into the coil, `(T_coil − T_housing)/R1` to
//! the housing, `(T_housing − T_air)/R2` to the air; Kawaharazuka et al. 2024, "Estimation and
//! Control of Motor Core Temperature", arXiv 2407.08055). hrpsys' `ThermoEstimator` (after Urata
//! et al., IROS 2010), which this module cited before, is one node
//! (`Tnew = T + ((Re·K²/C)·τ² − (T − Ta)/(R·C))·dt`, read in hrpsys-base's source). maxon: "the
//! motor reacts much more sluggishly in thermal terms than the winding" — a short heavy load (the
//! stand-up's arms at their limit for seconds) heats the winding fast and it falls back to the
//! housing within a minute, while a 60 s rest leaves the housing almost as warm as it was.
//!
//! The heat is the winding's `R·I²`, the current the torque the motor applies over its torque
//! constant and reduction; written with the motor's ratings ([`ThermalParams::heat_power`]: the
//! nominal current holds the winding [`ThermalParams::rise_at_nominal`] above a 25 °C room). The
//! torque is the one the motor applies, estimated from its error (see
//! [`ThermalParams::solver_stiffness_share`]): rapier's `ForceBased` motor applies less than its
//! `kp × error` under a steady load (a hinge holding a known gravity torque,
//! `examples/motor_rig.rs`, sags as if kp 200 were 126 N·m/rad at the robot's 8 iterations), so
//! the applied torque is `solver_stiffness_share·kp·(setpoint − angle) + kd·(setpoint velocity −
//! velocity)`, clamped to the torque limit (rapier clamps the motor's impulse). Until 2026-12-17
//! the commanded torque heated the motors (1.6² = 2.5× the heat of an unsaturated hold).
//! rapier's own motor impulse (`JointMotor::impulse`) is not the applied torque (a hinge holding
//! 2 N·m reports 1.35–2.6 N·m for 4–12 iterations).
//!
//! **The thermal data** are not the V3.3's own: the RE-max 17 and RE-max 24 datasheet pages
//! (part numbers not in Aldebaran's tables) were not found. They are a maxon motor of the
//! RE-max 24's size, the RE 25 118743 (12 V, 28.6 mN·m nominal; its datasheet as mahilab's
//! `Phantom` README quotes it): 3.1 K/W winding–housing, 14 K/W housing–ambient, 12.0 s winding,
//! 612 s motor — ours as a stand-in for both motor types (the 17 mm motor is smaller and likely
//! faster on both time constants). The nominal torques per joint are the V3.3's
//! ([`ThermalParams::nominal_leg_pitch`] …).
//!
//! **Which temperature.** NAOqi reports one temperature per joint
//! (`Device/SubDeviceList/<Joint>/Temperature/Sensor/Value`) and a status computed from it
//! ("Temperature status enums, computed accordingly to the temperature limitation to protect the
//! motors", nao_sensor_msgs `JointStatuses`); whether it is measured or estimated, and of which
//! part of the motor, Aldebaran's pages found do not say. We take it as the housing's
//! ([`ThermalParams::sensed_node`], ours), for the protection's temperatures: they (76–90 °C,
//! below) lie 35–50 K below the winding's 125 °C rating, the margin a slow body temperature
//! needs for the winding's bursts above it, where a protection on the winding itself could use
//! the rating. The winding is selectable: with it the World's stand-up from 35 °C derates its
//! arms and falls (the elbow rolls' windings pass 76 °C within the ~6 s the stand-up holds them
//! at their limit; `tests/dynamic_standup_heat.rs`, measured 2026-12-18 on draws 1 and 3), so a
//! real V3.3 limiting on its windings could not make this stand-up.
//!
//! **The protection.** The hot motor's torque limit is derated as NAOqi lowers the stiffness
//! (`JointStatuses`: "1 high, start to reduce stiffness; 2 very hot, stiffness reduced over
//! 30 %; 3 critically hot, stiffness is set to 0"): full torque below [`ThermalParams::hot`],
//! falling linearly to [`ThermalParams::very_hot_derate`] at [`ThermalParams::very_hot`] and to
//! 0 at [`ThermalParams::critical`]. The three temperatures are those HULKs give for the NAO V6
//! ("values, at which the stiffness gets automatically reduced by the motors": 76, 80 and 90 °C,
//! `led_status.rs` of HULKs/hulk; issue HULKs/hulk#1826: "once a joint exceeds 76 °C, the status
//! will switch to hot ... I think it needs to be below 70 °C before switching back"), not found
//! for the V3.3; the hysteresis is not modelled. Before 2026-12-18 `hot` was our 70 °C.
//!
//! The measurements below (to "A smart stiffness …") were made with the one-node model
//! (600 s, 70 °C `hot`) and are kept as its record.
//!
//! **The hands** (`LHand`, `RHand`) drive their fingers through a 372:1 reduction (NAO_FACTS
//! §5: motor type 4, reduction 372) that we take as self-locking
//! ([`ThermalParams::hand_self_locking`]): a load on the fingers — the floor on the open
//! support hand in the kneeling bow, a held cube pressing the closed fingers open, the finger
//! spring wound against its stop — is carried by the gear train, not by motor current, and the
//! motor draws current only while it drives (its setpoint moves). So a hand motor heats with
//! its commanded torque while it opens or closes (the squeeze it builds, up to its stall
//! torque) and not while it holds. Before this, the hands' small nominal torque (0.06 N·m,
//! [`ThermalParams::nominal_share`] of 0.292) made them the hottest motors of the bow within
//! seconds (`tests/dynamic_heat.rs`, the kneeling bow held 5 s and sitting up, seed 5:
//! LHand 65.6 °C, RHand 54.1 °C before; see that test for after).
//!
//! **Where the heat comes from** (`examples/standup_heat.rs`, 2026-12-17; issue 12). The arm
//! motors (nominal 0.51 and 0.59 N·m, a third of the legs' 1.61) are the hot ones, because the kneeling
//! bow and the stand-up put body weight on the arms, which the thesis's robot (bowing on its
//! flat feet with the left hand, standing up "supported by the right leg", §5.4–5.6) did not:
//! - standing still, every joint applies less than its nominal torque (RShoulderRoll 0.28·0.63,
//!   the knees 0.67·0.63 N·m commanded): ≤ 0.03 K/s at 35 °C;
//! - held in the kneeling bow (`kneeling_bowed`), LElbowRoll carries the body on the left hand
//!   at its 1.5 N·m limit (commanded, the elbow bent 9 mrad past its target on the stop: about
//!   1.1 N·m applied, 2.2× nominal), +16 K in the bow and a 10 s hold; RElbowRoll (the raised
//!   right arm) 0.45 N·m, HeadPitch 0.48;
//! - in the stand-up's hands-and-feet phase (`su_rfoot` → `su_frog`, ~4.5 s) both shoulder
//!   pitches (0.1–0.9 rad off their targets: the arms pushed back by the body) and both elbow
//!   rolls run at their 1.5 N·m limit, so four arm motors heat ~1.4 K/s each: +7–9 K a
//!   stand-up.
//!
//! The stand-up has no torque margin in its arms: from every motor at a uniform start
//! temperature (`TEMP=T standup_search batch - 1 2 3 4`, the bow, sit-up and stand-up of four
//! draws) 4 of 4 stand at 65 and 70 °C, 3 of 4 at 72 °C, 0 of 4 at 74 and 76 °C — it fails
//! as soon as the derating (from [`ThermalParams::hot`], 70 °C) takes a few per cent of the
//! arms' torque, the arms having heated further through the bow.
//!
//! In the closed loop (`naopick trial --seed N --physics dynamic --params
//! assets/params_sim.toml`, seeds 1–10) the hottest motor was LElbowRoll; seed 1 before this
//! module used the applied torque: 56.5 and 79.0 °C as the 1st and 2nd stand-up began (after
//! grasp attempts 1 and 2), and the second fell (both elbows derated to 0.7–0.85 of 1.5 N·m in
//! `su_feet`, the torso tipping past 1.5 rad 2.3 s into StandUp); after: 47.3 and 70.4 °C and
//! it stood. With the type-B reduction at ShoulderRoll, ElbowRoll and HeadPitch
//! ([`ThermalParams::nominal_arm_roll`], 2026-12-17; main at 3f0e515 before): falls 3 → 1
//! (seeds 1 and 10 no longer fall; seed 6 still falls in its first stand-up at 55.8 °C, below
//! [`ThermalParams::hot`], so not by heat), the hottest motor at the trial's end 4–10 K cooler
//! (seed 1 79.1 → 73.5, seed 5 82.2 → 74.8 °C), still 0/10 successes. A session of 5
//! (`naopick experiment --trials 5 --seed 2012 --physics dynamic --params
//! assets/params_sim.toml`, 60 s rests) still gets hot: trial 0 ends at 67 °C after 3 attempts,
//! the 60 s rest cools it to 63 °C, and trials 1–4 (starting at 63, 71, 75, 76 °C) all fall;
//! the thesis's sessions of 5 fell once in 50 trials. Held in `kneel_look`
//! (`examples/support_arm.rs`) the support arm's LElbowRoll is at its 1.5 N·m limit
//! (commanded), 10 mrad past its setpoint, heating 0.81 K/s: the kneeling posture, not a
//! constant, makes the heat. Published figures to compare: B-Human report
//! that Nao motors heat above about 300 mA of current even with no visible position error
//! ("Heat Adjustment", B-Human documentation, motion/energy saving), and NAOqi's smart
//! stiffness limits each joint's torque to the static torque of inverse dynamics in static
//! postures (Aldebaran documentation, "Smart Stiffness" reflex) — neither gives a heating rate
//! to calibrate the time constant on, which stays the maxon-based assumption above. A smart
//! stiffness in our motors would change no static hold's heat (the applied torque is the load)
//! and NAOqi applies it only when no joint moves, so it is not modelled.

use serde::{Deserialize, Serialize};

use super::DynamicError;

pub mod nodes;

pub use nodes::{MotorHeat, ThermalNode};

/// Parameters of the motors' heating and thermal protection. Every field says its source.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ThermalParams {
    /// Room temperature the motors cool towards, °C. 25 °C: the ambient of maxon's ratings
    /// (an ordinary lab; the thesis gives none).
    pub ambient: f64,
    /// Every motor's temperature when the robot is built, °C. 35 °C: a robot that has been
    /// switched on a while but is below §5.7's start condition ("the maximal joint temperature
    /// had to be less than 40 °C").
    pub start_temperature: f64,
    /// The motor's thermal time constant ("thermal time constant motor"), s: the housing's heat
    /// capacity times its resistance to the room. 612 s: the maxon RE 25 118743's datasheet (a
    /// stand-in for the V3.3's RE-max motors, whose figures were not found; see the module
    /// documentation). Until 2026-12-18 one node with our 600 s stood for the whole motor.
    pub time_constant: f64,
    /// The winding's thermal time constant ("thermal time constant winding"), s: its heat
    /// capacity times its resistance to the housing. 12.0 s: the RE 25 118743 (the same stand-in).
    pub winding_time_constant: f64,
    /// Thermal resistance winding–housing, K/W. 3.1 K/W: the RE 25 118743 (the same stand-in).
    pub winding_housing_resistance: f64,
    /// Thermal resistance housing–ambient, K/W. 14 K/W: the RE 25 118743 (the same stand-in;
    /// maxon's figure is for the motor in free air, the Nao's sits in a plastic limb).
    pub housing_ambient_resistance: f64,
    /// The node whose temperature the motor reports and its thermal protection limits on. Ours
    /// (Aldebaran does not say; see the module documentation): the housing.
    pub sensed_node: ThermalNode,
    /// The winding's steady-state rise above the room at the nominal torque, K. 100 K: maxon's
    /// nominal torque heats the winding from 25 °C to its 125 °C maximum (maxon catalogue,
    /// "nominal torque (max. continuous torque)" and "max. winding temperature" of the RE-max
    /// series). With the two resistances it gives the nominal Joule heat
    /// ([`ThermalParams::heat_power`]).
    pub rise_at_nominal: f64,
    /// Nominal torque at HipPitch, KneePitch and AnklePitch, N·m: the RE-max 24's 12.3 mN·m
    /// times reduction 130.85 = 1.61 N·m (Aldebaran, "NAO - Motors - V3.3": motor type 2
    /// RE-Max 24 in the legs, reduction type B on the pitch joints; the same table on the
    /// Aldebaran red documentation gives "Nominal torque 1.61 Nm (without the ratio
    /// efficiency)").
    pub nominal_leg_pitch: f64,
    /// Nominal torque at HipYawPitch, HipRoll and AnkleRoll, N·m: 12.3 mN·m × 201.3 = 2.47 N·m
    /// (the same tables, reduction type A).
    pub nominal_leg_roll: f64,
    /// Nominal torque at HeadYaw, ShoulderPitch and ElbowYaw, N·m: the RE-max 17's 3.4 mN·m ×
    /// 150.27 = 0.51 N·m (the same tables, motor type 1 with reduction type A). 3.4 mN·m is the
    /// V3.3's figure (Aldebaran "T2 - Motors - V3.3", NAOqi 2.5 documentation: RE-Max 17,
    /// stall 15.1 mN·m, nominal 3.4 mN·m); the 2010 red documentation ("Description of the
    /// motors") gives 3.84 mN·m for an earlier robot, which would heat these motors 0.78× as
    /// fast: kept at the V3.3's value (checked 2026-12-18).
    pub nominal_arm: f64,
    /// Nominal torque at HeadPitch, ShoulderRoll and ElbowRoll, N·m: 3.4 mN·m × 173.22 =
    /// 0.589 N·m (reduction type B: Aldebaran "T2 - Motors - V3.3" lists HeadPitch as motor
    /// type 1, reduction type B; "H25 - Motors - V 3.2", doc.aldebaran.com/1-14, lists
    /// ShoulderRoll and ElbowRoll as the RE-max 17 with reduction type B and ShoulderPitch and
    /// ElbowYaw with type A). Until 2026-12-17 these joints had [`ThermalParams::nominal_arm`],
    /// which heated them (0.589 / 0.511)² = 1.33× too fast.
    pub nominal_arm_roll: f64,
    /// Nominal torque of any other motor (wrist, hand, fingers) as a share of its torque
    /// limit. 0.2067: the RE-max 24's nominal over stall torque, 12.3 / 59.5 mN·m (the same
    /// tables).
    pub nominal_share: f64,
    /// Temperature where the thermal protection starts to reduce the torque (NAOqi's "hot"
    /// status), °C. 76 °C: HULKs for the NAO V6 ("values, at which the stiffness gets
    /// automatically reduced by the motors", HULKs/hulk `led_status.rs`); the V3.3's was not
    /// found. Our 70 °C until 2026-12-18.
    pub hot: f64,
    /// Temperature of the "very hot" status, °C, where the torque is down to
    /// [`ThermalParams::very_hot_derate`]. 80 °C: HULKs for the NAO V6 (the same source).
    pub very_hot: f64,
    /// The share of the torque left at [`ThermalParams::very_hot`]: 0.7, NAOqi's "stiffness
    /// reduced over 30 %" (nao_sensor_msgs `JointStatuses`).
    pub very_hot_derate: f64,
    /// Temperature of the "critically hot" status, °C, where the stiffness is set to 0
    /// (`JointStatuses`). 90 °C: HULKs for the NAO V6 (the same source).
    pub critical: f64,
    /// The hands' motors drive through a self-locking gear: they heat only while their
    /// setpoint moves (see the module documentation). Ours (an assumption: the hand's
    /// back-drivability is not documented; a 372:1 reduction, NAO_FACTS §5, reflects a load of
    /// the hand's whole 0.292 N·m as 0.8 mN·m at the motor, of the order of a small gearbox's
    /// own friction): true.
    pub hand_self_locking: bool,
    /// The share of a motor's position gain `kp` that rapier's `ForceBased` motor gives as
    /// static stiffness, with which the applied torque is estimated from the joint's error (see
    /// the module documentation). 0.63: measured by `examples/motor_rig.rs` (a hinge holding
    /// 2.7 N·m sags 0.0215 rad with kp 200: 126 N·m/rad) at the `[dynamic]` solver settings
    /// (2 ms, 8 iterations, 1 PGS sweep); other solver settings need it measured again (8 × 4
    /// sweeps: 233 N·m/rad, share 1.0 at most; 4 iterations × 3 sweeps: 156, 0.78; 5 × 2: 134,
    /// 0.67). The hand's soft finger spring gives exactly its kp at every setting
    /// (`motor_rig`'s hand rig), so for the hand motor this share underestimates the applied
    /// torque (a known weakness, kept: one share for every motor). 1 heats with the commanded
    /// torque. Measured on the robot itself (`examples/motor_share.rs`, 2026-12-18: standing,
    /// each arm joint's gravity load from the true link poses over its error, at the robot's
    /// kd 0.1): the shoulder pitches give 0.98–0.99 of kp, the elbow rolls 0.29, the shoulder
    /// rolls 0.25–0.38 (at kd 0.5: 0.91–0.96, 0.10, 0.08–0.13); so the one-hinge rig's value
    /// (0.63 at kd 0.5, 2.05 at kd 0.1) is no joint's. Unsaturated, a shoulder pitch heats
    /// (0.98/0.63)² = 2.4× more than this share gives, an elbow roll 0.21×; a motor at its
    /// torque limit (the stand-up's and the kneeling bow's arms) heats the same. Not changed
    /// (a per-joint share is a model change left open).
    pub solver_stiffness_share: f64,
    /// Which torque heats a motor ([`HeatTorque`]). Ours: [`HeatTorque::Estimated`], the model
    /// every measurement up to session 20 was made with (its calibration and `[machine]`'s
    /// 65 °C bow limit); [`HeatTorque::Applied`] is the physics' torque, the same at every
    /// solver setting (session 20, the module documentation of [`super::solver`]).
    #[serde(default)]
    pub heat_torque: HeatTorque,
}

/// The torque a motor heats with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum HeatTorque {
    /// Estimated from the joint's error: [`ThermalParams::solver_stiffness_share`] × kp × the
    /// position error plus kd × the rate error. Depends on the solver setting: the error a
    /// setting leaves under the same load differs (standing, the shoulder rolls' estimate is
    /// 0.18 N·m at 2 ms / 8 iterations and 0.31 at 2.5 ms / 6, while they apply 0.105).
    #[default]
    Estimated,
    /// The torque the motor's constraint row applied: its impulse over the solver substep,
    /// averaged over the cycle's physics steps ([`super::DynamicNao::applied_motor_torques`]).
    Applied,
}

impl Default for ThermalParams {
    fn default() -> Self {
        Self {
            ambient: 25.0,
            start_temperature: 35.0,
            time_constant: 612.0,
            winding_time_constant: 12.0,
            winding_housing_resistance: 3.1,
            housing_ambient_resistance: 14.0,
            sensed_node: ThermalNode::Housing,
            rise_at_nominal: 100.0,
            nominal_leg_pitch: 1.609455,
            nominal_leg_roll: 2.47599,
            nominal_arm: 0.510918,
            nominal_arm_roll: 0.588948,
            nominal_share: 0.2067,
            hot: 76.0,
            very_hot: 80.0,
            very_hot_derate: 0.7,
            critical: 90.0,
            hand_self_locking: true,
            solver_stiffness_share: 0.63,
            heat_torque: HeatTorque::Estimated,
        }
    }
}

impl ThermalParams {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<(), DynamicError> {
        use super::error::{check_finite as finite, check_positive as positive};
        finite(self.ambient, "thermal.ambient")?;
        finite(self.start_temperature, "thermal.start_temperature")?;
        positive(self.time_constant, "thermal.time_constant")?;
        positive(self.winding_time_constant, "thermal.winding_time_constant")?;
        positive(self.winding_housing_resistance, "thermal.winding_housing_resistance")?;
        positive(self.housing_ambient_resistance, "thermal.housing_ambient_resistance")?;
        positive(self.rise_at_nominal, "thermal.rise_at_nominal")?;
        positive(self.nominal_leg_pitch, "thermal.nominal_leg_pitch")?;
        positive(self.nominal_leg_roll, "thermal.nominal_leg_roll")?;
        positive(self.nominal_arm, "thermal.nominal_arm")?;
        positive(self.nominal_arm_roll, "thermal.nominal_arm_roll")?;
        positive(self.nominal_share, "thermal.nominal_share")?;
        finite(self.hot, "thermal.hot")?;
        if !(self.very_hot.is_finite() && self.very_hot > self.hot) {
            return Err(DynamicError::Param { field: "thermal.very_hot", why: "must be finite and > hot" });
        }
        if !(self.critical.is_finite() && self.critical > self.very_hot) {
            return Err(DynamicError::Param {
                field: "thermal.critical",
                why: "must be finite and > very_hot",
            });
        }
        if !(0.0..=1.0).contains(&self.very_hot_derate) {
            return Err(DynamicError::Param { field: "thermal.very_hot_derate", why: "must be in 0..=1" });
        }
        if !(self.solver_stiffness_share.is_finite()
            && self.solver_stiffness_share > 0.0
            && self.solver_stiffness_share <= 1.0)
        {
            return Err(DynamicError::Param {
                field: "thermal.solver_stiffness_share",
                why: "must be in (0, 1]",
            });
        }
        Ok(())
    }

    /// The nominal (max. continuous) torque of the motor of the joint named `name` (the
    /// model's names, `L`/`R` first), N·m; `effort` is the joint's torque limit, used for the
    /// motors the V3.3 tables do not cover.
    pub fn nominal_torque(&self, name: &str, effort: f64) -> f64 {
        let side_free = name.strip_prefix('L').or_else(|| name.strip_prefix('R')).unwrap_or(name);
        match side_free {
            "HipPitch" | "KneePitch" | "AnklePitch" => self.nominal_leg_pitch,
            "HipYawPitch" | "HipRoll" | "AnkleRoll" => self.nominal_leg_roll,
            "ShoulderPitch" | "ElbowYaw" => self.nominal_arm,
            "ShoulderRoll" | "ElbowRoll" => self.nominal_arm_roll,
            _ if name == "HeadYaw" => self.nominal_arm,
            _ if name == "HeadPitch" => self.nominal_arm_roll,
            _ => (effort * self.nominal_share).max(1e-6),
        }
    }

    /// Whether the motor of joint `name` drives through a self-locking gear (the hands, if
    /// [`ThermalParams::hand_self_locking`]).
    pub fn self_locking(&self, name: &str) -> bool {
        self.hand_self_locking && (name == "LHand" || name == "RHand")
    }

    /// The torque that heats a motor, N·m: the `commanded` one, except for a self-locking
    /// motor that did not drive (its setpoint did not move) over the cycle, whose load the gear
    /// carries (0).
    pub fn heating_torque(&self, commanded: f64, driving: bool, self_locking: bool) -> f64 {
        if self_locking && !driving {
            0.0
        } else {
            commanded
        }
    }

    /// The share of the torque limit the thermal protection leaves at `temperature` °C (1 when
    /// cool, 0 from [`ThermalParams::critical`] on).
    pub fn derate(&self, temperature: f64) -> f64 {
        if temperature <= self.hot {
            1.0
        } else if temperature <= self.very_hot {
            let s = (temperature - self.hot) / (self.very_hot - self.hot);
            1.0 + s * (self.very_hot_derate - 1.0)
        } else if temperature < self.critical {
            let s = (temperature - self.very_hot) / (self.critical - self.very_hot);
            self.very_hot_derate * (1.0 - s)
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derating_follows_naoqis_statuses() {
        let p = ThermalParams::default();
        assert_eq!(p.derate(p.ambient), 1.0);
        assert_eq!(p.derate(p.hot), 1.0);
        assert!((p.derate(p.very_hot) - 0.7).abs() < 1e-12);
        assert_eq!(p.derate(p.critical), 0.0);
        assert_eq!(p.derate(200.0), 0.0);
        let mut last = 1.0;
        for k in 0..100 {
            let d = p.derate(60.0 + k as f64 * 0.4);
            assert!(d <= last && d >= 0.0);
            last = d;
        }
    }

    /// The two nodes: the stand-up's 4.5 s with an elbow roll at its 1.5 N·m limit (2.5× its
    /// nominal torque) heats the winding by tens of kelvin and the housing by about one; a
    /// minute's rest brings the winding back to within a kelvin or two of the housing, which
    /// has cooled by a few per cent of its rise.
    #[test]
    fn a_burst_heats_the_winding_and_a_rest_cools_it_to_the_housing() {
        let p = ThermalParams::default();
        let n = p.nominal_arm_roll;
        let burst = p.step_nodes(MotorHeat::uniform(35.0), 1.5, n, 4.5);
        assert!(burst.winding - 35.0 > 20.0, "{burst:?}");
        assert!(burst.housing - 35.0 < 3.0, "{burst:?}");
        let rested = p.step_nodes(burst, 0.0, n, 60.0);
        assert!(rested.winding - rested.housing < 2.0, "{rested:?}");
        let warm = MotorHeat { winding: 70.0, housing: 65.0 };
        let rested = p.step_nodes(warm, 0.0, n, 60.0);
        assert!(rested.housing > 60.0 && rested.winding < 66.0, "{rested:?}");
        assert!(p.step_nodes(rested, 0.0, n, 1e5).winding - p.ambient < 1e-6);
        // the sensed node
        let housing = ThermalParams { sensed_node: ThermalNode::Housing, ..p.clone() };
        let winding = ThermalParams { sensed_node: ThermalNode::Winding, ..p.clone() };
        assert_eq!((winding.sensed(warm), housing.sensed(warm)), (70.0, 65.0));
    }

    #[test]
    fn nominal_torques_by_joint_and_bad_params() {
        let p = ThermalParams::default();
        assert!((p.nominal_torque("LKneePitch", 3.0) - 1.609).abs() < 1e-3);
        assert!((p.nominal_torque("RHipYawPitch", 3.3) - 2.476).abs() < 1e-3);
        // motor type and reduction per joint (Aldebaran's V3.3 / V3.2 motor tables)
        for (joint, motor_mnm, ratio) in [
            ("LHipPitch", 12.3, 130.85),
            ("RAnkleRoll", 12.3, 201.3),
            ("HeadYaw", 3.4, 150.27),
            ("HeadPitch", 3.4, 173.22),
            ("LShoulderPitch", 3.4, 150.27),
            ("RShoulderRoll", 3.4, 173.22),
            ("LElbowYaw", 3.4, 150.27),
            ("LElbowRoll", 3.4, 173.22),
        ] {
            let want = motor_mnm * 1e-3 * ratio;
            let got = p.nominal_torque(joint, 1.5);
            assert!((got - want).abs() < 1e-4, "{joint}: {got} N·m, want {want}");
        }
        assert!((p.nominal_torque("RHand", 0.292) - 0.292 * p.nominal_share).abs() < 1e-12);
        assert!(p.self_locking("LHand") && p.self_locking("RHand") && !p.self_locking("RWristYaw"));
        assert_eq!(p.heating_torque(0.2, false, true), 0.0);
        assert_eq!(p.heating_torque(0.2, true, true), 0.2);
        assert_eq!(p.heating_torque(0.2, false, false), 0.2);
        let bad = ThermalParams { critical: p.hot, ..p.clone() };
        assert!(bad.validate().is_err());
        let bad = ThermalParams { solver_stiffness_share: 1.5, ..p.clone() };
        assert!(matches!(
            bad.validate(),
            Err(DynamicError::Param { field: "thermal.solver_stiffness_share", .. })
        ));
        let bad = ThermalParams { winding_housing_resistance: -1.0, ..p.clone() };
        assert!(matches!(
            bad.validate(),
            Err(DynamicError::Param { field: "thermal.winding_housing_resistance", .. })
        ));
        let bad = ThermalParams { time_constant: 0.0, ..p };
        assert!(matches!(bad.validate(), Err(DynamicError::Param { field: "thermal.time_constant", .. })));
    }
}
