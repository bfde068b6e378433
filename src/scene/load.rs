//! glTF 2.0 loading (`.gltf` with external or embedded buffers, `.glb`). Every node of the
//! default scene is visited with its full transform hierarchy and every triangle
//! primitive is baked into one world-space vertex and index list with per-draw ranges.
//! Textures are not decoded: AO needs geometry only.

use std::path::{Path, PathBuf};

use glam::{Mat3, Mat4, Vec3};

use super::Camera;
use crate::error::{Error, Result};

/// Required extensions that change nothing about geometry, so they can be ignored.
const HARMLESS_REQUIRED: &[&str] = &[
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_unlit",
    "KHR_materials_volume",
    "KHR_texture_transform",
    "KHR_lights_punctual",
];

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
    pub indices: Vec<u32>,
    pub draws: Vec<DrawRange>,
    pub min: Vec3,
    pub max: Vec3,
    pub camera: Option<Camera>,
}

impl Scene {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn radius(&self) -> f32 {
        (self.max - self.min).length() * 0.5
    }

    /// The glTF's own camera, or a view framed from the bounds.
    pub fn default_camera(&self) -> Camera {
        self.camera.unwrap_or_else(|| Camera::framing(self.min, self.max))
    }
}

pub fn load(path: &Path) -> Result<Scene> {
    let err = |m: String| Error::scene(path, m);
    let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read the scene: {e}")))?;
    let unvalidated = gltf::Gltf::from_slice_without_validation(&bytes).map_err(|e| err(format!("not a glTF 2.0 file: {e}")))?;
    for ext in unvalidated.document.extensions_required() {
        let supported = gltf::json::extensions::ENABLED_EXTENSIONS.contains(&ext) || HARMLESS_REQUIRED.contains(&ext);
        if !supported {
            return Err(err(format!("requires the glTF extension {ext}, which this renderer does not support")));
        }
    }
    let gltf = gltf::Gltf::from_slice(&bytes).map_err(|e| err(e.to_string()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    for buffer in gltf.document.buffers() {
        if let gltf::buffer::Source::Uri(uri) = buffer.source() {
            if !uri.starts_with("data:") && !base.join(uri).exists() {
                return Err(err(format!("its buffer file {uri:?} is missing")));
            }
        }
    }
    let buffers =
        gltf::import_buffers(&gltf.document, Some(base), gltf.blob.clone()).map_err(|e| err(format!("cannot load its buffers: {e}")))?;

    let document = &gltf.document;
    let scene = document.default_scene().or_else(|| document.scenes().next()).ok_or_else(|| err("has no scene".into()))?;
    let mut out = Scene {
        path: path.to_path_buf(),
        positions: Vec::new(),
        normals: Vec::new(),
        indices: Vec::new(),
        draws: Vec::new(),
        min: Vec3::splat(f32::MAX),
        max: Vec3::splat(f32::MIN),
        camera: None,
    };
    let mut cameras = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                add_primitive(&mut out, &primitive, &buffers, world).map_err(|m| {
                    err(format!("mesh {} ({:?}), primitive {}: {m}", mesh.index(), mesh.name().unwrap_or(""), primitive.index()))
                })?;
            }
        }
        if let Some(camera) = node.camera() {
            if let gltf::camera::Projection::Perspective(p) = camera.projection() {
                cameras.push((world, p.yfov().to_degrees(), p.znear()));
            }
        }
        stack.extend(node.children().map(|c| (c, world)));
    }
    if out.indices.is_empty() {
        return Err(err("has no triangles to draw".into()));
    }
    let radius = out.radius();
    out.camera = cameras.first().map(|&(world, fov_y_deg, znear)| {
        let (_, far) = Camera::planes(radius);
        Camera {
            eye: world.transform_point3(Vec3::ZERO),
            forward: world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z),
            up: world.transform_vector3(Vec3::Y).normalize_or(Vec3::Y),
            fov_y_deg,
            near: znear,
            far,
        }
    });
    log::info!("{}: {} triangles, {} draws, bounds {:?}..{:?}", path.display(), out.triangle_count(), out.draws.len(), out.min, out.max);
    Ok(out)
}

fn add_primitive(out: &mut Scene, primitive: &gltf::Primitive, buffers: &[gltf::buffer::Data], world: Mat4) -> Result<(), String> {
    use gltf::mesh::Mode;
    let mode = primitive.mode();
    if matches!(mode, Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip) {
        return Err(format!("its mode is {mode:?}; only triangles can be drawn"));
    }
    let position_accessor = primitive.get(&gltf::Semantic::Positions).ok_or("has no POSITION attribute")?;
    for (semantic, accessor) in primitive.attributes() {
        check_accessor(&accessor, buffers).map_err(|m| format!("attribute {semantic:?}: {m}"))?;
    }
    if let Some(indices) = primitive.indices() {
        check_accessor(&indices, buffers).map_err(|m| format!("indices: {m}"))?;
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| d.0.as_slice()));
    let positions: Vec<Vec3> = reader.read_positions().ok_or("cannot read POSITION")?.map(Vec3::from).collect();
    if positions.len() != position_accessor.count() {
        return Err("POSITION is shorter than its accessor says".into());
    }
    let normal_matrix = Mat3::from_mat4(world).inverse().transpose();
    let normals: Vec<Option<Vec3>> = match reader.read_normals() {
        Some(n) => n.map(|n| Some((normal_matrix * Vec3::from(n)).normalize_or_zero())).collect(),
        None => vec![None; positions.len()],
    };
    let local: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..positions.len() as u32).collect(),
    };
    if let Some(bad) = local.iter().find(|&&i| i as usize >= positions.len()) {
        return Err(format!("index {bad} is past its {} vertices", positions.len()));
    }
    let triangles = match mode {
        Mode::TriangleStrip => (2..local.len())
            .flat_map(|i| if i % 2 == 0 { [local[i - 2], local[i - 1], local[i]] } else { [local[i - 1], local[i - 2], local[i]] })
            .collect(),
        Mode::TriangleFan => (2..local.len()).flat_map(|i| [local[0], local[i - 1], local[i]]).collect(),
        _ => local,
    };
    let base = out.positions.len() as u32;
    for p in &positions {
        let w = world.transform_point3(*p);
        if !w.is_finite() {
            return Err("has a position that is not a finite number".into());
        }
        out.min = out.min.min(w);
        out.max = out.max.max(w);
        out.positions.push(w);
    }
    out.normals.extend(normals);
    let first_index = out.indices.len() as u32;
    let whole = triangles.len() / 3 * 3;
    out.indices.extend(triangles[..whole].iter().map(|i| i + base));
    if whole > 0 {
        out.draws.push(DrawRange { first_index, index_count: whole as u32 });
    }
    Ok(())
}

/// Every byte an accessor reads must lie inside its buffer view and buffer: the reader
/// itself would index out of bounds otherwise.
fn check_accessor(accessor: &gltf::Accessor, buffers: &[gltf::buffer::Data]) -> Result<(), String> {
    let Some(view) = accessor.view() else { return Ok(()) };
    let element = accessor.size();
    let stride = view.stride().unwrap_or(element);
    let count = accessor.count();
    let needed = if count == 0 { 0 } else { accessor.offset() + stride * (count - 1) + element };
    if needed > view.length() {
        return Err(format!("needs {needed} bytes but its buffer view has {}", view.length()));
    }
    let buffer_len = buffers.get(view.buffer().index()).map_or(0, |d| d.0.len());
    if view.offset() + view.length() > buffer_len {
        return Err(format!("its buffer view ends at byte {} but the buffer has {buffer_len}", view.offset() + view.length()));
    }
    Ok(())
}
