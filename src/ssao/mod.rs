//! The technique: SSAO from one shared estimator, in every mode (full resolution, or
//! deinterleaved by an interleave factor), on raster or compute units, per pass or fused.
//! `stage::AoStage` is its engine, built from one `config::AoDesc` and recording one
//! `config::AoFrame` at a time; `reference` is the CPU mirror every GPU result is held to.

pub mod backend;
pub mod config;
pub mod constants;
pub mod device;
pub mod estimator;
pub mod history;
pub mod interface;
pub mod interleave;
pub mod jitter;
pub mod mode;
pub mod params;
pub mod passes;
pub mod preset;
#[cfg(feature = "app")]
pub mod reference;
pub mod stage;
pub mod targets;

// The paths the crate's other modules use (the program's, too, behind `app`).
pub use backend::Backend;
#[cfg(feature = "app")]
pub use backend::Schedule;
pub use config::{AoDesc, Look, Normals};
#[cfg(feature = "app")]
pub use config::{AoFrame, MsaaAo, Show, Split};
pub use estimator::Estimator;
#[cfg(feature = "app")]
pub use interface::PassConstants;
#[cfg(feature = "app")]
pub use interleave::Interleave;
pub use mode::Mode;
pub use params::AoParams;
#[cfg(feature = "app")]
pub use preset::Level;
pub use preset::Preset;
#[cfg(feature = "app")]
pub use stage::AoStage;
