//! What the lit views shade with: each draw's base colour and emissive, as factors and, when
//! the scene is loaded with `LoadOptions::textures`, as decoded textures with their mip
//! chains; and what every depth pass cuts out: glTF's alphaMode MASK (the base colour's
//! alpha against alphaCutoff), whose base colour textures are decoded whatever the options
//! say, since the AO needs them too. Nothing else of glTF's material model is read: metal,
//! roughness, normal maps, occlusion maps and blending are left out (a diffuse surface is
//! what the AO and its bounce assume; a BLEND surface is drawn opaque and casts no shadow),
//! and each is named once in the loader's warnings.
//!
//! Images are read with the same rules as buffers (inside the scene's folder, within its byte
//! budget) and decoded by the `image` crate (PNG and JPEG) under its size limits, so a hostile
//! image is one clear error naming it.

use gltf::json::validation::Checked;
use gltf::json::Root;

use super::files::{parse_uri, Files, Source};

/// Textures wider or taller than this are refused (the largest Vulkan guarantees is 4096;
/// every desktop driver takes 16384).
pub const MAX_TEXTURE_SIZE: u32 = 16384;

/// A surface's diffuse colour and its emitted light, linear RGB.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// glTF's baseColorFactor (its alpha counts where the material is masked).
    pub base_colour: [f32; 4],
    /// Which of `Scene::textures` multiplies it, if any (sampled with TEXCOORD_0).
    pub base_texture: Option<usize>,
    /// emissiveFactor times KHR_materials_emissive_strength.
    pub emissive: [f32; 3],
    pub emissive_texture: Option<usize>,
    /// alphaMode BLEND (glass): drawn opaque, but it casts no shadow.
    pub blend: bool,
    /// alphaMode MASK's alphaCutoff: where the base colour's alpha (factor times texture)
    /// is below it, the surface is not there, for every depth pass and the ray tracers.
    pub alpha_cutoff: Option<f32>,
    /// glTF's doubleSided: where false the depth pre-pass culls the surface's back faces
    /// and the tracer's camera rays pass them, as glTF defines it; every other pass (the
    /// far side, the shadow map, the rays of the AO and the bounce) meets both faces, as
    /// it would a solid.
    pub double_sided: bool,
}

impl Material {
    /// Whether the surface has holes cut in it (alphaMode MASK with a cutoff above 0).
    pub fn masked(&self) -> bool {
        self.alpha_cutoff.is_some_and(|c| c > 0.0)
    }
}

impl Default for Material {
    /// glTF's default material: white, emitting nothing.
    fn default() -> Self {
        Material {
            base_colour: [1.0; 4],
            base_texture: None,
            emissive: [0.0; 3],
            emissive_texture: None,
            blend: false,
            alpha_cutoff: None,
            double_sided: false,
        }
    }
}

/// An sRGB-encoded RGBA8 texture and its mip chain, level k `max(1, size >> k)`.
#[derive(Clone, Debug)]
pub struct Texture {
    /// The image's name or URI, for messages.
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// Tightly packed RGBA8 texels of every level, level 0 first.
    pub levels: Vec<Vec<u8>>,
}

/// The base colour texture, as messages name it.
const BASE: &str = "base colour";

/// Every material of `root` (in its order) and, with `decode`, the textures they use;
/// `budget` bounds the bytes of images read and decoded together. Warnings name what is
/// left out.
pub fn load(
    root: &Root,
    buffers: &[Vec<u8>],
    files: &dyn Files,
    decode: bool,
    budget: u64,
    warnings: &mut Vec<String>,
) -> Result<(Vec<Material>, Vec<Texture>), String> {
    let mut textures = Textures { root, buffers, files, budget, decoded: Vec::new(), of_image: Vec::new() };
    let mut unsupported = Vec::new();
    let mut materials = Vec::with_capacity(root.materials.len());
    for (i, m) in root.materials.iter().enumerate() {
        let pbr = &m.pbr_metallic_roughness;
        if m.normal_texture.is_some() {
            unsupported.push("normal maps");
        }
        if m.occlusion_texture.is_some() {
            unsupported.push("occlusion maps");
        }
        if pbr.metallic_factor.0 > 0.0 || pbr.metallic_roughness_texture.is_some() {
            unsupported.push("metal and roughness");
        }
        use gltf::json::material::AlphaMode;
        let blend = matches!(m.alpha_mode, Checked::Valid(AlphaMode::Blend));
        if blend {
            unsupported.push("blending (drawn opaque; blended surfaces cast no shadow)");
        }
        let alpha_cutoff = match m.alpha_mode {
            Checked::Valid(AlphaMode::Mask) => {
                // glTF's default cutoff is 0.5.
                let cutoff = m.alpha_cutoff.map_or(0.5, |c| c.0);
                if !(cutoff.is_finite() && cutoff >= 0.0) {
                    return Err(format!("material {i} has an alphaCutoff of {cutoff}, not a finite, non-negative number"));
                }
                Some(cutoff)
            }
            _ => None,
        };
        let strength = m.extensions.as_ref().and_then(|e| e.emissive_strength.as_ref()).map_or(1.0, |s| s.emissive_strength.0);
        let finite = |v: &[f32]| v.iter().all(|x| x.is_finite() && *x >= 0.0);
        let base_colour = pbr.base_color_factor.0;
        let emissive = m.emissive_factor.0.map(|e| e * strength);
        if !finite(&base_colour) || !finite(&emissive) {
            return Err(format!("material {i} has a colour factor that is not a finite, non-negative number"));
        }
        let mut texture = |info: &Option<gltf::json::texture::Info>, what: &str| -> Result<Option<usize>, String> {
            let Some(info) = info else { return Ok(None) };
            if info.tex_coord != 0 {
                warnings.push(format!("material {i}: its {what} texture uses TEXCOORD_{}; only TEXCOORD_0 is read, so it is left out", info.tex_coord));
                return Ok(None);
            }
            // A masked surface's holes are in its base colour's alpha: every pass needs them.
            if !(decode || alpha_cutoff.is_some() && what == BASE) {
                return Ok(None);
            }
            textures.get(info.index.value()).map(Some).map_err(|e| format!("material {i}'s {what} texture: {e}"))
        };
        let base_texture = texture(&pbr.base_color_texture, BASE)?;
        let emissive_texture = texture(&m.emissive_texture, "emissive")?;
        let double_sided = m.double_sided;
        materials.push(Material { base_colour, base_texture, emissive, emissive_texture, blend, alpha_cutoff, double_sided });
    }
    unsupported.sort_unstable();
    unsupported.dedup();
    // Only the lit views shade: a look at the AO alone has nothing to say of materials.
    if decode && !unsupported.is_empty() {
        warnings.push(format!("materials: {} are not shaded (a diffuse surface is)", unsupported.join(", ")));
    }
    Ok((materials, textures.decoded))
}

/// The textures decoded so far, each image once.
struct Textures<'a> {
    root: &'a Root,
    buffers: &'a [Vec<u8>],
    files: &'a dyn Files,
    budget: u64,
    decoded: Vec<Texture>,
    /// (image index, its place in `decoded`).
    of_image: Vec<(usize, usize)>,
}

impl Textures<'_> {
    /// The decoded texture of glTF texture `index`.
    fn get(&mut self, index: usize) -> Result<usize, String> {
        let t = self.root.textures.get(index).ok_or_else(|| format!("texture {index} does not exist"))?;
        let image = t.source.value();
        if let Some(&(_, at)) = self.of_image.iter().find(|(i, _)| *i == image) {
            return Ok(at);
        }
        let texture = self.decode(image).map_err(|e| format!("image {image}: {e}"))?;
        self.decoded.push(texture);
        self.of_image.push((image, self.decoded.len() - 1));
        Ok(self.decoded.len() - 1)
    }

    fn decode(&mut self, index: usize) -> Result<Texture, String> {
        let image = self.root.images.get(index).ok_or("does not exist")?;
        let name = image.name.clone().or_else(|| image.uri.clone().filter(|u| !u.starts_with("data:"))).unwrap_or(format!("image {index}"));
        let bytes = match (&image.uri, image.buffer_view) {
            (Some(uri), _) => match parse_uri(uri, self.budget)? {
                Source::Data(bytes) => bytes,
                Source::File(path) => self.files.read_all(&path, self.budget)?,
            },
            (None, Some(view)) => view_bytes(self.root, self.buffers, view.value())?.to_vec(),
            (None, None) => return Err("has neither a URI nor a buffer view".into()),
        };
        self.budget = self.budget.saturating_sub(bytes.len() as u64);
        let mut reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
            .with_guessed_format()
            .map_err(|e| format!("{name}: cannot read it: {e}"))?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_TEXTURE_SIZE);
        limits.max_image_height = Some(MAX_TEXTURE_SIZE);
        limits.max_alloc = Some(self.budget);
        reader.limits(limits);
        let decoded = reader.decode().map_err(|e| format!("{name}: cannot decode it (PNG and JPEG are read): {e}"))?.to_rgba8();
        let (width, height) = decoded.dimensions();
        let levels = mip_chain(width, height, decoded.into_raw());
        let bytes: u64 = levels.iter().map(|l| l.len() as u64).sum();
        if bytes > self.budget {
            return Err(format!("{name}: its {width}x{height} texels are more than the scene's budget has left"));
        }
        self.budget -= bytes;
        Ok(Texture { name, width, height, levels })
    }
}

/// The bytes of buffer view `view`, checked against its buffer.
fn view_bytes<'a>(root: &Root, buffers: &'a [Vec<u8>], view: usize) -> Result<&'a [u8], String> {
    let v = root.buffer_views.get(view).ok_or_else(|| format!("names buffer view {view}, which does not exist"))?;
    let buffer = buffers.get(v.buffer.value()).ok_or_else(|| format!("buffer view {view} names a buffer that does not exist"))?;
    let start = v.byte_offset.map_or(0, |o| o.0);
    let end = start.checked_add(v.byte_length.0).filter(|&e| e <= buffer.len() as u64);
    let end = end.ok_or_else(|| format!("buffer view {view} lies outside its buffer"))?;
    Ok(&buffer[start as usize..end as usize])
}

/// sRGB byte to linear, as a table (256 entries).
pub fn srgb_to_linear_table() -> [f32; 256] {
    std::array::from_fn(|i| {
        let c = i as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    })
}

/// Linear light in 0..1 to an sRGB byte.
pub fn linear_to_srgb(c: f32) -> u8 {
    let s = if c <= 0.0031308 { c * 12.92 } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    (s * 255.0 + 0.5).clamp(0.0, 255.0) as u8
}

/// Level 0 and every smaller level down to 1x1, each texel the mean of the 2x2 (or, at an
/// odd edge, 1x2 / 2x1) it covers, colour averaged in linear light, alpha as it is. Made on
/// the CPU: a blit chain would need linear-filter blits of the sRGB format, which not every
/// driver has.
pub fn mip_chain(width: u32, height: u32, level0: Vec<u8>) -> Vec<Vec<u8>> {
    let table = srgb_to_linear_table();
    let mut levels = vec![level0];
    let (mut w, mut h) = (width as usize, height as usize);
    while w > 1 || h > 1 {
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let src = &levels[levels.len() - 1];
        let mut dst = vec![0u8; nw * nh * 4];
        for y in 0..nh {
            for x in 0..nw {
                let xs = [(2 * x).min(w - 1), (2 * x + 1).min(w - 1)];
                let ys = [(2 * y).min(h - 1), (2 * y + 1).min(h - 1)];
                let mut sum = [0.0f32; 4];
                for &sy in &ys {
                    for &sx in &xs {
                        let t = &src[(sy * w + sx) * 4..][..4];
                        for c in 0..3 {
                            sum[c] += table[t[c] as usize];
                        }
                        sum[3] += f32::from(t[3]);
                    }
                }
                let out = &mut dst[(y * nw + x) * 4..][..4];
                for c in 0..3 {
                    out[c] = linear_to_srgb(sum[c] / 4.0);
                }
                out[3] = (sum[3] / 4.0 + 0.5) as u8;
            }
        }
        levels.push(dst);
        (w, h) = (nw, nh);
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mip_chain_reaches_one_texel_and_averages_in_linear_light() {
        // Black and white stripes: their mean is 0.5 in linear light, 188 in sRGB.
        let (w, h) = (4u32, 3u32);
        let level0: Vec<u8> = (0..w * h).flat_map(|i| if i % 2 == 0 { [0, 0, 0, 255] } else { [255, 255, 255, 255] }).collect();
        let levels = mip_chain(w, h, level0);
        let sizes: Vec<usize> = levels.iter().map(Vec::len).collect();
        assert_eq!(sizes, [48, 8, 4]);
        assert_eq!(&levels[1][..4], &[188, 188, 188, 255]);
    }
}
