//! The light a scene is shown under: a directional sun and a uniform sky (the lit views
//! draw it, the ray tracer's bounce reference traces it).

use glam::Vec3;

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
