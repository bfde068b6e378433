//! Linear depth and reconstructed normals of known planes against their analytic values,
//! at odd sizes, and every real scene's depth inside its bounds.

mod common;

use common::*;
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::{Camera, Scene};
use deinterleaved_ssao::ssao::reference::decode_normal;
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Mode, Normals, Show};
use glam::Vec3;

fn quad_scene(corners: [Vec3; 4]) -> Scene {
    Scene::of_triangles("quad", corners.to_vec(), vec![0, 1, 2, 0, 2, 3])
}

/// Camera at the origin looking down -z, 60 degree vertical field of view.
fn origin_camera() -> Camera {
    Camera { eye: Vec3::ZERO, forward: Vec3::NEG_Z, up: Vec3::Y, fov_y_deg: 60.0, ortho: None, near: 0.01, far: 1000.0, finite_far: false }
}

fn render_normals(r: &Renderer, camera: Camera) {
    let mut s = settings(Mode::Deinterleaved, camera, AoParams::default());
    s.look.show = Show::Normals;
    r.render(&s).expect("render");
}

#[test]
fn frontal_plane_has_constant_depth_and_faces_the_camera() {
    let plane = quad_scene([
        Vec3::new(-100.0, -100.0, -5.0),
        Vec3::new(100.0, -100.0, -5.0),
        Vec3::new(100.0, 100.0, -5.0),
        Vec3::new(-100.0, 100.0, -5.0),
    ]);
    for (w, h) in [(1, 1), (7, 5), (641, 359)] {
        with_gpu(|gpu| {
            let r = Renderer::new(gpu, &plane, &Renderer::default_desc(w, h)).expect("renderer");
            render_normals(&r, origin_camera());
            let z = read_f32(&r, r.targets().full.view_z(), 0);
            for (i, v) in z.data.iter().enumerate() {
                assert!((v - 5.0).abs() < 5e-5, "{w}x{h}: pixel {i} has view z {v}, want 5");
            }
            for (i, &e) in read_rgba8(&r, r.normals()).data.iter().enumerate() {
                let n = decode_normal(e);
                assert!((n - Vec3::new(0.0, 0.0, -1.0)).length() < 0.02, "{w}x{h}: pixel {i} has normal {n:?}");
            }
        });
    }
}

#[test]
fn ground_plane_depth_and_normal_are_analytic() {
    // y = -1 below a camera looking at the horizon: z = 1 / (ndc_y * tan(fov/2)).
    let ground = quad_scene([
        Vec3::new(-2000.0, -1.0, 10.0),
        Vec3::new(2000.0, -1.0, 10.0),
        Vec3::new(2000.0, -1.0, -2000.0),
        Vec3::new(-2000.0, -1.0, -2000.0),
    ]);
    let (w, h) = (321u32, 181u32);
    with_gpu(|gpu| {
        let r = Renderer::new(gpu, &ground, &Renderer::default_desc(w, h)).expect("renderer");
        let camera = origin_camera();
        render_normals(&r, camera);
        let z = read_f32(&r, r.targets().full.view_z(), 0);
        let normals = read_rgba8(&r, r.normals());
        let tan = camera.tan_half_fov_y();
        let mut checked = 0;
        for y in 0..h as i32 {
            let ndc_y = (y as f32 + 0.5) / h as f32 * 2.0 - 1.0;
            for x in 0..w as i32 {
                let got = z.at(x, y);
                if ndc_y <= 0.0 {
                    assert_eq!(got, camera.far, "({x}, {y}) above the horizon is background");
                    continue;
                }
                let want = 1.0 / (ndc_y * tan);
                if want > 200.0 {
                    continue;
                }
                // Rasterizers interpolate depth to different precision at grazing angles
                // (lavapipe: 1e-5 here; an H100: 2.5e-4 at z = 157).
                assert!((got - want).abs() <= want * 1e-3, "({x}, {y}): z {got}, want {want}");
                // Interior rows only: the row next to the horizon mixes in the background.
                if want < 50.0 && y + 1 < h as i32 {
                    let n = decode_normal(normals.at(x, y));
                    assert!((n - Vec3::new(0.0, -1.0, 0.0)).length() < 0.03, "({x}, {y}): normal {n:?}");
                }
                checked += 1;
            }
        }
        assert!(checked > (w * h / 3) as usize, "only {checked} pixels checked");
    });
}

#[test]
fn shared_scenes_render_with_depth_inside_their_bounds() {
    let scenes = [("sibenik/sibenik.gltf", true), ("flight_helmet/FlightHelmet.gltf", false), ("cornell_box/CornellBox.glb", false)];
    for (file, is_sibenik) in scenes {
        let Some(path) = shared_scene(file) else { continue };
        let scene = deinterleaved_ssao::scene::load(&path).expect("loads");
        let camera = if is_sibenik { sibenik_camera(&scene) } else { scene.default_camera() };
        let farthest = (0..8)
            .map(|i| {
                Vec3::new([scene.min.x, scene.max.x][i & 1], [scene.min.y, scene.max.y][i >> 1 & 1], [scene.min.z, scene.max.z][i >> 2])
            })
            .map(|corner| (corner - camera.eye).length())
            .fold(0.0, f32::max);
        with_gpu(|gpu| {
            let r = Renderer::new(gpu, &scene, &Renderer::default_desc(641, 359)).expect("renderer");
            r.render(&settings(Mode::Deinterleaved, camera, AoParams::default())).expect("render");
            let z = read_f32(&r, r.targets().full.view_z(), 0);
            let surface: Vec<f32> = z.data.iter().copied().filter(|&v| v < camera.far).collect();
            assert!(surface.len() > z.data.len() / 10, "{file}: only {} pixels hit the scene", surface.len());
            for v in surface {
                assert!(v >= camera.near * 0.999 && v <= farthest * 1.001, "{file}: view z {v} outside [{}, {farthest}]", camera.near);
            }
        });
    }
}

/// The ground plane of `ground_plane_depth_and_normal_are_analytic`, with or without a
/// NORMAL of its own.
fn ground(normal: Option<Vec3>) -> Scene {
    let mut s = quad_scene([
        Vec3::new(-2000.0, -1.0, 10.0),
        Vec3::new(2000.0, -1.0, 10.0),
        Vec3::new(2000.0, -1.0, -2000.0),
        Vec3::new(-2000.0, -1.0, -2000.0),
    ]);
    s.normals = vec![normal; 4];
    s
}

/// G-buffer normals, given or (without NORMAL) the flat face normal, are the plane's: up
/// in the world, (0, -1, 0) in the AO passes' view space (y down).
#[test]
fn gbuffer_normals_of_a_plane_are_analytic_given_or_flat() {
    let (w, h) = (161u32, 91u32);
    for normal in [Some(Vec3::Y), None] {
        with_gpu(|gpu| {
            let desc = AoDesc { normals: Normals::Gbuffer, ..Renderer::default_desc(w, h) };
            let r = Renderer::new(gpu, &ground(normal), &desc).expect("renderer");
            render_normals(&r, origin_camera());
            let z = read_f32(&r, r.targets().full.view_z(), 0);
            let normals = read_rgba8(&r, r.normals());
            let mut checked = 0;
            for y in 0..h as i32 {
                for x in 0..w as i32 {
                    let n = decode_normal(normals.at(x, y));
                    let want = if z.at(x, y) < origin_camera().far { Vec3::new(0.0, -1.0, 0.0) } else { Vec3::new(0.0, 0.0, -1.0) };
                    assert!((n - want).length() < 0.02, "NORMAL {normal:?}: ({x}, {y}) has normal {n:?}, want {want:?}");
                    checked += usize::from(z.at(x, y) < origin_camera().far);
                }
            }
            assert!(checked > (w * h / 3) as usize, "only {checked} pixels on the plane");
        });
    }
}

/// With MSAA every sample's linear depth is the plane's at that sample's position (the
/// standard 4x positions, where the device uses them).
#[test]
fn msaa_samples_have_the_depth_of_their_positions() {
    const STANDARD_4X: [(f32, f32); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];
    let (w, h) = (97u32, 61u32);
    with_gpu(|gpu| {
        assert!(gpu.properties.limits.standard_sample_locations == ash::vk::TRUE, "the test device uses standard sample positions");
        let desc = AoDesc { samples: 4, ..Renderer::default_desc(w, h) };
        let r = Renderer::new(gpu, &ground(None), &desc).expect("renderer");
        let camera = origin_camera();
        render_normals(&r, camera);
        let tan = camera.tan_half_fov_y();
        for (s, (_, sy)) in STANDARD_4X.iter().enumerate() {
            let z = read_f32(&r, r.targets().full.view_z(), s as u32);
            for y in 0..h as i32 {
                let ndc_y = (y as f32 + sy) / h as f32 * 2.0 - 1.0;
                let want = 1.0 / (ndc_y * tan);
                if ndc_y <= 0.0 || want > 200.0 {
                    continue;
                }
                for x in 0..w as i32 {
                    let got = z.at(x, y);
                    assert!((got - want).abs() <= want * 1e-3, "sample {s} at ({x}, {y}): z {got}, want {want}");
                }
            }
        }
    });
}

/// A sample count the device cannot render or sample is refused with the limit it lacks.
#[test]
fn unsupported_sample_counts_are_refused_by_name() {
    with_gpu(|gpu| {
        let l = &gpu.properties.limits;
        for samples in [2u32, 8] {
            let flag = ash::vk::SampleCountFlags::from_raw(samples);
            let supported = l.framebuffer_depth_sample_counts.contains(flag) && l.sampled_image_depth_sample_counts.contains(flag);
            let desc = AoDesc { samples, ..Renderer::default_desc(33, 17) };
            match Renderer::new(gpu, &ground(None), &desc) {
                Ok(_) => assert!(supported, "{samples}x was accepted, but the device does not offer it"),
                Err(e) => {
                    let message = e.to_string();
                    assert!(!supported, "{samples}x was refused on a device that offers it: {message}");
                    assert!(message.contains(&format!("{samples}x MSAA")) && message.contains("SampleCounts"), "{message}");
                }
            }
        }
    });
}
