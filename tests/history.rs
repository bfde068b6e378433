//! The history against the CPU reference, frame by frame: every mode on every backend with
//! both estimators, a camera that moves between frames (so that pixels are reprojected, kept
//! and rejected) and the jitter sequence, at an odd size, every intermediate poisoned first.
//! Frame k's reference starts from the GPU's own history of frame k - 1 (and that frame's
//! linear depth), so it is exact for that frame: the accumulated AO, the frame counts and
//! the final, blurred AO are each held to it. And through the library API as an application records
//! it, under the validation layer's best-practices checks: the history keeps its contents
//! from frame to frame, and a still camera converges with nothing passed but the frame.

mod common;

use ash::vk;
use common::*;
use deinterleaved_ssao::api::{
    AoContext, AoFrame, AoInputs, AoOutput, DepthDesc, DepthFormat, ImageState, Motion, Preset, Temporal, ZConvention,
};
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::{Animation, Camera};
use deinterleaved_ssao::ssao::history::{HistoryTexel, TemporalData};
use deinterleaved_ssao::ssao::interface::HISTORY_MAX_FRAMES;
use deinterleaved_ssao::ssao::reference::{self, Grid};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Backend, Estimator, Mode, Show};
use deinterleaved_ssao::vk::commands::CommandPool;
use deinterleaved_ssao::vk::sync::State;
use deinterleaved_ssao::vk::{readback, upload, GpuOptions, Image, ImageDesc};

const FRAMES: u64 = 4;

/// The camera of frame k: a small step sideways and a turn each frame.
fn camera_at(start: Camera, k: u64) -> Camera {
    let right = start.forward.cross(start.up).normalize();
    let eye = start.eye + right * (0.08 * k as f32);
    let target = eye + glam::Quat::from_axis_angle(start.up, 0.01 * k as f32) * start.forward;
    Camera::look_at(eye, target, start.fov_y_deg, 50.0)
}

#[test]
fn the_history_matches_the_reference_frame_by_frame() {
    let scene = default_scene();
    let start = scene.default_camera();
    with_gpu(|gpu| {
        let desc = AoDesc { history: true, ..Renderer::default_desc(97, 61) };
        let r = Renderer::new(gpu, &scene, &desc).expect("renderer");
        for estimator in Estimator::ALL {
            for mode in Mode::ALL {
                for backend in Backend::ALL.into_iter().filter(|&b| r.check_backend(b).is_ok()) {
                    check(&r, mode, backend, estimator, start);
                }
            }
        }
    });
}

fn check(r: &Renderer, mode: Mode, backend: Backend, estimator: Estimator, start: Camera) {
    // history_motion strong enough that the moving camera caps the frames held; GTAO as the
    // presets run it (no blur, so the young history's filter), with the variance clamp and
    // the layer shift.
    let base = AoParams { history: true, jitter_frames: 4, history_frames: 8, history_motion: 4.0, ..AoParams::preset(estimator) };
    let params = if estimator == Estimator::Gtao {
        AoParams { blur: false, history_variance: 1.5, history_filter: 4, layer_shift: true, ..base }
    } else {
        // The blurred disk with the sharp resampling (the moving camera's fractions make it
        // differ from the bilinear one).
        AoParams { history_sharp: true, ..base }
    };
    let mut previous: Option<(Grid<u16>, Grid<f32>)> = None;
    for k in 0..FRAMES {
        let camera = camera_at(start, k);
        let mut frame = settings(mode, camera, params.clone());
        frame.ao.backend = backend;
        let motion = match k {
            0 => Motion::Still,
            _ => Motion::Views { current: camera.view().to_cols_array_2d(), previous: camera_at(start, k - 1).view().to_cols_array_2d() },
        };
        // Frame 0 forgets whatever an earlier case left.
        frame.ao.temporal = Temporal { index: Some(k), motion, reset: k == 0, ..Temporal::default() };
        r.render(&frame).expect("render");
        let c = r.constants(&frame);
        assert_eq!(c.jitter_frame as u64, k % 4, "frame {k} samples with table {k} of 4");
        let what = format!("{} {} {} frame {k}", estimator.name(), backend.name(), mode.name());
        let view_z = read_f32(r, r.targets().full.view_z(), 0);
        let raw = reference::run_from_view_z(mode, view_z.clone(), None, &c, &AoParams { blur: false, ..params.clone() });
        let data = TemporalData::new(&params, &frame.ao.temporal, k == 0, false);
        let before = previous.as_ref().map(|(t, z)| (t, z));
        let want = reference::history((&raw.ao_z, &view_z), before, None, &data, &c);
        let got = read_history(r, r.stage().history_written().expect("a history was written"));
        let n = got.data.len();
        if params.history_sharp && k > 0 {
            // The test tells the two resamplings apart: the GPU is nearer the sharp one. On
            // lavapipe the raw AO matches the reference's exactly and the margin is wide (0 to
            // 0.0008/255); on a GPU whose arithmetic rounds otherwise (an H100's 2x2 mode's raw
            // AO differs by up to 0.9/255) that difference is the floor of both errors.
            let soft_data = TemporalData { motion: [data.motion[0], data.motion[1], data.motion[2], 0.0], ..data };
            let soft = reference::history((&raw.ao_z, &view_z), before, None, &soft_data, &c);
            let (sharp_off, soft_off) = (errors_f32(&ao(&got), &ao(&want)).mean, errors_f32(&ao(&got), &ao(&soft)).mean);
            println!("{what}: AO mean error {sharp_off:.4}/255 against the sharp resampling, {soft_off:.4}/255 against the bilinear");
            assert!(sharp_off < soft_off, "{what}: the sharp resampling is not told apart from the bilinear");
        }
        let ao_errors = errors_f32(&ao(&got), &ao(&want));
        let (got_frames, want_frames) = (frames(&got), frames(&want));
        let frames_off = got_frames.iter().zip(&want_frames).filter(|(g, w)| g != w).count();
        println!("{what}: AO max {:.2}/255 mean {:.4}/255; frame counts differ at {frames_off} of {n}", ao_errors.max, ao_errors.mean);
        if k > 0 {
            let kept = got_frames.iter().filter(|&&f| f > 1).count();
            assert!(kept * 2 > n, "{what}: only {kept} of {n} pixels kept their history");
            // The motion caps what a pixel holds below the k + 1 frames a still one would.
            let capped = got_frames.iter().filter(|&&f| f > 1 && f <= k as u32).count();
            assert!(k < 2 || capped * 4 > n, "{what}: only {capped} of {n} pixels held fewer frames for moving");
        }
        assert_errors(&ao_errors, &what);
        // A count differs only where a test sits on its threshold, or the mean of the taps'
        // counts on a half.
        assert!(frames_off * 100 <= n, "{what}: {frames_off} frame counts differ");
        // The final AO: the blur over the history's AO beside the linear depth or, without,
        // the young history's filter; then the power.
        let shown = if params.blur {
            reference::blur(&reference::blur(&reference::history_ao_z(&got, &view_z), &c, (1, 0)), &c, (0, 1))
        } else {
            reference::history_ao(&got, &view_z, &data)
        };
        let final_want: Vec<f32> = shown.data.iter().map(|v| v[0].powf(c.power)).collect();
        let final_got = r.read_final_ao(0, params.power).expect("readback");
        let shown_what = if params.blur { "blurred" } else { "filtered where young" };
        assert_errors(&errors_f32(&final_got, &final_want), &format!("{what}, {shown_what}"));
        previous = Some((got, view_z));
    }
}

/// The history view draws what the history holds: after three frames of a still camera,
/// the grey of 3 frames nearly everywhere, drawn (raster) and dispatched (compute).
#[test]
fn the_history_view_shows_the_frames_each_pixel_holds() {
    const HELD: u32 = 3;
    let scene = default_scene();
    let camera = scene.default_camera();
    with_gpu(|gpu| {
        let desc = AoDesc { history: true, ..Renderer::default_desc(97, 61) };
        let r = Renderer::new(gpu, &scene, &desc).expect("renderer");
        for backend in [Backend::Raster, Backend::FusedCompute].into_iter().filter(|&b| r.check_backend(b).is_ok()) {
            let mut frame = settings(Mode::Deinterleaved, camera, AoParams { history: true, ..AoParams::preset(Estimator::Disk) });
            frame.ao.backend = backend;
            frame.ao.temporal.reset = true;
            frame.look.show = Show::History;
            for k in 0..HELD {
                if k > 0 {
                    frame.next(&camera);
                }
                r.render(&frame).expect("render");
            }
            let want = (HELD as f32 / HISTORY_MAX_FRAMES as f32 * 255.0).round() as u8;
            let shown = read_rgba8(&r, r.output());
            let right = shown.data.iter().filter(|p| p[0].abs_diff(want) <= 1 && p[0] == p[1] && p[1] == p[2]).count();
            println!("{}: {right} of {} pixels show {HELD} frames held", backend.name(), shown.data.len());
            assert!(right * 100 >= shown.data.len() * 97, "{}: only {right} pixels show grey {want}", backend.name());
        }
    });
}

/// The texels of a history image.
fn read_history(r: &Renderer, image: &Image) -> Grid<u16> {
    Grid { width: image.desc.width, height: image.desc.height, data: readback::read_u16(&r.gpu, &r.pool, image, 0).expect("readback") }
}

/// The AO of every texel.
fn ao(g: &Grid<u16>) -> Vec<f32> {
    g.data.iter().map(|&t| HistoryTexel::unpack(t).ao).collect()
}

/// The frames every texel holds.
fn frames(g: &Grid<u16>) -> Vec<u32> {
    g.data.iter().map(|&t| HistoryTexel::unpack(t).frames).collect()
}

/// The node of the project's scene that the motion-vector test moves.
const MOVING: &str = "crate in the open";

/// With motion vectors, the history follows what moves on its own: the colonnade's crate in
/// the open slides and turns while the camera moves, on every mode and backend. Each
/// frame's history matches the reference fed the GPU's own motion vectors, and the vectors
/// matter: without them, the reference restarts the crate's history where the GPU keeps
/// it.
#[test]
fn motion_vectors_carry_the_history_of_an_object_that_moves() {
    let scene = default_scene();
    let start = scene.default_camera();
    let animation = Animation::new(&scene, MOVING, 1.0).expect("the scene has the crate");
    with_gpu(|gpu| {
        let desc = AoDesc { history: true, velocity: Some(vk::Format::R16G16_SFLOAT), ..Renderer::default_desc(97, 61) };
        let r = Renderer::with_animation(gpu, &scene, &desc, Some(animation.clone())).expect("renderer");
        let params =
            AoParams { history: true, jitter_frames: 4, history_frames: 8, history_sharp: true, ..AoParams::preset(Estimator::Disk) };
        for mode in [Mode::Full, Mode::Deinterleaved] {
            for backend in Backend::ALL.into_iter().filter(|&b| r.check_backend(b).is_ok()) {
                let mut previous: Option<(Grid<u16>, Grid<f32>)> = None;
                let mut frame = settings(mode, camera_at(start, 0), params.clone());
                frame.ao.backend = backend;
                frame.ao.temporal.reset = true;
                for k in 0..FRAMES {
                    if k > 0 {
                        frame.next(&camera_at(start, k));
                    }
                    r.render(&frame).expect("render");
                    let c = r.constants(&frame);
                    let what = format!("{} {} frame {k}, moving crate", backend.name(), mode.name());
                    let view_z = read_f32(&r, r.targets().full.view_z(), 0);
                    let velocity = r.velocity.as_ref().expect("the renderer draws motion vectors");
                    let velocity =
                        Grid { width: 97, height: 61, data: readback::read_rg16f(&r.gpu, &r.pool, velocity, 0).expect("readback") };
                    let raw = reference::run_from_view_z(mode, view_z.clone(), None, &c, &AoParams { blur: false, ..params.clone() });
                    let mut temporal = frame.ao.temporal;
                    temporal.velocity_scale = [97.0, 61.0];
                    let data = TemporalData::new(&params, &temporal, k == 0, true);
                    let before = previous.as_ref().map(|(t, z)| (t, z));
                    let want = reference::history((&raw.ao_z, &view_z), before, Some(&velocity), &data, &c);
                    let camera_only = TemporalData { state: [data.state[0], 0, 0, 0], ..data };
                    let without = reference::history((&raw.ao_z, &view_z), before, None, &camera_only, &c);
                    let got = read_history(&r, r.stage().history_written().expect("a history was written"));
                    let e = errors_f32(&ao(&got), &ao(&want));
                    let n = got.data.len();
                    let frames_off = frames(&got).iter().zip(&frames(&want)).filter(|(g, w)| g != w).count();
                    // Pixels the motion vectors keep and the camera's motion alone restarts.
                    let carried = frames(&want).iter().zip(&frames(&without)).filter(|(&w, &o)| w > 1 && o <= 1).count();
                    println!("{what}: AO max {:.2}/255 mean {:.4}/255; counts differ at {frames_off} of {n}; {carried} pixels kept only by the vectors", e.max, e.mean);
                    assert_errors(&e, &what);
                    assert!(frames_off * 100 <= n, "{what}: {frames_off} frame counts differ");
                    assert!(k == 0 || carried >= 10, "{what}: only {carried} pixels owe their history to the motion vectors");
                    previous = Some((got, view_z));
                }
            }
        }
    });
}

fn assert_errors(e: &Errors, what: &str) {
    assert!(e.mean <= 0.5, "{what}: mean error {}/255", e.mean);
    assert!(e.over_2 <= 0.002, "{what}: {}% of pixels over 2/255", e.over_2 * 100.0);
    assert!(e.max <= 8.0, "{what}: max error {}/255", e.max);
}

/// What the best-practices checks say when a barrier moves an image out of `UNDEFINED`
/// (discarding what it held) into a layout that is only read.
const UNDEFINED_TO_READ: &str = "TransitionUndefinedToReadOnly";

/// The high preset through `AoContext`, as an application records it: a still camera,
/// frames recorded and submitted one after the other with the frame's defaults (no index,
/// no motion), on every mode and backend. No barrier moves an image out of `UNDEFINED` into
/// a read (the history the frame before wrote, above all); the jitter tables advance by
/// themselves; and the history holds every frame recorded.
#[test]
fn through_the_api_the_history_keeps_its_contents_and_counts_its_frames() {
    const API_FRAMES: u32 = 6;
    let (w, h) = (45, 29);
    let scene = default_scene();
    let camera = scene.default_camera();
    with_gpu_options(&GpuOptions { best_practices: true, ..test_gpu_options() }, |gpu| {
        // The application's depth: the renderer's linear view depth of the default scene.
        let r = Renderer::new(gpu, &scene, &Renderer::default_desc(w, h)).expect("renderer");
        r.render(&settings(Mode::Full, camera, AoParams::default())).expect("render");
        let view_z = read_f32(&r, r.targets().full.view_z(), 0);
        drop(r);
        let pool = CommandPool::new(gpu).expect("pool");
        let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
        let depth_image = Image::new(gpu, ImageDesc::new("app depth", vk::Format::R32_SFLOAT, w, h, usage)).expect("depth");
        upload::image(gpu, &pool, &depth_image, bytemuck::cast_slice(&view_z.data), State::ShaderSampled).expect("upload");
        let inputs = AoInputs {
            depth: input(&depth_image, ImageState::ShaderReadOnly),
            far_depth: None,
            normals: None,
            velocity: None,
            radiance: None,
        };
        let depth = DepthDesc { format: DepthFormat::LinearR32Sfloat, z: ZConvention::Reversed };
        let desc = AoDesc { width: w, height: h, depth, history: true, ..Default::default() };
        let messages = gpu.messages();
        for mode in Mode::ALL {
            for backend in Backend::ALL {
                let frame = AoFrame { mode, backend, ..AoFrame::preset(Preset::High, camera.projection()) };
                let desc = AoDesc { owned_output: true, ..desc.with_frame(&frame) };
                // SAFETY: the handles are the test device's, which outlives the context.
                let context = unsafe { AoContext::new(&external(gpu), &desc) }.expect("context");
                let what = format!("{} {}", mode.name(), backend.name());
                let advice_before = messages.advice().len();
                let mut ran = true;
                for k in 0..API_FRAMES {
                    let c = context.constants(&frame);
                    assert_eq!(c.jitter_frame as u32, k % frame.params.jitter_frames, "{what}: frame {k}'s jitter table");
                    match pool.run_once(|cmd| record(&context, cmd, &inputs, AoOutput::Owned, &frame)) {
                        Err(deinterleaved_ssao::Error::DeviceUnsupported { .. }) => {
                            println!("{what}: not offered by this device");
                            ran = false;
                            break;
                        }
                        other => other.expect("record and run"),
                    }
                }
                let advice: Vec<String> = messages.advice().split_off(advice_before);
                let undefined_reads = advice.iter().filter(|m| m.contains(UNDEFINED_TO_READ)).count();
                assert_eq!(undefined_reads, 0, "{what}: {undefined_reads} read(s) of an image moved out of UNDEFINED");
                if !ran {
                    continue;
                }
                let written = context.history_written().expect("a history was written");
                let history = readback::read_u16(gpu, &pool, written, 0).expect("readback");
                let full = history.iter().filter(|&&t| HistoryTexel::unpack(t).frames == API_FRAMES).count();
                let mut names: Vec<&String> = advice.iter().collect();
                names.sort();
                names.dedup();
                println!("{what}: {full} of {} pixels hold all {API_FRAMES} frames; best-practices advice: {names:?}", history.len());
                // A pixel whose four taps straddle a depth edge may lose a frame to its
                // neighbour's shorter history; a history thrown away would hold one.
                assert!(full * 100 >= history.len() * 97, "{what}: only {full} of {} pixels hold every frame", history.len());
            }
        }
    });
}
