//! The jitter table, the same in every mode: entry `interleave::jitter_index(x, y)` is used
//! by full-res pixel (x, y), so in the paper's 4x4 deinterleaving layer `i` has the single
//! entry `i`.
//!
//! Entries are `(cos a, sin a, r2, r3)` with `a = 2*pi*r1/8` (one direction's sector) and r1, r2, r3 drawn in that
//! order from a 32-bit Mersenne Twister (mt19937) with its default seed 5489, each as
//! `u32 / 2^32` — the generator and seed nvpro's gl_ssao uses.

use rand_mt::Mt;

use super::interface::NUM_DIRECTIONS;
use super::interleave::{JITTER_ENTRIES, JITTER_SEQUENCE, JITTER_SIZE};

pub const SEED: u32 = 5489;

/// One entry: rotation (cos, sin), first-step offset, and a spare random number.
pub type Jitter = [f32; 4];

/// The jitter of every pixel with randomization off.
pub const UNRANDOMIZED: Jitter = [1.0, 0.0, 1.0, 1.0];

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JitterTable(pub [Jitter; JITTER_ENTRIES]);

impl JitterTable {
    /// The seeded table.
    pub fn randomized() -> JitterTable {
        let mut mt = Mt::new(SEED);
        let mut next = || (f64::from(mt.next_u32()) / 4294967296.0) as f32;
        JitterTable(std::array::from_fn(|_| {
            let (r1, r2, r3) = (next(), next(), next());
            let a = 2.0 * std::f32::consts::PI * r1 / NUM_DIRECTIONS as f32;
            [a.cos(), a.sin(), r2, r3]
        }))
    }

    /// Every entry `UNRANDOMIZED`.
    pub fn uniform() -> JitterTable {
        JitterTable([UNRANDOMIZED; JITTER_ENTRIES])
    }

    pub fn entry(&self, index: usize) -> Jitter {
        self.0[index]
    }

    /// Table `k` of a temporal sequence (table 0 is this one): every entry's rotation turned
    /// on and its step offset moved on by the R2 sequence's `k`-th point (Roberts 2018, the
    /// plastic number's powers), the turn within one direction's sector. Over the sequence
    /// each pixel's rotations and offsets cover their ranges evenly, whatever its entry, and
    /// a deinterleaved layer still has one jitter per frame. A turn past the sector maps
    /// the disk's eight directions (and GTAO's four slices, lines through the pixel) onto
    /// themselves relabelled, so the sampling stays what its angle says.
    pub fn for_frame(&self, k: u32) -> JitterTable {
        if k == 0 {
            return *self;
        }
        const A1: f64 = 0.754_877_666_246_692_7;
        const A2: f64 = 0.569_840_290_998_053_2;
        let (u, v) = ((f64::from(k) * A1).fract(), (f64::from(k) * A2).fract());
        let turn = (2.0 * std::f64::consts::PI * u / f64::from(NUM_DIRECTIONS)) as f32;
        let (c, s) = (turn.cos(), turn.sin());
        JitterTable(self.0.map(|[cos_a, sin_a, step, spare]| [cos_a * c - sin_a * s, sin_a * c + cos_a * s, (step + v as f32).fract(), spare]))
    }

    /// Every table of the temporal sequence, in order: what the jitter texture holds.
    pub fn sequence(&self) -> Vec<JitterTable> {
        (0..JITTER_SEQUENCE).map(|k| self.for_frame(k)).collect()
    }
}

/// The random mode's first direction for jitter table entry `index` (glsl/include/
/// strategy.glsl): entry (x, y) of the 4x4 table starts at direction (3x + 2y) mod 8, so
/// that no pixel's n-th direction shares a sector with any of its 8 neighbours'.
pub fn first_direction(index: usize) -> usize {
    let (x, y) = (index % JITTER_SIZE as usize, index / JITTER_SIZE as usize);
    (3 * x + 2 * y) % NUM_DIRECTIONS as usize
}
