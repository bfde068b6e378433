//! The cache strategies: how a mode lays out the one estimator's work, full resolution
//! (where its taps come from, in which order a pixel visits its directions) or
//! deinterleaved (by which factor).

use super::interface::{SHUFFLED_CONSTANT_ID, TAPS_CONSTANT_ID, TAPS_FULL, TAPS_HALF, TAPS_MIPS};
use super::interleave::Interleave;
use crate::names::named_enum;

named_enum! {
    /// How AO is computed. Every mode runs the same estimator (glsl/include/ao.glsl) with the
    /// same jitter per pixel; they differ in where its samples come from in memory, which is
    /// what the texture cache sees: the cache strategies the whitepaper names.
    pub enum Mode ("mode") {
        /// One full-resolution pass, per-pixel jitter from the 4x4 table, sectored directions
        /// (the baseline).
        Full = "full",
        /// As full, but each table entry visits its 8 directions from another start, so that
        /// neighbouring pixels' n-th samples fall into different sectors (the paper's Figure 3a
        /// against 3b); the same image.
        Random = "random",
        /// As full, the centre at full resolution and the taps from a half-resolution depth
        /// (the paper's "previous art").
        MixedRes = "mixed-res",
        /// As full, each tap from the level of SAO's depth mip chain its distance calls for
        /// (McGuire et al. 2012).
        Mip = "mip",
        /// Deinterleave into 2x2 half-resolution layers, one pass per layer, re-interleave
        /// (the paper's Figures 4-7).
        Deinterleaved2x2 = "deinterleaved-2x2",
        /// Deinterleave into 4x4 quarter-resolution layers, one pass per layer, re-interleave
        /// (the paper's method, as its sample).
        Deinterleaved = "deinterleaved",
    }
}

/// Where a full-resolution mode's taps come from (glsl/include/strategy.glsl's TAPS).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Taps {
    FullRes = TAPS_FULL as isize,
    HalfRes = TAPS_HALF as isize,
    MipChain = TAPS_MIPS as isize,
}

/// In which order a pixel visits its directions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Direction n of every pixel lies in the same eighth of the circle.
    Sectored,
    /// Each jitter entry starts at its own direction (`jitter::first_direction`).
    Shuffled,
}

/// How a mode lays out its work.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// One full-resolution pass.
    FullRes { taps: Taps, order: Order },
    /// Deinterleaved by this factor: one pass per layer.
    Deinterleaved(Interleave),
}

impl Layout {
    /// The specialisation constants of a full-resolution layout's AO pass.
    pub fn constants(self) -> Vec<(u32, u32)> {
        let mut c = super::interleave::jitter_constants().to_vec();
        if let Layout::FullRes { taps, order } = self {
            c.push((TAPS_CONSTANT_ID, taps as u32));
            c.push((SHUFFLED_CONSTANT_ID, u32::from(order == Order::Shuffled)));
        }
        c
    }
}

impl Mode {
    pub(crate) fn layout(self) -> Layout {
        let full = |taps, order| Layout::FullRes { taps, order };
        match self {
            Mode::Full => full(Taps::FullRes, Order::Sectored),
            Mode::Random => full(Taps::FullRes, Order::Shuffled),
            Mode::MixedRes => full(Taps::HalfRes, Order::Sectored),
            Mode::Mip => full(Taps::MipChain, Order::Sectored),
            Mode::Deinterleaved2x2 => Layout::Deinterleaved(Interleave::coarsest()),
            Mode::Deinterleaved => Layout::Deinterleaved(Interleave::finest()),
        }
    }

    /// The interleave geometry of a deinterleaved mode (None: full resolution).
    pub(crate) fn interleave(self) -> Option<Interleave> {
        match self.layout() {
            Layout::Deinterleaved(il) => Some(il),
            Layout::FullRes { .. } => None,
        }
    }

    /// Where a full-resolution mode's taps come from (None: a deinterleaved mode).
    pub(crate) fn taps(self) -> Option<Taps> {
        match self.layout() {
            Layout::FullRes { taps, .. } => Some(taps),
            Layout::Deinterleaved(_) => None,
        }
    }

    /// The mode a `--show diff` of this mode compares with when none is named: the
    /// baseline, or for the baseline itself the paper's method.
    pub(crate) fn default_against(self) -> Mode {
        if self == Mode::Full {
            Mode::Deinterleaved
        } else {
            Mode::Full
        }
    }
}

/// The interleave geometry of `mode`, where it is deinterleaved: `Mode::interleave` for the
/// program's tests, which see the crate from outside.
#[cfg(feature = "app")]
pub fn interleave_of(mode: Mode) -> Option<Interleave> {
    mode.interleave()
}
