//! Every image one frame of the AO stage needs, each declared once, where its format, size
//! rule, layers, levels, usage and the modes that need it are written together: the plan
//! (`Targets<ImageDesc>`, what the memory check sums), the images made from it, the list
//! the poisoning clears and the modes' needs all follow from that one declaration. The
//! depth (and any given normals) are the depth pre-pass's: the renderer's, or an
//! application's.

use std::sync::Arc;

use ash::vk;

use super::config::AoDesc;
use super::interleave::Interleave;
use super::mode::{Mode, Taps};
use crate::error::{Error, Result};
use crate::vk::{Gpu, Image, ImageDesc};

pub const VIEW_Z_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
pub const NORMAL_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const LAYER_Z_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
pub const LAYER_AO_FORMAT: vk::Format = vk::Format::R16_SFLOAT;
/// AO and its view depth side by side: what the blur reads.
pub const AO_Z_FORMAT: vk::Format = vk::Format::R16G16_SFLOAT;
/// The project's own renderer's output (a PNG's pixels), and the one output format the
/// compute passes write as a storage image.
pub const OUTPUT_FORMAT: vk::Format = vk::Format::R8G8B8A8_UNORM;
pub const JITTER_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
/// The history's (AO, view depth, frames accumulated, the normal's code).
pub const HISTORY_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
/// Levels of the depth mip chain: SAO's MAX_MIP_LEVEL of 5, fewer where the image is small.
pub const MIP_LEVELS: u32 = 6;

/// How an image's size follows the frame's.
#[derive(Clone, Copy)]
enum Size {
    Full,
    /// Mip level 1's size.
    Half,
    /// The interleave's layer size.
    Layer,
}

/// How many array layers an image has.
#[derive(Clone, Copy)]
enum Layers {
    One,
    /// One per MSAA sample (an array even with one, which the composite resolves).
    PerSample,
    /// One per layer of the interleave.
    PerInterleaveLayer,
}

/// What the stage does with an image.
#[derive(Clone, Copy)]
enum Usage {
    /// Written by a pass (as an attachment or, on the compute units, a storage image),
    /// sampled by another, cleared to poison, copied for readback.
    Intermediate,
    /// The stage's own output: an intermediate, but a storage image only in the format the
    /// compute passes write.
    Output,
}

/// What a declaration's rules are applied to.
struct Frame<'a> {
    desc: &'a AoDesc,
    /// Whether compute passes run here (and write storage images).
    storage: bool,
    /// The interleave of a layer set.
    interleave: Option<Interleave>,
}

fn describe(f: &Frame, name: &str, format: vk::Format, (size, layers, levels): (Size, Layers, u32), usage: Usage) -> ImageDesc {
    use vk::ImageUsageFlags as U;
    let (w, h) = (f.desc.width, f.desc.height);
    let (width, height) = match (size, f.interleave) {
        (Size::Full, _) | (Size::Layer, None) => (w, h),
        (Size::Half, _) => ((w / 2).max(1), (h / 2).max(1)),
        (Size::Layer, Some(il)) => il.layer_size(w, h),
    };
    let storage = match usage {
        Usage::Intermediate => f.storage,
        Usage::Output => f.storage && format == OUTPUT_FORMAT,
    };
    let usage = U::COLOR_ATTACHMENT | U::SAMPLED | U::TRANSFER_SRC | U::TRANSFER_DST | if storage { U::STORAGE } else { U::empty() };
    let name = match f.interleave {
        Some(il) => format!("{name} {il}"),
        None => name.to_string(),
    };
    let d = ImageDesc::new(&name, format, width, height, usage);
    match layers {
        Layers::One => d,
        Layers::PerSample => d.array(f.desc.samples),
        Layers::PerInterleaveLayer => d.layers(f.interleave.map_or(1, Interleave::layers)),
    }
    .levels(levels)
}

/// A set of images, one field each: `$field: "name", FORMAT, (Size, Layers, levels),
/// Usage, needed by |mode| ...;`. Generates the struct (of `ImageDesc` as the plan, of
/// `Image` once made), its plan, the list of its images, the map from one to the other
/// and the images a mode needs.
macro_rules! targets {
    ($(#[doc = $sdoc:literal])* struct $set:ident {
        $( $(#[doc = $doc:literal])* $field:ident: $name:literal, $format:expr, ($size:ident, $layers:ident, $levels:expr), $usage:ident,
           needed by $needs:expr; )*
    }) => {
        $(#[doc = $sdoc])*
        pub struct $set<I = Image> {
            $( $(#[doc = $doc])* pub $field: I, )*
        }

        impl $set<ImageDesc> {
            fn plan(f: &Frame) -> Self {
                $set { $( $field: describe(f, $name, $format, (Size::$size, Layers::$layers, $levels), Usage::$usage), )* }
            }
        }

        impl<I> $set<I> {
            /// Every image of the set, in declaration order.
            pub fn iter(&self) -> impl Iterator<Item = &I> {
                [$( &self.$field ),*].into_iter()
            }

            /// The images a frame of `mode` reads or writes (some only on some backends).
            pub fn needed_by(&self, mode: Mode) -> impl Iterator<Item = &I> {
                let needed = [$( ($needs)(mode) ),*];
                self.iter().zip(needed).filter(|&(_, needed)| needed).map(|(image, _)| image)
            }

            fn map<J>(self, f: &mut impl FnMut(I) -> Result<J>) -> Result<$set<J>> {
                Ok($set { $( $field: f(self.$field)?, )* })
            }
        }
    };
}

targets! {
    /// The full-resolution images.
    struct FullTargets {
        /// The linear view depth, a layer per sample.
        view_z: "view z", VIEW_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |_| true;
        /// The mixed-resolution mode's taps: view depth at half resolution (mip level 1's size).
        half_z: "half-res z", VIEW_Z_FORMAT, (Half, One, 1), Intermediate, needed by |m: Mode| m.taps() == Some(Taps::HalfRes);
        /// The mip mode's taps: view depth and its SAO mip chain.
        z_mips: "z mips", VIEW_Z_FORMAT, (Full, One, MIP_LEVELS), Intermediate, needed by |m: Mode| m.taps() == Some(Taps::MipChain);
        /// The normals the AO passes read (one sample's): reconstructed, or with given
        /// multisampled normals that sample's copy (the fused compute schedule writes normal
        /// layers instead).
        normals: "normals", NORMAL_FORMAT, (Full, One, 1), Intermediate, needed by |_| true;
        /// The frame's AO result (AO, z), a layer per sample.
        ao: "ao", AO_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |_| true;
        /// The compared mode's result, in a diff or the split view.
        compared_ao: "ao (compared mode)", AO_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |_| true;
        /// The blur's intermediate axis.
        ao_tmp: "ao blur tmp", AO_Z_FORMAT, (Full, One, 1), Intermediate, needed by |_| true;
    }
}

targets! {
    /// The history's two images, each frame writing one and reading the other, where the
    /// stage keeps a history (`AoDesc::history`); `ssao::history::History` owns them.
    struct HistoryTargets {
        /// One of the pair.
        a: "history a", HISTORY_FORMAT, (Full, One, 1), Intermediate, needed by |_| true;
        /// The other.
        b: "history b", HISTORY_FORMAT, (Full, One, 1), Intermediate, needed by |_| true;
    }
}

impl<I> HistoryTargets<I> {
    /// Image 0 or 1 of the pair.
    pub fn get(&self, which: usize) -> &I {
        if which == 0 {
            &self.a
        } else {
            &self.b
        }
    }
}

impl HistoryTargets<ImageDesc> {
    /// The pair for `desc`, where it keeps a history; `storage`: whether compute passes
    /// write them. (`ssao::history::History` owns the images made from it.)
    pub fn for_desc(desc: &AoDesc, storage: bool) -> Option<HistoryTargets<ImageDesc>> {
        desc.history.then(|| HistoryTargets::plan(&Frame { desc, storage, interleave: None }))
    }

    /// The images.
    pub fn make(self, gpu: &Arc<Gpu>) -> Result<HistoryTargets> {
        self.map(&mut |d| Image::new(gpu, d))
    }

    /// Bytes the pair takes, before the device's alignment and padding.
    pub fn bytes(&self) -> u64 {
        self.iter().map(ImageDesc::bytes).sum()
    }
}

targets! {
    /// The layer arrays of one interleave factor.
    struct LayerTargets {
        /// View depth, deinterleaved.
        z: "deinterleaved z", LAYER_Z_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate, needed by |_| true;
        /// The fused compute schedule's normals, deinterleaved like the depth.
        normals: "deinterleaved normals", NORMAL_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate, needed by |_| true;
        /// The layers' AO.
        ao: "deinterleaved ao", LAYER_AO_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate, needed by |_| true;
    }
}

/// Every image of a frame: `Targets<ImageDesc>` is the plan (what `memory_estimate` sums),
/// `Targets<Image>` the images made from it.
pub struct Targets<I = Image> {
    pub width: u32,
    pub height: u32,
    pub full: FullTargets<I>,
    /// One set per interleave factor a mode uses, with its factor.
    pub layers: Vec<(Interleave, LayerTargets<I>)>,
    /// The stage's own output image, in the description's output format.
    pub output: I,
}

impl<I> Targets<I> {
    /// Every image, the output last.
    pub fn iter(&self) -> impl Iterator<Item = &I> {
        self.full.iter().chain(self.layers.iter().flat_map(|(_, l)| l.iter())).chain([&self.output])
    }

    /// The images a frame of `mode` reads or writes, the output among them.
    pub fn needed_by(&self, mode: Mode) -> impl Iterator<Item = &I> {
        let layers = self.layers.iter().filter(move |(il, _)| mode.interleave() == Some(*il));
        self.full.needed_by(mode).chain(layers.flat_map(move |(_, l)| l.needed_by(mode))).chain([&self.output])
    }

    /// Result `which`: 0 the frame's mode's AO, 1 the compared mode's.
    pub fn result(&self, which: usize) -> &I {
        if which == 0 {
            &self.full.ao
        } else {
            &self.full.compared_ao
        }
    }

    fn map<J>(self, mut f: impl FnMut(I) -> Result<J>) -> Result<Targets<J>> {
        let layers = self.layers.into_iter().map(|(il, l)| Ok((il, l.map(&mut f)?))).collect::<Result<Vec<_>>>()?;
        let full = self.full.map(&mut f)?;
        Ok(Targets { width: self.width, height: self.height, full, layers, output: f(self.output)? })
    }
}

impl Targets<ImageDesc> {
    /// The images for `desc` with layer arrays for each of `interleaves`; `storage`:
    /// whether compute passes write them.
    pub fn plan(desc: &AoDesc, interleaves: &[Interleave], storage: bool) -> Targets<ImageDesc> {
        let frame = Frame { desc, storage, interleave: None };
        let layers = interleaves.iter().map(|&il| (il, LayerTargets::plan(&Frame { desc, storage, interleave: Some(il) }))).collect();
        let output = describe(&frame, "output", desc.output_format, (Size::Full, Layers::One, 1), Usage::Output);
        Targets { width: desc.width, height: desc.height, full: FullTargets::plan(&frame), layers, output }
    }

    /// Bytes the images take, before the device's alignment and padding.
    pub fn memory_estimate(&self) -> u64 {
        self.iter().map(ImageDesc::bytes).sum()
    }
}

impl Targets {
    /// The images for `desc` with layer arrays for each of `interleaves`, refused up front
    /// when they could not fit the device's memory.
    /// `also`: bytes of the other images made with them (the history's pair).
    pub fn new(gpu: &Arc<Gpu>, desc: &AoDesc, interleaves: &[Interleave], also: u64) -> Result<Targets> {
        let plan = Targets::plan(desc, interleaves, gpu.storage_unsupported.is_none());
        check_memory(gpu, desc, plan.memory_estimate() + also)?;
        plan.map(|d| Image::new(gpu, d))
    }

    /// The layer arrays of `interleave`.
    pub fn layers(&self, interleave: Interleave) -> Result<&LayerTargets> {
        self.layers
            .iter()
            .find(|(il, _)| *il == interleave)
            .map(|(_, l)| l)
            .ok_or_else(|| Error::Internal(format!("no {interleave} layer targets were made for this stage")))
    }
}

/// Refuses a size the device cannot make images of.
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

/// Refuses images of `bytes` for a frame of `desc` that could not fit the device's memory,
/// before any is made.
pub fn check_memory(gpu: &Gpu, desc: &AoDesc, bytes: u64) -> Result<()> {
    check_size(gpu, desc.width, desc.height)?;
    let available = gpu.device_local_bytes();
    if bytes <= available {
        return Ok(());
    }
    let gib = |b: u64| b as f64 / f64::from(1u32 << 30);
    Err(Error::InvalidSize {
        width: desc.width,
        height: desc.height,
        reason: format!(
            "its images need about {:.1} GiB of GPU memory, and the device {:?} has {:.1} GiB",
            gib(bytes),
            gpu.choice.name,
            gib(available)
        ),
    })
}
