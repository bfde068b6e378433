//! The glTF loader on arbitrary bytes (a .gltf or a .glb, its external files missing):
//! it must return a scene or an error, never panic, hang or allocate without bound.
//!
//!     cargo +nightly fuzz run load ../tests/fuzz-regressions
//!
//! (The stable-Rust campaign in tests/fuzz.rs runs structure-aware mutations on every CI run.)
#![no_main]

use deinterleaved_ssao::scene::files::Files;
use deinterleaved_ssao::scene::{load::parse, LoadOptions};
use libfuzzer_sys::fuzz_target;

struct NoFiles;

impl Files for NoFiles {
    fn read(&self, path: &str, _len: u64) -> Result<Vec<u8>, String> {
        Err(format!("{path:?} is missing"))
    }
}

fuzz_target!(|data: &[u8]| {
    let options = LoadOptions { allow_outside: false, max_bytes: 64 << 20, max_triangles: 4_000_000, textures: true };
    let _ = parse(data, &NoFiles, &options);
});
