//! The SPIR-V that build.rs compiled from `glsl/`, as `&[u32]` (aligned by type).

#[allow(clippy::unreadable_literal)]
mod generated {
    include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
}
pub use generated::*;
