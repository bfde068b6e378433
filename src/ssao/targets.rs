//! Every image one frame needs, sized for W x H (full) and ceil(W/4) x ceil(H/4) (quarter).

use std::sync::Arc;

use ash::vk;

use super::params::{Backend, Mode};
use crate::error::{Error, Result};
use crate::vk::{Gpu, Image, ImageDesc};

pub const VIEW_Z_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
pub const NORMAL_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const LAYER_Z_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
pub const LAYER_AO_FORMAT: vk::Format = vk::Format::R16_SFLOAT;
/// AO and its view depth side by side: what the blur reads.
pub const AO_Z_FORMAT: vk::Format = vk::Format::R16G16_SFLOAT;
pub const OUTPUT_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const LAYERS: u32 = 16;

pub struct Targets {
    pub width: u32,
    pub height: u32,
    pub depth: Image,
    pub view_z: Image,
    pub normals: Image,
    pub layer_z: Image,
    /// The compute default's normals, deinterleaved like the depth.
    pub layer_normals: Image,
    pub layer_ao: Image,
    /// AO results: `ao[0]` is the frame's result, `ao[1]` the other mode's in a diff.
    pub ao: [Image; 2],
    pub ao_tmp: Image,
    pub output: Image,
}

impl Targets {
    pub fn new(gpu: &Arc<Gpu>, width: u32, height: u32) -> Result<Targets> {
        check_size(gpu, width, height)?;
        use vk::ImageUsageFlags as U;
        let storage = if gpu.compute_unsupported.is_none() { U::STORAGE } else { U::empty() };
        let color = U::COLOR_ATTACHMENT | U::SAMPLED | U::TRANSFER_SRC | U::TRANSFER_DST | storage;
        let (qw, qh) = (width.div_ceil(4), height.div_ceil(4));
        let full = |name: &str, format| Image::new(gpu, ImageDesc::new(name, format, width, height, color));
        Ok(Targets {
            width,
            height,
            depth: Image::new(
                gpu,
                ImageDesc::new("depth", vk::Format::D32_SFLOAT, width, height, U::DEPTH_STENCIL_ATTACHMENT | U::SAMPLED | U::TRANSFER_SRC),
            )?,
            view_z: full("view z", VIEW_Z_FORMAT)?,
            normals: full("normals", NORMAL_FORMAT)?,
            layer_z: Image::new(gpu, ImageDesc::new("deinterleaved z", LAYER_Z_FORMAT, qw, qh, color).layers(LAYERS))?,
            layer_normals: Image::new(gpu, ImageDesc::new("deinterleaved normals", NORMAL_FORMAT, qw, qh, color).layers(LAYERS))?,
            layer_ao: Image::new(gpu, ImageDesc::new("deinterleaved ao", LAYER_AO_FORMAT, qw, qh, color).layers(LAYERS))?,
            ao: [full("ao", AO_Z_FORMAT)?, full("ao (other mode)", AO_Z_FORMAT)?],
            ao_tmp: full("ao blur tmp", AO_Z_FORMAT)?,
            output: Image::new(gpu, ImageDesc::new("output", OUTPUT_FORMAT, width, height, color))?,
        })
    }

    /// Bytes of GPU memory the images a mode uses on a backend take (the diff image aside).
    pub fn memory_for(&self, mode: Mode, backend: Backend) -> u64 {
        let mut used = vec![&self.depth, &self.view_z, &self.ao[0], &self.ao_tmp, &self.output];
        if mode == Mode::Deinterleaved {
            let normals = if backend == Backend::Compute { &self.layer_normals } else { &self.normals };
            used.extend([normals, &self.layer_z, &self.layer_ao]);
        }
        used.iter().map(|i| i.memory_size()).sum()
    }

    /// Every colour image a pass writes, for poisoning.
    pub fn color_images(&self) -> [&Image; 9] {
        [
            &self.view_z,
            &self.normals,
            &self.layer_z,
            &self.layer_normals,
            &self.layer_ao,
            &self.ao[0],
            &self.ao[1],
            &self.ao_tmp,
            &self.output,
        ]
    }
}

pub fn check_size(gpu: &Gpu, width: u32, height: u32) -> Result<()> {
    let max = gpu.max_image_size();
    if width == 0 || height == 0 {
        return Err(Error::InvalidSize { width, height, reason: "width and height must be at least 1".into() });
    }
    if width > max || height > max {
        return Err(Error::InvalidSize { width, height, reason: format!("the device {:?} allows at most {max}x{max}", gpu.choice.name) });
    }
    Ok(())
}
