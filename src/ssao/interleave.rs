//! The interleave geometry: how an image is split into layers and how the jitter table
//! tiles it. Targets, passes, the jitter table and the CPU reference all take their numbers
//! from here; the GLSL gets the same numbers as specialisation constants
//! ([`Interleave::constants`], read by glsl/include/interleave.glsl), so the factor is
//! spelled nowhere else.
//!
//! Factor n: layer `l` holds the full-resolution pixels `(n*qx + l%n, n*qy + l/n)`, each layer
//! is `ceil(W/n) x ceil(H/n)` (texels past the image's edge repeat the edge), and pixel
//! `(x, y)` is texel `(x/n, y/n)` of layer `(y%n)*n + x%n`.

mod constants {
    include!("interleave_constants.rs");
}
pub use constants::{FACTORS, JITTER_SEQUENCE, JITTER_SIZE, MAX_ATTACHMENTS};

use super::interface::{INTERLEAVE_CONSTANT_ID, JITTER_SIZE_CONSTANT_ID};
use crate::error::{Error, Result};

/// Entries in the jitter table.
pub const JITTER_ENTRIES: usize = (JITTER_SIZE * JITTER_SIZE) as usize;

/// The jitter table entry of full-resolution pixel `(x, y)`, in every mode.
pub fn jitter_index(x: u32, y: u32) -> usize {
    ((y % JITTER_SIZE) * JITTER_SIZE + x % JITTER_SIZE) as usize
}

/// An interleave factor, one of [`FACTORS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Interleave(u32);

impl Interleave {
    /// Every factor, smallest first.
    pub fn all() -> impl Iterator<Item = Interleave> {
        FACTORS.into_iter().map(Interleave)
    }

    /// The smallest factor: the paper's Figures 4-7.
    pub fn coarsest() -> Interleave {
        Interleave(FACTORS[0])
    }

    /// The largest factor: the paper's sample (one layer per jitter table entry).
    pub fn finest() -> Interleave {
        Interleave(FACTORS[FACTORS.len() - 1])
    }

    pub fn new(factor: u32) -> Result<Interleave> {
        if FACTORS.contains(&factor) {
            Ok(Interleave(factor))
        } else {
            Err(Error::Internal(format!("interleave factor {factor} is not one of {FACTORS:?}")))
        }
    }

    pub fn factor(self) -> u32 {
        self.0
    }

    pub fn layers(self) -> u32 {
        self.0 * self.0
    }

    /// The size of every layer of a `width` x `height` image.
    pub fn layer_size(self, width: u32, height: u32) -> (u32, u32) {
        (width.div_ceil(self.0), height.div_ceil(self.0))
    }

    /// The layer that full-resolution pixel `(x, y)` falls in.
    pub fn layer_of(self, x: u32, y: u32) -> u32 {
        (y % self.0) * self.0 + x % self.0
    }

    /// The texel of its layer that pixel `(x, y)` is.
    pub fn texel_of(self, x: u32, y: u32) -> (u32, u32) {
        (x / self.0, y / self.0)
    }

    /// Layer `layer`'s offset inside each n x n block of pixels.
    pub fn offset(self, layer: u32) -> (u32, u32) {
        (layer % self.0, layer / self.0)
    }

    /// The full-resolution pixel that texel `(qx, qy)` of `layer` stands for (it may lie past
    /// the image's edge, where the layer repeats the edge).
    pub fn pixel_of(self, layer: u32, qx: u32, qy: u32) -> (u32, u32) {
        let (ox, oy) = self.offset(layer);
        (qx * self.0 + ox, qy * self.0 + oy)
    }

    /// The displacement, in pixels, of every layer pass's taps in frame `k` of a jitter
    /// sequence with the layer shift on (glsl/include/layer_ao.glsl `layer_shift`): point
    /// `k mod layers` of the n x n ordered dither (Bayer) order, each component taken into
    /// -n/2 .. n/2 - 1. Consecutive frames lie far apart in the block, and over n x n frames
    /// the taps of a layer reach every residue of it. Frame 0 is not displaced.
    pub fn shift(self, k: u32) -> (i32, i32) {
        let k = k % self.layers();
        let (mut s, mut bit, mut i) = ((0, 0), self.0 >> 1, 0);
        while bit > 0 {
            let (b0, b1) = ((k >> i) & 1, (k >> (i + 1)) & 1);
            s = (s.0 + (b0 ^ b1) * bit, s.1 + b0 * bit);
            bit >>= 1;
            i += 2;
        }
        let half = self.0 / 2;
        let centre = |v: u32| ((v + half) % self.0) as i32 - half as i32;
        (centre(s.0), centre(s.1))
    }

    /// Where the taps of `layer`'s pass come from under displacement `d`: the layer that
    /// holds the displaced pixels, and the texel offset (-1, 0 or 1 per axis) from a texel
    /// of `layer` to the one of that layer that holds its displaced pixel.
    pub fn tap_layer(self, layer: u32, d: (i32, i32)) -> (u32, (i32, i32)) {
        let (ox, oy) = self.offset(layer);
        let n = self.0 as i32;
        let (ux, uy) = (ox as i32 + d.0, oy as i32 + d.1);
        let (px, py) = (ux.rem_euclid(n), uy.rem_euclid(n));
        ((py * n + px) as u32, (ux.div_euclid(n), uy.div_euclid(n)))
    }

    /// Colour attachments per deinterleave draw, and the number of draws.
    pub fn draws(self) -> (u32, u32) {
        let per_draw = self.layers().min(MAX_ATTACHMENTS);
        (per_draw, self.layers() / per_draw)
    }

    /// Whether each layer is one jitter table entry (so a layer pass has a single jitter).
    pub fn one_jitter_per_layer(self) -> bool {
        self.0 == JITTER_SIZE
    }

    /// The specialisation constants that tell the GLSL this geometry.
    pub fn constants(self) -> [(u32, u32); 2] {
        [(INTERLEAVE_CONSTANT_ID, self.0), (JITTER_SIZE_CONSTANT_ID, JITTER_SIZE)]
    }
}

/// The specialisation constants of a full-resolution pass: the jitter table's size alone.
pub fn jitter_constants() -> [(u32, u32); 1] {
    [(JITTER_SIZE_CONSTANT_ID, JITTER_SIZE)]
}

impl std::fmt::Display for Interleave {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{0}x{0}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pixel_is_one_texel_of_one_layer_and_back() {
        for il in Interleave::all() {
            let (w, h) = (13, 7);
            let (lw, lh) = il.layer_size(w, h);
            for y in 0..h {
                for x in 0..w {
                    let (qx, qy) = il.texel_of(x, y);
                    assert!(qx < lw && qy < lh);
                    assert_eq!(il.pixel_of(il.layer_of(x, y), qx, qy), (x, y), "{il} ({x}, {y})");
                }
            }
            let (per_draw, draws) = il.draws();
            assert_eq!(per_draw * draws, il.layers());
            assert!(per_draw <= MAX_ATTACHMENTS);
        }
    }

    #[test]
    fn the_shifts_of_a_sequence_reach_every_residue_and_start_unshifted() {
        for il in Interleave::all() {
            let n = il.factor() as i32;
            assert_eq!(il.shift(0), (0, 0));
            let mut residues: Vec<(i32, i32)> = (0..il.layers()).map(|k| il.shift(k)).map(|(x, y)| (x.rem_euclid(n), y.rem_euclid(n))).collect();
            residues.sort_unstable();
            residues.dedup();
            assert_eq!(residues.len() as u32, il.layers(), "{il}");
            for layer in 0..il.layers() {
                for k in 0..il.layers() {
                    let d = il.shift(k);
                    let (tap, (cx, cy)) = il.tap_layer(layer, d);
                    // Texel (5, 3) of `layer` displaced by d is texel (5, 3) + carry of `tap`.
                    let (x, y) = il.pixel_of(layer, 5, 3);
                    let want = (x as i32 + d.0, y as i32 + d.1);
                    let (tx, ty) = il.pixel_of(tap, (5 + cx) as u32, (3 + cy) as u32);
                    assert_eq!((tx as i32, ty as i32), want, "{il} layer {layer} frame {k}");
                }
            }
        }
        assert_eq!(Interleave::finest().shift(1), (-2, -2));
        assert_eq!(Interleave::finest().shift(4), (1, 1));
    }

    #[test]
    fn the_finest_factor_gives_each_layer_one_jitter_entry() {
        let il = Interleave::finest();
        assert!(il.one_jitter_per_layer());
        for layer in 0..il.layers() {
            let (ox, oy) = il.offset(layer);
            for (qx, qy) in [(0, 0), (3, 1), (10, 7)] {
                let (x, y) = il.pixel_of(layer, qx, qy);
                assert_eq!(jitter_index(x, y), jitter_index(ox, oy));
            }
        }
        assert!(Interleave::new(3).is_err());
    }
}
