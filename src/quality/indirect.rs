//! `quality --indirect`: the one bounce the bitmask gathers (full resolution and
//! deinterleaved) against the ray-traced one-bounce reference (`truth::cached_bounce`), as
//! luminance: the mean of each mode's first frames of the jitter sequence (what a still
//! camera's history would hold, the stage keeping none for the bounce), then PSNR raw and
//! after a least-squares gain and offset, SSIM and the correlation, over the pixels that
//! show a surface, with both images scaled so that the reference's 99th percentile is 1
//! (radiance has no peak of its own). A PNG panel puts the reference beside each mode.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use glam::Vec3;

use super::metrics::{self, Comparison};
use crate::error::{Error, Result};
use crate::metrics::{agreement, Agreement};
use crate::renderer::light::display;
use crate::renderer::{Frame, Light, LitView, Renderer, View};
use crate::scene::{Camera, Scene};
use crate::names::Set;
use crate::ssao::{AoDesc, AoParams, Backend, Estimator, Mode};
use crate::vk::{readback, DeviceChoice, Gpu};

/// What to compare.
pub struct IndirectRequest {
    pub size: (u32, u32),
    /// Rays per pixel of the reference.
    pub spp: u32,
    pub modes: Vec<Mode>,
    /// The bitmask's parameters.
    pub params: AoParams,
    /// Frames of the jitter sequence averaged per mode.
    pub frames: u32,
    pub light: Light,
    pub json: Option<PathBuf>,
    pub panel: Option<PathBuf>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct IndirectRow {
    pub mode: Mode,
    pub frames: u32,
    /// Mean luminance of the gathered bounce (the reference's is the report's).
    pub mean: f64,
    pub against_reference: Comparison,
    /// Against the first mode (both scaled as against the reference).
    pub against_baseline: Agreement,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct IndirectReport {
    pub device: DeviceChoice,
    pub scene: String,
    pub camera: Camera,
    pub params: AoParams,
    pub light_sun_direction: [f32; 3],
    pub spp: u32,
    pub size: (u32, u32),
    /// Share of pixels that show a surface (the others are left out of every number).
    pub covered: f64,
    /// The reference's mean luminance and 99th percentile (the scale of every number).
    pub reference_mean: f64,
    pub reference_p99: f64,
    pub rows: Vec<IndirectRow>,
}

impl IndirectReport {
    pub fn table(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "one bounce, {}x{}: reference {} rays per pixel, mean luminance {:.4}, 99th percentile {:.4} (the peak of every PSNR), {:.1}% of pixels covered",
            self.size.0,
            self.size.1,
            self.spp,
            self.reference_mean,
            self.reference_p99,
            self.covered * 100.0
        );
        let _ = writeln!(
            out,
            "device: {}; bitmask {}x{} steps, radius {} m, thickness {} m; fitted: gain * bounce + offset by least squares\n",
            self.device.name, self.params.slices, self.params.steps, self.params.radius, self.params.thickness
        );
        let baseline = self.rows.first().map_or("", |r| r.mode.name());
        let _ = writeln!(
            out,
            "{:<18} {:>6} {:>8} | {:>9} | {:>6} {:>7} {:>9} {:>6} {:>6} | {:>11}",
            "mode",
            "frames",
            "mean",
            "PSNR raw",
            "gain",
            "offset",
            "PSNR fit",
            "SSIM",
            "r",
            format!("vs {baseline}")
        );
        for r in &self.rows {
            let c = &r.against_reference;
            let _ = writeln!(
                out,
                "{:<18} {:>6} {:>8.4} | {:>7.2}dB | {:>6.3} {:>7.3} {:>7.2}dB {:>6.3} {:>6.3} | {:>9.2}dB",
                r.mode.name(),
                r.frames,
                r.mean,
                c.raw.psnr_db,
                c.gain,
                c.offset,
                c.fitted.psnr_db,
                c.ssim,
                c.correlation,
                r.against_baseline.psnr_db
            );
        }
        out
    }
}

fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The mean bounce of `frames` frames of `mode`'s jitter sequence (RGB, row by row).
fn gathered(renderer: &Renderer, camera: &Camera, mode: Mode, request: &IndirectRequest) -> Result<Vec<Vec3>> {
    let mut sum = vec![Vec3::ZERO; (request.size.0 * request.size.1) as usize];
    for k in 0..request.frames {
        let mut frame = Frame::new(camera, mode, request.params.clone());
        frame.ao.temporal.index = Some(u64::from(k));
        frame.show(View::Lit(LitView::Indirect));
        frame.light = request.light;
        renderer.render(&frame)?;
        let image = renderer.indirect().ok_or_else(|| Error::Internal("a renderer made to gather has no bounce image".into()))?;
        let texels = readback::read_rgba16f(&renderer.gpu, &renderer.pool, image, 0)?;
        sum.iter_mut().zip(&texels).for_each(|(s, t)| *s += Vec3::new(t[0], t[1], t[2]));
    }
    Ok(sum.into_iter().map(|s| s / request.frames.max(1) as f32).collect())
}

/// Traces (or reads from the cache) the one-bounce reference, gathers each mode's bounce
/// and compares them; prints the table, writes the JSON and the panel.
pub fn run(gpu: &Arc<Gpu>, scene: &Scene, camera: Camera, request: &IndirectRequest, base: &AoDesc) -> Result<IndirectReport> {
    request.params.validate()?;
    request.light.check().map_err(Error::Usage)?;
    if request.params.estimator != Estimator::Bitmask {
        return Err(Error::Usage("quality --indirect gathers with the bitmask estimator (--estimators bitmask)".into()));
    }
    let Some(&baseline) = request.modes.first() else {
        return Err(Error::Usage("quality --indirect needs a mode at least".into()));
    };
    let (width, height) = request.size;
    let reference = crate::truth::cached_bounce(scene, &camera, &request.light, request.size, request.spp)?;
    let history = request.params.history;
    let (modes, estimators, backends) = (Set::of(&request.modes), Set::of(&[Estimator::Bitmask]), Set::of(&[Backend::Raster]));
    let desc = AoDesc { width, height, indirect: true, history, modes, estimators, backends, owned_output: true, ..*base };
    let mut renderer = Renderer::new(gpu, scene, &desc)?;
    renderer.light(scene)?;
    // Pixels that show a surface: the linear depth of one frame (the background is far).
    let mut frame = Frame::new(&camera, baseline, request.params.clone());
    frame.show(View::Lit(LitView::Direct));
    frame.light = request.light;
    renderer.render(&frame)?;
    let view_z = readback::read_f32(&renderer.gpu, &renderer.pool, renderer.targets().full.view_z(), 0)?;
    let far = renderer.constants(&frame).far_z;
    let covered: Vec<bool> = view_z.iter().map(|z| z.is_finite() && *z < far).collect();
    let reference_y: Vec<f32> = reference.iter().map(|&c| luminance(c)).collect();
    let mut sorted: Vec<f32> = reference_y.iter().zip(&covered).filter(|(_, &c)| c).map(|(&y, _)| y).collect();
    sorted.sort_by(f32::total_cmp);
    let p99 = sorted.get(sorted.len() * 99 / 100).copied().unwrap_or(0.0);
    if p99 <= 0.0 {
        return Err(Error::Usage("the one-bounce reference is black on almost every pixel: give the scene light (--sun, --sun-intensity)".into()));
    }
    let scaled = |values: &[f32]| -> Vec<f32> { values.iter().map(|v| v / p99).collect() };
    let reference_scaled = scaled(&reference_y);
    let mut rows = Vec::new();
    let mut images = Vec::new();
    let mut base_scaled: Option<Vec<f32>> = None;
    for &mode in &request.modes {
        let bounce = gathered(&renderer, &camera, mode, request)?;
        let y: Vec<f32> = bounce.iter().map(|&c| luminance(c)).collect();
        let s = scaled(&y);
        let against_reference = metrics::compare(&s, &reference_scaled, &covered, request.size);
        let against_baseline = agreement(base_scaled.get_or_insert_with(|| s.clone()), &s);
        let mean = mean_over(&y, &covered);
        rows.push(IndirectRow { mode, frames: request.frames, mean, against_reference, against_baseline });
        images.push((mode, bounce));
    }
    let report = IndirectReport {
        device: gpu.choice.clone(),
        scene: scene.path.display().to_string(),
        camera,
        params: request.params.clone(),
        light_sun_direction: request.light.sun_direction.to_array(),
        spp: request.spp,
        size: request.size,
        covered: covered.iter().filter(|&&c| c).count() as f64 / covered.len().max(1) as f64,
        reference_mean: mean_over(&reference_y, &covered),
        reference_p99: f64::from(p99),
        rows,
    };
    print!("{}", report.table());
    if let Some(path) = &request.json {
        crate::output::write_json(path, &report)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &request.panel {
        let mut columns = vec![reference];
        columns.extend(images.into_iter().map(|(_, b)| b));
        write_panel(path, request.size, &columns, 1.0 / p99)?;
        println!("wrote {} (the reference, then {}; scaled so the reference's 99th percentile is white)", path.display(), mode_names(&request.modes));
    }
    Ok(report)
}

fn mean_over(values: &[f32], covered: &[bool]) -> f64 {
    let (sum, n) = values.iter().zip(covered).filter(|(_, &c)| c).fold((0.0, 0usize), |(s, n), (&v, _)| (s + f64::from(v), n + 1));
    sum / n.max(1) as f64
}

fn mode_names(modes: &[Mode]) -> String {
    modes.iter().map(|m| m.name()).collect::<Vec<_>>().join(", ")
}

/// The images side by side, each scaled by `scale` and tone-mapped as the lit views are.
fn write_panel(path: &std::path::Path, (width, height): (u32, u32), columns: &[Vec<Vec3>], scale: f32) -> Result<()> {
    let panel_width = width * columns.len() as u32;
    let mut rgba = vec![0u8; (panel_width * height * 4) as usize];
    for (k, column) in columns.iter().enumerate() {
        for (i, c) in column.iter().enumerate() {
            let (x, y) = (i as u32 % width + k as u32 * width, i as u32 / width);
            let at = ((y * panel_width + x) * 4) as usize;
            let v = *c * scale * 0.6;
            rgba[at..at + 4].copy_from_slice(&[display(v.x), display(v.y), display(v.z), 255]);
        }
    }
    let image = image::RgbaImage::from_raw(panel_width, height, rgba).ok_or_else(|| Error::Internal("the panel's size".into()))?;
    crate::output::save_png(&image, path)
}
