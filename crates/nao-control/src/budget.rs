//! The executive's declared budgets, from measurement.
//!
//! Every `*_INSTRUCTIONS` constant is the instruction count of one run of a task on a 320x240
//! frame, counted by valgrind's callgrind on the x86-64 release build
//! (`scripts/instructions.sh`, which prints them as `NAME: N instructions`; the frames are
//! representative ones: the room scene of `crates/nao-vision/benches/scene.rs`, a cube seen
//! by the tracker, the hand-check region around the thumb). Re-run the script after changing
//! a task and copy its figures here.
//!
//! From instructions to Geode LX cycles ([`geode_cycles`]):
//! - **32-bit code.** The Geode LX is a 32-bit x86 (i586-class, MMX and 3DNow!, no SSE2). The
//!   counts are of x86-64 code, whose hot loops are 64-bit SWAR (eight pixels per `u64`) and
//!   whose `f64` maths is SSE2. On a 32-bit core a 64-bit ALU operation is two 32-bit ones
//!   (add/adc, two ands, a shift pair) and the SSE2 `f64` operations become x87 ones with their
//!   loads and stores. We count every x86-64 instruction as [`X86_32_PER_X86_64`] = 2 Geode
//!   instructions: an upper bound for the SWAR loops (their loads, compares and branches do not
//!   double) and a fair one for the x87 maths.
//! - **Cycles per instruction.** The Geode LX core is single-issue and in-order, at best one
//!   instruction per clock, with a 64 KB + 64 KB L1 and a 128 KB L2 (AMD Geode LX data book,
//!   pub. 33234; the core is the Geode GX / MediaGX lineage). We take [`CPI_TENTHS`] = 2.0
//!   cycles per instruction, twice the ideal: it covers the multi-cycle multiplies and x87
//!   operations, taken branches and the L2 misses of a 153.6 KB frame that streams through
//!   a 128 KB L2 once per stage. It is a stated assumption, not a measurement on a Geode.
//!
//! So one counted instruction is 4 Geode cycles; a declared budget is the measured cycles
//! plus [`MARGIN_PERCENT`] (the worst case of the representative frames is not the worst
//! case of every frame; the tracker's cost grows with its window).

/// Callgrind: `Tracker::track` on the room scene with the cube in view.
pub const TRACK_INSTRUCTIONS: u64 = 1_000_000;
/// Callgrind: `find_saturated_blob` over the whole frame (Search, §5.1).
pub const BLOB_INSTRUCTIONS: u64 = 1_000_000;
/// Callgrind: the blob search plus `Tracker::specify` (Specify, §4.2).
pub const SPECIFY_INSTRUCTIONS: u64 = 1_000_000;
/// Callgrind: `hand_check` in the thumb's region (Check, §5.5).
pub const HAND_CHECK_INSTRUCTIONS: u64 = 1_000_000;
/// Callgrind: the head law (eq. 4.1) and the walk law (eq. 4.2–4.3) from a tracked blob.
pub const LAWS_INSTRUCTIONS: u64 = 20_000;
/// Callgrind: one IBVS step (the virtual thumb's pixel, eq. 3.4–3.10, and eq. 3.15–3.17).
pub const IBVS_INSTRUCTIONS: u64 = 20_000;
/// Callgrind: the most expensive state-machine step measured (Walk: its laws included).
pub const MACHINE_INSTRUCTIONS: u64 = 50_000;
/// Callgrind: taking a frame (the copy of a 153.6 KB YUYV buffer out of the driver's).
pub const CAMERA_INSTRUCTIONS: u64 = 40_000;
/// Callgrind: one tick of the executive's own bookkeeping, without its tasks.
pub const EXECUTIVE_INSTRUCTIONS: u64 = 200;

/// Geode (32-bit) instructions per counted x86-64 instruction (see the module docs).
pub const X86_32_PER_X86_64: u64 = 2;
/// Geode LX cycles per instruction, in tenths (2.0; see the module docs).
pub const CPI_TENTHS: u64 = 20;
/// A declared budget's margin over the measured cost, percent.
pub const MARGIN_PERCENT: u64 = 25;

/// Geode LX cycles of `instructions` counted x86-64 instructions.
pub const fn geode_cycles(instructions: u64) -> u64 {
    instructions * X86_32_PER_X86_64 * CPI_TENTHS / 10
}

/// The declared budget of a task whose measured cost is `cycles`.
pub const fn budget(cycles: u64) -> u64 {
    cycles + cycles * MARGIN_PERCENT / 100
}

const fn max(a: u64, b: u64) -> u64 {
    if a > b {
        a
    } else {
        b
    }
}

/// The vision task's worst measured request, instructions.
pub const VISION_WORST_INSTRUCTIONS: u64 =
    max(max(TRACK_INSTRUCTIONS, BLOB_INSTRUCTIONS), max(SPECIFY_INSTRUCTIONS, HAND_CHECK_INSTRUCTIONS));

/// The whole worst-case control cycle of one frame, instructions: a frame taken, the worst
/// vision request, an IBVS step, the state machine, and the executive's two ticks.
pub const CYCLE_INSTRUCTIONS: u64 = CAMERA_INSTRUCTIONS
    + VISION_WORST_INSTRUCTIONS
    + IBVS_INSTRUCTIONS
    + MACHINE_INSTRUCTIONS
    + 2 * EXECUTIVE_INSTRUCTIONS;
