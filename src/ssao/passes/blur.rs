//! The separable cross-bilateral blur. In the paper's shape: X into a temporary, then Y
//! back, one pass per axis. In the fused compute schedule: both axes in one dispatch
//! through a shared-memory tile (glsl/include/blur_tile.glsl).

use super::{built, Builder};
use crate::error::Result;
use crate::shaders::{blur, blur_tiled_comp};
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

pub struct BlurPass {
    per_axis: TwinPass<blur::Program>,
    tiled: Option<ComputePass<blur_tiled_comp::Program>>,
}

impl BlurPass {
    pub fn new(b: &Builder) -> Result<Self> {
        b.check_shared_memory("the tiled blur", tile_bytes)?;
        let constants = interleave::jitter_constants();
        Ok(BlurPass { per_axis: b.twin(AO_Z_FORMAT, &constants)?, tiled: b.compute(&blur_tiled_comp::SHADER, &constants)? })
    }

    /// One axis, `input` to `out`.
    pub fn record_axis(&self, rec: &mut Recorder, units: Units, input: Read, out: Output, axis: Axis, c: &PassConstants) {
        self.per_axis.run(rec, units, blur::Inputs { ao_z_tex: input }, out, bytemuck::bytes_of(&c.with_mode(axis as i32)));
    }

    /// Both axes in one compute dispatch, `input` to `out`.
    pub fn record_tiled(&self, rec: &mut Recorder, input: Read, out: Output, c: &PassConstants) {
        let extent = out.part.extent(out.image);
        built(&self.tiled).run(rec, blur_tiled_comp::Bindings { ao_z_tex: input, out_image: out }, (extent, 1), bytemuck::bytes_of(c));
    }
}
