//! The executive's declared budgets, from measurement.
//!
//! **The counts live once, in `assets/instructions.txt`**, which `scripts/instructions.sh
//! --write` writes and this module reads at compile time ([`MEASURED`], parsed by the same
//! [`Counts::parse`] that the script's check uses at run time). Each line is `NAME: N
//! instructions`: one run of a task on a 320x240 frame, counted by valgrind 3.19's callgrind on
//! the x86-64 release build (rustc 1.95). The inputs are representative ones kept from a
//! simulated first-attempt pick-up (trial 47 of the seed-2012 experiment,
//! `crates/nao-sim/examples/task_cost.rs`): the last Search frame (the cube in view), the first
//! Specify frame, the 20th Walk frame, the first Check frame and its hand region, and the
//! machine at the 10th step of every state and at its first IBVS release.
//!
//! **The drift check.** `scripts/instructions.sh` (without `--write`) counts again and fails
//! when a measured count and the committed one are more than [`MARGIN_PERCENT`] apart either
//! way ([`within_margin`]): above, the declared budget no longer covers the task; below, it
//! over-declares it by more than its margin. After changing a task, run
//! `scripts/instructions.sh --write` and commit the file.
//!
//! From instructions to Geode LX cycles ([`geode_cycles`]):
//! - **32-bit code.** The Geode LX is a 32-bit x86 (i586-class, MMX and 3DNow!, no SSE2). The
//!   counts are of x86-64 code. On a 32-bit core a 64-bit ALU operation is two 32-bit ones,
//!   the 7 usable registers cost spills, and the SSE2 `f64` operations become x87 ones with
//!   their loads and stores. We count every x86-64 instruction as [`X86_32_PER_X86_64`] = 2
//!   Geode instructions. The script checks it on the vision, which dominates: it counts
//!   `crates/nao-vision/count32` on the trial's frames built for x86-64 and for
//!   `i586-unknown-linux-gnu` with `-C target-cpu=geode` (x87, no SSE, no cmov), and the
//!   32-bit build needs 1.24–1.40 Geode instructions per x86-64 one (the `*32` lines of the
//!   file), under the 2 taken.
//! - **Cycles per instruction.** The Geode LX core is single-issue and in-order, at best one
//!   instruction per clock (AMD Geode LX data book, pub. 33234H §2.1.1: "a single issue
//!   8-stage pipeline"). Measured on the OLPC XO's Geode LX (wiki.laptop.org "Geode LX"): at
//!   most one instruction per clock, a taken branch 2 cycles, a mispredicted one 5–8;
//!   7-cpu.com "AMD Geode LX": 64 KB L1 I and 64 KB L1 D (32-byte lines, 16-way), a 128 KB L2
//!   (32-byte lines, 4-way), L1 latency 3, an L2 hit about 24 cycles, RAM about 70 ns, 13
//!   cycles per 32-byte line from L2. We take [`CPI_TENTHS`] = 2.0 cycles per instruction,
//!   twice the ideal: it covers the multi-cycle multiplies and x87 operations, taken branches
//!   and the misses of a 153.6 KB frame that streams through the 128 KB L2 (4 800 lines ×
//!   ≈ 50 cycles ≈ 0.25 M cycles per pass, against ≈ 3.4 M counted cycles of a tracking pass).
//!   The tables' misses are measured by the script's `--cache` run (callgrind's cache model
//!   with the Geode's geometry; docs/performance.md). It is a stated assumption, not a
//!   measurement on a Geode.
//!
//! So one counted instruction is 4 Geode cycles; a declared budget is the measured cycles
//! plus [`MARGIN_PERCENT`] (the worst case of the representative frames is not the worst
//! case of every frame).
//!
//! **One-offs outside the periodic budget** (the executive adds them as work after their tick,
//! [`crate::scheduler::Executive::add_work`]; the ticks they cover start late or are dropped):
//! Specify's model build ([`SPECIFY_INSTRUCTIONS`] − [`BLOB_INSTRUCTIONS`]) and the first
//! saturated search with a new threshold, which builds the labeller's luma windows
//! ([`Counts::search_windows`] = [`FIRST_SEARCH_INSTRUCTIONS`] − [`BLOB_INSTRUCTIONS`]).

use crate::executive::{TICKS_PER_FRAME, TICKS_PER_SECOND};
use crate::scheduler::GEODE_HZ;

/// Geode (32-bit) instructions per counted x86-64 instruction (see the module docs).
pub const X86_32_PER_X86_64: u64 = 2;
/// Geode LX cycles per instruction, in tenths (2.0; see the module docs).
pub const CPI_TENTHS: u64 = 20;
/// A declared budget's margin over the measured cost, percent; also the drift the check
/// tolerates between a measured count and the committed one ([`within_margin`]).
pub const MARGIN_PERCENT: u64 = 25;

/// The committed counts (`assets/instructions.txt`, written by `scripts/instructions.sh
/// --write`).
pub const INSTRUCTIONS_TXT: &str = include_str!("../../../assets/instructions.txt");

/// The state-machine states whose steps are counted, as named in the counts file
/// (`machine_NAME`).
pub const MACHINE_STATES: [&str; 6] = [
    "machine_search",
    "machine_specify",
    "machine_walk",
    "machine_fineposition",
    "machine_grasp",
    "machine_check",
];

/// Instructions of one run of each task (x86-64, callgrind; see the module docs).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Counts {
    /// `track`: `Tracker::track` on a Walk frame with the cube in view.
    pub track: u64,
    /// `blob`: `find_saturated_blob` over the whole frame (Search, §5.1) on a labeller whose
    /// luma windows are built (every search after the first).
    pub blob: u64,
    /// `blob_first`: the same search on a fresh labeller: it first builds the 64 × 64-cell
    /// luma windows for the threshold (once per threshold).
    pub blob_first: u64,
    /// `specify`: the blob search plus `Tracker::specify` (Specify, §4.2): the object model
    /// and the tracker's 131 072-cell table. A one-off, outside the periodic schedule.
    pub specify: u64,
    /// `hand_check`: `hand_check` in the thumb's region (Check, §5.5).
    pub hand_check: u64,
    /// `laws`: the laws task, the head law (eq. 4.1) and the walk law (eq. 4.2–4.3) from a
    /// tracked blob ([`crate::laws::head_and_walk`]).
    pub laws: u64,
    /// `ibvs`: the machine's step at an IBVS release: the virtual thumb's pixel (eq.
    /// 3.4–3.10), eq. 3.15–3.17 and the hand target in the motion plane.
    pub ibvs: u64,
    /// The machine's step in each of [`MACHINE_STATES`], on the laws task's outputs (the
    /// laws are not in it).
    pub machine_states: [u64; 6],
    /// `executive`: one tick of the executive's own bookkeeping, without its tasks.
    pub executive: u64,
    /// `camera`: taking a frame (the copy of a 153.6 KB YUYV buffer out of the driver's;
    /// under valgrind `memcpy` is its byte-wise replacement, so this is an upper bound).
    pub camera: u64,
}

/// Why a counts file was refused.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum CountsError {
    /// No well-formed `NAME: N instructions` line for this task.
    Missing(&'static str),
}

/// The number after `name: ` at the start of a line of `text`, if any (digits only, no
/// overflow).
pub const fn count_in(text: &str, name: &str) -> Option<u64> {
    let (t, n) = (text.as_bytes(), name.as_bytes());
    let mut i = 0;
    while i < t.len() {
        let mut j = 0;
        while j < n.len() && i + j < t.len() && t[i + j] == n[j] {
            j += 1;
        }
        let k = i + j;
        if j == n.len() && k + 1 < t.len() && t[k] == b':' && t[k + 1] == b' ' {
            let (mut k, mut v, mut digits) = (k + 2, 0u64, 0);
            while k < t.len() && t[k].is_ascii_digit() {
                v = match v.checked_mul(10) {
                    Some(x) => match x.checked_add((t[k] - b'0') as u64) {
                        Some(y) => y,
                        None => return None,
                    },
                    None => return None,
                };
                k += 1;
                digits += 1;
            }
            return if digits > 0 { Some(v) } else { None };
        }
        while i < t.len() && t[i] != b'\n' {
            i += 1;
        }
        i += 1;
    }
    None
}

const fn need(text: &str, name: &'static str) -> Result<u64, CountsError> {
    match count_in(text, name) {
        Some(v) => Ok(v),
        None => Err(CountsError::Missing(name)),
    }
}

const fn max(a: u64, b: u64) -> u64 {
    if a > b {
        a
    } else {
        b
    }
}

/// True when `measured` and `declared` are at most [`MARGIN_PERCENT`] apart either way
/// (`measured ≤ declared · (1 + m)` and `declared ≤ measured · (1 + m)`).
pub const fn within_margin(measured: u64, declared: u64) -> bool {
    let (m, d) = (measured as u128, declared as u128);
    let k = 100 + MARGIN_PERCENT as u128;
    m * 100 <= d * k && d * 100 <= m * k
}

impl Counts {
    /// Reads every task's count from a counts file (`NAME: N instructions` lines; others,
    /// such as `#` comments and the script's derived lines, are ignored).
    pub const fn parse(text: &str) -> Result<Counts, CountsError> {
        macro_rules! get {
            ($name:literal) => {
                match need(text, $name) {
                    Ok(v) => v,
                    Err(e) => return Err(e),
                }
            };
        }
        Ok(Counts {
            track: get!("track"),
            blob: get!("blob"),
            blob_first: get!("blob_first"),
            specify: get!("specify"),
            hand_check: get!("hand_check"),
            laws: get!("laws"),
            ibvs: get!("ibvs"),
            machine_states: [
                get!("machine_search"),
                get!("machine_specify"),
                get!("machine_walk"),
                get!("machine_fineposition"),
                get!("machine_grasp"),
                get!("machine_check"),
            ],
            executive: get!("executive"),
            camera: get!("camera"),
        })
    }

    /// Every count with its name in the file, in the file's order.
    pub const fn entries(&self) -> [(&'static str, u64); 15] {
        let m = self.machine_states;
        [
            ("track", self.track),
            ("blob", self.blob),
            ("blob_first", self.blob_first),
            ("specify", self.specify),
            ("hand_check", self.hand_check),
            ("laws", self.laws),
            ("ibvs", self.ibvs),
            (MACHINE_STATES[0], m[0]),
            (MACHINE_STATES[1], m[1]),
            (MACHINE_STATES[2], m[2]),
            (MACHINE_STATES[3], m[3]),
            (MACHINE_STATES[4], m[4]),
            (MACHINE_STATES[5], m[5]),
            ("executive", self.executive),
            ("camera", self.camera),
        ]
    }

    /// The most expensive state-machine step.
    pub const fn machine(&self) -> u64 {
        let m = self.machine_states;
        max(max(max(m[0], m[1]), max(m[2], m[3])), max(m[4], m[5]))
    }

    /// The vision task's worst periodic request: tracking, a search with its windows built,
    /// or the hand check (Specify's model build and the first search's windows are one-offs).
    pub const fn vision_worst(&self) -> u64 {
        max(max(self.track, self.blob), self.hand_check)
    }

    /// The first search's extra work: building the luma windows (`blob_first − blob`).
    pub const fn search_windows(&self) -> u64 {
        self.blob_first.saturating_sub(self.blob)
    }

    /// The whole worst-case control cycle of one frame, the sum of its tasks: a frame taken,
    /// the worst vision request, the head and walk laws, an IBVS step, the worst
    /// state-machine step and the executive's two ticks.
    pub const fn cycle(&self) -> u64 {
        self.camera + self.vision_worst() + self.laws + self.ibvs + self.machine() + 2 * self.executive
    }

    /// A tracking cycle (Walk, FinePosition, Grasp): [`Counts::cycle`] with tracking.
    pub const fn tracking_cycle(&self) -> u64 {
        self.camera + self.track + self.laws + self.ibvs + self.machine() + 2 * self.executive
    }

    /// The frame period holding the first search: a frame taken, the first search (windows
    /// built), the state machine and two executive ticks (no IBVS in Search).
    pub const fn first_search_cycle(&self) -> u64 {
        self.camera + self.blob_first + self.machine() + 2 * self.executive
    }

    /// The counts outside [`within_margin`] of `declared`'s: (name, measured, declared).
    pub fn drift<'a>(&self, declared: &'a Counts) -> impl Iterator<Item = (&'static str, u64, u64)> + 'a {
        self.entries()
            .into_iter()
            .zip(declared.entries())
            .filter(|((_, m), (_, d))| !within_margin(*m, *d))
            .map(|((name, m), (_, d))| (name, m, d))
    }
}

/// The committed counts ([`INSTRUCTIONS_TXT`]); a file without every task fails the build.
pub const MEASURED: Counts = match Counts::parse(INSTRUCTIONS_TXT) {
    Ok(c) => c,
    Err(_) => panic!("assets/instructions.txt lacks a task's `NAME: N instructions` line"),
};

/// Geode LX cycles of `instructions` counted x86-64 instructions.
pub const fn geode_cycles(instructions: u64) -> u64 {
    instructions * X86_32_PER_X86_64 * CPI_TENTHS / 10
}

/// The declared budget of a task whose measured cost is `cycles`.
pub const fn budget(cycles: u64) -> u64 {
    cycles + cycles * MARGIN_PERCENT / 100
}

/// The share of the 500 MHz Geode that `instructions` once per frame take at 15 frames/s.
pub fn geode_share(instructions: u64) -> f64 {
    let frames_per_s = (TICKS_PER_SECOND / TICKS_PER_FRAME as u64) as f64;
    geode_cycles(instructions) as f64 * frames_per_s / GEODE_HZ
}

/// [`Counts::track`] of [`MEASURED`].
pub const TRACK_INSTRUCTIONS: u64 = MEASURED.track;
/// [`Counts::blob`] of [`MEASURED`].
pub const BLOB_INSTRUCTIONS: u64 = MEASURED.blob;
/// [`Counts::blob_first`] of [`MEASURED`].
pub const FIRST_SEARCH_INSTRUCTIONS: u64 = MEASURED.blob_first;
/// [`Counts::specify`] of [`MEASURED`].
pub const SPECIFY_INSTRUCTIONS: u64 = MEASURED.specify;
/// [`Counts::hand_check`] of [`MEASURED`].
pub const HAND_CHECK_INSTRUCTIONS: u64 = MEASURED.hand_check;
/// [`Counts::laws`] of [`MEASURED`].
pub const LAWS_INSTRUCTIONS: u64 = MEASURED.laws;
/// [`Counts::ibvs`] of [`MEASURED`].
pub const IBVS_INSTRUCTIONS: u64 = MEASURED.ibvs;
/// [`Counts::machine`] of [`MEASURED`].
pub const MACHINE_INSTRUCTIONS: u64 = MEASURED.machine();
/// [`Counts::camera`] of [`MEASURED`].
pub const CAMERA_INSTRUCTIONS: u64 = MEASURED.camera;
/// [`Counts::executive`] of [`MEASURED`].
pub const EXECUTIVE_INSTRUCTIONS: u64 = MEASURED.executive;
/// [`Counts::vision_worst`] of [`MEASURED`].
pub const VISION_WORST_INSTRUCTIONS: u64 = MEASURED.vision_worst();
/// [`Counts::cycle`] of [`MEASURED`].
pub const CYCLE_INSTRUCTIONS: u64 = MEASURED.cycle();

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_committed_file_parses_and_a_missing_or_broken_line_is_refused() {
        assert_eq!(Counts::parse(INSTRUCTIONS_TXT), Ok(MEASURED));
        let without = |name: &str| {
            let mut s = [0u8; 4096];
            let mut n = 0;
            for line in INSTRUCTIONS_TXT.lines().filter(|l| !l.starts_with(&[name, ":"].concat()[..])) {
                for b in line.bytes().chain(core::iter::once(b'\n')) {
                    s[n] = b;
                    n += 1;
                }
            }
            (s, n)
        };
        let (s, n) = without("blob_first");
        let text = core::str::from_utf8(&s[..n]).unwrap();
        assert_eq!(Counts::parse(text), Err(CountsError::Missing("blob_first")));
        // `blob_first` does not satisfy `blob`, nor `blob` `blob_first`
        assert_eq!(count_in("blob_first: 7 instructions\n", "blob"), None);
        assert_eq!(count_in("blob: 7 instructions\n", "blob_first"), None);
        assert_eq!(count_in("x\ntrack: 12 instructions", "track"), Some(12));
        assert_eq!(count_in("track: instructions", "track"), None);
        assert_eq!(count_in("track: 99999999999999999999 instructions", "track"), None);
    }

    #[test]
    fn the_drift_check_fails_beyond_the_margin_either_way() {
        assert!(within_margin(125, 100) && within_margin(100, 125) && within_margin(0, 0));
        assert!(!within_margin(126, 100) && !within_margin(100, 126) && !within_margin(1, 0));
        assert_eq!(MEASURED.drift(&MEASURED).count(), 0);
        let mut slower = MEASURED;
        slower.track = MEASURED.track * 13 / 10;
        slower.machine_states[3] = 0;
        let d: [_; 2] = core::array::from_fn(|i| slower.drift(&MEASURED).nth(i));
        assert_eq!(d[0], Some(("track", slower.track, MEASURED.track)));
        assert_eq!(d[1], Some(("machine_fineposition", 0, MEASURED.machine_states[3])));
        assert_eq!(slower.drift(&MEASURED).count(), 2);
    }

    #[test]
    fn the_cycle_is_the_sum_of_its_tasks_the_laws_included() {
        let c = MEASURED;
        let sum = c.camera + c.vision_worst() + c.laws + c.ibvs + c.machine() + 2 * c.executive;
        assert_eq!(c.cycle(), sum);
        let no_laws = Counts { laws: 0, ..c };
        assert_eq!(c.cycle() - no_laws.cycle(), c.laws);
        assert_eq!(c.tracking_cycle() - no_laws.tracking_cycle(), c.laws);
    }

    #[test]
    fn the_first_search_fits_its_frame_period() {
        // the windows are built in the first search's tick: with the frame, the machine and
        // two ticks it stays inside one frame period, so no control step is dropped
        let per_frame = GEODE_HZ / (TICKS_PER_SECOND / TICKS_PER_FRAME as u64) as f64;
        assert!((geode_cycles(MEASURED.first_search_cycle()) as f64) < per_frame);
        const { assert!(MEASURED.blob_first > MEASURED.blob) };
    }
}
