//! The full-resolution modes: AO in one pass, jitter per pixel from the 4x4 table; where the
//! taps come from and in which order each pixel visits its directions is the mode's
//! layout, fixed per pipeline by specialisation constants.

use super::Builder;
use crate::error::Result;
use crate::shaders::ao_full;
use crate::ssao::params::{Layout, PassConstants};
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::Image;

pub struct AoFullPass {
    pub layout: Layout,
    pass: TwinPass<ao_full::Program>,
}

/// What a full-resolution AO pass reads: the linear depth (centre and normal), the jitter
/// table as a texture, and the image its taps come from (the linear depth again, the
/// half-resolution depth or the mip chain).
pub struct FullResInputs<'a> {
    pub view_z: &'a Image,
    pub jitter: &'a Image,
    pub taps: &'a Image,
}

impl AoFullPass {
    /// `layout`: a full-resolution layout.
    pub fn new(b: &Builder, layout: Layout) -> Result<Self> {
        Ok(AoFullPass { layout, pass: b.twin(AO_Z_FORMAT, &layout.constants())? })
    }

    pub fn record(&self, rec: &mut Recorder, units: Units, i: &FullResInputs, out: &Image, c: &PassConstants) {
        let inputs = ao_full::Inputs { view_z_tex: i.view_z.sampled(), jitter_tex: i.jitter.sampled(), tap_z_tex: i.taps.sampled() };
        self.pass.run(rec, units, inputs, out.output(), bytemuck::bytes_of(c));
    }
}
