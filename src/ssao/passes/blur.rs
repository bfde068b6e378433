//! The separable cross-bilateral blur: X into a temporary, then Y back.

use std::sync::Arc;

use super::{FullscreenPass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct BlurPass(FullscreenPass);

pub const AXIS_X: i32 = 0;
pub const AXIS_Y: i32 = 1;

impl BlurPass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(FullscreenPass::new(gpu, "blur", shaders::BLUR_FRAG, 1, &[AO_Z_FORMAT])?))
    }

    /// One axis: `input` to `out`.
    pub fn record(&self, rec: &mut Recorder, input: &Image, out: &Image, axis: i32, c: &PassConstants) {
        rec.prepare(&[input], &[out]);
        self.0.draw(rec, &[out.view], out.extent(), &[rec.input(input.view)], &c.with_mode(axis));
    }
}
