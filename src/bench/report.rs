//! Benchmark results: the table on stdout, JSON and CSV for comparing GPUs.

use std::fmt::Write as _;
use std::path::Path;

use super::stats::Stats;
use super::Variant;
use crate::cli::BenchArgs;
use crate::error::{Error, Result};
use crate::renderer::lighting::LIT_SCOPES;
use crate::renderer::BEFORE_AO;
use crate::scene::{Camera, Scene};
use crate::ssao::config::ShaderVariant;
use crate::ssao::stage::ao_stage_scope;
use crate::ssao::{AoParams, Backend, Estimator, Mode, MsaaAo, Normals};
use crate::vk::timer::{ScopeTime, FRAME};
use crate::vk::DeviceChoice;
use crate::vk::Gpu;

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct PassResult {
    pub name: String,
    /// 0: the whole frame; 1: a pass; 2: a layer inside the 16-layer pass.
    pub depth: u32,
    #[serde(flatten)]
    pub stats: Stats,
}

/// What a measurement ran on, beside its mode. (Files of schema 0 lack the samples, the
/// MSAA AO, the estimator and the variant: one sample, the disk, the default.)
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Setup {
    pub width: u32,
    pub height: u32,
    /// MSAA samples per pixel.
    #[serde(default = "one")]
    pub samples: u32,
    /// With MSAA: whether every sample got its own AO.
    #[serde(default)]
    pub msaa_ao: MsaaAo,
    pub radius_m: f32,
    pub backend: Backend,
    #[serde(default)]
    pub estimator: Estimator,
    /// The shader variant (`default` but in an A/B of variants).
    #[serde(default)]
    pub variant: ShaderVariant,
}

fn one() -> u32 {
    1
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct RunResult {
    #[serde(flatten)]
    pub setup: Setup,
    pub mode: Mode,
    /// GPU memory of every image this variant's frame reads or writes.
    pub gpu_memory_bytes: u64,
    /// Bytes of the images a library context made for this variant alone makes (its
    /// mode, backend and estimator, its history; R8 output of the caller's), before the
    /// device's alignment. 0 in files written before it was measured.
    #[serde(default)]
    pub library_memory_bytes: u64,
    pub passes: Vec<PassResult>,
    /// Everything after the linear depth, per frame.
    pub ao_pipeline: Stats,
    /// The AO passes alone: the full-res pass, or the 16 layer passes together.
    pub ao_stage: Stats,
    pub frame: Stats,
    /// Frame mean minus the sum of the passes' means: barriers and gaps between passes.
    pub unattributed_mean_ms: f64,
}

/// What one table holds: size, MSAA samples and radius.
type Group = (u32, u32, u32, f32);

impl RunResult {
    fn group(&self) -> Group {
        let s = &self.setup;
        (s.width, s.height, s.samples, s.radius_m)
    }
}

/// A column's heading: the mode, and with MSAA which samples got their own AO.
fn column_name(mode: Mode, msaa_ao: MsaaAo, samples: u32) -> String {
    if samples > 1 && msaa_ao == MsaaAo::Sample0 {
        format!("{} sample0", mode.name())
    } else {
        mode.name().to_string()
    }
}

fn scope_ms(frame: &[ScopeTime], name: &str) -> f64 {
    frame.iter().filter(|s| s.name == name).map(|s| s.ms).sum()
}

impl RunResult {
    pub fn new(
        (width, height, samples): (u32, u32, u32),
        radius_m: f32,
        Variant { backend, mode, estimator, shader, msaa_ao }: Variant,
        gpu_memory_bytes: u64,
        frames: &[Vec<ScopeTime>],
    ) -> RunResult {
        let mut names: Vec<(String, u32)> = Vec::new();
        for frame in frames {
            for s in frame {
                if !names.iter().any(|(n, _)| *n == s.name) {
                    names.push((s.name.clone(), s.depth));
                }
            }
        }
        let series = |f: &dyn Fn(&[ScopeTime]) -> f64| -> Vec<f64> { frames.iter().map(|fr| f(fr)).collect() };
        let passes: Vec<PassResult> = names
            .iter()
            .map(|(name, depth)| PassResult { name: name.clone(), depth: *depth, stats: Stats::of(&series(&|fr| scope_ms(fr, name))) })
            .collect();
        let frame = Stats::of(&series(&|fr| scope_ms(fr, FRAME)));
        // The lit views' passes are the frame's, not the AO pipeline's.
        let not_ao = || BEFORE_AO.iter().chain(&LIT_SCOPES);
        let ao_pipeline = Stats::of(&series(&|fr| scope_ms(fr, FRAME) - not_ao().map(|n| scope_ms(fr, n)).sum::<f64>()));
        let stage = ao_stage_scope(mode);
        let ao_stage = Stats::of(&series(&|fr| scope_ms(fr, &stage)));
        let attributed: f64 = passes.iter().filter(|p| p.depth == 1).map(|p| p.stats.mean_ms).sum();
        RunResult {
            setup: Setup { width, height, samples, msaa_ao, radius_m, backend, estimator, variant: shader },
            mode,
            gpu_memory_bytes,
            library_memory_bytes: 0,
            passes,
            ao_pipeline,
            ao_stage,
            frame,
            unattributed_mean_ms: frame.mean_ms - attributed,
        }
    }
}

/// Formats one table cell of a run.
type CellFn<'a> = dyn Fn(&RunResult) -> String + 'a;

/// How close a mode's final AO is to the baseline mode's.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct QualityResult {
    pub width: u32,
    pub height: u32,
    #[serde(default = "one")]
    pub samples: u32,
    pub radius_m: f32,
    pub mode: Mode,
    #[serde(default)]
    pub estimator: Estimator,
    pub baseline: Mode,
    /// PSNR (null in JSON where identical), largest and mean absolute difference.
    #[serde(flatten)]
    pub agreement: crate::metrics::Agreement,
}

/// How much faster a mode runs than the baseline mode, on one backend, size and radius.
/// (Files of schema 0 compared the full-resolution mode with the deinterleaved one only.)
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Ratio {
    #[serde(flatten)]
    pub setup: Setup,
    #[serde(default = "full")]
    pub baseline: Mode,
    #[serde(default = "deinterleaved")]
    pub mode: Mode,
    /// baseline / mode, medians of the AO passes alone.
    pub ao_stage: f64,
    /// baseline / mode, medians of everything after the linear depth.
    pub ao_pipeline: f64,
}

fn full() -> Mode {
    Mode::Full
}

fn deinterleaved() -> Mode {
    Mode::Deinterleaved
}

/// The version of the JSON `bench` writes: 1 added it, the estimator and shader variant of
/// each result, the parameters of every estimator and the command line (files without it,
/// from before, read as 0).
pub const SCHEMA: u32 = 1;

/// A benchmark's result file: what `bench --json` writes and `report` reads, one type for
/// both. Fields a file of an older schema lacks take the defaults the older program ran
/// with.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Report {
    #[serde(default)]
    pub schema: u32,
    /// The command line that measured it.
    #[serde(default)]
    pub command: Vec<String>,
    pub device: DeviceChoice,
    #[serde(default)]
    pub timestamp_period_ns: f32,
    pub scene: String,
    #[serde(default)]
    pub triangles: usize,
    pub camera: Camera,
    /// Where the AO passes' normals came from.
    #[serde(default)]
    pub normals: Normals,
    /// Each measured estimator's parameters (the radius is each result's own); schema 0
    /// held one set.
    #[serde(deserialize_with = "one_or_more")]
    pub params: Vec<AoParams>,
    #[serde(default)]
    pub warmup_frames: u32,
    #[serde(default)]
    pub measured_frames: u32,
    #[serde(default)]
    pub git_commit: String,
    /// The mode every other mode's ratios are against.
    #[serde(default = "full")]
    pub baseline: Mode,
    pub results: Vec<RunResult>,
    #[serde(default)]
    pub ratios: Vec<Ratio>,
    #[serde(default)]
    pub quality: Vec<QualityResult>,
    /// What a reader of the numbers should know (the device, counters).
    #[serde(default)]
    pub notes: Vec<String>,
    /// Each pipeline's compiled statistics, with `--pipeline-stats` where the driver
    /// reports them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pipeline_statistics: Option<Vec<crate::vk::stats::PipelineStatistics>>,
}

/// One parameter set (schema 0) or a list of them.
fn one_or_more<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Vec<AoParams>, D::Error> {
    #[derive(serde::Deserialize)]
    #[serde(untagged)]
    enum Params {
        One(AoParams),
        More(Vec<AoParams>),
    }
    Ok(match <Params as serde::Deserialize>::deserialize(d)? {
        Params::One(p) => vec![p],
        Params::More(p) => p,
    })
}

impl Report {
    pub fn new(
        gpu: &Gpu,
        (scene, camera, normals): (&Scene, Camera, Normals),
        params: &[AoParams],
        args: &BenchArgs,
        (results, quality): (Vec<RunResult>, Vec<QualityResult>),
        extra_notes: Vec<String>,
    ) -> Report {
        let mut ratios = Vec::new();
        for base in results.iter().filter(|r| r.mode == args.baseline) {
            let same = |r: &&RunResult| r.setup == base.setup;
            for other in results.iter().filter(same).filter(|r| r.mode != args.baseline) {
                ratios.push(Ratio {
                    setup: base.setup,
                    baseline: base.mode,
                    mode: other.mode,
                    ao_stage: base.ao_stage.median_ms / other.ao_stage.median_ms,
                    ao_pipeline: base.ao_pipeline.median_ms / other.ao_pipeline.median_ms,
                });
            }
        }
        Report {
            schema: SCHEMA,
            command: std::env::args().collect(),
            device: gpu.choice.clone(),
            timestamp_period_ns: gpu.properties.limits.timestamp_period,
            scene: scene.path.display().to_string(),
            triangles: scene.triangle_count(),
            camera,
            normals,
            params: params.to_vec(),
            warmup_frames: args.warmup,
            measured_frames: args.frames,
            git_commit: env!("GIT_COMMIT").to_string(),
            baseline: args.baseline,
            notes: notes(gpu, args, &ratios, extra_notes),
            pipeline_statistics: None,
            results,
            ratios,
            quality,
        }
    }

    pub fn table(&self) -> String {
        let mut out = String::new();
        let d = &self.device;
        let _ = writeln!(out, "device: {} ({}), driver {}, Vulkan {}", d.name, d.device_type, d.driver, d.api_version);
        let _ = writeln!(
            out,
            "scene: {} ({} triangles); {} warm-up + {} measured frames per variant; blur {}; normals from {}; times in ms (median / min / p95)",
            self.scene,
            self.triangles,
            self.warmup_frames,
            self.measured_frames,
            if self.params.first().is_none_or(|p| p.blur) { "on" } else { "off" },
            self.normals.name()
        );
        let mut groups: Vec<Group> = Vec::new();
        for r in &self.results {
            if !groups.contains(&r.group()) {
                groups.push(r.group());
            }
        }
        for group @ (w, h, samples, radius) in groups {
            let here: Vec<&RunResult> = self.results.iter().filter(|r| r.group() == group).collect();
            let mut tables: Vec<(Backend, Estimator, ShaderVariant)> = Vec::new();
            for r in &here {
                let key = (r.setup.backend, r.setup.estimator, r.setup.variant);
                if !tables.contains(&key) {
                    tables.push(key);
                }
            }
            let msaa = if samples > 1 { format!(", {samples}x MSAA") } else { String::new() };
            let several_estimators = self.params.len() > 1;
            let several_variants = here.iter().any(|r| r.setup.variant != ShaderVariant::DEFAULT);
            // One table per backend, estimator and variant: its modes side by side.
            for key @ (backend, estimator, variant) in tables {
                let runs: Vec<&RunResult> =
                    here.iter().copied().filter(|r| (r.setup.backend, r.setup.estimator, r.setup.variant) == key).collect();
                let mut name = if several_estimators { format!(", {} estimator", estimator.name()) } else { String::new() };
                if several_variants {
                    name += &format!(", shaders {}", variant.name());
                }
                let _ = writeln!(out, "\n{w}x{h}{msaa}, radius {radius} m, {}{name}", backend.name());
                write_runs(&mut out, &runs);
                for q in self.ratios.iter().filter(|q| {
                    let s = &q.setup;
                    (s.width, s.height, s.samples, s.radius_m, s.backend, s.estimator, s.variant)
                        == (w, h, samples, radius, backend, estimator, variant)
                }) {
                    let (base, mode) = (q.baseline.name(), column_name(q.mode, q.setup.msaa_ao, samples));
                    let _ = writeln!(out, "{base} / {mode}: AO stage {:.2}x, AO pipeline {:.2}x", q.ao_stage, q.ao_pipeline);
                }
            }
            if several_estimators {
                write_relative(&mut out, &here, "estimator", |r| r.setup.estimator.name().to_string());
            }
            if several_variants {
                write_relative(&mut out, &here, "shaders", |r| r.setup.variant.name());
            }
            for q in self.quality.iter().filter(|q| (q.width, q.height, q.samples, q.radius_m) == (w, h, samples, radius)) {
                let g = &q.agreement;
                let estimator = if self.params.len() > 1 { format!(" ({})", q.estimator.name()) } else { String::new() };
                let _ = writeln!(
                    out,
                    "quality{estimator}, {} against {}: PSNR {:.1} dB, max difference {:.4}, mean {:.5}",
                    q.mode.name(),
                    q.baseline.name(),
                    g.psnr_db,
                    g.max_diff,
                    g.mean_diff
                );
            }
        }
        out
    }

    pub fn print_table(&self) {
        print!("{}", self.table());
        if let Some(statistics) = &self.pipeline_statistics {
            println!("\npipeline statistics ({}), per shader and compiled stage:", self.device.driver);
            for p in statistics {
                for e in &p.executables {
                    let stats: Vec<String> = e.statistics.iter().map(|(name, value)| format!("{name} {value}")).collect();
                    println!("  {:<34} {:<10} subgroup {:>2}: {}", p.shader, e.name, e.subgroup_size, stats.join(", "));
                }
            }
        }
        for note in &self.notes {
            println!("\n{note}");
        }
    }

    /// Reads a result file, refusing (with the file named) what is not JSON, JSON of
    /// another shape, or a schema newer than this build reads.
    pub fn read(path: &Path) -> Result<Report> {
        let bad = |message: String| Error::Usage(format!("{}: {message}", path.display()));
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io { context: format!("cannot read {}", path.display()), source: e })?;
        let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(format!("not JSON ({e})")))?;
        if !value.get("results").is_some_and(|r| r.is_array()) || value.get("device").is_none() {
            return Err(bad("not a deinterleaved-ssao bench result (it has no \"device\" and \"results\"; `bench --json` writes them)".into()));
        }
        let schema = value.get("schema").and_then(serde_json::Value::as_u64).unwrap_or(0);
        if schema > u64::from(SCHEMA) {
            return Err(bad(format!("written with schema {schema}, newer than this build's {SCHEMA}: update deinterleaved-ssao")));
        }
        serde_json::from_value(value).map_err(|e| bad(format!("not a deinterleaved-ssao bench result of a schema this build reads ({e})")))
    }

    pub fn write_json(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| Error::Io { context: format!("cannot write {}", path.display()), source: e.into() })?;
        write(path, text + "\n")
    }

    pub fn write_csv(&self, path: &Path) -> Result<()> {
        let mut out = String::from(
            "device,driver,scene,width,height,msaa,msaa_ao,radius_m,backend,estimator,mode,pass,depth,median_ms,min_ms,p95_ms,mean_ms,samples\n",
        );
        for r in &self.results {
            let summary = [("ao stage", 1, r.ao_stage), ("ao pipeline", 1, r.ao_pipeline)];
            let rows = r.passes.iter().map(|p| (p.name.as_str(), p.depth, p.stats)).chain(summary);
            for (name, depth, s) in rows {
                let _ = writeln!(
                    out,
                    "{:?},{:?},{:?},{},{},{},{},{},{},{},{},{:?},{},{:.6},{:.6},{:.6},{:.6},{}",
                    self.device.name,
                    self.device.driver,
                    self.scene,
                    r.setup.width,
                    r.setup.height,
                    r.setup.samples,
                    r.setup.msaa_ao.name(),
                    r.setup.radius_m,
                    r.setup.backend.name(),
                    r.setup.estimator.name(),
                    r.mode.name(),
                    name,
                    depth,
                    s.median_ms,
                    s.min_ms,
                    s.p95_ms,
                    s.mean_ms,
                    s.samples
                );
            }
        }
        write(path, out)
    }
}

fn write(path: &Path, text: String) -> Result<()> {
    crate::output::write(path, text.as_bytes())
}

/// What each value of one dimension of the runs (`of`: the estimator, the shader
/// variant) costs against the first value measured, everything else alike: its AO stage
/// and pipeline medians over the first's.
fn write_relative(out: &mut String, runs: &[&RunResult], what: &str, of: impl Fn(&RunResult) -> String) {
    let Some(first) = runs.first().map(|r| of(r)) else { return };
    // Alike but for `of`: the setup and mode with the dimension blanked.
    let rest = |r: &RunResult| (r.setup.backend, r.mode, r.setup.msaa_ao, r.setup.estimator, r.setup.variant);
    for r in runs.iter().filter(|r| of(r) != first) {
        let alike = |b: &&&RunResult| {
            let (x, y) = (rest(b), rest(r));
            of(b) == first && (x.0, x.1, x.2) == (y.0, y.1, y.2) && (what == "estimator" || x.3 == y.3) && (what == "shaders" || x.4 == y.4)
        };
        if let Some(base) = runs.iter().find(alike) {
            let _ = writeln!(
                out,
                "{what} {} / {first}, {} {}: AO stage {:.2}x, AO pipeline {:.2}x",
                of(r),
                r.setup.backend.name(),
                column_name(r.mode, r.setup.msaa_ao, r.setup.samples),
                r.ao_stage.median_ms / base.ao_stage.median_ms,
                r.ao_pipeline.median_ms / base.ao_pipeline.median_ms
            );
        }
    }
}

/// The per-pass table of `runs` (one column each), then its summary rows.
fn write_runs(out: &mut String, runs: &[&RunResult]) {
    let mut header = format!("{:<24}", "pass");
    for r in runs {
        let _ = write!(header, " | {:^26}", column_name(r.mode, r.setup.msaa_ao, r.setup.samples));
    }
    let _ = writeln!(out, "{header}");
    let cell = |s: Option<&Stats>| match s {
        Some(s) => format!("{:>8.3} {:>8.3} {:>8.3}", s.median_ms, s.min_ms, s.p95_ms),
        None => format!("{:>26}", "-"),
    };
    let mut names: Vec<(String, u32)> = Vec::new();
    for r in runs {
        let mut at = 0;
        for p in &r.passes {
            match names.iter().position(|(n, _)| *n == p.name) {
                Some(i) => at = i + 1,
                None => {
                    names.insert(at, (p.name.clone(), p.depth));
                    at += 1;
                }
            }
        }
    }
    for (name, depth) in names.iter().filter(|(n, _)| n != FRAME) {
        let mut line = format!("{:<24}", format!("{}{}", "  ".repeat(depth.saturating_sub(1) as usize), name));
        for r in runs {
            let _ = write!(line, " | {}", cell(r.passes.iter().find(|p| p.name == *name).map(|p| &p.stats)));
        }
        let _ = writeln!(out, "{line}");
    }
    let summary: [(&str, &CellFn<'_>); 6] = [
        ("AO stage", &|r| cell(Some(&r.ao_stage))),
        ("AO pipeline (after z)", &|r| cell(Some(&r.ao_pipeline))),
        ("frame", &|r| cell(Some(&r.frame))),
        ("unattributed (mean)", &|r| format!("{:>8.3}{:>18}", r.unattributed_mean_ms, "")),
        ("GPU memory (MiB)", &|r| format!("{:>8.1}{:>18}", r.gpu_memory_bytes as f64 / 1048576.0, "")),
        ("library context (MiB)", &|r| format!("{:>8.1}{:>18}", r.library_memory_bytes as f64 / 1048576.0, "")),
    ];
    for (label, f) in summary {
        let mut line = format!("{label:<24}");
        for r in runs {
            let _ = write!(line, " | {}", f(r));
        }
        let _ = writeln!(out, "{line}");
    }
}

/// What the numbers mean on this device, for a reader who did not choose it.
fn notes(gpu: &Gpu, args: &BenchArgs, ratios: &[Ratio], extra: Vec<String>) -> Vec<String> {
    let mut notes = Vec::new();
    if !args.modes.contains(&args.baseline) {
        notes.push(format!("No speed-ups: the baseline mode {} was not among the measured modes.", args.baseline.name()));
    }
    if gpu.properties.device_type == ash::vk::PhysicalDeviceType::CPU {
        let best = ratios.iter().map(|r| r.ao_stage).fold(0.0f64, f64::max);
        notes.push(format!(
            "This device is a CPU ({}): Vulkan runs on the processor, whose caches stand in for a GPU's texture cache. \
             Deinterleaving helps where the samples of neighbouring pixels miss those caches; at small sizes the whole \
             depth image fits in them, so there is little to gain (best AO-stage speed-up here {best:.2}x), and the gain grows \
             with resolution and radius. These ratios do not predict a GPU's: docs/benchmarks.md has an H100's (the paper's \
             pair, 1.47x to 2.88x), docs/strategies.md every strategy on this CPU.",
            gpu.choice.name
        ));
    }
    notes.extend(extra);
    notes
}
