//! One level of a depth mip chain from the level above it (SAO's rotated-grid subsample,
//! glsl/include/pass/downsample.glsl): the mixed-resolution mode's half-resolution depth,
//! and every level of the mip mode's chain.

use super::Builder;
use crate::error::Result;
use crate::shaders::downsample;
use crate::ssao::interface::PassConstants;
use crate::ssao::interleave;
use crate::ssao::targets::VIEW_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};

pub struct DownsamplePass(TwinPass<downsample::Program>);

impl DownsamplePass {
    pub fn new(b: &Builder) -> Result<Self> {
        Ok(Self(b.twin(VIEW_Z_FORMAT, &interleave::jitter_constants())?))
    }

    /// `finer` (one level) to `coarser` (one level half its size).
    pub fn record(&self, rec: &mut Recorder, units: Units, finer: Read, coarser: Output, c: &PassConstants) {
        self.0.run(rec, units, downsample::Inputs { finer_tex: finer }, coarser, bytemuck::bytes_of(c));
    }
}
