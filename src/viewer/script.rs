//! The viewer's scripted runs for tests: a soak (resizes, switches, reloads and what the
//! process holds), the window exercise (shrink, minimise, restore) and the panel's input.

use winit::window::Window;

use super::panel::Panel;
use super::{controls, App};
use crate::error::Result;

impl App<'_> {
    /// One frame of a soak run: every few frames a resize, a mode, backend or estimator
    /// switch, a scene reload; every 500 (and the last) a line of what the process holds.
    pub(super) fn soak_step(&mut self) -> Result<()> {
        let frame = self.frames;
        let Some(w) = self.window.as_mut() else { return Ok(()) };
        if frame % 7 == 3 {
            let (bw, bh) = self.args.size;
            let size = if (frame / 7).is_multiple_of(2) { (bw * 3 / 4, bh * 3 / 4) } else { (bw, bh) };
            let _ = w.window.request_inner_size(winit::dpi::PhysicalSize::new(size.0.max(1), size.1.max(1)));
        }
        if frame % 13 == 5 {
            controls::apply_key(winit::keyboard::KeyCode::KeyM, &mut self.settings);
        }
        if frame % 17 == 8 {
            self.split.on = !self.split.on;
            self.split.lens = frame % 34 == 8;
        }
        if frame % 29 == 11 && w.renderer.check_backend(crate::ssao::Backend::FusedCompute).is_ok() {
            controls::apply_key(winit::keyboard::KeyCode::KeyC, &mut self.settings);
        }
        if frame % 23 == 6 {
            controls::apply_key(winit::keyboard::KeyCode::KeyT, &mut self.settings);
        }
        if frame % 97 == 41 {
            self.scene = self.args.scene.load_textured()?;
            w.rebuild(&self.scene, &self.desc)?;
        }
        Ok(())
    }

    /// The soak's line of what the process holds: every 500 frames (and the last), once
    /// the frame is drawn, so that what the first frame creates counts from the start.
    pub(super) fn soak_report(&self) {
        let frame = self.frames;
        let last = self.args.frames.is_some_and(|n| frame + 1 == n);
        if frame.is_multiple_of(500) || last {
            let resident = crate::vk::live::resident_kib();
            let allocations = self.gpu.allocator().generate_report().allocations.len();
            println!(
                "soak: frame {frame}, resident {resident} KiB, Vulkan owners {}, GPU allocations {allocations}",
                crate::vk::live::count()
            );
        }
    }
}

/// The scripted panel test: at a quarter of the run the pointer drags the radius slider
/// past its right end (through egui's input, as a user's mouse would); at half the run
/// the panel hides, so the last frame is the AO alone.
pub(super) fn exercise_panel(panel: &mut Panel, frame: u64, total: u64) {
    let Some(slider) = panel.radius_slider else { return };
    let start = total / 4;
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::default(),
    };
    let grab = egui::pos2(slider.left() + slider.width() * 0.25, slider.center().y);
    let past_end = egui::pos2(slider.right() + 200.0, slider.center().y);
    if frame == start {
        panel.inject(egui::Event::PointerMoved(grab));
        panel.inject(button(grab, true));
    } else if frame == start + 1 {
        panel.inject(egui::Event::PointerMoved(past_end));
    } else if frame == start + 2 {
        panel.inject(button(past_end, false));
    } else if frame == total / 2 {
        panel.visible = false;
    }
}

/// The scripted part of a test run: shrink at 1/3, minimise at 1/2, restore at 2/3.
pub(super) fn exercise(window: &Window, frame: u64, total: u64) {
    let size = window.inner_size();
    if frame == total / 3 {
        let _ = window.request_inner_size(winit::dpi::PhysicalSize::new((size.width * 3 / 4).max(1), (size.height * 3 / 4).max(1)));
    } else if frame == total / 2 {
        window.set_minimized(true);
    } else if frame == total * 2 / 3 {
        window.set_minimized(false);
    }
}
