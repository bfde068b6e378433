//! `quality --tune`: an estimator's free parameters fitted to ray-traced references, as
//! XeGTAO's auto-tune fits its own: over a fixed set of training views (the project's own
//! colonnade, cloister and street and the shared Sibenik, Cornell box and FlightHelmet
//! scenes, several cameras each), rendered as a preset is used (`frames` frames of a still
//! camera, the jitter sequence and the history), searched by Nelder-Mead within the
//! parameters' ranges for the least of an objective: the mean squared error, or a robust
//! one that weighs each view's loss against the unfitted configuration (XeGTAO's falloff,
//! the radius as given). The views held out of the fit (the frozen market hall among them)
//! are reported beside them, unfitted, untuned and tuned.

use std::path::PathBuf;
use std::sync::Arc;

use glam::Vec3;

use super::still_frames;
use super::metrics::{self, Comparison};
use crate::cli::{Metric, Objective};
use crate::error::{Error, Result};
use crate::renderer::Renderer;
use crate::scene::{self, Camera};
use crate::ssao::params::{Kind, Parameter, Value, PARAMETERS};
use crate::ssao::{AoDesc, AoParams, Backend, Estimator, Mode};
use crate::truth::{self, TruthParams};
use crate::vk::Gpu;

/// Where a view's scene lives.
#[derive(Clone, Copy, Debug)]
pub enum Source {
    /// This project's `scenes/`.
    Project(&'static str),
    /// The shared third-party scenes (`--shared`).
    Shared(&'static str),
}

/// One view of the training (or held-out) set.
#[derive(Clone, Copy, Debug)]
pub struct View {
    pub name: &'static str,
    pub scene: Source,
    /// Camera eye and target; None: the scene's own camera.
    pub camera: Option<(Vec3, Vec3, f32)>,
    pub radius_m: f32,
    pub units_per_metre: f32,
    /// Left out of the fit, to show what it does to a view it never saw.
    pub held_out: bool,
}

const fn view(name: &'static str, scene: Source, camera: Option<(Vec3, Vec3, f32)>, radius_m: f32, units_per_metre: f32) -> View {
    View { name, scene, camera, radius_m, units_per_metre, held_out: false }
}

const fn look(eye: [f32; 3], target: [f32; 3], fov: f32) -> Option<(Vec3, Vec3, f32)> {
    Some((Vec3::from_array(eye), Vec3::from_array(target), fov))
}

const SIBENIK: Source = Source::Shared("sibenik/sibenik.gltf");
const HELMET: Source = Source::Shared("flight_helmet/FlightHelmet.gltf");
const CORNELL: Source = Source::Shared("cornell_box/CornellBox.glb");
const COLONNADE: Source = Source::Project("colonnade.gltf");
const CLOISTER: Source = Source::Project("cloister.gltf");
const STREET: Source = Source::Project("street.gltf");
/// Frozen and never fitted: `scene::generate::SCENES` marks it, the tests pin its files.
const MARKET_HALL: Source = Source::Project("market-hall.gltf");

/// The training views, then the held-out ones: the paper's view of Sibenik (the OGRE
/// sample's camera, where the goals are measured), another of the colonnade, and two of
/// the frozen market hall (centimetres, as the cloister), a scene no fit has seen.
pub const VIEWS: [View; 17] = [
    view("colonnade", COLONNADE, None, 2.0, 1.0),
    view("colonnade, low", COLONNADE, look([-12.0, 3.0, 8.0], [0.0, 1.0, -2.0], 50.0), 1.0, 1.0),
    view("cloister, walk", CLOISTER, None, 2.0, 100.0),
    view("cloister, garth", CLOISTER, look([-500.0, 170.0, -450.0], [300.0, 300.0, 700.0], 55.0), 2.0, 100.0),
    view("street", STREET, None, 2.0, 1.0),
    view("street, pavement", STREET, look([-5.5, 1.6, 0.0], [-7.5, 4.0, 14.0], 55.0), 1.0, 1.0),
    view("sibenik, vault", SIBENIK, look([10.0, 2.0, -6.0], [0.0, 12.0, 4.0], 60.0), 2.0, 1.0),
    view("sibenik, nave", SIBENIK, look([5.0, 4.0, 7.0], [5.0, 4.0, -10.0], 60.0), 1.0, 1.0),
    view("sibenik, from above", SIBENIK, look([0.0, 14.0, 0.0], [15.0, 0.0, 0.0], 60.0), 2.0, 1.0),
    view("sibenik, columns", SIBENIK, look([18.0, 3.0, 5.0], [-5.0, 6.0, -6.0], 40.0), 1.0, 1.0),
    view("cornell box", CORNELL, look([-278.0, 273.0, 800.0], [-278.0, 273.0, -280.0], 40.0), 0.1, 1000.0),
    view("flight helmet", HELMET, look([0.0, 0.4, 0.9], [0.0, 0.35, 0.0], 45.0), 0.1, 1.0),
    view("flight helmet, side", HELMET, look([0.7, 0.5, 0.4], [0.0, 0.35, 0.0], 45.0), 0.05, 1.0),
    View { held_out: true, ..view("sibenik, OGRE camera", SIBENIK, look([27.0, 9.0, -2.0], [-6.0, 2.0, 1.0], 45.0), 2.0, 1.0) },
    View { held_out: true, ..view("colonnade, far end", COLONNADE, look([20.0, 1.5, 4.0], [-10.0, 3.0, -2.0], 40.0), 2.0, 1.0) },
    View { held_out: true, ..view("market hall, nave", MARKET_HALL, None, 2.0, 100.0) },
    View { held_out: true, ..view("market hall, aisle", MARKET_HALL, look([-800.0, 160.0, 1250.0], [800.0, 300.0, 600.0], 55.0), 2.0, 100.0) },
];

/// The configuration a fit has to beat: XeGTAO's falloff (0.615 of the radius) and the
/// radius as given, the rest of `start` as it is; the disk's preset is its sample's own.
pub fn unfitted(start: &AoParams) -> AoParams {
    match start.estimator {
        Estimator::Disk => start.clone(),
        Estimator::Gtao | Estimator::Bitmask => AoParams { falloff_range: 0.615, radius_multiplier: 1.0, ..start.clone() },
    }
}

/// What a tuning run is given.
pub struct TuneRequest {
    pub estimator: Estimator,
    /// The size every view is rendered and traced at.
    pub size: (u32, u32),
    pub spp: u32,
    /// Where `Source::Shared` scenes are.
    pub shared: PathBuf,
    /// The mode and backend the fit renders (the estimator's preset serves every mode).
    pub mode: Mode,
    pub backend: Backend,
    /// Frames of a still camera each view is rendered for; its error is read after the last.
    pub frames: u32,
    pub objective: Objective,
    pub metric: Metric,
    /// The configuration every view is measured against (`unfitted`), the zero of the
    /// robust objectives.
    pub unfitted: AoParams,
    /// The flags of the parameters fitted (empty: every one the table lets the tuner move).
    pub parameters: Vec<String>,
    /// Objective evaluations at most (per fit).
    pub evaluations: usize,
    /// Also fit once per scene without its views, each scene measured with the fit that
    /// never saw it.
    pub leave_one_scene_out: bool,
    /// The error is multiplied by 1 + this x the squared distance from `start` in the unit
    /// cube of the free parameters' ranges (0: a free fit).
    pub penalty: f64,
}

/// A scene's training views measured with the fit on every scene and with the fit on all
/// the others (leave one scene out).
#[derive(Clone, Debug, serde::Serialize)]
pub struct LeftOut {
    pub scene: String,
    pub views: usize,
    /// The parameters fitted without the scene's views.
    pub params: AoParams,
    /// Its views' pooled fitted PSNR (their mean squared error after each view's gain and
    /// offset): with the whole fit, with the fit that left it out.
    pub in_fit_db: f64,
    pub left_out_db: f64,
}

/// One view's error against its reference: the unfitted configuration's, and before and
/// after the fit.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ViewResult {
    pub name: String,
    pub held_out: bool,
    pub unfitted: Comparison,
    pub untuned: Comparison,
    pub tuned: Comparison,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct TuneReport {
    pub estimator: Estimator,
    pub size: (u32, u32),
    pub spp: u32,
    pub mode: Mode,
    pub backend: Backend,
    pub frames: u32,
    pub objective: Objective,
    pub metric: Metric,
    /// The parameters fitted (empty: all the tuner may move).
    pub parameters: Vec<String>,
    pub unfitted: AoParams,
    pub untuned: AoParams,
    pub tuned: AoParams,
    pub evaluations: usize,
    pub penalty: f64,
    pub views: Vec<ViewResult>,
    /// With `leave_one_scene_out`: each training scene apart.
    pub left_out: Vec<LeftOut>,
}

/// A free parameter: a row of the parameter table with the range the tuner searches.
struct Free {
    parameter: &'static Parameter,
    range: (f32, f32),
}

impl Free {
    fn name(&self) -> &'static str {
        self.parameter.field
    }

    fn get(&self, p: &AoParams) -> f32 {
        (self.parameter.get)(p).number()
    }

    /// Sets it to `x` (a count to the nearest whole number).
    fn set(&self, p: &mut AoParams, x: f32) {
        let value = match self.parameter.kind {
            Kind::Count { .. } => Value::Count(x.round().max(0.0) as u32),
            Kind::Switch => Value::Switch(x >= 0.5),
            Kind::Number { .. } => Value::Number(x),
        };
        (self.parameter.set)(p, value);
    }
}

/// The parameters the table lets the tuner move for `estimator`, in the table's order;
/// those whose flag `only` names where it names any.
fn free_parameters(estimator: Estimator, only: &[String]) -> Vec<Free> {
    PARAMETERS
        .iter()
        .filter(|p| p.used_by(estimator) && (only.is_empty() || only.iter().any(|o| o == p.flag)))
        .filter_map(|parameter| parameter.tune.map(|range| Free { parameter, range }))
        .collect()
}

/// Refuses a name in `only` that is no parameter the tuner may move for `estimator`.
pub fn check_free(estimator: Estimator, only: &[String]) -> Result<()> {
    let free = free_parameters(estimator, &[]);
    match only.iter().find(|o| !free.iter().any(|f| f.parameter.flag == o.as_str())) {
        Some(bad) => Err(Error::Usage(format!(
            "--tune-parameters {bad}: {} tunes {}",
            estimator.name(),
            free.iter().map(|f| f.parameter.flag).collect::<Vec<_>>().join(", ")
        ))),
        None => Ok(()),
    }
}

/// A view ready to render: its renderer, camera, reference and covered pixels, and how
/// the unfitted configuration compares there.
struct Loaded {
    view: View,
    renderer: Renderer,
    camera: Camera,
    reference: Vec<f32>,
    covered: Vec<bool>,
    unfitted: Comparison,
}

fn load(gpu: &Arc<Gpu>, view: &View, request: &TuneRequest, base: &AoDesc) -> Result<Loaded> {
    let path = match view.scene {
        Source::Project(name) => scene::default_scene_path().with_file_name(name),
        Source::Shared(relative) => request.shared.join(relative),
    };
    if !path.exists() {
        return Err(Error::Usage(format!(
            "quality --tune needs {} for its view {:?} (the shared scenes: --shared DIR)",
            path.display(),
            view.name
        )));
    }
    let scene = scene::load(&path)?;
    let camera = match view.camera {
        Some((eye, target, fov)) => Camera::look_at(eye, target, fov, scene.radius()),
        None => scene.default_camera(),
    };
    let (width, height) = request.size;
    let truth_params = TruthParams { width, height, radius: view.radius_m * view.units_per_metre, spp: request.spp };
    let truth = truth::cached(&scene, &camera, &truth_params)?;
    let covered: Vec<bool> = (0..truth.ao.len()).map(|i| truth.covered(i)).collect();
    let renderer = Renderer::new(gpu, &scene, &AoDesc { width, height, history: true, ..*base })?;
    let unfitted = compare_view(view, (&renderer, &camera), (&truth.ao, &covered), &request.unfitted, request)?;
    Ok(Loaded { view: *view, renderer, camera, reference: truth.ao, covered, unfitted })
}

/// `params`' error at `view`, rendered as `request` asks, against its reference.
fn compare_view(
    view: &View,
    (renderer, camera): (&Renderer, &Camera),
    (reference, covered): (&[f32], &[bool]),
    params: &AoParams,
    request: &TuneRequest,
) -> Result<Comparison> {
    let p = AoParams { radius: view.radius_m, units_per_metre: view.units_per_metre, ..params.clone() };
    let ao = still_frames(renderer, camera, (request.mode, request.backend), &p, &[request.frames])?;
    let ao = ao.first().ok_or_else(|| Error::Internal("a still camera gave no frame".into()))?;
    Ok(metrics::compare(ao, reference, covered, request.size))
}

impl Loaded {
    fn compare(&self, params: &AoParams, request: &TuneRequest) -> Result<Comparison> {
        compare_view(&self.view, (&self.renderer, &self.camera), (&self.reference, &self.covered), params, request)
    }
}

/// A comparison's PSNR by `metric`.
fn db(metric: Metric, c: &Comparison) -> f64 {
    match metric {
        Metric::Raw => c.raw.psnr_db,
        Metric::Fitted => c.fitted.psnr_db,
    }
}

fn mean_squared(db: f64) -> f64 {
    10f64.powf(-db / 10.0)
}

/// `request.objective` over `views` with `params` (less is better).
fn objective(views: &[&Loaded], params: &AoParams, request: &TuneRequest) -> Result<f64> {
    let mut dbs = Vec::with_capacity(views.len());
    for v in views {
        dbs.push(db(request.metric, &v.compare(params, request)?));
    }
    let unfitted: Vec<f64> = views.iter().map(|v| db(request.metric, &v.unfitted)).collect();
    Ok(aggregate(request.objective, &dbs, &unfitted))
}

/// `objective` of views whose PSNR is `dbs`, the unfitted configuration's `unfitted`.
fn aggregate(objective: Objective, dbs: &[f64], unfitted: &[f64]) -> f64 {
    let losses: Vec<f64> = unfitted.iter().zip(dbs).map(|(u, db)| u - db).collect();
    let n = dbs.len().max(1) as f64;
    let mean_loss = losses.iter().sum::<f64>() / n;
    match objective {
        Objective::Mean => dbs.iter().map(|&db| mean_squared(db)).sum::<f64>() / n,
        Objective::Worst => losses.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Objective::MeanSpread => mean_loss + (losses.iter().map(|l| (l - mean_loss).powi(2)).sum::<f64>() / n).sqrt(),
    }
}

/// The PSNR of `views` together by `request.metric` (their mean squared error).
fn pooled_db(views: &[&Loaded], params: &AoParams, request: &TuneRequest) -> Result<f64> {
    let mut sum = 0.0;
    for v in views {
        sum += mean_squared(db(request.metric, &v.compare(params, request)?));
    }
    Ok(-10.0 * (sum / views.len().max(1) as f64).log10())
}

/// The scene a view is of.
fn scene_name(view: &View) -> &'static str {
    match view.scene {
        Source::Project(name) | Source::Shared(name) => name,
    }
}

/// Fits `request.estimator`'s free parameters, starting from `start`, and reports every
/// view before and after (and, where asked, each scene left out of a fit of its own).
pub fn tune(gpu: &Arc<Gpu>, request: &TuneRequest, start: &AoParams, base: &AoDesc) -> Result<TuneReport> {
    let views = VIEWS.iter().map(|v| load(gpu, v, request, base)).collect::<Result<Vec<_>>>()?;
    let training: Vec<&Loaded> = views.iter().filter(|v| !v.view.held_out).collect();
    let (tuned, evaluations) = fit(&training, request, start, (0.15, request.evaluations))?;
    let mut results = Vec::new();
    for v in &views {
        results.push(ViewResult {
            name: v.view.name.to_string(),
            held_out: v.view.held_out,
            unfitted: v.unfitted,
            untuned: v.compare(start, request)?,
            tuned: v.compare(&tuned, request)?,
        });
    }
    let mut left_out = Vec::new();
    if request.leave_one_scene_out {
        let mut scenes: Vec<&str> = training.iter().map(|v| scene_name(&v.view)).collect();
        scenes.dedup();
        for scene in scenes {
            let (theirs, others): (Vec<&Loaded>, Vec<&Loaded>) = training.iter().partition(|v| scene_name(&v.view) == scene);
            log::info!("tune {}: fitting without {scene}", request.estimator.name());
            // From the whole fit, a smaller simplex and a third of the budget: how far the
            // optimum moves without the scene, not a search of the whole range again.
            let (params, _) = fit(&others, request, &tuned, (0.08, request.evaluations / 3))?;
            let db = |p: &AoParams| pooled_db(&theirs, p, request);
            left_out.push(LeftOut { scene: scene.to_string(), views: theirs.len(), in_fit_db: db(&tuned)?, left_out_db: db(&params)?, params });
        }
    }
    Ok(TuneReport {
        estimator: request.estimator,
        size: request.size,
        spp: request.spp,
        mode: request.mode,
        backend: request.backend,
        frames: request.frames,
        objective: request.objective,
        metric: request.metric,
        parameters: request.parameters.clone(),
        unfitted: request.unfitted.clone(),
        untuned: start.clone(),
        tuned,
        evaluations,
        penalty: request.penalty,
        views: results,
        left_out,
    })
}

/// The free parameters fitted to `views` from `start` (a first simplex of side `step`, at
/// most `budget` evaluations), and the evaluations it took.
fn fit(views: &[&Loaded], request: &TuneRequest, start: &AoParams, (step, budget): (f64, usize)) -> Result<(AoParams, usize)> {
    let free = free_parameters(request.estimator, &request.parameters);
    // The search runs in the unit cube, each axis one parameter's range.
    let to_params = |x: &[f64]| {
        let mut p = start.clone();
        for (f, &t) in free.iter().zip(x) {
            f.set(&mut p, f.range.0 + (f.range.1 - f.range.0) * t.clamp(0.0, 1.0) as f32);
        }
        p
    };
    let origin: Vec<f64> = free.iter().map(|f| f64::from((f.get(start) - f.range.0) / (f.range.1 - f.range.0)).clamp(0.0, 1.0)).collect();
    let mut evaluations = 0;
    let mut f = |x: &[f64]| -> Result<f64> {
        evaluations += 1;
        let params = to_params(x);
        let moved: f64 = x.iter().zip(&origin).map(|(x, o)| (x.clamp(0.0, 1.0) - o).powi(2)).sum();
        let raw = objective(views, &params, request)?;
        // The losses may be negative (a fit better than the unfitted everywhere): the
        // penalty then adds, as it multiplies a positive error.
        let value = raw + raw.abs() * request.penalty * moved;
        let at: Vec<String> = free.iter().map(|f| format!("{} {:.4}", f.name(), f.get(&params))).collect();
        log::info!("tune {}: objective {value:.6} at {}", request.estimator.name(), at.join(", "));
        Ok(value)
    };
    let best = nelder_mead(&mut f, &origin, step, budget)?;
    Ok((to_params(&best), evaluations))
}

/// Nelder-Mead from `start` with a simplex of side `step`, at most `budget` evaluations.
fn nelder_mead(f: &mut impl FnMut(&[f64]) -> Result<f64>, start: &[f64], step: f64, budget: usize) -> Result<Vec<f64>> {
    let n = start.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::new();
    simplex.push((start.to_vec(), f(start)?));
    for i in 0..n {
        let mut x = start.to_vec();
        // Step inward where the start sits at the top of its range.
        x[i] += if x[i] + step <= 1.0 { step } else { -step };
        let value = f(&x)?;
        simplex.push((x, value));
    }
    let mut used = n + 1;
    while used < budget {
        simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
        let spread = simplex[n].1 - simplex[0].1;
        if spread.abs() <= 1e-7 * simplex[0].1.abs().max(1e-12) {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|d| simplex[..n].iter().map(|(x, _)| x[d]).sum::<f64>() / n as f64).collect();
        let toward = |t: f64| -> Vec<f64> { centroid.iter().zip(&simplex[n].0).map(|(c, w)| c + t * (c - w)).collect() };
        let reflected = toward(1.0);
        let fr = f(&reflected)?;
        used += 1;
        if fr < simplex[0].1 {
            let expanded = toward(2.0);
            let fe = f(&expanded)?;
            used += 1;
            simplex[n] = if fe < fr { (expanded, fe) } else { (reflected, fr) };
        } else if fr < simplex[n - 1].1 {
            simplex[n] = (reflected, fr);
        } else {
            let contracted = toward(if fr < simplex[n].1 { 0.5 } else { -0.5 });
            let fc = f(&contracted)?;
            used += 1;
            if fc < simplex[n].1.min(fr) {
                simplex[n] = (contracted, fc);
            } else {
                // Shrink toward the best.
                let best = simplex[0].0.clone();
                for entry in simplex.iter_mut().skip(1) {
                    let x: Vec<f64> = best.iter().zip(&entry.0).map(|(b, x)| b + 0.5 * (x - b)).collect();
                    let value = f(&x)?;
                    used += 1;
                    *entry = (x, value);
                }
            }
        }
    }
    simplex.sort_by(|a, b| a.1.total_cmp(&b.1));
    Ok(simplex.swap_remove(0).0)
}

impl TuneReport {
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let (w, h) = self.size;
        let _ = writeln!(
            out,
            "{} fitted on {} {} at {w}x{h}, {} frames, {} rays per pixel, objective {:?} of the {} error, {} evaluations; PSNR raw / fitted, correlation",
            self.estimator.name(),
            self.mode.name(),
            self.backend.name(),
            self.frames,
            self.spp,
            self.objective,
            self.metric.name(),
            self.evaluations
        );
        let free = free_parameters(self.estimator, &self.parameters);
        let p = |a: &AoParams| free.iter().map(|f| format!("{} {:.3}", f.name().replace('_', " "), f.get(a))).collect::<Vec<_>>().join(", ");
        let _ = writeln!(out, "unfitted: {}\nuntuned:  {}\ntuned:    {}\n", p(&self.unfitted), p(&self.untuned), p(&self.tuned));
        let _ = writeln!(out, "{:<24} {:<9} | {:>26} | {:>26} | {:>26} | tuned - unfitted", "view", "", "unfitted", "untuned", "tuned");
        for v in &self.views {
            let c = |c: &Comparison| format!("{:>6.2} / {:>6.2} dB  r {:.3}", c.raw.psnr_db, c.fitted.psnr_db, c.correlation);
            let role = if v.held_out { "held out" } else { "training" };
            let gain = db(self.metric, &v.tuned) - db(self.metric, &v.unfitted);
            let _ = writeln!(out, "{:<24} {:<9} | {} | {} | {} | {gain:>+6.2} dB", v.name, role, c(&v.unfitted), c(&v.untuned), c(&v.tuned));
        }
        for (label, held_out) in [("training", false), ("held out", true)] {
            let gains: Vec<f64> =
                self.views.iter().filter(|v| v.held_out == held_out).map(|v| db(self.metric, &v.tuned) - db(self.metric, &v.unfitted)).collect();
            if let Some(worst) = gains.iter().copied().reduce(f64::min) {
                let mean = gains.iter().sum::<f64>() / gains.len() as f64;
                let _ = writeln!(out, "{label}: tuned against unfitted, {} PSNR: mean {mean:+.2} dB, worst view {worst:+.2} dB", self.metric.name());
            }
        }
        if !self.left_out.is_empty() {
            let _ = writeln!(out, "\nleave one scene out (its training views' pooled {} PSNR):", self.metric.name());
            let _ = writeln!(out, "{:<32} {:>5} | {:>8} | {:>8} | {:>6} | fitted without it", "scene", "views", "in fit", "left out", "cost");
            for l in &self.left_out {
                let _ = writeln!(
                    out,
                    "{:<32} {:>5} | {:>6.2}dB | {:>6.2}dB | {:>+6.2} | {}",
                    l.scene,
                    l.views,
                    l.in_fit_db,
                    l.left_out_db,
                    l.left_out_db - l.in_fit_db,
                    p(&l.params)
                );
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::{aggregate, Objective};

    #[test]
    fn the_objectives_weigh_each_views_loss_against_the_unfitted() {
        let unfitted = [20.0, 30.0, 25.0];
        // Losses 1, -2 and 0.5 dB against the unfitted configuration.
        let dbs = [19.0, 32.0, 24.5];
        assert!((aggregate(Objective::Worst, &dbs, &unfitted) - 1.0).abs() < 1e-12);
        let (mean, spread) = (-0.5 / 3.0, ((1.0f64 + 0.5 / 3.0).powi(2) + (-2.0f64 + 0.5 / 3.0).powi(2) + (0.5f64 + 0.5 / 3.0).powi(2)) / 3.0);
        assert!((aggregate(Objective::MeanSpread, &dbs, &unfitted) - (mean + spread.sqrt())).abs() < 1e-12);
        let mean_squared = (10f64.powf(-1.9) + 10f64.powf(-3.2) + 10f64.powf(-2.45)) / 3.0;
        assert!((aggregate(Objective::Mean, &dbs, &unfitted) - mean_squared).abs() < 1e-15);
        // The unfitted configuration itself is the worst objective's zero.
        assert_eq!(aggregate(Objective::Worst, &unfitted, &unfitted), 0.0);
    }

    #[test]
    fn nelder_mead_finds_a_bowls_bottom() {
        let mut f = |x: &[f64]| -> crate::error::Result<f64> { Ok((x[0] - 0.3).powi(2) + 2.0 * (x[1] - 0.7).powi(2)) };
        let best = super::nelder_mead(&mut f, &[0.5, 0.5], 0.15, 400).expect("no error");
        assert!((best[0] - 0.3).abs() < 1e-3 && (best[1] - 0.7).abs() < 1e-3, "{best:?}");
    }
}
