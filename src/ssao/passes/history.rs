//! The history: this frame's AO blended into the reprojected history of the frames before
//! (glsl/include/pass/history.glsl), and, where no blur follows, its (AO, z) as the AO
//! result, a young history filtered (glsl/include/pass/history_ao.glsl); the viewer's look
//! at the frames it holds (glsl/include/pass/history_view.glsl).

use ash::vk;

use super::Builder;
use crate::error::Result;
use crate::shaders::{history, history_ao, history_view};
use crate::ssao::interface::{PassConstants, HISTORY_SHARP_CONSTANT_ID, HISTORY_VARIANCE_CONSTANT_ID};
use crate::ssao::params::AoParams;
use crate::ssao::targets::{AO_Z_FORMAT, HISTORY_FORMAT};
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::Buffer;

/// What the history pass reads: this frame's unblurred (AO, z), its view depth (for the
/// normal), the previous frame's history and view depth, the motion vectors and the frame's
/// data.
pub struct HistoryInputs<'a> {
    pub ao_z: Read<'a>,
    pub view_z: Read<'a>,
    pub previous: Read<'a>,
    pub previous_z: Read<'a>,
    /// The given motion vectors (anything sampled where none are given: unread then).
    pub velocity: Read<'a>,
    pub data: &'a Buffer,
}

/// Which optional parts a frame's history pass runs (each a pipeline of its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HistoryParts {
    /// The variance clamp (`AoParams::history_variance` > 0).
    pub variance: bool,
    /// Catmull-Rom resampling (`AoParams::history_sharp`).
    pub sharp: bool,
}

impl HistoryParts {
    /// The parts `params` asks for.
    pub fn of(params: &AoParams) -> Self {
        HistoryParts { variance: params.history_variance > 0.0, sharp: params.history_sharp }
    }

    fn index(self) -> usize {
        usize::from(self.variance) | usize::from(self.sharp) << 1
    }
}

pub struct HistoryPass {
    /// One per `HistoryParts`, by `HistoryParts::index`.
    history: Vec<TwinPass<history::Program>>,
    result: TwinPass<history_ao::Program>,
    view: TwinPass<history_view::Program>,
}

impl HistoryPass {
    /// `output_format`: the composite's, which the history view draws in place of.
    pub fn new(b: &Builder, output_format: vk::Format) -> Result<Self> {
        let history = (0..4u32)
            .map(|i| b.twin(HISTORY_FORMAT, &[(HISTORY_VARIANCE_CONSTANT_ID, i & 1), (HISTORY_SHARP_CONSTANT_ID, i >> 1)]))
            .collect::<Result<_>>()?;
        Ok(HistoryPass { history, result: b.twin(AO_Z_FORMAT, &[])?, view: b.twin(output_format, &[])? })
    }

    /// The new history into `next`, with `parts`.
    pub fn record(&self, rec: &mut Recorder, (units, parts): (Units, HistoryParts), i: HistoryInputs, next: Output, c: &PassConstants) {
        let inputs = history::Inputs {
            ao_z_tex: i.ao_z,
            view_z_tex: i.view_z,
            history_tex: i.previous,
            history_z_tex: i.previous_z,
            temporal: i.data.uniform(),
            velocity_tex: i.velocity,
        };
        self.history[parts.index()].run(rec, units, inputs, next, bytemuck::bytes_of(c));
    }

    /// The history's (AO, z) into `out` (z from `view_z`), where no blur reads it (a young
    /// one filtered).
    pub fn record_result(&self, rec: &mut Recorder, units: Units, (history, view_z, data): (Read, Read, &Buffer), out: Output, c: &PassConstants) {
        let inputs = history_ao::Inputs { history_tex: history, view_z_tex: view_z, temporal: data.uniform() };
        self.result.run(rec, units, inputs, out, bytemuck::bytes_of(c));
    }

    /// The frames each pixel of `history` holds, as grey, into `out`.
    pub fn record_view(&self, rec: &mut Recorder, units: Units, history: Read, out: Output, c: &PassConstants) {
        self.view.run(rec, units, history_view::Inputs { history_tex: history }, out, bytemuck::bytes_of(c));
    }
}
