//! The Vulkan backend, one file per concept. Everything here owns its handles and destroys
//! them on drop; every owner keeps an `Arc<Gpu>`, so the device outlives all of them.

pub mod commands;
pub mod context;
pub mod memory;
pub mod pipeline;
pub mod readback;
pub mod shaders;
pub mod swapchain;
pub mod sync;
pub mod timer;

pub use context::{DeviceChoice, Gpu, GpuOptions};
pub use memory::{Buffer, Image, ImageDesc};
