//! The separable cross-bilateral blur: X into a temporary, then Y back.

use std::sync::Arc;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::PassConstants;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::{shaders, Gpu, Image};

pub struct BlurPass(Pass);

pub const AXIS_X: i32 = 0;
pub const AXIS_Y: i32 = 1;

impl BlurPass {
    pub fn new(gpu: &Arc<Gpu>) -> Result<Self> {
        Ok(Self(Pass::new(gpu, "blur", (shaders::BLUR_FRAG, shaders::BLUR_COMP), 1, AO_Z_FORMAT)?))
    }

    /// One axis: `input` to `out`.
    pub fn record(&self, rec: &mut Recorder, input: &Image, out: &Image, axis: i32, c: &PassConstants) {
        rec.prepare(&[input], &[out]);
        self.0.run_into(rec, out, &[rec.input(input.view)], &c.with_mode(axis));
    }
}
