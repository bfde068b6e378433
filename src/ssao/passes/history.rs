//! The history: this frame's AO blended into the reprojected history of the frames before
//! (glsl/include/pass/history.glsl), and, where no blur follows, its (AO, z) as the AO
//! result, a young history filtered (glsl/include/pass/history_ao.glsl).

use super::Builder;
use crate::error::Result;
use crate::shaders::{history, history_ao};
use crate::ssao::interface::PassConstants;
use crate::ssao::targets::{AO_Z_FORMAT, HISTORY_FORMAT};
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::Buffer;

/// What the history pass reads: this frame's unblurred (AO, z), its view depth (for the
/// normal), the previous frame's history, the motion vectors and the frame's data.
pub struct HistoryInputs<'a> {
    pub ao_z: Read<'a>,
    pub view_z: Read<'a>,
    pub previous: Read<'a>,
    /// The given motion vectors (anything sampled where none are given: unread then).
    pub velocity: Read<'a>,
    pub data: &'a Buffer,
}

pub struct HistoryPass {
    history: TwinPass<history::Program>,
    copy: TwinPass<history_ao::Program>,
}

impl HistoryPass {
    pub fn new(b: &Builder) -> Result<Self> {
        Ok(HistoryPass { history: b.twin(HISTORY_FORMAT, &[])?, copy: b.twin(AO_Z_FORMAT, &[])? })
    }

    /// The new history into `next`.
    pub fn record(&self, rec: &mut Recorder, units: Units, i: HistoryInputs, next: Output, c: &PassConstants) {
        let inputs = history::Inputs { ao_z_tex: i.ao_z, view_z_tex: i.view_z, history_tex: i.previous, velocity_tex: i.velocity, temporal: i.data.storage() };
        self.history.run(rec, units, inputs, next, bytemuck::bytes_of(c));
    }

    /// The history's (AO, z) into `out`, where no blur reads it (a young one filtered).
    pub fn record_result(&self, rec: &mut Recorder, units: Units, (history, data): (Read, &Buffer), out: Output, c: &PassConstants) {
        self.copy.run(rec, units, history_ao::Inputs { history_tex: history, temporal: data.storage() }, out, bytemuck::bytes_of(c));
    }
}
