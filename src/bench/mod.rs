//! The headless benchmark: every requested mode and backend in one run, alternating frame
//! by frame so that clock and thermal drift hit them alike; per-pass GPU times from
//! timestamp queries, read from each frame-in-flight's pool only after its fence, so the
//! queue never waits.

pub mod compiled;
pub mod page;
pub mod plot;
pub mod report;
pub mod stats;

use std::collections::BTreeMap;
use std::sync::Arc;

use ash::vk;

use crate::cli::BenchArgs;
use crate::error::Result;
use crate::renderer::{Frame, LitView, Renderer, View};
use crate::scene::{Camera, Scene};
use crate::ssao::config::ShaderVariant;
use crate::ssao::{AoDesc, AoParams, Backend, Estimator, Mode, MsaaAo};
use crate::vk::commands::FrameSlot;
use crate::vk::timer::{GpuTimer, ScopeTime};
use crate::vk::Gpu;
use report::{QualityResult, Report, RunResult};

const FRAMES_IN_FLIGHT: usize = 2;
const TIMESTAMPS_PER_FRAME: u32 = 128;

/// What is measured: a backend, a mode, an estimator, the shader variant, and (with MSAA)
/// which samples get their own AO.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Variant {
    pub backend: Backend,
    pub mode: Mode,
    pub estimator: Estimator,
    pub shader: ShaderVariant,
    pub msaa_ao: MsaaAo,
}

impl Variant {
    /// `mode` on `backend` with the disk estimator, the default shaders, every sample's
    /// own AO.
    pub fn new(backend: Backend, mode: Mode) -> Variant {
        Variant { backend, mode, estimator: Estimator::Disk, shader: ShaderVariant::DEFAULT, msaa_ao: MsaaAo::PerSample }
    }
}

/// Every measured frame's scope times, and the GPU memory its images take, per variant.
type Samples = BTreeMap<Variant, (Vec<Vec<ScopeTime>>, u64)>;

pub fn run(gpu: &Arc<Gpu>, scene: &Scene, camera: Camera, args: &BenchArgs, base: &AoDesc) -> Result<()> {
    let estimators = args.ao.validated(&args.estimators)?;
    let radii = args.radii.clone().unwrap_or_else(|| estimators.iter().map(|p| p.radius).take(1).collect());
    for &radius in &radii {
        for params in &estimators {
            AoParams { radius, ..params.clone() }.validate()?;
        }
    }
    for &(w, h) in &args.sizes {
        crate::ssao::targets::check_size(gpu, w, h)?;
    }
    // A run can take minutes: refuse an output that could not be written before it starts.
    for path in [&args.json, &args.csv, &args.plot].into_iter().flatten() {
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        if !dir.is_dir() {
            return Err(crate::Error::Usage(format!("cannot write {}: {} is not a directory", path.display(), dir.display())));
        }
    }
    // With one sample there is one way to run the AO.
    let variants_of = |samples: u32| -> Vec<Variant> {
        let msaa_ao: &[MsaaAo] = if samples > 1 { &args.msaa_ao } else { &[MsaaAo::PerSample] };
        let mut variants = Vec::new();
        for &backend in &args.backends {
            for estimator in args.ao.estimators(&args.estimators) {
                for &shader in &args.variants {
                    for &mode in &args.modes {
                        for &msaa_ao in msaa_ao {
                            variants.push(Variant { backend, mode, estimator, shader, msaa_ao });
                        }
                    }
                }
            }
        }
        variants
    };
    let variant_count: usize = args.msaa.iter().map(|&n| variants_of(n).len()).sum();
    let total = (args.sizes.len() * radii.len() * variant_count) as u64 * u64::from(args.warmup + args.frames);
    let progress = indicatif::ProgressBar::new(total).with_style(
        indicatif::ProgressStyle::with_template("{msg:>28} [{bar:30}] {pos}/{len} frames, {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );

    // The bounce is gathered under the lit view.
    let lit = args.lit || args.indirect;
    let mut results = Vec::new();
    let mut quality = Vec::new();
    let mut statistics = None;
    for (&(width, height), &msaa) in args.sizes.iter().flat_map(|s| args.msaa.iter().map(move |m| (s, m))) {
        // One renderer per shader variant, their frames interleaved like the rest.
        let renderers = args
            .variants
            .iter()
            .map(|&variant| {
                let desc = AoDesc { width, height, samples: msaa, variant, indirect: args.indirect, ..*base };
                let mut r = Renderer::new(gpu, scene, &desc)?;
                if lit {
                    r.light(scene)?;
                }
                Ok((variant, r))
            })
            .collect::<Result<Vec<_>>>()?;
        let renderer = &renderers[0].1;
        for &backend in &args.backends {
            renderer.check_backend(backend)?;
        }
        let renderers: Vec<(ShaderVariant, &Renderer)> = renderers.iter().map(|(v, r)| (*v, r)).collect();
        // Every pass's pipeline exists once a renderer does; the first one's stand for all.
        if let (true, None, Some(s)) = (args.pipeline_stats, &statistics, &gpu.statistics) {
            statistics = Some(s.collect()?);
        }
        let variants = variants_of(msaa);
        for &radius in &radii {
            let msaa_note = if msaa > 1 { format!(", {msaa}x MSAA") } else { String::new() };
            progress.set_message(format!("{width}x{height}{msaa_note}, radius {radius} m"));
            let params: Vec<AoParams> = estimators.iter().map(|p| AoParams { radius, ..p.clone() }).collect();
            let owners = crate::vk::live::count();
            let plan = Plan { warmup: args.warmup, frames: args.frames, detail: !args.no_layer_times, lit };
            let samples = measure(&renderers, &params, &camera, &variants, plan, &progress)?;
            log::info!(
                "bench {width}x{height}, radius {radius}: {owners} Vulkan owners before the frames, {} after; resident {} KiB",
                crate::vk::live::count(),
                crate::vk::live::resident_kib()
            );
            for (variant, (frames, memory)) in samples {
                let mut result = RunResult::new((width, height, msaa), radius, variant, memory, &frames);
                result.library_memory_bytes = library_bytes(gpu, renderer.desc(), variant, &params);
                results.push(result);
            }
            for p in &params {
                quality.extend(agreement_with_baseline(renderer, p, &camera, args, radius)?);
            }
        }
    }
    progress.finish_and_clear();

    let mut notes: Vec<String> = counters_note(gpu, args).into_iter().collect();
    if args.pipeline_stats && gpu.statistics.is_none() {
        notes.push(format!(
            "pipeline statistics: {} offers no VK_KHR_pipeline_executable_properties (or not its pipelineExecutableInfo feature), so none were read",
            gpu.choice.name
        ));
    }
    let mut report = Report::new(gpu, (scene, camera, base.normals), &estimators, args, (results, quality), notes);
    report.pipeline_statistics = statistics;
    report.print_table();
    if let Some(path) = &args.json {
        report.write_json(path)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.csv {
        report.write_csv(path)?;
        println!("wrote {}", path.display());
    }
    if let Some(path) = &args.plot {
        plot::write_svg(&report, path)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// How close each mode's final AO is to the baseline's (untimed frames on the first backend:
/// every backend computes the same image).
fn agreement_with_baseline(
    renderer: &Renderer,
    params: &AoParams,
    camera: &Camera,
    args: &BenchArgs,
    radius_m: f32,
) -> Result<Vec<QualityResult>> {
    let (Some(&backend), true) = (args.backends.first(), args.modes.contains(&args.baseline)) else { return Ok(Vec::new()) };
    let final_ao = |mode| -> Result<Vec<f32>> {
        let mut frame = Frame::new(camera, mode, params.clone());
        frame.ao.backend = backend;
        renderer.render(&frame)?;
        renderer.read_final_ao(0, params.power)
    };
    let baseline = final_ao(args.baseline)?;
    let mut out = Vec::new();
    for &mode in args.modes.iter().filter(|&&m| m != args.baseline) {
        let g = crate::metrics::agreement(&baseline, &final_ao(mode)?);
        let (width, height) = (renderer.width(), renderer.height());
        let estimator = params.estimator;
        out.push(QualityResult {
            width,
            height,
            samples: renderer.samples(),
            radius_m,
            mode,
            estimator,
            baseline: args.baseline,
            agreement: g,
        });
    }
    Ok(out)
}

/// What `--counters` found: hardware counters need VK_KHR_performance_query.
fn counters_note(gpu: &Gpu, args: &BenchArgs) -> Option<String> {
    if !args.counters {
        return None;
    }
    Some(if gpu.has_device_extension(ash::khr::performance_query::NAME) {
        format!("counters: {} offers VK_KHR_performance_query, but this benchmark does not read its counters yet", gpu.choice.name)
    } else {
        format!(
            "counters: {} offers no VK_KHR_performance_query (it exposes no texture-cache or L1/L2 counters to Vulkan), so none were read",
            gpu.choice.name
        )
    })
}

/// How many frames a measurement runs, and whether it times each layer.
#[derive(Clone, Copy, Debug)]
pub struct Plan {
    pub warmup: u32,
    pub frames: u32,
    pub detail: bool,
    /// Every frame draws the lit view (its renderers have their lit views).
    pub lit: bool,
}

/// Bytes of the images a library context made for `variant` alone would make (its mode,
/// backend and estimator, a history where its parameters keep one; no own output), before
/// the device's alignment: what `AoContext::memory` reports, less padding.
fn library_bytes(gpu: &Gpu, desc: &AoDesc, variant: Variant, params: &[AoParams]) -> u64 {
    use crate::names::Set;
    let history = params.iter().any(|p| p.estimator == variant.estimator && p.history);
    let alone = AoDesc {
        modes: Set::of(&[variant.mode]),
        estimators: Set::of(&[variant.estimator]),
        backends: Set::of(&[variant.backend]),
        owned_output: false,
        history,
        velocity: None,
        output_format: vk::Format::R8_UNORM,
        ..*desc
    };
    crate::ssao::stage::AoStage::memory_estimate(gpu, crate::ssao::targets::Uses { desc: &alone, compare: false })
}

/// The benchmark's measurement of `variants` at the renderer's size and sample count,
/// with `params` and `camera`: what the viewer's "measure" button runs.
pub fn measure_variants(
    renderer: &Renderer,
    params: &AoParams,
    camera: &Camera,
    variants: &[Variant],
    plan: Plan,
) -> Result<Vec<RunResult>> {
    let with_estimators: Vec<AoParams> = Estimator::ALL.iter().map(|&estimator| AoParams { estimator, ..params.clone() }).collect();
    let renderers = [(renderer.desc().variant, renderer)];
    let samples = measure(&renderers, &with_estimators, camera, variants, plan, &indicatif::ProgressBar::hidden())?;
    let size = (renderer.width(), renderer.height(), renderer.samples());
    Ok(samples.into_iter().map(|(variant, (frames, memory))| RunResult::new(size, params.radius, variant, memory, &frames)).collect())
}

/// Warm-up and measured frames of every variant, interleaved: frame k runs variant k % n;
/// a variant's estimator takes its parameters from `params`, its shader variant the
/// renderer built with it.
fn measure(
    renderers: &[(ShaderVariant, &Renderer)],
    params: &[AoParams],
    camera: &Camera,
    variants: &[Variant],
    plan: Plan,
    progress: &indicatif::ProgressBar,
) -> Result<Samples> {
    let renderer_of =
        |shader: ShaderVariant| {
            renderers.iter().find(|(v, _)| *v == shader).map(|&(_, r)| r).ok_or_else(|| {
                crate::Error::Internal(format!("no renderer for the shader variant {} of a measured variant", shader.name()))
            })
        };
    let renderer = renderers.first().map(|&(_, r)| r).ok_or_else(|| crate::Error::Internal("no renderer to measure with".into()))?;
    let gpu = &renderer.gpu;
    let mut slots = Vec::new();
    for _ in 0..FRAMES_IN_FLIGHT {
        let mut timer = GpuTimer::new(gpu, TIMESTAMPS_PER_FRAME)?;
        timer.detail = plan.detail;
        slots.push((FrameSlot::new(&renderer.pool)?, timer, None::<(Variant, bool)>));
    }
    let per_variant = plan.warmup + plan.frames;
    let mut samples: Samples = variants.iter().map(|&v| (v, (Vec::new(), 0))).collect();
    let collect = |slot: &(FrameSlot, GpuTimer, Option<(Variant, bool)>), samples: &mut Samples| -> Result<()> {
        if let Some((variant, measured)) = slot.2 {
            let times = slot.1.results()?;
            if measured {
                samples.entry(variant).or_default().0.push(times);
            }
        }
        Ok(())
    };
    for k in 0..per_variant as usize * variants.len() {
        let variant = variants[k % variants.len()];
        let measured = k / variants.len() >= plan.warmup as usize;
        let slot = &mut slots[k % FRAMES_IN_FLIGHT];
        // This slot's previous frame is done: its timings are final.
        slot.0.wait()?;
        collect(slot, &mut samples)?;
        let cmd = slot.0.begin()?;
        let params = params.iter().find(|p| p.estimator == variant.estimator).ok_or_else(|| {
            crate::Error::Internal(format!("no parameters for the {} estimator of a measured variant", variant.estimator.name()))
        })?;
        let mut frame = Frame::new(camera, variant.mode, params.clone());
        (frame.ao.backend, frame.ao.msaa_ao) = (variant.backend, variant.msaa_ao);
        if plan.lit {
            frame.show(View::Lit(LitView::Lit));
        }
        let footprint = renderer_of(variant.shader)?.record(cmd, &frame, Some(&mut slot.1))?;
        samples.entry(variant).or_default().1 = footprint.memory_bytes;
        slot.0.submit(&[], &[])?;
        slot.2 = Some((variant, measured));
        progress.inc(1);
    }
    for slot in &mut slots {
        slot.0.wait()?;
        collect(slot, &mut samples)?;
        slot.2 = None;
    }
    Ok(samples)
}
