//! The separable cross-bilateral blur. In the paper's shape: X into a temporary, then Y
//! back, one pass per axis. In the fused compute schedule: both axes in one dispatch
//! through a shared-memory tile (glsl/include/blur_tile.glsl). After the history, the
//! first axis (or the tile) reads the history's packed texels and the linear depth instead
//! of an (AO, z) image.

use super::{built, Builder};
use crate::error::Result;
use crate::shaders::{blur, blur_history, blur_tiled_comp, blur_tiled_history_comp};
use crate::ssao::interface::{PassConstants, BLUR_AXIS_X, BLUR_AXIS_Y, BLUR_RADIUS};
use crate::ssao::interleave;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::pass::{ComputePass, TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};

/// Which axis a per-axis pass blurs (the shader's `pc.mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    X = BLUR_AXIS_X as isize,
    Y = BLUR_AXIS_Y as isize,
}

const RADIUS: u32 = BLUR_RADIUS as u32;

/// Shared memory the tiled blur's two tiles of (AO, z) take for a workgroup of `wx` x `wy`.
pub fn tile_bytes((wx, wy): (u32, u32)) -> u32 {
    let rows = wy + 2 * RADIUS;
    let pair = 8; // vec2
    ((wx + 2 * RADIUS) * rows + wx * rows) * pair
}

/// The blur's pipelines that read the history.
struct FromHistory {
    per_axis: TwinPass<blur_history::Program>,
    tiled: Option<ComputePass<blur_tiled_history_comp::Program>>,
}

/// What the blur reads: an (AO, z) image, or the history's texels beside the linear depth.
#[derive(Clone, Copy)]
pub enum BlurInput<'a> {
    AoZ(Read<'a>),
    History { history: Read<'a>, view_z: Read<'a> },
}

pub struct BlurPass {
    per_axis: TwinPass<blur::Program>,
    tiled: Option<ComputePass<blur_tiled_comp::Program>>,
    /// Where the stage keeps a history.
    from_history: Option<FromHistory>,
}

impl BlurPass {
    /// `history`: whether it blurs a history too.
    pub fn new(b: &Builder, history: bool) -> Result<Self> {
        b.check_shared_memory("the tiled blur", tile_bytes)?;
        let constants = interleave::jitter_constants();
        let from_history = history
            .then(|| -> Result<FromHistory> {
                Ok(FromHistory { per_axis: b.twin(AO_Z_FORMAT, &constants)?, tiled: b.compute(&blur_tiled_history_comp::SHADER, &constants)? })
            })
            .transpose()?;
        Ok(BlurPass { per_axis: b.twin(AO_Z_FORMAT, &constants)?, tiled: b.compute(&blur_tiled_comp::SHADER, &constants)?, from_history })
    }

    fn history_passes(&self) -> &FromHistory {
        match &self.from_history {
            Some(f) => f,
            None => unreachable!("a frame that keeps the history is refused on a stage without one (AoStage::check_frame)"),
        }
    }

    /// One axis, `input` to `out`.
    pub fn record_axis(&self, rec: &mut Recorder, units: Units, input: BlurInput, out: Output, axis: Axis, c: &PassConstants) {
        let push = c.with_mode(axis as i32);
        match input {
            BlurInput::AoZ(ao_z) => self.per_axis.run(rec, units, blur::Inputs { ao_z_tex: ao_z }, out, bytemuck::bytes_of(&push)),
            BlurInput::History { history, view_z } => {
                let inputs = blur_history::Inputs { history_tex: history, view_z_tex: view_z };
                self.history_passes().per_axis.run(rec, units, inputs, out, bytemuck::bytes_of(&push));
            }
        }
    }

    /// Both axes in one compute dispatch, `input` to `out`.
    pub fn record_tiled(&self, rec: &mut Recorder, input: BlurInput, out: Output, c: &PassConstants) {
        let size = (out.part.extent(out.image), 1);
        match input {
            BlurInput::AoZ(ao_z) => built(&self.tiled).run(rec, blur_tiled_comp::Bindings { ao_z_tex: ao_z, out_image: out }, size, bytemuck::bytes_of(c)),
            BlurInput::History { history, view_z } => {
                let bindings = blur_tiled_history_comp::Bindings { history_tex: history, view_z_tex: view_z, out_image: out };
                built(&self.history_passes().tiled).run(rec, bindings, size, bytemuck::bytes_of(c));
            }
        }
    }
}
