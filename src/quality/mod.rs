//! `quality`: every requested estimator x mode x backend against the ray-traced reference
//! (`truth`), blur on and off, as rendered (each estimator's power applied), and against
//! the baseline mode: a table, a JSON report and a PNG panel of the images and their
//! errors. `tune` fits an estimator's free parameters to the references of several views.

pub mod converge;
pub mod indirect;
pub mod metrics;
pub mod panel;
pub mod tune;

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use crate::error::{Error, Result};
use crate::metrics::{agreement, Agreement};
use crate::renderer::{Frame, Renderer};
use crate::scene::{Camera, Scene};
use crate::ssao::{AoDesc, AoParams, Backend, Estimator, Mode, Normals};
use crate::truth::{self, Truth, TruthParams};
use crate::vk::DeviceChoice;
use crate::vk::Gpu;
use metrics::Comparison;

/// What to compare.
pub struct QualityRequest {
    pub size: (u32, u32),
    pub spp: u32,
    pub modes: Vec<Mode>,
    pub backends: Vec<Backend>,
    /// Where the AO passes' normals come from: each on a renderer of its own.
    pub normals: Vec<Normals>,
    /// The technique's parameters, one set per estimator compared.
    pub params: Vec<AoParams>,
    pub json: Option<PathBuf>,
    pub panel: Option<PathBuf>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct QualityRow {
    pub estimator: Estimator,
    pub mode: Mode,
    pub backend: Backend,
    pub normals: Normals,
    pub blur: bool,
    pub against_reference: Comparison,
    /// Against the first mode requested (the baseline), the same backend and blur.
    pub against_baseline: Agreement,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct QualityReport {
    pub device: DeviceChoice,
    pub scene: String,
    pub camera: Camera,
    pub params: Vec<AoParams>,
    pub reference: Truth,
    /// Share of pixels the reference covers (the others are left out of every number).
    pub covered: f64,
    pub baseline: Mode,
    pub rows: Vec<QualityRow>,
}

impl QualityReport {
    pub fn table(&self) -> String {
        let mut out = String::new();
        let t = &self.reference;
        let _ = writeln!(
            out,
            "reference: {} rays per pixel, radius {} units, {}x{}, {:.1}% of pixels covered ({:.1} M rays/s when traced)",
            t.params.spp,
            t.params.radius,
            t.params.width,
            t.params.height,
            self.covered * 100.0,
            t.rays_per_second * 1e-6
        );
        let powers: Vec<String> = self.params.iter().map(|p| format!("{} power {}", p.estimator.name(), p.power)).collect();
        let _ = writeln!(out, "device: {}; {}; fitted: gain * ao + offset by least squares\n", self.device.name, powers.join(", "));
        let _ = writeln!(
            out,
            "{:<9} {:<18} {:<18} {:<7} {:<4} | {:>9} {:>8} | {:>6} {:>7} {:>9} {:>8} {:>6} {:>6} | {:>11}",
            "estimator",
            "mode",
            "backend",
            "normals",
            "blur",
            "PSNR raw",
            "MAE raw",
            "gain",
            "offset",
            "PSNR fit",
            "MAE fit",
            "SSIM",
            "r",
            format!("vs {}", self.baseline.name())
        );
        for r in &self.rows {
            let (c, b) = (&r.against_reference, &r.against_baseline);
            let _ = writeln!(
                out,
                "{:<9} {:<18} {:<18} {:<7} {:<4} | {:>7.2}dB {:>8.4} | {:>6.3} {:>7.3} {:>7.2}dB {:>8.4} {:>6.3} {:>6.3} | {:>9.2}dB",
                r.estimator.name(),
                r.mode.name(),
                r.backend.name(),
                r.normals.name(),
                if r.blur { "on" } else { "off" },
                c.raw.psnr_db,
                c.raw.mae,
                c.gain,
                c.offset,
                c.fitted.psnr_db,
                c.fitted.mae,
                c.ssim,
                c.correlation,
                b.psnr_db
            );
        }
        out
    }
}

/// Traces (or reads from the cache) the reference, renders every estimator x mode x
/// backend x blur and compares them; prints the table, writes the JSON and the panel.
pub fn run(gpu: &Arc<Gpu>, scene: &Scene, camera: Camera, request: &QualityRequest, base: &AoDesc) -> Result<QualityReport> {
    let (width, height) = request.size;
    for p in &request.params {
        p.validate()?;
    }
    let (Some(first), true) =
        (request.params.first(), !(request.modes.is_empty() || request.backends.is_empty() || request.normals.is_empty()))
    else {
        return Err(Error::Usage("quality needs at least one estimator, mode, backend and kind of normals".into()));
    };
    let truth_params = TruthParams { width, height, radius: first.radius * first.units_per_metre, spp: request.spp };
    let reference = truth::cached(scene, &camera, &truth_params)?;
    let covered: Vec<bool> = (0..reference.ao.len()).map(|i| reference.covered(i)).collect();
    let baseline = request.modes[0];
    let mut rows = Vec::new();
    let mut panel_columns = Vec::new();
    for &normals in &request.normals {
        let renderer = Renderer::new(gpu, scene, &AoDesc { width, height, normals, ..*base })?;
        for &b in &request.backends {
            renderer.check_backend(b)?;
        }
        // The panel names the normals and the estimators where there is more than one.
        let label = |estimator: Estimator| {
            let mut l = String::new();
            if request.params.len() > 1 {
                l += &format!(", {}", estimator.name());
            }
            if request.normals.len() > 1 {
                l += &format!(", {} normals", normals.name());
            }
            l
        };
        for &blur in &[true, false] {
            for params in &request.params {
                for &backend in &request.backends {
                    let p = AoParams { blur, ..params.clone() };
                    let render = |mode| -> Result<Vec<f32>> { render_ao(&renderer, &camera, (mode, backend), &p) };
                    let base = render(baseline)?;
                    for &mode in &request.modes {
                        let ao = if mode == baseline { base.clone() } else { render(mode)? };
                        let against_reference = metrics::compare(&ao, &reference.ao, &covered, (width, height));
                        let against_baseline = agreement(&base, &ao);
                        rows.push(QualityRow { estimator: p.estimator, mode, backend, normals, blur, against_reference, against_baseline });
                        if blur && backend == request.backends[0] {
                            let fit = |a: f32| (against_reference.gain * f64::from(a) + against_reference.offset) as f32;
                            let error: Vec<f32> = ao.iter().zip(&reference.ao).map(|(&a, &r)| fit(a) - r).collect();
                            panel_columns.push((format!("{} ({}{})", mode.name(), backend.name(), label(p.estimator)), ao, error));
                        }
                    }
                }
            }
        }
    }
    let covered_share = covered.iter().filter(|&&c| c).count() as f64 / covered.len().max(1) as f64;
    let report = QualityReport {
        device: gpu.choice.clone(),
        scene: scene.path.display().to_string(),
        camera,
        params: request.params.clone(),
        reference,
        covered: covered_share,
        baseline,
        rows,
    };
    print!("{}", report.table());
    if let Some(path) = &request.json {
        crate::output::write_json(path, &report)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &request.panel {
        let title = format!("reference, {} rays/px", request.spp);
        let mut columns = vec![panel::Column { title, ao: &report.reference.ao, error: None }];
        columns.extend(panel_columns.iter().map(|(title, ao, error)| panel::Column {
            title: title.clone(),
            ao,
            error: Some(error.clone()),
        }));
        panel::write(path, (width, height), &covered, &columns)?;
        println!("wrote {}", path.display());
    }
    Ok(report)
}

/// The final AO (power applied) of `mode` on `backend` with `params`, as rendered.
pub fn render_ao(renderer: &Renderer, camera: &Camera, (mode, backend): (Mode, Backend), params: &AoParams) -> Result<Vec<f32>> {
    let mut frame = Frame::new(camera, mode, params.clone());
    frame.ao.backend = backend;
    renderer.render(&frame)?;
    renderer.read_final_ao(0, params.power)
}

/// `frames` frames of a still camera with `params` in `mode`: the final AO after each of
/// `checkpoints` (ascending).
pub fn still_frames(r: &Renderer, camera: &Camera, (mode, backend): (Mode, Backend), params: &AoParams, checkpoints: &[u32]) -> Result<Vec<Vec<f32>>> {
    let mut frame = Frame::new(camera, mode, params.clone());
    frame.ao.backend = backend;
    let last = checkpoints.iter().copied().max().unwrap_or(1);
    let mut out = Vec::new();
    for k in 0..last {
        frame.ao.temporal.index = Some(u64::from(k));
        frame.ao.temporal.reset = k == 0;
        r.render(&frame)?;
        if checkpoints.contains(&(k + 1)) {
            out.push(r.read_final_ao(0, params.power)?);
        }
    }
    Ok(out)
}
