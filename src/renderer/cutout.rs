//! glTF's alphaMode MASK on the GPU: what every depth pass (the pre-pass, the far side, the
//! sun's shadow map) needs to cut an alpha-masked surface out (glsl/include/scene/
//! cutout.glsl): each masked draw's base colour texture, and per material its alpha factor
//! and cutoff. A scene without masked materials has none and draws as it always did.
//!
//! Masked draws are drawn after the opaque ones in the same rendering, by a pipeline of
//! their own: a `discard` in a shader costs every fragment it runs the early depth test, so
//! it runs only where a surface can have holes. Their vertices carry the texture coordinate
//! and the material (the lit views' layout, `SURFACE_VEC3S`).

use std::sync::Arc;

use ash::vk;

use crate::error::Result;
use crate::scene::{Scene, Texture};
use crate::shaders::scene_masked_frag;
use crate::vk::commands::CommandPool;
use crate::vk::pass::{Batch, Geometry, SceneColor, ScenePass};
use crate::vk::pipeline::Descriptor;
use crate::vk::record::Recorder;
use crate::vk::shader::{ShaderBindings, ShaderStage};
use crate::vk::sync::State;
use crate::vk::{upload, Buffer, Gpu, Image, ImageDesc};

/// Position, normal, (u, v, material) per vertex: what a masked draw reads.
pub const SURFACE_VEC3S: u32 = 3;

/// Every vertex of `scene` as position, normal (zero where the primitive has none) and
/// (u, v, material): each primitive has vertices of its own, so a vertex has its
/// triangle's material (exact as a float below 2^24).
pub fn surface_vertices(scene: &Scene) -> Vec<[f32; 3]> {
    let mut vertex_material = vec![0.0f32; scene.positions.len()];
    for (corners, &m) in scene.indices.chunks_exact(3).zip(&scene.triangle_materials()) {
        corners.iter().for_each(|&i| vertex_material[i as usize] = m as f32);
    }
    (0..scene.positions.len())
        .flat_map(|i| {
            let uv = scene.uvs.get(i).copied().unwrap_or_default();
            [scene.positions[i].to_array(), scene.normals[i].unwrap_or_default().to_array(), [uv[0], uv[1], vertex_material[i]]]
        })
        .collect()
}

/// One white texel: the texture of a factor alone.
pub fn white() -> Texture {
    Texture { name: "white".into(), width: 1, height: 1, levels: vec![vec![255; 4]] }
}

/// `t` with its mip chain as a sampled sRGB image, uploaded and ready for fragment shaders.
pub fn texture_image(gpu: &Arc<Gpu>, pool: &CommandPool, t: &Texture, name: &str) -> Result<Image> {
    use vk::ImageUsageFlags as U;
    let desc = ImageDesc::new(name, vk::Format::R8G8B8A8_SRGB, t.width, t.height, U::SAMPLED | U::TRANSFER_DST).levels(t.levels.len() as u32);
    let image = Image::new(gpu, desc)?;
    let levels: Vec<&[u8]> = t.levels.iter().map(Vec::as_slice).collect();
    upload::image_levels(gpu, pool, &image, &levels, State::FragmentSampled)?;
    Ok(image)
}

/// Whether draw `d` of `scene` is alpha-masked.
pub fn masked(scene: &Scene, d: usize) -> bool {
    scene.materials.get(scene.draw_material(d)).is_some_and(|m| m.masked())
}

/// The masked draws' textures and cutoffs, and the draws themselves grouped by what they
/// bind.
pub struct Cutouts {
    /// The masked materials' base colour textures, then a white texel for those without.
    textures: Vec<Image>,
    /// (alpha factor, cutoff, 0, 0) per material of the scene (cutoff 0: not masked).
    materials: Buffer,
    /// The `draw_key` of each key's draws, and their texture.
    keys: Vec<(usize, usize)>,
    /// The faces each key's draws cull where a pass honours `doubleSided`.
    sided_culls: Vec<vk::CullModeFlags>,
    /// (first index, index count, key) of every masked draw, grouped by key.
    draws: Vec<(u32, u32, usize)>,
}

impl Cutouts {
    /// The cut-outs of `scene`'s masked draws (`moves(d)`: whether draw `d` is the moving
    /// object's); None where the scene has none.
    pub fn new(gpu: &Arc<Gpu>, pool: &CommandPool, scene: &Scene, moves: &dyn Fn(usize) -> bool) -> Result<Option<Cutouts>> {
        let masked_draws: Vec<usize> = (0..scene.draws.len()).filter(|&d| masked(scene, d)).collect();
        if masked_draws.is_empty() {
            return Ok(None);
        }
        let mut textures = Vec::new();
        // (scene texture, its place in `textures`).
        let mut uploaded: Vec<(usize, usize)> = Vec::new();
        let mut upload = |t: &Texture| -> Result<usize> {
            textures.push(texture_image(gpu, pool, t, &format!("cut-out {}", t.name))?);
            Ok(textures.len() - 1)
        };
        let white_texture = upload(&white())?;
        let mut keys = Vec::new();
        let mut draws = Vec::with_capacity(masked_draws.len());
        for d in masked_draws {
            let material = &scene.materials[scene.draw_material(d)];
            let texture = match material.base_texture.and_then(|t| scene.textures.get(t).map(|texture| (t, texture))) {
                Some((t, texture)) => match uploaded.iter().find(|(s, _)| *s == t) {
                    Some(&(_, at)) => at,
                    None => {
                        let at = upload(texture)?;
                        uploaded.push((t, at));
                        at
                    }
                },
                None => white_texture,
            };
            let key = (draw_key(moves(d), material.double_sided), texture);
            let k = keys.iter().position(|&k| k == key).unwrap_or_else(|| {
                keys.push(key);
                keys.len() - 1
            });
            let r = scene.draws[d];
            draws.push((r.first_index, r.index_count, k));
        }
        draws.sort_by_key(|&(first, _, k)| (k, first));
        let factors: Vec<[f32; 4]> = scene.materials.iter().map(|m| [m.base_colour[3], m.alpha_cutoff.unwrap_or(0.0), 0.0, 0.0]).collect();
        let materials = upload::buffer(gpu, pool, "cut-outs", bytemuck::cast_slice(&factors), vk::BufferUsageFlags::STORAGE_BUFFER)?;
        let sided_culls = keys.iter().map(|&(key, _)| SIDED_CULLS[key]).collect();
        Ok(Some(Cutouts { textures, materials, keys, sided_culls, draws }))
    }

    /// The masked draws, keyed as `descriptors` and `pushes` are.
    pub fn draws(&self) -> &[(u32, u32, usize)] {
        &self.draws
    }

    /// What each key's draws bind (every masked pipeline's fragment shader includes
    /// glsl/include/scene/cutout.glsl alone, so they share one layout).
    pub fn descriptors(&self, rec: &mut Recorder) -> Vec<Vec<Descriptor>> {
        self.keys
            .iter()
            .map(|&(_, t)| {
                let bindings = scene_masked_frag::Bindings { base_tex: self.textures[t].sampled(), cutouts: self.materials.storage() };
                rec.declare(ShaderStage::Fragment, &bindings.uses())
            })
            .collect()
    }

    /// Bytes of GPU memory its textures hold.
    pub fn memory_bytes(&self) -> u64 {
        self.textures.iter().map(Image::memory_size).sum()
    }
}

/// The draw key of a draw that moves or not, of a single- or double-sided material: what
/// its push constants and, in a pass that honours `doubleSided`, its culling depend on.
pub fn draw_key(moving: bool, double_sided: bool) -> usize {
    usize::from(moving) + 2 * usize::from(double_sided)
}

/// The faces culled per `draw_key` where a pass honours `doubleSided`: a single-sided
/// surface is seen from its front alone, as glTF defines it.
const SIDED_CULLS: [vk::CullModeFlags; 4] =
    [vk::CullModeFlags::BACK, vk::CullModeFlags::BACK, vk::CullModeFlags::NONE, vk::CullModeFlags::NONE];

/// `pass` over `geometry` (its draws keyed by `draw_key`, pushing `still` or `moving`),
/// then, where `masked` is given, its pipeline over the cut-outs' draws of the same
/// vertices, in one rendering; `sided`: single-sided surfaces culled from behind, else
/// each pass's own culling.
pub fn record(
    rec: &mut Recorder,
    (depth, color): ((&Image, f32), Option<SceneColor>),
    (pass, geometry, [still, moving]): (&ScenePass, &Geometry, [&[u8]; 2]),
    (masked, sided): (Option<(&ScenePass, &Cutouts)>, bool),
) {
    let pushes = [still, moving, still, moving];
    let culls: &[vk::CullModeFlags] = if sided { &SIDED_CULLS } else { &[] };
    let Some((masked_pass, cutouts)) = masked else {
        pass.record(rec, depth, color, (geometry, &pushes, culls), &[]);
        return;
    };
    let descriptors = cutouts.descriptors(rec);
    let masked_pushes = cutouts.keys.iter().map(|&(key, _)| pushes[key]).collect::<Vec<_>>();
    let masked_culls: &[vk::CullModeFlags] = if sided { &cutouts.sided_culls } else { &[] };
    let geometry_masked = Geometry { draws: cutouts.draws(), ..*geometry };
    let then =
        [Batch { pass: masked_pass, geometry: geometry_masked, pushes: &masked_pushes, descriptors: &descriptors, culls: masked_culls }];
    pass.record(rec, depth, color, (geometry, &pushes, culls), &then);
}
