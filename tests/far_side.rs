//! The far side: the renderer's pass over the scene's back faces, what the AO stage makes
//! of it (linear, then deinterleaved like the depth), how often each case occurs on a
//! scene, and what it changes: beside a thin slab and a thick block, the bitmask with the
//! far side measured against the ray-traced truth and against one thickness for both.

mod common;

use common::*;
use deinterleaved_ssao::quality::metrics;
use deinterleaved_ssao::renderer::far_side::FarSideCases;
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::{Camera, Scene};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Estimator, Mode};
use deinterleaved_ssao::truth::{Tracer, TruthParams};
use glam::Vec3;

/// The closed box from `min` to `max`, its faces wound counter-clockwise seen from outside.
fn block(min: Vec3, max: Vec3, positions: &mut Vec<Vec3>, indices: &mut Vec<u32>) {
    let corner = |i: u32| {
        Vec3::new(if i & 1 != 0 { max.x } else { min.x }, if i & 2 != 0 { max.y } else { min.y }, if i & 4 != 0 { max.z } else { min.z })
    };
    let first = positions.len() as u32;
    positions.extend((0..8).map(corner));
    // Each face's corners, counter-clockwise from outside.
    const FACES: [[u32; 4]; 6] = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    for [a, b, c, d] in FACES {
        indices.extend([a, b, c, a, c, d].map(|i| first + i));
    }
}

/// A wall (a box 0.2 m deep behind z = 0) with a slab 4 cm thick and a block 1.5 m deep
/// standing free before it side by side, both 1.2 m tall and 1.6 m wide, their backs 1.3 m
/// and 0.3 m from the wall.
fn slab_and_block() -> Scene {
    let (mut positions, mut indices) = (Vec::new(), Vec::new());
    block(Vec3::new(-8.0, -4.0, -0.2), Vec3::new(8.0, 5.0, 0.0), &mut positions, &mut indices);
    block(Vec3::new(-2.2, 0.0, 1.3), Vec3::new(-0.6, 1.2, 1.34), &mut positions, &mut indices);
    block(Vec3::new(0.6, 0.0, 0.3), Vec3::new(2.2, 1.2, 1.8), &mut positions, &mut indices);
    Scene::of_triangles("slab and block", positions, indices)
}

fn camera() -> Camera {
    Camera::look_at(Vec3::new(0.0, 0.6, 6.5), Vec3::new(0.0, 0.6, 0.0), 50.0, 30.0)
}

#[test]
fn the_far_side_is_each_closed_surfaces_back() {
    let scene = slab_and_block();
    let camera = camera();
    let (w, h) = (161, 91);
    with_gpu(|gpu| {
        let r = Renderer::new(gpu, &scene, &AoDesc { far_side: true, ..Renderer::default_desc(w, h) }).expect("renderer");
        r.render(&settings(Mode::Deinterleaved, camera, AoParams::preset(Estimator::Bitmask))).expect("render");
        let view_z = read_f32(&r, r.targets().full.view_z(), 0);
        let far_z = read_f32(&r, r.targets().full.far_z(), 0);
        let radius = AoParams::preset(Estimator::Bitmask).effective_radius();
        let cases = FarSideCases::of(&view_z.data, &far_z.data, camera.far, radius);
        println!("slab and block {w}x{h}: {cases}");
        // Every surface of this scene is closed: each covered pixel has a back behind it,
        // but for a few on the objects' outlines, where a side face seen edge-on covers the
        // pixel centre in both passes.
        assert!(cases.at_front + cases.beyond <= cases.covered() / 1000, "{cases:?}");
        // The slab's front face (its middle, seen square on) ends 4 cm behind, give or take
        // the view ray's slant; the block's 1.5 m behind.
        let depth_at = |px: (i32, i32)| far_z.at(px.0, px.1) - view_z.at(px.0, px.1);
        let slab = scene_pixel(&camera, (w, h), Vec3::new(-1.4, 0.6, 1.34));
        let block = scene_pixel(&camera, (w, h), Vec3::new(1.4, 0.6, 1.8));
        println!("depth behind the slab's front {:.3} m, the block's {:.3} m", depth_at(slab), depth_at(block));
        assert!((depth_at(slab) - 0.04).abs() < 0.02, "slab: {}", depth_at(slab));
        assert!((depth_at(block) - 1.5).abs() < 0.2, "block: {}", depth_at(block));
    });
}

/// The pixel that sees `p` (the camera's view: -z forward, y up; pixel rows run down).
fn scene_pixel(camera: &Camera, (w, h): (u32, u32), p: Vec3) -> (i32, i32) {
    let v = camera.view().transform_point3(p);
    let tan_y = (camera.fov_y_deg.to_radians() * 0.5).tan();
    let (x, y) = (v.x / -v.z / (tan_y * w as f32 / h as f32), -v.y / -v.z / tan_y);
    (((x * 0.5 + 0.5) * w as f32) as i32, ((y * 0.5 + 0.5) * h as f32) as i32)
}

/// Beside the thin slab a fixed thickness of 1 m makes it reach to 0.34 m from the wall
/// (the wall around it darkens as if it stood there), and beside the thick block it ends the
/// block 0.8 m from the wall where it reaches to 0.3 m; the far side measures both (each
/// sample's span twice its measured depth: the preset's far-side scale). The bitmask with
/// the far side is closer to the ray-traced truth than with either one thickness over the
/// wall around each (its mean error after the image's gain and offset fit) and over the
/// whole image, full resolution and deinterleaved.
#[test]
fn the_far_side_brings_the_bitmask_closer_to_the_truth() {
    let scene = slab_and_block();
    let camera = camera();
    let (w, h) = (161, 91);
    let params = AoParams { blur: false, ..AoParams::preset(Estimator::Bitmask) };
    let truth = Tracer::new(&scene)
        .trace(&camera, &TruthParams { width: w, height: h, radius: params.radius, spp: 256 }, &indicatif::ProgressBar::hidden())
        .0;
    let covered: Vec<bool> = truth.iter().map(|p| p.view_z.is_some()).collect();
    let reference: Vec<f32> = truth.iter().map(|p| p.ao).collect();
    // The wall's pixels within 12 of an object's outline: left of x = 0 the slab's, right
    // of it the block's.
    let wall = |x: i32, y: i32| truth[(y as u32 * w + x as u32) as usize].view_z.is_some_and(|z| z > 6.0);
    let near_object = |x: i32, y: i32| {
        (-12..=12).any(|dy: i32| {
            (-12..=12).any(|dx: i32| {
                let (sx, sy) = (x + dx, y + dy);
                sx >= 0 && sy >= 0 && sx < w as i32 && sy < h as i32 && !wall(sx, sy)
            })
        })
    };
    let band: Vec<(i32, i32)> =
        (0..h as i32).flat_map(|y| (0..w as i32).map(move |x| (x, y))).filter(|&(x, y)| wall(x, y) && near_object(x, y)).collect();
    with_gpu(|gpu| {
        for mode in [Mode::Full, Mode::Deinterleaved] {
            let mut rows = Vec::new();
            for (far_side, thickness) in [(false, 1.0), (false, 0.05), (true, 1.0)] {
                let desc = AoDesc { far_side, ..Renderer::default_desc(w, h) };
                let r = Renderer::new(gpu, &scene, &desc).expect("renderer");
                r.render(&settings(mode, camera, AoParams { thickness, ..params.clone() })).expect("render");
                let ao = r.read_final_ao(0, 1.0).expect("readback");
                let fit = metrics::compare(&ao, &reference, &covered, (w, h));
                let mean_error = |left: bool| {
                    let errors: Vec<f32> = band
                        .iter()
                        .filter(|&&(x, _)| (x < w as i32 / 2) == left)
                        .map(|&(x, y)| (y as u32 * w + x as u32) as usize)
                        .map(|i| (fit.gain as f32 * ao[i] + fit.offset as f32 - reference[i]).abs())
                        .collect();
                    errors.iter().sum::<f32>() / errors.len().max(1) as f32
                };
                let (beside_slab, beside_block) = (mean_error(true), mean_error(false));
                println!(
                    "{} far side {far_side} thickness {thickness}: fitted {:.2} dB, r {:.3}; error beside the slab {beside_slab:.4}, the block {beside_block:.4}",
                    mode.name(),
                    fit.fitted.psnr_db,
                    fit.correlation
                );
                rows.push((fit.fitted.psnr_db, beside_slab, beside_block));
            }
            let (thick, thin, measured) = (rows[0], rows[1], rows[2]);
            assert!(measured.1 < thick.1, "{}: beside the slab {} against {} with 1 m", mode.name(), measured.1, thick.1);
            assert!(measured.2 < thin.2, "{}: beside the block {} against {} with 5 cm", mode.name(), measured.2, thin.2);
            assert!(
                measured.0 > thick.0 && measured.0 > thin.0,
                "{}: fitted PSNR {measured:?} against {thick:?} and {thin:?}",
                mode.name()
            );
        }
    });
}
