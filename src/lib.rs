//! # deinterleaved-ssao
//!
//! NVIDIA's *Deinterleaved Texturing for Cache-Efficient Interleaved Sampling* (Bavoil,
//! 2014) on raw Vulkan: SSAO rendered as one full-resolution randomized pass (the
//! baseline) and as 16 quarter-resolution passes over a deinterleaved depth array (the
//! paper's method), measured with timestamp queries and checked against a CPU reference.
//!
//! ## A frame
//! `ssao::frame::Renderer::record` is the one place that lists the passes:
//! depth pre-pass -> linear depth -> (full: AO | deinterleaved: normals, 2 x 8-MRT
//! deinterleave, 16 layer passes, re-interleave) -> blur X -> blur Y -> composite.
//! Each pass lives in its own file under `ssao/passes/` and owns its pipelines: a
//! full-screen draw and its compute twin, both compiled from the same GLSL function
//! (`glsl/include/pass/`), picked per frame by the backend (`ssao::Backend`). The compute
//! default fuses where shared memory saves fetches (normals with the deinterleave,
//! re-interleave with both blur axes); the fused shaders call the same functions.
//!
//! Three front ends share it: `render` (one headless frame to a PNG), `bench` (both modes
//! alternating, per-pass timestamp times, JSON/CSV/SVG) and `viewer` (a window whose last
//! pass writes the swapchain image, with the times drawn over the frame).
//!
//! ## Ownership and teardown
//! `vk::Gpu` owns the instance, device and allocator; every other Vulkan object holds an
//! `Arc<Gpu>` and destroys its own handles on drop, so the device is destroyed last by
//! construction. `Gpu::drop` waits for the device, reports any allocation still alive as
//! a leak, then destroys allocator, device, debug messenger and instance in that order.
//!
//! ## Synchronization
//! Images remember the state of each layer; passes ask `vk::sync::Barriers` for the state
//! they need next and the resource-state table turns the pair into a synchronization2
//! barrier. Validation with synchronization validation is the tests' oracle.
//!
//! ## `unsafe`
//! Confined to `vk/` and the pass files' command recording; every block is small and
//! says with a `SAFETY:` comment why it holds.

pub mod bench;
pub mod cli;
pub mod error;
pub mod scene;
pub mod ssao;
pub mod viewer;
pub mod vk;

pub use error::{Error, Result};
