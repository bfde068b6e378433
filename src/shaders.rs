//! Every shader of `glsl/`, compiled, reflected and embedded by build.rs: per program its
//! SPIR-V, its reflected layout, and the struct a pass fills to bind it (see build.rs).

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

#[cfg(test)]
mod tests {
    /// Every full-screen and compute pass of the renderer shares one push-constant block
    /// (glsl/include/common.glsl, `ssao::PassConstants`); the depth pre-pass's vertex
    /// shaders have their own (one matrix; with G-buffer normals two, and a fragment shader
    /// of none).
    #[test]
    fn every_push_constant_block_is_the_pass_constants() {
        let pass = std::mem::size_of::<crate::ssao::PassConstants>() as u32;
        for shader in super::ALL {
            let expected = match shader.name {
                "scene.vert" => 64,
                "scene_gbuffer.vert" => 128,
                "scene_gbuffer.frag" => 0,
                "fullscreen.vert" | "layered.vert" => 0,
                _ => pass,
            };
            assert_eq!(shader.push_constant_bytes, expected, "{}", shader.name);
        }
    }
}
