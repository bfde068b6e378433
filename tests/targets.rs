//! The intermediate images are declared once (`ssao::targets`), each with the modes that
//! need it; a frame of any mode, on any backend, in a diff or not, with one sample or four,
//! with normals reconstructed or given, touches no intermediate image its declaration says
//! the frame's modes do without.

mod common;

use ash::vk;
use common::*;
use deinterleaved_ssao::renderer::{Frame, Renderer};
use deinterleaved_ssao::ssao::{AoDesc, AoParams, Backend, Mode, Normals, Show};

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
                        let needed: Vec<vk::Image> = modes.iter().flat_map(|&m| targets.needed_by(m)).map(|i| i.raw).collect();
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
