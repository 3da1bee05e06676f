//! A fixed-period cyclic executive (spec §5): tasks run at integer multiples of a base tick,
//! each with a declared worst-case budget in CPU cycles of the target (a 500 MHz Geode LX).
//! The schedule is checked before it runs (utilization and, for every tick of the
//! hyperperiod, that the tasks released together fit in one tick); at run time each task's
//! cost is measured, overruns are counted, and a tick that runs out of budget drops the rest
//! of its work (degraded mode) so that the control loop stays on time.

/// The Nao V3.3's CPU clock, Hz (AMD Geode LX, §1.1).
pub const GEODE_HZ: f64 = 500e6;

/// One periodic task.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct TaskSpec {
    /// Name, for reports.
    pub name: &'static str,
    /// Period in base ticks (≥ 1).
    pub period_ticks: u32,
    /// Offset of the first release in ticks (< period).
    pub offset_ticks: u32,
    /// Declared worst-case cost, CPU cycles.
    pub budget_cycles: u64,
}

/// Why a schedule was rejected.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum ScheduleError {
    /// A task's period is 0, its offset not below its period, or the tick is not positive.
    InvalidTask(&'static str),
    /// Total utilization exceeds 1 (payload: the utilization).
    Overloaded(f64),
    /// At some tick the released tasks need more cycles than a tick has.
    TickOverrun {
        /// The tick within the hyperperiod.
        tick: u32,
        /// Cycles needed at that tick.
        needed: u64,
    },
    /// The hyperperiod is too long to check (lcm of periods > 10,000 ticks).
    HyperperiodTooLong,
}

/// A validated schedule of `N` tasks.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Schedule<const N: usize> {
    tasks: [TaskSpec; N],
    tick_cycles: u64,
    hyperperiod: u32,
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

impl<const N: usize> Schedule<N> {
    /// Checks feasibility: every tick of the hyperperiod must fit its released tasks.
    pub fn new(tasks: [TaskSpec; N], tick_seconds: f64, cpu_hz: f64) -> Result<Self, ScheduleError> {
        if !(tick_seconds > 0.0 && cpu_hz > 0.0 && tick_seconds.is_finite() && cpu_hz.is_finite()) {
            return Err(ScheduleError::InvalidTask("tick and cpu_hz must be positive"));
        }
        let tick_cycles = (tick_seconds * cpu_hz) as u64;
        let mut hyper = 1u32;
        let mut util = 0.0;
        for t in tasks.iter() {
            if t.period_ticks == 0 || t.offset_ticks >= t.period_ticks {
                return Err(ScheduleError::InvalidTask(t.name));
            }
            hyper = hyper / gcd(hyper, t.period_ticks) * t.period_ticks;
            if hyper > 10_000 {
                return Err(ScheduleError::HyperperiodTooLong);
            }
            util += t.budget_cycles as f64 / (t.period_ticks as f64 * tick_cycles as f64);
        }
        if util > 1.0 {
            return Err(ScheduleError::Overloaded(util));
        }
        for tick in 0..hyper {
            let needed: u64 = tasks.iter().filter(|t| Self::released(t, tick)).map(|t| t.budget_cycles).sum();
            if needed > tick_cycles {
                return Err(ScheduleError::TickOverrun { tick, needed });
            }
        }
        Ok(Self { tasks, tick_cycles, hyperperiod: hyper })
    }

    fn released(t: &TaskSpec, tick: u32) -> bool {
        tick % t.period_ticks == t.offset_ticks
    }

    /// The tasks.
    pub fn tasks(&self) -> &[TaskSpec; N] {
        &self.tasks
    }
    /// Cycles in one tick.
    pub fn tick_cycles(&self) -> u64 {
        self.tick_cycles
    }
    /// The hyperperiod, ticks.
    pub fn hyperperiod(&self) -> u32 {
        self.hyperperiod
    }
    /// Total utilization (sum of budget / period).
    pub fn utilization(&self) -> f64 {
        self.tasks
            .iter()
            .map(|t| t.budget_cycles as f64 / (t.period_ticks as f64 * self.tick_cycles as f64))
            .sum()
    }
}

/// Per-task run-time counters.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct TaskStats {
    /// Times the task ran.
    pub runs: u64,
    /// Times it took longer than its budget.
    pub overruns: u64,
    /// Times it was dropped because the tick had run out of cycles.
    pub dropped: u64,
    /// The largest measured cost, cycles.
    pub worst_cycles: u64,
}

/// Runs a [`Schedule`]: call [`Executive::tick`] once per base tick.
#[derive(Clone, Debug)]
pub struct Executive<const N: usize> {
    schedule: Schedule<N>,
    tick: u64,
    stats: [TaskStats; N],
    overrun_ticks: u64,
}

impl<const N: usize> Executive<N> {
    /// An executive at tick 0.
    pub fn new(schedule: Schedule<N>) -> Self {
        Self { schedule, tick: 0, stats: [TaskStats::default(); N], overrun_ticks: 0 }
    }

    /// Runs the tasks released at this tick, in declaration order. `run(i)` executes task `i`
    /// and returns the cycles it took (measured by the caller's clock). When the tick's
    /// cycles are used up, the remaining released tasks are dropped (counted, not run).
    /// Returns the cycles used in the tick.
    pub fn tick(&mut self, mut run: impl FnMut(usize) -> u64) -> u64 {
        let phase = (self.tick % self.schedule.hyperperiod as u64) as u32;
        let mut used = 0u64;
        let mut overran = false;
        for (i, t) in self.schedule.tasks.iter().enumerate() {
            if !Schedule::<N>::released(t, phase) {
                continue;
            }
            let s = &mut self.stats[i];
            if used >= self.schedule.tick_cycles {
                s.dropped += 1;
                continue;
            }
            let cost = run(i);
            used = used.saturating_add(cost);
            s.runs += 1;
            s.worst_cycles = s.worst_cycles.max(cost);
            if cost > t.budget_cycles {
                s.overruns += 1;
                overran = true;
            }
        }
        if overran || used > self.schedule.tick_cycles {
            self.overrun_ticks += 1;
        }
        self.tick += 1;
        used
    }

    /// Counters of task `i`.
    pub fn stats(&self, i: usize) -> TaskStats {
        self.stats[i]
    }
    /// Ticks with at least one overrun.
    pub fn overrun_ticks(&self) -> u64 {
        self.overrun_ticks
    }
    /// Ticks run so far.
    pub fn ticks(&self) -> u64 {
        self.tick
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::executive::{pickup_schedule, CONTROL, IBVS, VISION};

    #[test]
    fn default_schedule_is_feasible_and_runs_without_overrun() {
        let s = pickup_schedule(1).unwrap();
        assert!(s.utilization() < 0.5);
        let mut ex = Executive::new(s);
        for _ in 0..900 {
            ex.tick(|i| s.tasks()[i].budget_cycles / 2);
        }
        assert_eq!(ex.overrun_ticks(), 0);
        assert_eq!(ex.stats(VISION).runs, 450);
        assert_eq!(ex.stats(IBVS).runs, 100);
        assert_eq!(ex.stats(CONTROL).runs, 900);
    }

    #[test]
    fn infeasible_schedules_are_rejected() {
        let t = |p, b| TaskSpec { name: "t", period_ticks: p, offset_ticks: 0, budget_cycles: b };
        assert!(matches!(
            Schedule::new([t(1, 900), t(2, 300)], 1e-6, 1e9),
            Err(ScheduleError::Overloaded(_))
        ));
        // Utilization 0.75 but both released at tick 0 need 1.5 ticks.
        assert!(matches!(
            Schedule::new([t(2, 1000), t(4, 1000)], 1e-6, 1e9),
            Err(ScheduleError::TickOverrun { tick: 0, .. })
        ));
        assert!(Schedule::new([t(0, 1)], 1e-6, 1e9).is_err());
    }

    #[test]
    fn injected_overrun_is_detected_and_the_loop_goes_on() {
        let s = pickup_schedule(1).unwrap();
        let mut ex = Executive::new(s);
        let tick_cycles = s.tick_cycles();
        let vision_budget = s.tasks()[VISION].budget_cycles;
        for k in 0..20u64 {
            ex.tick(|i| match (k, i) {
                // over its budget but within the tick: an overrun, nothing dropped
                (3, VISION) => vision_budget + 1,
                // over the whole tick: an overrun, and the control step is dropped
                (5, VISION) => tick_cycles * 2,
                _ => 1000,
            });
        }
        assert_eq!(ex.ticks(), 20);
        assert_eq!(ex.stats(VISION).overruns, 2);
        assert_eq!(ex.stats(VISION).worst_cycles, tick_cycles * 2);
        // At tick 5 the vision overran the whole tick, so the control was dropped, not run late.
        assert_eq!(ex.stats(CONTROL).dropped, 1);
        assert_eq!(ex.stats(CONTROL).runs, 19);
        assert_eq!(ex.overrun_ticks(), 2);
    }
}
