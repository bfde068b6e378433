//! The generators of the project's own scenes in `scenes/`, each a node hierarchy over a
//! handful of instanced meshes (a unit cube, a unit quad), so the loader's transform
//! handling is exercised by them too:
//!
//! - `colonnade.gltf`, the default scene: arches on a plinth, steps, walls and crates, in
//!   metres (`colonnade`);
//! - `cloister.gltf`: a two-storey cloister in centimetres, its walks behind arcades with
//!   deep arch soffits, cloth hung a hand's breadth before the walls, potted plants of
//!   alpha-masked leaf cards, benches, tables and chairs (`cloister`);
//! - `street.gltf`: an outdoor street in metres, façades with recessed windows, balconies,
//!   cloth awnings, trees of masked foliage, parked cars and street furniture (`street`);
//! - `market-hall.gltf`: a barrel-vaulted market hall in centimetres with stalls under cloth
//!   canopies, crates, hanging plants and a gallery (`market_hall`). It is frozen: the fits
//!   of `quality --tune` never see it, it measures what a preset does on a scene no fit has
//!   seen, and its files are held to a fixed hash by the tests.
//!
//! Rebuild the committed files with `deinterleaved-ssao make-scene`.

mod cloister;
mod colonnade;
mod market_hall;
mod parts;
mod street;

use std::path::{Path, PathBuf};

use glam::{Mat4, Quat, Vec3};
use serde_json::{json, Value};

use crate::error::{Error, Result};

pub use colonnade::colonnade;

/// The default scene's file names.
pub const FILE_NAME: &str = "colonnade.gltf";
pub const BIN_NAME: &str = "colonnade.bin";

/// One of the project's scenes: its files and its generator.
#[derive(Clone, Copy, Debug)]
pub struct Generated {
    pub file_name: &'static str,
    pub bin_name: &'static str,
    pub make: fn() -> (Value, Vec<u8>),
    /// Never fitted (the held-out measure); its files are pinned by the tests.
    pub frozen: bool,
}

/// Every scene `make-scene` writes.
pub const SCENES: [Generated; 4] = [
    Generated { file_name: FILE_NAME, bin_name: BIN_NAME, make: colonnade, frozen: false },
    Generated { file_name: "cloister.gltf", bin_name: "cloister.bin", make: cloister::cloister, frozen: false },
    Generated { file_name: "street.gltf", bin_name: "street.bin", make: street::street, frozen: false },
    Generated { file_name: "market-hall.gltf", bin_name: "market-hall.bin", make: market_hall::market_hall, frozen: true },
];

/// A material of a generated scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Look {
    pub name: &'static str,
    /// Linear base colour.
    pub colour: [f32; 4],
    /// Cut out by the leaf texture's alpha (alphaMode MASK); drawn double-sided.
    pub leaves: bool,
    /// Seen from both sides (cloth, awnings: a single plane).
    pub double_sided: bool,
}

impl Look {
    pub const fn solid(name: &'static str, colour: [f32; 3]) -> Look {
        Look { name, colour: [colour[0], colour[1], colour[2], 1.0], leaves: false, double_sided: false }
    }

    pub const fn cloth(name: &'static str, colour: [f32; 3]) -> Look {
        Look { double_sided: true, ..Look::solid(name, colour) }
    }

    pub const fn leaves(name: &'static str, colour: [f32; 3]) -> Look {
        Look { leaves: true, double_sided: true, ..Look::solid(name, colour) }
    }

    fn json(&self) -> Value {
        let mut pbr = json!({ "baseColorFactor": self.colour, "metallicFactor": 0.0 });
        let mut m = json!({ "name": self.name });
        if self.leaves {
            // The leaves are the scene's one texture.
            pbr["baseColorTexture"] = json!({ "index": 0 });
            m["alphaMode"] = json!("MASK");
            m["alphaCutoff"] = json!(0.5);
        }
        if self.double_sided {
            m["doubleSided"] = json!(true);
        }
        m["pbrMetallicRoughness"] = pbr;
        m
    }
}

/// The meshes every generated scene instances: the unit cube (centred at the origin) and the
/// unit quad (in the xy plane, facing +z, with texture coordinates).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Shape {
    Cube,
    Quad,
}

/// A scene under construction: its nodes, and the materials and meshes in order of first
/// use.
pub(super) struct Builder {
    nodes: Vec<Value>,
    looks: Vec<Look>,
    meshes: Vec<(Shape, usize)>,
    /// Scene units per metre: every translation and every mesh node's scale is given in
    /// metres and multiplied by it (group nodes carry no scale, so nothing is scaled twice).
    unit: f32,
    /// A deterministic generator for the scenes' clutter.
    seed: u64,
}

impl Builder {
    pub fn new(unit: f32, seed: u64) -> Builder {
        Builder { nodes: Vec::new(), looks: Vec::new(), meshes: Vec::new(), unit, seed }
    }

    /// A uniform number in [lo, hi).
    pub fn random(&mut self, lo: f32, hi: f32) -> f32 {
        self.seed = self.seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.seed >> 40) as f32 / (1u64 << 24) as f32)
    }

    fn mesh(&mut self, shape: Shape, look: Look) -> usize {
        let l = self.looks.iter().position(|&x| x == look).unwrap_or_else(|| {
            self.looks.push(look);
            self.looks.len() - 1
        });
        self.meshes.iter().position(|&m| m == (shape, l)).unwrap_or_else(|| {
            self.meshes.push((shape, l));
            self.meshes.len() - 1
        })
    }

    /// Adds a node; returns its index.
    fn node(&mut self, name: &str, translation: Vec3, rotation: Quat, scale: Vec3, mesh: Option<usize>, children: Vec<usize>) -> usize {
        let mut n = json!({ "name": name });
        if translation != Vec3::ZERO {
            n["translation"] = json!(round3((translation * self.unit).to_array()));
        }
        if rotation != Quat::IDENTITY {
            n["rotation"] = json!(round_q(rotation.to_array()));
        }
        if mesh.is_some() && scale * self.unit != Vec3::ONE {
            n["scale"] = json!(round3((scale * self.unit).to_array()));
        }
        if let Some(mesh) = mesh {
            n["mesh"] = json!(mesh);
        }
        if !children.is_empty() {
            n["children"] = json!(children);
        }
        self.nodes.push(n);
        self.nodes.len() - 1
    }

    /// A node grouping `children`, placed at `translation` and turned by `rotation`.
    pub fn group(&mut self, name: &str, translation: Vec3, rotation: Quat, children: Vec<usize>) -> usize {
        self.node(name, translation, rotation, Vec3::ONE, None, children)
    }

    /// A box of `look` and `size`, centred at `center` in its parent's space, turned by
    /// `rotation`.
    pub fn block(&mut self, (name, look): (&str, Look), center: Vec3, size: Vec3, rotation: Quat) -> usize {
        let mesh = self.mesh(Shape::Cube, look);
        self.node(name, center, rotation, size, Some(mesh), vec![])
    }

    /// A box turned `yaw_deg` degrees about y.
    pub fn cube(&mut self, what: (&str, Look), center: Vec3, size: Vec3, yaw_deg: f32) -> usize {
        self.block(what, center, size, Quat::from_rotation_y(yaw_deg.to_radians()))
    }

    /// A rectangle `size` wide and tall (its own x and y), facing its own +z.
    pub fn quad(&mut self, (name, look): (&str, Look), center: Vec3, size: (f32, f32), rotation: Quat) -> usize {
        let mesh = self.mesh(Shape::Quad, look);
        self.node(name, center, rotation, Vec3::new(size.0, size.1, 1.0 / self.unit), Some(mesh), vec![])
    }

    /// The scene as glTF JSON and its binary buffer (to be written as `bin_name`), with a
    /// camera at `eye` looking at `target` (`yfov_deg`, near plane `znear` in metres) among
    /// `roots`.
    pub fn finish(mut self, (name, bin_name): (&str, &str), mut roots: Vec<usize>, (eye, target, yfov_deg, znear): (Vec3, Vec3, f32, f64)) -> (Value, Vec<u8>) {
        let (_, rotation, _) = Mat4::look_at_rh(eye * self.unit, target * self.unit, Vec3::Y).inverse().to_scale_rotation_translation();
        let cam = self.node("camera", eye, rotation, Vec3::ONE, None, vec![]);
        self.nodes[cam]["camera"] = json!(0);
        roots.push(cam);

        let mut bin = Vec::new();
        let mut views = Vec::new();
        let mut view = |bin: &mut Vec<u8>, bytes: &[u8], target: Option<u32>| {
            let mut v = json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len() });
            if let Some(t) = target {
                v["target"] = json!(t);
            }
            bin.extend(bytes);
            views.push(v);
            views.len() - 1
        };
        let (positions, normals, indices) = unit_cube();
        let mut accessors = vec![
            json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&positions), Some(34962)), "componentType": 5126, "count": positions.len(), "type": "VEC3", "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5] }),
            json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&normals), Some(34962)), "componentType": 5126, "count": normals.len(), "type": "VEC3" }),
            json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&indices), Some(34963)), "componentType": 5123, "count": indices.len(), "type": "SCALAR" }),
        ];
        let uses_quad = self.meshes.iter().any(|&(s, _)| s == Shape::Quad);
        if uses_quad {
            let (p, n, uv, i) = unit_quad();
            accessors.extend([
                json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&p), Some(34962)), "componentType": 5126, "count": p.len(), "type": "VEC3", "min": [-0.5, -0.5, 0.0], "max": [0.5, 0.5, 0.0] }),
                json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&n), Some(34962)), "componentType": 5126, "count": n.len(), "type": "VEC3" }),
                json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&uv), Some(34962)), "componentType": 5126, "count": uv.len(), "type": "VEC2" }),
                json!({ "bufferView": view(&mut bin, bytemuck::cast_slice(&i), Some(34963)), "componentType": 5123, "count": i.len(), "type": "SCALAR" }),
            ]);
        }
        let meshes: Vec<Value> = self
            .meshes
            .iter()
            .map(|&(shape, l)| match shape {
                Shape::Cube => json!({
                    "name": format!("unit cube, {}", self.looks[l].name),
                    "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1 }, "indices": 2, "material": l }]
                }),
                Shape::Quad => json!({
                    "name": format!("unit quad, {}", self.looks[l].name),
                    "primitives": [{ "attributes": { "POSITION": 3, "NORMAL": 4, "TEXCOORD_0": 5 }, "indices": 6, "material": l }]
                }),
            })
            .collect();
        let mut gltf = json!({
            "asset": { "version": "2.0", "generator": "deinterleaved-ssao make-scene" },
            "scene": 0,
            "scenes": [{ "name": name, "nodes": roots }],
            "nodes": self.nodes,
            "cameras": [{ "type": "perspective", "perspective": { "yfov": yfov_deg.to_radians(), "znear": znear * f64::from(self.unit), "aspectRatio": 1.7778 } }],
            "materials": self.looks.iter().map(Look::json).collect::<Vec<_>>(),
            "meshes": meshes,
        });
        if self.looks.iter().any(|l| l.leaves) {
            let png = view(&mut bin, &parts::leaf_png(), None);
            gltf["images"] = json!([{ "name": "leaves", "bufferView": png, "mimeType": "image/png" }]);
            // Trilinear, clamped: the cards' edges are the texture's.
            gltf["samplers"] = json!([{ "magFilter": 9729, "minFilter": 9987, "wrapS": 33071, "wrapT": 33071 }]);
            gltf["textures"] = json!([{ "source": 0, "sampler": 0 }]);
        }
        gltf["accessors"] = json!(accessors);
        gltf["bufferViews"] = json!(views);
        gltf["buffers"] = json!([{ "uri": bin_name, "byteLength": bin.len() }]);
        (gltf, bin)
    }
}

fn round3(v: [f32; 3]) -> [f32; 3] {
    v.map(|x| (x * 1e5).round() / 1e5)
}

fn round_q(v: [f32; 4]) -> [f32; 4] {
    v.map(|x| (x * 1e7).round() / 1e7)
}

/// The unit cube, 24 vertices (flat normals per face), 36 indices, CCW front faces.
fn unit_cube() -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<u16>) {
    let faces: [(Vec3, Vec3, Vec3); 6] = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let (mut p, mut n, mut idx) = (Vec::new(), Vec::new(), Vec::new());
    for (normal, u, v) in faces {
        let base = p.len() as u16;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            p.push((normal * 0.5 + u * 0.5 * su + v * 0.5 * sv).to_array());
            n.push(normal.to_array());
        }
        idx.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    (p, n, idx)
}

/// The unit quad: 4 vertices in z = 0 facing +z, texture v down, 6 indices (CCW).
#[allow(clippy::type_complexity)]
fn unit_quad() -> (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[f32; 2]>, Vec<u16>) {
    let corners = [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)];
    let p = corners.iter().map(|&(x, y)| [x, y, 0.0]).collect();
    let uv = corners.iter().map(|&(x, y)| [x + 0.5, 0.5 - y]).collect();
    (p, vec![[0.0, 0.0, 1.0]; 4], uv, vec![0, 1, 2, 0, 2, 3])
}

/// Writes every scene of `SCENES` into `dir`; returns the .gltf paths.
pub fn write(dir: &Path) -> Result<Vec<PathBuf>> {
    let io = |context: String| move |source| Error::Io { context, source };
    std::fs::create_dir_all(dir).map_err(io(format!("cannot create {}", dir.display())))?;
    let mut written = Vec::new();
    for scene in SCENES {
        let (gltf, bin) = (scene.make)();
        let path = dir.join(scene.file_name);
        let text = serde_json::to_string_pretty(&gltf).map_err(|e| io(format!("cannot write {}", path.display()))(e.into()))? + "\n";
        crate::output::write(&path, text.as_bytes())?;
        crate::output::write(&dir.join(scene.bin_name), &bin)?;
        written.push(path);
    }
    Ok(written)
}
