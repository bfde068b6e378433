//! The Vulkan backend, one file per concept, with no knowledge of SSAO or of this crate's
//! shaders: everything here owns its handles and destroys them on drop, and every owner
//! keeps an `Arc<Gpu>`, so the device outlives all of them. From the ground up: instance
//! and device choice, then the `Gpu` (context); memory (images, buffers), sync (the
//! resource-state table, which knows images only through `sync::Tracked`); then shader
//! (reflected modules), pipeline, record, pass; beside them commands, upload, readback,
//! timer, swapchain, stats and ui.

pub mod commands;
pub mod context;
pub mod device;
#[cfg(feature = "app")]
pub mod instance;
pub mod live;
pub mod marks;
pub mod memory;
pub mod messages;
pub mod pass;
pub mod pipeline;
#[cfg(feature = "app")]
pub mod readback;
pub mod record;
pub mod shader;
pub mod stats;
#[cfg(feature = "app")]
pub mod swapchain;
pub mod sync;
pub mod timer;
#[cfg(feature = "app")]
pub mod ui;
pub mod upload;

pub use context::Gpu;
#[cfg(feature = "app")]
pub use context::GpuOptions;
#[cfg(feature = "app")]
pub use device::DeviceChoice;
pub use device::Requirements;
pub use memory::{Buffer, Image, ImageDesc};
