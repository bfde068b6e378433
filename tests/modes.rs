//! The two modes agree as the paper says ("looks very close"): a PSNR floor and a bound on
//! the largest difference, with blur on, on Sibenik at 1920x1080 and on the default scene.
//! They differ because deinterleaved samples snap to quarter-resolution texels.

mod common;

use common::*;
use deinterleaved_ssao::scene::{Camera, Scene};
use deinterleaved_ssao::ssao::compare::agreement;
use deinterleaved_ssao::ssao::{AoParams, Mode, Renderer};

fn modes_agree(scene: &Scene, camera: Camera, width: u32, height: u32, min_psnr: f64, max_diff: f32) {
    with_gpu(|gpu| {
        let r = Renderer::new(gpu, scene, width, height).expect("renderer");
        let params = AoParams::default();
        let mut finals = Vec::new();
        for mode in Mode::ALL {
            r.render(&settings(mode, camera, params.clone())).expect("render");
            finals.push(r.read_final_ao(0, params.power).expect("readback"));
        }
        let g = agreement(&finals[0], &finals[1]);
        println!(
            "{}: {width}x{height}: PSNR {:.2} dB, max |full - deinterleaved| {:.4}, mean {:.5}",
            scene.path.display(),
            g.psnr_db,
            g.max_diff,
            g.mean_diff
        );
        assert!(g.psnr_db >= min_psnr, "PSNR {} dB below {min_psnr}", g.psnr_db);
        assert!(g.max_diff <= max_diff, "max difference {} above {max_diff}", g.max_diff);
    });
}

#[test]
fn modes_agree_on_sibenik_at_1080p() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let scene = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
    modes_agree(&scene, sibenik_camera(&scene), 1920, 1080, 40.0, 0.3);
}

#[test]
fn modes_agree_on_the_default_scene() {
    let scene = default_scene();
    modes_agree(&scene, scene.default_camera(), 641, 359, 40.0, 0.3);
}
