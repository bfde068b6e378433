//! The test harness: a lavapipe device with validation and synchronization validation on.
//! Any validation message fails the test; so does a missing Vulkan device (never a skip).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use deinterleaved_ssao::api::{AoContext, AoFrame, AoInputs, AoOutput, EnabledFeatures, ExternalDevice, ImageInfo, ImageState, InputImage};
use deinterleaved_ssao::renderer::{Frame, Renderer};
use deinterleaved_ssao::scene::{self, Camera, Scene};
use deinterleaved_ssao::ssao::reference::Grid;
use deinterleaved_ssao::ssao::{AoParams, Mode};
use deinterleaved_ssao::vk::{readback, Gpu, GpuOptions, Image};

/// The device the suite runs on: lavapipe, unless DSSAO_TEST_DEVICE names another.
pub fn test_device() -> String {
    std::env::var("DSSAO_TEST_DEVICE").unwrap_or_else(|_| "llvmpipe".into())
}

/// The test device with validation on, required to run the renderer.
pub fn test_gpu_options() -> GpuOptions {
    GpuOptions {
        validate: true,
        device: Some(test_device()),
        requirements: deinterleaved_ssao::ssao::device::requirements(),
        ..Default::default()
    }
}

/// Runs `f` with a validated device; fails if validation said anything, including at
/// device destruction (leaked objects).
pub fn with_gpu<T>(f: impl FnOnce(&Arc<Gpu>) -> T) -> T {
    with_gpu_options(&test_gpu_options(), f)
}

/// `with_gpu` on a device made with `options`.
pub fn with_gpu_options<T>(options: &GpuOptions, f: impl FnOnce(&Arc<Gpu>) -> T) -> T {
    let _ = env_logger::builder().is_test(true).try_init();
    let gpu = match Gpu::new(options) {
        Ok(g) => g,
        Err(e) => panic!("no usable Vulkan device for the tests ({}): {e}", test_device()),
    };
    let messages = gpu.messages();
    let value = f(&gpu);
    assert_eq!(Arc::strong_count(&gpu), 1, "a Vulkan object outlived its test");
    drop(gpu);
    assert_eq!(messages.count(), 0, "validation reported {} message(s); see the log", messages.count());
    value
}

pub fn shared_scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/scenes")
}

/// A third-party scene from ../shared/scenes, or None (printed plainly) when absent.
pub fn shared_scene(relative: &str) -> Option<PathBuf> {
    let path = shared_scenes().join(relative);
    if path.exists() {
        Some(path)
    } else {
        // Straight to stderr, past the test harness's capture, so a passing run still says so.
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), "NOT RUN: {} is absent (the shared scenes are not beside this checkout)", path.display());
        None
    }
}

pub fn default_scene() -> Scene {
    scene::load(&scene::default_scene_path()).expect("the default scene loads")
}

/// The camera the README uses for Sibenik (the OGRE SSAO sample's view).
pub fn sibenik_camera(scene: &Scene) -> Camera {
    Camera::look_at(glam::Vec3::new(27.0, 9.0, -2.0), glam::Vec3::new(-6.0, 2.0, 1.0), 45.0, scene.radius())
}

/// `mode` seen by `camera`, every intermediate image poisoned first.
pub fn settings(mode: Mode, camera: Camera, params: AoParams) -> Frame {
    let mut frame = Frame::new(&camera, mode, params);
    frame.look.poison = true;
    frame
}

pub fn read_f32(r: &Renderer, image: &Image, layer: u32) -> Grid<f32> {
    let data = readback::read_f32(&r.gpu, &r.pool, image, layer).expect("readback");
    Grid { width: image.desc.width, height: image.desc.height, data }
}

pub fn read_rgba8(r: &Renderer, image: &Image) -> Grid<[u8; 4]> {
    read_rgba8_layer(r, image, 0)
}

/// One layer of an RGBA8 array image.
pub fn read_rgba8_layer(r: &Renderer, image: &Image, layer: u32) -> Grid<[u8; 4]> {
    let bytes = readback::read_layer(&r.gpu, &r.pool, image, layer).expect("readback");
    Grid { width: image.desc.width, height: image.desc.height, data: bytes.chunks_exact(4).map(|c| [c[0], c[1], c[2], c[3]]).collect() }
}

/// An RGBA16F image's rgb.
pub fn read_rgb16f(r: &Renderer, image: &Image) -> Grid<glam::Vec3> {
    let texels = readback::read_rgba16f(&r.gpu, &r.pool, image, 0).expect("readback");
    Grid { width: image.desc.width, height: image.desc.height, data: texels.iter().map(|t| glam::Vec3::new(t[0], t[1], t[2])).collect() }
}

/// An RG16F image as (r, g) pairs.
pub fn read_rg16f(r: &Renderer, image: &Image) -> Grid<[f32; 2]> {
    let data = readback::read_rg16f(&r.gpu, &r.pool, image, 0).expect("readback");
    Grid { width: image.desc.width, height: image.desc.height, data }
}

/// Errors of `got` (0..255 per channel) against `want` (0..1), in 1/255 units.
pub struct Errors {
    pub max: f32,
    pub mean: f32,
    /// Share of pixels more than 2/255 off.
    pub over_2: f32,
}

pub fn errors(got: &Grid<[u8; 4]>, want: &Grid<f32>) -> Errors {
    assert_eq!((got.width, got.height), (want.width, want.height));
    let mut max = 0f32;
    let mut sum = 0f64;
    let mut over = 0usize;
    for (i, (g, w)) in got.data.iter().zip(&want.data).enumerate() {
        // AO-only output is grey with opaque alpha; the poison is magenta with alpha 0.
        assert!(g[0] == g[1] && g[1] == g[2] && g[3] == 255, "pixel {i} = {g:?} was not written as AO");
        assert!(w.is_finite(), "reference pixel {i} is {w}");
        let e = (g[0] as f32 - w * 255.0).abs();
        max = max.max(e);
        sum += e as f64;
        if e > 2.0 {
            over += 1;
        }
    }
    let n = got.data.len();
    Errors { max, mean: (sum / n as f64) as f32, over_2: over as f32 / n as f32 }
}

/// `errors` of AO values against the reference's, both 0..1.
pub fn errors_f32(got: &[f32], want: &[f32]) -> Errors {
    assert_eq!(got.len(), want.len());
    let (mut max, mut sum, mut over) = (0f32, 0f64, 0usize);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(g.is_finite() && w.is_finite(), "AO at {i}: GPU {g}, reference {w}");
        let e = (g - w).abs() * 255.0;
        max = max.max(e);
        sum += f64::from(e);
        over += usize::from(e > 2.0);
    }
    Errors { max, mean: (sum / got.len() as f64) as f32, over_2: over as f32 / got.len() as f32 }
}

/// |got - want| x 16 as a grey PNG, for looking at where a comparison failed.
pub fn save_error_image(got: &Grid<[u8; 4]>, want: &Grid<f32>, path: &Path) {
    let pixels: Vec<u8> = got.data.iter().zip(&want.data).map(|(g, w)| ((g[0] as f32 - w * 255.0).abs() * 16.0).min(255.0) as u8).collect();
    if let Some(img) = image::GrayImage::from_raw(got.width, got.height, pixels) {
        let _ = img.save(path);
    }
}

/// An image this crate made, handed to the API as an application's, last left in `state`.
pub fn input(image: &Image, state: ImageState) -> InputImage {
    InputImage { image: image.raw, view: image.view, state, info: ImageInfo::of(image) }
}

/// The test device's handles, as an application would hand over its own.
pub fn external(gpu: &Gpu) -> ExternalDevice<'_> {
    ExternalDevice {
        entry: &gpu.entry,
        instance: &gpu.instance,
        physical_device: gpu.physical,
        device: &gpu.device,
        queue_family_index: gpu.queue_family,
        queue: gpu.queue,
        api_version: ash::vk::API_VERSION_1_3,
        // What Gpu::new enables: everything required, and the optional features the device has.
        enabled: EnabledFeatures {
            shader_storage_image_extended_formats: gpu.storage_unsupported.is_none(),
            shader_output_layer: gpu.output_layer,
            ..EnabledFeatures::ALL
        },
    }
}

/// A command buffer to record into: one of this crate's, or a raw one the test made.
pub trait Commands {
    fn raw_commands(self) -> ash::vk::CommandBuffer;
}

impl Commands for ash::vk::CommandBuffer {
    fn raw_commands(self) -> ash::vk::CommandBuffer {
        self
    }
}

impl Commands for deinterleaved_ssao::vk::commands::Recording<'_> {
    fn raw_commands(self) -> ash::vk::CommandBuffer {
        self.raw()
    }
}

/// `context.record`, as the tests call it.
pub fn record(
    context: &AoContext,
    cmd: impl Commands,
    inputs: &AoInputs,
    output: AoOutput,
    frame: &AoFrame,
) -> deinterleaved_ssao::Result<()> {
    // SAFETY: every test records into a command buffer of the context's device that is
    // recording outside any rendering, hands it images of that device described by the
    // create infos they were made with, and submits it (or not) before the context drops,
    // waiting for it.
    unsafe { context.record(cmd.raw_commands(), inputs, output, frame) }
}

/// The program's path.
pub const PROGRAM: &str = env!("CARGO_BIN_EXE_deinterleaved-ssao");

/// The program, run from the repository's root.
pub fn program() -> std::process::Command {
    let mut c = std::process::Command::new(PROGRAM);
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// The program on the test device, with `args`.
pub fn program_on_test_device(args: &[&str]) -> std::process::Command {
    let mut c = program();
    c.args(["--device", &test_device()]).args(args);
    c
}

/// `args` (a program and its arguments) in a virtual X server of 1280x800; fails unless
/// xvfb-run is installed (Debian: xvfb; scripts/setup.sh installs it).
pub fn under_xvfb(args: &[&str]) -> std::process::Command {
    let have = std::process::Command::new("sh").args(["-c", "command -v xvfb-run"]).output().map(|o| o.status.success()).unwrap_or(false);
    assert!(have, "xvfb-run is needed for the window tests (Debian: xvfb); scripts/setup.sh installs it");
    let mut c = std::process::Command::new("xvfb-run");
    c.args(["-a", "-s", "-screen 0 1280x800x24"]).args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// A path for `name` in this test binary's own temporary folder, this process's alone.
pub fn temp_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{}-{name}", std::process::id()))
}

/// An empty folder for `name` (emptied if it was there), this process's alone.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = temp_path(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

/// The path of example `name`, which `cargo test` builds beside the test binaries' `deps`.
pub fn example(name: &str) -> PathBuf {
    let deps = std::env::current_exe().expect("test path").parent().expect("deps").to_path_buf();
    let example = deps.parent().expect("profile dir").join("examples").join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(example.exists(), "{} missing: `cargo test` builds the examples", example.display());
    example
}
