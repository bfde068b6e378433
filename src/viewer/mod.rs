//! The windowed viewer: winit's application handler, a swapchain that the last pass of
//! the frame writes directly, two frames in flight (each with its command buffer,
//! semaphore, fence and timestamp pool), a control panel with live GPU times drawn over
//! the frame, and a split view of two modes computed in the same frame.

pub mod controls;
pub mod panel;
mod script;
pub mod timing;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use ash::vk;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use winit::window::{Window, WindowId};

use crate::cli::ViewArgs;
use crate::error::{Error, Result};
use crate::renderer::{Frame, LitView, Renderer};
use crate::scene::Scene;
use crate::ssao::config::SAMPLE_COUNTS;
use crate::ssao::{AoDesc, Backend, Normals, Split};
use crate::vk::commands::{CommandPool, FrameSlot, Semaphore};
use crate::vk::record::Recorder;
use crate::vk::swapchain::{Surface, Swapchain};
use crate::vk::sync::State;
use crate::vk::timer::GpuTimer;
use crate::vk::ui::UiFrame;
use crate::vk::{readback, Buffer, Gpu, Image};
use controls::{Action, FlyCamera};
use panel::{Model, Panel, Request, SplitState};
use timing::TimedFrame;

const FRAMES_IN_FLIGHT: usize = 2;

/// The instance extensions the event loop's display needs for a surface.
pub fn surface_extensions(event_loop: &EventLoop<()>) -> Result<Vec<&'static std::ffi::CStr>> {
    let display = event_loop.display_handle().map_err(|e| Error::Window(format!("no display: {e}")))?;
    crate::vk::swapchain::surface_extensions(display.as_raw())
}

pub fn new_event_loop() -> Result<EventLoop<()>> {
    EventLoop::new().map_err(|e| Error::Window(format!("cannot open a window: {e} (is DISPLAY or WAYLAND_DISPLAY set?)")))
}

/// Runs the viewer until the window closes (or `--frames` are done).
pub fn run(gpu: &Arc<Gpu>, event_loop: EventLoop<()>, scene: Scene, args: &ViewArgs, desc: &AoDesc) -> Result<()> {
    let params = args.frame.validated()?;
    if let Some(path) = &args.screenshot {
        crate::output::check_png(path, "--screenshot")?;
    }
    if !(0.0..=1.0).contains(&args.split) {
        return Err(Error::Usage(format!("--split {} is out of range: allowed 0 to 1", args.split)));
    }
    let camera = args.frame.depth.camera(&args.scene, &scene)?;
    let settings = args.frame.frame(params, &camera);
    println!("{}", controls::help());
    let split = SplitState { on: !args.no_split, at: args.split, lens: args.lens };
    // The panel may turn the history on at any time: keep one.
    let desc = AoDesc { history: true, ..*desc };
    let animation = args.frame.animation(&scene)?;
    let mut app = App { gpu, scene, animation, args, desc, camera, settings, split, window: None, error: None, frames: 0 };
    event_loop.set_control_flow(ControlFlow::Poll);
    event_loop.run_app(&mut app).map_err(|e| Error::Window(format!("the event loop failed: {e}")))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct App<'a> {
    gpu: &'a Arc<Gpu>,
    scene: Scene,
    /// The object `--animate` moves.
    animation: Option<crate::scene::Animation>,
    args: &'a ViewArgs,
    /// What the renderer is built with (its size and output format the window's).
    desc: AoDesc,
    /// The camera the window starts with (the fly camera takes over from it).
    camera: crate::scene::Camera,
    settings: Frame,
    split: SplitState,
    window: Option<WindowState>,
    error: Option<Error>,
    /// Iterations of the loop, drawn or not (a minimised window draws nothing).
    frames: u64,
}

/// One frame in flight.
struct InFlight {
    slot: FrameSlot,
    timer: GpuTimer,
    acquired: Semaphore,
    /// What the frame in this slot computed, until its times are read.
    timed: Option<TimedFrame>,
    /// A copy of the swapchain image this frame, when a screenshot was asked for.
    screenshot: Option<(Buffer, vk::Extent2D, vk::Format, PathBuf)>,
}

impl Drop for InFlight {
    fn drop(&mut self) {
        // The semaphore (dropped after this) may still be waited on by the last submission.
        if let Err(e) = self.slot.wait() {
            self.slot.gpu().log_teardown("waiting for a frame in flight", &e);
        }
    }
}

/// Everything that lives with the window, in teardown order.
struct WindowState {
    in_flight: Vec<InFlight>,
    /// The frames' command buffers: the window's own, so that a new renderer (a reloaded
    /// scene) leaves them be.
    _pool: CommandPool,
    panel: Panel,
    renderer: Renderer,
    swapchain: Option<Swapchain>,
    surface: Surface,
    window: Window,
    fly: FlyCamera,
    needs_recreate: bool,
    frame_index: usize,
    /// Texture changes of panel frames that were laid out but not drawn (minimised).
    pending_textures: egui::TexturesDelta,
    screenshot_requested: Option<PathBuf>,
    last_tick: Instant,
    cursor: Option<(f64, f64)>,
    /// The split view's divider follows the mouse.
    dragging_divider: bool,
    /// The next frame forgets the history (Backspace).
    reset_history: bool,
}

impl ApplicationHandler for App<'_> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_some() {
            return;
        }
        match self.create_window(event_loop) {
            Ok(w) => self.window = Some(w),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(w) = self.window.as_mut() else { return };
        let used = w.panel.on_event(&w.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(_) | WindowEvent::ScaleFactorChanged { .. } => w.needs_recreate = true,
            WindowEvent::DroppedFile(path) => self.load_scene(&path),
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else { return };
                let pressed = event.state == ElementState::Pressed;
                // A release always reaches the camera, so no key stays held behind the panel.
                if pressed && used {
                    return;
                }
                w.fly.key(code, pressed);
                if pressed && !event.repeat {
                    let action = controls::apply_key(code, &mut self.settings);
                    let request = match action {
                        Action::NextMsaa => Some(Request::Msaa(next_msaa(self.desc.samples))),
                        Action::ToggleNormals => Some(Request::Normals(other_normals(self.desc.normals))),
                        Action::ToggleOrtho => Some(Request::ToggleOrtho),
                        _ => None,
                    };
                    match action {
                        Action::Quit => event_loop.exit(),
                        Action::Help => println!("{}", controls::help()),
                        Action::TogglePanel => w.panel.visible = !w.panel.visible,
                        Action::ToggleSplit => self.split.on = !self.split.on,
                        Action::ToggleLens => self.split.lens = !self.split.lens,
                        Action::ResetHistory => w.reset_history = true,
                        Action::Screenshot => w.screenshot_requested = Some(PathBuf::from(format!("screenshot-{}.png", self.frames))),
                        _ => {}
                    }
                    self.apply(request.into_iter().collect());
                }
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left | MouseButton::Right, .. } => {
                let pressed = state == ElementState::Pressed;
                let width = w.window.inner_size().width as f64;
                let on_divider = self.split.on && w.cursor.is_some_and(|(x, _)| (x - f64::from(self.split.at) * width).abs() < 8.0);
                if !pressed {
                    (w.fly.looking, w.dragging_divider) = (false, false);
                } else if !w.panel.has_pointer() {
                    w.dragging_divider = on_divider;
                    w.fly.looking = !on_divider;
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                if w.dragging_divider {
                    let width = w.window.inner_size().width.max(1) as f64;
                    self.split.at = (position.x / width).clamp(0.0, 1.0) as f32;
                } else if let Some((x, y)) = w.cursor {
                    w.fly.mouse_moved(position.x - x, position.y - y);
                }
                w.cursor = Some((position.x, position.y));
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.window.is_none() {
            return;
        }
        if let Err(e) = self.tick() {
            self.error = Some(e);
            event_loop.exit();
            return;
        }
        self.frames += 1;
        if self.args.frames.is_some_and(|n| self.frames >= n) {
            event_loop.exit();
        }
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(w) = self.window.as_mut() {
            if let Some(path) = self.args.screenshot.clone() {
                // One more frame, captured, so the PNG is the final picture.
                w.screenshot_requested = Some(path);
                let (ui, _) = w.layout_panel(&mut self.settings, &mut self.split, (&self.scene, &self.desc));
                let result = w.make_lit_views(&self.scene, &self.settings).and_then(|_| {
                    let settings = w.frame_settings(&self.settings, self.split);
                    w.draw(&settings, self.args, ui)
                });
                let result = result.and_then(|_| w.finish_all());
                if let Err(e) = result {
                    self.error.get_or_insert(e);
                }
            } else if let Err(e) = w.finish_all() {
                self.error.get_or_insert(e);
            }
        }
        self.window = None;
    }
}

impl App<'_> {
    fn create_window(&mut self, event_loop: &ActiveEventLoop) -> Result<WindowState> {
        let (w, h) = self.args.size;
        let attributes = Window::default_attributes().with_title("deinterleaved-ssao").with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = event_loop.create_window(attributes).map_err(|e| Error::Window(format!("cannot create a window: {e}")))?;
        let display = window.display_handle().map_err(|e| Error::Window(e.to_string()))?.as_raw();
        let handle = window.window_handle().map_err(|e| Error::Window(e.to_string()))?.as_raw();
        let surface = Surface::new(self.gpu, display, handle)?;
        let size = window.inner_size();
        let swapchain = Swapchain::new(self.gpu, &surface, (size.width, size.height), self.args.present_mode, None)?;
        let format = swapchain.as_ref().map_or(crate::vk::swapchain::PREFERRED_FORMATS[0], |s| s.format);
        let extent = swapchain.as_ref().map_or(vk::Extent2D { width: w, height: h }, |s| s.extent);
        let desc = AoDesc { width: extent.width, height: extent.height, output_format: format, ..self.desc };
        let renderer = Renderer::with_animation(self.gpu, &self.scene, &desc, self.animation.clone())?;
        renderer.check_backend(self.settings.ao.backend)?;
        let pool = CommandPool::new(self.gpu)?;
        let panel = Panel::new(self.gpu, &window, format, FRAMES_IN_FLIGHT, !self.args.no_panel)?;
        let mut in_flight = Vec::new();
        for _ in 0..FRAMES_IN_FLIGHT {
            let acquired = Semaphore::new(self.gpu)?;
            in_flight.push(InFlight {
                slot: FrameSlot::new(&pool)?,
                timer: GpuTimer::new(self.gpu, 128)?,
                acquired,
                timed: None,
                screenshot: None,
            });
        }
        Ok(WindowState {
            in_flight,
            _pool: pool,
            panel,
            renderer,
            swapchain,
            surface,
            fly: FlyCamera::new(self.camera, self.scene.radius()),
            window,
            needs_recreate: false,
            frame_index: 0,
            pending_textures: egui::TexturesDelta::default(),
            screenshot_requested: None,
            last_tick: Instant::now(),
            cursor: None,
            dragging_divider: false,
            reset_history: false,
        })
    }

    fn tick(&mut self) -> Result<()> {
        let args = self.args;
        if args.soak {
            self.soak_step()?;
        }
        let frames = self.frames;
        let Some(w) = self.window.as_mut() else { return Ok(()) };
        if let (true, Some(n)) = (args.exercise, args.frames) {
            script::exercise(&w.window, frames, n);
        }
        if let (true, Some(n)) = (args.exercise_panel, args.frames) {
            script::exercise_panel(&mut w.panel, frames, n);
        }
        if let (Some(path), 1) = (&args.drop, frames) {
            self.load_scene(path);
        }
        let Some(w) = self.window.as_mut() else { return Ok(()) };
        let now = Instant::now();
        let dt = (now - w.last_tick).as_secs_f32().min(0.1);
        w.last_tick = now;
        w.fly.update(dt);
        // The next frame of the jitter sequence, the camera's motion for the history.
        let reset = std::mem::take(&mut w.reset_history);
        self.settings.next(&w.fly.camera);
        self.settings.ao.temporal.reset |= reset;
        let (ui, requests) = w.layout_panel(&mut self.settings, &mut self.split, (&self.scene, &self.desc));
        self.apply(requests);
        let Some(w) = self.window.as_mut() else { return Ok(()) };
        w.make_lit_views(&self.scene, &self.settings)?;
        let settings = w.frame_settings(&self.settings, self.split);
        w.draw(&settings, args, ui)?;
        if args.soak {
            self.soak_report();
        }
        Ok(())
    }

    /// Carries out what the panel or a key asked for beyond the frame settings; a failure
    /// (a sample count the device lacks) shows in the panel and changes nothing.
    fn apply(&mut self, requests: Vec<Request>) {
        let Some(w) = self.window.as_mut() else { return };
        for request in requests {
            let desc = match request {
                // The bounce gathers with one sample: with MSAA the lit views go without.
                Request::Msaa(samples) => AoDesc { samples, indirect: self.args.frame.indirect && samples == 1, ..self.desc },
                Request::Normals(normals) => AoDesc { normals, ..self.desc },
                Request::ToggleOrtho => {
                    w.fly.camera = toggle_ortho(w.fly.camera, &self.scene);
                    continue;
                }
                Request::Measure => {
                    w.panel.measurement = match w.measure(&self.settings) {
                        Ok(lines) => lines,
                        Err(e) => vec![format!("measurement failed: {e}")],
                    };
                    continue;
                }
            };
            match w.rebuild(&self.scene, &desc) {
                Ok(()) => {
                    self.desc = desc;
                    w.panel.message = None;
                }
                Err(e) => {
                    println!("{e}");
                    w.panel.message = Some(e.to_string());
                }
            }
        }
        if let Err(e) = w.renderer.check_backend(self.settings.ao.backend) {
            w.panel.message = Some(e.to_string());
            self.settings.ao.backend = Backend::Raster;
        }
    }

    /// A scene dropped on the window: loaded and shown from its own camera, or the reason
    /// it was not, in the panel (the window stays open either way).
    fn load_scene(&mut self, path: &std::path::Path) {
        let Some(w) = self.window.as_mut() else { return };
        let loaded = self.args.scene.load_path(path, true).and_then(|scene| {
            w.rebuild(&scene, &self.desc)?;
            Ok(scene)
        });
        match loaded {
            Ok(scene) => {
                w.fly = FlyCamera::new(scene.default_camera(), scene.radius());
                self.scene = scene;
                w.panel.message = None;
                println!("loaded {}", path.display());
            }
            Err(e) => {
                println!("{e}");
                w.panel.message = Some(e.to_string());
            }
        }
    }
}

/// The sample count after `samples` (back to 1 after 8).
fn next_msaa(samples: u32) -> u32 {
    SAMPLE_COUNTS.iter().position(|&n| n == samples).map_or(1, |i| SAMPLE_COUNTS[(i + 1) % SAMPLE_COUNTS.len()])
}

fn other_normals(normals: Normals) -> Normals {
    match normals {
        Normals::Depth => Normals::Gbuffer,
        Normals::Gbuffer => Normals::Depth,
    }
}

/// Perspective to orthographic with the extent the perspective view has at the scene's
/// centre (so the centre keeps its size on screen), and back.
fn toggle_ortho(camera: crate::scene::Camera, scene: &Scene) -> crate::scene::Camera {
    match camera.ortho {
        Some(_) => crate::scene::Camera { ortho: None, ..camera },
        None => camera.orthographic_at((scene.centre() - camera.eye).dot(camera.forward)),
    }
}

impl WindowState {
    /// A new renderer for `scene` as `desc` describes it, at the same size and output format.
    fn rebuild(&mut self, scene: &Scene, desc: &AoDesc) -> Result<()> {
        self.finish_all()?;
        let current = self.renderer.desc();
        let desc = AoDesc { width: current.width, height: current.height, output_format: current.output_format, ..*desc };
        let animation = self.renderer.animation().cloned();
        self.renderer = Renderer::with_animation(&self.renderer.gpu, scene, &desc, animation)?;
        Ok(())
    }

    fn recreate(&mut self, args: &ViewArgs) -> Result<()> {
        let size = self.window.inner_size();
        self.renderer.gpu.wait_idle()?;
        let old = self.swapchain.take();
        self.swapchain = Swapchain::new(&self.renderer.gpu, &self.surface, (size.width, size.height), args.present_mode, old.as_ref())?;
        drop(old);
        if let Some(s) = &self.swapchain {
            if (s.extent.width, s.extent.height) != (self.renderer.width(), self.renderer.height()) {
                self.renderer.resize(s.extent.width, s.extent.height)?;
            }
        }
        self.needs_recreate = false;
        Ok(())
    }

    /// Lays the panel out over the current settings (which it may change).
    fn layout_panel(&mut self, settings: &mut Frame, split: &mut SplitState, (scene, desc): (&Scene, &AoDesc)) -> (UiFrame, Vec<Request>) {
        let model = Model {
            settings,
            split,
            samples: desc.samples,
            normals: desc.normals,
            ortho: self.fly.camera.ortho.is_some(),
            size: (self.renderer.width(), self.renderer.height()),
            scene,
        };
        self.panel.run(&self.window, model)
    }

    /// The frame's settings with the split view's divider and magnifier in pixels.
    /// The lit views, made the first time a frame of this renderer shows one (textures,
    /// shadow map and targets cost nothing until then); none with MSAA.
    fn make_lit_views(&mut self, scene: &Scene, settings: &Frame) -> Result<()> {
        if settings.lit.is_some() && !self.renderer.has_lighting() && self.renderer.samples() == 1 {
            self.renderer.light(scene)?;
        }
        Ok(())
    }

    fn frame_settings(&self, settings: &Frame, split: SplitState) -> Frame {
        let width = self.renderer.width();
        let divider = ((split.at * width as f32) as u32).min(width.saturating_sub(1));
        let centre = (width / 2, self.renderer.height() / 2);
        let cursor = self.cursor.map_or(centre, |(x, y)| (x.max(0.0) as u32, y.max(0.0) as u32));
        let lens = split.lens.then_some(cursor);
        let mut frame = settings.clone();
        frame.look.split = split.on.then_some(Split { divider, lens });
        if !self.renderer.has_lighting() {
            // With MSAA there are no lit views: their choice shows the AO under them.
            frame.lit = None;
        } else if frame.lit == Some(LitView::Indirect) && !self.renderer.gathers(&frame) {
            // Without a bounce to show (--indirect, the bitmask on raster), the lit view.
            frame.lit = Some(LitView::Lit);
        }
        frame
    }

    /// The benchmark's measurement of the current view: both modes of the panel, alternating.
    fn measure(&mut self, settings: &Frame) -> Result<Vec<String>> {
        self.finish_all()?;
        let frame_against = settings.look.against;
        let settings = &settings.ao;
        let shader = self.renderer.desc().variant;
        let variant = |mode| crate::bench::Variant {
            backend: settings.backend,
            mode,
            estimator: settings.params.estimator,
            shader,
            msaa_ao: settings.msaa_ao,
        };
        let against = frame_against;
        let variants = [variant(settings.mode), variant(against)];
        let plan = crate::bench::Plan { warmup: 10, frames: 60, detail: false, lit: false };
        let results = crate::bench::measure_variants(&self.renderer, &settings.params, &self.fly.camera, &variants, plan)?;
        let mut lines =
            vec![format!("{}x{}, {}, medians (p95) in ms:", self.renderer.width(), self.renderer.height(), settings.backend.name())];
        for r in &results {
            let (stage, pipeline) = (&r.ao_stage, &r.ao_pipeline);
            lines.push(format!("{:<17}AO stage {:.3} ({:.3})", r.mode.name(), stage.median_ms, stage.p95_ms));
            lines.push(format!("{:<17}pipeline {:.3} ({:.3})", "", pipeline.median_ms, pipeline.p95_ms));
        }
        let find = |m| results.iter().find(|r| r.mode == m);
        if let (Some(a), Some(b)) = (find(against), find(settings.mode)) {
            if settings.mode != against {
                let ratio = |x: f64, y: f64| if y > 0.0 { x / y } else { f64::NAN };
                lines.push(format!(
                    "{} / {}: AO stage {:.2}x, pipeline {:.2}x",
                    a.mode.name(),
                    b.mode.name(),
                    ratio(a.ao_stage.median_ms, b.ao_stage.median_ms),
                    ratio(a.ao_pipeline.median_ms, b.ao_pipeline.median_ms)
                ));
            }
        }
        for line in &lines {
            println!("{line}");
        }
        Ok(lines)
    }

    fn draw(&mut self, frame: &Frame, args: &ViewArgs, mut ui: UiFrame) -> Result<()> {
        // Texture changes of frames not drawn are applied with the next one drawn.
        let mut textures = std::mem::take(&mut self.pending_textures);
        textures.append(std::mem::take(&mut ui.textures));
        ui.textures = textures;
        let size = self.window.inner_size();
        if size.width == 0 || size.height == 0 {
            self.pending_textures = ui.textures;
            return Ok(()); // minimised: nothing to draw, nothing to recreate yet
        }
        if self.needs_recreate || self.swapchain.is_none() {
            self.recreate(args)?;
        }
        let Some(swapchain) = self.swapchain.as_ref() else {
            self.pending_textures = ui.textures;
            return Ok(());
        };
        let k = self.frame_index % FRAMES_IN_FLIGHT;
        let f = &mut self.in_flight[k];
        f.slot.wait()?;
        // This slot's previous frame has finished: its timings and screenshot are final.
        if let Some(timed) = f.timed.take() {
            let scopes = f.timer.results()?;
            self.panel.timing.push(self.panel.now_s(), timed, &scopes);
        }
        save_screenshot(f)?;
        let Some((index, suboptimal)) = swapchain.acquire(f.acquired.raw)? else {
            self.pending_textures = ui.textures;
            self.needs_recreate = true;
            return Ok(());
        };
        let target = &swapchain.images[index as usize];
        let cmd = f.slot.begin()?;
        self.renderer.record_to(cmd, frame, Some(&mut f.timer), target)?;
        let settings = &frame.ao;
        f.timed = Some(TimedFrame { mode: settings.mode, against: frame.look.against, compared: frame.look.compares() });
        let mut rec = Recorder::new(&self.renderer.gpu, cmd, Some(&mut f.timer));
        self.panel.record(&mut rec, k, target, ui)?;
        if let Some(path) = self.screenshot_requested.take() {
            f.screenshot = Some(copy_for_screenshot(&mut rec, target, path)?);
        }
        rec.barriers.image(target, State::Present);
        rec.flush();
        let wait =
            [vk::SemaphoreSubmitInfo::default().semaphore(f.acquired.raw).stage_mask(vk::PipelineStageFlags2::COLOR_ATTACHMENT_OUTPUT)];
        let signal = [vk::SemaphoreSubmitInfo::default()
            .semaphore(swapchain.render_done[index as usize])
            .stage_mask(vk::PipelineStageFlags2::ALL_COMMANDS)];
        f.slot.submit(&wait, &signal)?;
        let fresh = swapchain.present(index)?;
        if !fresh || suboptimal {
            self.needs_recreate = true;
        }
        self.frame_index += 1;
        if self.frame_index.is_multiple_of(15) {
            let total = self.panel.timing.smoothed.iter().find(|(n, _)| n == crate::vk::timer::FRAME).map_or(0.0, |(_, ms)| *ms);
            let (mode, backend) = (settings.mode.name(), settings.backend.name());
            self.window.set_title(&format!("deinterleaved-ssao: {mode} ({backend}) {:?}, GPU frame {total:.3} ms", frame.look.show));
        }
        Ok(())
    }

    /// Waits for every frame in flight and writes any screenshot still pending.
    fn finish_all(&mut self) -> Result<()> {
        for f in &mut self.in_flight {
            f.slot.wait()?;
            save_screenshot(f)?;
        }
        Ok(())
    }
}

fn copy_for_screenshot(rec: &mut Recorder, target: &Image, path: PathBuf) -> Result<(Buffer, vk::Extent2D, vk::Format, PathBuf)> {
    Ok((readback::record_copy(rec, target, 0)?, target.extent(), target.desc.format, path))
}

/// Writes the slot's screenshot (its frame has completed).
fn save_screenshot(f: &mut InFlight) -> Result<()> {
    let Some((buffer, extent, format, path)) = f.screenshot.take() else { return Ok(()) };
    let mut rgba = buffer.mapped().to_vec();
    if matches!(format, vk::Format::B8G8R8A8_UNORM | vk::Format::B8G8R8A8_SRGB) {
        rgba.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
    }
    let img = image::RgbaImage::from_raw(extent.width, extent.height, rgba)
        .ok_or_else(|| Error::Image { path: path.clone(), message: "size mismatch".into() })?;
    crate::output::save_png(&img, &path)?;
    println!("wrote {}", path.display());
    Ok(())
}
