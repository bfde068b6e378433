//! glTF 2.0 loading (`.gltf` with external or embedded buffers, `.glb`) that validates
//! before it trusts: the JSON is parsed, then every buffer, view, accessor and node is
//! checked here (`accessor.rs`, `files.rs`) before anything is read, so a hostile file gets
//! one clear error, never a panic, a hang, an abort or a read outside the scene's folder.
//!
//! Every node of the default scene is visited with its transform hierarchy (a node reached
//! twice, by a cycle or a second parent, is refused) and every triangle primitive is baked
//! into one world-space vertex and index list with per-draw ranges. What the renderer does
//! not draw (lines, points, primitives without positions) is skipped with a warning naming
//! it. Each draw keeps its material (`material.rs`); textures are decoded only when
//! `LoadOptions::textures` asks (the lit views): AO needs geometry only.

use std::path::{Path, PathBuf};

use glam::{Mat3, Mat4, Vec3};
use gltf::json::mesh::{Mode, Semantic};
use gltf::json::validation::Checked;
use gltf::json::Root;

use super::accessor::{read_indices, read_uv, read_vec3};
use super::camera::{Camera, DEFAULT_FOV_DEG};
use super::files::{parse_uri, read_regular_file, Files, Folder, Source};
use super::material::{self, Material, Texture};
use crate::error::{Error, Result};

/// Required extensions that change nothing about geometry, so a renderer of depth may
/// ignore them (materials, textures, lights).
const HARMLESS_REQUIRED_PREFIXES: &[&str] =
    &["KHR_materials_", "KHR_texture_", "EXT_texture_", "KHR_lights_", "EXT_lights_", "MSFT_texture_"];

/// Nodes deeper than this are refused (a real hierarchy is a few dozen deep).
pub const MAX_DEPTH: usize = 256;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DrawRange {
    pub first_index: u32,
    pub index_count: u32,
}

#[derive(Clone, Debug)]
pub struct Scene {
    pub path: PathBuf,
    pub positions: Vec<Vec3>,
    /// World-space normals, where the glTF gives them (NORMAL is optional).
    pub normals: Vec<Option<Vec3>>,
    /// TEXCOORD_0 of every vertex (0, 0 where the primitive has none).
    pub uvs: Vec<[f32; 2]>,
    pub indices: Vec<u32>,
    pub draws: Vec<DrawRange>,
    /// The name of the node each draw is of (`""` where it has none), in `draws`' order.
    pub draw_nodes: Vec<String>,
    /// Which of `materials` each draw is of, in `draws`' order.
    pub draw_materials: Vec<usize>,
    /// The glTF's materials, then glTF's default material (for primitives that name none).
    pub materials: Vec<Material>,
    /// The textures the materials use; empty unless loaded with `LoadOptions::textures`.
    pub textures: Vec<Texture>,
    pub min: Vec3,
    pub max: Vec3,
    pub camera: Option<Camera>,
}

impl Scene {
    /// One draw of `indices` over `positions`, named `name`: no normals, no texture
    /// coordinates, glTF's default material drawn double-sided (made geometry keeps no
    /// winding convention), no camera (as the tests make).
    pub fn of_triangles(name: &str, positions: Vec<Vec3>, indices: Vec<u32>) -> Scene {
        let min = positions.iter().fold(Vec3::splat(f32::MAX), |a, &p| a.min(p));
        let max = positions.iter().fold(Vec3::splat(f32::MIN), |a, &p| a.max(p));
        let n = positions.len();
        Scene {
            path: name.into(),
            positions,
            normals: vec![None; n],
            uvs: vec![[0.0; 2]; n],
            draws: vec![DrawRange { first_index: 0, index_count: indices.len() as u32 }],
            indices,
            draw_nodes: vec![name.into()],
            draw_materials: vec![0],
            materials: vec![Material { double_sided: true, ..Material::default() }],
            textures: Vec::new(),
            min,
            max,
            camera: None,
        }
    }

    /// Which of `materials` draw `d` is of (glTF's default, the last, past `draw_materials`).
    pub fn draw_material(&self, d: usize) -> usize {
        self.draw_materials.get(d).copied().unwrap_or(self.materials.len().saturating_sub(1))
    }

    /// Which of `materials` every triangle is of, in the index list's order (glTF's default
    /// where no draw covers it).
    pub fn triangle_materials(&self) -> Vec<usize> {
        let mut material = vec![self.materials.len().saturating_sub(1); self.triangle_count()];
        for (d, r) in self.draws.iter().enumerate() {
            let first = r.first_index as usize / 3;
            material[first..first + r.index_count as usize / 3].fill(self.draw_material(d));
        }
        material
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn radius(&self) -> f32 {
        (self.max - self.min).length() * 0.5
    }

    /// The centre of the bounds.
    pub fn centre(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// The glTF's own camera, or a view framed from the bounds.
    pub fn default_camera(&self) -> Camera {
        self.camera.unwrap_or_else(|| Camera::framing(self.min, self.max))
    }
}

/// How much a scene may hold, and where its files may be.
#[derive(Clone, Copy, Debug)]
pub struct LoadOptions {
    /// Follow buffer URIs out of the scene's folder (absolute paths, `..`).
    pub allow_outside: bool,
    /// Bytes of the scene file and all its buffers together.
    pub max_bytes: u64,
    pub max_triangles: u64,
    /// Decode the base-colour and emissive textures (the lit views); without it the
    /// materials keep their factors alone.
    pub textures: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions { allow_outside: false, max_bytes: 2 << 30, max_triangles: 50_000_000, textures: false }
    }
}

/// A loaded scene and what was skipped on the way.
pub struct Loaded {
    pub scene: Scene,
    pub warnings: Vec<String>,
}

pub fn load(path: &Path) -> Result<Scene> {
    load_with(path, &LoadOptions::default()).map(|l| l.scene)
}

/// Loads `path`, logging a warning for everything skipped.
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Loaded> {
    let err = |m: String| Error::scene(path, m);
    let len = std::fs::metadata(path).map_err(|e| err(format!("cannot read the scene: {e}")))?.len();
    if len > options.max_bytes {
        return Err(err(format!("is {len} bytes, more than the {} a scene may have", options.max_bytes)));
    }
    let bytes = read_regular_file(path, len).map_err(|m| err(format!("cannot read the scene: {m}")))?;
    let folder = Folder { base: path.parent().unwrap_or(Path::new(".")).to_path_buf(), allow_outside: options.allow_outside };
    let loaded = parse(&bytes, &folder, options).map_err(err)?;
    let mut scene = loaded.scene;
    scene.path = path.to_path_buf();
    for w in &loaded.warnings {
        log::warn!("{}: {w}", path.display());
    }
    log::info!(
        "{}: {} triangles, {} draws, bounds {:?}..{:?}",
        path.display(),
        scene.triangle_count(),
        scene.draws.len(),
        scene.min,
        scene.max
    );
    Ok(Loaded { scene, warnings: loaded.warnings })
}

/// Loads a scene from its bytes, its external buffers from `files`.
pub fn parse(bytes: &[u8], files: &dyn Files, options: &LoadOptions) -> Result<Loaded, String> {
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| format!("not a glTF 2.0 file: {e}"))?;
    let blob = gltf.blob;
    let root = gltf.document.into_json();
    let mut warnings = Vec::new();
    for ext in &root.extensions_required {
        if !HARMLESS_REQUIRED_PREFIXES.iter().any(|p| ext.starts_with(p)) {
            return Err(format!("requires the glTF extension {ext}, which this renderer does not support"));
        }
        warnings.push(format!("required extension {ext} ignored: it does not change geometry"));
    }
    let buffers = load_buffers(&root, blob, files, options.max_bytes.saturating_sub(bytes.len() as u64))?;
    let mut out = Scene {
        path: PathBuf::new(),
        positions: Vec::new(),
        normals: Vec::new(),
        uvs: Vec::new(),
        indices: Vec::new(),
        draws: Vec::new(),
        draw_nodes: Vec::new(),
        draw_materials: Vec::new(),
        materials: Vec::new(),
        textures: Vec::new(),
        min: Vec3::splat(f32::MAX),
        max: Vec3::splat(f32::MIN),
        camera: None,
    };
    let scene_index = root.scene.map_or(0, |s| s.value());
    let scene = root.scenes.get(scene_index).ok_or("has no scene")?;
    let mut cameras = Vec::new();
    let mut visited = vec![false; root.nodes.len()];
    let mut stack: Vec<(usize, Mat4, usize)> = scene.nodes.iter().map(|n| (n.value(), Mat4::IDENTITY, 0)).collect();
    let buffer_bytes: u64 = buffers.iter().map(|b| b.len() as u64).sum();
    let image_budget = options.max_bytes.saturating_sub(bytes.len() as u64 + buffer_bytes);
    (out.materials, out.textures) = material::load(&root, &buffers, files, options.textures, image_budget, &mut warnings)?;
    let default_material = out.materials.len();
    out.materials.push(Material::default());
    let budget = Budget { triangles: options.max_triangles, elements: options.max_bytes / 12 };
    while let Some((index, parent, depth)) = stack.pop() {
        let node = root.nodes.get(index).ok_or_else(|| format!("node {index} does not exist"))?;
        if std::mem::replace(&mut visited[index], true) {
            return Err(format!("node {index} is reached twice (a cycle, or a node with two parents)"));
        }
        if depth >= MAX_DEPTH {
            return Err(format!("its node hierarchy is deeper than {MAX_DEPTH}"));
        }
        let world = parent * node_transform(node).ok_or_else(|| format!("node {index}'s transform is not finite"))?;
        if let Some(mesh) = node.mesh {
            let m =
                root.meshes.get(mesh.value()).ok_or_else(|| format!("node {index} names mesh {}, which does not exist", mesh.value()))?;
            for (p, primitive) in m.primitives.iter().enumerate() {
                let what = format!("mesh {} ({:?}), primitive {p}", mesh.value(), m.name.as_deref().unwrap_or(""));
                let added = add_primitive(&mut out, &root, &buffers, primitive, world, &budget).map_err(|e| format!("{what}: {e}"))?;
                if let Some(skipped) = added {
                    warnings.push(format!("{what} skipped: {skipped}"));
                }
                out.draw_nodes.resize(out.draws.len(), node.name.clone().unwrap_or_default());
                let material = match primitive.material {
                    Some(m) if m.value() < default_material => m.value(),
                    Some(m) => return Err(format!("{what} names material {}, which does not exist", m.value())),
                    None => default_material,
                };
                out.draw_materials.resize(out.draws.len(), material);
            }
        }
        if let Some(c) = node.camera {
            cameras.push((c.value(), world));
        }
        for child in node.children.iter().flatten() {
            stack.push((child.value(), world, depth + 1));
        }
    }
    if out.indices.is_empty() {
        return Err("has no triangles to draw".into());
    }
    let radius = out.radius();
    for (c, world) in cameras {
        match camera(&root, c, world, radius) {
            Ok((camera, notes)) => {
                warnings.extend(notes);
                out.camera = Some(camera);
                break;
            }
            Err(why) => warnings.push(format!("camera {c} ignored: {why}")),
        }
    }
    Ok(Loaded { scene: out, warnings })
}

struct Budget {
    triangles: u64,
    /// Elements one accessor may hold.
    elements: u64,
}

/// Every buffer's bytes: the GLB's binary chunk, a data: URI, or a file; no more than
/// `max_bytes` together.
fn load_buffers(root: &Root, mut blob: Option<Vec<u8>>, files: &dyn Files, max_bytes: u64) -> Result<Vec<Vec<u8>>, String> {
    let mut total = 0u64;
    let mut buffers = Vec::with_capacity(root.buffers.len());
    for (i, b) in root.buffers.iter().enumerate() {
        let len = b.byte_length.0;
        total = total.saturating_add(len);
        if total > max_bytes {
            return Err(format!("its buffers hold more than the {max_bytes} bytes a scene may have"));
        }
        let mut data = match &b.uri {
            None => blob.take().ok_or_else(|| format!("buffer {i} has no URI and there is no (unused) GLB binary chunk"))?,
            Some(uri) => match parse_uri(uri, max_bytes).map_err(|e| format!("buffer {i}: {e}"))? {
                Source::Data(bytes) => bytes,
                Source::File(path) => files.read(&path, len).map_err(|e| format!("its buffer file {e}"))?,
            },
        };
        if (data.len() as u64) < len {
            return Err(format!("buffer {i} has {} bytes, fewer than its byteLength {len}", data.len()));
        }
        data.truncate(len as usize);
        buffers.push(data);
    }
    Ok(buffers)
}

/// A node's local transform (composed by the gltf crate, as glTF defines it), if finite.
fn node_transform(node: &gltf::json::Node) -> Option<Mat4> {
    let transform = match node.matrix {
        Some(matrix) => gltf::scene::Transform::Matrix { matrix: bytemuck::cast(matrix) },
        None => gltf::scene::Transform::Decomposed {
            translation: node.translation.unwrap_or([0.0; 3]),
            rotation: node.rotation.map_or([0.0, 0.0, 0.0, 1.0], |q| q.0),
            scale: node.scale.unwrap_or([1.0; 3]),
        },
    };
    let m = Mat4::from_cols_array_2d(&transform.matrix());
    m.is_finite().then_some(m)
}

/// Adds a primitive's triangles; `Ok(Some(why))` if it was skipped, an error if it is broken.
fn add_primitive(
    out: &mut Scene,
    root: &Root,
    buffers: &[Vec<u8>],
    primitive: &gltf::json::mesh::Primitive,
    world: Mat4,
    budget: &Budget,
) -> Result<Option<String>, String> {
    let mode = match primitive.mode {
        Checked::Valid(m) => m,
        Checked::Invalid => return Ok(Some("its mode is not a glTF primitive mode".into())),
    };
    if matches!(mode, Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
        return Ok(Some(format!("its mode is {mode:?}; only triangles are drawn")));
    }
    let Some(position) = primitive.attributes.get(&Checked::Valid(Semantic::Positions)) else {
        return Ok(Some("it has no POSITION attribute".into()));
    };
    let positions = read_vec3(root, buffers, position.value(), budget.elements).map_err(|e| format!("POSITION: {e}"))?;
    let normals = match primitive.attributes.get(&Checked::Valid(Semantic::Normals)) {
        Some(n) => read_vec3(root, buffers, n.value(), budget.elements).map_err(|e| format!("NORMAL: {e}"))?,
        None => Vec::new(),
    };
    if !normals.is_empty() && normals.len() != positions.len() {
        return Err(format!("NORMAL has {} elements and POSITION {}", normals.len(), positions.len()));
    }
    let uvs = match primitive.attributes.get(&Checked::Valid(Semantic::TexCoords(0))) {
        Some(t) => read_uv(root, buffers, t.value(), budget.elements).map_err(|e| format!("TEXCOORD_0: {e}"))?,
        None => Vec::new(),
    };
    if !uvs.is_empty() && uvs.len() != positions.len() {
        return Err(format!("TEXCOORD_0 has {} elements and POSITION {}", uvs.len(), positions.len()));
    }
    let local = match primitive.indices {
        Some(i) => read_indices(root, buffers, i.value(), budget.elements).map_err(|e| format!("indices: {e}"))?,
        None => (0..positions.len() as u32).collect(),
    };
    if let Some(bad) = local.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(format!("index {bad} is past its {} vertices", positions.len()));
    }
    let triangles: Vec<u32> = match mode {
        Mode::TriangleStrip => (2..local.len())
            .flat_map(|i| if i % 2 == 0 { [local[i - 2], local[i - 1], local[i]] } else { [local[i - 1], local[i - 2], local[i]] })
            .collect(),
        Mode::TriangleFan => (2..local.len()).flat_map(|i| [local[0], local[i - 1], local[i]]).collect(),
        _ => local,
    };
    let whole = triangles.len() / 3 * 3;
    if (out.indices.len() + whole) as u64 / 3 > budget.triangles {
        return Err(format!("the scene has more than the {} triangles it may have", budget.triangles));
    }
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    let base = out.positions.len() as u32;
    for p in &positions {
        let w = world.transform_point3(Vec3::from(*p));
        if !w.is_finite() {
            return Err("has a position that is not a finite number".into());
        }
        out.min = out.min.min(w);
        out.max = out.max.max(w);
        out.positions.push(w);
    }
    if uvs.is_empty() {
        out.uvs.resize(out.uvs.len() + positions.len(), [0.0; 2]);
    } else {
        // A texture coordinate that is not finite samples as the first texel.
        out.uvs.extend(uvs.iter().map(|uv| if uv[0].is_finite() && uv[1].is_finite() { *uv } else { [0.0; 2] }));
    }
    if normals.is_empty() {
        out.normals.resize(out.normals.len() + positions.len(), None);
    } else {
        out.normals.extend(normals.iter().map(|n| Some((normal_matrix * Vec3::from(*n)).normalize_or_zero())));
    }
    let first_index = out.indices.len() as u32;
    // A mirroring transform turns the front faces' winding (glTF: clockwise is then front);
    // swapping two corners keeps counter-clockwise the front, as G-buffer normals assume.
    let mirrored = world.determinant() < 0.0;
    for t in triangles[..whole].chunks_exact(3) {
        let t = if mirrored { [t[0], t[2], t[1]] } else { [t[0], t[1], t[2]] };
        out.indices.extend(t.iter().map(|i| i + base));
    }
    if whole > 0 {
        out.draws.push(DrawRange { first_index, index_count: whole as u32 });
    }
    Ok(None)
}

/// The glTF camera `index` placed by `world`, with notes on what was repaired; or why it
/// cannot be used.
fn camera(root: &Root, index: usize, world: Mat4, scene_radius: f32) -> Result<(Camera, Vec<String>), String> {
    let c = root.cameras.get(index).ok_or("it does not exist")?;
    let mut notes = Vec::new();
    // glTF's ymag is the half height; the image's aspect sets the width, whatever xmag says.
    let (fov, ortho, znear, zfar) = match (&c.perspective, &c.orthographic) {
        (Some(p), _) => {
            let fov = p.yfov.to_degrees();
            if !(fov.is_finite() && (1.0..=170.0).contains(&fov)) {
                return Err(format!("its yfov {} rad is not between 1 and 170 degrees", p.yfov));
            }
            (fov, None, p.znear, None)
        }
        (None, Some(o)) => {
            if !(o.ymag.is_finite() && o.ymag > 0.0) {
                return Err(format!("its ymag {} is not a positive size", o.ymag));
            }
            if o.xmag.is_finite() && o.xmag > 0.0 {
                notes.push(format!("camera {index}: orthographic; xmag {} is not used, the image's aspect sets the width", o.xmag));
            }
            (DEFAULT_FOV_DEG, Some(o.ymag), o.znear, Some(o.zfar))
        }
        (None, None) => return Err("it has neither a perspective nor an orthographic projection".into()),
    };
    let (near, far) = Camera::planes(scene_radius);
    let near = if znear.is_finite() && znear > 0.0 && znear < far {
        znear
    } else {
        notes.push(format!("camera {index}: znear {znear} is not a positive distance before the far plane; {near} is used"));
        near
    };
    // An orthographic depth is spread over [near, far]: its own far plane keeps it precise.
    let far = match zfar {
        Some(z) if z.is_finite() && z > near && z < far => z,
        _ => far,
    };
    let eye = world.transform_point3(Vec3::ZERO);
    let forward = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    let up = world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    if !eye.is_finite() || forward.cross(up).length_squared() < 1e-12 {
        return Err("its placement is degenerate".into());
    }
    Ok((Camera { eye, forward, up, fov_y_deg: fov, ortho, near, far, finite_far: false }, notes))
}
