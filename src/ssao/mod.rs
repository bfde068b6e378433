//! The technique: SSAO from one shared estimator, in every mode (full resolution, or
//! deinterleaved by an interleave factor), on raster or compute units, per pass or fused.
//! `stage::AoStage` is its engine, built from one `config::AoDesc` and recording one
//! `config::AoFrame` at a time; `reference` is the CPU mirror every GPU result is held to.

pub mod backend;
pub mod config;
pub mod constants;
pub mod device;
pub mod estimator;
pub mod interface;
pub mod interleave;
pub mod jitter;
pub mod mode;
pub mod params;
pub mod passes;
pub mod reference;
pub mod stage;
pub mod targets;

pub use backend::{Backend, Schedule};
pub use config::{AoDesc, AoFrame, MsaaAo, Normals, Show, Split};
pub use estimator::Estimator;
pub use interface::PassConstants;
pub use interleave::Interleave;
pub use mode::Mode;
pub use params::AoParams;
pub use stage::AoStage;
