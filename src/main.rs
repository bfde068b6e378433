//! The command line: `render`, `bench`, `view`, `make-scene`. anyhow lives here only.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{bail, Context as _};
use clap::{Args, Parser, Subcommand};
use deinterleaved_ssao::cli::{for_the_command_line, parse_size};
use deinterleaved_ssao::metrics::agreement;
use deinterleaved_ssao::renderer::{Renderer, View};
use deinterleaved_ssao::ssao::config::DEFAULT_WORKGROUP;
use deinterleaved_ssao::ssao::{AoDesc, Estimator, Show};
use deinterleaved_ssao::vk::{readback, Gpu, GpuOptions};
use deinterleaved_ssao::{output, quality, scene, viewer};

#[derive(Parser)]
#[command(version, about = "Deinterleaved texturing for cache-efficient SSAO, on Vulkan")]
struct Cli {
    /// Khronos validation with synchronization validation; any message makes the exit
    /// status non-zero.
    #[arg(long, global = true)]
    validate: bool,
    /// The Vulkan device: its index or part of its name (default: prefer a discrete GPU).
    #[arg(long, global = true, value_name = "NAME-or-INDEX", overrides_with = "device")]
    device: Option<String>,
    /// Workgroup shape of the compute backend's passes, WxH (default 16x16).
    #[arg(long, global = true, value_parser = parse_size)]
    workgroup: Option<(u32, u32)>,
    /// The renderer also draws each pixel's far side (the nearest back face), and the
    /// bitmask's samples occupy the sectors from their front to it (its depth times
    /// --far-side-scale), where it lies behind the front within the radius, instead of
    /// --thickness behind the front (GTAO and the disk do not read it).
    #[arg(long, global = true)]
    far_side: bool,
    /// More log output (repeat for more).
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame headless and write a PNG.
    Render(RenderArgs),
    /// Benchmark both modes with per-pass GPU times.
    Bench(Box<deinterleaved_ssao::cli::BenchArgs>),
    /// Open a window: fly around, switch modes, read per-pass GPU times.
    View(Box<deinterleaved_ssao::cli::ViewArgs>),
    /// Ray-trace the reference AO of a view on the CPU (cached on disk).
    Truth(Box<deinterleaved_ssao::cli::TruthArgs>),
    /// Compare modes with the ray-traced reference: a table, JSON and a PNG panel.
    Quality(Box<deinterleaved_ssao::cli::QualityArgs>),
    /// AO that converges over frames, against the ray-traced reference: each level after
    /// 1, 2, 4, ... frames of a still camera, the slices x steps frontier, a moving camera.
    Converge(Box<deinterleaved_ssao::cli::ConvergeArgs>),
    /// What the driver compiled: every pipeline of the AO stage created, its registers and
    /// instruction counts read (VK_KHR_pipeline_executable_properties), nothing run.
    ShaderStats(deinterleaved_ssao::cli::ShaderStatsArgs),
    /// One self-contained HTML page of bench results from any number of machines.
    Report(deinterleaved_ssao::cli::ReportArgs),
    /// Regenerate the project's scenes (scenes/: the default colonnade, the cloister, the
    /// street and the frozen market hall).
    MakeScene {
        #[arg(long, default_value = "scenes")]
        output_dir: PathBuf,
    },
}

#[derive(Args, Clone, Debug)]
struct RenderArgs {
    #[command(flatten)]
    scene: deinterleaved_ssao::cli::SceneArgs,
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    size: (u32, u32),
    #[arg(long, default_value = "out.png")]
    output: PathBuf,
    /// Frames of a still camera to render (frame 0, 1, ... of the jitter sequence, the
    /// history converging, the --animate object moving); the last is written.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=4096))]
    frames: u64,
    #[command(flatten)]
    frame: deinterleaved_ssao::cli::FrameArgs,
}

fn main() -> ExitCode {
    // A bug must still end in one line and a failure, not a backtrace: say what and where,
    // and ask for a report.
    std::panic::set_hook(Box::new(|info| {
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_default();
        let place = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
        eprintln!("error: internal error: {message}{place}; please report it with the command that led to it");
    }));
    let cli = Cli::parse();
    let level = match cli.verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or(level)).format_timestamp(None).init();
    match std::panic::catch_unwind(|| run(&cli)) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(e)) => {
            eprintln!("error: {}", describe(&e));
            ExitCode::FAILURE
        }
        // The hook has said what happened.
        Err(_) => ExitCode::from(101),
    }
}

/// The error and its causes, as anyhow's `{:#}` joins them, with every library error that
/// names a field the user set on the command line said in terms of its flag.
fn describe(e: &anyhow::Error) -> String {
    let parts: Vec<String> = e
        .chain()
        .map(|cause| cause.downcast_ref::<deinterleaved_ssao::Error>().and_then(for_the_command_line).unwrap_or_else(|| cause.to_string()))
        .collect();
    parts.join(": ")
}

fn gpu_options(cli: &Cli) -> GpuOptions {
    GpuOptions {
        validate: cli.validate,
        best_practices: false,
        device: cli.device.clone(),
        surface_extensions: Vec::new(),
        requirements: deinterleaved_ssao::ssao::device::requirements(),
        pipeline_stats: false,
    }
}

/// What every renderer of the run is built with unless a subcommand says otherwise (its
/// size is the subcommand's).
fn base_desc(cli: &Cli) -> AoDesc {
    let base = Renderer::default_desc(1280, 720);
    AoDesc { workgroup: cli.workgroup.unwrap_or(DEFAULT_WORKGROUP), far_side: cli.far_side, ..base }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    match &cli.command {
        Command::MakeScene { output_dir } => {
            for path in scene::generate::write(output_dir)? {
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Command::Render(args) => with_gpu(cli, |gpu| render(gpu, args, &base_desc(cli))),
        Command::Truth(args) => truth(args),
        Command::Report(args) => {
            if args.output.extension().is_none_or(|e| e != "html") {
                bail!("--output {}: the page is HTML; name it .html", args.output.display());
            }
            let files = args.files.iter().map(|p| deinterleaved_ssao::bench::page::read(p)).collect::<Result<Vec<_>, _>>()?;
            deinterleaved_ssao::bench::page::write(&files, &args.output)?;
            println!("wrote {} ({} result files)", args.output.display(), files.len());
            Ok(())
        }
        Command::ShaderStats(args) => {
            let options = GpuOptions { pipeline_stats: true, ..gpu_options(cli) };
            with_gpu_options(&options, |gpu| {
                // With one sample, the one-bounce gather's pipelines too.
                let indirect = args.msaa == 1;
                let desc = AoDesc { samples: args.msaa, normals: args.normals, variant: args.variant, indirect, ..base_desc(cli) };
                deinterleaved_ssao::bench::compiled::run(gpu, &desc, args.json.as_deref()).map(|_| ()).map_err(anyhow::Error::from)
            })
        }
        Command::Quality(args) if args.tune => with_gpu(cli, |gpu| tune(gpu, args, &base_desc(cli))),
        Command::Converge(args) => {
            if let Some(strip) = &args.strip {
                output::check_png(strip, "--strip")?;
            }
            if args.ao.preset.is_some() {
                anyhow::bail!("converge measures the levels --levels and --path-level name: --preset is not one of its options");
            }
            if args.estimator == Estimator::Disk {
                anyhow::bail!("converge's levels are shapes of slices and steps: --estimator gtao or bitmask, not disk");
            }
            let scene = args.scene.load()?;
            let camera = args.scene.camera(&scene)?;
            let path_params = args.level_params(args.path_level);
            let animation = match &args.animate {
                Some(node) => Some((scene::Animation::new(&scene, node, path_params.units_per_metre)?, args.motion_vectors)),
                None => None,
            };
            let path = args.path_frames.map(|frames| quality::converge::PathRequest {
                frames,
                size: args.path_size,
                spp: args.path_spp,
                level: args.path_level,
                params: path_params,
                strip: args.strip.clone(),
                animation,
            });
            let request = quality::converge::ConvergeRequest {
                size: args.size,
                spp: args.spp,
                levels: args.levels.iter().map(|&l| (l, args.level_params(l))).collect(),
                estimator: args.estimator,
                modes: args.modes.clone(),
                backend: args.backend,
                checkpoints: args.checkpoints.clone(),
                sweep: args.sweep,
                cost: deinterleaved_ssao::bench::Plan { warmup: args.cost_warmup, frames: args.cost_frames, detail: false, lit: false },
                path,
                fit: args.fit_power.then(|| quality::converge::FitRequest {
                    shared: args.shared.clone(),
                    size: args.fit_size,
                    spp: args.fit_spp,
                    frames: args.fit_frames,
                }),
                json: args.json.clone(),
                plot: args.plot.clone(),
            };
            with_gpu(cli, |gpu| {
                quality::converge::run(gpu, &scene, camera, &request, &base_desc(cli)).map(|_| ()).map_err(anyhow::Error::from)
            })
        }
        Command::Quality(args) if args.indirect => {
            output::check_png(&args.panel, "--panel")?;
            let params = match args.ao.validated(&args.estimators)?.as_slice() {
                [params] => params.clone(),
                _ => anyhow::bail!("quality --indirect gathers with one estimator, the bitmask: --estimators bitmask"),
            };
            let scene = args.scene.load_textured()?;
            let camera = args.scene.camera(&scene)?;
            let request = quality::indirect::IndirectRequest {
                size: args.size,
                spp: args.spp,
                modes: args.modes.clone(),
                params,
                frames: args.frames,
                light: args.light.light(),
                json: Some(args.json.clone()),
                panel: Some(args.panel.clone()),
            };
            with_gpu(cli, |gpu| {
                quality::indirect::run(gpu, &scene, camera, &request, &base_desc(cli)).map(|_| ()).map_err(anyhow::Error::from)
            })
        }
        Command::Quality(args) => {
            output::check_png(&args.panel, "--panel")?;
            let scene = args.scene.load()?;
            let camera = args.scene.camera(&scene)?;
            let request = quality::QualityRequest {
                size: args.size,
                spp: args.spp,
                modes: args.modes.clone(),
                backends: args.backends.clone(),
                normals: args.normals.clone(),
                params: args.ao.validated(&args.estimators)?,
                json: Some(args.json.clone()),
                panel: Some(args.panel.clone()),
            };
            with_gpu(cli, |gpu| quality::run(gpu, &scene, camera, &request, &base_desc(cli)).map(|_| ()).map_err(anyhow::Error::from))
        }
        Command::View(args) => {
            // The viewer switches to the lit views at will: their textures are loaded.
            let scene = args.scene.load_textured()?;
            let event_loop = viewer::new_event_loop()?;
            let mut options = gpu_options(cli);
            options.surface_extensions = viewer::surface_extensions(&event_loop)?;
            with_gpu_options(&options, |gpu| {
                viewer::run(gpu, event_loop, scene, args, &args.frame.desc(&base_desc(cli))).map_err(anyhow::Error::from)
            })
        }
        Command::Bench(args) if args.list_variants => {
            for (_, name) in deinterleaved_ssao::ssao::config::ShaderVariant::EACH {
                println!("{name}");
            }
            Ok(())
        }
        Command::Bench(args) => {
            let scene = if args.lit { args.scene.load_textured()? } else { args.scene.load()? };
            let camera = args.depth.camera(&args.scene, &scene)?;
            let gpu_options = GpuOptions { pipeline_stats: args.pipeline_stats, ..gpu_options(cli) };
            with_gpu_options(&gpu_options, |gpu| {
                let history = args.ao.history(&args.estimators);
                let desc = args.depth.apply(AoDesc { normals: args.normals, history, ..base_desc(cli) });
                deinterleaved_ssao::bench::run(gpu, &scene, camera, args, &desc).map_err(anyhow::Error::from)
            })
        }
    }
}

/// Runs `f` with a device, then, once every Vulkan object is gone, fails if validation
/// said anything (messages from device destruction, such as leaks, count too).
fn with_gpu(cli: &Cli, f: impl FnOnce(&Arc<Gpu>) -> anyhow::Result<()>) -> anyhow::Result<()> {
    with_gpu_options(&gpu_options(cli), f)
}

fn with_gpu_options(options: &GpuOptions, f: impl FnOnce(&Arc<Gpu>) -> anyhow::Result<()>) -> anyhow::Result<()> {
    let gpu = Gpu::new(options)?;
    let (messages, failures) = (gpu.messages(), gpu.failures());
    let result = f(&gpu);
    drop(gpu);
    result?;
    if let Some(failure) = failures.first() {
        bail!("{failure}");
    }
    let count = messages.count();
    if count > 0 {
        bail!("{count} validation message(s); see the log above");
    }
    Ok(())
}

fn render(gpu: &Arc<Gpu>, args: &RenderArgs, base: &AoDesc) -> anyhow::Result<()> {
    output::check_png(&args.output, "--output")?;
    let params = args.frame.validated()?;
    let lit = matches!(args.frame.show, View::Lit(_));
    let scene = if lit { args.scene.load_textured()? } else { args.scene.load()? };
    let camera = args.frame.depth.camera(&args.scene, &scene)?;
    let (width, height) = args.size;
    let animation = args.frame.animation(&scene)?;
    let mut renderer = Renderer::with_animation(gpu, &scene, &AoDesc { width, height, ..args.frame.desc(base) }, animation)?;
    if lit {
        renderer.light(&scene)?;
    }
    let mut frame = args.frame.frame(params, &camera);
    for k in 0..args.frames {
        (frame.ao.temporal.index, frame.time) = (Some(k), k);
        renderer.render(&frame)?;
    }
    let (settings, look) = (&frame.ao, &frame.look);
    let rgba = match look.show {
        Show::Depth => depth_to_grey(&readback::read_f32(gpu, &renderer.pool, renderer.targets().full.view_z(), 0)?, camera.far),
        Show::Normals => readback::read_layer(gpu, &renderer.pool, renderer.normals(), 0)?,
        _ => renderer.read_output()?,
    };
    write_png(&args.output, width, height, rgba)?;
    println!("wrote {} ({width}x{height}, {} mode, --show {})", args.output.display(), settings.mode.name(), frame.shown());
    if let Some(cases) = renderer.far_side_cases(camera.far, settings.params.effective_radius())? {
        println!("far side of the {} covered pixels: {cases}", cases.covered());
    }
    if look.show == Show::Diff {
        let power = settings.params.power;
        let g = agreement(&renderer.read_final_ao(0, power)?, &renderer.read_final_ao(1, power)?);
        let (a, b) = (look.against.name(), settings.mode.name());
        println!("{a} vs {b}: PSNR {:.2} dB, max difference {:.4}, mean {:.5}", g.psnr_db, g.max_diff, g.mean_diff);
    }
    Ok(())
}

/// `truth --bounce`: the one-bounce reference of the lit views, as a tone-mapped PNG and raw
/// RGB f32 (the mean incident radiance; a surface of albedo a returns a times it).
fn bounce_truth(args: &deinterleaved_ssao::cli::TruthArgs) -> anyhow::Result<()> {
    let scene = args.scene.load_textured()?;
    let camera = args.scene.camera(&scene)?;
    let light = args.light.light();
    light.check().map_err(anyhow::Error::msg)?;
    let (width, height) = args.size;
    let start = std::time::Instant::now();
    let tracer = deinterleaved_ssao::truth::Tracer::new(&scene);
    let pixels = deinterleaved_ssao::truth::BounceTracer::new(&tracer, &scene, light).trace(&camera, (width, height), args.spp);
    let seconds = start.elapsed().as_secs_f64();
    let display = deinterleaved_ssao::renderer::light::display;
    let rgba: Vec<u8> = pixels
        .iter()
        .flat_map(|p| [display(p.x * light.exposure), display(p.y * light.exposure), display(p.z * light.exposure), 255])
        .collect();
    let mut png = args.output.clone().into_os_string();
    png.push(".png");
    write_png(&PathBuf::from(&png), width, height, rgba)?;
    let mut raw = args.output.clone().into_os_string();
    raw.push(".f32");
    let floats: Vec<f32> = pixels.iter().flat_map(|p| p.to_array()).collect();
    output::write(&PathBuf::from(&raw), bytemuck::cast_slice::<f32, u8>(&floats))?;
    let mean = pixels.iter().copied().sum::<glam::Vec3>() / pixels.len().max(1) as f32;
    println!(
        "wrote {} and {} ({width}x{height}, {} rays per pixel, {seconds:.1} s): one bounce, mean incident radiance {:.4} {:.4} {:.4}",
        PathBuf::from(&png).display(),
        PathBuf::from(&raw).display(),
        args.spp,
        mean.x,
        mean.y,
        mean.z
    );
    Ok(())
}

/// `quality --tune`: every estimator asked for, fitted in turn; one JSON of all of them.
fn tune(gpu: &Arc<Gpu>, args: &deinterleaved_ssao::cli::QualityArgs, base: &AoDesc) -> anyhow::Result<()> {
    let mut reports = Vec::new();
    for start in args.ao.validated(&args.estimators)? {
        let request = quality::tune::TuneRequest {
            estimator: start.estimator,
            size: args.size,
            spp: args.spp,
            shared: args.shared.clone(),
            mode: args.modes[0],
            backend: args.backends[0],
            evaluations: args.evaluations,
            leave_one_scene_out: args.leave_one_scene_out,
            penalty: args.tune_penalty,
            frames: args.frames,
            objective: args.tune_objective,
            metric: args.tune_metric,
            unfitted: quality::tune::unfitted(&start),
            parameters: args.tune_parameters.clone(),
        };
        quality::tune::check_free(start.estimator, &request.parameters)?;
        let report = quality::tune::tune(gpu, &request, &start, base)?;
        println!("{}", report.table());
        reports.push(report);
    }
    output::write(&args.json, (serde_json::to_string_pretty(&reports)? + "\n").as_bytes())?;
    println!("wrote {}", args.json.display());
    Ok(())
}

/// The reference of a view: PNG (16-bit), raw f32 and a JSON header.
fn truth(args: &deinterleaved_ssao::cli::TruthArgs) -> anyhow::Result<()> {
    if args.bounce {
        return bounce_truth(args);
    }
    let scene = args.scene.load()?;
    let camera = args.scene.camera(&scene)?;
    let params = deinterleaved_ssao::ssao::AoParams { radius: args.radius, units_per_metre: args.units_per_metre, ..Default::default() };
    params.validate()?;
    let (width, height) = args.size;
    let truth_params = deinterleaved_ssao::truth::TruthParams { width, height, radius: args.radius * args.units_per_metre, spp: args.spp };
    let t = deinterleaved_ssao::truth::cached(&scene, &camera, &truth_params)?;
    let with = |ext: &str| {
        let mut p = args.output.clone().into_os_string();
        p.push(ext);
        PathBuf::from(p)
    };
    let pixels: Vec<u16> = t.ao.iter().map(|&v| (v.clamp(0.0, 1.0) * 65535.0).round() as u16).collect();
    let png = with(".png");
    let img = image::ImageBuffer::<image::Luma<u16>, _>::from_raw(width, height, pixels).context("image size mismatch")?;
    output::save_png(&img, &png)?;
    let raw: Vec<f32> = t.ao.iter().zip(&t.view_z).map(|(&a, z)| if z.is_nan() { f32::NAN } else { a }).collect();
    let f32_path = with(".f32");
    output::write(&f32_path, bytemuck::cast_slice::<f32, u8>(&raw))?;
    let json = with(".json");
    output::write(&json, (serde_json::to_string_pretty(&t)? + "\n").as_bytes())?;
    println!(
        "wrote {}, {} and {} ({width}x{height}, {} rays per pixel, {:.1} M rays/s with {} threads)",
        png.display(),
        f32_path.display(),
        json.display(),
        args.spp,
        t.rays_per_second * 1e-6,
        t.threads
    );
    Ok(())
}

/// Near is white, the farthest surface black, the background dark blue.
fn depth_to_grey(z: &[f32], far: f32) -> Vec<u8> {
    let (lo, hi) = z.iter().filter(|&&v| v < far).fold((f32::MAX, f32::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    z.iter()
        .flat_map(|&v| {
            if v >= far {
                [20, 20, 60, 255]
            } else {
                let g = (255.0 * (1.0 - (v - lo) / (hi - lo).max(1e-6))) as u8;
                [g, g, g, 255]
            }
        })
        .collect()
}

fn write_png(path: &Path, width: u32, height: u32, rgba: Vec<u8>) -> anyhow::Result<()> {
    let img = image::RgbaImage::from_raw(width, height, rgba).context("image size mismatch")?;
    Ok(output::save_png(&img, path)?)
}
