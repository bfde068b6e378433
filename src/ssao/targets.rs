//! Every image one frame of the AO stage needs, each declared once, where its format, size
//! rule, layers, levels, usage and the frames that need it are written together: the plan
//! (`Targets<ImageDesc>`, what the memory check sums), the images made from it, the list
//! the poisoning clears and the frames' needs all follow from that one declaration. An
//! image no frame the description allows would touch (its modes, backends, normals, own
//! output) is not made at all. The depth (and any given normals) are the depth pre-pass's:
//! the renderer's, or an application's.

use std::sync::Arc;

use ash::vk;

use super::backend::{Backend, Schedule};
use super::config::{AoDesc, Normals};
use super::interleave::Interleave;
use super::mode::{Layout, Mode, Taps};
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
/// Radiance and the one-bounce light gathered from it (rgb; a unused).
pub const INDIRECT_FORMAT: vk::Format = vk::Format::R16G16B16A16_SFLOAT;
pub const JITTER_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
/// The history's texel: its AO and the frames it holds, packed (`ssao::history::HistoryTexel`).
pub const HISTORY_FORMAT: vk::Format = vk::Format::R16_UINT;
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

/// The frames a stage allows, which the declarations' needs are asked of: its
/// description, and whether the program compares two modes in one frame.
#[derive(Clone, Copy)]
pub struct Uses<'a> {
    pub desc: &'a AoDesc,
    /// A second mode's AO in the same frame (the program's diff and split views).
    pub compare: bool,
}

impl Uses<'_> {
    fn any_mode(&self, f: impl Fn(Mode) -> bool) -> bool {
        self.desc.modes.iter().any(f)
    }

    fn any_pair(&self, f: impl Fn(Mode, Backend) -> bool) -> bool {
        self.desc.modes.iter().any(|m| self.desc.backends.iter().any(|b| f(m, b)))
    }

    /// Whether a compute backend is among the allowed.
    pub fn compute(&self) -> bool {
        self.desc.backends.iter().any(|b| b.units() == crate::vk::pass::Units::Compute)
    }
}

/// Whether `mode` on `backend` is the fused deinterleaved schedule (normals with the
/// deinterleave, the blur with the re-interleave: neither full-resolution image between).
fn fused_layers(mode: Mode, backend: Backend) -> bool {
    matches!(mode.layout(), Layout::Deinterleaved(_)) && backend.schedule() == Schedule::FusedCompute
}

/// What a declaration's rules are applied to.
#[derive(Clone, Copy)]
struct Frame<'a> {
    uses: Uses<'a>,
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
/// Usage, needed by |uses| ...;`. Generates the struct (of `ImageDesc` as the plan, of
/// `Image` once made; a field None where no allowed frame needs it), its plan, the list of
/// its images, an accessor per image, the map from one to the other and the images a set
/// of frames needs.
macro_rules! targets {
    ($(#[doc = $sdoc:literal])* struct $set:ident {
        $( $(#[doc = $doc:literal])* $field:ident: $name:literal, $format:expr, ($size:ident, $layers:ident, $levels:expr), $usage:ident,
           needed by $needs:expr; )*
    }) => {
        $(#[doc = $sdoc])*
        pub struct $set<I = Image> {
            $( $(#[doc = $doc])* pub $field: Option<I>, )*
        }

        impl $set<ImageDesc> {
            fn plan(f: &Frame) -> Self {
                $set { $( $field: ($needs)(&f.uses).then(|| describe(f, $name, $format, (Size::$size, Layers::$layers, $levels), Usage::$usage)), )* }
            }
        }

        impl<I> $set<I> {
            /// Every image of the set that was made, in declaration order.
            pub fn iter(&self) -> impl Iterator<Item = &I> {
                [$( self.$field.as_ref() ),*].into_iter().flatten()
            }

            $(
                $(#[doc = $doc])*
                ///
                /// Made for every frame the stage allows that needs it: `AoStage::check_frame`
                /// refuses the others, so a frame never asks for one that was not made.
                pub fn $field(&self) -> &I {
                    match &self.$field {
                        Some(image) => image,
                        None => unreachable!(concat!("the ", $name, " image is asked for by a frame AoStage::check_frame should have refused")),
                    }
                }
            )*

            /// The images frames of `uses` read or write (some only on some backends).
            pub fn needed_by(&self, uses: &Uses) -> impl Iterator<Item = &I> {
                let needed = [$( ($needs)(uses) ),*];
                [$( self.$field.as_ref() ),*].into_iter().zip(needed).filter_map(|(image, needed)| image.filter(|_| needed))
            }

            fn map<J>(self, f: &mut impl FnMut(I) -> Result<J>) -> Result<$set<J>> {
                Ok($set { $( $field: self.$field.map(&mut *f).transpose()?, )* })
            }
        }
    };
}

targets! {
    /// The full-resolution images.
    struct FullTargets {
        /// The linear view depth, a layer per sample.
        view_z: "view z", VIEW_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |_: &Uses| true;
        /// The linear view depth of each pixel's far side (`AoDesc::far_side`), a layer per
        /// sample.
        far_z: "far-side z", VIEW_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |u: &Uses| u.desc.far_side;
        /// The mixed-resolution mode's taps: view depth at half resolution (mip level 1's size).
        half_z: "half-res z", VIEW_Z_FORMAT, (Half, One, 1), Intermediate,
            needed by |u: &Uses| u.any_mode(|m| m.taps() == Some(Taps::HalfRes));
        /// The mip mode's taps: view depth and its SAO mip chain.
        z_mips: "z mips", VIEW_Z_FORMAT, (Full, One, MIP_LEVELS), Intermediate,
            needed by |u: &Uses| u.any_mode(|m| m.taps() == Some(Taps::MipChain));
        /// The mixed-resolution mode's far side, reduced as its depth is.
        half_far_z: "half-res far-side z", VIEW_Z_FORMAT, (Half, One, 1), Intermediate,
            needed by |u: &Uses| u.desc.far_side && u.any_mode(|m| m.taps() == Some(Taps::HalfRes));
        /// The mip mode's far side, reduced as its depth is (each level from the same
        /// texels).
        far_z_mips: "far-side z mips", VIEW_Z_FORMAT, (Full, One, MIP_LEVELS), Intermediate,
            needed by |u: &Uses| u.desc.far_side && u.any_mode(|m| m.taps() == Some(Taps::MipChain));
        /// The normals the AO passes read (one sample's): reconstructed for the layer
        /// passes, or with given multisampled normals that sample's copy (given with one
        /// sample, they are read where they are; full-resolution passes reconstruct their
        /// own, and the fused deinterleaved schedule its normal layers).
        normals: "normals", NORMAL_FORMAT, (Full, One, 1), Intermediate,
            needed by |u: &Uses| match (u.desc.normals, u.desc.samples) {
                (Normals::Gbuffer, 1) => false,
                (Normals::Gbuffer, _) => true,
                (Normals::Depth, _) => u.any_pair(|m, b| matches!(m.layout(), Layout::Deinterleaved(_)) && !fused_layers(m, b)),
            };
        /// The frame's AO result (AO, z), a layer per sample.
        ao: "ao", AO_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |_: &Uses| true;
        /// The compared mode's result, in a diff or the split view.
        compared_ao: "ao (compared mode)", AO_Z_FORMAT, (Full, PerSample, 1), Intermediate, needed by |u: &Uses| u.compare;
        /// The blur's intermediate axis (the fused deinterleaved schedule blurs through
        /// shared memory instead).
        ao_tmp: "ao blur tmp", AO_Z_FORMAT, (Full, One, 1), Intermediate,
            needed by |u: &Uses| u.any_pair(|m, b| !fused_layers(m, b));
        /// The one bounce gathered beside the AO (`AoDesc::indirect`): incident radiance.
        indirect: "indirect", INDIRECT_FORMAT, (Full, One, 1), Intermediate, needed by |u: &Uses| u.desc.indirect;
    }
}

targets! {
    /// The history's images, where the stage keeps a history (`AoDesc::history`):
    /// `ssao::history::History` owns them. Each frame writes one of the pair and reads the
    /// other, reads the previous frame's linear depth from the third, then copies its own
    /// there.
    struct HistoryTargets {
        /// One of the pair.
        a: "history a", HISTORY_FORMAT, (Full, One, 1), Intermediate, needed by |_: &Uses| true;
        /// The other.
        b: "history b", HISTORY_FORMAT, (Full, One, 1), Intermediate, needed by |_: &Uses| true;
        /// The linear view depth of the last frame that kept the history (its sample 0's).
        z: "history z", VIEW_Z_FORMAT, (Full, One, 1), Intermediate, needed by |_: &Uses| true;
    }
}

impl<I> HistoryTargets<I> {
    /// Image 0 or 1 of the pair.
    pub fn get(&self, which: usize) -> &I {
        if which == 0 {
            self.a()
        } else {
            self.b()
        }
    }
}

impl HistoryTargets<ImageDesc> {
    /// The pair for `desc`, where it keeps a history; `storage`: whether compute passes
    /// write them. (`ssao::history::History` owns the images made from it.)
    pub fn for_desc(desc: &AoDesc, storage: bool) -> Option<HistoryTargets<ImageDesc>> {
        let uses = Uses { desc, compare: false };
        desc.history.then(|| HistoryTargets::plan(&Frame { uses, desc, storage, interleave: None }))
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
        z: "deinterleaved z", LAYER_Z_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate, needed by |_: &Uses| true;
        /// The far side's view depth, deinterleaved like the depth (`AoDesc::far_side`).
        far_z: "deinterleaved far-side z", LAYER_Z_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate,
            needed by |u: &Uses| u.desc.far_side;
        /// The fused compute schedule's normals, deinterleaved like the depth.
        normals: "deinterleaved normals", NORMAL_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate,
            needed by |u: &Uses| u.desc.backends.contains(Backend::FusedCompute);
        /// The layers' AO.
        ao: "deinterleaved ao", LAYER_AO_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate, needed by |_: &Uses| true;
        /// The radiance the one-bounce gather reads, deinterleaved like the depth.
        radiance: "deinterleaved radiance", INDIRECT_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate,
            needed by |u: &Uses| u.desc.indirect;
        /// The layers' one-bounce light.
        indirect: "deinterleaved indirect", INDIRECT_FORMAT, (Layer, PerInterleaveLayer, 1), Intermediate,
            needed by |u: &Uses| u.desc.indirect;
    }
}

/// Every image of a frame: `Targets<ImageDesc>` is the plan (what `memory_estimate` sums),
/// `Targets<Image>` the images made from it.
pub struct Targets<I = Image> {
    pub width: u32,
    pub height: u32,
    pub full: FullTargets<I>,
    /// One set per interleave factor an allowed mode uses, with its factor.
    pub layers: Vec<(Interleave, LayerTargets<I>)>,
    /// The stage's own output image, in the description's output format, where frames may
    /// write it (`AoDesc::owned_output`).
    output: Option<I>,
    /// Whether the blur's temporary shares the full normals' memory (`alias_blur_tmp`).
    shared_tmp: bool,
}

impl<I> Targets<I> {
    /// Every image, the output last.
    pub fn iter(&self) -> impl Iterator<Item = &I> {
        self.full.iter().chain(self.layers.iter().flat_map(|(_, l)| l.iter())).chain(&self.output)
    }

    /// The images frames of `uses` read or write (the output where they may write it).
    pub fn needed_by<'a>(&'a self, uses: &'a Uses) -> impl Iterator<Item = &'a I> {
        let layers = self.layers.iter().filter(move |(il, _)| uses.any_mode(|m| m.interleave() == Some(*il)));
        let output = self.output.as_ref().filter(|_| uses.desc.owned_output);
        self.full.needed_by(uses).chain(layers.flat_map(move |(_, l)| l.needed_by(uses))).chain(output)
    }

    /// The stage's own output, where frames may write it (`AoDesc::owned_output`).
    pub fn output(&self) -> Option<&I> {
        self.output.as_ref()
    }

    /// Result `which`: 0 the frame's mode's AO, 1 the compared mode's.
    pub fn result(&self, which: usize) -> &I {
        if which == 0 {
            self.full.ao()
        } else {
            self.full.compared_ao()
        }
    }

    fn map<J>(self, mut f: impl FnMut(I) -> Result<J>) -> Result<Targets<J>> {
        let layers = self.layers.into_iter().map(|(il, l)| Ok((il, l.map(&mut f)?))).collect::<Result<Vec<_>>>()?;
        let full = self.full.map(&mut f)?;
        Ok(Targets { width: self.width, height: self.height, full, layers, output: self.output.map(f).transpose()?, shared_tmp: self.shared_tmp })
    }
}

impl Targets<ImageDesc> {
    /// The images frames of `uses` need, with layer arrays for each interleave factor their
    /// modes use; `storage`: whether compute passes write them.
    pub fn plan(uses: Uses, storage: bool) -> Targets<ImageDesc> {
        let desc = uses.desc;
        let frame = Frame { uses, desc, storage, interleave: None };
        let layers = interleaves(desc).into_iter().map(|il| (il, LayerTargets::plan(&Frame { interleave: Some(il), ..frame }))).collect();
        let output = desc.owned_output.then(|| describe(&frame, "output", desc.output_format, (Size::Full, Layers::One, 1), Usage::Output));
        let full = FullTargets::plan(&frame);
        let shared_tmp = alias_blur_tmp(uses, &full);
        Targets { width: desc.width, height: desc.height, full, layers, output, shared_tmp }
    }

    /// Bytes the images take, before the device's alignment and padding (the blur's
    /// temporary counted once with the normals where it shares their memory).
    pub fn memory_estimate(&self) -> u64 {
        let shared = match (&self.full.normals, &self.full.ao_tmp) {
            (Some(n), Some(t)) if self.shared_tmp => n.bytes().min(t.bytes()),
            _ => 0,
        };
        self.iter().map(ImageDesc::bytes).sum::<u64>() - shared
    }
}

/// Whether the blur's temporary can live in the full normals' memory: a frame reads the
/// normals for the last time (the AO passes) before the blur first writes its temporary,
/// and writes them again before reading them, so the two are never in use at once. Not
/// where the program compares two modes in one frame or shows the normals after the AO
/// (its views read the normals last), and only where both are made, the same size.
fn alias_blur_tmp(uses: Uses, full: &FullTargets<ImageDesc>) -> bool {
    match (&full.normals, &full.ao_tmp) {
        (Some(n), Some(t)) => !uses.compare && (n.width, n.height, n.layers, n.samples) == (t.width, t.height, t.layers, t.samples),
        _ => false,
    }
}

/// Every interleave factor an allowed mode of `desc` uses, once, in order.
pub fn interleaves(desc: &AoDesc) -> Vec<Interleave> {
    let mut interleaves: Vec<Interleave> = desc.modes.iter().filter_map(Mode::interleave).collect();
    interleaves.sort();
    interleaves.dedup();
    interleaves
}

impl Targets {
    /// The images frames of `uses` need (`plan`), refused up front when they could not fit
    /// the device's memory. `also`: bytes of the other images made with them (the history's
    /// pair).
    pub fn new(gpu: &Arc<Gpu>, uses: Uses, also: u64) -> Result<Targets> {
        let mut plan = Targets::plan(uses, storage(gpu, uses));
        check_memory(gpu, uses.desc, plan.memory_estimate() + also)?;
        let pair = if plan.shared_tmp { plan.full.normals.take().zip(plan.full.ao_tmp.take()) } else { None };
        let mut targets = plan.map(|d| Image::new(gpu, d))?;
        if let Some((normals, tmp)) = pair {
            let (normals, tmp) = Image::new_aliased(gpu, normals, tmp)?;
            (targets.full.normals, targets.full.ao_tmp) = (Some(normals), Some(tmp));
        }
        Ok(targets)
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

/// Whether the images are written as storage images: where compute backends are allowed
/// and the device can write the formats so.
pub fn storage(gpu: &Gpu, uses: Uses) -> bool {
    gpu.storage_unsupported.is_none() && uses.compute()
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
