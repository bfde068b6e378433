//! Linear depth and reconstructed normals of known planes against their analytic values,
//! at odd sizes, and every real scene's depth inside its bounds.

mod common;

use common::*;
use deinterleaved_ssao::scene::{Camera, DrawRange, Scene};
use deinterleaved_ssao::ssao::reference::decode_normal;
use deinterleaved_ssao::ssao::{AoParams, Mode, Renderer, Show};
use glam::Vec3;

fn quad_scene(corners: [Vec3; 4]) -> Scene {
    let min = corners.iter().fold(Vec3::splat(f32::MAX), |a, &c| a.min(c));
    let max = corners.iter().fold(Vec3::splat(f32::MIN), |a, &c| a.max(c));
    Scene {
        path: "quad".into(),
        positions: corners.to_vec(),
        normals: vec![None; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        draws: vec![DrawRange { first_index: 0, index_count: 6 }],
        min,
        max,
        camera: None,
    }
}

/// Camera at the origin looking down -z, 60 degree vertical field of view.
fn origin_camera() -> Camera {
    Camera { eye: Vec3::ZERO, forward: Vec3::NEG_Z, up: Vec3::Y, fov_y_deg: 60.0, near: 0.01, far: 1000.0 }
}

fn render_normals(r: &Renderer, camera: Camera) {
    let s = deinterleaved_ssao::ssao::FrameSettings { show: Show::Normals, ..settings(Mode::Deinterleaved, camera, AoParams::default()) };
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
            let r = Renderer::new(gpu, &plane, w, h).expect("renderer");
            render_normals(&r, origin_camera());
            let z = read_f32(&r, &r.targets.view_z, 0);
            for (i, v) in z.data.iter().enumerate() {
                assert!((v - 5.0).abs() < 5e-5, "{w}x{h}: pixel {i} has view z {v}, want 5");
            }
            for (i, &e) in read_rgba8(&r, &r.targets.normals).data.iter().enumerate() {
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
        let r = Renderer::new(gpu, &ground, w, h).expect("renderer");
        let camera = origin_camera();
        render_normals(&r, camera);
        let z = read_f32(&r, &r.targets.view_z, 0);
        let normals = read_rgba8(&r, &r.targets.normals);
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
            let r = Renderer::new(gpu, &scene, 641, 359).expect("renderer");
            r.render(&settings(Mode::Deinterleaved, camera, AoParams::default())).expect("render");
            let z = read_f32(&r, &r.targets.view_z, 0);
            let surface: Vec<f32> = z.data.iter().copied().filter(|&v| v < camera.far).collect();
            assert!(surface.len() > z.data.len() / 10, "{file}: only {} pixels hit the scene", surface.len());
            for v in surface {
                assert!(v >= camera.near * 0.999 && v <= farthest * 1.001, "{file}: view z {v} outside [{}, {farthest}]", camera.near);
            }
        });
    }
}
