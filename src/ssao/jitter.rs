//! The 4x4 jitter table, the same in both modes: entry `i` is used by full-res pixels with
//! `(y&3)*4 + (x&3) == i` and by layer `i` of the deinterleaved path.
//!
//! Entries are `(cos a, sin a, r2, r3)` with `a = 2*pi*r1/8` and r1, r2, r3 drawn in that
//! order from a 32-bit Mersenne Twister (mt19937) with its default seed 5489, each as
//! `u32 / 2^32` — the generator and seed nvpro's gl_ssao uses.

use rand_mt::Mt;

pub const SEED: u32 = 5489;

pub type JitterTable = [[f32; 4]; 16];

/// The table with randomization off: every entry (1, 0, 1, 1).
pub const UNRANDOMIZED: JitterTable = [[1.0, 0.0, 1.0, 1.0]; 16];

pub fn table(randomize: bool) -> JitterTable {
    if !randomize {
        return UNRANDOMIZED;
    }
    let mut mt = Mt::new(SEED);
    let mut next = || (f64::from(mt.next_u32()) / 4294967296.0) as f32;
    std::array::from_fn(|_| {
        let (r1, r2, r3) = (next(), next(), next());
        let a = 2.0 * std::f32::consts::PI * r1 / 8.0;
        [a.cos(), a.sin(), r2, r3]
    })
}

/// The table entry of full-res pixel (x, y).
pub fn index(x: u32, y: u32) -> usize {
    ((y & 3) * 4 + (x & 3)) as usize
}
