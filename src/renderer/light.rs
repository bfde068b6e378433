//! The light of the lit views on the GPU: the sun's shadow map transform, the per-frame
//! block the lit shaders read (glsl/include/lit.glsl), and the display transform the
//! composite applies.

use glam::{Mat4, Vec3, Vec4};

pub use crate::scene::Light;

/// What the lit composite writes for a linear radiance `x` (already exposed): Narkowicz's
/// fit of the ACES curve, then sRGB encoding, as glsl/lit_composite.frag computes it.
pub fn display(x: f32) -> u8 {
    crate::scene::material::linear_to_srgb(((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0))
}

/// The shadow map's clip transform for a sun in `direction` over a scene within `min`..`max`:
/// an orthographic view that holds the whole bounding sphere, depth 0 nearest the sun; and
/// the world size of one of its `size` texels.
pub fn sun_clip(direction: Vec3, (min, max): (Vec3, Vec3), size: u32) -> (Mat4, f32) {
    let centre = (min + max) * 0.5;
    let radius = ((max - min).length() * 0.5).max(1e-3);
    let d = direction.normalize();
    let up = if d.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let view = Mat4::look_at_rh(centre + d * (2.0 * radius), centre, up);
    let projection = Mat4::orthographic_rh(-radius, radius, -radius, radius, radius * 0.5, radius * 3.5);
    (projection * view, 2.0 * radius / size as f32)
}

/// The per-frame uniform block of glsl/include/lit.glsl, in its std140 layout.
#[repr(C)]
#[derive(Clone, Copy, Debug, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LightData {
    pub sun_clip: [f32; 16],
    pub sun_direction: [f32; 4],
    pub sun_irradiance: [f32; 4],
    pub sky_radiance: [f32; 4],
    pub eye: [f32; 4],
    pub eye_forward: [f32; 4],
}

impl LightData {
    /// `light` seen from `view` (orthographic or not), with its shadow map's transform.
    pub fn new(light: &Light, (sun_clip, texel): (Mat4, f32), view: Mat4, orthographic: bool) -> LightData {
        let world = view.inverse();
        let eye = world.transform_point3(Vec3::ZERO);
        let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
        LightData {
            sun_clip: sun_clip.to_cols_array(),
            sun_direction: light.sun_direction.normalize().extend(texel).to_array(),
            sun_irradiance: light.sun.extend(light.exposure).to_array(),
            sky_radiance: light.sky.extend(0.0).to_array(),
            eye: eye.extend(if orthographic { 1.0 } else { 0.0 }).to_array(),
            eye_forward: Vec4::from((forward, 0.0)).to_array(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sun_clip_holds_the_whole_scene_nearest_the_sun_at_depth_zero() {
        let (min, max) = (Vec3::new(-3.0, 0.0, -2.0), Vec3::new(5.0, 4.0, 6.0));
        let d = Light::from_angles(40.0, 120.0);
        let (clip, _) = sun_clip(d, (min, max), 1024);
        for corner in 0..8 {
            let p = Vec3::new(
                if corner & 1 == 0 { min.x } else { max.x },
                if corner & 2 == 0 { min.y } else { max.y },
                if corner & 4 == 0 { min.z } else { max.z },
            );
            let ndc = clip.project_point3(p);
            assert!(ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && (0.0..=1.0).contains(&ndc.z), "{p} -> {ndc}");
        }
        let centre = (min + max) * 0.5;
        assert!(clip.project_point3(centre + d).z < clip.project_point3(centre).z);
    }
}
