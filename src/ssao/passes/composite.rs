//! The last pass: power, then AO only, AO times shading, or the two modes' difference,
//! into the output image (offscreen, or a swapchain image, which is always drawn by the
//! raster pass: swapchain images are not storage images here).

use std::sync::Arc;

use ash::vk;

use super::{Pass, Recorder};
use crate::error::Result;
use crate::ssao::params::{Backend, PassConstants, Show};
use crate::vk::{shaders, Gpu, Image};

pub struct CompositePass(Pass);

impl CompositePass {
    pub fn new(gpu: &Arc<Gpu>, output_format: vk::Format) -> Result<Self> {
        Ok(Self(Pass::new(gpu, "composite", (shaders::COMPOSITE_FRAG, shaders::COMPOSITE_COMP), 3, output_format)?))
    }

    /// `ao_b` (the other mode's result) is read only for `Show::Diff`.
    pub fn record(
        &self,
        rec: &mut Recorder,
        (ao_a, ao_b): (&Image, Option<&Image>),
        view_z: &Image,
        out: &Image,
        show: Show,
        c: &PassConstants,
    ) {
        let backend = rec.backend;
        if !out.desc.usage.contains(vk::ImageUsageFlags::STORAGE) {
            rec.backend = Backend::Raster;
        }
        let b = ao_b.unwrap_or(ao_a);
        rec.prepare(&[ao_a, b, view_z], &[out]);
        let inputs = [rec.input(ao_a.view), rec.input(b.view), rec.input(view_z.view)];
        self.0.run_into(rec, out, &inputs, &c.with_mode(show.shader_mode()));
        rec.backend = backend;
    }
}
