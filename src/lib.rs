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
//! - ground: `error`, then `output` (files written whole or not at all), `projection`
//!   (depth formats, Z conventions, projections) and `metrics` (image differences);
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
//! [`api`] is the AO stage for an application's own device: an `AoContext` made from its
//! handles (and optionally its `gpu-allocator`), fed its depth in any of the usual formats
//! and conventions, recording into its command buffer. It holds an `AoStage` as the
//! project's renderer does; `examples/embed.rs` is a complete application using it.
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
//! ## `unsafe`
//! Every Vulkan call is in `vk/`; outside it, only the library API's wrapping of an
//! application's device (`api::AoContext::new`, whose caller vouches for the handles) is
//! unsafe. Every block is small and says with a `SAFETY:` comment why it holds
//! (`clippy::undocumented_unsafe_blocks` is denied).

pub mod api;
pub mod bench;
pub mod cli;
pub mod error;
pub mod metrics;
pub mod output;
pub mod projection;
pub mod quality;
pub mod renderer;
pub mod scene;
pub mod shaders;
pub mod ssao;
pub mod truth;
pub mod viewer;
pub mod vk;

pub use error::{Error, Result};
