//! The windowed viewer: winit's application handler, a swapchain that the last pass of
//! the frame writes directly, two frames in flight (each with its command buffer,
//! semaphore, fence and timestamp pool), live mode switching and on-screen GPU times.

pub mod controls;
pub mod overlay;

use std::collections::BTreeMap;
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
use crate::scene::Scene;
use crate::ssao::{FrameSettings, Renderer, RendererOptions};
use crate::vk::commands::{CommandPool, FrameSlot, Semaphore};
use crate::vk::record::Recorder;
use crate::vk::swapchain::{Surface, Swapchain};
use crate::vk::sync::State;
use crate::vk::timer::{GpuTimer, ScopeTime};
use crate::vk::{readback, Buffer, Gpu, Image};
use controls::{Action, FlyCamera};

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
pub fn run(gpu: &Arc<Gpu>, event_loop: EventLoop<()>, scene: Scene, args: &ViewArgs, options: &RendererOptions) -> Result<()> {
    let params = args.frame.validated()?;
    if let Some(path) = &args.screenshot {
        crate::output::check_png(path, "--screenshot")?;
    }
    if matches!(args.frame.show, crate::ssao::Show::Depth | crate::ssao::Show::Normals) {
        return Err(Error::InvalidParameter("the viewer shows --show ao, composite or diff (depth and normals are render-only)".into()));
    }
    let camera = args.scene.camera(&scene)?;
    let settings = args.frame.settings(params, camera);
    println!("{}", controls::help());
    let mut app = App { gpu, scene, args, options: *options, settings, window: None, error: None, frames: 0 };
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
    args: &'a ViewArgs,
    options: RendererOptions,
    settings: FrameSettings,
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
    timed: bool,
    /// A copy of the swapchain image this frame, when a screenshot was asked for.
    screenshot: Option<(Buffer, vk::Extent2D, vk::Format, PathBuf)>,
}

impl Drop for InFlight {
    fn drop(&mut self) {
        // The semaphore (dropped after this) may still be waited on by the last submission.
        if let Err(e) = self.slot.wait() {
            crate::error::log_teardown("waiting for a frame in flight", &e);
        }
    }
}

/// Everything that lives with the window, in teardown order.
struct WindowState {
    in_flight: Vec<InFlight>,
    /// The frames' command buffers: the window's own, so that a new renderer (a reloaded
    /// scene) leaves them be.
    _pool: CommandPool,
    overlay: overlay::Overlay,
    renderer: Renderer,
    swapchain: Option<Swapchain>,
    surface: Surface,
    window: Window,
    fly: FlyCamera,
    needs_recreate: bool,
    frame_index: usize,
    smoothed: BTreeMap<String, f64>,
    last_scopes: Vec<ScopeTime>,
    show_overlay: bool,
    screenshot_requested: Option<PathBuf>,
    last_tick: Instant,
    cursor: Option<(f64, f64)>,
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
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(_) => w.needs_recreate = true,
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else { return };
                let pressed = event.state == ElementState::Pressed;
                w.fly.key(code, pressed);
                if pressed && !event.repeat {
                    let action = controls::apply_key(code, &mut self.settings);
                    if let Err(e) = w.renderer.check_backend(self.settings.backend) {
                        println!("{e}");
                        self.settings.backend = crate::ssao::Backend::Raster;
                    }
                    let rebuilt = match action {
                        Action::NextMsaa => Some(RendererOptions { samples: next_msaa(self.options.samples), ..self.options }),
                        Action::ToggleNormals => Some(RendererOptions { normals: other_normals(self.options.normals), ..self.options }),
                        _ => None,
                    };
                    if let Some(options) = rebuilt {
                        // A device without the sample count keeps the renderer it has.
                        match w.rebuild(&self.scene, &options) {
                            Ok(()) => self.options = options,
                            Err(e) => println!("{e}"),
                        }
                    }
                    match action {
                        Action::ToggleOrtho => w.fly.camera = toggle_ortho(w.fly.camera, &self.scene),
                        Action::NextMsaa | Action::ToggleNormals => {}
                        Action::Quit => event_loop.exit(),
                        Action::Help => println!("{}", controls::help()),
                        Action::ToggleOverlay => w.show_overlay = !w.show_overlay,
                        Action::Screenshot => w.screenshot_requested = Some(PathBuf::from(format!("screenshot-{}.png", self.frames))),
                        Action::None => {}
                    }
                }
            }
            WindowEvent::MouseInput { state, button: MouseButton::Left | MouseButton::Right, .. } => {
                w.fly.looking = state == ElementState::Pressed;
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some((x, y)) = w.cursor {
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
                let result = w.draw(&self.settings, self.args).and_then(|_| w.finish_all());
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
        let options = RendererOptions { output_format: format, ..self.options };
        let renderer = Renderer::with_options(self.gpu, &self.scene, extent.width, extent.height, &options)?;
        renderer.check_backend(self.settings.backend)?;
        let pool = CommandPool::new(self.gpu)?;
        let overlay = overlay::Overlay::new(self.gpu, &pool, format, FRAMES_IN_FLIGHT)?;
        let mut in_flight = Vec::new();
        for _ in 0..FRAMES_IN_FLIGHT {
            let acquired = Semaphore::new(self.gpu)?;
            in_flight.push(InFlight {
                slot: FrameSlot::new(&pool)?,
                timer: GpuTimer::new(self.gpu, 128)?,
                acquired,
                timed: false,
                screenshot: None,
            });
        }
        Ok(WindowState {
            in_flight,
            _pool: pool,
            overlay,
            renderer,
            swapchain,
            surface,
            fly: FlyCamera::new(self.settings.camera, self.scene.radius()),
            window,
            needs_recreate: false,
            frame_index: 0,
            smoothed: BTreeMap::new(),
            last_scopes: Vec::new(),
            show_overlay: !self.args.no_overlay,
            screenshot_requested: None,
            last_tick: Instant::now(),
            cursor: None,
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
            exercise(&w.window, frames, n);
        }
        let now = Instant::now();
        let dt = (now - w.last_tick).as_secs_f32().min(0.1);
        w.last_tick = now;
        w.fly.update(dt);
        self.settings.camera = w.fly.camera;
        w.draw(&self.settings, args)
    }
}

impl App<'_> {
    /// One frame of a soak run: every few frames a resize, a mode or backend switch, a scene
    /// reload; every 500 (and the last) a line of what the process holds.
    fn soak_step(&mut self) -> Result<()> {
        let frame = self.frames;
        let Some(w) = self.window.as_mut() else { return Ok(()) };
        if frame % 7 == 3 {
            let (bw, bh) = self.args.size;
            let size = if frame / 7 % 2 == 0 { (bw * 3 / 4, bh * 3 / 4) } else { (bw, bh) };
            let _ = w.window.request_inner_size(winit::dpi::PhysicalSize::new(size.0.max(1), size.1.max(1)));
        }
        if frame % 13 == 5 {
            controls::apply_key(winit::keyboard::KeyCode::KeyM, &mut self.settings);
        }
        if frame % 29 == 11 && w.renderer.check_backend(crate::ssao::Backend::FusedCompute).is_ok() {
            controls::apply_key(winit::keyboard::KeyCode::KeyC, &mut self.settings);
        }
        if frame % 97 == 41 {
            self.scene = self.args.scene.load()?;
            w.rebuild(&self.scene, &self.options)?;
        }
        let last = self.args.frames.is_some_and(|n| frame + 1 == n);
        if frame % 500 == 0 || last {
            let resident = crate::vk::live::resident_kib();
            let allocations = self.gpu.allocator().generate_report().allocations.len();
            println!(
                "soak: frame {frame}, resident {resident} KiB, Vulkan owners {}, GPU allocations {allocations}",
                crate::vk::live::count()
            );
        }
        Ok(())
    }
}

/// The sample count after `samples` (back to 1 after 8).
fn next_msaa(samples: u32) -> u32 {
    let counts = crate::ssao::params::SAMPLE_COUNTS;
    counts.iter().position(|&n| n == samples).map_or(1, |i| counts[(i + 1) % counts.len()])
}

fn other_normals(normals: crate::ssao::Normals) -> crate::ssao::Normals {
    match normals {
        crate::ssao::Normals::Depth => crate::ssao::Normals::Gbuffer,
        crate::ssao::Normals::Gbuffer => crate::ssao::Normals::Depth,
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

/// The scripted part of a test run: shrink at 1/3, minimise at 1/2, restore at 2/3.
fn exercise(window: &Window, frame: u64, total: u64) {
    let size = window.inner_size();
    if frame == total / 3 {
        let _ = window.request_inner_size(winit::dpi::PhysicalSize::new((size.width * 3 / 4).max(1), (size.height * 3 / 4).max(1)));
    } else if frame == total / 2 {
        window.set_minimized(true);
    } else if frame == total * 2 / 3 {
        window.set_minimized(false);
    }
}

impl WindowState {
    /// A new renderer for `scene` with `options`, the same size and output format.
    fn rebuild(&mut self, scene: &Scene, options: &RendererOptions) -> Result<()> {
        self.finish_all()?;
        let options = RendererOptions { output_format: self.renderer.output_format(), ..*options };
        let (width, height) = (self.renderer.width(), self.renderer.height());
        self.renderer = Renderer::with_options(&self.renderer.gpu, scene, width, height, &options)?;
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

    fn draw(&mut self, settings: &FrameSettings, args: &ViewArgs) -> Result<()> {
        let size = self.window.inner_size();
        if size.width == 0 || size.height == 0 {
            return Ok(()); // minimised: nothing to draw, nothing to recreate yet
        }
        if self.needs_recreate || self.swapchain.is_none() {
            self.recreate(args)?;
        }
        let Some(swapchain) = self.swapchain.as_ref() else { return Ok(()) };
        let k = self.frame_index % FRAMES_IN_FLIGHT;
        let f = &mut self.in_flight[k];
        let cmd = f.slot.begin()?;
        // This slot's previous frame has finished: its timings and screenshot are final.
        if f.timed {
            self.last_scopes = f.timer.results()?;
            for s in &self.last_scopes {
                let e = self.smoothed.entry(s.name.clone()).or_insert(s.ms);
                *e += (s.ms - *e) * 0.1;
            }
            f.timed = false;
        }
        save_screenshot(f)?;
        let Some((index, suboptimal)) = swapchain.acquire(f.acquired.raw)? else {
            self.needs_recreate = true;
            return Ok(());
        };
        let target = &swapchain.images[index as usize];
        self.renderer.record_to(cmd, settings, Some(&mut f.timer), target)?;
        f.timed = true;
        let mut rec = Recorder::new(&self.renderer.gpu, cmd, None);
        if self.show_overlay {
            let lines = overlay_text(settings, &self.renderer, &self.last_scopes, &self.smoothed);
            self.overlay.set_text(k, &lines);
            let scale = if target.desc.width >= 1600 { 2 } else { 1 };
            self.overlay.record(&mut rec, k, target, scale);
        }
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
        if self.frame_index % 15 == 0 {
            let total = self.smoothed.get("frame").copied().unwrap_or(0.0);
            let (mode, backend) = (settings.mode.name(), settings.backend.name());
            self.window.set_title(&format!("deinterleaved-ssao: {mode} ({backend}) {:?}, GPU frame {total:.3} ms", settings.show));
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

fn overlay_text(s: &FrameSettings, r: &Renderer, scopes: &[ScopeTime], smoothed: &BTreeMap<String, f64>) -> Vec<String> {
    let on = |b: bool| if b { "on" } else { "off" };
    let p = &s.params;
    let mut lines = vec![
        format!(" {} | {} | view {:?} | blur {} | randomize {} ", s.mode.name(), s.backend.name(), s.show, on(p.blur), on(p.randomize)),
        format!(
            " radius {:.2} m | bias {:.2} | power {:.1} | {}x{} | {} ",
            p.radius,
            p.bias,
            p.power,
            r.width(),
            r.height(),
            r.gpu.choice.name
        ),
        format!(
            " {} | MSAA {}x{} | normals from {} ",
            if s.camera.ortho.is_some() { "orthographic" } else { "perspective" },
            r.samples(),
            if r.samples() > 1 { format!(", AO {}", s.msaa_ao.name()) } else { String::new() },
            r.options().normals.name()
        ),
        " GPU ms (smoothed)".to_string(),
    ];
    for scope in scopes.iter().filter(|sc| sc.depth <= 1) {
        let ms = smoothed.get(&scope.name).copied().unwrap_or(scope.ms);
        lines.push(format!("   {:<18}{:>8.3} ", scope.name, ms));
    }
    lines.push(" H: help ".to_string());
    lines
}
