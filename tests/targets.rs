//! The intermediate images are declared once (`ssao::targets`), each with the frames that
//! need it. A frame of any mode, on any backend, in a diff or not, with one sample or four,
//! with normals reconstructed or given, touches no intermediate image its declaration says
//! the frame does without; and a stage made for some modes, backends and estimators makes
//! no image that none of the frames it allows touches.

mod common;

use ash::vk;
use common::*;
use deinterleaved_ssao::api::{AoContext, Set};
use deinterleaved_ssao::renderer::{Frame, Renderer};
use deinterleaved_ssao::ssao::targets::Uses;
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Backend, Estimator, Mode, Normals, Show};

#[test]
fn every_image_a_frame_uses_is_declared_needed_by_its_mode() {
    let scene = default_scene();
    let camera = scene.default_camera();
    with_gpu(|gpu| {
        for (samples, normals) in [(1, Normals::Depth), (4, Normals::Depth), (1, Normals::Gbuffer)] {
            let desc = AoDesc { samples, normals, ..Renderer::default_desc(61, 37) };
            let r = Renderer::new(gpu, &scene, &desc).expect("renderer");
            let targets = r.targets();
            let declared: Vec<vk::Image> = targets.iter().map(|i| i.raw).collect();
            for mode in Mode::ALL {
                for backend in Backend::ALL {
                    if r.check_backend(backend).is_err() {
                        continue;
                    }
                    for show in [Show::Ao, Show::Diff] {
                        let mut frame = Frame::new(&camera, mode, AoParams::default());
                        (frame.ao.backend, frame.look.show) = (backend, show);
                        // A diff computes the compared mode too.
                        let modes = if frame.look.compares() { vec![mode, frame.look.against] } else { vec![mode] };
                        let only = AoDesc { modes: Set::of(&modes), backends: Set::of(&[backend]), ..desc };
                        let uses = Uses { desc: &only, compare: frame.look.compares() };
                        let needed: Vec<vk::Image> = targets.needed_by(&uses).map(|i| i.raw).collect();
                        let used = r.pool.run_once(|cmd| r.record(cmd, &frame, None)).expect("frame").images;
                        for image in used.iter().filter(|i| declared.contains(i)) {
                            let which = targets.iter().find(|i| i.raw == *image).map_or("?", |i| i.desc.name.as_str());
                            assert!(
                                needed.contains(image),
                                "{} on {} ({show:?}, {samples}x, {} normals) uses {which:?}, which its declaration says it does not need",
                                mode.name(),
                                backend.name(),
                                normals.name()
                            );
                        }
                        assert!(used.iter().any(|i| declared.contains(i)), "the frame used no intermediate image at all");
                    }
                }
            }
        }
    });
}

/// A stage made for a few modes, backends and estimators (with and without a history,
/// given normals, MSAA) makes only images that the frames it allows touch: every frame it
/// allows is recorded, and every image it made must be among those the frames used.
#[test]
fn no_image_is_made_that_no_allowed_frame_touches() {
    let scene = default_scene();
    let camera = scene.default_camera();
    with_gpu(|gpu| {
        let base = AoDesc { width: 61, height: 37, ..Renderer::default_desc(61, 37) };
        let deinterleaved = AoDesc { modes: Set::of(&[Mode::Deinterleaved]), ..base };
        let cases = [
            (
                "deinterleaved, raster, disk",
                AoDesc { backends: Set::of(&[Backend::Raster]), estimators: Set::of(&[Estimator::Disk]), ..deinterleaved },
            ),
            (
                "deinterleaved, fused compute, GTAO, history",
                AoDesc {
                    backends: Set::of(&[Backend::FusedCompute]),
                    estimators: Set::of(&[Estimator::Gtao]),
                    history: true,
                    ..deinterleaved
                },
            ),
            (
                "full and mip, compute per pass",
                AoDesc { modes: Set::of(&[Mode::Full, Mode::Mip]), backends: Set::of(&[Backend::ComputePerPass]), ..base },
            ),
            (
                "mixed-res and 2x2, given normals, 4x",
                AoDesc {
                    modes: Set::of(&[Mode::MixedRes, Mode::Deinterleaved2x2]),
                    backends: Set::of(&[Backend::Raster, Backend::RasterLayered]),
                    normals: Normals::Gbuffer,
                    samples: 4,
                    ..base
                },
            ),
            ("everything", base),
        ];
        for (case, desc) in cases {
            let r = Renderer::new(gpu, &scene, &desc).expect("renderer");
            let mut used: Vec<vk::Image> = Vec::new();
            let mut ran = 0;
            for mode in desc.modes.iter() {
                for backend in desc.backends.iter().filter(|&b| r.check_backend(b).is_ok()) {
                    for estimator in desc.estimators.iter() {
                        // With two modes or more, the renderer's views compare them.
                        let against = desc.modes.iter().find(|&m| m != mode);
                        for (history, against) in [(false, None), (desc.history, None), (false, against)] {
                            let mut frame = Frame::new(&camera, mode, AoParams { history, ..AoParams::preset(estimator) });
                            frame.ao.backend = backend;
                            if let Some(against) = against {
                                (frame.look.show, frame.look.against) = (Show::Diff, against);
                            }
                            used.extend(r.pool.run_once(|cmd| r.record(cmd, &frame, None)).expect("frame").images);
                            ran += 1;
                        }
                    }
                }
            }
            if ran == 0 {
                println!("NOT RUN: {case} (the device runs none of its backends)");
                continue;
            }
            for image in r.stage_images() {
                assert!(
                    used.contains(&image.raw),
                    "{case}: {:?} was made, and no frame the description allows touched it",
                    image.desc.name
                );
            }
            println!("{case}: {} images, every one touched by one of {ran} frames", r.stage_images().count());
        }
    });
}

/// What a context for the paper's method at 1920x1080 (D32 depth, R8 output, the defaults)
/// makes, by name, with the memory its readout gives: the blur's temporary in the normals'
/// memory, at most 40 MiB in all; the history adds its pair.
#[test]
fn a_deinterleaved_context_makes_what_its_frames_use_and_says_how_much() {
    with_gpu(|gpu| {
        let desc = AoDesc { width: 1920, height: 1080, ..AoDesc::default() };
        let names = |d: &AoDesc| {
            let context = AoContext::on_gpu(gpu, d).expect("context");
            let memory = context.memory();
            let mib = memory.total() as f64 / f64::from(1 << 20);
            for i in &memory.images {
                let shared = if i.shared { " (shared)" } else { "" };
                let size = i.bytes as f64 / f64::from(1 << 20);
                println!("  {:<28} {:?} {}x{}x{} {size:.2} MiB{shared}", i.name, i.format, i.extent.0, i.extent.1, i.layers);
            }
            println!("{} images, {mib:.1} MiB", memory.images.len());
            let shared: Vec<&str> = memory.images.iter().filter(|i| i.shared && i.bytes == 0).map(|i| i.name.as_str()).collect();
            assert_eq!(shared, ["ao blur tmp"], "the blur's temporary lives in the normals' memory");
            (memory.images.iter().map(|i| i.name.clone()).collect::<Vec<_>>(), memory.total())
        };
        let (plain, bytes) = names(&desc);
        assert_eq!(plain, ["view z", "normals", "ao", "ao blur tmp", "deinterleaved z 4x4", "deinterleaved ao 4x4", "jitter"]);
        let (with_history, history_bytes) = names(&AoDesc { history: true, ..desc });
        assert_eq!(with_history[..7], plain[..]);
        assert_eq!(with_history[7..], ["history a", "history b", "history z"]);
        // Texels alone: 4 images of 4 bytes a pixel (the blur's temporary in the normals'),
        // the AO layers of 2; the history's pair 2 each, its depth 4.
        let pixels = 1920 * 1080;
        assert!(bytes >= pixels * (4 * 4 + 2), "{bytes} bytes bound");
        assert!(bytes <= 40 << 20, "{bytes} bytes bound: more than 40 MiB");
        let history = history_bytes - bytes;
        assert!(history >= pixels * 8, "{history} bytes for the history");
        assert!(history <= 16 << 20, "{history} bytes for the history: more than 16 MiB");
    });
}
