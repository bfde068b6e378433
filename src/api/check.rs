//! What `record` checks of the images an application gives it, against the context's
//! description, before it records a single command. Vulkan cannot be asked how an image
//! was made, so each image comes with its [`ImageInfo`]; a check here stands in for a
//! validation message (or worse) on the GPU.

use ash::vk;

use super::{AoInputs, AoOutput, ImageState, InputImage};
use crate::error::{Error, Result};
use crate::ssao::{AoDesc, Normals};

/// How one of your images was made and how its view shows it: what the context checks the
/// image against. [`ImageInfo::new`] takes it from the create infos you made both with.
#[derive(Clone, Copy, Debug)]
pub struct ImageInfo {
    /// The image's format.
    pub format: vk::Format,
    /// Its width (of mip level 0).
    pub width: u32,
    /// Its height (of mip level 0).
    pub height: u32,
    /// Its sample count.
    pub samples: vk::SampleCountFlags,
    /// The usages it was made with.
    pub usage: vk::ImageUsageFlags,
    /// Its mip levels.
    pub mip_levels: u32,
    /// Its array layers.
    pub array_layers: u32,
    /// The view's type.
    pub view_type: vk::ImageViewType,
    /// The view's format.
    pub view_format: vk::Format,
    /// The aspects, levels and layers the view shows (`vk::REMAINING_*` allowed).
    pub range: vk::ImageSubresourceRange,
}

impl ImageInfo {
    /// The description of an image made with `image` and viewed with `view`.
    pub fn new(image: &vk::ImageCreateInfo, view: &vk::ImageViewCreateInfo) -> ImageInfo {
        ImageInfo {
            format: image.format,
            width: image.extent.width,
            height: image.extent.height,
            samples: image.samples,
            usage: image.usage,
            mip_levels: image.mip_levels,
            array_layers: image.array_layers,
            view_type: view.view_type,
            view_format: view.format,
            range: view.subresource_range,
        }
    }

    /// The description of an image this crate made (`vk::Image`) and its view of all of it.
    #[cfg(feature = "app")]
    #[doc(hidden)]
    pub fn of(image: &crate::vk::Image) -> ImageInfo {
        let d = &image.desc;
        ImageInfo {
            format: d.format,
            width: d.width,
            height: d.height,
            samples: d.samples,
            usage: d.usage,
            mip_levels: d.levels,
            array_layers: d.layers,
            view_type: if d.arrayed() { vk::ImageViewType::TYPE_2D_ARRAY } else { vk::ImageViewType::TYPE_2D },
            view_format: d.format,
            range: image.range(&image.whole()),
        }
    }

    /// The view's level count, `REMAINING_MIP_LEVELS` resolved.
    fn level_count(&self) -> u32 {
        match self.range.level_count {
            vk::REMAINING_MIP_LEVELS => self.mip_levels.saturating_sub(self.range.base_mip_level),
            n => n,
        }
    }

    /// The view's layer count, `REMAINING_ARRAY_LAYERS` resolved.
    fn layer_count(&self) -> u32 {
        match self.range.layer_count {
            vk::REMAINING_ARRAY_LAYERS => self.array_layers.saturating_sub(self.range.base_array_layer),
            n => n,
        }
    }
}

/// What the context needs of one image.
struct Needs {
    image: &'static str,
    format: vk::Format,
    size: (u32, u32),
    samples: u32,
    usage: vk::ImageUsageFlags,
    aspect: vk::ImageAspectFlags,
    /// The states it may arrive in.
    states: &'static [ImageState],
}

/// Refuses, before anything is recorded, images that do not match the context's
/// description `d`: missing or unexpected normals or motion vectors, an output that is an
/// input's image (or an input another's), and each image against what its role needs.
pub fn frame_images(d: &AoDesc, inputs: &AoInputs, output: &AoOutput) -> Result<()> {
    let depth = inputs.depth.image;
    if let Some(n) = inputs.normals.filter(|n| n.image == depth && depth != vk::Image::null()) {
        return Err(invalid("normals", "image handle", "an image other than the depth's", format!("the depth's own, {:?}", n.image)));
    }
    // Each input against those before it, then the output against them all.
    let named = [
        Some(("depth", depth)),
        inputs.normals.map(|n| ("normals", n.image)),
        inputs.velocity.map(|v| ("velocity", v.image)),
        inputs.far_depth.map(|f| ("far_depth", f.image)),
        inputs.radiance.map(|r| ("radiance", r.image)),
    ];
    let shared = |before: &[Option<(&'static str, vk::Image)>], image: vk::Image| {
        before.iter().flatten().copied().find(|&(_, i)| i == image && i != vk::Image::null())
    };
    for (k, entry) in named.iter().enumerate().skip(2) {
        let Some((name, image)) = *entry else { continue };
        if let Some((other, _)) = shared(&named[..k], image) {
            return Err(invalid(name, "image handle", "an image no other input is", format!("the {other} image, {image:?}")));
        }
    }
    if let AoOutput::External(out) = output {
        if let Some((name, image)) = shared(&named, out.image) {
            return Err(invalid("output", "image handle", "an image no input is", format!("the {name} image, {image:?}")));
        }
    }
    let wanted = d.normals == Normals::Gbuffer;
    if inputs.normals.is_some() != wanted {
        let (expected, given) = if wanted {
            ("normals (it was made for Normals::Gbuffer)", "none given")
        } else {
            ("none (it was made for Normals::Depth)", "given")
        };
        return Err(invalid("normals", "presence", expected, given));
    }
    if inputs.velocity.is_some() != d.velocity.is_some() {
        let (expected, given) = if d.velocity.is_some() {
            ("motion vectors (it was made with AoDesc::velocity)", "none given")
        } else {
            ("none (it was made without AoDesc::velocity)", "given")
        };
        return Err(invalid("velocity", "presence", expected, given));
    }
    if inputs.far_depth.is_some() != d.far_side {
        let (expected, given) = if d.far_side {
            ("a far-side depth (it was made with AoDesc::far_side)", "none given")
        } else {
            ("none (it was made without AoDesc::far_side)", "given")
        };
        return Err(invalid("far_depth", "presence", expected, given));
    }
    if inputs.radiance.is_some() && !d.indirect {
        return Err(invalid("radiance", "presence", "none (it was made without AoDesc::indirect)", "given"));
    }
    let linear = d.depth.format.is_linear();
    let depth_needs = |image| Needs {
        image,
        format: d.depth.format.vk(),
        size: (d.width, d.height),
        samples: d.samples,
        usage: vk::ImageUsageFlags::SAMPLED,
        aspect: if linear { vk::ImageAspectFlags::COLOR } else { vk::ImageAspectFlags::DEPTH },
        states: if linear { &READ_COLOUR } else { &READ_DEPTH },
    };
    check(&inputs.depth, &depth_needs("depth"))?;
    if let Some(far) = &inputs.far_depth {
        check(far, &depth_needs("far_depth"))?;
    }
    if let Some(normals) = &inputs.normals {
        check(
            normals,
            &Needs {
                image: "normals",
                format: d.normals_format,
                size: (d.width, d.height),
                samples: d.samples,
                usage: vk::ImageUsageFlags::SAMPLED,
                aspect: vk::ImageAspectFlags::COLOR,
                states: &READ_COLOUR,
            },
        )?;
    }
    if let (Some(velocity), Some(format)) = (&inputs.velocity, d.velocity) {
        check(
            velocity,
            &Needs {
                image: "velocity",
                format,
                size: (d.width, d.height),
                samples: 1,
                usage: vk::ImageUsageFlags::SAMPLED,
                aspect: vk::ImageAspectFlags::COLOR,
                states: &READ_COLOUR,
            },
        )?;
    }
    if let Some(radiance) = &inputs.radiance {
        check(
            radiance,
            &Needs {
                image: "radiance",
                format: super::RADIANCE_FORMAT,
                size: (d.width, d.height),
                samples: 1,
                usage: vk::ImageUsageFlags::SAMPLED,
                aspect: vk::ImageAspectFlags::COLOR,
                states: &READ_COLOUR,
            },
        )?;
    }
    if let AoOutput::External(out) = output {
        check(
            out,
            &Needs {
                image: "output",
                format: d.output_format,
                size: (d.width, d.height),
                samples: 1,
                // The last pass into an application's image is always a draw.
                usage: vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::COLOR_ATTACHMENT,
                aspect: vk::ImageAspectFlags::COLOR,
                states: &WRITE_COLOUR,
            },
        )?;
    }
    Ok(())
}

/// An input read where a depth pre-pass left it, or after it was made shader-readable.
const READ_DEPTH: [ImageState; 2] = [ImageState::DepthAttachment, ImageState::ShaderReadOnly];
/// An input written by a draw or a compute shader, or made shader-readable.
const READ_COLOUR: [ImageState; 3] = [ImageState::ColorAttachment, ImageState::ComputeWrite, ImageState::ShaderReadOnly];
/// The output: its contents are discarded, so it may also be new.
const WRITE_COLOUR: [ImageState; 4] =
    [ImageState::ColorAttachment, ImageState::ComputeWrite, ImageState::ShaderReadOnly, ImageState::Undefined];

fn invalid(image: &'static str, field: &'static str, expected: impl Into<String>, given: impl Into<String>) -> Error {
    Error::InvalidInput { image, field, expected: expected.into(), given: given.into() }
}

fn check(given: &InputImage, needs: &Needs) -> Result<()> {
    let i = &given.info;
    let fail = |field, expected: String, given: String| Err(invalid(needs.image, field, expected, given));
    if given.image == vk::Image::null() {
        return fail("image handle", "a vk::Image".into(), "VK_NULL_HANDLE".into());
    }
    if given.view == vk::ImageView::null() {
        return fail("view handle", "a vk::ImageView".into(), "VK_NULL_HANDLE".into());
    }
    if i.format != needs.format {
        return fail("format", format!("{:?}", needs.format), format!("{:?}", i.format));
    }
    if i.view_format != needs.format {
        return fail("view format", format!("{:?}", needs.format), format!("{:?}", i.view_format));
    }
    if (i.width, i.height) != needs.size {
        return fail("size", format!("{}x{}", needs.size.0, needs.size.1), format!("{}x{}", i.width, i.height));
    }
    if i.samples != vk::SampleCountFlags::from_raw(needs.samples) {
        return fail("sample count", needs.samples.to_string(), i.samples.as_raw().to_string());
    }
    if !i.usage.contains(needs.usage) {
        return fail("usage", format!("{:?} among its usages", needs.usage), format!("{:?}", i.usage));
    }
    if i.view_type != vk::ImageViewType::TYPE_2D {
        return fail("view type", "TYPE_2D".into(), format!("{:?}", i.view_type));
    }
    if i.range.aspect_mask != needs.aspect {
        return fail("view aspect", format!("{:?} alone", needs.aspect), format!("{:?}", i.range.aspect_mask));
    }
    if (i.range.base_mip_level, i.level_count()) != (0, 1) {
        return fail("view levels", "level 0 alone".into(), format!("{} from level {}", i.level_count(), i.range.base_mip_level));
    }
    if (i.range.base_array_layer, i.layer_count()) != (0, 1) {
        return fail("view layers", "layer 0 alone".into(), format!("{} from layer {}", i.layer_count(), i.range.base_array_layer));
    }
    if !needs.states.contains(&given.state) {
        return fail("state", format!("one of {:?}", needs.states), format!("{:?}", given.state));
    }
    // A state its usage could not have left it in.
    let made_by = match given.state {
        ImageState::DepthAttachment => Some(vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT),
        ImageState::ColorAttachment => Some(vk::ImageUsageFlags::COLOR_ATTACHMENT),
        ImageState::ComputeWrite => Some(vk::ImageUsageFlags::STORAGE),
        ImageState::ShaderReadOnly | ImageState::Undefined => None,
    };
    if let Some(usage) = made_by.filter(|u| !i.usage.contains(*u)) {
        return fail("state", format!("a state its usage allows ({:?} needs {usage:?})", given.state), format!("{:?}", given.state));
    }
    Ok(())
}
