//! The shader interface: the constants the passes and their GLSL share and the push-constant
//! block (`PassConstants`), declared once in `interface_constants.rs`. build.rs writes the
//! same declaration out as `interface.glsl`, which `glsl/include/common.glsl` includes, and
//! reflects every compiled module's push-constant members, so a test holds each member's
//! offset to the Rust struct's (`tests::every_push_constant_member_is_where_rust_puts_it`).

/// A GLSL type of the push-constant block as the Rust struct holds it.
macro_rules! rust_type {
    (float) => {
        f32
    };
    (int) => {
        i32
    };
    (vec2) => {
        [f32; 2]
    };
    (vec4) => {
        [f32; 4]
    };
    (ivec2) => {
        [i32; 2]
    };
    (ivec4) => {
        [i32; 4]
    };
    (mat4) => {
        [[f32; 4]; 4]
    };
    (parameters) => {
        super::params::GpuParameters
    };
}

/// The crate's side of the declaration: a `pub const` per constant, the push-constant
/// struct, and its members' byte offsets.
macro_rules! shader_interface {
    (
        constants { $( $(#[doc = $cdoc:literal])* $name:ident : $ty:ty = $value:literal; )* }
        $(#[doc = $pdoc:literal])*
        push_constants $push:ident { $( $(#[doc = $fdoc:literal])* $field:ident : $glsl:ident, )* }
        $(#[doc = $bdoc:literal])*
        buffer $buf:ident { $( $(#[doc = $bfdoc:literal])* $bfield:ident : $bglsl:ident, )* }
    ) => {
        $( $(#[doc = $cdoc])* pub const $name: $ty = $value; )*

        $(#[doc = $pdoc])*
        ///
        /// `#[repr(C)]` with the GLSL block's std430 offsets (held to them by a test).
        #[repr(C)]
        #[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $push { $( $(#[doc = $fdoc])* pub $field: rust_type!($glsl), )* }

        /// Every member of the push-constant block with its byte offset, in block order.
        pub const PUSH_MEMBERS: &[(&str, usize)] = &[$( (stringify!($field), std::mem::offset_of!($push, $field)), )*];

        $(#[doc = $bdoc])*
        ///
        /// `#[repr(C)]`: its members are all 16-byte aligned, where std140 puts them too.
        #[repr(C)]
        #[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct $buf { $( $(#[doc = $bfdoc])* pub $bfield: rust_type!($bglsl), )* }

        /// Every member of the buffer struct with its byte offset, in order.
        pub const BUFFER_MEMBERS: &[(&str, usize)] = &[$( (stringify!($bfield), std::mem::offset_of!($buf, $bfield)), )*];
    };
}

include!("interface_constants.rs");

/// The push-constant block every full-screen and compute pass shares fits the 128 bytes
/// every Vulkan device guarantees (`maxPushConstantsSize`): a member that would not fit
/// fails the build here, not a device at pipeline creation.
const _: () = assert!(std::mem::size_of::<PassConstants>() <= 128, "PassConstants exceeds the 128 guaranteed push-constant bytes");

impl super::estimator::Estimator {
    /// The specialisation constant that builds an AO pass for it.
    pub(crate) fn constant(self) -> (u32, u32) {
        use super::estimator::Estimator;
        let value = match self {
            Estimator::Disk => ESTIMATOR_DISK,
            Estimator::Gtao => ESTIMATOR_GTAO,
            Estimator::Bitmask => ESTIMATOR_BITMASK,
        };
        (ESTIMATOR_CONSTANT_ID, value as u32)
    }
}

/// The specialisation constant that builds an AO pass to read a far side (or not).
pub(crate) fn far_side_constant(far_side: bool) -> (u32, u32) {
    (FAR_SIDE_CONSTANT_ID, u32::from(far_side))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every full-screen and compute pass shares the one push-constant block; the depth
    /// pre-pass's vertex shaders have their own (one matrix; with G-buffer normals or motion
    /// vectors two, and fragment shaders of none but where they cut masked surfaces out, which
    /// declare their vertex shader's); so do the lit views' (two matrices per
    /// draw, `renderer::lighting`; the composite's power, view and whether a bounce was
    /// gathered, `renderer::lit_composite`).
    #[test]
    fn every_push_constant_member_is_where_rust_puts_it() {
        let size = std::mem::size_of::<PassConstants>() as u32;
        for shader in crate::shaders::ALL {
            let own = match shader.name {
                "scene.vert" | "scene_masked.vert" | "scene_masked.frag" => Some(64),
                "scene_gbuffer.vert" | "scene_velocity.vert" | "lit_scene.vert" | "lit_scene.frag" => Some(128),
                "scene_gbuffer_masked.vert" | "scene_velocity_masked.vert" | "scene_gbuffer_masked.frag" | "scene_velocity_masked.frag" => {
                    Some(128)
                }
                "lit_composite.frag" => Some(12),
                "scene_gbuffer.frag" | "scene_velocity.frag" | "fullscreen.vert" | "layered.vert" => Some(0),
                _ => None,
            };
            match own {
                Some(bytes) => assert_eq!(shader.push_constant_bytes, bytes, "{}", shader.name),
                None => {
                    assert_eq!(shader.push_constant_bytes, size, "{}", shader.name);
                    let reflected: Vec<(&str, usize)> = shader.push_constant_members.iter().map(|&(n, o)| (n, o as usize)).collect();
                    assert_eq!(reflected, flattened(), "{}: the Push block's members and offsets", shader.name);
                }
            }
        }
    }

    /// `PUSH_MEMBERS` with the parameters' struct replaced by its members, as the GLSL block
    /// has them.
    fn flattened() -> Vec<(&'static str, usize)> {
        let params = std::mem::offset_of!(PassConstants, params);
        PUSH_MEMBERS
            .iter()
            .flat_map(|&(name, offset)| match name {
                "params" => super::super::params::GpuParameters::MEMBERS.iter().map(|&(m, o)| (m, params + o)).collect(),
                _ => vec![(name, offset)],
            })
            .collect()
    }

    /// std140 places a vec4, ivec4 or mat4 member at the next multiple of 16 bytes: where
    /// `#[repr(C)]` places arrays of four 4-byte scalars that follow one another.
    #[test]
    fn the_history_data_is_laid_out_as_std140() {
        let mut end = 0;
        for &(name, offset) in BUFFER_MEMBERS {
            assert_eq!(offset, end, "{name}");
            end = offset + if name == "reproject" { 64 } else { 16 };
        }
        assert_eq!(std::mem::size_of::<TemporalData>(), end);
    }

    #[test]
    fn the_workgroup_ids_are_the_pipelines() {
        assert_eq!([WORKGROUP_X_CONSTANT_ID, WORKGROUP_Y_CONSTANT_ID], crate::vk::pipeline::WORKGROUP_CONSTANT_IDS);
    }
}
