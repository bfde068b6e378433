//! The ray-traced reference, checked against what it must agree with: the GPU's depth (so
//! both halves use one camera), closed forms (an open plane; a floor beside a wall) and its
//! own convergence.

mod common;

use common::*;
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::{Camera, Scene};
use deinterleaved_ssao::ssao::{AoParams, Mode};
use deinterleaved_ssao::truth::{self, PixelTruth, Tracer, TruthParams};
use glam::Vec3;

fn quads(quads: &[[Vec3; 4]]) -> Scene {
    let positions: Vec<Vec3> = quads.iter().flatten().copied().collect();
    let indices: Vec<u32> = (0..quads.len() as u32).flat_map(|q| [0, 1, 2, 0, 2, 3].map(|i| q * 4 + i)).collect();
    Scene::of_triangles("quads", positions, indices)
}

fn floor(half: f32) -> [Vec3; 4] {
    [Vec3::new(-half, 0.0, -half), Vec3::new(half, 0.0, -half), Vec3::new(half, 0.0, half), Vec3::new(-half, 0.0, half)]
}

fn trace(scene: &Scene, camera: &Camera, params: &TruthParams) -> Vec<PixelTruth> {
    Tracer::new(scene).trace(camera, params, &indicatif::ProgressBar::hidden()).0
}

#[test]
fn the_primary_hits_depth_is_the_gpu_depth_pre_pass_linear_depth() {
    let mut scenes = vec![(default_scene(), None)];
    if let Some(path) = shared_scene("sibenik/sibenik.gltf") {
        let s = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
        let camera = sibenik_camera(&s);
        scenes.push((s, Some(camera)));
    }
    for (scene, camera) in scenes {
        let camera = camera.unwrap_or_else(|| scene.default_camera());
        let (w, h) = (321, 181);
        let gpu_z = with_gpu(|gpu| {
            let r = Renderer::new(gpu, &scene, &Renderer::default_desc(w, h)).expect("renderer");
            r.render(&settings(Mode::Full, camera, AoParams::default())).expect("render");
            read_f32(&r, r.targets().full.view_z(), 0).data
        });
        let traced = trace(&scene, &camera, &TruthParams { width: w, height: h, radius: 1.0, spp: 1 });
        let (mut covered, mut agree, mut coverage_differs) = (0, 0, 0);
        for (g, t) in gpu_z.iter().zip(&traced) {
            match (*g < camera.far, t.view_z) {
                (true, Some(z)) => {
                    covered += 1;
                    if (g - z).abs() <= z * 1e-4 {
                        agree += 1;
                    }
                }
                (false, None) => {}
                _ => coverage_differs += 1,
            }
        }
        let share = agree as f64 / covered as f64;
        println!(
            "{}: {agree} of {covered} covered pixels within 1e-4 ({:.4}%), coverage differs at {coverage_differs}",
            scene.path.display(),
            share * 100.0
        );
        assert!(covered > (w * h / 4) as usize, "too few pixels see the scene");
        assert!(share >= 0.999, "only {:.3}% of covered pixels agree", share * 100.0);
        assert!(coverage_differs as f64 <= 0.001 * (w * h) as f64, "{coverage_differs} pixels differ in what they see");
    }
}

#[test]
fn an_open_plane_is_unoccluded_exactly() {
    let scene = quads(&[floor(100.0)]);
    let camera = Camera::look_at(Vec3::new(0.0, 5.0, 8.0), Vec3::ZERO, 50.0, scene.radius());
    let traced = trace(&scene, &camera, &TruthParams { width: 64, height: 36, radius: 2.0, spp: 64 });
    assert!(traced.iter().filter(|p| p.view_z.is_some()).count() > 1000);
    for p in &traced {
        assert_eq!(p.ao, 1.0);
    }
}

/// 1 - E[1 - t^2/R^2] over cosine-weighted directions from a floor point at `d` from a wall
/// (the plane x = d), by a fine midpoint rule over Malley's mapping: the exact integral to
/// about 1e-6.
fn wall_ao(d: f64, r: f64) -> f64 {
    let n = 2000;
    let mut sum = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (u1, u2) = ((i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64);
            let ox = u1.sqrt() * (std::f64::consts::TAU * u2).cos();
            if ox > 0.0 {
                let t = d / ox;
                sum += (1.0 - t * t / (r * r)).max(0.0);
            }
        }
    }
    1.0 - sum / (n * n) as f64
}

#[test]
fn a_floor_point_beside_a_wall_gets_the_integrals_value() {
    let wall = |d: f32| [Vec3::new(d, 0.0, -50.0), Vec3::new(d, 0.0, 50.0), Vec3::new(d, 50.0, 50.0), Vec3::new(d, 50.0, -50.0)];
    let radius = 2.0;
    for d in [0.25f32, 0.5, 1.0, 1.5] {
        let tracer = Tracer::new(&quads(&[floor(50.0), wall(d)]));
        let got = tracer.ao_at(Vec3::ZERO, Vec3::Y, radius, 4096, (0.3, 0.7));
        let want = wall_ao(f64::from(d), f64::from(radius));
        println!("wall at {d}: traced {got:.4}, integral {want:.4}");
        // 4096 low-discrepancy rays: well under a 1/sqrt(4096) = 0.016 Monte Carlo error.
        assert!((f64::from(got) - want).abs() < 0.01, "wall at {d}: traced {got}, integral {want}");
    }
}

#[test]
fn the_error_falls_as_the_rays_per_pixel_grow() {
    let scene = default_scene();
    let camera = scene.default_camera();
    let at = |spp| trace(&scene, &camera, &TruthParams { width: 48, height: 27, radius: 2.0, spp });
    let reference = at(4096);
    let rms = |spp| {
        let img = at(spp);
        let (mut se, mut n) = (0.0f64, 0);
        for (a, b) in img.iter().zip(&reference).filter(|(_, b)| b.view_z.is_some()) {
            se += f64::from(a.ao - b.ao).powi(2);
            n += 1;
        }
        (se / f64::from(n)).sqrt()
    };
    let errors: Vec<(u32, f64)> = [16, 64, 256].map(|spp| (spp, rms(spp))).to_vec();
    println!("RMS error against 4096 rays per pixel: {errors:?}");
    assert!(errors[0].1 > errors[1].1 && errors[1].1 > errors[2].1, "{errors:?}");
    // Monte Carlo would give 4x from 16 to 256; the low-discrepancy sequence does at least
    // as well as the square root.
    assert!(errors[0].1 / errors[2].1 >= 3.0, "{errors:?}");
}

#[test]
fn a_reference_is_cached_and_read_back_the_same() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("truth-cache");
    let _ = std::fs::remove_dir_all(&dir);
    std::env::set_var("DSSAO_TRUTH_CACHE", &dir);
    let scene = default_scene();
    let camera = scene.default_camera();
    let params = TruthParams { width: 40, height: 23, radius: 2.0, spp: 8 };
    let first = truth::cached(&scene, &camera, &params).expect("traced");
    let second = truth::cached(&scene, &camera, &params).expect("from the cache");
    assert_eq!(std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0), 2, "one header and one data file");
    assert_eq!(first.ao, second.ao);
    assert_eq!(first.view_z.iter().map(|z| z.to_bits()).collect::<Vec<_>>(), second.view_z.iter().map(|z| z.to_bits()).collect::<Vec<_>>());
    // The one-bounce reference too (here: the environment is the process's), the light
    // part of its key.
    let light = deinterleaved_ssao::scene::Light::default();
    let first = truth::cached_bounce(&scene, &camera, &light, (40, 23), 4).expect("traced");
    let second = truth::cached_bounce(&scene, &camera, &light, (40, 23), 4).expect("from the cache");
    assert_eq!(std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0), 3, "and one bounce file");
    assert_eq!(first, second);
    assert!(first.iter().any(|c| c.max_element() > 0.0), "the default sun bounces somewhere");
    let dimmer = deinterleaved_ssao::scene::Light { sun: light.sun * 0.5, ..light };
    let other = truth::cached_bounce(&scene, &camera, &dimmer, (40, 23), 4).expect("another light, traced");
    assert_ne!(first, other, "the light is part of the key");
}

/// A floor under an emitting square ceiling (no sun, no sky): one bounce brings the point
/// under the centre the ceiling's radiance times the share of its cosine-weighted view the
/// square fills, the form factor of a parallel square (2/pi)(2 X/sqrt(1+X^2) atan(X/sqrt(1+X^2))),
/// X = half side / height; and a black ceiling brings nothing.
#[test]
fn one_bounce_off_an_emitting_ceiling_is_its_radiance_times_the_form_factor() {
    use deinterleaved_ssao::scene::{Light, Material};
    use deinterleaved_ssao::truth::BounceTracer;
    let (half, height) = (1.0f32, 1.0f32);
    let ceiling =
        [Vec3::new(-half, height, -half), Vec3::new(half, height, -half), Vec3::new(half, height, half), Vec3::new(-half, height, half)];
    let mut scene = quads(&[floor(10.0), ceiling]);
    scene.draws = vec![
        deinterleaved_ssao::scene::DrawRange { first_index: 0, index_count: 6 },
        deinterleaved_ssao::scene::DrawRange { first_index: 6, index_count: 6 },
    ];
    scene.draw_materials = vec![0, 1];
    let emitting = Material { base_colour: [0.0; 4], emissive: [2.0, 1.0, 0.5], ..Material::default() };
    scene.materials = vec![Material::default(), emitting, Material::default()];
    let tracer = Tracer::new(&scene);
    let dark = Light { sun: Vec3::ZERO, sky: Vec3::ZERO, ..Light::default() };
    let bounce = BounceTracer::new(&tracer, &scene, dark);
    let got = bounce.indirect_at(Vec3::ZERO, Vec3::Y, 16384, (0.1, 0.7));
    let x = half / height;
    let s = (1.0 + x * x).sqrt();
    let form_factor = 2.0 / std::f32::consts::PI * 2.0 * (x / s) * (x / s).atan();
    let want = Vec3::new(2.0, 1.0, 0.5) * form_factor;
    println!("form factor {form_factor:.4}: want {want}, got {got}");
    assert!((got - want).abs().max_element() < 0.01 * 2.0, "got {got}, want {want}");
    scene.materials[1].emissive = [0.0; 3];
    let tracer = Tracer::new(&scene);
    let bounce = BounceTracer::new(&tracer, &scene, dark);
    assert_eq!(bounce.indirect_at(Vec3::ZERO, Vec3::Y, 256, (0.1, 0.7)), Vec3::ZERO);
}

/// A white floor beside a white wall under a sun that lights the wall's face: the floor
/// near the wall receives the wall's bounce, more than the floor far from it; with the sun
/// behind the wall (its face in shadow) and no sky, the bounce near it is the floor's own
/// light off the wall's unlit face: nothing.
#[test]
fn a_sunlit_wall_bounces_light_onto_the_floor_beside_it() {
    use deinterleaved_ssao::scene::Light;
    use deinterleaved_ssao::truth::BounceTracer;
    // The wall: x = 0, facing +x, 4 high, 20 wide.
    let wall = [Vec3::new(0.0, 0.0, -10.0), Vec3::new(0.0, 0.0, 10.0), Vec3::new(0.0, 4.0, 10.0), Vec3::new(0.0, 4.0, -10.0)];
    let scene = quads(&[floor(10.0), wall]);
    let tracer = Tracer::new(&scene);
    let sun_on_wall = Light { sun_direction: Vec3::new(1.0, 1.0, 0.0), sun: Vec3::splat(3.0), sky: Vec3::ZERO, ..Light::default() };
    let bounce = BounceTracer::new(&tracer, &scene, sun_on_wall);
    let near = bounce.indirect_at(Vec3::new(0.5, 0.0, 0.0), Vec3::Y, 4096, (0.3, 0.2));
    let far = bounce.indirect_at(Vec3::new(8.0, 0.0, 0.0), Vec3::Y, 4096, (0.3, 0.2));
    println!("bounce near the wall {near}, far from it {far}");
    assert!(near.x > 2.0 * far.x && near.x > 0.05, "near {near}, far {far}");
    let sun_behind = Light { sun_direction: Vec3::new(-1.0, 1.0, 0.0), ..sun_on_wall };
    let bounce = BounceTracer::new(&tracer, &scene, sun_behind);
    let near = bounce.indirect_at(Vec3::new(0.5, 0.0, 0.0), Vec3::Y, 1024, (0.3, 0.2));
    assert!(near.max_element() < 1e-6, "a wall in its own shadow bounced {near}");
}
