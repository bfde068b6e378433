//! The GPU output of each mode, on every backend (raster, compute, compute-per-layer), against
//! the CPU reference, at odd sizes, blur on and off, with every intermediate image poisoned (NaN)
//! before the frame.
//!
//! Tolerance, per pixel of the 8-bit output against the reference in f32: mean error
//! within 0.5/255 (the output's own quantisation is up to 0.5/255 of that), at most 0.01%
//! of pixels more than 2/255 off, none more than 8/255. The rare pixel past 2/255 is a
//! sample offset `floor(ray * dir + 0.5)` that a GPU's fused multiply-add puts on the
//! other side of a half-texel (seen on an H100: one pixel at 2.4/255 of 230k; lavapipe
//! stays within 0.8/255 everywhere). Intermediate checks: view z within 1e-5 relative, normals within
//! 1/255 on 99.9% of pixels, deinterleaved depth layers bit-exact.

mod common;

use common::*;
use deinterleaved_ssao::scene::Camera;
use deinterleaved_ssao::ssao::reference::{self, Grid};
use deinterleaved_ssao::ssao::{AoParams, Backend, FrameSettings, Interleave, Mode, Renderer};

const MEAN_TOL: f32 = 0.5;
const OVER_2_TOL: f32 = 1e-4;
const MAX_TOL: f32 = 8.0;

const BACKENDS: [Backend; 4] = [Backend::Raster, Backend::RasterLayered, Backend::FusedCompute, Backend::ComputePerPass];

/// Every mode in `modes` on every backend, each against the reference, on one renderer.
fn check(modes: &[Mode], width: u32, height: u32, params: AoParams, scene: &deinterleaved_ssao::scene::Scene, camera: Camera) {
    with_gpu(|gpu| {
        let r = Renderer::new(gpu, scene, width, height).expect("renderer");
        for &mode in modes {
            for backend in BACKENDS {
                check_backend(&r, backend, mode, params.clone(), camera);
            }
        }
    });
}

fn check_backend(r: &Renderer, backend: Backend, mode: Mode, params: AoParams, camera: Camera) {
    let (width, height) = (r.width(), r.height());
    let s = FrameSettings { backend, ..settings(mode, camera, params.clone()) };
    r.render(&s).expect("render");
    let depth = read_f32(r, &r.targets.depth, 0);
    let c = r.constants(&s);
    let want = reference::run(mode, &depth, &c, params.blur);

    let view_z = read_f32(r, &r.targets.view_z, 0);
    for (i, (g, w)) in view_z.data.iter().zip(&want.view_z.data).enumerate() {
        assert!((g - w).abs() <= w.abs() * 1e-5, "view z at {i}: GPU {g}, reference {w}");
    }
    if let Some(il) = mode.interleave() {
        let lt = r.targets.layers(il).expect("layer targets");
        // The fused compute schedule keeps its normals deinterleaved: compare them layer
        // by layer, edge texels included.
        let (got, wanted) = if backend == Backend::FusedCompute {
            let layers = (0..il.layers()).map(|i| read_rgba8_layer(r, &lt.normals, i));
            (layers.flat_map(|l| l.data).collect(), reference::deinterleave(&want.normals, il).into_iter().flat_map(|l| l.data).collect())
        } else {
            (read_rgba8(r, &r.targets.normals).data, want.normals.data.clone())
        };
        assert_eq!(got.len(), wanted.len());
        let off = got.iter().zip(&wanted).filter(|(g, w)| g.iter().zip(w.iter()).any(|(a, b)| a.abs_diff(*b) > 1)).count();
        assert!(off as f32 <= got.len() as f32 * 0.001, "{off} normals differ by more than 1/255");
        // The deinterleaved depth is an exact copy of view z, layer by layer.
        let layers = reference::deinterleave(&view_z, il);
        for (i, layer) in layers.iter().enumerate() {
            assert_eq!(&read_f32(r, &lt.z, i as u32), layer, "depth layer {i}");
        }
    }
    let got = read_rgba8(r, &r.targets.output);
    let e = errors(&got, &want.ao);
    println!(
        "{} {} {width}x{height} blur {}: max {:.2}/255, mean {:.4}/255, {:.4}% of pixels over 2/255",
        backend.name(),
        mode.name(),
        params.blur,
        e.max,
        e.mean,
        e.over_2 * 100.0
    );
    if e.mean > MEAN_TOL || e.over_2 > OVER_2_TOL || e.max > MAX_TOL {
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!(
            "error-{}-{}-{width}x{height}.png",
            backend.name(),
            mode.name()
        ));
        save_error_image(&got, &want.ao, &path);
        println!("per-pixel error (x16) written to {}", path.display());
        diagnose(r, &got, &want, &view_z, (backend, mode));
    }
    let what = format!("{} {} {width}x{height}", backend.name(), mode.name());
    assert!(e.mean <= MEAN_TOL, "{what}: mean error {}/255", e.mean);
    assert!(e.over_2 <= OVER_2_TOL, "{what}: {}% of pixels over 2/255", e.over_2 * 100.0);
    assert!(e.max <= MAX_TOL, "{what}: max error {}/255", e.max);
}

/// Prints what the GPU and the reference saw at the worst pixel.
fn diagnose(r: &Renderer, got: &Grid<[u8; 4]>, want: &reference::Reference, view_z: &Grid<f32>, (backend, mode): (Backend, Mode)) {
    let (i, _) = got
        .data
        .iter()
        .zip(&want.ao.data)
        .map(|(g, w)| (g[0] as f32 - w * 255.0).abs())
        .enumerate()
        .fold((0, 0.0), |a, (i, e)| if e > a.1 { (i, e) } else { a });
    let (x, y) = ((i as u32 % got.width) as i32, (i as u32 / got.width) as i32);
    let ao_z = read_rg16f(r, &r.targets.ao[0]);
    println!("worst pixel ({x}, {y}): GPU {:?}, reference {:.4}", got.at(x, y), want.ao.at(x, y) * 255.0);
    println!("  GPU ao_z {:?}, reference ao_z (before blur) {:?}", ao_z.at(x, y), want.ao_z.at(x, y));
    let zs: Vec<f32> = [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1)].iter().map(|(dx, dy)| view_z.clamped(x + dx, y + dy)).collect();
    println!("  view z at the pixel and its 4 neighbours: {zs:?}");
    if let Some(il) = mode.interleave() {
        // The fused compute schedule keeps its normals in layers only.
        let normal = if backend == Backend::FusedCompute {
            let (qx, qy) = il.texel_of(x as u32, y as u32);
            read_rgba8_layer(r, &r.targets.layers(il).expect("layer targets").normals, il.layer_of(x as u32, y as u32))
                .at(qx as i32, qy as i32)
        } else {
            read_rgba8(r, &r.targets.normals).at(x, y)
        };
        println!("  normal GPU {normal:?}, reference {:?}", want.normals.at(x, y));
    }
}

fn no_blur() -> AoParams {
    AoParams { blur: false, ..AoParams::default() }
}

#[test]
fn every_mode_matches_reference_odd_size_blur_off() {
    let scene = default_scene();
    check(&Mode::ALL, 641, 359, no_blur(), &scene, scene.default_camera());
}

#[test]
fn every_mode_matches_reference_odd_size_blur_on() {
    let scene = default_scene();
    check(&Mode::ALL, 333, 187, AoParams::default(), &scene, scene.default_camera());
}

#[test]
fn every_mode_matches_reference_at_tiny_sizes() {
    let scene = default_scene();
    for (w, h) in [(1, 1), (2, 3), (7, 5), (13, 6)] {
        check(&Mode::ALL, w, h, AoParams::default(), &scene, scene.default_camera());
    }
}

#[test]
fn every_mode_matches_reference_without_randomization_and_with_other_parameters() {
    let scene = default_scene();
    let params = AoParams { randomize: false, radius: 0.7, bias: 0.05, power: 1.3, sharpness: 2.0, ..AoParams::default() };
    check(&Mode::ALL, 203, 117, params, &scene, scene.default_camera());
}

#[test]
fn every_mode_matches_reference_on_sibenik() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let scene = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
    check(&Mode::ALL, 321, 179, AoParams::default(), &scene, sibenik_camera(&scene));
}

#[test]
fn deinterleave_then_reinterleave_is_the_identity() {
    for il in Interleave::all() {
        for (w, h) in [(1, 1), (3, 2), (4, 4), (7, 5), (17, 9), (64, 33)] {
            let full = Grid::from_fn(w, h, |x, y| y * 1000 + x);
            let layers = reference::deinterleave(&full, il);
            assert_eq!(layers.len() as u32, il.layers());
            assert!(layers.iter().all(|l| (l.width, l.height) == il.layer_size(w, h)));
            assert_eq!(reference::reinterleave(&layers, w, h, il), full, "{il} {w}x{h}");
        }
    }
    // Factor 4: layer i holds (4*qx + i%4, 4*qy + i/4).
    let full = Grid::from_fn(17, 9, |x, y| y * 1000 + x);
    assert_eq!(reference::deinterleave(&full, Interleave::finest())[6].at(1, 0), full.at(4 + 2, 1));
}
