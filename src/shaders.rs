//! Every shader of `glsl/`, compiled, reflected and embedded by build.rs: per program its
//! SPIR-V, its reflected layout, and the struct a pass fills to bind it (see build.rs).
//! `ssao::interface`'s tests hold every module's push constants to the Rust struct.

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
