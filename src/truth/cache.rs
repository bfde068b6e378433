//! References cached on disk, keyed by everything they depend on (the scene's triangles, the
//! camera, size, radius, rays per pixel and the tracer's version; with alpha-masked
//! materials, their cutoffs, alpha factors, textures and the texture coordinates): a raw f32
//! file and a JSON header, so a `quality` run after the first traces nothing.

use std::path::{Path, PathBuf};
use std::time::Instant;

use sha2::{Digest, Sha256};

use glam::Vec3;

use super::bounce::BounceTracer;
use super::tracer::{Tracer, TruthParams};
use crate::error::{Error, Result};
use crate::scene::{Camera, Light, Scene};

/// Bump when the tracer's output changes, so that older cached references are not reused.
const TRACER_VERSION: u32 = 2;
/// As `TRACER_VERSION`, for the one-bounce tracer.
const BOUNCE_VERSION: u32 = 2;

/// A traced reference frame.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Truth {
    pub params: TruthParams,
    pub camera: Camera,
    /// Reference obscurance per pixel, row by row (1 where the primary ray hit nothing).
    #[serde(skip)]
    pub ao: Vec<f32>,
    /// Linear view depth of the primary hit, NaN where it hit nothing.
    #[serde(skip)]
    pub view_z: Vec<f32>,
    /// Rays (primary and hemisphere) per second, all cores together, when it was traced.
    pub rays_per_second: f64,
    pub seconds: f64,
    pub threads: usize,
}

impl Truth {
    /// Whether pixel `i`'s primary ray hit the scene (only those count in a comparison).
    pub fn covered(&self, i: usize) -> bool {
        !self.view_z[i].is_nan()
    }
}

/// Where references are cached: `$DSSAO_TRUTH_CACHE`, else beside the build cache.
pub fn cache_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("DSSAO_TRUTH_CACHE") {
        return PathBuf::from(dir);
    }
    let home = std::env::var_os("HOME").map(PathBuf::from).unwrap_or_else(std::env::temp_dir);
    home.join(".cache/deinterleaved-ssao/truth")
}

fn key(scene: &Scene, camera: &Camera, params: &TruthParams) -> String {
    let mut h = Sha256::new();
    h.update(TRACER_VERSION.to_le_bytes());
    h.update(bytemuck::cast_slice::<f32, u8>(&scene.positions.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>()));
    h.update(bytemuck::cast_slice::<u32, u8>(&scene.indices));
    // A scene without cut-outs keeps the key it had before the tracer cut any.
    if scene.materials.iter().any(crate::scene::Material::masked) {
        hash_surfaces(&mut h, scene);
    }
    h.update(serde_json::to_string(&(camera, params)).unwrap_or_default());
    h.finalize().iter().take(12).map(|b| format!("{b:02x}")).collect()
}

/// The reference for `scene` seen by `camera`: from the cache, or traced (with a progress
/// bar and the measured rate in the log) and cached.
pub fn cached(scene: &Scene, camera: &Camera, params: &TruthParams) -> Result<Truth> {
    let dir = cache_dir();
    let base = dir.join(key(scene, camera, params));
    if let Some(t) = load(&base, params) {
        log::info!("reference from the cache: {}", base.display());
        return Ok(t);
    }
    let start = Instant::now();
    let tracer = Tracer::new(scene);
    log::info!("BVH of {} triangles built in {:.2} s", tracer.triangle_count(), start.elapsed().as_secs_f64());
    let progress = indicatif::ProgressBar::new(u64::from(params.height)).with_style(
        indicatif::ProgressStyle::with_template("tracing the reference [{bar:30}] {pos}/{len} rows, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let (pixels, rays_per_second) = tracer.trace(camera, params, &progress);
    progress.finish_and_clear();
    let threads = rayon::current_num_threads();
    let truth = Truth {
        params: *params,
        camera: *camera,
        ao: pixels.iter().map(|p| p.ao).collect(),
        view_z: pixels.iter().map(|p| p.view_z.unwrap_or(f32::NAN)).collect(),
        rays_per_second,
        seconds: start.elapsed().as_secs_f64(),
        threads,
    };
    log::info!(
        "reference traced: {} spp at {}x{} in {:.1} s, {:.1} M rays/s ({:.1} M per thread, {threads} threads)",
        params.spp,
        params.width,
        params.height,
        truth.seconds,
        rays_per_second * 1e-6,
        rays_per_second * 1e-6 / threads as f64
    );
    if let Err(e) = store(&base, &truth) {
        log::warn!("could not cache the reference in {}: {e}", dir.display());
    }
    Ok(truth)
}

fn load(base: &Path, params: &TruthParams) -> Option<Truth> {
    let header = std::fs::read_to_string(base.with_extension("json")).ok()?;
    let mut truth: Truth = serde_json::from_str(&header).ok()?;
    let bytes = std::fs::read(base.with_extension("f32")).ok()?;
    let n = (params.width * params.height) as usize;
    if truth.params != *params || bytes.len() != n * 8 {
        return None;
    }
    let values: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes);
    truth.ao = values[..n].to_vec();
    truth.view_z = values[n..].to_vec();
    Some(truth)
}

fn store(base: &Path, truth: &Truth) -> Result<()> {
    let io = |e: std::io::Error| Error::Io { context: format!("cannot write {}", base.display()), source: e };
    if let Some(dir) = base.parent() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut values = truth.ao.clone();
    values.extend_from_slice(&truth.view_z);
    // Data first, header last: a header marks a complete entry.
    crate::output::write(&base.with_extension("f32"), bytemuck::cast_slice::<f32, u8>(&values))?;
    let header = serde_json::to_string_pretty(truth).map_err(|e| io(e.into()))?;
    crate::output::write(&base.with_extension("json"), header.as_bytes())
}

/// What the surfaces add to a reference: texture coordinates, each triangle's material,
/// the materials and their textures.
fn hash_surfaces(h: &mut Sha256, scene: &Scene) {
    h.update(bytemuck::cast_slice::<f32, u8>(&scene.uvs.iter().flatten().copied().collect::<Vec<f32>>()));
    h.update(bytemuck::cast_slice::<u32, u8>(&scene.triangle_materials().iter().map(|&m| m as u32).collect::<Vec<u32>>()));
    for m in &scene.materials {
        h.update(format!("{m:?}"));
    }
    for t in &scene.textures {
        h.update(t.levels.first().map_or(&[][..], Vec::as_slice));
    }
}

fn bounce_key(scene: &Scene, camera: &Camera, light: &Light, (width, height, spp): (u32, u32, u32)) -> String {
    let mut h = Sha256::new();
    h.update(BOUNCE_VERSION.to_le_bytes());
    h.update(bytemuck::cast_slice::<f32, u8>(&scene.positions.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>()));
    h.update(bytemuck::cast_slice::<u32, u8>(&scene.indices));
    hash_surfaces(&mut h, scene);
    h.update(format!("{camera:?} {light:?} {width}x{height} {spp}"));
    h.finalize().iter().take(12).map(|b| format!("{b:02x}")).collect()
}

/// The one-bounce reference (`BounceTracer::trace`) of `scene` (its textures loaded) seen
/// by `camera` under `light`, `size` pixels, `spp` rays each: from the cache, or traced
/// and cached (an RGB f32 file).
pub fn cached_bounce(scene: &Scene, camera: &Camera, light: &Light, size: (u32, u32), spp: u32) -> Result<Vec<Vec3>> {
    let dir = cache_dir();
    let path = dir.join(bounce_key(scene, camera, light, (size.0, size.1, spp))).with_extension("bounce.f32");
    let n = (size.0 * size.1) as usize;
    if let Ok(bytes) = std::fs::read(&path) {
        if bytes.len() == n * 12 {
            log::info!("one-bounce reference from the cache: {}", path.display());
            let floats: Vec<f32> = bytemuck::pod_collect_to_vec(&bytes);
            return Ok(floats.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect());
        }
    }
    let start = Instant::now();
    let tracer = Tracer::new(scene);
    let pixels = BounceTracer::new(&tracer, scene, *light).trace(camera, size, spp);
    log::info!("one-bounce reference traced: {spp} rays at {}x{} in {:.1} s", size.0, size.1, start.elapsed().as_secs_f64());
    let floats: Vec<f32> = pixels.iter().flat_map(|p| p.to_array()).collect();
    let stored = std::fs::create_dir_all(&dir)
        .map_err(|e| Error::Io { context: format!("cannot write {}", dir.display()), source: e })
        .and_then(|()| crate::output::write(&path, bytemuck::cast_slice::<f32, u8>(&floats)));
    if let Err(e) = stored {
        log::warn!("could not cache the one-bounce reference in {}: {e}", dir.display());
    }
    Ok(pixels)
}
