//! The full-resolution modes: AO in one pass, jitter per pixel from the 4x4 table; where the
//! taps come from and in which order each pixel visits its directions is the mode's
//! layout, fixed per pipeline by specialisation constants, as is its estimator. The normals
//! are reconstructed inline, or read from the G-buffer (a program of its own, one binding
//! more).

use super::Builder;
use crate::error::Result;
use crate::shaders::{ao_full, ao_full_gbuffer};
use crate::ssao::config::Normals;
use crate::ssao::estimator::Estimator;
use crate::ssao::interface::{far_side_constant, PassConstants};
use crate::ssao::mode::Layout;
use crate::ssao::targets::AO_Z_FORMAT;
use crate::vk::pass::{TwinPass, Units};
use crate::vk::record::Recorder;
use crate::vk::shader::{Output, Read};
use crate::vk::Image;

enum Program {
    Reconstructed(TwinPass<ao_full::Program>),
    Gbuffer(TwinPass<ao_full_gbuffer::Program>),
}

pub struct AoFullPass {
    pub layout: Layout,
    pub estimator: Estimator,
    pass: Program,
}

/// What a full-resolution AO pass reads: the linear depth (centre and normal), the jitter
/// table as a texture, the image its taps come from (the linear depth again, the
/// half-resolution depth or the mip chain), the far side's linear depth (the linear depth
/// again where the stage has none: unread), and the G-buffer normals where it uses them.
pub struct FullResInputs<'a> {
    pub view_z: Read<'a>,
    pub jitter: &'a Image,
    pub taps: Read<'a>,
    pub far_z: Read<'a>,
    pub normals: Read<'a>,
}

impl AoFullPass {
    /// `layout`: a full-resolution layout; `far_side`: whether it reads the far side.
    pub fn new(b: &Builder, (layout, estimator): (Layout, Estimator), (normals, far_side): (Normals, bool)) -> Result<Self> {
        let mut constants = layout.constants();
        constants.extend([estimator.constant(), far_side_constant(far_side)]);
        let pass = match normals {
            Normals::Depth => Program::Reconstructed(b.twin(AO_Z_FORMAT, &constants)?),
            Normals::Gbuffer => Program::Gbuffer(b.twin(AO_Z_FORMAT, &constants)?),
        };
        Ok(AoFullPass { layout, estimator, pass })
    }

    pub fn record(&self, rec: &mut Recorder, units: Units, i: &FullResInputs, out: Output, c: &PassConstants) {
        let push = bytemuck::bytes_of(c);
        let (view_z_tex, jitter_tex, tap_z_tex, far_z_tex) = (i.view_z, i.jitter.sampled(), i.taps, i.far_z);
        match &self.pass {
            Program::Reconstructed(p) => p.run(rec, units, ao_full::Inputs { view_z_tex, jitter_tex, tap_z_tex, far_z_tex }, out, push),
            Program::Gbuffer(p) => {
                let inputs = ao_full_gbuffer::Inputs { view_z_tex, jitter_tex, tap_z_tex, far_z_tex, normals_tex: i.normals };
                p.run(rec, units, inputs, out, push);
            }
        }
    }
}
