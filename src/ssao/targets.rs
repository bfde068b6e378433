//! Every image one frame of the AO stage needs, sized for W x H (full resolution) and, per
//! interleave factor the modes use, for that factor's layers. The depth (and any given
//! normals) are the depth pre-pass's: the renderer's, or an application's.

use std::sync::Arc;

use ash::vk;

use super::interleave::Interleave;
use super::stage::StageOptions;
use crate::error::{Error, Result};
use crate::vk::{Gpu, Image, ImageDesc};

pub const VIEW_Z_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
pub const NORMAL_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const LAYER_Z_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
pub const LAYER_AO_FORMAT: vk::Format = vk::Format::R16_SFLOAT;
/// AO and its view depth side by side: what the blur reads.
pub const AO_Z_FORMAT: vk::Format = vk::Format::R16G16_SFLOAT;
pub const OUTPUT_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const JITTER_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
/// Levels of the depth mip chain: SAO's MAX_MIP_LEVEL of 5, fewer where the image is small.
pub const MIP_LEVELS: u32 = 6;

/// The layer arrays of one interleave factor.
pub struct LayerTargets<I = Image> {
    pub interleave: Interleave,
    /// View depth, deinterleaved.
    pub z: I,
    /// The fused compute schedule's normals, deinterleaved like the depth.
    pub normals: I,
    pub ao: I,
}

/// Every image of a frame: `Targets<ImageDesc>` is the plan (what `memory_estimate` sums),
/// `Targets<Image>` the images made from it.
pub struct Targets<I = Image> {
    pub width: u32,
    pub height: u32,
    pub view_z: I,
    /// The mixed-resolution mode's taps: view depth at half resolution (mip level 1's size).
    pub half_z: I,
    /// The mip mode's taps: view depth and its SAO mip chain.
    pub z_mips: I,
    /// The normals the AO passes read (one sample's): reconstructed, or with given
    /// multisampled normals that sample's copy.
    pub normals: I,
    /// One set per interleave factor, in `Interleave::all()` order.
    pub layers: Vec<LayerTargets<I>>,
    /// AO results: `ao[0]` is the frame's result, `ao[1]` the compared mode's in a diff.
    pub ao: [I; 2],
    pub ao_tmp: I,
    pub output: I,
}

impl Targets<ImageDesc> {
    /// The images for `width` x `height` with layer arrays for each of `interleaves`;
    /// `storage`: whether compute passes write them. With `options.samples` > 1 the linear
    /// depth and the AO results have a layer per sample (arrays even with one, which the
    /// composite resolves).
    pub fn plan((width, height): (u32, u32), interleaves: &[Interleave], storage: bool, options: &StageOptions) -> Targets<ImageDesc> {
        use vk::ImageUsageFlags as U;
        let storage = if storage { U::STORAGE } else { U::empty() };
        let color = U::COLOR_ATTACHMENT | U::SAMPLED | U::TRANSFER_SRC | U::TRANSFER_DST | storage;
        let full = |name: &str, format| ImageDesc::new(name, format, width, height, color);
        let per_sample = |name: &str, format| full(name, format).array(options.samples);
        // Only the renderer's own RGBA8 output is written by compute passes.
        let output_usage = if options.owned_output_format == OUTPUT_FORMAT { color } else { color & !U::STORAGE };
        let layers = interleaves
            .iter()
            .map(|&il| {
                let (lw, lh) = il.layer_size(width, height);
                let array = |name: &str, format| ImageDesc::new(&format!("{name} {il}"), format, lw, lh, color).layers(il.layers());
                LayerTargets {
                    interleave: il,
                    z: array("deinterleaved z", LAYER_Z_FORMAT),
                    normals: array("deinterleaved normals", NORMAL_FORMAT),
                    ao: array("deinterleaved ao", LAYER_AO_FORMAT),
                }
            })
            .collect();
        Targets {
            width,
            height,
            view_z: per_sample("view z", VIEW_Z_FORMAT),
            half_z: ImageDesc::new("half-res z", VIEW_Z_FORMAT, (width / 2).max(1), (height / 2).max(1), color),
            z_mips: full("z mips", VIEW_Z_FORMAT).levels(MIP_LEVELS),
            normals: full("normals", NORMAL_FORMAT),
            layers,
            ao: [per_sample("ao", AO_Z_FORMAT), per_sample("ao (compared mode)", AO_Z_FORMAT)],
            ao_tmp: full("ao blur tmp", AO_Z_FORMAT),
            output: ImageDesc::new("output", options.owned_output_format, width, height, output_usage),
        }
    }

    /// Bytes the images take, before the device's alignment and padding.
    pub fn memory_estimate(&self) -> u64 {
        self.all().map(ImageDesc::bytes).sum()
    }
}

impl<I> Targets<I> {
    fn all(&self) -> impl Iterator<Item = &I> {
        [&self.view_z, &self.half_z, &self.z_mips, &self.normals, &self.ao[0], &self.ao[1], &self.ao_tmp, &self.output]
            .into_iter()
            .chain(self.layers.iter().flat_map(|l| [&l.z, &l.normals, &l.ao]))
    }

    fn map<J>(self, mut f: impl FnMut(I) -> Result<J>) -> Result<Targets<J>> {
        let layers = self
            .layers
            .into_iter()
            .map(|l| Ok(LayerTargets { interleave: l.interleave, z: f(l.z)?, normals: f(l.normals)?, ao: f(l.ao)? }))
            .collect::<Result<Vec<_>>>()?;
        let [a0, a1] = self.ao;
        Ok(Targets {
            width: self.width,
            height: self.height,
            view_z: f(self.view_z)?,
            half_z: f(self.half_z)?,
            z_mips: f(self.z_mips)?,
            normals: f(self.normals)?,
            layers,
            ao: [f(a0)?, f(a1)?],
            ao_tmp: f(self.ao_tmp)?,
            output: f(self.output)?,
        })
    }
}

impl Targets {
    /// The images for `width` x `height` with layer arrays for each of `interleaves`,
    /// refused up front when they (and `options.reserved_bytes`) could not fit the device's
    /// memory.
    pub fn new(gpu: &Arc<Gpu>, (width, height): (u32, u32), interleaves: &[Interleave], options: &StageOptions) -> Result<Targets> {
        check_size(gpu, width, height)?;
        let plan = Targets::plan((width, height), interleaves, gpu.storage_unsupported.is_none(), options);
        let (needed, available) = (plan.memory_estimate() + options.reserved_bytes, gpu.device_local_bytes());
        if needed > available {
            let gib = |b: u64| b as f64 / f64::from(1u32 << 30);
            return Err(Error::InvalidSize {
                width,
                height,
                reason: format!(
                    "its images need about {:.1} GiB of GPU memory, and the device {:?} has {:.1} GiB",
                    gib(needed),
                    gpu.choice.name,
                    gib(available)
                ),
            });
        }
        plan.map(|desc| Image::new(gpu, desc))
    }

    /// The layer arrays of `interleave`.
    pub fn layers(&self, interleave: Interleave) -> Result<&LayerTargets> {
        self.layers
            .iter()
            .find(|l| l.interleave == interleave)
            .ok_or_else(|| Error::Internal(format!("no {interleave} layer targets were made for this renderer")))
    }

    /// Every colour image a pass writes, for poisoning.
    pub fn color_images(&self) -> Vec<&Image> {
        let mut images = vec![&self.view_z, &self.half_z, &self.z_mips, &self.normals];
        for l in &self.layers {
            images.extend([&l.z, &l.normals, &l.ao]);
        }
        images.extend([&self.ao[0], &self.ao[1], &self.ao_tmp, &self.output]);
        images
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
