//! # deinterleaved-ssao
//!
//! NVIDIA's *Deinterleaved Texturing for Cache-Efficient Interleaved Sampling* (Bavoil,
//! 2014) on raw Vulkan: SSAO rendered as one full-resolution randomized pass (the
//! baseline) and as 16 quarter-resolution passes over a deinterleaved depth array (the
//! paper's method), measured with timestamp queries and checked against a CPU reference.
//!
//! ## Floors
//! The crate is built in layers, and a module imports only from its own layer or below
//! (`tests/layers.rs` fails on any import circle and on any import that runs upward):
//! - ground: `error`, then `names` (each choice's one name per option), then `output`
//!   (files written whole or not at all), `projection` (depth formats, Z conventions,
//!   projections) and `metrics` (image differences);
//! - `vk`, the Vulkan backend, knowing nothing of SSAO; `scene` (glTF, cameras) and `truth`
//!   (the CPU ray tracer) beside it; `shaders`, the compiled GLSL, above `vk`;
//! - `ssao`, the technique, whose engine is `ssao::stage::AoStage`: built from one
//!   `ssao::AoDesc`, it records one `ssao::AoFrame` at a time;
//! - `api` (the stage for an application's own device) and `renderer` (the project's own:
//!   a scene's depth pre-pass, then the stage), side by side over it;
//! - the front ends: `cli` (the arguments), then `bench` and `quality`, then `viewer` (whose
//!   Measure button runs the bench's measurement), and the binary.
//!
//! ## A frame
//! `renderer::Renderer::record_to` is the whole frame: the depth pre-pass (and G-buffer
//! normals), then the AO stage. `ssao::stage::AoStage::record` lists the stage's passes:
//! linear depth -> the AO of the mode -> resolve/composite. `AoStage::record_ao` is the one
//! place that picks, for a (mode, backend), which passes run in which shape on which units:
//! full resolution (AO, blur) or deinterleaved (normals, deinterleave in draws of up to 8
//! attachments, one pass per layer, re-interleave, blur), per pass on raster or compute
//! units, or in the fused compute schedule (normals with the deinterleave, every layer in
//! one dispatch, re-interleave with both blur axes through shared memory).
//!
//! ## In another renderer
//! [`api`] is the AO stage for an application's own device, and the crate's whole API: an
//! `AoContext` made from its handles, fed its depth in any of the usual formats and
//! conventions, recording into its command buffer. It holds an `AoStage` as the project's
//! renderer does. With `default-features = false` the crate is that library alone (ash,
//! glam, gpu-allocator and a few small crates); the default `app` feature adds the
//! program. `examples/minimal.rs` is an application of the library alone,
//! `examples/embed.rs` a fuller one.
//!
//! The interleave geometry (factor, layers, layer size, which layer and texel a pixel is,
//! the jitter entry of a pixel) is `ssao::interleave::Interleave`, the only place the factor
//! is spelled; the GLSL gets it as specialisation constants (`glsl/include/interleave.glsl`).
//! Every intermediate image is declared once, in `ssao::targets`.
//!
//! ## Passes and shaders
//! build.rs compiles `glsl/`, reflects every SPIR-V module and generates `shaders`: per
//! program its code, its reflected bindings and push-constant members, and a struct with
//! one field per GLSL binding. A pass (one file each under `ssao/passes/`) fills that
//! struct once; `vk::record::Recorder` turns it into both the barriers and the
//! descriptors, so a binding the shader lacks fails to compile. A pass function in
//! `glsl/include/pass/` is built twice, as a full-screen fragment shader and as its compute
//! twin (`vk::pass::TwinPass`); the fused compute shaders call the same functions. The
//! constants and the push-constant block the passes share with their GLSL are declared once
//! (`ssao::interface`), and build.rs writes them out for the GLSL.
//!
//! `vk/` knows nothing of SSAO: the stage's device needs (formats, 8 attachments, storage
//! formats) are `ssao::device`'s, handed to `vk::Gpu` as `Requirements`.
//!
//! Three front ends share the renderer: `render` (one headless frame to a PNG), `bench`
//! (modes and backends alternating, per-pass timestamp times, JSON/CSV/SVG) and `viewer` (a
//! window whose last pass writes the swapchain image, an egui control panel with live
//! timing drawn over it by `vk::ui`, and a split view of two modes from one frame).
//!
//! ## Ownership and teardown
//! `vk::Gpu` owns the device and allocator (and, where it made them, the instance); every
//! other Vulkan object holds an `Arc<Gpu>` and destroys its own handles on drop, so the
//! device is destroyed last by construction. `Gpu::drop` waits for the device, reports any
//! allocation still alive as a leak, then destroys allocator, device, and after it the
//! instance with its debug messenger.
//!
//! ## Synchronization
//! Images remember the state of each layer; a pass declares what it reads and writes and
//! `vk::sync::Barriers` turns each layer's (current, needed) state pair through the
//! resource-state table into a synchronization2 barrier, batched until the pass records.
//! Validation with synchronization validation is the tests' oracle.
//!
//! ## Errors and invariants
//! One policy, everywhere: whatever a caller can cause (a description, an image, a
//! parameter, a device that lacks something) is a typed `Error` returned before a Vulkan
//! object is made or a command recorded; a Vulkan call that fails is `Error::Vulkan`
//! naming the call. The crate's own invariants come in two kinds. One that an earlier
//! check of the same call guarantees (a backend the stage refused already, a binding the
//! generated structs make impossible to miss) is an `unreachable!` or `assert!` whose
//! message names that check: reaching it is a bug, and no input reaches it. One the crate
//! cannot prove where it stands (a pass looked up among those built) is returned as
//! `Error::Internal`. Nothing is `unwrap`ped on a Vulkan result, and a drop that fails
//! keeps its error with its device (`vk::Gpu::failures`, the program's to report) instead of
//! panicking; the library API keeps no state beyond its context.
//!
//! ## `unsafe`
//! Every Vulkan call is in `vk/`; outside it, only the library API's entry points that take
//! an application's raw handles (`api::AoContext::new` and `record`, whose callers vouch
//! for the handles) are unsafe. A function that takes a raw handle it cannot check is an
//! `unsafe fn` with a `# Safety` section (`vk::Image::external`,
//! `vk::commands::Recording::from_raw`); the crate's own command buffers travel as
//! `Recording`s, which only its pools make. Every block is small and says with a `SAFETY:` comment why it holds
//! (`clippy::undocumented_unsafe_blocks` is denied).

pub mod api;

/// Modules the program and the tests reach into: with the `app` feature they are public
/// but hidden, and no part of the API (they change in any release); without it, private.
/// The library alone then compiles a few helpers it does not call itself (the depth
/// pre-pass's pipeline kind, timers, compiled-statistics capture, the scene shaders): they
/// stay where their Vulkan concept lives rather than behind a feature each.
macro_rules! internal_modules {
    ($($name:ident;)*) => {$(
        #[cfg(feature = "app")]
        #[doc(hidden)]
        pub mod $name;
        #[cfg(not(feature = "app"))]
        #[allow(dead_code)]
        mod $name;
    )*};
}

/// The program's own modules, only with the `app` feature.
macro_rules! app_modules {
    ($($name:ident;)*) => {$(
        #[cfg(feature = "app")]
        #[doc(hidden)]
        pub mod $name;
    )*};
}

internal_modules! {
    error;
    names;
    projection;
    shaders;
    ssao;
    vk;
}

app_modules! {
    bench;
    cli;
    metrics;
    output;
    quality;
    renderer;
    scene;
    truth;
    viewer;
}

/// The `ash` this crate is built on: its Vulkan types are the API's, so use this one (or
/// the same version) for the handles you give.
pub use ash;
pub use error::{Error, Result};
