//! The separable cross-bilateral blur. Raster and `compute-per-layer`: X into a temporary,
//! then Y back, one pass per axis. The compute default: both axes in one dispatch through
//! a shared-memory tile (glsl/include/blur_tile.glsl), from the (AO, z) image or, fused
//! with the re-interleave, straight from the AO layers.

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub const AXIS_X: i32 = 0;
pub const AXIS_Y: i32 = 1;

/// Mirrors BLUR_RADIUS in glsl/include/blur.glsl.
const RADIUS: u32 = 3;

/// Where the tiled blur reads its unblurred (AO, z) from.
pub enum TileSource<'a> {
    /// The full-resolution RG16F image.
    AoZ(&'a Image),
    /// The 16 AO layers and view z: the re-interleave, fused.
    Layers { layer_ao: &'a Image, view_z: &'a Image },
}

pub struct BlurPass {
    per_axis: Pass,
    tiled: Pass,
    reinterleave_tiled: Pass,
}

/// Shared memory the tiled blur's two tiles take for a workgroup of `wx` x `wy`.
fn tile_bytes((wx, wy): (u32, u32)) -> u32 {
    let rows = wy + 2 * RADIUS;
    let pair = 8; // vec2
    ((wx + 2 * RADIUS) * rows + wx * rows) * pair
}

impl BlurPass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        super::check_shared_memory(gpu, "the tiled blur", tile_bytes(gpu.workgroup))?;
        Ok(BlurPass {
            per_axis: Pass::new(gpu, "blur", (shaders::BLUR_FRAG, shaders::BLUR_COMP), 1, AO_Z_FORMAT)?,
            tiled: Pass::compute_only(gpu, "blur tiled", shaders::BLUR_TILED_COMP, 1)?,
            reinterleave_tiled: Pass::compute_only(gpu, "reinterleave + blur tiled", shaders::REINTERLEAVE_BLUR_COMP, 2)?,
        })
    }

    /// One axis: `input` to `out`.
    pub fn record(&self, rec: &mut Recorder, input: &Image, out: &Image, axis: i32, c: &PassConstants) {
        rec.prepare(&[input], &[out]);
        self.per_axis.run_into(rec, out, &[rec.input(input.view)], &c.with_mode(axis));
    }

    /// Both axes in one compute dispatch, from `source` to `out`.
    pub fn record_tiled(&self, rec: &mut Recorder, source: TileSource, out: &Image, c: &PassConstants) {
        match source {
            TileSource::AoZ(input) => {
                rec.prepare(&[input], &[out]);
                self.tiled.run_into(rec, out, &[rec.input(input.view)], c);
            }
            TileSource::Layers { layer_ao, view_z } => {
                rec.prepare(&[layer_ao, view_z], &[out]);
                self.reinterleave_tiled.run_into(rec, out, &[rec.input(layer_ao.view), rec.input(view_z.view)], c);
            }
        }
    }
}
