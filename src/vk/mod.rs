//! The Vulkan backend, one file per concept, with no knowledge of SSAO: everything here owns
//! its handles and destroys them on drop, and every owner keeps an `Arc<Gpu>`, so the device
//! outlives all of them. The dependency order is context <- memory <- sync (which knows
//! images only through `sync::Tracked`), then upload, readback, pipeline, record, pass.

pub mod commands;
pub mod context;
pub mod live;
pub mod memory;
pub mod pass;
pub mod pipeline;
pub mod readback;
pub mod record;
pub mod shader;
pub mod stats;
pub mod swapchain;
pub mod sync;
pub mod timer;
pub mod ui;
pub mod upload;

pub use context::{DeviceChoice, Gpu, GpuOptions, Requirements};
pub use memory::{Buffer, Image, ImageDesc};
