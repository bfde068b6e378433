//! The GPU output of each mode, with each estimator, on every backend (raster,
//! raster-layered, compute, compute-per-layer), against the CPU reference, at odd sizes,
//! blur on and off, with every intermediate image poisoned (NaN) before the frame;
//! perspective and orthographic; normals reconstructed or from the G-buffer; one sample or MSAA, each sample's AO
//! against the reference of that sample's linear depth and the resolved output against
//! the average of the samples' references. With a far side (`AoDesc::far_side`, the
//! renderer's back faces), the reference reads the far side's linear depth the GPU made.
//!
//! Tolerance, per pixel of the 8-bit output against the reference in f32: mean error
//! within 0.5/255 (the output's own quantisation is up to 0.5/255 of that), at most 0.01%
//! of pixels more than 2/255 off, none more than 8/255. The rare pixel past 2/255 is a
//! sample offset `floor(ray * dir + 0.5)` that a GPU's fused multiply-add puts on the
//! other side of a half-texel (seen on an H100: one pixel at 2.4/255 of 230k; lavapipe
//! stays within 0.8/255 everywhere). A sample's own AO (f16) is held to the same bounds.
//! Intermediate checks: view z within 1e-5 relative, normals within 1/255 on 99.9% of
//! pixels, deinterleaved depth layers bit-exact.

mod common;

use common::*;
use deinterleaved_ssao::projection::{DepthDesc, DepthFormat, ZConvention};
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::Camera;
use deinterleaved_ssao::ssao::config::ShaderVariant;
use deinterleaved_ssao::ssao::reference::{self, Grid};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Backend, Estimator, Interleave, Mode, MsaaAo, Normals};
use deinterleaved_ssao::vk::readback;

const MEAN_TOL: f32 = 0.5;
const OVER_2_TOL: f32 = 1e-4;
const MAX_TOL: f32 = 8.0;

const BACKENDS: [Backend; 4] = [Backend::Raster, Backend::RasterLayered, Backend::FusedCompute, Backend::ComputePerPass];

/// How the renderer is built and which samples get their AO.
#[derive(Clone, Copy)]
struct Case {
    samples: u32,
    normals: Normals,
    msaa_ao: MsaaAo,
    /// The depth pre-pass's format and Z convention, and whether a perspective camera has
    /// a far plane.
    depth: (DepthDesc, bool),
    /// The shaders' arithmetic (each variant is held to the same reference).
    variant: ShaderVariant,
    /// The frame's index in its jitter sequence.
    frame: u64,
    /// The renderer draws each pixel's far side and the stage reads it.
    far_side: bool,
}

const ONE_SAMPLE: Case = Case {
    samples: 1,
    normals: Normals::Depth,
    msaa_ao: MsaaAo::PerSample,
    depth: (DepthDesc { format: DepthFormat::D32Sfloat, z: ZConvention::Reversed }, false),
    variant: ShaderVariant::DEFAULT,
    frame: 0,
    far_side: false,
};

/// Every mode in `modes` on every backend, each against the reference, on one renderer.
fn check(modes: &[Mode], width: u32, height: u32, params: AoParams, scene: &deinterleaved_ssao::scene::Scene, camera: Camera) {
    check_case(ONE_SAMPLE, modes, (width, height), params, scene, camera);
}

fn check_case(
    case: Case,
    modes: &[Mode],
    (width, height): (u32, u32),
    params: AoParams,
    scene: &deinterleaved_ssao::scene::Scene,
    camera: Camera,
) {
    with_gpu(|gpu| {
        let (depth, finite_far) = case.depth;
        let desc = AoDesc {
            samples: case.samples,
            normals: case.normals,
            depth,
            variant: case.variant,
            far_side: case.far_side,
            ..Renderer::default_desc(width, height)
        };
        let r = Renderer::new(gpu, scene, &desc).expect("renderer");
        let camera = Camera { finite_far, ..camera };
        for &mode in modes {
            for backend in BACKENDS {
                for estimator in Estimator::ALL {
                    check_backend(&r, case, backend, mode, AoParams { estimator, ..params.clone() }, camera);
                }
            }
        }
    });
}

fn check_backend(r: &Renderer, case: Case, backend: Backend, mode: Mode, params: AoParams, camera: Camera) {
    let (width, height) = (r.width(), r.height());
    let mut s = settings(mode, camera, params.clone());
    (s.ao.backend, s.ao.msaa_ao, s.ao.temporal.index) = (backend, case.msaa_ao, Some(case.frame));
    r.render(&s).expect("render");
    let c = r.constants(&s);
    let (depth_desc, finite_far) = case.depth;
    let what = format!(
        "{} {} {} {} {width}x{height} blur {} {}x {} {:?} {} {:?}{} frame {}{}{}",
        case.variant.name(),
        params.estimator.name(),
        backend.name(),
        mode.name(),
        params.blur,
        case.samples,
        case.normals.name(),
        case.msaa_ao,
        depth_desc.format.name(),
        depth_desc.z,
        if finite_far { " finite far" } else { "" },
        case.frame,
        if params.layer_shift { " layer shift" } else { "" },
        if case.far_side { " far side" } else { "" }
    );
    if r.samples() == 1 {
        check_view_z(r, &c, depth_desc.format, &what);
    }
    // The intermediates (normals, layers) hold the last sample's; with G-buffer normals and
    // MSAA, only that sample's normals can be read back, so only it is checked.
    let ao_samples = r.ao_samples(case.msaa_ao);
    let last = ao_samples - 1;
    let gbuffer = (case.normals == Normals::Gbuffer).then(|| read_rgba8(r, r.normals()));
    let checked = if gbuffer.is_some() && r.samples() > 1 { last..ao_samples } else { 0..ao_samples };
    let mut resolved: Option<Grid<f32>> = None;
    for sample in checked.clone() {
        let view_z = read_f32(r, r.targets().full.view_z(), sample);
        let far_z = case.far_side.then(|| read_f32(r, r.targets().full.far_z(), sample));
        let want = reference::run_with_far_side(mode, (view_z.clone(), far_z.as_ref()), gbuffer.as_ref(), &c.for_sample(sample), &params);
        if sample == last {
            check_intermediates(r, backend, mode, &want, (&view_z, far_z.as_ref()), &what);
        }
        let got = r.read_final_ao_sample(0, sample, params.power).expect("readback");
        let e = errors_f32(&got, &want.ao.data);
        println!("{what} sample {sample}: max {:.2}/255, mean {:.4}/255, {:.4}% over 2/255", e.max, e.mean, e.over_2 * 100.0);
        assert_within(&e, params.estimator, &format!("{what} sample {sample}"));
        let sum = resolved.get_or_insert_with(|| Grid { width, height, data: vec![0.0; want.ao.data.len()] });
        sum.data.iter_mut().zip(&want.ao.data).for_each(|(s, w)| *s += w);
    }
    // The output resolves every sample; with sample0, each takes sample 0's AO.
    if checked.len() as u32 == ao_samples {
        let mut want = resolved.expect("at least one sample");
        want.data.iter_mut().for_each(|v| *v /= ao_samples as f32);
        let got = read_rgba8(r, r.output());
        let e = errors(&got, &want);
        println!("{what} output: max {:.2}/255, mean {:.4}/255, {:.4}% of pixels over 2/255", e.max, e.mean, e.over_2 * 100.0);
        if !within(&e, params.estimator) {
            let name = format!("error-{}-{}-{width}x{height}-{}x.png", backend.name(), mode.name(), case.samples);
            let path = temp_path(&name);
            save_error_image(&got, &want, &path);
            println!("per-pixel error (x16) written to {}", path.display());
        }
        assert_within(&e, params.estimator, &format!("{what} output"));
    }
}

/// The linear depth against the reference's linearisation of the hardware depth read back:
/// within 1e-5 relative, plus what one step of a fixed-point format's depth (either way)
/// moves the view depth by (a GPU may convert UNORM to float one ulp off the CPU).
fn check_view_z(r: &Renderer, c: &deinterleaved_ssao::ssao::PassConstants, format: DepthFormat, what: &str) {
    let depth = readback::read_depth(&r.gpu, &r.pool, &r.depth, 0).expect("readback");
    let view_z = read_f32(r, r.targets().full.view_z(), 0);
    let step = match format {
        DepthFormat::D16Unorm => 1.0 / 65_535.0,
        DepthFormat::D24UnormS8Uint => 1.0 / 16_777_215.0,
        _ => 0.0,
    };
    for (i, (&g, &d)) in view_z.data.iter().zip(&depth).enumerate() {
        let w = reference::linear_depth(c, d);
        let slack = [d - step, d + step].map(|e| (reference::linear_depth(c, e.clamp(0.0, 1.0)) - w).abs());
        let tolerance = w.abs() * 1e-5 + slack[0].max(slack[1]);
        assert!((g - w).abs() <= tolerance, "{what}: view z at {i} (depth {d}): GPU {g}, reference {w}");
    }
}

/// The last sample's normals and deinterleaved depth (and far side), against the
/// reference's.
fn check_intermediates(
    r: &Renderer,
    backend: Backend,
    mode: Mode,
    want: &reference::Reference,
    (view_z, far_z): (&Grid<f32>, Option<&Grid<f32>>),
    what: &str,
) {
    let Some(il) = deinterleaved_ssao::ssao::mode::interleave_of(mode) else { return };
    let lt = r.targets().layers(il).expect("layer targets");
    // The fused compute schedule keeps its normals deinterleaved: compare them layer by
    // layer, edge texels included.
    let (got, wanted) = if backend == Backend::FusedCompute {
        let layers = (0..il.layers()).map(|i| read_rgba8_layer(r, lt.normals(), i));
        (layers.flat_map(|l| l.data).collect(), reference::deinterleave(&want.normals, il).into_iter().flat_map(|l| l.data).collect())
    } else {
        (read_rgba8(r, r.normals()).data, want.normals.data.clone())
    };
    assert_eq!(got.len(), wanted.len());
    let off =
        got.iter().zip(&wanted).filter(|(g, w): &(&[u8; 4], &[u8; 4])| g.iter().zip(w.iter()).any(|(a, b)| a.abs_diff(*b) > 1)).count();
    assert!(off as f32 <= got.len() as f32 * 0.001, "{what}: {off} normals differ by more than 1/255");
    // The deinterleaved depth is an exact copy of view z, layer by layer.
    for (i, layer) in reference::deinterleave(view_z, il).iter().enumerate() {
        assert_eq!(&read_f32(r, lt.z(), i as u32), layer, "{what}: depth layer {i}");
    }
    if let Some(far_z) = far_z {
        for (i, layer) in reference::deinterleave(far_z, il).iter().enumerate() {
            assert_eq!(&read_f32(r, lt.far_z(), i as u32), layer, "{what}: far-side layer {i}");
        }
    }
}

/// The share of pixels over 2/255 the bitmask may have: its visibility counts sectors, each
/// 1/128 of a pixel's (2 to 4/255 after the power), and a sample whose front or back lies
/// on a sector's edge falls to either side by the last few ulps of f32 arithmetic a GPU
/// orders otherwise. Measured: 0.002% of the pixels in perspective, 0.16% (19 of 11703,
/// one sector each) in the orthographic view of the project's scene with G-buffer normals,
/// where its right angles put samples on the edges; the mean error stays as small as the
/// other estimators'.
const BITMASK_OVER_2_TOL: f32 = 3e-3;

fn over_2_tol(estimator: Estimator) -> f32 {
    if estimator == Estimator::Bitmask {
        BITMASK_OVER_2_TOL
    } else {
        OVER_2_TOL
    }
}

fn within(e: &Errors, estimator: Estimator) -> bool {
    e.mean <= MEAN_TOL && e.over_2 <= over_2_tol(estimator) && e.max <= MAX_TOL
}

fn assert_within(e: &Errors, estimator: Estimator, what: &str) {
    assert!(e.mean <= MEAN_TOL, "{what}: mean error {}/255", e.mean);
    assert!(e.over_2 <= over_2_tol(estimator), "{what}: {}% of pixels over 2/255", e.over_2 * 100.0);
    assert!(e.max <= MAX_TOL, "{what}: max error {}/255", e.max);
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

/// GTAO's slices and steps at run time: counts other than the four slices of the
/// direction table, more and fewer steps, each within the reference's tolerance.
#[test]
fn other_slice_and_step_counts_match_reference() {
    let scene = default_scene();
    for (slices, steps) in [(2, 3), (8, 6), (5, 1)] {
        let params = AoParams { slices, steps, ..AoParams::preset(Estimator::Gtao) };
        check(&[Mode::Full, Mode::Random, Mode::Deinterleaved], 97, 61, params, &scene, scene.default_camera());
    }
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

/// The original sample's default is MSAA with per-sample AO: lavapipe offers 4 samples.
#[test]
fn every_mode_matches_reference_per_msaa_sample() {
    let scene = default_scene();
    let case = Case { samples: 4, ..ONE_SAMPLE };
    check_case(case, &Mode::ALL, (203, 117), AoParams::default(), &scene, scene.default_camera());
    check_case(case, &[Mode::Full, Mode::Deinterleaved], (75, 43), no_blur(), &scene, scene.default_camera());
}

#[test]
fn msaa_sample0_ao_applies_to_every_sample() {
    let scene = default_scene();
    let case = Case { samples: 4, msaa_ao: MsaaAo::Sample0, ..ONE_SAMPLE };
    check_case(case, &[Mode::Full, Mode::Mip, Mode::Deinterleaved], (131, 77), AoParams::default(), &scene, scene.default_camera());
}

/// The orthographic view that shows what the default camera shows at the scene's centre.
fn orthographic(scene: &deinterleaved_ssao::scene::Scene) -> Camera {
    let camera = scene.default_camera();
    camera.orthographic_at((scene.centre() - camera.eye).dot(camera.forward))
}

#[test]
fn every_mode_matches_reference_orthographic() {
    let scene = default_scene();
    check(&Mode::ALL, 333, 187, AoParams::default(), &scene, orthographic(&scene));
    check(&Mode::ALL, 141, 83, no_blur(), &scene, orthographic(&scene));
}

#[test]
fn every_mode_matches_reference_with_gbuffer_normals() {
    let scene = default_scene();
    let case = Case { normals: Normals::Gbuffer, ..ONE_SAMPLE };
    check_case(case, &Mode::ALL, (333, 187), AoParams::default(), &scene, scene.default_camera());
    check_case(case, &Mode::ALL, (141, 83), no_blur(), &scene, orthographic(&scene));
}

#[test]
fn gbuffer_normals_with_msaa_match_reference() {
    let scene = default_scene();
    let case = Case { samples: 4, normals: Normals::Gbuffer, ..ONE_SAMPLE };
    check_case(
        case,
        &[Mode::Full, Mode::Deinterleaved2x2, Mode::Deinterleaved],
        (141, 83),
        AoParams::default(),
        &scene,
        scene.default_camera(),
    );
}

#[test]
fn msaa_and_gbuffer_match_reference_on_sibenik() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let scene = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
    let case = Case { samples: 4, ..ONE_SAMPLE };
    check_case(case, &[Mode::Full, Mode::Deinterleaved], (161, 91), AoParams::default(), &scene, sibenik_camera(&scene));
    let case = Case { normals: Normals::Gbuffer, ..ONE_SAMPLE };
    check_case(case, &[Mode::Full, Mode::Deinterleaved], (161, 91), AoParams::default(), &scene, sibenik_camera(&scene));
}

/// Every depth format the pre-pass can write, in both Z conventions, from a perspective
/// camera with and without a far plane and an orthographic one: the linearisation and the
/// AO against the reference.
#[test]
fn every_depth_format_z_convention_and_projection_matches_reference() {
    let scene = default_scene();
    let formats = [DepthFormat::D32Sfloat, DepthFormat::D24UnormS8Uint, DepthFormat::D16Unorm];
    for format in formats {
        for z in [ZConvention::Reversed, ZConvention::Standard] {
            for (camera, finite_far) in [(scene.default_camera(), false), (scene.default_camera(), true), (orthographic(&scene), true)] {
                let case = Case { depth: (DepthDesc { format, z }, finite_far), ..ONE_SAMPLE };
                check_case(case, &[Mode::Full, Mode::Deinterleaved], (97, 61), AoParams::default(), &scene, camera);
            }
        }
    }
}

/// The layer shift over a jitter sequence: frames whose taps come from another layer (each
/// direction of displacement, with and without a carry into the next block) in both
/// deinterleaved modes, every backend and estimator, and every shader variant, at odd sizes
/// whose last layer texels lie past the image.
#[test]
fn the_layer_shift_matches_reference_frame_by_frame() {
    let scene = default_scene();
    let params = AoParams { layer_shift: true, jitter_frames: 16, ..no_blur() };
    let modes = [Mode::Deinterleaved2x2, Mode::Deinterleaved];
    for frame in [1, 2, 6, 13] {
        check_case(Case { frame, ..ONE_SAMPLE }, &modes, (97, 61), params.clone(), &scene, scene.default_camera());
    }
    let all = ShaderVariant::EACH.iter().fold(ShaderVariant::DEFAULT, |a, &(v, _)| a.union(v));
    for variant in ShaderVariant::EACH.iter().map(|&(v, _)| v).chain([all]) {
        check_case(
            Case { frame: 5, variant, ..ONE_SAMPLE },
            &[Mode::Deinterleaved],
            (45, 29),
            params.clone(),
            &scene,
            scene.default_camera(),
        );
    }
}

/// Every shader variant (cheaper arithmetic to measure) stays within the tolerance of the
/// reference of the default, at odd sizes whose last layer texels lie past the image.
#[test]
fn every_shader_variant_matches_reference() {
    let scene = default_scene();
    let all = ShaderVariant::EACH.iter().fold(ShaderVariant::DEFAULT, |a, &(v, _)| a.union(v));
    for variant in ShaderVariant::EACH.iter().map(|&(v, _)| v).chain([all]) {
        let case = Case { variant, ..ONE_SAMPLE };
        let modes = [Mode::Deinterleaved2x2, Mode::Deinterleaved];
        check_case(case, &modes, (333, 187), AoParams::default(), &scene, scene.default_camera());
        check_case(case, &modes, (141, 83), no_blur(), &scene, scene.default_camera());
    }
}

/// The far side (the renderer's back faces, linearized and deinterleaved like the depth):
/// every mode, backend and estimator against the reference that reads it, at odd sizes,
/// blur on and off, perspective, orthographic and per MSAA sample. The bitmask's samples
/// end there; the others read none of it.
#[test]
fn the_far_side_matches_reference() {
    let scene = default_scene();
    let case = Case { far_side: true, ..ONE_SAMPLE };
    let bitmask = AoParams::preset(Estimator::Bitmask);
    check_case(case, &Mode::ALL, (97, 61), AoParams { blur: false, ..bitmask.clone() }, &scene, scene.default_camera());
    check_case(case, &Mode::ALL, (141, 83), bitmask.clone(), &scene, orthographic(&scene));
    let modes = [Mode::Full, Mode::Deinterleaved];
    check_case(Case { samples: 4, ..case }, &modes, (75, 43), AoParams { blur: false, ..bitmask.clone() }, &scene, scene.default_camera());
    check_case(Case { normals: Normals::Gbuffer, ..case }, &modes, (75, 43), bitmask, &scene, scene.default_camera());
}

#[test]
fn the_far_side_matches_reference_on_sibenik() {
    let Some(path) = shared_scene("sibenik/sibenik.gltf") else { return };
    let scene = deinterleaved_ssao::scene::load(&path).expect("sibenik loads");
    let case = Case { far_side: true, ..ONE_SAMPLE };
    let params = AoParams { blur: false, ..AoParams::preset(Estimator::Bitmask) };
    check_case(case, &[Mode::Full, Mode::Deinterleaved], (161, 91), params, &scene, sibenik_camera(&scene));
}

/// What the bitmask is for, on the reference alone: a wall 10 m away with a pole 1 m in
/// front of it. GTAO takes the pole's horizon as everything behind it, and so does the
/// bitmask with a thickness past the gap; taken as 0.1 m deep, the pole hides only the
/// sectors it spans, and the wall beside it is the lighter for it.
#[test]
fn the_bitmask_sees_past_a_thin_occluder() {
    let (w, h) = (97u32, 61u32);
    let pole = 46..49;
    let view_z = Grid::from_fn(w, h, |x, _| if pole.contains(&x) { 9.0 } else { 10.0 });
    let camera = Camera::look_at(glam::Vec3::new(0.0, 0.0, 10.0), glam::Vec3::ZERO, 60.0, 50.0);
    let depth = DepthDesc { format: DepthFormat::LinearR32Sfloat, ..DepthDesc::default() };
    let beside = |ao: &Grid<f32>| {
        let near: Vec<f32> = (25..36).flat_map(|y| (40..44).chain(51..55).map(move |x| (x, y))).map(|(x, y)| ao.at(x, y)).collect();
        near.iter().sum::<f32>() / near.len() as f32
    };
    let ao = |estimator: Estimator, thickness: f32| {
        let params = AoParams { estimator, thickness, blur: false, randomize: false, power: 1.0, ..AoParams::preset(estimator) };
        let c = deinterleaved_ssao::ssao::PassConstants::new(&params, (&camera.projection(), &depth), w, h);
        beside(&reference::run_from_view_z(Mode::Full, view_z.clone(), None, &c, &params).ao)
    };
    let (gtao, thick, thin) = (ao(Estimator::Gtao, 1.0), ao(Estimator::Bitmask, 10.0), ao(Estimator::Bitmask, 0.1));
    println!("AO beside the pole: GTAO {gtao:.3}, the bitmask with the pole 10 m deep {thick:.3}, 0.1 m deep {thin:.3}");
    assert!(thin > thick + 0.05, "a thin pole occludes as much as a thick one: {thin} against {thick}");
    assert!(thin > gtao + 0.01, "the thin pole occludes as much as GTAO's horizon: {thin} against {gtao}");
}
