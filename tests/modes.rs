//! How close every mode is to the full-resolution baseline, with blur on, on Sibenik at
//! 1920x1080 and on the default scene. The deinterleaved modes must look "very close", as
//! the paper says (a PSNR floor and a bound on the largest difference); they differ because
//! their samples snap to layer texels. The random mode is the baseline's image; the previous
//! art (mixed resolution, mip chain) trades quality by design, so its floor only catches a
//! broken mode. docs/strategies.md has the numbers.

mod common;

use common::*;
use deinterleaved_ssao::metrics::agreement;
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::{Camera, Scene};
use deinterleaved_ssao::ssao::{AoParams, Backend, Mode};

/// The least PSNR (dB) and the largest difference a mode may have against the baseline.
fn floor(mode: Mode) -> (f64, f32) {
    match mode {
        Mode::Random => (90.0, 0.01),
        Mode::MixedRes | Mode::Mip => (33.0, 0.4),
        _ => (40.0, 0.3),
    }
}

fn modes_agree(scene: &Scene, camera: Camera, width: u32, height: u32) {
    with_gpu(|gpu| {
        let r = Renderer::new(gpu, scene, &Renderer::default_desc(width, height)).expect("renderer");
        let params = AoParams::default();
        let final_ao = |mode| {
            r.render(&settings(mode, camera, params.clone())).expect("render");
            r.read_final_ao(0, params.power).expect("readback")
        };
        let full = final_ao(Mode::Full);
        for mode in Mode::ALL.into_iter().filter(|&m| m != Mode::Full) {
            let g = agreement(&full, &final_ao(mode));
            println!(
                "{}: {width}x{height}: PSNR {:.2} dB, max |full - {}| {:.4}, mean {:.5}",
                scene.path.display(),
                g.psnr_db,
                mode.name(),
                g.max_diff,
                g.mean_diff
            );
            let (min_psnr, max_diff) = floor(mode);
            assert!(g.psnr_db >= min_psnr, "{}: PSNR {} dB below {min_psnr}", mode.name(), g.psnr_db);
            assert!(g.max_diff <= max_diff, "{}: max difference {} above {max_diff}", mode.name(), g.max_diff);
        }
    });
}

#[test]
fn modes_agree_on_sibenik_at_1080p() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let scene = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
    modes_agree(&scene, sibenik_camera(&scene), 1920, 1080);
}

#[test]
fn modes_agree_on_the_default_scene() {
    let scene = default_scene();
    modes_agree(&scene, scene.default_camera(), 641, 359);
}

#[test]
fn a_centimetre_scene_with_units_per_metre_100_matches_the_metre_scene() {
    let metres = default_scene();
    let mut centimetres = metres.clone();
    centimetres.positions.iter_mut().for_each(|p| *p *= 100.0);
    centimetres.min *= 100.0;
    centimetres.max *= 100.0;
    let cam_m = metres.default_camera();
    let cam_cm = Camera { eye: cam_m.eye * 100.0, near: cam_m.near * 100.0, far: cam_m.far * 100.0, ..cam_m };
    let params_cm = AoParams { units_per_metre: 100.0, ..AoParams::default() };
    let finals: Vec<Vec<f32>> = [(&metres, cam_m, AoParams::default()), (&centimetres, cam_cm, params_cm)]
        .into_iter()
        .map(|(scene, camera, params)| {
            with_gpu(|gpu| {
                let r = Renderer::new(gpu, scene, &Renderer::default_desc(203, 117)).expect("renderer");
                r.render(&settings(Mode::Deinterleaved, camera, params.clone())).expect("render");
                r.read_final_ao(0, params.power).expect("readback")
            })
        })
        .collect();
    let g = agreement(&finals[0], &finals[1]);
    println!("metres vs centimetres: PSNR {:.1} dB, max {:.4}", g.psnr_db, g.max_diff);
    assert!(g.psnr_db > 50.0 && g.max_diff < 0.05, "PSNR {} dB, max {}", g.psnr_db, g.max_diff);
}

/// The random mode visits the same directions as the baseline in another order, so its
/// image is the baseline's up to float rounding: within 1/255 at every pixel of the 8-bit
/// output, on raster and compute units.
fn random_agrees_with_full(scene: &Scene, camera: Camera, width: u32, height: u32) {
    with_gpu(|gpu| {
        let r = Renderer::new(gpu, scene, &Renderer::default_desc(width, height)).expect("renderer");
        for backend in [Backend::Raster, Backend::FusedCompute] {
            let output = |mode| {
                let mut frame = settings(mode, camera, AoParams::default());
                frame.ao.backend = backend;
                r.render(&frame).expect("render");
                r.read_output().expect("readback")
            };
            let (full, random) = (output(Mode::Full), output(Mode::Random));
            let worst = full.iter().zip(&random).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
            let differing = full.iter().zip(&random).filter(|(a, b)| a != b).count();
            println!("{} {width}x{height}: random vs full: max {worst}/255, {differing} channel values differ", backend.name());
            assert!(worst <= 1, "{}: random differs from full by {worst}/255", backend.name());
        }
    });
}

#[test]
fn random_agrees_with_full_within_1_255_on_the_default_scene() {
    let scene = default_scene();
    random_agrees_with_full(&scene, scene.default_camera(), 641, 359);
}

#[test]
fn random_agrees_with_full_within_1_255_on_sibenik() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let scene = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
    random_agrees_with_full(&scene, sibenik_camera(&scene), 1920, 1080);
}
