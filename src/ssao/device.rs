//! What the AO stage needs of a Vulkan device (`requirements`, handed to `vk::Gpu`), and
//! the checks that refuse, with the limit named, what a device cannot run.

use ash::vk;

use super::config::{AoDesc, Normals, NORMALS_FORMATS, SAMPLE_COUNTS, VELOCITY_FORMATS};
use super::interleave::MAX_ATTACHMENTS;
use super::targets::{AO_Z_FORMAT, JITTER_FORMAT, LAYER_AO_FORMAT, LAYER_Z_FORMAT, NORMAL_FORMAT, OUTPUT_FORMAT, VIEW_Z_FORMAT};
use crate::error::{Error, Result};
use crate::projection::{DepthDesc, DepthFormat};
use crate::vk::{Gpu, Requirements};

const COLOR_SAMPLED: vk::FormatFeatureFlags =
    vk::FormatFeatureFlags::from_raw(vk::FormatFeatureFlags::COLOR_ATTACHMENT.as_raw() | vk::FormatFeatureFlags::SAMPLED_IMAGE.as_raw());
const DEPTH_SAMPLED: vk::FormatFeatureFlags = vk::FormatFeatureFlags::from_raw(
    vk::FormatFeatureFlags::DEPTH_STENCIL_ATTACHMENT.as_raw() | vk::FormatFeatureFlags::SAMPLED_IMAGE.as_raw(),
);

/// The formats the stage draws to and samples; the deinterleave's draws of
/// `MAX_ATTACHMENTS` colour attachments; and the formats its compute passes write (without
/// which the device still renders, on the raster backend only).
pub fn requirements() -> Requirements {
    let mut formats = vec![(DepthFormat::default().vk(), DEPTH_SAMPLED), (JITTER_FORMAT, vk::FormatFeatureFlags::SAMPLED_IMAGE)];
    for f in [VIEW_Z_FORMAT, LAYER_Z_FORMAT, LAYER_AO_FORMAT, AO_Z_FORMAT, NORMAL_FORMAT, OUTPUT_FORMAT] {
        if !formats.iter().any(|(g, _)| *g == f) {
            formats.push((f, COLOR_SAMPLED));
        }
    }
    let mut storage_formats = Vec::new();
    for f in [VIEW_Z_FORMAT, LAYER_Z_FORMAT, LAYER_AO_FORMAT, AO_Z_FORMAT, NORMAL_FORMAT, OUTPUT_FORMAT] {
        if !storage_formats.contains(&f) {
            storage_formats.push(f);
        }
    }
    // shaderOutputLayer: the raster-layered backend's one draw into every layer.
    Requirements { formats, color_attachments: MAX_ATTACHMENTS, storage_formats, output_layer: true }
}

/// Refuses an MSAA sample count the device cannot render and sample: the depth pre-pass
/// (and, with G-buffer normals, its normal target) at that count, read back per sample.
pub fn check_samples(gpu: &Gpu, samples: u32, normals: Normals) -> Result<()> {
    if !SAMPLE_COUNTS.contains(&samples) {
        return Err(Error::InvalidParameter {
            field: "AoDesc::samples",
            value: samples.to_string(),
            why: "is not a sample count: it must be 1, 2, 4 or 8".into(),
        });
    }
    let l = &gpu.properties.limits;
    let wanted = vk::SampleCountFlags::from_raw(samples);
    let mut needs = vec![
        ("framebufferDepthSampleCounts", l.framebuffer_depth_sample_counts),
        ("sampledImageDepthSampleCounts", l.sampled_image_depth_sample_counts),
    ];
    if normals == Normals::Gbuffer {
        needs.push(("framebufferColorSampleCounts", l.framebuffer_color_sample_counts));
        needs.push(("sampledImageColorSampleCounts", l.sampled_image_color_sample_counts));
    }
    let missing: Vec<String> = needs
        .iter()
        .filter(|(_, counts)| !counts.contains(wanted))
        .map(|(limit, counts)| format!("{limit} has no {samples} (it offers {})", sample_counts(*counts)))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    Err(Error::unsupported(&gpu.choice.name, missing.iter().map(|m| format!("{samples}x MSAA: {m}"))))
}

/// "1, 4" for a mask of sample counts.
fn sample_counts(counts: vk::SampleCountFlags) -> String {
    let offered: Vec<String> =
        SAMPLE_COUNTS.iter().filter(|&&n| counts.contains(vk::SampleCountFlags::from_raw(n))).map(u32::to_string).collect();
    offered.join(", ")
}

/// Refuses given normals the stage cannot read: a format not among [`NORMALS_FORMATS`],
/// or one the device cannot sample.
pub fn check_normals(gpu: &Gpu, normals: Normals, format: vk::Format) -> Result<()> {
    if normals == Normals::Depth {
        return Ok(());
    }
    if !NORMALS_FORMATS.contains(&format) {
        return Err(Error::InvalidInput {
            image: "normals",
            field: "format",
            expected: "a four-channel UNORM or float format (api::NORMALS_FORMATS)".into(),
            given: format!("{format:?}"),
        });
    }
    check_format(gpu, format, vk::FormatFeatureFlags::SAMPLED_IMAGE, "sampled (the normals)")
}

/// Refuses given motion vectors the stage cannot read (a format not among
/// [`VELOCITY_FORMATS`], or one the device cannot sample) or has no use for (no history).
pub fn check_velocity(gpu: &Gpu, desc: &AoDesc) -> Result<()> {
    let Some(format) = desc.velocity else { return Ok(()) };
    if !desc.history {
        return Err(Error::InvalidParameter {
            field: "AoDesc::velocity",
            value: format!("{format:?}"),
            why: "needs AoDesc::history (the motion vectors reproject the history)".into(),
        });
    }
    if !VELOCITY_FORMATS.contains(&format) {
        return Err(Error::InvalidInput {
            image: "velocity",
            field: "format",
            expected: "a two-channel float format (api::VELOCITY_FORMATS)".into(),
            given: format!("{format:?}"),
        });
    }
    check_format(gpu, format, vk::FormatFeatureFlags::SAMPLED_IMAGE, "sampled (the motion vectors)")
}

/// Refuses an output format the stage cannot draw its last pass to and sample (its own
/// output image is both).
pub fn check_output(gpu: &Gpu, format: vk::Format) -> Result<()> {
    check_format(gpu, format, COLOR_SAMPLED, "rendered as colour and sampled (the output)")
}

/// Refuses a depth the AO stage cannot sample on this device.
pub fn check_depth(gpu: &Gpu, depth: DepthDesc) -> Result<()> {
    check_format(gpu, depth.format.vk(), vk::FormatFeatureFlags::SAMPLED_IMAGE, "sampled")
}

/// Refuses a depth format the depth pre-pass cannot render (and the AO stage sample).
pub fn check_depth_attachment(gpu: &Gpu, format: DepthFormat) -> Result<()> {
    check_format(gpu, format.vk(), DEPTH_SAMPLED, "rendered as depth and sampled")
}

fn check_format(gpu: &Gpu, format: vk::Format, needed: vk::FormatFeatureFlags, what: &str) -> Result<()> {
    if gpu.format_properties(format).optimal_tiling_features.contains(needed) {
        return Ok(());
    }
    Err(Error::unsupported(&gpu.choice.name, [format!("{format:?} {what} with optimal tiling")]))
}

/// Refuses a workgroup shape the device cannot run.
pub fn check_workgroup(gpu: &Gpu, (wx, wy): (u32, u32)) -> Result<()> {
    let limits = &gpu.properties.limits;
    let fits = wx >= 1
        && wy >= 1
        && wx <= limits.max_compute_work_group_size[0]
        && wy <= limits.max_compute_work_group_size[1]
        && wx * wy <= limits.max_compute_work_group_invocations;
    if fits {
        return Ok(());
    }
    Err(Error::InvalidParameter {
        field: "AoDesc::workgroup",
        value: format!("{wx}x{wy}"),
        why: format!(
            "does not fit the device (at most {}x{}, {} invocations)",
            limits.max_compute_work_group_size[0], limits.max_compute_work_group_size[1], limits.max_compute_work_group_invocations
        ),
    })
}

/// Refuses a workgroup shape for which `pass`'s shared-memory tile (`bytes`) would not fit.
pub fn check_shared_memory(gpu: &Gpu, (wx, wy): (u32, u32), pass: &str, bytes: u32) -> Result<()> {
    let limit = gpu.properties.limits.max_compute_shared_memory_size;
    if bytes > limit {
        return Err(Error::InvalidParameter {
            field: "AoDesc::workgroup",
            value: format!("{wx}x{wy}"),
            why: format!("does not fit the shared memory: {pass} would need {bytes} bytes, the device has {limit}"),
        });
    }
    Ok(())
}
