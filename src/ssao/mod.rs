//! The technique: SSAO rendered the paper's two ways, from one shared estimator.

pub mod compare;
pub mod frame;
pub mod jitter;
pub mod params;
pub mod passes;
pub mod reference;
pub mod targets;

pub use frame::{FrameSettings, Renderer};
pub use params::{AoParams, Backend, Mode, PassConstants, Show};
