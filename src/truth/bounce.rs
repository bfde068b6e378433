//! The one-bounce reference: the diffuse light that reaches each pixel's surface after one
//! bounce off the scene, of the sun (through shadow rays) and the sky, with the albedo and
//! emission of the surface it bounced off (base-colour textures sampled there). Per pixel,
//! from the primary hit P: N cosine-weighted rays; a ray that hits Q brings Q's outgoing
//! radiance
//!
//! `L(Q) = albedo(Q) * (sun * max(n.s, 0) * visible(Q) / pi + sky * escapes(Q)) + emitted(Q)`,
//!
//! where `visible` is a shadow ray towards the sun and `escapes` one cosine-weighted ray from
//! Q that leaves the scene (so the sky's bounce is traced too, one path each), both passing
//! alpha-blended surfaces (glass lets light in, as the lit views' shadow map does); a ray from P that hits nothing
//! brings nothing: the sky seen directly is the lit view's sky x AO term, not a bounce. The
//! mean over the rays is the incident radiance averaged with the cosine (the irradiance over
//! pi): a diffuse P returns its albedo times it. Unbounded: every distance counts.

use glam::Vec3;
use rayon::prelude::*;

use super::tracer::{barycentrics, cosine_direction, pixel_rotation, r2, PrimaryRays, Tracer};
use crate::scene::material::srgb_to_linear_table;
use crate::scene::{Camera, Light, Material, Scene, Texture};

/// A shadow ray passes at most this many alpha-blended surfaces.
const MAX_BLENDED: usize = 8;

/// Each scene triangle's material and texture coordinates, in the scene's triangle order.
pub struct Surfaces<'a> {
    scene: &'a Scene,
    material: Vec<usize>,
    linear: [f32; 256],
}

impl<'a> Surfaces<'a> {
    pub fn new(scene: &'a Scene) -> Surfaces<'a> {
        let material = scene.triangle_materials();
        let linear = srgb_to_linear_table();
        Surfaces { scene, material, linear }
    }

    fn material(&self, triangle: usize) -> Material {
        self.scene.materials.get(self.material[triangle]).copied().unwrap_or_default()
    }

    /// The texture coordinate at barycentrics (b1, b2) of scene triangle `t`.
    fn uv(&self, t: usize, (b1, b2): (f32, f32)) -> [f32; 2] {
        let i = &self.scene.indices[t * 3..t * 3 + 3];
        let uv = |k: usize| self.scene.uvs.get(i[k] as usize).copied().unwrap_or_default();
        let (a, b, c) = (uv(0), uv(1), uv(2));
        let b0 = 1.0 - b1 - b2;
        [a[0] * b0 + b[0] * b1 + c[0] * b2, a[1] * b0 + b[1] * b1 + c[1] * b2]
    }

    /// Bilinear, repeating, in linear light, from level 0.
    fn sample(&self, texture: &Texture, [u, v]: [f32; 2]) -> Vec3 {
        let (w, h) = (texture.width as usize, texture.height as usize);
        let x = u * w as f32 - 0.5;
        let y = v * h as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let wrap = |i: f32, n: usize| (i as i64).rem_euclid(n as i64) as usize;
        let texel = |xi: f32, yi: f32| {
            let t = &texture.levels[0][(wrap(yi, h) * w + wrap(xi, w)) * 4..][..3];
            Vec3::new(self.linear[t[0] as usize], self.linear[t[1] as usize], self.linear[t[2] as usize])
        };
        let top = texel(x0, y0).lerp(texel(x0 + 1.0, y0), fx);
        let bottom = texel(x0, y0 + 1.0).lerp(texel(x0 + 1.0, y0 + 1.0), fx);
        top.lerp(bottom, fy)
    }

    /// The albedo and emission at barycentrics `b` of scene triangle `t`.
    fn shade(&self, t: usize, b: (f32, f32)) -> (Vec3, Vec3, bool) {
        let m = self.material(t);
        let uv = self.uv(t, b);
        let texture = |i: Option<usize>| i.and_then(|i| self.scene.textures.get(i)).map_or(Vec3::ONE, |tex| self.sample(tex, uv));
        let base = Vec3::new(m.base_colour[0], m.base_colour[1], m.base_colour[2]) * texture(m.base_texture);
        let emitted = Vec3::from(m.emissive) * texture(m.emissive_texture);
        (base, emitted, m.blend)
    }
}

/// What one bounce brings to a surface, per pixel.
pub struct BounceTracer<'a> {
    tracer: &'a Tracer,
    surfaces: Surfaces<'a>,
    light: Light,
    /// Distances in the scene: how far an origin moves off its surface.
    offset: f32,
}

impl<'a> BounceTracer<'a> {
    pub fn new(tracer: &'a Tracer, scene: &'a Scene, light: Light) -> BounceTracer<'a> {
        let offset = tracer.origin_offset() + scene.radius().max(1e-6) * 1e-5;
        BounceTracer { tracer, surfaces: Surfaces::new(scene), light, offset }
    }

    /// Whether a ray from `q` (normal `n`) along `dir` leaves the scene, passing
    /// alpha-blended surfaces (glass lets the sun and the sky in).
    fn escapes(&self, q: Vec3, n: Vec3, dir: Vec3) -> bool {
        let mut origin = q + n * self.offset;
        for _ in 0..MAX_BLENDED {
            let Some(hit) = self.tracer.closest(origin, dir, f32::INFINITY) else { return true };
            if !self.surfaces.material(self.tracer.scene_triangle(hit.triangle)).blend {
                return false;
            }
            origin += dir * (hit.t + self.offset);
        }
        false
    }

    /// The outgoing radiance of the surface the ray from `origin` along `dir` hits first,
    /// lit by the sun and (through the `sky_sample` direction) the sky; zero if it hits
    /// nothing.
    fn radiance_from(&self, origin: Vec3, dir: Vec3, sky_sample: (f32, f32)) -> Vec3 {
        let Some(hit) = self.tracer.closest(origin, dir, f32::INFINITY) else { return Vec3::ZERO };
        let q = origin + dir * hit.t;
        let n = self.tracer.facing_normal(hit.triangle, dir);
        let t = self.tracer.scene_triangle(hit.triangle);
        let (albedo, emitted, _) = self.surfaces.shade(t, barycentrics(self.tracer.corners(hit.triangle), q));
        let sun = self.light.sun_direction.normalize();
        let cos = n.dot(sun);
        let direct = if cos > 0.0 && self.escapes(q, n, sun) { self.light.sun * (cos / std::f32::consts::PI) } else { Vec3::ZERO };
        let sky = if self.escapes(q, n, cosine_direction(n, sky_sample)) { self.light.sky } else { Vec3::ZERO };
        albedo * (direct + sky) + emitted
    }

    /// The cosine-weighted mean radiance one bounce brings to `p` (normal `n`) over `spp`
    /// rays, the sequence rotated by `rotation`.
    pub fn indirect_at(&self, p: Vec3, n: Vec3, spp: u32, rotation: (f32, f32)) -> Vec3 {
        let origin = p + n * self.offset;
        // The sky rays take the sequence from another rotation, so that they do not follow
        // the first rays' directions.
        let sky_rotation = ((rotation.0 + 0.5) % 1.0, (rotation.1 + 0.25) % 1.0);
        let sum: Vec3 = (0..spp).map(|i| self.radiance_from(origin, cosine_direction(n, r2(i, rotation)), r2(i, sky_rotation))).sum();
        sum / spp.max(1) as f32
    }

    /// Every pixel of a `width` x `height` frame of `camera`, row by row (zero where the
    /// primary ray hits nothing); parallel over rows.
    pub fn trace(&self, camera: &Camera, (width, height): (u32, u32), spp: u32) -> Vec<Vec3> {
        let rays = PrimaryRays::new(camera, width, height);
        let rows: Vec<Vec<Vec3>> = (0..height)
            .into_par_iter()
            .map(|y| {
                (0..width)
                    .map(|x| {
                        let (origin, dir) = rays.ray(x, y);
                        let Some(hit) = self.tracer.seen(origin, dir, f32::INFINITY) else { return Vec3::ZERO };
                        let p = origin + dir * hit.t;
                        let n = self.tracer.facing_normal(hit.triangle, dir);
                        self.indirect_at(p, n, spp, pixel_rotation(x, y))
                    })
                    .collect()
            })
            .collect();
        rows.into_iter().flatten().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn barycentrics_of_the_corners_and_the_centre() {
        let c = [Vec3::ZERO, Vec3::X, Vec3::Y];
        assert_eq!(barycentrics(c, Vec3::X), (1.0, 0.0));
        assert_eq!(barycentrics(c, Vec3::Y), (0.0, 1.0));
        let (b1, b2) = barycentrics(c, Vec3::new(1.0 / 3.0, 1.0 / 3.0, 0.0));
        assert!((b1 - 1.0 / 3.0).abs() < 1e-6 && (b2 - 1.0 / 3.0).abs() < 1e-6);
    }
}
