//! The build script's parts under test: discovery of the GLSL programs, the interface
//! include written from the declarations the crate shares with its shaders, the reflection
//! of SPIR-V, and the Rust it generates (build/*.rs, each with its own tests). The shaderc
//! compile itself is tested by the build: a shader error fails it.

#[path = "../build/discover.rs"]
mod discover;
#[path = "../build/generate.rs"]
mod generate;
#[path = "../build/interface.rs"]
mod interface;
#[path = "../build/reflect.rs"]
mod reflect;

/// The build found every program under glsl/: the crate embeds one module per stage file.
#[test]
fn every_program_under_glsl_is_found() -> std::io::Result<()> {
    let glsl = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("glsl");
    let programs = discover::sorted_files(&glsl, |p| discover::stage_of(p).is_some())?;
    assert!(programs.len() >= 10, "{programs:?}");
    assert!(programs.iter().any(|p| discover::file_name(p) == "deinterleave.frag"));
    Ok(())
}
