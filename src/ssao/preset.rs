//! The quality levels: each a choice of GTAO's slices and steps, a jitter sequence, a
//! history and a mode, picked from the measured frontier of error against the ray-traced
//! truth and AO cost (docs/quality.md has the table, the plot and the command that measures
//! them).

use super::estimator::Estimator;
use super::mode::Mode;
use super::params::AoParams;
use crate::names::named_enum;

named_enum! {
    /// A quality level: GTAO with a number of slices and steps, a jitter sequence and a
    /// history, in a mode, each chosen from the measured frontier of error against the
    /// ray-traced truth and AO cost (docs/quality.md).
    pub enum Preset ("preset") {
        /// 2 slices of 4 steps, a sequence of 8 jitter tables and a history of 8 frames: the
        /// fitted GTAO's error (within 0.1 dB after 8 frames) at three quarters of its cost
        /// (Sibenik, 1080p, lavapipe).
        Low = "low",
        /// 2 slices of 6 steps, 8 jitter tables, a history of 16 frames: better than the
        /// fitted GTAO, for less.
        Medium = "medium",
        /// 2 slices of 8 steps, 16 jitter tables, a history of 16 frames: the frontier's knee.
        High = "high",
        /// 4 slices of 8 steps, 32 jitter tables, a history of 32 frames.
        Ultra = "ultra",
    }
}

impl Preset {
    /// (slices, steps, jitter tables, history frames, power). The power is each preset's
    /// own, fitted to the truth over `quality --tune`'s nine training views after 8 still
    /// frames (`converge --fit-power`, 640x360, 128 rays per pixel; docs/quality.md has
    /// every view before and after, the held-out ones too): more steps find more
    /// occlusion, so the single-frame 4 x 4 preset's 1.419 would darken them.
    fn shape(self) -> (u32, u32, u32, u32, f32) {
        match self {
            Preset::Low => (2, 4, 8, 8, 1.195),
            Preset::Medium => (2, 6, 8, 16, 1.067),
            Preset::High => (2, 8, 16, 16, 1.008),
            Preset::Ultra => (4, 8, 32, 32, 1.055),
        }
    }

    /// Its parameters: GTAO's fitted preset with the preset's slices, steps, jitter
    /// sequence and history; no blur (once the history holds a few frames, the blur only
    /// takes detail away) but a young history's filter (up to 8 frames: a disocclusion no
    /// longer shows one frame's noise); the layer shift (still, over 8 frames, it takes
    /// a third of what deinterleaving costs against full resolution away); and a tight
    /// clamp (a margin of 0.02 beyond this frame's neighbourhood: on a moving camera the
    /// history lags the view-dependent AO, and the tighter box pulls it back, for 0.01 dB of
    /// a still camera's convergence). Each measured in docs/quality.md.
    pub fn params(self) -> AoParams {
        let (slices, steps, jitter_frames, history_frames, power) = self.shape();
        AoParams {
            slices,
            steps,
            jitter_frames,
            layer_shift: true,
            history: true,
            history_frames,
            history_filter: 8,
            history_margin: 0.02,
            blur: false,
            power,
            ..AoParams::preset(Estimator::Gtao)
        }
    }

    /// Steps per slice side of the visibility bitmask at this level: a bitmask sample costs
    /// more than a horizon step (two arccosines), so at about the GTAO level's cost it takes
    /// fewer (measured over 8 frames against the truth and in AO-pipeline cost:
    /// docs/quality.md).
    fn bitmask_steps(self) -> u32 {
        match self {
            Preset::Low => 3,
            Preset::Medium => 4,
            Preset::High => 5,
            Preset::Ultra => 5,
        }
    }

    /// Its parameters with `estimator`: GTAO's (`params`), or the visibility bitmask's at
    /// about the same cost (the level's slices, jitter sequence, history and power, fewer
    /// steps, the bitmask's thickness); None for the disk, which has no slices to shape.
    pub fn params_for(self, estimator: Estimator) -> Option<AoParams> {
        match estimator {
            Estimator::Gtao => Some(self.params()),
            Estimator::Bitmask => Some(AoParams {
                estimator,
                steps: self.bitmask_steps(),
                thickness: AoParams::preset(Estimator::Bitmask).thickness,
                ..self.params()
            }),
            _ => None,
        }
    }

    /// The mode it runs in: the paper's, deinterleaved 4x4, at every level (it stays within
    /// a few tenths of a dB of full resolution at each: docs/quality.md).
    pub fn mode(self) -> Mode {
        Mode::Deinterleaved
    }
}

/// The program's levels of convergence (`converge --levels`, `--path-level`); the library
/// has no use for "none".
#[cfg(feature = "app")]
mod level {
    use super::{AoParams, Estimator, Preset};
    use crate::names::named_enum;

    named_enum! {
        /// What a measurement of convergence compares: nothing (every frame alike), or a preset.
        pub enum Level ("level") {
            /// GTAO's fitted preset, one jitter table, no history: every frame the same.
            None = "none",
            /// The low preset.
            Low = "low",
            /// The medium preset.
            Medium = "medium",
            /// The high preset.
            High = "high",
            /// The ultra preset.
            Ultra = "ultra",
        }
    }

    impl Level {
        pub fn preset(self) -> Option<Preset> {
            match self {
                Level::None => None,
                Level::Low => Some(Preset::Low),
                Level::Medium => Some(Preset::Medium),
                Level::High => Some(Preset::High),
                Level::Ultra => Some(Preset::Ultra),
            }
        }

        pub fn params(self) -> AoParams {
            self.preset().map_or_else(|| AoParams::preset(Estimator::Gtao), Preset::params)
        }

        /// Its parameters with `estimator` (GTAO or the bitmask: `Preset::params_for`; the
        /// estimator's own preset at `None`); None for the disk.
        pub fn params_for(self, estimator: Estimator) -> Option<AoParams> {
            match self.preset() {
                Some(p) => p.params_for(estimator),
                None => matches!(estimator, Estimator::Gtao | Estimator::Bitmask).then(|| AoParams::preset(estimator)),
            }
        }
    }
}

#[cfg(feature = "app")]
pub use level::Level;
