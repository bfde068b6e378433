//! Alpha-masked surfaces (glTF's alphaMode MASK): a quad with a checkerboard cut out of it
//! in front of a wall. The depth passes (the pre-pass in each of its forms, the far side, the
//! shadow map) and the ray tracer cut it out the same way, so the GPU's depth matches the
//! traced one where the quad's holes show the wall, and the AO around the holes is closer to
//! the truth than the quad drawn whole makes it.

mod common;

use common::*;
use deinterleaved_ssao::quality::metrics;
use deinterleaved_ssao::renderer::{LitView, Renderer, View};
use deinterleaved_ssao::scene::load::DrawRange;
use deinterleaved_ssao::scene::material::mip_chain;
use deinterleaved_ssao::scene::{Camera, Material, Scene, Texture};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Estimator, Mode, Normals};
use deinterleaved_ssao::truth::{PixelTruth, Tracer, TruthParams};
use glam::Vec3;

const SIZE: (u32, u32) = (201, 115);

/// A 64x64 texture, white, its alpha a 4x4 checkerboard of 16-texel squares (so every mip
/// level down to 4x4 stays 0 or 255: the GPU's trilinear cut is the tracer's).
fn checker() -> Texture {
    let level0: Vec<u8> = (0..64 * 64)
        .flat_map(|i| {
            let (x, y) = (i % 64 / 16, i / 64 / 16);
            [255, 255, 255, if (x + y) % 2 == 0 { 255 } else { 0 }]
        })
        .collect();
    Texture { name: "checker".into(), width: 64, height: 64, levels: mip_chain(64, 64, level0) }
}

/// A wall (z = 0 its front, 0.2 m deep) and, 0.5 m before it, a quad 1.6 m wide and 1.2 m
/// tall with its texture across it; the quad's material is masked where `masked` says so.
fn wall_and_quad(masked: bool) -> Scene {
    let (min, max) = (Vec3::new(-6.0, -3.0, -0.2), Vec3::new(6.0, 4.0, 0.0));
    let corner = |i: u32| {
        Vec3::new(if i & 1 != 0 { max.x } else { min.x }, if i & 2 != 0 { max.y } else { min.y }, if i & 4 != 0 { max.z } else { min.z })
    };
    let mut positions: Vec<Vec3> = (0..8).map(corner).collect();
    let mut indices = Vec::new();
    for [a, b, c, d] in [[0u32, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
        indices.extend([a, b, c, a, c, d]);
    }
    let wall = indices.len() as u32;
    positions.extend([Vec3::new(-0.8, 0.0, 0.5), Vec3::new(0.8, 0.0, 0.5), Vec3::new(0.8, 1.2, 0.5), Vec3::new(-0.8, 1.2, 0.5)]);
    indices.extend([8, 9, 10, 8, 10, 11]);
    let mut scene = Scene::of_triangles("wall and masked quad", positions, indices);
    scene.uvs = [[0.0; 2]; 8].into_iter().chain([[0.0, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]]).collect();
    scene.draws = vec![DrawRange { first_index: 0, index_count: wall }, DrawRange { first_index: wall, index_count: 6 }];
    scene.draw_nodes = vec!["wall".into(), "quad".into()];
    scene.textures = vec![checker()];
    let quad = Material { base_texture: Some(0), alpha_cutoff: masked.then_some(0.5), ..Material::default() };
    scene.materials = vec![quad, Material::default()];
    scene.draw_materials = vec![1, 0];
    scene
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.3, 0.7, 3.6), Vec3::new(0.0, 0.6, 0.0), 45.0, 10.0)
}

fn trace(scene: &Scene, radius: f32, spp: u32) -> Vec<PixelTruth> {
    let params = TruthParams { width: SIZE.0, height: SIZE.1, radius, spp };
    Tracer::new(scene).trace(&camera(), &params, &indicatif::ProgressBar::hidden()).0
}

/// The share of covered pixels whose GPU view depth is within 2 cm of the traced one.
fn depth_agreement(view_z: &[f32], truth: &[PixelTruth]) -> f64 {
    let covered: Vec<(f32, f32)> = view_z.iter().zip(truth).filter_map(|(&z, t)| Some((z, t.view_z?))).collect();
    covered.iter().filter(|(z, t)| (z - t).abs() < 0.02).count() as f64 / covered.len().max(1) as f64
}

/// In every form of the depth pre-pass (depth alone, with G-buffer normals, with motion
/// vectors), with the far side drawn too, and under the lit views (whose shadow map and
/// scene pass cut it out as well), the GPU's depth is the tracer's on all but the holes'
/// edges; the same quad drawn whole disagrees on its holes (8% of the image).
#[test]
fn a_masked_quad_is_cut_out_of_every_depth_pass() {
    let truth = trace(&wall_and_quad(true), 1.0, 1);
    let (w, h) = SIZE;
    let camera = camera();
    let params = AoParams::preset(Estimator::Bitmask);
    with_gpu(|gpu| {
        let base = Renderer::default_desc(w, h);
        let descs = [
            ("depth", base),
            ("g-buffer normals", AoDesc { normals: Normals::Gbuffer, ..base }),
            ("motion vectors", AoDesc { velocity: Some(ash::vk::Format::R16G16_SFLOAT), history: true, ..base }),
            ("far side", AoDesc { far_side: true, ..base }),
        ];
        for (what, desc) in descs {
            let scene = wall_and_quad(true);
            let mut r = Renderer::new(gpu, &scene, &desc).expect("renderer");
            r.render(&settings(Mode::Deinterleaved, camera, params.clone())).expect("render");
            let agreement = depth_agreement(&read_f32(&r, r.targets().full.view_z(), 0).data, &truth);
            println!("{what}: {:.2}% of the covered pixels at the traced depth", 100.0 * agreement);
            assert!(agreement > 0.99, "{what}: {agreement}");
            if desc.far_side {
                // Through a hole the far side is the wall's back, not the quad's.
                let view_z = read_f32(&r, r.targets().full.view_z(), 0);
                let far_z = read_f32(&r, r.targets().full.far_z(), 0);
                let behind: Vec<f32> = view_z.data.iter().zip(&far_z.data).map(|(z, f)| f - z).collect();
                let at_wall = view_z.data.iter().zip(&behind).filter(|(&z, _)| (z - 3.6).abs() < 0.3).collect::<Vec<_>>();
                assert!(at_wall.iter().all(|(_, &d)| d < 0.3), "far side through the holes");
            }
            if what == "depth" {
                r.light(&scene).expect("the lit views");
                let mut frame = settings(Mode::Deinterleaved, camera, params.clone());
                frame.show(View::Lit(LitView::Lit));
                r.render(&frame).expect("a lit frame");
            }
        }
        let r = Renderer::new(gpu, &wall_and_quad(false), &base).expect("renderer");
        r.render(&settings(Mode::Deinterleaved, camera, params)).expect("render");
        let whole = depth_agreement(&read_f32(&r, r.targets().full.view_z(), 0).data, &truth);
        println!("drawn whole: {:.2}% at the traced depth", 100.0 * whole);
        assert!(whole < 0.95, "the quad drawn whole agrees with the cut-out truth on {whole}");
    });
}

/// The AO (full resolution and deinterleaved, GTAO and the bitmask) against the ray-traced
/// truth of the masked scene: the cut-out quad's is closer than the whole quad's, by the
/// fitted PSNR.
#[test]
fn a_cut_out_brings_the_ao_closer_to_the_truth() {
    let (w, h) = SIZE;
    let camera = camera();
    let scene = wall_and_quad(true);
    let params = |e| AoParams { blur: false, ..AoParams::preset(e) };
    let truth = trace(&scene, params(Estimator::Gtao).radius, 128);
    let covered: Vec<bool> = truth.iter().map(|p| p.view_z.is_some()).collect();
    let reference: Vec<f32> = truth.iter().map(|p| p.ao).collect();
    with_gpu(|gpu| {
        for estimator in [Estimator::Gtao, Estimator::Bitmask] {
            for mode in [Mode::Full, Mode::Deinterleaved] {
                let fitted = |masked: bool| {
                    let r = Renderer::new(gpu, &wall_and_quad(masked), &Renderer::default_desc(w, h)).expect("renderer");
                    r.render(&settings(mode, camera, params(estimator))).expect("render");
                    let ao = r.read_final_ao(0, 1.0).expect("readback");
                    metrics::compare(&ao, &reference, &covered, (w, h)).fitted.psnr_db
                };
                let (cut, whole) = (fitted(true), fitted(false));
                println!("{} {}: cut out {cut:.2} dB, drawn whole {whole:.2} dB", estimator.name(), mode.name());
                assert!(cut > whole + 1.0, "{} {}: {cut} against {whole}", estimator.name(), mode.name());
            }
        }
    });
}
