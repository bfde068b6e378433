//! The technique: SSAO from one shared estimator, in every mode (full resolution, or
//! deinterleaved by an interleave factor), on raster or compute units, per pass or fused.

pub mod compare;
pub mod device;
pub mod frame;
pub mod interleave;
pub mod jitter;
pub mod params;
pub mod passes;
pub mod reference;
pub mod stage;
pub mod targets;
pub mod view;

pub use frame::{FrameSettings, Renderer, RendererOptions};
pub use interleave::Interleave;
pub use params::{AoParams, Backend, Mode, MsaaAo, Normals, PassConstants, Schedule, Show, Split};
pub use view::{DepthDesc, DepthFormat, Projection, ZConvention};
