//! The BVH (obvhs's compressed wide BVH8) over a scene's triangles, primary rays with the
//! renderer's camera, and the AO integral per pixel, parallel over rows (rayon). An
//! alpha-masked triangle (glTF's alphaMode MASK) is hit only where its base colour's alpha
//! (factor times texture, bilinear from the texture's full resolution) reaches the cutoff:
//! elsewhere the ray goes on through it, as the depth passes cut it out. A camera's ray
//! (`seen`) sees a single-sided surface (glTF's doubleSided false) from its front alone, as
//! the depth pre-pass culls it; every other ray is stopped by either face, as by a solid.

use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use glam::{Mat4, Vec3};
use glam_bvh::Vec3A;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::cwbvh::CwBvh;
use obvhs::ray::{Ray, RayHit};
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use rayon::prelude::*;

use crate::scene::{Camera, Scene};

/// What a reference depends on besides the scene and camera.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TruthParams {
    pub width: u32,
    pub height: u32,
    /// The AO radius in scene units (metres times units per metre).
    pub radius: f32,
    /// Hemisphere rays per pixel.
    pub spp: u32,
}

/// A scene's triangles in a BVH.
pub struct Tracer {
    bvh: CwBvh,
    triangles: Vec<Triangle>,
    /// Origins move this far along the normal before hemisphere rays, against self-hits.
    offset_scale: f32,
    cutouts: Cutouts,
}

/// What the tracer cuts out of alpha-masked triangles.
struct Cutouts {
    /// Per triangle (the tracer's order): its entry in `masked`, or `NOT_MASKED`.
    of_triangle: Vec<u32>,
    /// Per triangle: whether its material is single-sided.
    single_sided: Vec<bool>,
    masked: Vec<MaskedTriangle>,
    /// The alpha channel of each masked material's base colour texture, level 0.
    alphas: Vec<Alpha>,
}

const NOT_MASKED: u32 = u32::MAX;

struct MaskedTriangle {
    uv: [[f32; 2]; 3],
    /// Into `Cutouts::alphas`, or None: the factor alone.
    alpha: Option<usize>,
    factor: f32,
    cutoff: f32,
}

struct Alpha {
    width: usize,
    height: usize,
    texels: Vec<u8>,
}

impl Alpha {
    /// Bilinear, repeating, as the GPU's sampler reads level 0.
    fn sample(&self, [u, v]: [f32; 2]) -> f32 {
        let (x, y) = (u * self.width as f32 - 0.5, v * self.height as f32 - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let wrap = |i: f32, n: usize| (i as i64).rem_euclid(n as i64) as usize;
        let texel = |xi: f32, yi: f32| f32::from(self.texels[wrap(yi, self.height) * self.width + wrap(xi, self.width)]) / 255.0;
        let top = texel(x0, y0) + (texel(x0 + 1.0, y0) - texel(x0, y0)) * fx;
        let bottom = texel(x0, y0 + 1.0) + (texel(x0 + 1.0, y0 + 1.0) - texel(x0, y0 + 1.0)) * fx;
        top + (bottom - top) * fy
    }
}

impl Cutouts {
    /// The masked triangles of `scene`, `order[i]` the scene triangle of tracer triangle `i`.
    fn new(scene: &Scene, order: &[u32]) -> Cutouts {
        let materials = scene.triangle_materials();
        let mut alphas = Vec::new();
        let mut alpha_of: Vec<(usize, usize)> = Vec::new();
        let mut masked = Vec::new();
        let single_sided = order.iter().map(|&t| scene.materials.get(materials[t as usize]).is_some_and(|m| !m.double_sided)).collect();
        let of_triangle = order
            .iter()
            .map(|&t| {
                let t = t as usize;
                let Some(m) = scene.materials.get(materials[t]).filter(|m| m.masked()) else { return NOT_MASKED };
                let alpha = m.base_texture.and_then(|i| {
                    if let Some(&(_, at)) = alpha_of.iter().find(|(s, _)| *s == i) {
                        return Some(at);
                    }
                    let texture = scene.textures.get(i)?;
                    let texels = texture.levels.first()?.chunks_exact(4).map(|c| c[3]).collect();
                    alphas.push(Alpha { width: texture.width as usize, height: texture.height as usize, texels });
                    alpha_of.push((i, alphas.len() - 1));
                    Some(alphas.len() - 1)
                });
                let corner = |k: usize| scene.uvs.get(scene.indices[t * 3 + k] as usize).copied().unwrap_or_default();
                masked.push(MaskedTriangle {
                    uv: [corner(0), corner(1), corner(2)],
                    alpha,
                    factor: m.base_colour[3],
                    cutoff: m.alpha_cutoff.unwrap_or(0.0),
                });
                (masked.len() - 1) as u32
            })
            .collect();
        Cutouts { of_triangle, single_sided, masked, alphas }
    }

    /// Whether tracer triangle `i` (corners `c`) is cut out at `p`.
    fn cut(&self, i: usize, c: [Vec3; 3], p: Vec3) -> bool {
        let Some(m) = self.masked.get(self.of_triangle[i] as usize) else { return false };
        let (b1, b2) = barycentrics(c, p);
        let b0 = 1.0 - b1 - b2;
        let uv = [0, 1].map(|k| m.uv[0][k] * b0 + m.uv[1][k] * b1 + m.uv[2][k] * b2);
        let alpha = m.alpha.map_or(1.0, |a| self.alphas[a].sample(uv));
        m.factor * alpha < m.cutoff
    }
}

/// The barycentrics (of corners 1 and 2) of `p` on the triangle `c`.
pub fn barycentrics(c: [Vec3; 3], p: Vec3) -> (f32, f32) {
    let (e1, e2, d) = (c[1] - c[0], c[2] - c[0], p - c[0]);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (d1, d2) = (d.dot(e1), d.dot(e2));
    let det = d11 * d22 - d12 * d12;
    if det.abs() < 1e-30 {
        return (0.0, 0.0);
    }
    ((d22 * d1 - d12 * d2) / det, (d11 * d2 - d12 * d1) / det)
}

fn v3a(v: Vec3) -> Vec3A {
    Vec3A::new(v.x, v.y, v.z)
}

fn v3(v: Vec3A) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// The closest hit of a ray: distance and triangle.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    pub t: f32,
    pub triangle: usize,
}

/// One pixel of a traced frame.
#[derive(Clone, Copy, Debug)]
pub struct PixelTruth {
    /// Linear view depth of the primary hit (None: the ray left the scene).
    pub view_z: Option<f32>,
    /// Reference obscurance, 1 = unoccluded (1 where the ray hit nothing).
    pub ao: f32,
}

impl Tracer {
    pub fn new(scene: &Scene) -> Tracer {
        let triangles: Vec<Triangle> = scene
            .indices
            .chunks_exact(3)
            .map(|t| Triangle {
                v0: v3a(scene.positions[t[0] as usize]),
                v1: v3a(scene.positions[t[1] as usize]),
                v2: v3a(scene.positions[t[2] as usize]),
            })
            .collect();
        // The medium preset: the slow one's better tree traced Sibenik's AO only 4% faster.
        let bvh = build_cwbvh_from_tris(&triangles, BvhBuildParams::medium_build(), &mut Duration::default());
        // The triangles in the BVH's order: a leaf's triangles are then adjacent in memory.
        let triangles = bvh.primitive_indices.iter().map(|&i| triangles[i as usize]).collect();
        let cutouts = Cutouts::new(scene, &bvh.primitive_indices);
        Tracer { bvh, triangles, offset_scale: scene.radius().max(1e-6) * 1e-6, cutouts }
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The corners of triangle `i` (the tracer's order, as hits name them).
    pub fn corners(&self, i: usize) -> [Vec3; 3] {
        let t = &self.triangles[i];
        [v3(t.v0), v3(t.v1), v3(t.v2)]
    }

    /// Which of the scene's triangles (its index list's order) triangle `i` is.
    pub fn scene_triangle(&self, i: usize) -> usize {
        self.bvh.primitive_indices[i] as usize
    }

    /// The offset a ray's origin needs along the normal, against hitting its own surface.
    pub fn origin_offset(&self) -> f32 {
        self.offset_scale
    }

    /// The closest hit along `dir` from `origin` within `t_max`, past cut-outs.
    pub fn closest(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<Hit> {
        self.first_hit(origin, dir, t_max, false)
    }

    /// As `closest`, for a camera's ray: past single-sided surfaces seen from behind too.
    pub fn seen(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<Hit> {
        self.first_hit(origin, dir, t_max, true)
    }

    fn first_hit(&self, origin: Vec3, dir: Vec3, t_max: f32, sided: bool) -> Option<Hit> {
        let ray = Ray::new(v3a(origin), v3a(dir), 0.0, t_max);
        let mut hit = RayHit::none();
        let found = self.bvh.ray_traverse(ray, &mut hit, |ray, id| {
            let t = self.triangles[id].intersect(ray);
            if t == f32::INFINITY {
                return t;
            }
            let one_sided = sided && self.cutouts.single_sided[id];
            // Most triangles are neither: their hits need no corners.
            if !one_sided && self.cutouts.of_triangle[id] == NOT_MASKED {
                return t;
            }
            let corners = self.corners(id);
            // A back face of a single-sided surface, or a cut-out, is no hit: the traversal
            // goes on to what lies behind.
            let behind = one_sided && (corners[1] - corners[0]).cross(corners[2] - corners[0]).dot(dir) > 0.0;
            if behind || self.cutouts.cut(id, corners, origin + dir * t) {
                return f32::INFINITY;
            }
            t
        });
        (found && hit.t < t_max).then_some(Hit { t: hit.t, triangle: hit.primitive_id as usize })
    }

    /// The unit geometric normal of `triangle`, facing against `toward` (a ray direction).
    pub fn facing_normal(&self, triangle: usize, toward: Vec3) -> Vec3 {
        let t = &self.triangles[triangle];
        let n = v3((t.v1 - t.v0).cross(t.v2 - t.v0)).normalize_or_zero();
        if n.dot(toward) > 0.0 {
            -n
        } else {
            n
        }
    }

    /// The obscurance at `p` with normal `n`: 1 - the mean falloff of `spp` cosine-weighted
    /// rays that hit within `radius`; `rotation` offsets the sequence (per pixel).
    pub fn ao_at(&self, p: Vec3, n: Vec3, radius: f32, spp: u32, rotation: (f32, f32)) -> f32 {
        let origin = p + n * (self.offset_scale + radius * 1e-4);
        let mut occlusion = 0.0f64;
        for i in 0..spp {
            let dir = cosine_direction(n, r2(i, rotation));
            if let Some(hit) = self.closest(origin, dir, radius) {
                occlusion += f64::from(1.0 - (hit.t * hit.t) / (radius * radius));
            }
        }
        (1.0 - occlusion / f64::from(spp.max(1))) as f32
    }

    /// Every pixel of a `params.width` x `params.height` frame of `camera`, with `progress`
    /// advanced per row; returns the pixels row by row and the rays traced per second.
    pub fn trace(&self, camera: &Camera, params: &TruthParams, progress: &indicatif::ProgressBar) -> (Vec<PixelTruth>, f64) {
        let (w, h) = (params.width, params.height);
        let rays = PrimaryRays::new(camera, w, h);
        let traced = AtomicU64::new(0);
        let start = Instant::now();
        let rows: Vec<Vec<PixelTruth>> = (0..h)
            .into_par_iter()
            .map(|y| {
                let row = (0..w)
                    .map(|x| {
                        let (origin, dir) = rays.ray(x, y);
                        let Some(hit) = self.seen(origin, dir, f32::INFINITY) else {
                            return PixelTruth { view_z: None, ao: 1.0 };
                        };
                        let p = origin + dir * hit.t;
                        let n = self.facing_normal(hit.triangle, dir);
                        let ao = self.ao_at(p, n, params.radius, params.spp, pixel_rotation(x, y));
                        PixelTruth { view_z: Some((p - camera.eye).dot(camera.forward.normalize())), ao }
                    })
                    .collect();
                traced.fetch_add(u64::from(w) * u64::from(params.spp + 1), Ordering::Relaxed);
                progress.inc(1);
                row
            })
            .collect();
        let rate = traced.load(Ordering::Relaxed) as f64 / start.elapsed().as_secs_f64().max(1e-9);
        (rows.into_iter().flatten().collect(), rate)
    }
}

/// The world-space ray of every pixel's centre, as the renderer projects it (view space x
/// right, y up, -z forward; image rows top to bottom): from the eye in perspective; in an
/// orthographic view parallel, from the pixel's point of the near plane (where the
/// rasterizer clips).
pub struct PrimaryRays {
    camera_to_world: Mat4,
    /// tan(fov/2) per axis, or the orthographic half extents.
    half_extent: (f32, f32),
    size: (f32, f32),
    /// The near plane of an orthographic view.
    ortho_near: Option<f32>,
}

impl PrimaryRays {
    pub fn new(camera: &Camera, width: u32, height: u32) -> PrimaryRays {
        let half_y = camera.half_extent_y();
        let aspect = width as f32 / height as f32;
        PrimaryRays {
            camera_to_world: camera.view().inverse(),
            half_extent: (half_y * aspect, half_y),
            size: (width as f32, height as f32),
            ortho_near: camera.ortho.map(|_| camera.near),
        }
    }

    /// The origin and unit direction of pixel (x, y)'s centre.
    pub fn ray(&self, x: u32, y: u32) -> (Vec3, Vec3) {
        let ndc_x = (x as f32 + 0.5) / self.size.0 * 2.0 - 1.0;
        let ndc_y = (y as f32 + 0.5) / self.size.1 * 2.0 - 1.0;
        let (px, py) = (ndc_x * self.half_extent.0, -ndc_y * self.half_extent.1);
        match self.ortho_near {
            Some(near) => (
                self.camera_to_world.transform_point3(Vec3::new(px, py, -near)),
                self.camera_to_world.transform_vector3(Vec3::NEG_Z).normalize(),
            ),
            None => (
                self.camera_to_world.transform_point3(Vec3::ZERO),
                self.camera_to_world.transform_vector3(Vec3::new(px, py, -1.0)).normalize(),
            ),
        }
    }
}

/// The R2 sequence (Roberts 2018), point `i`, rotated by `rotation` (Cranley-Patterson).
pub fn r2(i: u32, rotation: (f32, f32)) -> (f32, f32) {
    const G: f64 = 1.324_717_957_244_746;
    let (a1, a2) = (1.0 / G, 1.0 / (G * G));
    let i = f64::from(i);
    (((0.5 + a1 * i + f64::from(rotation.0)) % 1.0) as f32, ((0.5 + a2 * i + f64::from(rotation.1)) % 1.0) as f32)
}

/// A pixel's rotation of the sequence, from a hash of its coordinates (PCG).
pub fn pixel_rotation(x: u32, y: u32) -> (f32, f32) {
    let hash = |v: u32| {
        let state = v.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
        let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277_803_737);
        (word >> 22) ^ word
    };
    let a = hash(x.wrapping_mul(73_856_093) ^ y.wrapping_mul(19_349_663));
    let b = hash(a);
    (a as f32 / 4_294_967_296.0, b as f32 / 4_294_967_296.0)
}

/// A cosine-weighted direction about unit `n` for the point `(u1, u2)` of the unit square
/// (Malley: uniform on the disk, projected up to the hemisphere).
pub fn cosine_direction(n: Vec3, (u1, u2): (f32, f32)) -> Vec3 {
    let (t, b) = orthonormal_basis(n);
    let r = u1.sqrt();
    let phi = std::f32::consts::TAU * u2;
    t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt()
}

/// Two unit vectors completing `n` to an orthonormal basis (Duff et al. 2017).
fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3::new(b, sign + n.y * n.y * a, -n.y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sequence_is_deterministic_and_in_the_unit_square() {
        for i in 0..1000 {
            let (u, v) = r2(i, pixel_rotation(i, 7));
            assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v));
            assert_eq!((u, v), r2(i, pixel_rotation(i, 7)));
        }
        let n = Vec3::new(0.3, -0.5, 0.8).normalize();
        let (t, b) = orthonormal_basis(n);
        for (a, c) in [(t, b), (t, n), (b, n)] {
            assert!(a.dot(c).abs() < 1e-6);
        }
        assert!((t.length() - 1.0).abs() < 1e-6 && (b.length() - 1.0).abs() < 1e-6);
    }
}
