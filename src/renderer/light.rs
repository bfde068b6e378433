//! The light of the lit views: a directional sun (its direction and irradiance) with a
//! shadow map over the whole scene, and a uniform sky; and the per-frame block the lit
//! shaders read it from (glsl/include/lit.glsl).

use glam::{Mat4, Vec3, Vec4};

/// The sun and the sky. Radiometric units (whatever the scene's unit is): the sun is an
/// irradiance at normal incidence, the sky a radiance, so a diffuse surface of albedo `a`
/// returns `a * (sun * cos * shadow / pi + sky * visibility)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Towards the sun, world space (y up); need not be unit length.
    pub sun_direction: Vec3,
    /// RGB irradiance of the sun at normal incidence.
    pub sun: Vec3,
    /// RGB radiance of the sky, the same from every direction.
    pub sky: Vec3,
    /// What the composite multiplies the radiance by before tone mapping.
    pub exposure: f32,
}

impl Default for Light {
    /// A sun 50 degrees high, from 30 degrees round from +z towards +x; a sky a tenth as
    /// bright in irradiance (pi x 0.3 against 3), a little blue.
    fn default() -> Self {
        Light { sun_direction: Light::from_angles(50.0, 30.0), sun: Vec3::new(3.0, 2.85, 2.6), sky: Vec3::new(0.26, 0.3, 0.36), exposure: 1.0 }
    }
}

impl Light {
    /// The unit direction towards a sun `elevation` degrees above the horizon, `azimuth`
    /// degrees round from +z towards +x.
    pub fn from_angles(elevation_deg: f32, azimuth_deg: f32) -> Vec3 {
        let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
        Vec3::new(e.cos() * a.sin(), e.sin(), e.cos() * a.cos())
    }

    /// Refuses a light no frame can draw with.
    pub fn check(&self) -> Result<(), String> {
        if !(self.sun_direction.is_finite() && self.sun_direction.length_squared() > 1e-12) {
            return Err(format!("the sun's direction {} is not a direction", self.sun_direction));
        }
        let colour = |v: Vec3| v.is_finite() && v.min_element() >= 0.0;
        if !colour(self.sun) || !colour(self.sky) {
            return Err("the sun's and the sky's light must be finite and not negative".into());
        }
        if !(self.exposure.is_finite() && self.exposure > 0.0) {
            return Err(format!("the exposure {} is not a positive number", self.exposure));
        }
        Ok(())
    }
}

/// What the lit composite writes for a linear radiance `x` (already exposed): Narkowicz's
/// fit of the ACES curve, then sRGB encoding, as glsl/lit_composite.frag computes it.
pub fn display(x: f32) -> u8 {
    let t = ((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14)).clamp(0.0, 1.0);
    let s = if t <= 0.0031308 { t * 12.92 } else { 1.055 * t.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5) as u8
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

/// The per-frame block of glsl/include/lit.glsl, in its std430 layout.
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
