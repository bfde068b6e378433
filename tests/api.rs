//! The library API as an application uses it: an `AoContext` made from the application's
//! own device handles, fed depth the application wrote (every format and Z convention,
//! hardware or linear, perspective and orthographic), writing AO into the application's
//! own R8 or R16F image; each against the CPU reference, under validation. (Its refusals
//! are tests/misuse.rs.)

mod common;

use std::sync::Arc;

use ash::vk;
use common::*;
use deinterleaved_ssao::api::{
    AoContext, AoDesc, AoFrame, AoInputs, AoOutput, DepthDesc, DepthFormat, Estimator, ImageState, Mode, Projection, ZConvention,
};
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::Camera;
use deinterleaved_ssao::ssao::reference::{self, Grid};
use deinterleaved_ssao::ssao::{AoParams, Backend};
use deinterleaved_ssao::vk::commands::CommandPool;
use deinterleaved_ssao::vk::sync::State;
use deinterleaved_ssao::vk::{readback, upload, Gpu, Image, ImageDesc};

/// The default scene's linear view depth at `size` from `projection`'s camera, as this
/// project's renderer computes it (the "application's" scene, for the uploads below).
fn scene_view_z(gpu: &Arc<Gpu>, (w, h): (u32, u32), ortho: bool) -> (Grid<f32>, Projection) {
    let scene = default_scene();
    let camera = scene.default_camera();
    let camera = if ortho { camera.orthographic_at((scene.centre() - camera.eye).dot(camera.forward)) } else { camera };
    let r = Renderer::new(gpu, &scene, &Renderer::default_desc(w, h)).expect("renderer");
    r.render(&settings(Mode::Full, camera, AoParams::default())).expect("render");
    (read_f32(&r, r.targets().full.view_z(), 0), Camera { finite_far: true, ..camera }.projection())
}

/// Hardware depth for view depth `z` in `format` and `z`'s convention, as the
/// application's own depth pre-pass would have written it, and its bytes.
fn encode(view_z: &Grid<f32>, projection: &Projection, depth: DepthDesc) -> Vec<u8> {
    let (n, f) = (projection.near(), projection.far());
    view_z
        .data
        .iter()
        .flat_map(|&z| {
            // The reversed-convention depth r, from which the standard one is 1 - r.
            let r = if z >= f {
                0.0
            } else if projection.is_orthographic() {
                (f - z) / (f - n)
            } else {
                n * (f - z) / (z * (f - n))
            };
            let d = if depth.z == ZConvention::Reversed { r } else { 1.0 - r };
            match depth.format {
                DepthFormat::D32Sfloat => d.to_le_bytes().to_vec(),
                DepthFormat::LinearR32Sfloat => z.to_le_bytes().to_vec(),
                DepthFormat::D16Unorm => ((d.clamp(0.0, 1.0) * 65_535.0).round() as u16).to_le_bytes().to_vec(),
                DepthFormat::D24UnormS8Uint => ((d.clamp(0.0, 1.0) * 16_777_215.0).round() as u32).to_le_bytes().to_vec(),
                other => panic!("no encoding for {other} in this test"),
            }
        })
        .collect()
}

/// What the application hands over: its size and depth description, its depth's bytes and
/// its far side's, where it gives one.
type Uploaded<'a> = ((u32, u32), DepthDesc, &'a [u8], Option<&'a [u8]>);

/// One frame through the API: `depth_bytes` uploaded into the application's depth image
/// (and `far_bytes`, where given, into its far-side depth), AO recorded into its
/// `output_format` image by a context made from its device handles; the AO read back, and
/// the constants the frame ran with.
fn run_frame(
    gpu: &Arc<Gpu>,
    (size, depth, depth_bytes, far_bytes): Uploaded,
    output_format: vk::Format,
    frame: &AoFrame,
) -> (Vec<f32>, deinterleaved_ssao::ssao::PassConstants) {
    use vk::ImageUsageFlags as U;
    let (w, h) = size;
    let pool = CommandPool::new(gpu).expect("pool");
    let upload_depth = |name: &str, bytes: &[u8]| {
        let image = Image::new(gpu, ImageDesc::new(name, depth.format.vk(), w, h, U::SAMPLED | U::TRANSFER_DST)).expect("depth");
        upload::image(gpu, &pool, &image, bytes, State::ShaderSampled).expect("upload");
        image
    };
    let depth_image = upload_depth("app depth", depth_bytes);
    let far_image = far_bytes.map(|bytes| upload_depth("app far-side depth", bytes));
    let out =
        Image::new(gpu, ImageDesc::new("app ao", output_format, w, h, U::COLOR_ATTACHMENT | U::SAMPLED | U::TRANSFER_SRC)).expect("output");
    let desc = AoDesc { width: w, height: h, depth, output_format, far_side: far_bytes.is_some(), ..AoDesc::default() }.with_frame(frame);
    // SAFETY: the handles are the test device's, which outlives the context.
    let context = unsafe { AoContext::new(&external(gpu), &desc) }.expect("context");
    let inputs = AoInputs {
        depth: input(&depth_image, ImageState::ShaderReadOnly),
        far_depth: far_image.as_ref().map(|f| input(f, ImageState::ShaderReadOnly)),
        normals: None,
        velocity: None,
        radiance: None,
    };
    let output = AoOutput::External(input(&out, ImageState::Undefined));
    pool.run_once(|cmd| record(&context, cmd, &inputs, output, frame)).expect("record");
    let c = context.constants(frame);
    drop(context);
    // The API left the output as its table says; a fresh wrapper knows that.
    // SAFETY: the test's own image and view, as `out.desc` made them, alive past `done`.
    let done = unsafe { Image::external(gpu, out.raw, out.view, out.desc.clone(), State::ShaderSampled) };
    let bytes = readback::read_layer(gpu, &pool, &done, 0).expect("readback");
    drop(done);
    let ao = match output_format {
        vk::Format::R8_UNORM => bytes.iter().map(|&b| f32::from(b) / 255.0).collect(),
        _ => bytes.chunks_exact(2).map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32()).collect(),
    };
    (ao, c)
}

/// `got` (0..1) against `want`, in 1/255: mean, share over 2/255, max.
fn assert_close(got: &[f32], want: &[f32], what: &str) {
    assert_eq!(got.len(), want.len());
    let errors: Vec<f32> = got.iter().zip(want).map(|(g, w)| (g - w).abs() * 255.0).collect();
    let mean = errors.iter().sum::<f32>() / errors.len() as f32;
    let over = errors.iter().filter(|&&e| e > 2.0).count() as f32 / errors.len() as f32;
    let max = errors.iter().fold(0.0f32, |a, &e| a.max(e));
    println!("{what}: max {max:.2}/255, mean {mean:.4}/255, {:.4}% over 2/255", over * 100.0);
    assert!(mean <= 0.5 && over <= 1e-4 && max <= 8.0, "{what}: max {max}/255, mean {mean}/255, {over} over 2/255");
}

/// Every depth format x Z convention x projection an application may hand over, through
/// its own handles: the AO against the reference of the depth it wrote (each frame on a
/// context made for it alone, as an application's would be).
#[test]
fn every_depth_input_through_the_api_matches_reference() {
    let size = (97, 61);
    with_gpu(|gpu| {
        for ortho in [false, true] {
            let (view_z, projection) = scene_view_z(gpu, size, ortho);
            for format in DepthFormat::ALL {
                for z in [ZConvention::Reversed, ZConvention::Standard] {
                    if format.is_linear() && z == ZConvention::Standard {
                        continue;
                    }
                    let depth = DepthDesc { format, z };
                    // The library's deinterleaved raster and per-pass compute frames keep the
                    // blur's temporary in the normals' memory: held to the reference too.
                    let cases = [
                        (Mode::Full, Backend::Raster),
                        (Mode::Deinterleaved, Backend::FusedCompute),
                        (Mode::Deinterleaved, Backend::Raster),
                        (Mode::Deinterleaved, Backend::ComputePerPass),
                    ];
                    for (mode, backend) in cases {
                        let frame = AoFrame { mode, backend, ..AoFrame::new(projection) };
                        let bytes = encode(&view_z, &projection, depth);
                        let (got, c) = run_frame(gpu, (size, depth, &bytes, None), vk::Format::R8_UNORM, &frame);
                        // What the GPU linearised, from what was uploaded: the reference's own
                        // linearisation of the same bytes.
                        let depth_values = decode(&bytes, format);
                        let z_ref = Grid::from_fn(size.0, size.1, |x, y| {
                            reference::linear_depth(&c, depth_values[(y as u32 * size.0 + x as u32) as usize])
                        });
                        let want = reference::run_from_view_z(mode, z_ref, None, &c, &frame.params);
                        let what = format!(
                            "{} {z:?} {} {} {}",
                            format.name(),
                            if ortho { "ortho" } else { "perspective" },
                            mode.name(),
                            backend.name()
                        );
                        assert_close(&got, &want.ao.data, &what);
                    }
                }
            }
        }
    });
}

/// A far side through the API in every depth format (linear depth too), perspective and
/// orthographic: where a pixel's surface ends is made up (0.3 and 1.5 m behind in bands,
/// the front itself, the far plane), and the bitmask's AO in four modes (mip and
/// mixed-res reduce the far side too) against the reference that reads the far side the
/// GPU was given.
#[test]
fn a_far_side_through_the_api_matches_reference() {
    let size = (97, 61);
    with_gpu(|gpu| {
        for ortho in [false, true] {
            let (view_z, projection) = scene_view_z(gpu, size, ortho);
            let far_z = Grid::from_fn(size.0, size.1, |x, y| {
                let z = view_z.at(x, y);
                match (x / 8 + y / 8) % 4 {
                    0 => z + 0.3,
                    1 => z + 1.5,
                    2 => z,
                    _ => projection.far(),
                }
            });
            for format in DepthFormat::ALL {
                let depth = DepthDesc { format, z: ZConvention::Reversed };
                let (bytes, far_bytes) = (encode(&view_z, &projection, depth), encode(&far_z, &projection, depth));
                for (mode, backend) in [
                    (Mode::Full, Backend::Raster),
                    (Mode::Mip, Backend::ComputePerPass),
                    (Mode::MixedRes, Backend::Raster),
                    (Mode::Deinterleaved, Backend::FusedCompute),
                ] {
                    let frame = AoFrame { mode, backend, params: AoParams::preset(Estimator::Bitmask), ..AoFrame::new(projection) };
                    let (got, c) = run_frame(gpu, (size, depth, &bytes, Some(&far_bytes)), vk::Format::R8_UNORM, &frame);
                    let linear = |b: &[u8]| {
                        let values = decode(b, format);
                        Grid::from_fn(size.0, size.1, |x, y| reference::linear_depth(&c, values[(y as u32 * size.0 + x as u32) as usize]))
                    };
                    let far_ref = linear(&far_bytes);
                    let want = reference::run_with_far_side(mode, (linear(&bytes), Some(&far_ref)), None, &c, &frame.params);
                    let what = format!(
                        "far side {} {} {} {}",
                        format.name(),
                        if ortho { "ortho" } else { "perspective" },
                        mode.name(),
                        backend.name()
                    );
                    assert_close(&got, &want.ao.data, &what);
                }
            }
        }
    });
}

/// The bytes `encode` wrote, as the values the GPU samples.
fn decode(bytes: &[u8], format: DepthFormat) -> Vec<f32> {
    match format {
        DepthFormat::D16Unorm => bytes.chunks_exact(2).map(|c| f32::from(u16::from_le_bytes([c[0], c[1]])) / 65_535.0).collect(),
        DepthFormat::D24UnormS8Uint => {
            bytes.chunks_exact(4).map(|c| (u32::from_le_bytes([c[0], c[1], c[2], c[3]]) & 0xFF_FFFF) as f32 / 16_777_215.0).collect()
        }
        _ => bytemuck::pod_collect_to_vec(bytes),
    }
}

/// R16F output, and the context's own output image.
#[test]
fn r16f_and_owned_outputs_hold_the_same_ao() {
    let size = (45, 29);
    with_gpu(|gpu| {
        let (view_z, projection) = scene_view_z(gpu, size, false);
        let depth = DepthDesc::default();
        let bytes = encode(&view_z, &projection, depth);
        let frame = AoFrame::new(projection);
        let (r8, c) = run_frame(gpu, (size, depth, &bytes, None), vk::Format::R8_UNORM, &frame);
        let (r16, _) = run_frame(gpu, (size, depth, &bytes, None), vk::Format::R16_SFLOAT, &frame);
        let want = reference::run_from_view_z(
            frame.mode,
            reference::linearize(&Grid { width: size.0, height: size.1, data: decode(&bytes, depth.format) }, &c),
            None,
            &c,
            &frame.params,
        );
        assert_close(&r8, &want.ao.data, "R8");
        assert_close(&r16, &want.ao.data, "R16F");
        // The owned output: the same frame, read from the context's image.
        let pool = CommandPool::new(gpu).expect("pool");
        let image = Image::new(
            gpu,
            ImageDesc::new(
                "app depth",
                depth.format.vk(),
                size.0,
                size.1,
                vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST,
            ),
        )
        .expect("depth");
        upload::image(gpu, &pool, &image, &bytes, State::ShaderSampled).expect("upload");
        let desc = AoDesc { width: size.0, height: size.1, owned_output: true, ..AoDesc::default() }.with_frame(&frame);
        let context = AoContext::on_gpu(gpu, &desc).expect("context");
        let inputs =
            AoInputs { depth: input(&image, ImageState::ShaderReadOnly), far_depth: None, normals: None, velocity: None, radiance: None };
        pool.run_once(|cmd| record(&context, cmd, &inputs, AoOutput::Owned, &frame)).expect("record");
        let (raw, view) = context.output().expect("an output of its own");
        let owned_desc = ImageDesc::new("owned", vk::Format::R8_UNORM, size.0, size.1, vk::ImageUsageFlags::SAMPLED);
        // SAFETY: the context's output image and view, which outlive the wrapper.
        let owned = unsafe { Image::external(gpu, raw, view, owned_desc, State::ShaderSampled) };
        let bytes = readback::read_layer(gpu, &pool, &owned, 0).expect("readback");
        let owned_ao: Vec<f32> = bytes.iter().map(|&b| f32::from(b) / 255.0).collect();
        assert_eq!(owned_ao, r8, "the owned output differs from the application's");
    });
}

/// The `embed` example (its own instance, device and allocator; D24S8 standard-Z depth
/// with a far plane) writes the same AO as the binary rendering that depth itself.
#[test]
fn the_embed_example_matches_the_binary() {
    let example = example("embed");
    let dir = temp_dir("embed-vs-binary");
    let (embedded, rendered) = (dir.join("embed.png"), dir.join("embed-binary.png"));
    let device = test_device();
    let size = "97x61";
    let status = std::process::Command::new(&example)
        .args(["--validate", "--ao-only", "--device", &device, "--size", size, "--output"])
        .arg(&embedded)
        .status()
        .expect("the example runs");
    assert!(status.success(), "embed failed (a validation message counts)");
    let status = program_on_test_device(&[])
        .args(["render", "--show", "ao", "--depth-format", "d24s8", "--z", "standard", "--finite-far"])
        .args(["--size", size, "--output"])
        .arg(&rendered)
        .status()
        .expect("the binary runs");
    assert!(status.success());
    let grey = |p: &std::path::Path| image::open(p).expect("a PNG").to_luma8().into_raw();
    let (a, b) = (grey(&embedded), grey(&rendered));
    assert_eq!(a.len(), b.len());
    let worst = a.iter().zip(&b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
    assert!(worst <= 1, "the example's AO differs from the binary's by up to {worst}/255");
}

/// The wgpu example (wgpu draws the depth, the library records into a wgpu command encoder
/// through the hal interop) under validation writes the same AO, byte for byte, as the
/// minimal example (its own ash device) on the same depth, both on lavapipe.
#[test]
fn the_wgpu_example_matches_the_minimal_one() {
    let dir = temp_dir("wgpu-vs-minimal");
    let icd = std::env::var("VK_ICD_FILENAMES").unwrap_or_else(|_| "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json".into());
    let run = |name: &str| {
        let output = dir.join(format!("{name}.pgm"));
        let status = std::process::Command::new(example(name))
            .args(["--validate", "--size", "161x97", "--output"])
            .arg(&output)
            .env("VK_ICD_FILENAMES", &icd)
            .status()
            .expect("the example runs");
        assert!(status.success(), "{name} failed (a validation message counts)");
        std::fs::read(&output).expect("its AO")
    };
    let (wgpu, minimal) = (run("wgpu_app"), run("minimal"));
    assert_eq!(wgpu.len(), minimal.len());
    let differ = wgpu.iter().zip(&minimal).filter(|(a, b)| a != b).count();
    assert_eq!(differ, 0, "the wgpu example's AO differs from the minimal one's in {differ} bytes");
}
