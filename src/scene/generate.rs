//! The generator of the project's default scene, `scenes/colonnade.gltf`: a colonnade of
//! arches on a plinth, steps, walls and crates pushed against them, the creases and
//! contact points where ambient occlusion shows. It is one unit cube instanced by a node
//! hierarchy (translation, rotation, scale at several levels), so the loader's transform
//! handling is exercised by the project's own scene too. Four materials (paving, plaster,
//! stone, wood: base colours only) give the lit views a scene to light. Rebuild the
//! committed file with `deinterleaved-ssao make-scene`.

use std::path::{Path, PathBuf};

use glam::{Mat4, Quat, Vec3};
use serde_json::{json, Value};

use crate::error::{Error, Result};

pub const FILE_NAME: &str = "colonnade.gltf";
pub const BIN_NAME: &str = "colonnade.bin";

struct Builder {
    nodes: Vec<Value>,
}

/// The scene's surfaces: each a material, and a mesh of the unit cube drawn with it.
#[derive(Clone, Copy)]
enum Surface {
    Paving,
    Plaster,
    Stone,
    Wood,
}

impl Surface {
    const ALL: [Surface; 4] = [Surface::Paving, Surface::Plaster, Surface::Stone, Surface::Wood];

    fn name(self) -> &'static str {
        match self {
            Surface::Paving => "paving",
            Surface::Plaster => "plaster",
            Surface::Stone => "stone",
            Surface::Wood => "wood",
        }
    }

    /// Linear base colour: a sandy paving, warm plaster, pale stone, brown wood.
    fn colour(self) -> [f32; 4] {
        match self {
            Surface::Paving => [0.45, 0.40, 0.33, 1.0],
            Surface::Plaster => [0.72, 0.58, 0.44, 1.0],
            Surface::Stone => [0.70, 0.70, 0.66, 1.0],
            Surface::Wood => [0.40, 0.25, 0.13, 1.0],
        }
    }
}

impl Builder {
    /// Adds a node; returns its index.
    fn node(&mut self, name: &str, translation: Vec3, rotation: Quat, scale: Vec3, mesh: Option<Surface>, children: Vec<usize>) -> usize {
        let mut n = json!({ "name": name });
        if translation != Vec3::ZERO {
            n["translation"] = json!(round3(translation.to_array()));
        }
        if rotation != Quat::IDENTITY {
            n["rotation"] = json!(round_q(rotation.to_array()));
        }
        if scale != Vec3::ONE {
            n["scale"] = json!(round3(scale.to_array()));
        }
        if let Some(surface) = mesh {
            n["mesh"] = json!(surface as usize);
        }
        if !children.is_empty() {
            n["children"] = json!(children);
        }
        self.nodes.push(n);
        self.nodes.len() - 1
    }

    /// A box of `surface` and `size`, centred at `center` in its parent's space, turned
    /// `yaw` degrees.
    fn cube(&mut self, (name, surface): (&str, Surface), center: Vec3, size: Vec3, yaw_deg: f32) -> usize {
        self.node(name, center, Quat::from_rotation_y(yaw_deg.to_radians()), size, Some(surface), vec![])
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

/// The scene as glTF JSON and its binary buffer.
pub fn colonnade() -> (Value, Vec<u8>) {
    let mut b = Builder { nodes: Vec::new() };
    let mut roots = Vec::new();

    roots.push(b.cube(("ground", Surface::Paving), Vec3::new(0.0, -0.1, 0.0), Vec3::new(26.0, 0.2, 20.0), 0.0));
    roots.push(b.cube(("back wall", Surface::Plaster), Vec3::new(0.0, 3.5, -8.25), Vec3::new(26.0, 7.0, 0.5), 0.0));
    roots.push(b.cube(("left wall", Surface::Plaster), Vec3::new(-12.75, 3.5, 0.0), Vec3::new(0.5, 7.0, 20.0), 0.0));

    // The colonnade: a raised plinth, columns (base, shaft, capital), arches, a beam.
    let mut colonnade = vec![b.cube(("stylobate", Surface::Stone), Vec3::new(0.0, 0.15, 0.0), Vec3::new(20.0, 0.3, 2.0), 0.0)];
    let spacing = 2.5f32;
    let columns = 8;
    let x0 = -spacing * (columns - 1) as f32 * 0.5;
    for i in 0..columns {
        let parts = vec![
            b.cube(("column base", Surface::Stone), Vec3::new(0.0, 0.45, 0.0), Vec3::new(0.9, 0.3, 0.9), 0.0),
            b.cube(("column shaft", Surface::Stone), Vec3::new(0.0, 2.2, 0.0), Vec3::new(0.5, 3.2, 0.5), 0.0),
            b.cube(("column capital", Surface::Stone), Vec3::new(0.0, 3.95, 0.0), Vec3::new(0.8, 0.3, 0.8), 0.0),
        ];
        let x = x0 + spacing * i as f32;
        colonnade.push(b.node(&format!("column {i}"), Vec3::new(x, 0.0, 0.0), Quat::IDENTITY, Vec3::ONE, None, parts));
    }
    // Each arch is a ring of wedge blocks, rotated about z around the arch's centre.
    let segments = 9;
    let (inner, outer) = (1.0f32, 1.3f32);
    let mid = (inner + outer) * 0.5;
    let block_len = std::f32::consts::PI * outer / segments as f32 * 1.02;
    for i in 0..columns - 1 {
        let wedges: Vec<usize> = (0..segments)
            .map(|k| {
                let angle = std::f32::consts::PI * (k as f32 + 0.5) / segments as f32;
                let rotation = Quat::from_rotation_z(angle - std::f32::consts::FRAC_PI_2);
                let offset = Vec3::new(angle.cos() * mid, angle.sin() * mid, 0.0);
                b.node("voussoir", offset, rotation, Vec3::new(block_len, outer - inner, 0.5), Some(Surface::Stone), vec![])
            })
            .collect();
        let x = x0 + spacing * (i as f32 + 0.5);
        colonnade.push(b.node(&format!("arch {i}"), Vec3::new(x, 4.1, 0.0), Quat::IDENTITY, Vec3::ONE, None, wedges));
    }
    colonnade.push(b.cube(("entablature", Surface::Stone), Vec3::new(0.0, 5.65, 0.0), Vec3::new(19.5, 0.5, 0.8), 0.0));
    roots.push(b.node("colonnade", Vec3::new(0.0, 0.0, -4.0), Quat::IDENTITY, Vec3::ONE, None, colonnade));

    // Steps rising toward the colonnade, on the right.
    let steps: Vec<usize> = (0..5)
        .map(|k| {
            let h = 0.18 * (k + 1) as f32;
            b.cube(("step", Surface::Stone), Vec3::new(0.0, h * 0.5, -0.6 * k as f32), Vec3::new(4.0, h, 0.6), 0.0)
        })
        .collect();
    roots.push(b.node("steps", Vec3::new(7.0, 0.0, 2.5), Quat::IDENTITY, Vec3::ONE, None, steps));

    // Crates against the walls and one in the open, some stacked, some turned.
    let crates = vec![
        b.cube(("crate", Surface::Wood), Vec3::new(-10.5, 0.5, -7.45), Vec3::splat(1.0), 0.0),
        b.cube(("crate", Surface::Wood), Vec3::new(-9.2, 0.35, -7.6), Vec3::splat(0.7), 0.0),
        b.cube(("crate", Surface::Wood), Vec3::new(-10.45, 1.3, -7.5), Vec3::splat(0.6), 20.0),
        b.cube(("crate", Surface::Wood), Vec3::new(-11.9, 0.6, 1.5), Vec3::new(1.2, 1.2, 2.2), 0.0),
        b.cube(("bench", Surface::Wood), Vec3::new(-12.1, 0.25, 5.0), Vec3::new(0.8, 0.5, 3.0), 0.0),
        b.cube(("crate", Surface::Wood), Vec3::new(4.0, 0.45, -7.55), Vec3::new(2.0, 0.9, 0.9), 0.0),
        b.cube(("crate in the open", Surface::Wood), Vec3::new(-3.0, 0.4, 2.5), Vec3::splat(0.8), 30.0),
        b.cube(("crate", Surface::Wood), Vec3::new(-2.3, 0.25, 3.2), Vec3::splat(0.5), -15.0),
    ];
    roots.push(b.node("crates", Vec3::ZERO, Quat::IDENTITY, Vec3::ONE, None, crates));

    // A camera looking into the colonnade from the front left.
    let eye = Vec3::new(-7.5, 2.4, 8.5);
    let target = Vec3::new(1.0, 2.0, -5.5);
    let (_, rotation, _) = Mat4::look_at_rh(eye, target, Vec3::Y).inverse().to_scale_rotation_translation();
    let cam = b.node("camera", eye, rotation, Vec3::ONE, None, vec![]);
    b.nodes[cam]["camera"] = json!(0);
    roots.push(cam);

    let (positions, normals, indices) = unit_cube();
    let mut bin: Vec<u8> = Vec::new();
    bin.extend(bytemuck::cast_slice::<[f32; 3], u8>(&positions));
    bin.extend(bytemuck::cast_slice::<[f32; 3], u8>(&normals));
    bin.extend(bytemuck::cast_slice::<u16, u8>(&indices));
    let pbytes = positions.len() * 12;
    let ibytes = indices.len() * 2;
    let gltf = json!({
        "asset": { "version": "2.0", "generator": "deinterleaved-ssao make-scene" },
        "scene": 0,
        "scenes": [{ "name": "colonnade", "nodes": roots }],
        "nodes": b.nodes,
        "cameras": [{ "type": "perspective", "perspective": { "yfov": 55f32.to_radians(), "znear": 0.05, "aspectRatio": 1.7778 } }],
        "materials": Surface::ALL.map(|m| json!({ "name": m.name(), "pbrMetallicRoughness": { "baseColorFactor": m.colour(), "metallicFactor": 0.0 } })),
        "meshes": Surface::ALL.map(|m| json!({
            "name": format!("unit cube, {}", m.name()),
            "primitives": [{ "attributes": { "POSITION": 0, "NORMAL": 1 }, "indices": 2, "material": m as usize }]
        })),
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": positions.len(), "type": "VEC3", "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5] },
            { "bufferView": 1, "componentType": 5126, "count": normals.len(), "type": "VEC3" },
            { "bufferView": 2, "componentType": 5123, "count": indices.len(), "type": "SCALAR" }
        ],
        "bufferViews": [
            { "buffer": 0, "byteOffset": 0, "byteLength": pbytes, "target": 34962 },
            { "buffer": 0, "byteOffset": pbytes, "byteLength": pbytes, "target": 34962 },
            { "buffer": 0, "byteOffset": 2 * pbytes, "byteLength": ibytes, "target": 34963 }
        ],
        "buffers": [{ "uri": BIN_NAME, "byteLength": bin.len() }]
    });
    (gltf, bin)
}

/// Writes `colonnade.gltf` and `colonnade.bin` into `dir`; returns the .gltf's path.
pub fn write(dir: &Path) -> Result<PathBuf> {
    let io = |context: String| move |source| Error::Io { context, source };
    std::fs::create_dir_all(dir).map_err(io(format!("cannot create {}", dir.display())))?;
    let (gltf, bin) = colonnade();
    let path = dir.join(FILE_NAME);
    let text = serde_json::to_string_pretty(&gltf).map_err(|e| io(format!("cannot write {}", path.display()))(e.into()))? + "\n";
    crate::output::write(&path, text.as_bytes())?;
    let bin_path = dir.join(BIN_NAME);
    crate::output::write(&bin_path, &bin)?;
    Ok(path)
}
