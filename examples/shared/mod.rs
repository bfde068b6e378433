//! What the two examples of the library on a device of their own share (`minimal`, on ash,
//! and `wgpu_app`, on wgpu): the depth they feed the AO stage (a floor, a wall and a
//! sphere, ray-cast on the CPU into reversed-Z depth with an infinite far plane), what
//! they check and write of the AO, their command line, and the Vulkan structures both
//! spell the same way.

use deinterleaved_ssao::ash::vk;

pub const NEAR: f32 = 0.1;
/// The infinite projection's background depth (what the AO stage takes for "far").
pub const FAR: f32 = 1000.0;
pub const FOV_Y: f32 = 1.0;

/// The projection the depth is drawn with, as the AO stage takes it.
pub fn projection() -> deinterleaved_ssao::api::Projection {
    deinterleaved_ssao::api::Projection::Perspective { fov_y: FOV_Y, near: NEAR, far: FAR, infinite: true }
}

/// The view depth of pixel (x, y) looking down -z from the origin: a floor at y = -1, a
/// wall at z = -7 and a sphere resting on the floor (None: the pixel sees nothing).
fn scene_depth(x: u32, y: u32, (w, h): (u32, u32)) -> Option<f32> {
    let tan = (FOV_Y * 0.5).tan();
    let dir =
        [(2.0 * (x as f32 + 0.5) / w as f32 - 1.0) * tan * w as f32 / h as f32, (1.0 - 2.0 * (y as f32 + 0.5) / h as f32) * tan, -1.0];
    let mut t = f32::INFINITY;
    if dir[1] < 0.0 {
        t = t.min(-1.0 / dir[1]);
    }
    t = t.min(7.0);
    // The sphere: centre (0.6, -0.3, -4.5), radius 0.7.
    let (c, r) = ([0.6f32, -0.3, -4.5], 0.7f32);
    let b: f32 = (0..3).map(|i| dir[i] * c[i]).sum();
    let a: f32 = dir.iter().map(|d| d * d).sum();
    let cc: f32 = c.iter().map(|v| v * v).sum::<f32>() - r * r;
    let disc = b * b - a * cc;
    if disc >= 0.0 {
        let hit = (b - disc.sqrt()) / a;
        if hit > 0.0 {
            t = t.min(hit);
        }
    }
    // dir.z is -1: the view depth is the ray parameter.
    t.is_finite().then_some(t)
}

/// Reversed-Z D32 depth of every pixel, row by row: near / view depth (0 where nothing is).
pub fn reversed_depth((w, h): (u32, u32)) -> Vec<f32> {
    (0..w * h).map(|i| scene_depth(i % w, i / w, (w, h)).map_or(0.0, |z| NEAR / z)).collect()
}

/// Prints the AO's mean and two telling pixels, and fails unless the sphere's contact with
/// the floor is darker than the open wall.
pub fn check(ao: &[u8], (w, h): (u32, u32)) -> Result<(), String> {
    let at = |x: f32, y: f32| ao[(y as u32 * w + x as u32) as usize] as f32 / 255.0;
    // Where the sphere meets the floor (just in front of it), and high on the open wall.
    let project = |p: [f32; 3]| {
        let tan = (FOV_Y * 0.5).tan();
        let (ndc_x, ndc_y) = (p[0] / -p[2] / (tan * w as f32 / h as f32), p[1] / -p[2] / tan);
        ((ndc_x + 1.0) * 0.5 * w as f32, (1.0 - ndc_y) * 0.5 * h as f32)
    };
    let (cx, cy) = project([0.6, -0.97, -3.75]);
    let (ox, oy) = project([-2.0, 1.2, -7.0]);
    let (contact, open) = (at(cx, cy), at(ox, oy));
    let mean = ao.iter().map(|&b| f64::from(b)).sum::<f64>() / (ao.len() as f64 * 255.0);
    println!("AO {w}x{h}: mean {mean:.3}, at the sphere's contact {contact:.3}, on the open wall {open:.3}");
    if contact >= open - 0.1 {
        return Err(format!("the contact ({contact:.3}) is not darker than the open wall ({open:.3})"));
    }
    Ok(())
}

/// The AO as a binary PGM (8-bit grey), a format any image viewer opens.
pub fn write_pgm(path: &str, (w, h): (u32, u32), grey: &[u8]) -> Result<(), String> {
    let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
    bytes.extend_from_slice(grey);
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {path}: {e}"))
}

/// What both examples take on their command line.
pub struct Args {
    pub validate: bool,
    pub size: (u32, u32),
    pub output: String,
}

/// `--validate`, `--size WxH` and `--output FILE` (by default `default_output`).
pub fn parse_args(default_output: &str) -> Result<Args, String> {
    let mut args = Args { validate: false, size: (320, 240), output: default_output.into() };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "--validate" => args.validate = true,
            "--output" => args.output = it.next().ok_or("--output needs a path")?,
            "--size" => {
                let s = it.next().ok_or("--size needs WxH")?;
                let (w, h) = s.split_once('x').ok_or_else(|| format!("{s:?} is not WxH"))?;
                let parse = |v: &str| v.parse::<u32>().map_err(|_| format!("{s:?} is not WxH"));
                args.size = (parse(w)?, parse(h)?);
            }
            other => return Err(format!("unknown argument {other:?} (--validate, --size WxH, --output FILE)")),
        }
    }
    Ok(args)
}

/// Ends the program: 0 where the run succeeded and validation said nothing, else one
/// `error:` line and 1.
pub fn exit(result: Result<(), String>, messages: usize) -> ! {
    match result {
        Ok(()) if messages == 0 => std::process::exit(0),
        Ok(()) => eprintln!("error: {messages} validation message(s)"),
        Err(e) => eprintln!("error: {e}"),
    }
    std::process::exit(1)
}

/// A single-level, single-layer, single-sample 2D image of `format` and `usage`.
pub fn image_2d(format: vk::Format, (w, h): (u32, u32), usage: vk::ImageUsageFlags) -> vk::ImageCreateInfo<'static> {
    vk::ImageCreateInfo::default()
        .image_type(vk::ImageType::TYPE_2D)
        .format(format)
        .extent(vk::Extent3D { width: w, height: h, depth: 1 })
        .mip_levels(1)
        .array_layers(1)
        .samples(vk::SampleCountFlags::TYPE_1)
        .tiling(vk::ImageTiling::OPTIMAL)
        .usage(usage)
        .initial_layout(vk::ImageLayout::UNDEFINED)
}

/// A barrier on all of a single-level, single-layer image, from (stage, access, layout)
/// to another.
pub fn image_barrier(
    image: vk::Image,
    aspect: vk::ImageAspectFlags,
    (src_stage, src_access, old): (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
    (dst_stage, dst_access, new): (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .src_stage_mask(src_stage)
        .src_access_mask(src_access)
        .dst_stage_mask(dst_stage)
        .dst_access_mask(dst_access)
        .old_layout(old)
        .new_layout(new)
        .image(image)
        .subresource_range(vk::ImageSubresourceRange::default().aspect_mask(aspect).level_count(1).layer_count(1))
}
