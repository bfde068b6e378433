//! glTF loading: the default scene, the third-party scenes, every container form, and
//! every bad input giving one error that names the file and the problem.

mod common;

use std::path::{Path, PathBuf};

use deinterleaved_ssao::scene::{self, generate, LoadOptions};
use deinterleaved_ssao::Error;
use glam::Vec3;
use serde_json::{json, Value};

fn tmp_dir(name: &str) -> PathBuf {
    common::temp_dir(name)
}

fn write_scene(dir: &Path, gltf: &Value, bin: Option<&[u8]>) -> PathBuf {
    let path = dir.join(generate::FILE_NAME);
    std::fs::write(&path, serde_json::to_vec(gltf).expect("json")).expect("write gltf");
    if let Some(bin) = bin {
        std::fs::write(dir.join(generate::BIN_NAME), bin).expect("write bin");
    }
    path
}

fn load_error(path: &Path) -> String {
    match scene::load(path) {
        Ok(_) => panic!("{} loaded, but it should not", path.display()),
        Err(e @ Error::Scene { .. }) => {
            let text = e.to_string();
            assert!(text.contains(&path.display().to_string()), "the error names the file: {text}");
            assert!(!text.contains('\n'), "the error is one line: {text}");
            text
        }
        Err(other) => panic!("expected a scene error, got {other}"),
    }
}

#[test]
fn the_projects_scenes_are_what_the_generator_makes() {
    let dir = tmp_dir("regenerated");
    let written = generate::write(&dir).expect("generate");
    assert_eq!(written.len(), generate::SCENES.len());
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for g in generate::SCENES {
        for file in [g.file_name, g.bin_name] {
            let a = std::fs::read(dir.join(file)).expect("generated");
            let b = std::fs::read(committed.join(file)).expect("committed");
            assert!(a == b, "scenes/{file} differs from the generator's output: run `deinterleaved-ssao make-scene`");
        }
    }
}

/// FNV-1a, 64 bits: enough to notice that a file changed.
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

#[test]
fn the_frozen_scene_stays_as_it_was_frozen() {
    // The held-out measure of `quality --tune` is only a measure while no fit has seen the
    // scene: a changed market hall is a new scene, to be frozen under a new name.
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let frozen: Vec<_> = generate::SCENES.iter().filter(|g| g.frozen).collect();
    assert_eq!(frozen.len(), 1);
    let g = frozen[0];
    let hashes = [g.file_name, g.bin_name].map(|f| fnv1a(&std::fs::read(committed.join(f)).expect("committed")));
    assert_eq!(hashes, FROZEN_HASHES, "{} changed", g.file_name);
}

#[test]
fn the_training_scenes_hold_what_they_are_made_for() {
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for (file, units, extent) in [("cloister.gltf", 100.0, 20.0), ("street.gltf", 1.0, 100.0), ("market-hall.gltf", 100.0, 30.0)] {
        let loaded = scene::load_with(&committed.join(file), &LoadOptions::default()).unwrap_or_else(|e| panic!("{file}: {e}"));
        assert!(loaded.warnings.is_empty(), "{file}: {:?}", loaded.warnings);
        let s = loaded.scene;
        // In its units: the cloister and the hall in centimetres, the street in metres.
        let size = (s.max - s.min).max_element();
        assert!(size > extent * units && size < 3.0 * extent * units, "{file}: {size} units across");
        assert!(s.materials.iter().any(|m| m.masked()), "{file}: alpha-masked leaves");
        assert!(s.materials.iter().any(|m| m.double_sided && !m.masked()), "{file}: cloth");
        assert!(s.textures.len() == 1 && s.uvs.len() == s.positions.len(), "{file}: the leaves' texture, read for the cut-outs");
        assert!(s.camera.is_some(), "{file}: its own camera");
        assert!(s.triangle_count() > 5_000, "{file}: {} triangles", s.triangle_count());
    }
}

/// The frozen scene's .gltf and .bin (`fnv1a`), as frozen.
const FROZEN_HASHES: [u64; 2] = [0x24c29037a8f67f26, 0xb7f08a6c60f78f6a];

#[test]
fn default_scene_bakes_the_node_hierarchy() {
    let s = common::default_scene();
    let (gltf, _) = generate::colonnade();
    let cubes = gltf["nodes"].as_array().expect("nodes").iter().filter(|n| n.get("mesh").is_some()).count();
    assert_eq!(s.triangle_count(), cubes * 12, "every cube node is drawn once");
    assert_eq!(s.draws.len(), cubes);
    // The ground spans 26 x 20 m just below y = 0; the walls reach 7 m.
    assert!((s.min - Vec3::new(-13.0, -0.2, -10.0)).abs().max_element() < 1e-4, "min {:?}", s.min);
    assert!((s.max.y - 7.0).abs() < 1e-4, "max {:?}", s.max);
    // A voussoir is three levels deep (colonnade -> arch -> block): its world position
    // sits on the arch's ring around (x, 4.1, -4).
    let arch_ring = s.positions.iter().any(|p| (p.z + 4.0).abs() <= 0.26 && p.y > 4.5 && p.y < 5.5);
    assert!(arch_ring, "arch blocks land where the hierarchy puts them");
    let camera = s.camera.expect("the default scene has a camera");
    assert!((camera.fov_y_deg - 55.0).abs() < 1e-3);
    assert!((camera.eye - Vec3::new(-7.5, 2.4, 8.5)).length() < 1e-4);
    let to_target = (Vec3::new(1.0, 2.0, -5.5) - camera.eye).normalize();
    assert!(camera.forward.dot(to_target) > 0.9999, "camera looks at its target");
}

#[test]
fn loads_glb_and_embedded_buffers() {
    let (mut gltf, bin) = generate::colonnade();
    let reference = common::default_scene();
    // .glb with the buffer in the binary chunk.
    gltf["buffers"] = json!([{ "byteLength": bin.len() }]);
    let json_bytes = serde_json::to_vec(&gltf).expect("json");
    let glb = gltf::binary::Glb {
        header: gltf::binary::Header { magic: *b"glTF", version: 2, length: 0 },
        json: std::borrow::Cow::Owned(json_bytes),
        bin: Some(std::borrow::Cow::Owned(bin.clone())),
    };
    let dir = tmp_dir("forms");
    let glb_path = dir.join("scene.glb");
    std::fs::write(&glb_path, glb.to_vec().expect("glb")).expect("write glb");
    let s = scene::load(&glb_path).expect(".glb loads");
    assert_eq!(s.positions, reference.positions);
    // .gltf with the buffer as a base64 data URI.
    gltf["buffers"] = json!([{ "byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(&bin)) }]);
    let path = dir.join("embedded.gltf");
    std::fs::write(&path, serde_json::to_vec(&gltf).expect("json")).expect("write");
    let s = scene::load(&path).expect("embedded buffer loads");
    assert_eq!(s.indices, reference.indices);
}

fn base64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in data.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(A[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[test]
fn loads_the_shared_scenes() {
    let expected = [
        ("sibenik/sibenik.gltf", 80_479, Vec3::new(-58.0, -2.0, -35.0), Vec3::new(68.0, 30.6, 45.0)),
        ("flight_helmet/FlightHelmet.gltf", 94_722, Vec3::new(-0.20, 0.0, -0.17), Vec3::new(0.16, 0.72, 0.20)),
        ("cornell_box/CornellBox.glb", 36, Vec3::new(-556.0, 0.0, -559.2), Vec3::new(0.0, 548.8, 0.0)),
    ];
    for (file, triangles, min, max) in expected {
        let Some(path) = common::shared_scene(file) else { continue };
        let s = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.triangle_count(), triangles, "{file}");
        let tol = (max - min).length() * 0.01;
        assert!((s.min - min).abs().max_element() < tol && (s.max - max).abs().max_element() < tol, "{file}: {:?}..{:?}", s.min, s.max);
    }
}

/// Loads `path` (which must load) and returns its warnings.
fn load_warnings(path: &Path, options: &LoadOptions) -> (scene::Scene, Vec<String>) {
    match scene::load_with(path, options) {
        Ok(l) => (l.scene, l.warnings),
        Err(e) => panic!("{} should load: {e}", path.display()),
    }
}

/// An edit of a copy of the default scene's JSON and binary; false: write no binary.
type Edit = dyn Fn(&mut Value, &mut Vec<u8>) -> bool;

fn edited(dir: &Path, name: &str, edit: &Edit) -> PathBuf {
    let (gltf, bin) = generate::colonnade();
    let case_dir = dir.join(name.replace(' ', "-"));
    std::fs::create_dir_all(&case_dir).expect("dir");
    let (mut g, mut b) = (gltf, bin);
    let keep_bin = edit(&mut g, &mut b);
    write_scene(&case_dir, &g, keep_bin.then_some(&b[..]))
}

/// Sets the field at JSON `pointer` (its parent must exist).
fn set(pointer: &'static str, value: Value) -> Box<Edit> {
    Box::new(move |g, _| {
        let (parent, key) = pointer.rsplit_once('/').expect("a pointer");
        let object = g.pointer_mut(parent).and_then(Value::as_object_mut).unwrap_or_else(|| panic!("{parent} is an object"));
        object.insert(key.to_string(), value.clone());
        true
    })
}

#[test]
fn bad_scenes_give_one_clear_error() {
    let dir = tmp_dir("bad");

    let missing = dir.join("no-such-scene.gltf");
    assert!(load_error(&missing).contains("cannot read"));

    let garbage = dir.join("garbage.gltf");
    std::fs::write(&garbage, b"\x00\xffthis is not a scene\x13\x37").expect("write");
    assert!(load_error(&garbage).contains("not a glTF"));

    let big: u64 = 1 << 40;
    let cases: Vec<(&str, Box<Edit>, &str)> = vec![
        (
            "only lines",
            Box::new(|g: &mut Value, _: &mut Vec<u8>| {
                for mesh in g["meshes"].as_array_mut().expect("meshes") {
                    mesh["primitives"][0]["mode"] = json!(1);
                }
                true
            }),
            "no triangles",
        ),
        (
            "truncated buffer",
            Box::new(|_, b| {
                b.truncate(b.len() / 2);
                true
            }),
            "buffer",
        ),
        ("missing buffer", Box::new(|_, _| false), "missing"),
        (
            "required extension",
            Box::new(|g, _| {
                g["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
                g["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
                true
            }),
            "KHR_draco_mesh_compression",
        ),
        (
            "index past the vertices",
            Box::new(|_, b| {
                let n = b.len();
                b[n - 2..].copy_from_slice(&500u16.to_le_bytes());
                true
            }),
            "index 500",
        ),
        (
            "no scene",
            Box::new(|g, _| {
                g.as_object_mut().expect("root").remove("scene");
                g["scenes"] = json!([]);
                true
            }),
            "no scene",
        ),
        ("stride smaller than the element", set("/bufferViews/0/byteStride", json!(4)), "byteStride 4 is smaller"),
        ("float indices", set("/accessors/2/componentType", json!(5126)), "must be SCALAR"),
        ("attribute without accessor", set("/meshes/0/primitives/0/attributes/POSITION", json!(99)), "accessor 99 does not exist"),
        ("position of the wrong element type", set("/accessors/0/type", json!("VEC2")), "must be VEC3 of FLOAT"),
        ("position of the wrong component type", set("/accessors/0/componentType", json!(5123)), "must be VEC3 of FLOAT"),
        ("offset near 2^64", set("/accessors/0/byteOffset", json!(u64::MAX - 100)), "overflow"),
        ("count near 2^64", set("/accessors/0/count", json!(u64::MAX / 2)), "budget"),
        ("view past the buffer", set("/bufferViews/2/byteOffset", json!(u64::MAX - 10)), "overflow"),
        (
            "huge sparse accessor",
            Box::new(move |g, _| {
                let sparse = json!({"count": 1, "indices": {"bufferView": 2, "componentType": 5123}, "values": {"bufferView": 0}});
                g["accessors"][0] = json!({"componentType": 5126, "type": "VEC3", "count": big, "sparse": sparse});
                true
            }),
            "budget",
        ),
        ("huge buffer", set("/buffers/0/byteLength", json!(1u64 << 40)), "more than"),
        ("percent-encoding that is not UTF-8", set("/buffers/0/uri", json!("%FF%FE.bin")), "UTF-8"),
        ("absolute buffer path", set("/buffers/0/uri", json!("/dev/zero")), "outside"),
        ("buffer path up and out", set("/buffers/0/uri", json!("../../colonnade.bin")), "outside"),
        ("buffer on the web", set("/buffers/0/uri", json!("https://example.com/colonnade.bin")), "https"),
        (
            "two nodes children of each other",
            Box::new(|g, _| {
                g["nodes"][0]["children"] = json!([1]);
                g["nodes"][1]["children"] = json!([0]);
                true
            }),
            "reached twice",
        ),
        ("a node its own child", set("/nodes/5/children", json!([5])), "reached twice"),
        (
            "a hierarchy deeper than the limit",
            Box::new(|g, _| {
                let n = g["nodes"].as_array().expect("nodes").len();
                for i in 0..300 {
                    g["nodes"].as_array_mut().expect("nodes").push(json!({"children": [n + i + 1]}));
                }
                g["nodes"].as_array_mut().expect("nodes").push(json!({"mesh": 0}));
                g["scenes"][0]["nodes"] = json!([n]);
                true
            }),
            "deeper than",
        ),
        ("a transform that is not finite", set("/nodes/0/scale", json!([1e39, 1.0, 1.0])), "not finite"),
    ];
    for (name, edit, needle) in cases {
        let path = edited(&dir, name, edit.as_ref());
        let message = load_error(&path);
        println!("{name}: {message}");
        assert!(message.contains(needle), "{name}: {message:?} should mention {needle:?}");
        assert!(!message.contains("root:"), "{name}: no file contents in the message: {message:?}");
    }
}

#[test]
fn files_that_are_not_regular_are_refused_without_reading_them() {
    let dir = tmp_dir("fifo");
    let fifo = dir.join("scene.gltf");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status().map(|s| s.success()).unwrap_or(false);
    assert!(made, "mkfifo is needed for this test");
    assert!(load_error(&fifo).contains("not a regular file"));
    let bin_fifo: Box<Edit> = Box::new(|_, _| false);
    let path = edited(&dir, "buffer fifo", bin_fifo.as_ref());
    let made = std::process::Command::new("mkfifo").arg(path.with_file_name(generate::BIN_NAME)).status().map(|s| s.success());
    assert!(made.unwrap_or(false));
    assert!(load_error(&path).contains("not a regular file"));
}

#[test]
fn valid_files_with_what_is_not_drawn_load_with_a_warning() {
    let dir = tmp_dir("warnings");
    let with_primitive = |extra: Value| -> Box<Edit> {
        Box::new(move |g, _| {
            let mut p = g["meshes"][0]["primitives"][0].clone();
            for (k, v) in extra.as_object().expect("object") {
                if v.is_null() {
                    p.as_object_mut().expect("primitive").remove(k);
                    p["attributes"].as_object_mut().expect("attributes").remove("POSITION");
                } else {
                    p[k] = v.clone();
                }
            }
            g["meshes"][0]["primitives"].as_array_mut().expect("primitives").push(p);
            true
        })
    };
    let harmless = ["KHR_texture_transform", "KHR_materials_unlit", "KHR_lights_punctual"];
    let cases: Vec<(&str, Box<Edit>, &str)> = vec![
        ("a lines primitive", with_primitive(json!({"mode": 1})), "Lines"),
        ("a points primitive", with_primitive(json!({"mode": 0})), "Points"),
        ("a primitive without positions", with_primitive(json!({"indices": null})), "POSITION"),
        (
            "harmless required extensions",
            Box::new(move |g, _| {
                g["extensionsUsed"] = json!(harmless);
                g["extensionsRequired"] = json!(harmless);
                true
            }),
            "KHR_lights_punctual",
        ),
        ("a camera with znear 0", set("/cameras/0/perspective/znear", json!(0.0)), "znear 0"),
        ("a camera with yfov 0", set("/cameras/0/perspective/yfov", json!(0.0)), "camera 0 ignored"),
        ("a camera with yfov 180 degrees", set("/cameras/0/perspective/yfov", json!(std::f64::consts::PI)), "camera 0 ignored"),
        ("a camera with yfov 1e30", set("/cameras/0/perspective/yfov", json!(1e30)), "camera 0 ignored"),
    ];
    for (name, edit, needle) in cases {
        let path = edited(&dir, name, edit.as_ref());
        let (scene, warnings) = load_warnings(&path, &LoadOptions::default());
        println!("{name}: {warnings:?}");
        assert!(warnings.iter().any(|w| w.contains(needle)), "{name}: {warnings:?} should mention {needle:?}");
        assert!(scene.triangle_count() > 0);
        if name.contains("yfov") {
            assert!(scene.camera.is_none(), "{name}: the broken camera is not used");
        }
        if name.contains("znear") {
            assert!(scene.camera.is_some_and(|c| c.near > 0.0), "{name}: znear repaired");
        }
    }
}

#[test]
fn buffer_uris_are_percent_decoded_and_outside_paths_need_a_flag() {
    let dir = tmp_dir("uris");
    let spaced: Box<Edit> = Box::new(|g, _| {
        g["buffers"][0]["uri"] = json!("my%20mesh.bin");
        true
    });
    let path = edited(&dir, "spaced", spaced.as_ref());
    std::fs::rename(path.with_file_name(generate::BIN_NAME), path.with_file_name("my mesh.bin")).expect("rename");
    assert!(scene::load(&path).is_ok(), "my%20mesh.bin names \"my mesh.bin\"");

    let up: Box<Edit> = Box::new(|g, _| {
        g["buffers"][0]["uri"] = json!("../shared.bin");
        true
    });
    let path = edited(&dir, "up", up.as_ref());
    std::fs::rename(path.with_file_name(generate::BIN_NAME), dir.join("shared.bin")).expect("rename");
    assert!(load_error(&path).contains("outside"));
    let open = LoadOptions { allow_outside: true, ..LoadOptions::default() };
    assert!(scene::load_with(&path, &open).is_ok(), "followed with allow_outside");
}

/// A glTF orthographic camera becomes an orthographic view of its ymag and far plane; a
/// broken one is ignored with a warning.
#[test]
fn orthographic_cameras_load_with_their_extent() {
    let dir = tmp_dir("ortho");
    let ortho = |ymag: f64| -> Box<Edit> {
        Box::new(move |g, _| {
            g["cameras"][0] = json!({ "type": "orthographic", "orthographic": { "xmag": 16.0, "ymag": ymag, "znear": 0.5, "zfar": 40.0 } });
            true
        })
    };
    let path = edited(&dir, "ortho", ortho(9.0).as_ref());
    let (scene, warnings) = load_warnings(&path, &LoadOptions::default());
    let camera = scene.camera.expect("the orthographic camera is used");
    assert_eq!(camera.ortho, Some(9.0));
    assert_eq!((camera.near, camera.far), (0.5, 40.0));
    assert!(warnings.iter().any(|w| w.contains("xmag")), "{warnings:?}");
    let path = edited(&dir, "ortho-broken", ortho(-1.0).as_ref());
    let (scene, warnings) = load_warnings(&path, &LoadOptions::default());
    assert!(scene.camera.is_none() && warnings.iter().any(|w| w.contains("ymag")), "{warnings:?}");
}

/// A mirroring node transform reverses its triangles' winding, so that counter-clockwise
/// stays the front face (what G-buffer normals of back faces rely on).
#[test]
fn mirrored_nodes_keep_counter_clockwise_front_faces() {
    let dir = tmp_dir("mirror");
    let plain = edited(&dir, "plain", &|_, _| true);
    let mirrored = edited(&dir, "mirrored", &|g, _| {
        for node in g["nodes"].as_array_mut().expect("nodes") {
            if node.get("mesh").is_some() {
                node["scale"] = json!([-1.0, 1.0, 1.0]);
                node.as_object_mut().expect("node").remove("matrix");
            }
        }
        true
    });
    let (a, _) = load_warnings(&plain, &LoadOptions::default());
    let (b, _) = load_warnings(&mirrored, &LoadOptions::default());
    assert_eq!(a.indices.len(), b.indices.len());
    assert_ne!(a.positions, b.positions, "the mirror applied");
    let winding = |s: &scene::Scene, t: usize| {
        let [p0, p1, p2] = [0, 1, 2].map(|k| s.positions[s.indices[3 * t + k] as usize]);
        let n = (p1 - p0).cross(p2 - p0);
        // The triangle's geometric normal agrees with its vertex normals: front is CCW.
        s.normals[s.indices[3 * t] as usize].map(|vn| n.dot(vn))
    };
    for t in 0..b.triangle_count() {
        if let (Some(x), Some(y)) = (winding(&a, t), winding(&b, t)) {
            assert!(x.signum() == y.signum() || x.abs() < 1e-9, "triangle {t}: winding against its normals changed ({x} vs {y})");
        }
    }
}
