//! glTF loading: the default scene, the third-party scenes, every container form, and
//! every bad input giving one error that names the file and the problem.

mod common;

use std::path::{Path, PathBuf};

use deinterleaved_ssao::scene::{self, generate};
use deinterleaved_ssao::Error;
use glam::Vec3;
use serde_json::{json, Value};

fn tmp_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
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
fn default_scene_is_what_the_generator_makes() {
    let dir = tmp_dir("regenerated");
    generate::write(&dir).expect("generate");
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for file in [generate::FILE_NAME, generate::BIN_NAME] {
        let a = std::fs::read(dir.join(file)).expect("generated");
        let b = std::fs::read(committed.join(file)).expect("committed");
        assert!(a == b, "scenes/{file} differs from the generator's output: run `deinterleaved-ssao make-scene`");
    }
}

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

/// Changes a copy of the default scene; false drops its .bin file.
type Edit = dyn Fn(&mut Value, &mut Vec<u8>) -> bool;

#[test]
fn bad_scenes_give_one_clear_error() {
    let (gltf, bin) = generate::colonnade();
    let dir = tmp_dir("bad");

    let missing = dir.join("no-such-scene.gltf");
    assert!(load_error(&missing).contains("cannot read"));

    let garbage = dir.join("garbage.gltf");
    std::fs::write(&garbage, b"\x00\xffthis is not a scene\x13\x37").expect("write");
    assert!(load_error(&garbage).contains("not a glTF"));

    let cases: Vec<(&str, Box<Edit>, &str)> = vec![
        (
            "lines",
            Box::new(|g, _| {
                g["meshes"][0]["primitives"][0]["mode"] = json!(1);
                true
            }),
            "Lines",
        ),
        (
            "points",
            Box::new(|g, _| {
                g["meshes"][0]["primitives"][0]["mode"] = json!(0);
                true
            }),
            "Points",
        ),
        (
            "no position",
            Box::new(|g, _| {
                g["meshes"][0]["primitives"][0]["attributes"].as_object_mut().expect("attributes").remove("POSITION");
                true
            }),
            "POSITION",
        ),
        (
            "truncated buffer",
            Box::new(|_, b| {
                b.truncate(b.len() / 2);
                true
            }),
            "buffer",
        ),
        ("missing buffer", Box::new(|_, _| false), "buffer"),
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
    ];
    for (name, edit, needle) in cases {
        let case_dir = dir.join(name.replace(' ', "-"));
        std::fs::create_dir_all(&case_dir).expect("dir");
        let (mut g, mut b) = (gltf.clone(), bin.clone());
        let keep_bin = edit(&mut g, &mut b);
        let path = write_scene(&case_dir, &g, keep_bin.then_some(&b[..]));
        let message = load_error(&path);
        println!("{name}: {message}");
        assert!(message.contains(needle), "{name}: {message:?} should mention {needle:?}");
    }
}
