//! The lit views: the scene's base colour and emission under a shadowed sun and a uniform
//! sky, with the AO darkening the sky's light (a real renderer's ambient term), drawn after
//! the AO stage into the renderer's output. The renderer owns one when asked for it
//! (`Renderer::light`); the AO views and every measurement go without.
//!
//! A frame of the lit views: the shadow map (`shadow.rs`), then the scene pass over the
//! depth pre-pass's depth into radiance and albedo (`lit.rs`), and after the AO stage the
//! composite (`lit_composite.rs`). The radiance image holds the direct light, what the AO
//! stage's one bounce gathers (where it gathers one); the sky on a surface is not bounced,
//! since the screen's only stand-in for the sky it sees is its AO (docs/quality.md measures
//! why that is worse).

use std::sync::Arc;

use ash::vk;
use glam::{Mat4, Vec3};

use super::light::{sun_clip, Light, LightData};
use super::cutout::{self, Cutouts};
use super::lit::{DrawInputs, LitScenePass, ALBEDO_FORMAT, RADIANCE_FORMAT};
pub use super::lit_composite::LitView;
use super::lit_composite::LitCompositePass;
use super::shadow::{ShadowPass, SHADOW_MAP_SIZE};
use crate::error::{Error, Result};
use crate::projection::DepthDesc;
use crate::scene::{Animation, Scene};
use crate::vk::commands::CommandPool;
use crate::vk::memory::Sampler;
use crate::vk::pass::Geometry;
use crate::vk::record::Recorder;
use crate::vk::shader::Read;
use crate::vk::{upload, Buffer, Gpu, Image, ImageDesc};

/// The timer scopes of the lit views, in recording order.
pub const SHADOW_SCOPE: &str = "shadow map";
pub const LIT_SCENE_SCOPE: &str = "lit scene";
pub const LIT_COMPOSITE_SCOPE: &str = "lit composite";

/// Every timer scope of the lit views.
pub const LIT_SCOPES: [&str; 3] = [SHADOW_SCOPE, LIT_SCENE_SCOPE, LIT_COMPOSITE_SCOPE];

/// Where the scene is seen from this frame, and where its moving object stands.
pub struct LitFrame<'a> {
    pub light: &'a Light,
    pub view: Mat4,
    pub view_proj: Mat4,
    pub object: Mat4,
    pub orthographic: bool,
}

/// The lit views' passes and images. Fields drop in declaration order, images and buffers
/// before the sampler their pipelines keep.
pub struct Lighting {
    shadow: ShadowPass,
    scene: LitScenePass,
    composite: LitCompositePass,
    /// Position, normal and (u, v, material) of every vertex; the indices are the depth
    /// pre-pass's.
    vertices: Buffer,
    /// (first index, index count, key into `bindings`) of every draw, grouped by key: a
    /// draw binds and pushes only where its key differs from the last one's.
    draws: Vec<(u32, u32, usize)>,
    /// The draws that cast shadows, keyed 0 (still) and 1 (the moving object).
    shadow_draws: Vec<(u32, u32, usize)>,
    /// What the draws of each key share: whether they move, and their (base colour,
    /// emissive) textures, into `textures`.
    bindings: Vec<(bool, usize, usize)>,
    /// The scene's textures, then a white texel for what has none.
    textures: Vec<Image>,
    materials: Buffer,
    light: Buffer,
    radiance: Image,
    albedo: Image,
    bounds: (Vec3, Vec3),
    _sampler: Arc<Sampler>,
}

impl Lighting {
    /// The lit views of `scene` (textures as loaded) over a depth of `depth`'s format, at
    /// `size`, into an output of `output_format`.
    pub fn new(
        gpu: &Arc<Gpu>,
        pool: &CommandPool,
        (scene, animation): (&Scene, Option<&Animation>),
        depth: DepthDesc,
        (width, height): (u32, u32),
        output_format: vk::Format,
    ) -> Result<Lighting> {
        let sampler = Arc::new(Sampler::trilinear_repeat(gpu)?);
        let nearest = Arc::new(Sampler::nearest(gpu)?);
        let material_count = scene.materials.len();
        if material_count == 0 {
            return Err(Error::Usage("the scene has no materials (a loaded scene has glTF's default at least)".into()));
        }
        if material_count as u64 >= 1 << 24 {
            return Err(Error::Usage(format!("the scene has {material_count} materials; the lit views take fewer than 2^24")));
        }
        let vertices = cutout::surface_vertices(scene);
        let moving: Vec<bool> = (0..scene.draws.len()).map(|d| animation.is_some_and(|a| a.moves(d))).collect();
        // Masked draws cast theirs through the cut-outs (`DepthPass::cutouts`).
        let casts = |d: usize| !scene.materials[scene.draw_material(d)].blend && !cutout::masked(scene, d);
        let masked = (0..scene.draws.len()).any(|d| cutout::masked(scene, d));
        let shadow_draws = scene
            .draws
            .iter()
            .enumerate()
            .filter(|&(d, _)| casts(d))
            .map(|(d, r)| (r.first_index, r.index_count, usize::from(moving[d])))
            .collect();
        let textures = scene
            .textures
            .iter()
            .chain(std::iter::once(&cutout::white()))
            .map(|t| cutout::texture_image(gpu, pool, t, &t.name))
            .collect::<Result<Vec<_>>>()?;
        let white_texture = textures.len() - 1;
        let mut bindings = Vec::new();
        let mut draws: Vec<(u32, u32, usize)> = scene
            .draws
            .iter()
            .enumerate()
            .map(|(d, r)| {
                let m = scene.materials[scene.draw_material(d)];
                let key = (moving[d], m.base_texture.unwrap_or(white_texture), m.emissive_texture.unwrap_or(white_texture));
                let k = bindings.iter().position(|&b| b == key).unwrap_or_else(|| {
                    bindings.push(key);
                    bindings.len() - 1
                });
                (r.first_index, r.index_count, k)
            })
            .collect();
        // The order of the draws does not matter (an equal-depth test, no blending).
        draws.sort_by_key(|&(first, _, k)| (k, first));
        let factors: Vec<[f32; 4]> = scene
            .materials
            .iter()
            .flat_map(|m| {
                let cutoff = m.alpha_cutoff.unwrap_or(0.0);
                [m.base_colour, [m.emissive[0], m.emissive[1], m.emissive[2], cutoff]]
            })
            .collect();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let materials = upload::buffer(gpu, pool, "materials", bytemuck::cast_slice(&factors), storage)?;
        let light = Buffer::new(
            gpu,
            "light",
            std::mem::size_of::<LightData>() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER | vk::BufferUsageFlags::TRANSFER_DST,
            gpu_allocator::MemoryLocation::GpuOnly,
        )?;
        let (radiance, albedo) = targets(gpu, width, height)?;
        Ok(Lighting {

            shadow: ShadowPass::new(gpu, masked)?,
            scene: LitScenePass::new(gpu, depth, (&sampler, &nearest))?,
            composite: LitCompositePass::new(gpu, output_format, &nearest)?,
            vertices: upload::buffer(gpu, pool, "lit vertices", bytemuck::cast_slice(&vertices), vk::BufferUsageFlags::VERTEX_BUFFER)?,
            draws,
            shadow_draws,
            bindings,
            textures,
            materials,
            light,
            radiance,
            albedo,
            bounds: (scene.min, scene.max),
            _sampler: sampler,
        })
    }

    /// New radiance and albedo images for another size.
    pub fn resize(&mut self, gpu: &Arc<Gpu>, width: u32, height: u32) -> Result<()> {
        (self.radiance, self.albedo) = targets(gpu, width, height)?;
        Ok(())
    }

    /// Bytes of GPU memory the lit views hold beside the AO's.
    pub fn memory_bytes(&self) -> u64 {
        let images = self.textures.iter().chain([&self.shadow.map, &self.radiance, &self.albedo]);
        images.map(Image::memory_size).sum()
    }

    /// The light of this frame, then the shadow map and the scene pass over `depth` (the
    /// depth pre-pass's, as `indices` and `cutouts` are): before the AO stage, which does not
    /// read what they write.
    pub fn record_scene(&self, rec: &mut Recorder, (depth, indices, cutouts): (&Image, &Buffer, Option<&Cutouts>), f: &LitFrame) {
        let (clip, texel) = sun_clip(f.light.sun_direction, self.bounds, SHADOW_MAP_SIZE);
        let data = LightData::new(f.light, (clip, texel), f.view, f.orthographic);
        rec.update_buffer(&self.light, bytemuck::bytes_of(&data));
        let shadow_geometry = Geometry { vertices: &self.vertices, indices, draws: &self.shadow_draws };
        rec.scope(SHADOW_SCOPE, |rec| self.shadow.record(rec, &shadow_geometry, cutouts, (clip, f.object)));
        let inputs: Vec<DrawInputs> =
            self.bindings.iter().map(|&(_, b, e)| DrawInputs { base: &self.textures[b], emissive: &self.textures[e] }).collect();
        let pushes: Vec<[[f32; 16]; 2]> = self
            .bindings
            .iter()
            .map(|&(moving, _, _)| {
                let object = if moving { f.object } else { Mat4::IDENTITY };
                [(f.view_proj * object).to_cols_array(), object.to_cols_array()]
            })
            .collect();
        let geometry = Geometry { vertices: &self.vertices, indices, draws: &self.draws };
        rec.scope(LIT_SCENE_SCOPE, |rec| {
            self.scene.record(
                rec,
                depth,
                (&self.radiance, &self.albedo),
                &geometry,
                (&inputs, &pushes),
                (&self.shadow.map, &self.light, &self.materials),
            )
        });
    }

    /// The radiance the scene pass writes: the direct light, what a bounce gathers.
    pub fn radiance(&self) -> &Image {
        &self.radiance
    }

    /// The composite of `view` into `output`, after the AO stage wrote `ao` (its final AO,
    /// raised to `power` here) and, where it gathered one, `indirect` (the bounce).
    pub fn record_composite(&self, rec: &mut Recorder, (ao, indirect): (Read, Option<&Image>), output: &Image, (view, power): (LitView, f32)) {
        let inputs = (&self.radiance, &self.albedo, ao, indirect);
        rec.scope(LIT_COMPOSITE_SCOPE, |rec| self.composite.record(rec, inputs, &self.light, output, (power, view)));
    }
}

/// The radiance and albedo targets of the scene pass.
fn targets(gpu: &Arc<Gpu>, width: u32, height: u32) -> Result<(Image, Image)> {
    use vk::ImageUsageFlags as U;
    let usage = U::COLOR_ATTACHMENT | U::SAMPLED | U::TRANSFER_SRC;
    Ok((
        Image::new(gpu, ImageDesc::new("radiance", RADIANCE_FORMAT, width, height, usage))?,
        Image::new(gpu, ImageDesc::new("albedo", ALBEDO_FORMAT, width, height, usage))?,
    ))
}
