//! `converge`: AO that converges over frames, against the ray-traced truth. Three
//! measurements, each written to the JSON and printed:
//!
//! - **still**: every level (no temporal sampling, and each preset) in each mode, blur on
//!   and off, its error after 1, 2, 4, ... frames of a still camera;
//! - **frontier** (with `--sweep`): GTAO's slices x steps with the jitter sequence and the
//!   history, each one's error after the frontier's frame count against its AO pipeline's
//!   time, measured here: the points the presets are picked from (and an SVG plot);
//! - **path** (with `--path-frames`): a camera moving through the scene (forward, a fast
//!   turn, sideways), every frame against that frame's own truth, with and without the
//!   history; the mean gain and the worst frame (where ghosting shows), and a strip of
//!   frames side by side.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use glam::Quat;
use plotters::prelude::*;

use super::metrics::{self, Comparison};
use super::still_frames;
use crate::bench::{Plan, Variant};
use crate::error::{Error, Result};
use crate::renderer::{Frame, Renderer};
use crate::scene::{Animation, Camera, Scene};
use crate::ssao::history::HistoryTexel;
use crate::ssao::{AoDesc, AoParams, Backend, Estimator, Level, Mode, Preset};
use crate::truth::{self, Truth, TruthParams};
use crate::vk::Gpu;

/// The moving camera's measurement.
#[derive(Clone, Debug)]
pub struct PathRequest {
    pub frames: u32,
    pub size: (u32, u32),
    pub spp: u32,
    /// The level that keeps a history, against `Level::None`.
    pub level: Level,
    /// Its parameters (the level's, under the command line's flags).
    pub params: AoParams,
    pub strip: Option<PathBuf>,
    /// The object that moves on its own along the path (each frame's truth traced with it
    /// where it stands), and whether the history reprojects by the renderer's motion vectors.
    pub animation: Option<(Animation, bool)>,
}

pub struct ConvergeRequest {
    pub size: (u32, u32),
    pub spp: u32,
    /// Each level with its parameters (the level's, under the command line's flags).
    pub levels: Vec<(Level, AoParams)>,
    /// The estimator the sweep runs (GTAO or the bitmask: shapes of slices and steps).
    pub estimator: Estimator,
    pub modes: Vec<Mode>,
    pub backend: Backend,
    /// Frame counts at which the still camera's error is measured.
    pub checkpoints: Vec<u32>,
    /// GTAO's slices x steps, with the jitter sequence and history of this many frames,
    /// measured after as many frames.
    pub sweep: Option<u32>,
    /// Warm-up and measured frames of each cost measurement.
    pub cost: Plan,
    pub path: Option<PathRequest>,
    pub fit: Option<FitRequest>,
    pub json: PathBuf,
    pub plot: Option<PathBuf>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct StillRow {
    pub level: Level,
    pub mode: Mode,
    pub blur: bool,
    pub frames: u32,
    pub against_reference: Comparison,
}

/// A configuration's cost: medians and 95th percentiles of the AO pipeline and of its
/// history pass, in ms.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Cost {
    pub ao_pipeline_ms: f64,
    pub ao_pipeline_p95_ms: f64,
    pub history_ms: f64,
    /// The pass that turns the history into the AO result where no blur follows (the young
    /// history's filter), in the blur's place.
    pub history_result_ms: f64,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct LevelCost {
    pub level: Level,
    pub mode: Mode,
    pub cost: Cost,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct FrontierPoint {
    pub slices: u32,
    pub steps: u32,
    pub frames: u32,
    pub against_reference: Comparison,
    pub cost: Cost,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct PathFrame {
    pub frame: u32,
    pub still: Comparison,
    pub history: Comparison,
    pub health: HistoryHealth,
    /// With a moving object: the same over its pixels and those it left since the frame
    /// before (where a trail would show) alone.
    pub object: Option<ObjectFrame>,
}

impl PathFrame {
    /// The history's gain (fitted PSNR, dB); None where the frame saw nothing of the scene.
    pub fn gain(&self) -> Option<f64> {
        Some(self.history.fitted.psnr_db - self.still.fitted.psnr_db).filter(|g| g.is_finite())
    }
}

/// A moving object's share of a path frame.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct ObjectFrame {
    /// The pixels compared: the object's now and the frame before.
    pub pixels: usize,
    pub still: Comparison,
    pub history: Comparison,
}

/// What the history held after a frame: whether a loss is rejection (many pixels started
/// again) or the history itself (old, yet wrong).
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct HistoryHealth {
    /// The share of pixels whose history started again this frame.
    pub restarted: f64,
    /// The mean number of frames a pixel's AO is the mean of.
    pub mean_frames: f64,
}

impl HistoryHealth {
    fn of(texels: &[u16]) -> Self {
        let n = texels.len().max(1) as f64;
        let frames = || texels.iter().map(|&t| HistoryTexel::unpack(t).frames);
        HistoryHealth { restarted: frames().filter(|&f| f <= 1).count() as f64 / n, mean_frames: frames().map(f64::from).sum::<f64>() / n }
    }
}

/// The still camera's gain at one pose of the path (`STILL_FRAMES` frames of the level with
/// its history, the camera held there, against the level without its history) beside the
/// moving camera's gain at that frame.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct PoseGain {
    pub frame: u32,
    pub still_gain_db: f64,
    pub moving_gain_db: f64,
}

/// Where along the path the still camera's gain is measured (shares of the path: two going
/// forward, one in the turn, two sideways).
const POSES: [f32; 5] = [0.15, 0.35, 0.55, 0.7, 0.9];

/// Frames a still pose accumulates.
pub const STILL_FRAMES: u32 = 8;

#[derive(Clone, Debug, serde::Serialize)]
pub struct PathReport {
    pub level: Level,
    pub size: (u32, u32),
    pub spp: u32,
    pub frames: Vec<PathFrame>,
    /// Mean over the frames of (with history - without: the level without its history and
    /// jitter sequence, blurred), fitted PSNR, dB.
    pub mean_gain_db: f64,
    /// The least of (with history - without) over the frames, and where.
    pub worst_gain_db: f64,
    pub worst_frame: u32,
    /// The still camera's gain at a handful of the path's poses, and the moving camera's
    /// there.
    pub poses: Vec<PoseGain>,
    /// The share of the still camera's gain the moving camera keeps, both as means over
    /// the poses (the goal: 0.8 or more).
    pub kept_share: f64,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct ConvergeReport {
    pub device: String,
    pub scene: String,
    pub camera: Camera,
    pub size: (u32, u32),
    pub spp: u32,
    pub backend: Backend,
    pub levels: Vec<(Level, AoParams)>,
    pub still: Vec<StillRow>,
    pub costs: Vec<LevelCost>,
    pub frontier: Vec<FrontierPoint>,
    pub path: Option<PathReport>,
    pub power_fits: Vec<PowerFit>,
}

/// The reference of `camera` at `size`, and which of its pixels it covers.
fn reference(scene: &Scene, camera: &Camera, (width, height): (u32, u32), spp: u32, params: &AoParams) -> Result<(Truth, Vec<bool>)> {
    let truth = truth::cached(scene, camera, &TruthParams { width, height, radius: params.radius * params.units_per_metre, spp })?;
    let covered = (0..truth.ao.len()).map(|i| truth.covered(i)).collect();
    Ok((truth, covered))
}

fn cost(r: &Renderer, camera: &Camera, (mode, backend): (Mode, Backend), params: &AoParams, plan: Plan) -> Result<Cost> {
    let variant = Variant { backend, mode, estimator: params.estimator, shader: r.desc().variant, msaa_ao: Default::default() };
    let results = crate::bench::measure_variants(r, params, camera, &[variant], plan)?;
    let run = results.first().ok_or_else(|| Error::Internal("a cost measurement returned no result".into()))?;
    let pass = |name: &str| run.passes.iter().find(|p| p.name == name).map_or(0.0, |p| p.stats.median_ms);
    Ok(Cost {
        ao_pipeline_ms: run.ao_pipeline.median_ms,
        ao_pipeline_p95_ms: run.ao_pipeline.p95_ms,
        history_ms: pass("history"),
        history_result_ms: pass("history ao"),
    })
}

pub fn run(gpu: &Arc<Gpu>, scene: &Scene, camera: Camera, request: &ConvergeRequest, base: &AoDesc) -> Result<ConvergeReport> {
    let (width, height) = request.size;
    let mut checkpoints = request.checkpoints.clone();
    checkpoints.sort_unstable();
    checkpoints.dedup();
    if checkpoints.is_empty() || checkpoints[0] == 0 || request.levels.is_empty() || request.modes.is_empty() {
        return Err(Error::Usage("converge needs at least one level, one mode and frame counts of 1 or more".into()));
    }
    let levels = request.levels.clone();
    for (_, p) in &levels {
        p.validate()?;
    }
    let first = &levels[0].1;
    let (truth, covered) = reference(scene, &camera, request.size, request.spp, first)?;
    let r = Renderer::new(gpu, scene, &AoDesc { width, height, history: true, ..*base })?;
    r.check_backend(request.backend)?;
    let mut still = Vec::new();
    let mut costs = Vec::new();
    for (level, params) in &levels {
        for &mode in &request.modes {
            for blur in [true, false] {
                let p = AoParams { blur, ..params.clone() };
                let images = still_frames(&r, &camera, (mode, request.backend), &p, &checkpoints)?;
                for (&frames, ao) in checkpoints.iter().zip(&images) {
                    let against_reference = metrics::compare(ao, &truth.ao, &covered, request.size);
                    still.push(StillRow { level: *level, mode, blur, frames, against_reference });
                }
            }
            costs.push(LevelCost { level: *level, mode, cost: cost(&r, &camera, (mode, request.backend), params, request.cost)? });
        }
    }
    let mut frontier = Vec::new();
    if let Some(frames) = request.sweep {
        for slices in [2, 4, 8] {
            for steps in [2, 3, 4, 6, 8] {
                // As the presets run: no blur, a power near theirs.
                let params = AoParams {
                    slices,
                    steps,
                    jitter_frames: frames,
                    history: true,
                    history_frames: frames,
                    blur: false,
                    power: 1.0,
                    ..AoParams::preset(request.estimator)
                };
                let mode = Mode::Deinterleaved;
                let ao = still_frames(&r, &camera, (mode, request.backend), &params, &[frames])?;
                let against_reference = metrics::compare(&ao[0], &truth.ao, &covered, request.size);
                let cost = cost(&r, &camera, (mode, request.backend), &params, request.cost)?;
                log::info!("frontier: {slices} slices x {steps} steps: {:.2} dB fitted, {:.2} ms", against_reference.fitted.psnr_db, cost.ao_pipeline_ms);
                frontier.push(FrontierPoint { slices, steps, frames, against_reference, cost });
            }
        }
    }
    drop(r);
    let path = request.path.as_ref().map(|p| run_path(gpu, scene, &camera, p, request.backend, base)).transpose()?;
    let power_fits = match &request.fit {
        Some(fit) => fit_powers(gpu, fit, request.backend, base)?,
        None => Vec::new(),
    };
    let report = ConvergeReport {
        device: gpu.choice.name.clone(),
        scene: scene.path.display().to_string(),
        camera,
        size: request.size,
        spp: request.spp,
        backend: request.backend,
        levels,
        still,
        costs,
        frontier,
        path,
        power_fits,
    };
    print!("{}", report.table());
    crate::output::write_json(&request.json, &report)?;
    println!("wrote {}", request.json.display());
    if let (Some(plot), false) = (&request.plot, report.frontier.is_empty()) {
        report.plot(plot)?;
        println!("wrote {}", plot.display());
    }
    Ok(report)
}

/// The power fit of each preset (`--fit-power`).
#[derive(Clone, Debug)]
pub struct FitRequest {
    /// Where the shared scenes are.
    pub shared: PathBuf,
    pub size: (u32, u32),
    pub spp: u32,
    /// Frames of a still camera each view accumulates before it is compared.
    pub frames: u32,
}

/// One view before and after a preset's power fit.
#[derive(Clone, Debug, serde::Serialize)]
pub struct FitView {
    pub name: String,
    pub held_out: bool,
    pub before: Comparison,
    pub after: Comparison,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct PowerFit {
    pub preset: Preset,
    pub power_before: f32,
    pub power: f32,
    pub views: Vec<FitView>,
}

/// Each preset's power fitted to the truth: every view of `quality --tune`'s set
/// accumulates `frames` still frames of the preset, and the power that makes the training
/// views' mean squared error as rendered least (a golden-section search; the power is
/// applied last, so the frames are rendered once) is reported with every view before and
/// after, the held-out ones too.
pub fn fit_powers(gpu: &Arc<Gpu>, fit: &FitRequest, backend: Backend, base: &AoDesc) -> Result<Vec<PowerFit>> {
    use super::tune::{Source, VIEWS};
    let (width, height) = fit.size;
    // (view, truth, covered, the AO before its power per preset)
    let mut loaded = Vec::new();
    for view in &VIEWS {
        let path = match view.scene {
            Source::Project(name) => crate::scene::default_scene_path().with_file_name(name),
            Source::Shared(relative) => fit.shared.join(relative),
        };
        if !path.exists() {
            return Err(Error::Usage(format!("converge --fit-power needs {} (the shared scenes: --shared DIR)", path.display())));
        }
        let scene = crate::scene::load(&path)?;
        let camera = match view.camera {
            Some((eye, target, fov)) => Camera::look_at(eye, target, fov, scene.radius()),
            None => scene.default_camera(),
        };
        let scale = |p: AoParams| AoParams { radius: view.radius_m, units_per_metre: view.units_per_metre, blur: p.blur, ..p };
        let (truth, covered) = reference(&scene, &camera, fit.size, fit.spp, &scale(Preset::Medium.params()))?;
        let r = Renderer::new(gpu, &scene, &AoDesc { width, height, history: true, ..*base })?;
        let mut unpowered = Vec::new();
        for preset in Preset::ALL {
            let p = scale(preset.params());
            let ao = still_frames(&r, &camera, (preset.mode(), backend), &AoParams { power: 1.0, ..p }, &[fit.frames])?;
            unpowered.push(ao.into_iter().next().unwrap_or_default());
        }
        loaded.push((view, truth, covered, unpowered));
    }
    let mut fits = Vec::new();
    for (i, preset) in Preset::ALL.into_iter().enumerate() {
        let compare_at = |power: f32, (truth, covered, ao): (&Truth, &[bool], &[f32])| {
            let powered: Vec<f32> = ao.iter().map(|a| a.powf(power)).collect();
            metrics::compare(&powered, &truth.ao, covered, fit.size)
        };
        let objective = |power: f32| {
            let training: Vec<f64> = loaded
                .iter()
                .filter(|(v, ..)| !v.held_out)
                .map(|(_, t, c, ao)| 10f64.powf(-compare_at(power, (t, c, &ao[i])).raw.psnr_db / 10.0))
                .collect();
            training.iter().sum::<f64>() / training.len().max(1) as f64
        };
        // Golden-section search over the power.
        let (mut lo, mut hi) = (0.3f32, 3.0f32);
        let g = (5f32.sqrt() - 1.0) / 2.0;
        for _ in 0..24 {
            let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if objective(a) < objective(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let power = (lo + hi) / 2.0;
        let power_before = preset.params().power;
        let views = loaded
            .iter()
            .map(|(v, t, c, ao)| FitView {
                name: v.name.to_string(),
                held_out: v.held_out,
                before: compare_at(power_before, (t, c, &ao[i])),
                after: compare_at(power, (t, c, &ao[i])),
            })
            .collect();
        log::info!("fit: {} power {power_before} -> {power:.3}", preset.name());
        fits.push(PowerFit { preset, power_before, power, views });
    }
    Ok(fits)
}

/// The parts of the path, each with the share of the frames where it begins.
pub const PATH_PARTS: [(&str, f32); 3] = [("forward", 0.0), ("the turn", 0.5), ("sideways", 0.625)];

/// Which of `PATH_PARTS` frame `k` of `frames` is in.
pub fn path_part(k: u32, frames: u32) -> usize {
    let t = k as f32 / frames.max(1) as f32;
    PATH_PARTS.iter().rposition(|&(_, start)| t >= start).unwrap_or(0)
}

/// The camera of frame `k` of `frames` along the path: forward along its view for the
/// first half (an eighth of the scene's radius), a fast turn (70 degrees over an eighth of
/// the frames), then sideways (a thirtieth of the radius).
pub fn path_camera(start: &Camera, radius: f32, k: u32, frames: u32) -> Camera {
    let t = k as f32 / frames.max(1) as f32;
    let forward = start.forward.normalize();
    let right = forward.cross(start.up).normalize();
    let walk = radius / 8.0 * t.min(0.5) / 0.5;
    let turn = 70f32.to_radians() * ((t - 0.5) / 0.125).clamp(0.0, 1.0);
    let side = radius / 30.0 * ((t - 0.625) / 0.375).clamp(0.0, 1.0);
    let look = Quat::from_axis_angle(start.up.normalize(), turn) * forward;
    let eye = start.eye + forward * walk + right * side;
    Camera { eye, forward: look, ..*start }
}

fn run_path(gpu: &Arc<Gpu>, scene: &Scene, start: &Camera, p: &PathRequest, backend: Backend, base: &AoDesc) -> Result<PathReport> {
    let (width, height) = p.size;
    let velocity = p.animation.as_ref().is_some_and(|(_, v)| *v).then_some(ash::vk::Format::R16G16_SFLOAT);
    let animation = p.animation.as_ref().map(|(a, _)| a);
    let r = Renderer::with_animation(gpu, scene, &AoDesc { width, height, history: true, velocity, ..*base }, animation.cloned())?;
    // Against the same level without its history and jitter sequence, blurred (what one
    // frame of it looks best as).
    let moving = p.params.clone();
    let plain = AoParams { history: false, jitter_frames: 1, blur: true, ..moving.clone() };
    let radius = scene.radius();
    let mut history_frame = Frame::new(start, Mode::Deinterleaved, moving.clone());
    history_frame.ao.backend = backend;
    let mut frames = Vec::new();
    let mut strip: Vec<StripRow> = Vec::new();
    let shown: Vec<u32> = [0.25, 0.5, 0.6, 0.75, 1.0].iter().map(|f| ((f * p.frames as f32) as u32).min(p.frames - 1)).collect();
    for k in 0..p.frames {
        let camera = path_camera(start, radius, k, p.frames);
        let posed = animation.map(|a| a.posed(scene, u64::from(k)));
        let (truth, covered) = reference(posed.as_ref().unwrap_or(scene), &camera, p.size, p.spp, &moving)?;
        if k == 0 {
            history_frame.look(&camera);
            history_frame.ao.temporal.reset = true;
        } else {
            history_frame.next(&camera);
        }
        r.render(&history_frame)?;
        let written = r.stage().history_written().ok_or_else(|| Error::Internal("a frame with its history wrote none".into()))?;
        let health = HistoryHealth::of(&crate::vk::readback::read_u16(&r.gpu, &r.pool, written, 0)?);
        let with = r.read_final_ao(0, moving.power)?;
        let mut still_frame = Frame::new(&camera, Mode::Deinterleaved, plain.clone());
        still_frame.ao.backend = backend;
        still_frame.time = u64::from(k);
        r.render(&still_frame)?;
        let without = r.read_final_ao(0, plain.power)?;
        let history = metrics::compare(&with, &truth.ao, &covered, p.size);
        let still = metrics::compare(&without, &truth.ao, &covered, p.size);
        log::info!(
            "path frame {k}: {:.2} dB without the history, {:.2} dB with; restarted {:.1}%, {:.1} frames held",
            still.fitted.psnr_db,
            history.fitted.psnr_db,
            100.0 * health.restarted,
            health.mean_frames
        );
        let object = animation.map(|a| {
            let seen = |k: u32, camera: &Camera| object_pixels(a, scene, k, camera, &truth, p.size);
            let (now, before) = (seen(k, &camera), seen(k.saturating_sub(1), &path_camera(start, radius, k.saturating_sub(1), p.frames)));
            let mask: Vec<bool> = now.iter().zip(&before).zip(&covered).map(|((&n, &b), &c)| (n || b) && c).collect();
            let pixels = mask.iter().filter(|&&m| m).count();
            ObjectFrame { pixels, still: metrics::compare(&without, &truth.ao, &mask, p.size), history: metrics::compare(&with, &truth.ao, &mask, p.size) }
        });
        if shown.contains(&k) {
            strip.push(StripRow { truth: truth.ao.clone(), without, with });
        }
        frames.push(PathFrame { frame: k, still, history, health, object });
    }
    let gains: Vec<(u32, f64)> = frames.iter().filter_map(|f| f.gain().map(|g| (f.frame, g))).collect();
    let mean_gain_db = gains.iter().map(|g| g.1).sum::<f64>() / gains.len().max(1) as f64;
    let (worst_frame, worst_gain_db) = gains.iter().copied().fold((0, f64::INFINITY), |w, g| if g.1 < w.1 { g } else { w });
    if let Some(path) = &p.strip {
        write_strip(path, p.size, &strip)?;
        println!("wrote {}", path.display());
    }
    let mut poses = Vec::new();
    for k in pose_frames(p.frames) {
        let (camera, posed) = (path_camera(start, radius, k, p.frames), animation.map(|a| a.posed(scene, u64::from(k))));
        // The frame's own truth again (cached when the path traced it).
        let (truth, covered) = reference(posed.as_ref().unwrap_or(scene), &camera, p.size, p.spp, &moving)?;
        let mut held = Frame::new(&camera, Mode::Deinterleaved, moving.clone());
        (held.ao.backend, held.time) = (backend, u64::from(k));
        for i in 0..STILL_FRAMES {
            (held.ao.temporal.index, held.ao.temporal.reset) = (Some(u64::from(i)), i == 0);
            r.render(&held)?;
        }
        let still = metrics::compare(&r.read_final_ao(0, moving.power)?, &truth.ao, &covered, p.size);
        let at = &frames[k as usize];
        if let Some(moving_gain_db) = at.gain() {
            poses.push(PoseGain { frame: k, still_gain_db: still.fitted.psnr_db - at.still.fitted.psnr_db, moving_gain_db });
        }
    }
    let mean = |f: fn(&PoseGain) -> f64| poses.iter().map(f).sum::<f64>() / poses.len().max(1) as f64;
    let kept_share = mean(|g| g.moving_gain_db) / mean(|g| g.still_gain_db);
    Ok(PathReport { level: p.level, size: p.size, spp: p.spp, frames, mean_gain_db, worst_gain_db, worst_frame, poses, kept_share })
}

/// The frames of a path of `frames` where the still camera's gain is measured, once each.
fn pose_frames(frames: u32) -> Vec<u32> {
    let mut at: Vec<u32> = POSES.iter().map(|&t| ((t * frames as f32).round() as u32).min(frames.saturating_sub(1))).collect();
    at.dedup();
    at
}

/// The pixels where `a`'s object, posed at frame `k`, is what `camera`'s primary ray hits
/// (`truth` holds the whole scene's hits of this frame's camera).
fn object_pixels(a: &Animation, scene: &Scene, k: u32, camera: &Camera, truth: &Truth, (width, height): (u32, u32)) -> Vec<bool> {
    let tracer = crate::truth::Tracer::new(&a.posed_alone(scene, u64::from(k)));
    let rays = crate::truth::PrimaryRays::new(camera, width, height);
    let forward = camera.forward.normalize();
    (0..height)
        .flat_map(|y| (0..width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let (origin, dir) = rays.ray(x, y);
            let scene_z = truth.view_z[(y * width + x) as usize];
            let limit = if scene_z.is_nan() { f32::MAX } else { scene_z / dir.dot(forward) * 1.001 };
            tracer.seen(origin, dir, limit).is_some()
        })
        .collect()
}

/// One frame of the path's strip: its truth, the level without its history, with it.
struct StripRow {
    truth: Vec<f32>,
    without: Vec<f32>,
    with: Vec<f32>,
}

/// A row of (truth | no history | history) for each of a few frames of the path.
fn write_strip(path: &std::path::Path, (width, height): (u32, u32), rows: &[StripRow]) -> Result<()> {
    let mut img = image::GrayImage::new(width * 3, height * rows.len() as u32);
    for (row, r) in rows.iter().enumerate() {
        for (col, ao) in [&r.truth, &r.without, &r.with].into_iter().enumerate() {
            for (i, &v) in ao.iter().enumerate() {
                let (x, y) = (i as u32 % width, i as u32 / width);
                let v = if v.is_finite() { v } else { 1.0 };
                img.put_pixel(col as u32 * width + x, row as u32 * height + y, image::Luma([(v.clamp(0.0, 1.0) * 255.0).round() as u8]));
            }
        }
    }
    let mut bytes = Vec::new();
    image::DynamicImage::ImageLuma8(img)
        .write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png)
        .map_err(|e| Error::Image { path: path.to_path_buf(), message: e.to_string() })?;
    crate::output::write(path, &bytes)
}

impl ConvergeReport {
    pub fn table(&self) -> String {
        let mut out = String::new();
        let (w, h) = self.size;
        let estimator = self.levels.first().map_or("gtao", |(_, p)| p.estimator.name());
        let _ = writeln!(
            out,
            "{} at {w}x{h}, truth {} rays per pixel, {} backend, estimator {estimator}; PSNR raw / fitted, r",
            self.device, self.spp, self.backend
        );
        let _ = writeln!(out, "\nstill camera, error after N frames:");
        let _ = writeln!(out, "{:<7} {:<14} {:<4} {:>6} | {:>8} {:>8} {:>6}", "level", "mode", "blur", "frames", "raw", "fitted", "r");
        for s in &self.still {
            let c = &s.against_reference;
            let _ = writeln!(
                out,
                "{:<7} {:<14} {:<4} {:>6} | {:>6.2}dB {:>6.2}dB {:>6.3}",
                s.level.name(),
                s.mode.name(),
                if s.blur { "on" } else { "off" },
                s.frames,
                c.raw.psnr_db,
                c.fitted.psnr_db,
                c.correlation
            );
        }
        let _ = writeln!(out, "\ncost (AO pipeline, median / p95 ms; the history pass and its result pass, median ms):");
        for c in &self.costs {
            let x = &c.cost;
            let share = |ms: f64| 100.0 * ms / x.ao_pipeline_ms.max(1e-9);
            let _ = writeln!(
                out,
                "{:<7} {:<14} {:>9.3} / {:>9.3} ms, history {:>7.3} ms ({:.1}%), result {:>7.3} ms ({:.1}%)",
                c.level.name(),
                c.mode.name(),
                x.ao_pipeline_ms,
                x.ao_pipeline_p95_ms,
                x.history_ms,
                share(x.history_ms),
                x.history_result_ms,
                share(x.history_result_ms)
            );
        }
        if !self.frontier.is_empty() {
            let _ = writeln!(out, "\nfrontier (deinterleaved, jitter sequence and history of {} frames):", self.frontier[0].frames);
            for f in &self.frontier {
                let c = &f.against_reference;
                let _ = writeln!(
                    out,
                    "{} slices x {} steps: {:>6.2}dB fitted, r {:.3}, AO pipeline {:>9.3} ms",
                    f.slices, f.steps, c.fitted.psnr_db, c.correlation, f.cost.ao_pipeline_ms
                );
            }
        }
        for f in &self.power_fits {
            let _ = writeln!(out, "\n{} power fitted: {} -> {:.3} (raw / fitted PSNR before -> after)", f.preset.name(), f.power_before, f.power);
            for v in &f.views {
                let _ = writeln!(
                    out,
                    "  {:<24} {:<9} {:>6.2} / {:>6.2} -> {:>6.2} / {:>6.2} dB",
                    v.name,
                    if v.held_out { "held out" } else { "" },
                    v.before.raw.psnr_db,
                    v.before.fitted.psnr_db,
                    v.after.raw.psnr_db,
                    v.after.fitted.psnr_db
                );
            }
        }
        if let Some(p) = &self.path {
            let _ = writeln!(
                out,
                "\nmoving camera, {} frames at {}x{}, {} rays: {} with its history against {} without it (one table, blurred), fitted PSNR: mean gain {:+.2} dB, worst frame {} ({:+.2} dB); the history restarted on {:.1}% of the pixels a frame and held {:.1} frames on average",
                p.frames.len(),
                p.size.0,
                p.size.1,
                p.spp,
                p.level.name(),
                p.level.name(),
                p.mean_gain_db,
                p.worst_frame,
                p.worst_gain_db,
                100.0 * mean_of(&p.frames, |f| f.health.restarted),
                mean_of(&p.frames, |f| f.health.mean_frames)
            );
            let empty = p.frames.iter().filter(|f| f.gain().is_none()).count();
            if empty > 0 {
                let _ = writeln!(out, "  {empty} frames saw nothing of the scene (the sky alone): left out of every gain");
            }
            let seen: Vec<&ObjectFrame> = p.frames.iter().filter_map(|f| f.object.as_ref()).filter(|o| o.pixels > 0).collect();
            if !seen.is_empty() {
                // Raw error pooled over every frame the object is in view: the fitted PSNR of
                // a few thousand pixels swings by decibels from one frame to the next.
                let pixels: usize = seen.iter().map(|o| o.pixels).sum();
                let pooled = |c: fn(&ObjectFrame) -> &Comparison| {
                    let mse = seen.iter().map(|o| 10f64.powf(-c(o).raw.psnr_db / 10.0) * o.pixels as f64).sum::<f64>() / pixels as f64;
                    -10.0 * mse.log10()
                };
                let (without, with) = (pooled(|o| &o.still), pooled(|o| &o.history));
                let _ = writeln!(
                    out,
                    "  the moving object (its pixels and those it left, {:.0} a frame over the {} frames it is in view): raw PSNR pooled {without:.2} dB without the history, {with:.2} dB with ({:+.2} dB)",
                    pixels as f64 / seen.len() as f64,
                    seen.len(),
                    with - without
                );
            }
            if !p.poses.is_empty() {
                let gains: Vec<String> =
                    p.poses.iter().map(|g| format!("frame {}: {:+.2} still, {:+.2} moving", g.frame, g.still_gain_db, g.moving_gain_db)).collect();
                let met = |ok: bool| if ok { "met" } else { "missed" };
                let _ = writeln!(
                    out,
                    "  the still camera's gain after {STILL_FRAMES} frames at {} poses ({}): the moving camera keeps {:.0}% of it (goal 80%: {}); its worst frame {:+.2} dB (goal -0.10: {})",
                    p.poses.len(),
                    gains.join("; "),
                    100.0 * p.kept_share,
                    met(p.kept_share >= 0.8),
                    p.worst_gain_db,
                    met(p.worst_gain_db >= -0.1)
                );
            }
            let count = p.frames.len() as u32;
            for (part, (name, _)) in PATH_PARTS.iter().enumerate() {
                let frames: Vec<&PathFrame> = p.frames.iter().filter(|f| path_part(f.frame, count) == part).collect();
                let gains: Vec<f64> = frames.iter().filter_map(|f| f.gain()).collect();
                let (Some(first), Some(last), false) = (frames.first(), frames.last(), gains.is_empty()) else { continue };
                let least = gains.iter().copied().fold(f64::INFINITY, f64::min);
                let most = gains.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let mean = gains.iter().sum::<f64>() / gains.len() as f64;
                let _ = writeln!(
                    out,
                    "  {name:<9} frames {:>3}-{:<3}: gain {mean:+.2} dB (least {least:+.2}, most {most:+.2})",
                    first.frame, last.frame
                );
            }
        }
        out
    }

    /// The frontier: error after the sweep's frame count against the AO pipeline's time,
    /// each slices x steps point labelled, the presets' own points ringed.
    fn plot(&self, path: &std::path::Path) -> Result<()> {
        let fail = |e: String| Error::Image { path: path.to_path_buf(), message: e };
        let root = SVGBackend::new(path, (760, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let x_max = self.frontier.iter().map(|f| f.cost.ao_pipeline_ms).fold(0.0f64, f64::max) * 1.1;
        let ys: Vec<f64> = self.frontier.iter().map(|f| f.against_reference.fitted.psnr_db).collect();
        let (y_min, y_max) = (ys.iter().copied().fold(f64::INFINITY, f64::min) - 0.5, ys.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 0.5);
        let title = format!("error against cost after {} frames ({}, {}x{})", self.frontier[0].frames, self.device, self.size.0, self.size.1);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d(0f64..x_max.max(1e-3), y_min..y_max)
            .map_err(|e| fail(e.to_string()))?;
        chart.configure_mesh().x_desc("AO pipeline, median (ms)").y_desc("PSNR against the truth, fitted (dB)").draw().map_err(|e| fail(e.to_string()))?;
        let points = self.frontier.iter().map(|f| (f.cost.ao_pipeline_ms, f.against_reference.fitted.psnr_db, format!("{}x{}", f.slices, f.steps)));
        chart
            .draw_series(points.map(|(x, y, label)| {
                EmptyElement::at((x, y)) + Circle::new((0, 0), 4, BLUE.filled()) + Text::new(label, (6, -6), ("sans-serif", 12))
            }))
            .map_err(|e| fail(e.to_string()))?;
        let presets = Preset::ALL.iter().filter_map(|&preset| {
            let p = preset.params();
            self.frontier.iter().find(|f| f.slices == p.slices && f.steps == p.steps).map(|f| (preset, f))
        });
        chart
            .draw_series(presets.map(|(preset, f)| {
                let at = (f.cost.ao_pipeline_ms, f.against_reference.fitted.psnr_db);
                EmptyElement::at(at) + Circle::new((0, 0), 9, RED.stroke_width(2)) + Text::new(preset.name().to_string(), (8, 8), ("sans-serif", 13).into_font().color(&RED))
            }))
            .map_err(|e| fail(e.to_string()))?;
        root.present().map_err(|e| fail(e.to_string()))
    }
}

fn mean_of(frames: &[PathFrame], f: impl Fn(&PathFrame) -> f64) -> f64 {
    frames.iter().map(f).sum::<f64>() / frames.len().max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_path_parts_follow_the_camera_path() {
        // 120 frames: forward 0-59, the turn 60-74, sideways 75-119.
        let parts: Vec<usize> = [0, 59, 60, 74, 75, 119].iter().map(|&k| path_part(k, 120)).collect();
        assert_eq!(parts, [0, 0, 1, 1, 2, 2]);
    }

    #[test]
    fn the_still_poses_lie_in_every_part_of_the_path() {
        let poses = pose_frames(120);
        assert_eq!(poses, [18, 42, 66, 84, 108]);
        let parts: Vec<usize> = poses.iter().map(|&k| path_part(k, 120)).collect();
        assert_eq!(parts, [0, 0, 1, 2, 2]);
        assert_eq!(pose_frames(2), [0, 1]);
    }
}
