//! The control panel (egui): every technique parameter with the original sample's ranges,
//! the mode, backend, view and inputs, the device and scene, the per-pass GPU times as a
//! rolling chart and as stacked bars per mode, and a button that runs the benchmark's
//! measurement for the current view. It draws into the swapchain image after the frame,
//! in a timer scope of its own.

use std::sync::Arc;
use std::time::Instant;

use ash::vk;
use egui_plot::{Bar, BarChart, Line, Plot};
use winit::window::Window;

use super::timing::{Timing, PANEL_SCOPE, WINDOW_S};
use crate::error::Result;
use crate::ssao::config::SAMPLE_COUNTS;
use crate::renderer::Frame;
use crate::ssao::params::{Kind, Value, PARAMETERS};
use crate::ssao::{AoParams, Backend, Estimator, Mode, MsaaAo, Normals, Preset};
use crate::vk::record::Recorder;
use crate::vk::ui::{EguiPass, UiFrame};
use crate::vk::{Gpu, Image};

/// The panel's width in points (it scales with the window's scale factor).
const WIDTH: f32 = 320.0;

/// The split view's state: the compared mode right of the divider, and the magnifier.
#[derive(Clone, Copy, Debug)]
pub struct SplitState {
    pub on: bool,
    /// The divider, as a fraction of the width.
    pub at: f32,
    pub lens: bool,
}

/// What the panel shows but does not own.
pub struct Model<'a> {
    pub settings: &'a mut Frame,
    pub split: &'a mut SplitState,
    /// MSAA samples, normals and projection of the renderer as it is.
    pub samples: u32,
    pub normals: Normals,
    pub ortho: bool,
    pub size: (u32, u32),
    pub scene: &'a crate::scene::Scene,
}

/// What the user asked for that needs more than a settings change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Request {
    Msaa(u32),
    Normals(Normals),
    ToggleOrtho,
    Measure,
}

pub struct Panel {
    ctx: egui::Context,
    state: egui_winit::State,
    pass: EguiPass,
    pub visible: bool,
    pub timing: Timing,
    /// The last measurement, a line per mode and the ratio.
    pub measurement: Vec<String>,
    /// The last error (a scene that did not load, a device without a sample count).
    pub message: Option<String>,
    start: Instant,
    /// The device and driver, as the panel names them.
    device: String,
    /// Where the radius slider was drawn last, in points (for scripted input).
    pub radius_slider: Option<egui::Rect>,
}

impl Panel {
    pub fn new(gpu: &Arc<Gpu>, window: &Window, format: vk::Format, frames_in_flight: usize, visible: bool) -> Result<Panel> {
        let ctx = egui::Context::default();
        let max_side = gpu.properties.limits.max_image_dimension2_d as usize;
        let state =
            egui_winit::State::new(ctx.clone(), egui::ViewportId::ROOT, window, Some(window.scale_factor() as f32), None, Some(max_side));
        Ok(Panel {
            ctx,
            state,
            pass: EguiPass::new(gpu, format, frames_in_flight)?,
            visible,
            timing: Timing::default(),
            measurement: Vec::new(),
            message: None,
            start: Instant::now(),
            device: format!("{} ({})", gpu.choice.name, gpu.choice.driver),
            radius_slider: None,
        })
    }

    /// Seconds since the panel was made (the chart's clock).
    pub fn now_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    /// Gives egui the event; true where the panel used it (the viewer then ignores it).
    pub fn on_event(&mut self, window: &Window, event: &winit::event::WindowEvent) -> bool {
        let response = self.state.on_window_event(window, event);
        self.visible && response.consumed
    }

    /// Whether the pointer is over the panel (a drag there is not a camera look).
    pub fn has_pointer(&self) -> bool {
        self.visible && (self.ctx.is_pointer_over_area() || self.ctx.is_using_pointer())
    }

    /// Input the viewer feeds in itself (a scripted test's pointer).
    pub fn inject(&mut self, event: egui::Event) {
        self.state.egui_input_mut().events.push(event);
    }

    /// Lays the panel out for this frame; what it asks of the viewer comes back.
    pub fn run(&mut self, window: &Window, mut model: Model) -> (UiFrame, Vec<Request>) {
        let input = self.state.take_egui_input(window);
        let mut requests = Vec::new();
        let now = self.now_s();
        let mut slider = None;
        let output = self.ctx.run(input, |ctx| {
            if self.visible {
                let view = View {
                    timing: &self.timing,
                    measurement: &self.measurement,
                    message: self.message.as_deref(),
                    device: &self.device,
                    now,
                };
                slider = Some(draw(ctx, &mut model, view, &mut requests));
            }
        });
        self.radius_slider = slider;
        self.state.handle_platform_output(window, output.platform_output);
        let primitives = self.ctx.tessellate(output.shapes, output.pixels_per_point);
        (UiFrame { primitives, textures: output.textures_delta, pixels_per_point: output.pixels_per_point }, requests)
    }

    /// Draws the laid-out panel over `target` in frame slot `slot`, timed as its own scope.
    pub fn record(&mut self, rec: &mut Recorder, slot: usize, target: &Image, frame: UiFrame) -> Result<()> {
        rec.scope(PANEL_SCOPE, |rec| self.pass.record(rec, slot, target, frame))
    }
}

/// What the panel reads from itself while the model is borrowed.
struct View<'a> {
    timing: &'a Timing,
    measurement: &'a [String],
    message: Option<&'a str>,
    device: &'a str,
    now: f64,
}

/// A chooser of one of `options`, named by `name`.
fn choose<T: PartialEq + Copy>(ui: &mut egui::Ui, label: &str, value: &mut T, options: &[T], name: impl Fn(T) -> String) -> bool {
    let before = *value;
    egui::ComboBox::from_label(label).selected_text(name(*value)).width(170.0).show_ui(ui, |ui| {
        for &o in options {
            ui.selectable_value(value, o, name(o));
        }
    });
    *value != before
}

/// The whole panel; returns where the radius slider went.
fn draw(ctx: &egui::Context, m: &mut Model, v: View, requests: &mut Vec<Request>) -> egui::Rect {
    let mut radius_rect = egui::Rect::NOTHING;
    egui::SidePanel::left("controls").exact_width(WIDTH).resizable(false).show(ctx, |ui| {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.heading("deinterleaved-ssao");
            ui.label(format!("{} | {}x{}", v.device, m.size.0, m.size.1));
            let path = &m.scene.path;
            let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
            ui.label(format!("{name}: {} triangles", m.scene.triangle_count()));
            if let Some(message) = v.message {
                ui.colored_label(egui::Color32::from_rgb(255, 120, 100), message);
            }
            ui.separator();
            let s = &mut *m.settings;
            let mut mode = s.ao.mode;
            if choose(ui, "mode", &mut mode, &Mode::ALL, |x| x.name().to_string()) {
                super::controls::set_mode(s, mode);
            }
            choose(ui, "compared with", &mut s.look.against, &Mode::ALL, |x| x.name().to_string());
            choose(ui, "backend", &mut s.ao.backend, &Backend::ALL, |x| x.name().to_string());
            let mut estimator = s.ao.params.estimator;
            if choose(ui, "estimator", &mut estimator, &Estimator::ALL, |x| x.name().to_string()) {
                s.ao.params = s.ao.params.with_estimator(estimator);
            }
            let mut view = s.shown();
            if choose(ui, "view", &mut view, &crate::renderer::View::ALL, |x| x.name().to_string()) {
                s.show(view);
            }
            ui.horizontal(|ui| {
                ui.label("preset");
                for preset in Preset::ALL {
                    if ui.button(preset.name()).on_hover_text(preset.about()).clicked() {
                        let p = &s.ao.params;
                        let shaped = preset.params_for(p.estimator).unwrap_or_else(|| preset.params());
                        s.ao.params = AoParams { radius: p.radius, units_per_metre: p.units_per_metre, ..shaped };
                        s.ao.mode = preset.mode();
                    }
                }
            });
            let history = if s.ao.params.history { "history on" } else { "history off (N)" };
            let index = s.ao.temporal.index.unwrap_or(0);
            ui.label(format!("frame {index}, jitter table {} of {}, {history}", index % u64::from(s.ao.params.jitter_frames), s.ao.params.jitter_frames));
            ui.horizontal(|ui| {
                ui.checkbox(&mut m.split.on, "split view");
                ui.add_enabled(m.split.on, egui::Checkbox::new(&mut m.split.lens, "magnifier 8x"));
            });
            if m.split.on {
                ui.add(egui::Slider::new(&mut m.split.at, 0.0..=1.0).text("divider"));
            }
            ui.separator();
            radius_rect = parameters(ui, &mut s.ao.params);
            ui.separator();
            let mut samples = m.samples;
            if choose(ui, "MSAA", &mut samples, &SAMPLE_COUNTS, |n| format!("{n}x")) {
                requests.push(Request::Msaa(samples));
            }
            if m.samples > 1 {
                choose(ui, "MSAA AO", &mut s.ao.msaa_ao, &MsaaAo::ALL, |x| x.name().to_string());
            }
            let mut normals = m.normals;
            if choose(ui, "normals", &mut normals, &Normals::ALL, |x| format!("from {}", x.name())) {
                requests.push(Request::Normals(normals));
            }
            let mut ortho = m.ortho;
            if ui.checkbox(&mut ortho, "orthographic").changed() {
                requests.push(Request::ToggleOrtho);
            }
            ui.separator();
            timing(ui, v.timing, v.now);
            ui.separator();
            if ui.button("Measure (10 + 60 frames of both modes)").clicked() {
                requests.push(Request::Measure);
            }
            for line in v.measurement {
                ui.monospace(line);
            }
            ui.separator();
            ui.small("Keys work too (H prints them); O hides the panel; drop a .gltf or .glb on the window to load it.");
        });
    });
    radius_rect
}

/// A control for each parameter the estimator reads, from the parameter table: a slider
/// for a number or a count that has one, a checkbox for a switch. Returns where the radius
/// slider went.
fn parameters(ui: &mut egui::Ui, params: &mut AoParams) -> egui::Rect {
    let mut radius = egui::Rect::NOTHING;
    let mut switches = Vec::new();
    let estimator = params.estimator;
    for p in PARAMETERS.iter().filter(|p| p.used_by(estimator)) {
        let label = p.field.replace('_', " ");
        let response = match (p.kind, (p.get)(params)) {
            (Kind::Number { slider: Some((lo, hi)), .. }, Value::Number(mut x)) => {
                let r = ui.add(egui::Slider::new(&mut x, lo..=hi).text(label));
                (p.set)(params, Value::Number(x));
                Some(r)
            }
            (Kind::Count { slider: Some((lo, hi)), .. }, Value::Count(mut n)) => {
                let r = ui.add(egui::Slider::new(&mut n, lo..=hi).text(label));
                (p.set)(params, Value::Count(n));
                Some(r)
            }
            (Kind::Switch, _) => {
                switches.push(p);
                None
            }
            _ => None,
        };
        if let Some(r) = response {
            let r = r.on_hover_text(p.about());
            if p.field == "radius" {
                radius = r.rect;
            }
        }
    }
    ui.horizontal(|ui| {
        for p in switches {
            if let Value::Switch(mut on) = (p.get)(params) {
                ui.checkbox(&mut on, p.field.replace('_', " ")).on_hover_text(p.about());
                (p.set)(params, Value::Switch(on));
            }
        }
    });
    radius
}

/// A pass's colour, the same in the table, the chart and the bars: the `index`-th of a
/// palette that tells neighbours apart (Okabe-Ito, then greys and pastels).
fn color(index: usize) -> egui::Color32 {
    const PALETTE: [(u8, u8, u8); 12] = [
        (230, 159, 0),
        (86, 180, 233),
        (0, 158, 115),
        (240, 228, 66),
        (0, 114, 178),
        (255, 90, 90),
        (204, 121, 167),
        (220, 220, 220),
        (150, 220, 120),
        (255, 130, 130),
        (160, 140, 255),
        (120, 120, 120),
    ];
    let (r, g, b) = PALETTE[index % PALETTE.len()];
    egui::Color32::from_rgb(r, g, b)
}

/// The per-pass times: a table, the rolling chart, and a stacked bar per mode.
fn timing(ui: &mut egui::Ui, timing: &Timing, now: f64) {
    ui.label(format!("GPU ms, smoothed; the chart shows the last {WINDOW_S} s"));
    egui::Grid::new("times").num_columns(4).show(ui, |ui| {
        for pair in timing.smoothed.chunks(2) {
            for (name, ms) in pair {
                ui.colored_label(color(timing.index_of(name)), name);
                ui.monospace(format!("{ms:7.3}"));
            }
            ui.end_row();
        }
    });
    Plot::new("rolling").height(110.0).include_y(0.0).include_x(-WINDOW_S).include_x(0.0).allow_drag(false).allow_zoom(false).show(
        ui,
        |plot| {
            for (name, points) in timing.series(now) {
                plot.line(Line::new(name.clone(), points).color(color(timing.index_of(&name))));
            }
        },
    );
    // One bar per mode, its passes stacked, in the order they run.
    let modes: Vec<_> = timing.by_mode.iter().collect();
    let mut names: Vec<&str> = Vec::new();
    for (_, passes) in &modes {
        for (n, _) in passes.iter() {
            if !names.contains(&n.as_str()) {
                names.push(n);
            }
        }
    }
    let mut charts: Vec<BarChart> = Vec::new();
    for &name in &names {
        let bars = modes
            .iter()
            .enumerate()
            .map(|(i, (mode, passes))| {
                let ms = passes.iter().find(|(n, _)| n == name).map_or(0.0, |(_, ms)| *ms);
                Bar::new(i as f64, ms).width(0.6).name(mode.name())
            })
            .collect();
        let others: Vec<&BarChart> = charts.iter().collect();
        let chart = BarChart::new(name, bars).color(color(timing.index_of(name))).stack_on(&others);
        charts.push(chart);
    }
    ui.horizontal_wrapped(|ui| {
        for name in &names {
            ui.colored_label(color(timing.index_of(name)), *name);
        }
    });
    let labels: Vec<String> = modes.iter().map(|(m, _)| m.name().to_string()).collect();
    Plot::new("stacked")
        .height(110.0)
        .include_y(0.0)
        .allow_drag(false)
        .allow_zoom(false)
        .x_axis_formatter(move |mark, _| {
            let i = mark.value.round();
            if (mark.value - i).abs() < 1e-6 && i >= 0.0 {
                labels.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .show(ui, |plot| {
            for chart in charts {
                plot.bar_chart(chart);
            }
        });
}
