//! Heat and falls (§5.7) of the **kinematic world** (`--physics kinematic`), a documented
//! idealisation: one joint temperature rising while walking and bowed and cooling towards the
//! room, and a fall of a bow *drawn* with a probability that grows with it (the kinematic
//! puppet cannot fall by itself).
//!
//! The rigid-body robot (`--physics dynamic`) uses none of this: each of its motors heats with
//! the torque it gives (`crate::dynamic::thermal`), NAOqi's thermal protection derates the hot
//! motors, and it falls only when the physics topples it ([`crate::world::World`] neither heats
//! these hazards nor draws a fall in dynamic mode).

use crate::world::params::HazardParams;
use rand::Rng;

/// The joints' temperature and whether the robot has fallen.
#[derive(Clone, Debug)]
pub struct Hazards {
    temperature: f64,
    fallen: bool,
}

impl Hazards {
    /// Cool joints at `start_temperature`, on its feet.
    pub fn new(p: &HazardParams) -> Self {
        Self { temperature: p.start_temperature, fallen: false }
    }
    /// Joint temperature, °C.
    pub fn temperature(&self) -> f64 {
        self.temperature
    }
    /// Sets the joint temperature, °C (a robot that has worked before, [`super::Temperatures`]).
    pub fn set_temperature(&mut self, temperature: f64) {
        self.temperature = temperature;
    }
    /// True once the robot has fallen (it then lies).
    pub fn fallen(&self) -> bool {
        self.fallen
    }
    /// The robot falls now (knocked over from outside).
    pub fn fall(&mut self) {
        self.fallen = true;
    }
    /// One cycle of `dt` s: heating while walking or bowed, cooling towards the room.
    pub fn heat(&mut self, p: &HazardParams, dt: f64, walking: bool, bowed: bool) {
        if walking {
            self.temperature += p.walk_heating * dt;
        }
        let load = if bowed { p.bowed_heating } else { 0.0 };
        self.temperature += (load - (self.temperature - p.ambient_temperature) / p.cooling_time_s) * dt;
    }
    /// The probability that a bow at the current temperature ends in a fall.
    pub fn bow_fall_probability(&self, p: &HazardParams) -> f64 {
        p.fall_base + p.fall_hot / (1.0 + (-(self.temperature - p.fall_mid_temperature) / p.fall_width).exp())
    }
    /// A bow-down has ended: it heats the joints, and the hotter they are the likelier the
    /// robot falls (one draw from `rng`).
    pub fn after_bow(&mut self, p: &HazardParams, rng: &mut impl Rng) {
        self.temperature += p.bow_heat;
        if rng.random::<f64>() < self.bow_fall_probability(p) {
            self.fallen = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn hot_joints_fall_more_often_and_rest_cools_them() {
        let p = HazardParams::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let falls = |start: f64, rng: &mut rand_chacha::ChaCha8Rng| {
            (0..2000)
                .filter(|_| {
                    let mut h = Hazards::new(&HazardParams { start_temperature: start, ..p.clone() });
                    h.after_bow(&p, rng);
                    h.fallen()
                })
                .count()
        };
        // hot: the bow ends 6 °C above the centre of the fall curve
        let (cool, hot) = (falls(35.0, &mut rng), falls(p.fall_mid_temperature + 2.0, &mut rng));
        assert!(cool < 30 && hot > 500, "cool {cool} hot {hot} of 2000");
        let mut h = Hazards::new(&HazardParams { start_temperature: 50.0, ..p.clone() });
        for _ in 0..10_000 {
            h.heat(&p, 0.01, false, false);
        }
        assert!(h.temperature() < 50.0 && h.temperature() > p.ambient_temperature);
    }
}
