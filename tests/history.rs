//! The history against the CPU reference, frame by frame: every mode on every backend with
//! both estimators, a camera that moves between frames (so that pixels are reprojected, kept
//! and rejected) and the jitter sequence, at an odd size, every intermediate poisoned first.
//! Frame k's reference starts from the GPU's own history of frame k - 1, so it is exact for
//! that frame: the accumulated AO, the frame counts, the normals' codes and the final,
//! blurred AO are each held to it.

mod common;

use common::*;
use deinterleaved_ssao::api::{Motion, Temporal};
use deinterleaved_ssao::renderer::Renderer;
use deinterleaved_ssao::scene::Camera;
use deinterleaved_ssao::ssao::history::TemporalData;
use deinterleaved_ssao::ssao::reference::{self, Grid};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Backend, Estimator, Mode};
use deinterleaved_ssao::vk::readback;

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
    // history_motion strong enough that the moving camera caps the frames held.
    let params = AoParams { history: true, jitter_frames: 4, history_frames: 8, history_motion: 4.0, ..AoParams::preset(estimator) };
    let mut previous: Option<Grid<[f32; 4]>> = None;
    for k in 0..FRAMES {
        let camera = camera_at(start, k);
        let mut frame = settings(mode, camera, params.clone());
        frame.ao.backend = backend;
        let motion = match k {
            0 => Motion::Still,
            _ => Motion::Views { current: camera.view().to_cols_array_2d(), previous: camera_at(start, k - 1).view().to_cols_array_2d() },
        };
        // Frame 0 forgets whatever an earlier case left.
        frame.ao.temporal = Temporal { index: k, motion, reset: k == 0 };
        r.render(&frame).expect("render");
        let c = r.constants(&frame);
        assert_eq!(c.jitter_frame as u64, k % 4, "frame {k} samples with table {k} of 4");
        let what = format!("{} {} {} frame {k}", estimator.name(), backend.name(), mode.name());
        let view_z = read_f32(r, &r.targets().full.view_z, 0);
        let raw = reference::run_from_view_z(mode, view_z.clone(), None, &c, &AoParams { blur: false, ..params.clone() });
        let data = TemporalData::new(&params, &frame.ao.temporal, k == 0);
        let want = reference::history(&raw.ao_z, &view_z, previous.as_ref(), &data, &c);
        let written = r.stage().history_written().expect("a history was written");
        let got = Grid { width: 97, height: 61, data: readback::read_rgba16f(&r.gpu, &r.pool, written, 0).expect("readback") };
        let n = got.data.len();
        let ao_errors = errors_f32(&got.data.iter().map(|v| v[0]).collect::<Vec<_>>(), &want.data.iter().map(|v| v[0]).collect::<Vec<_>>());
        // The counts are weighted means of the taps' (in 16-bit floats): a step of the last bit
        // either way is the same count.
        let frames_off = got.data.iter().zip(&want.data).filter(|(g, w)| (g[2] - w[2]).abs() > 0.01 * w[2]).count();
        let codes_off = got.data.iter().zip(&want.data).filter(|(g, w)| g[3] != w[3]).count();
        println!(
            "{what}: AO max {:.2}/255 mean {:.4}/255; frame counts differ at {frames_off} of {n}, normal codes at {codes_off}",
            ao_errors.max, ao_errors.mean
        );
        if k > 0 {
            let kept = got.data.iter().filter(|v| v[2] > 1.0).count();
            assert!(kept * 2 > n, "{what}: only {kept} of {n} pixels kept their history");
            // The motion caps what a pixel holds below the k + 1 frames a still one would.
            let capped = got.data.iter().filter(|v| v[2] > 1.0 && v[2] < k as f32 + 0.99).count();
            assert!(k < 2 || capped * 4 > n, "{what}: only {capped} of {n} pixels held fewer frames for moving");
        }
        assert_errors(&ao_errors, &what);
        // A count or a code differs only where a test sits on its threshold.
        assert!(frames_off * 100 <= n, "{what}: {frames_off} frame counts differ");
        assert!(codes_off * 100 <= n, "{what}: {codes_off} normal codes differ");
        // The final AO: the blur over the history's (AO, z), then the power.
        let rg = Grid { width: 97, height: 61, data: got.data.iter().map(|v| [v[0], v[1]]).collect() };
        let blurred = reference::blur(&reference::blur(&rg, &c, (1, 0)), &c, (0, 1));
        let final_want: Vec<f32> = blurred.data.iter().map(|v| v[0].powf(c.power)).collect();
        let final_got = r.read_final_ao(0, params.power).expect("readback");
        assert_errors(&errors_f32(&final_got, &final_want), &format!("{what}, blurred"));
        previous = Some(got);
    }
}

fn assert_errors(e: &Errors, what: &str) {
    assert!(e.mean <= 0.5, "{what}: mean error {}/255", e.mean);
    assert!(e.over_2 <= 0.002, "{what}: {}% of pixels over 2/255", e.over_2 * 100.0);
    assert!(e.max <= 8.0, "{what}: max error {}/255", e.max);
}
