//! Command-line arguments shared by `render`, `bench` and `view`.

use std::path::PathBuf;

use clap::Args;
use glam::Vec3;

use crate::error::{Error, Result};
use crate::projection::{DepthDesc, DepthFormat, ZConvention};
use crate::ssao::Level;
use crate::renderer::{Frame, Light, View};
use crate::scene::{self, Animation, Camera, Scene};
use crate::ssao::config::{ShaderVariant, SAMPLE_COUNTS};
use crate::ssao::params::{Kind, Parameter, Value, PARAMETERS};
use crate::ssao::{AoDesc, AoParams, Backend, Estimator, Mode, MsaaAo, Normals, Preset};

/// Parses `WxH`, rejecting zero.
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| format!("{s:?} is not WIDTHxHEIGHT"))?;
    let w: u32 = w.trim().parse().map_err(|_| format!("{s:?}: width {w:?} is not a whole number"))?;
    let h: u32 = h.trim().parse().map_err(|_| format!("{s:?}: height {h:?} is not a whole number"))?;
    if w == 0 || h == 0 {
        return Err(format!("{s:?}: width and height must be at least 1"));
    }
    Ok((w, h))
}

#[derive(Args, Clone, Debug)]
pub struct SceneArgs {
    /// A glTF 2.0 scene (.gltf or .glb); default: the project's scenes/colonnade.gltf.
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Camera position, x,y,z in scene units (default: the glTF's camera, or framed).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<Vec3>,
    /// Point the camera looks at, x,y,z.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<Vec3>,
    /// Vertical field of view in degrees.
    #[arg(long)]
    pub fov: Option<f32>,
    /// An orthographic view YMAG scene units from the centre to the top edge (glTF's ymag),
    /// from the same eye, instead of the perspective one.
    #[arg(long, value_name = "YMAG")]
    pub ortho: Option<f32>,
    /// Follow buffer URIs out of the scene's folder (absolute paths, `..`); refused otherwise.
    #[arg(long)]
    pub allow_outside_paths: bool,
}

fn fmt_vec3(v: Vec3) -> String {
    format!("{},{},{}", v.x, v.y, v.z)
}

fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<f32> =
        s.split(',').map(|p| p.trim().parse::<f32>()).collect::<Result<_, _>>().map_err(|_| format!("{s:?} is not x,y,z"))?;
    match parts[..] {
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vec3::new(x, y, z)),
        _ => Err(format!("{s:?} is not three numbers x,y,z")),
    }
}

impl SceneArgs {
    pub fn load(&self) -> Result<Scene> {
        self.load_path(&self.scene.clone().unwrap_or_else(scene::default_scene_path), false)
    }

    /// The scene with its textures decoded, for the lit views.
    pub fn load_textured(&self) -> Result<Scene> {
        self.load_path(&self.scene.clone().unwrap_or_else(scene::default_scene_path), true)
    }

    /// Another scene (one dropped on the viewer), loaded as this one would be, with its
    /// textures where `textures` says.
    pub fn load_path(&self, path: &std::path::Path, textures: bool) -> Result<Scene> {
        let options = scene::LoadOptions { allow_outside: self.allow_outside_paths, textures, ..Default::default() };
        scene::load_with(path, &options).map(|l| l.scene)
    }

    pub fn camera(&self, scene: &Scene) -> Result<Camera> {
        let mut camera = scene.default_camera();
        if let Some(fov) = self.fov {
            if !(1.0..=170.0).contains(&fov) {
                return Err(Error::Usage(format!("--fov {fov} is out of range: allowed 1 to 170 degrees")));
            }
            camera.fov_y_deg = fov;
        }
        if self.eye.is_some() || self.target.is_some() {
            let eye = self.eye.unwrap_or(camera.eye);
            let target = self.target.unwrap_or(eye + camera.forward);
            if (target - eye).length_squared() == 0.0 {
                return Err(Error::Usage("--eye and --target are the same point".into()));
            }
            camera = Camera::look_at(eye, target, camera.fov_y_deg, scene.radius());
            if let Err(why) = camera.sees(scene.min, scene.max) {
                return Err(Error::Usage(format!("--eye {} --target {}: {why}", fmt_vec3(eye), fmt_vec3(target))));
            }
        } else if let Err(why) = camera.sees(scene.min, scene.max) {
            log::warn!("{}: the scene's camera sees nothing ({why}); the view is framed from the bounds instead", scene.path.display());
            camera = Camera::framing(scene.min, scene.max);
        }
        if let Some(ymag) = self.ortho {
            if !(ymag.is_finite() && ymag > 0.0 && ymag <= camera.far) {
                return Err(Error::Usage(format!(
                    "--ortho {ymag}: the half height must be a positive number of scene units, at most the far plane's {}",
                    camera.far
                )));
            }
            camera.ortho = Some(ymag);
        }
        Ok(camera)
    }
}

/// The technique's parameters as flags, one per row of the parameter table
/// (`ssao::params::PARAMETERS`): a number or count as `--flag VALUE`, a switch as `--flag`
/// and `--no-flag`. Each left out takes the estimator's preset.
#[derive(Clone, Debug, Default)]
pub struct AoArgs {
    /// `--preset`: a quality level's GTAO (or bitmask) parameters, under the flags given
    /// beside it.
    pub preset: Option<Preset>,
    given: Vec<(&'static Parameter, Value)>,
}

impl AoArgs {
    /// The estimators to run of those `asked` for: under a preset those it shapes (GTAO,
    /// the bitmask), GTAO where none is.
    pub fn estimators(&self, asked: &[Estimator]) -> Vec<Estimator> {
        match self.preset {
            Some(preset) => {
                let shaped: Vec<Estimator> = asked.iter().copied().filter(|&e| preset.params_for(e).is_some()).collect();
                if shaped.is_empty() {
                    vec![Estimator::Gtao]
                } else {
                    shaped
                }
            }
            None => asked.to_vec(),
        }
    }

    /// Whether any frame asks for the history (the stage must keep one).
    pub fn history(&self, estimators: &[Estimator]) -> bool {
        self.estimators(estimators).into_iter().any(|e| self.params(e).history)
    }

    /// `estimator`'s preset (or the quality level's, for GTAO and the bitmask) with what
    /// the arguments give.
    pub fn params(&self, estimator: Estimator) -> AoParams {
        let p = self.preset.and_then(|preset| preset.params_for(estimator)).unwrap_or_else(|| AoParams::preset(estimator));
        self.over(p)
    }

    /// `p` with what the arguments give.
    pub fn over(&self, mut p: AoParams) -> AoParams {
        for (parameter, value) in &self.given {
            (parameter.set)(&mut p, *value);
        }
        p
    }

    /// The parameters of every estimator in `estimators`, refused (with the allowed range)
    /// where out of range.
    pub fn validated(&self, estimators: &[Estimator]) -> Result<Vec<AoParams>> {
        self.estimators(estimators)
            .iter()
            .map(|&e| {
                let p = self.params(e);
                p.validate().map(|_| p)
            })
            .collect()
    }
}

/// A parameter's help: its doc's first sentence, its range and its presets.
fn parameter_help(p: &Parameter) -> String {
    let presets: Vec<String> = Estimator::ALL.iter().map(|&e| (p.get)(&AoParams::preset(e)).to_string()).collect();
    let preset = if presets.iter().all(|v| *v == presets[0]) {
        format!("preset {}", presets[0])
    } else {
        let each: Vec<String> = Estimator::ALL.iter().zip(&presets).map(|(e, v)| format!("{e} {v}")).collect();
        format!("preset: {}", each.join(", "))
    };
    let range = match p.kind {
        Kind::Number { range: (lo, hi), .. } => format!("{lo} to {hi}; "),
        Kind::Count { range: (lo, hi), .. } => format!("{lo} to {hi}; "),
        Kind::Switch => String::new(),
    };
    format!("{} ({range}{preset})", p.about())
}

impl clap::Args for AoArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        use clap::{Arg, ArgAction};
        let levels: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        let preset = Arg::new("preset").long("preset").value_name("LEVEL").value_parser(clap::value_parser!(Preset)).help(format!(
            "A quality level ({}): GTAO with its slices, steps, jitter sequence and history, in its mode (with \
             --estimator bitmask, the bitmask's at about the same cost); the flags given beside it override its values \
             (docs/quality.md has the measurements each was chosen from)",
            levels.join(", ")
        ));
        PARAMETERS.iter().fold(cmd.arg(preset), |cmd, p| {
            let arg = Arg::new(p.field).long(p.flag).help(parameter_help(p));
            match p.kind {
                Kind::Number { .. } => cmd.arg(arg.value_name("X").allow_negative_numbers(true).value_parser(clap::value_parser!(f32))),
                Kind::Count { .. } => cmd.arg(arg.value_name("N").value_parser(clap::value_parser!(u32))),
                Kind::Switch => cmd.arg(arg.action(ArgAction::SetTrue).overrides_with(p.negated)).arg(
                    Arg::new(p.negated)
                        .long(p.negated)
                        .action(ArgAction::SetTrue)
                        .overrides_with(p.field)
                        .help(format!("No {}", p.flag.replace('-', " "))),
                ),
            }
        })
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

impl clap::FromArgMatches for AoArgs {
    fn from_arg_matches(matches: &clap::ArgMatches) -> std::result::Result<Self, clap::Error> {
        let mut args = AoArgs::default();
        args.update_from_arg_matches(matches)?;
        Ok(args)
    }

    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> std::result::Result<(), clap::Error> {
        if let Some(preset) = matches.get_one::<Preset>("preset") {
            self.preset = Some(*preset);
        }
        for p in PARAMETERS {
            let value = match p.kind {
                Kind::Number { .. } => matches.get_one::<f32>(p.field).copied().map(Value::Number),
                Kind::Count { .. } => matches.get_one::<u32>(p.field).copied().map(Value::Count),
                Kind::Switch if matches.get_flag(p.negated) => Some(Value::Switch(false)),
                Kind::Switch if matches.get_flag(p.field) => Some(Value::Switch(true)),
                Kind::Switch => None,
            };
            if let Some(value) = value {
                self.given.retain(|(q, _)| q.field != p.field);
                self.given.push((p, value));
            }
        }
        Ok(())
    }
}

/// The flag that sets the field an error names (`AoParams::radius` is `--radius`), where
/// the command line has one.
pub fn flag_of(field: &str) -> Option<String> {
    let own = match field {
        "AoDesc::samples" => Some("--msaa"),
        "AoDesc::workgroup" => Some("--workgroup"),
        "AoDesc::depth" => Some("--depth-format"),
        "AoFrame::projection" => Some("the camera (--eye, --target, --fov, --ortho)"),
        _ => None,
    };
    own.map(String::from).or_else(|| {
        let name = field.strip_prefix("AoParams::")?;
        Parameter::named(name).map(|p| format!("--{}", p.flag))
    })
}

/// `error` in the command line's words: a field the library names becomes the flag that
/// sets it.
pub fn for_the_command_line(error: &Error) -> Option<String> {
    match error {
        Error::InvalidParameter { field: "AoDesc::velocity", .. } => {
            Some("--motion-vectors needs a history (--history, or a --preset, which keeps one)".into())
        }
        Error::InvalidParameter { field, value, why } => flag_of(field).map(|flag| format!("{flag} {value} {why}")),
        _ => None,
    }
}

/// What one frame computes: shared by `render` and `view`.
/// The sun and the sky of the lit views and of the bounce reference.
#[derive(Args, Clone, Debug)]
pub struct LightArgs {
    /// The sun: ELEVATION,AZIMUTH in degrees (above the horizon; round from +z towards +x).
    #[arg(long, value_name = "ELEVATION,AZIMUTH", default_value = "50,30", value_parser = parse_sun)]
    pub sun: (f32, f32),
    /// The sun's irradiance at normal incidence (a little warm).
    #[arg(long, value_name = "X", default_value_t = 3.0)]
    pub sun_intensity: f32,
    /// The sky's radiance (a little blue).
    #[arg(long, value_name = "X", default_value_t = 0.3)]
    pub sky_intensity: f32,
    /// The exposure of the lit views' output, before tone mapping.
    #[arg(long, value_name = "X", default_value_t = 1.0)]
    pub exposure: f32,
}

impl LightArgs {
    /// The sun and sky these arguments give (the default light's colours at their levels).
    pub fn light(&self) -> Light {
        let d = Light::default();
        Light {
            sun_direction: Light::from_angles(self.sun.0, self.sun.1),
            sun: d.sun / d.sun.max_element() * self.sun_intensity,
            sky: d.sky / d.sky.max_element() * self.sky_intensity,
            exposure: self.exposure,
        }
    }
}

#[derive(Args, Clone, Debug)]
pub struct FrameArgs {
    #[arg(long, value_enum, default_value = "deinterleaved")]
    pub mode: Mode,
    /// disk (the original sample's) or gtao (the horizon-based slice integral).
    #[arg(long, value_enum, default_value = "disk")]
    pub estimator: Estimator,
    /// The mode `--show diff` compares with (default: full, or deinterleaved for full).
    #[arg(long, value_enum)]
    pub against: Option<Mode>,
    /// raster (the paper's method), compute (the same passes as compute dispatches, fused
    /// where shared memory saves fetches) or compute-per-layer (compute in the paper's
    /// shape); the viewer draws the last pass into the swapchain either way.
    #[arg(long, value_enum, default_value = "raster")]
    pub backend: Backend,
    /// What the output shows: the AO stage's views, or the lit scene (direct, lit, indirect).
    #[arg(long, value_enum, default_value = "ao")]
    pub show: View,
    #[command(flatten)]
    pub light: LightArgs,
    /// The bitmask's samples also gather one bounce of the lit scene's direct light (in a
    /// deinterleaved mode from a deinterleaved radiance array), which the lit and indirect
    /// views add (needs --estimator bitmask, the raster backend and one sample).
    #[arg(long)]
    pub indirect: bool,
    /// MSAA samples of the depth pre-pass (1, 2, 4 or 8); the AO pipeline runs per sample
    /// and the last pass resolves, as the original sample does with 2.
    #[arg(long, default_value_t = 1, value_parser = parse_msaa)]
    pub msaa: u32,
    /// With MSAA: per-sample (every sample's own AO) or sample0 (sample 0's AO for all).
    #[arg(long, value_enum, default_value = "per-sample")]
    pub msaa_ao: MsaaAo,
    /// Normals for the AO: depth (reconstructed) or gbuffer (the scene's, from the depth
    /// pre-pass).
    #[arg(long, value_enum, default_value = "depth")]
    pub normals: Normals,
    #[command(flatten)]
    pub depth: DepthArgs,
    /// A shader variant to build the stage with (bench --list-variants names them; default
    /// none).
    #[arg(long, default_value = "default", value_parser = ShaderVariant::parse)]
    pub variant: ShaderVariant,
    /// The scene's node of this name slides and turns on its own from frame to frame (the
    /// project's scene: "crate in the open").
    #[arg(long, value_name = "NODE")]
    pub animate: Option<String>,
    /// The depth pre-pass draws motion vectors, and the history reprojects by them (needs
    /// --history; one sample, reconstructed normals).
    #[arg(long)]
    pub motion_vectors: bool,
    #[command(flatten)]
    pub ao: AoArgs,
}

/// How the depth pre-pass writes depth (what an application's renderer might do instead
/// of this project's reversed-Z D32 with an infinite far plane).
#[derive(Args, Clone, Debug)]
pub struct DepthArgs {
    /// d32, d24s8 or d16.
    #[arg(long, value_enum, default_value = "d32")]
    pub depth_format: DepthFormat,
    /// reversed (near 1, far 0) or standard (near 0, far 1).
    #[arg(long, value_enum, default_value = "reversed")]
    pub z: ZConvention,
    /// A perspective projection with a far plane (at the camera's far distance) instead of
    /// none.
    #[arg(long)]
    pub finite_far: bool,
}

impl DepthArgs {
    /// `desc` with this depth.
    pub fn apply(&self, desc: AoDesc) -> AoDesc {
        AoDesc { depth: DepthDesc { format: self.depth_format, z: self.z }, ..desc }
    }

    /// The camera `scene`'s arguments give, with a far plane where asked for.
    pub fn camera(&self, args: &SceneArgs, scene: &Scene) -> Result<Camera> {
        Ok(Camera { finite_far: self.finite_far, ..args.camera(scene)? })
    }
}

impl FrameArgs {
    /// The technique's parameters for the frame's estimator, refused with their allowed
    /// range when out of it.
    pub fn validated(&self) -> Result<AoParams> {
        let estimator = self.ao.estimators(&[self.estimator])[0];
        if self.indirect && (estimator != Estimator::Bitmask || self.backend != Backend::Raster || self.msaa != 1) {
            return Err(Error::Usage("--indirect gathers with --estimator bitmask on --backend raster, with one sample (--msaa 1)".into()));
        }
        let params = self.ao.params(estimator);
        params.validate()?;
        Ok(params)
    }

    /// `base` with this frame's MSAA, normals and depth, and a history where the frame keeps
    /// one.
    pub fn desc(&self, base: &AoDesc) -> AoDesc {
        let history = base.history || self.ao.history(&[self.estimator]);
        let velocity = self.motion_vectors.then_some(ash::vk::Format::R16G16_SFLOAT);
        let indirect = self.indirect;
        self.depth.apply(AoDesc { samples: self.msaa, normals: self.normals, variant: self.variant, history, velocity, indirect, ..*base })
    }

    /// The object `--animate` names in `scene`, if any.
    pub fn animation(&self, scene: &Scene) -> Result<Option<Animation>> {
        let units_per_metre = self.ao.params(self.estimator).units_per_metre;
        self.animate.as_deref().map(|node| Animation::new(scene, node, units_per_metre)).transpose()
    }

    /// The frame these arguments ask for, seen by `camera`.
    pub fn frame(&self, params: AoParams, camera: &Camera) -> Frame {
        let mut frame = Frame::new(camera, self.mode, params);
        (frame.ao.backend, frame.ao.msaa_ao) = (self.backend, self.msaa_ao);
        frame.look.against = self.against.unwrap_or(frame.look.against);
        frame.show(self.show);
        frame.light = self.light.light();
        frame
    }
}

fn parse_sun(s: &str) -> std::result::Result<(f32, f32), String> {
    match parse_list::<f32>(s)?.as_slice() {
        &[elevation, azimuth] if (-90.0..=90.0).contains(&elevation) && azimuth.is_finite() => Ok((elevation, azimuth)),
        _ => Err(format!("{s:?} is not ELEVATION,AZIMUTH in degrees (elevation -90 to 90)")),
    }
}

fn parse_msaa(s: &str) -> std::result::Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if SAMPLE_COUNTS.contains(&n) => Ok(n),
        _ => Err(format!("{s:?} is not an MSAA sample count (1, 2, 4 or 8)")),
    }
}

fn parse_msaa_list(s: &str) -> std::result::Result<Vec<u32>, String> {
    s.split(',').map(parse_msaa).collect()
}

fn parse_sizes(s: &str) -> std::result::Result<Vec<(u32, u32)>, String> {
    s.split(',').map(parse_size).collect()
}

fn parse_list<T: std::str::FromStr>(s: &str) -> std::result::Result<Vec<T>, String> {
    s.split(',').map(|p| p.trim().parse::<T>().map_err(|_| format!("{p:?} is not a number"))).collect()
}

#[derive(Args, Clone, Debug)]
pub struct BenchArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Sizes to measure, WxH[,WxH...].
    #[arg(long, default_value = "1920x1080", value_parser = parse_sizes)]
    pub sizes: std::vec::Vec<(u32, u32)>,
    /// Modes to measure; they alternate frame by frame.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Mode::Full, Mode::Deinterleaved])]
    pub modes: Vec<Mode>,
    /// Estimators to measure (disk, gtao), each with its preset; they alternate with the modes.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Estimator::Disk])]
    pub estimators: Vec<Estimator>,
    /// Shader variants to measure against each other (default, or variants joined by '+':
    /// `default,texel-centre+layer-position`), each on a renderer of its own; they alternate
    /// with the modes. --list-variants names them.
    #[arg(long, value_delimiter = ',', default_value = "default", value_parser = ShaderVariant::parse)]
    pub variants: Vec<ShaderVariant>,
    /// Print the shader variants' names, one a line, and do nothing else.
    #[arg(long)]
    pub list_variants: bool,
    /// The mode every other mode's speed-up is computed against.
    #[arg(long, value_enum, default_value = "full")]
    pub baseline: Mode,
    /// Backends to measure (raster, compute, compute-per-layer); they alternate with the modes.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Backend::Raster])]
    pub backends: Vec<Backend>,
    /// MSAA sample counts to measure, each on a renderer of its own (1, 2, 4, 8).
    #[arg(long, default_value = "1", value_parser = parse_msaa_list)]
    pub msaa: std::vec::Vec<u32>,
    /// With MSAA, which AO to measure: per-sample, sample0, or both.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [MsaaAo::PerSample])]
    pub msaa_ao: Vec<MsaaAo>,
    /// Normals for the AO: depth (reconstructed) or gbuffer (the depth pre-pass's).
    #[arg(long, value_enum, default_value = "depth")]
    pub normals: Normals,
    #[command(flatten)]
    pub depth: DepthArgs,
    /// AO radii to sweep, in metres (default: --radius alone).
    #[arg(long, value_parser = parse_list::<f32>)]
    pub radii: Option<std::vec::Vec<f32>>,
    /// Frames per mode before measuring.
    #[arg(long, default_value_t = 10)]
    pub warmup: u32,
    /// Frames per mode measured (at least 1).
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: u32,
    /// Write the results as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Write the per-pass results as CSV.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write an SVG plot of AO time against radius and size (for sweeps).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Do not time the layer passes one by one (their timestamps serialise them).
    #[arg(long)]
    pub no_layer_times: bool,
    /// Draw the lit view (`--show lit`: the scene's base colour, the shadowed sun, the sky
    /// times the AO) in every frame: its passes (shadow map, lit scene, lit composite) are
    /// timed beside the AO pipeline, which leaves them out. One sample only.
    #[arg(long)]
    pub lit: bool,
    /// As --lit, and the bitmask's frames on the raster backend also gather one bounce of
    /// the lit scene's direct light beside their AO (the AO pass then writes both, and the
    /// deinterleaved modes deinterleave the radiance and re-interleave the bounce): the AO
    /// pipeline's times are those of AO and indirect light.
    #[arg(long)]
    pub indirect: bool,
    /// Read hardware counters (texture cache, L1/L2) per pass where the driver offers
    /// VK_KHR_performance_query; says what it found otherwise.
    #[arg(long)]
    pub counters: bool,
    /// Print (and write to the JSON) each pipeline's compiled statistics: registers,
    /// instruction counts or whatever the driver reports through
    /// VK_KHR_pipeline_executable_properties; says so where it offers none.
    #[arg(long)]
    pub pipeline_stats: bool,
    #[command(flatten)]
    pub ao: AoArgs,
}

/// The results page of any number of bench runs.
#[derive(Args, Clone, Debug)]
pub struct ReportArgs {
    /// Result files (`bench --json`), from any machines.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// The page to write.
    #[arg(long, default_value = "results.html")]
    pub output: PathBuf,
}

/// What `shader-stats` builds the stage's pipelines for.
#[derive(Args, Clone, Debug)]
pub struct ShaderStatsArgs {
    /// MSAA samples (1, 2, 4 or 8): the per-sample passes differ.
    #[arg(long, default_value_t = 1, value_parser = parse_msaa)]
    pub msaa: u32,
    /// Normals for the AO: depth (reconstructed) or gbuffer (given).
    #[arg(long, value_enum, default_value = "depth")]
    pub normals: Normals,
    /// The shader variant to build (default, or variants joined by '+').
    #[arg(long, default_value = "default", value_parser = ShaderVariant::parse)]
    pub variant: ShaderVariant,
    /// Write every pipeline's statistics, as the driver names them, as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

fn parse_present_mode(s: &str) -> std::result::Result<ash::vk::PresentModeKHR, String> {
    use ash::vk::PresentModeKHR as P;
    match s {
        "fifo" => Ok(P::FIFO),
        "fifo-relaxed" => Ok(P::FIFO_RELAXED),
        "mailbox" => Ok(P::MAILBOX),
        "immediate" => Ok(P::IMMEDIATE),
        other => Err(format!("{other:?} is not a present mode (fifo, fifo-relaxed, mailbox, immediate)")),
    }
}

#[derive(Args, Clone, Debug)]
pub struct ViewArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Initial window size.
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// fifo (default), fifo-relaxed, mailbox or immediate.
    #[arg(long, default_value = "fifo", value_parser = parse_present_mode)]
    pub present_mode: ash::vk::PresentModeKHR,
    #[command(flatten)]
    pub frame: FrameArgs,
    /// Exit after this many frames (for scripted runs; at least 1).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub frames: Option<u64>,
    /// Write the last frame to this PNG on exit (with the panel, unless it is hidden).
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Start with the control panel hidden (O shows it).
    #[arg(long, alias = "no-overlay")]
    pub no_panel: bool,
    /// Start without the split view (X turns it on): the frame's mode left of the divider,
    /// the compared mode (--against) right of it, both computed every frame.
    #[arg(long)]
    pub no_split: bool,
    /// Where the split view's divider starts, as a fraction of the width.
    #[arg(long, default_value_t = 0.5)]
    pub split: f32,
    /// Start with the split view's 8x magnifier on (L toggles it): at the cursor, or at
    /// the image centre until the cursor enters the window.
    #[arg(long)]
    pub lens: bool,
    /// Drag the panel's radius slider to its end through egui's input during a --frames
    /// run, then hide the panel: a test of the panel.
    #[arg(long, hide = true)]
    pub exercise_panel: bool,
    /// Handle PATH at the second frame as if it had been dropped on the window (a test of
    /// loading a dropped scene, which Xvfb cannot drop).
    #[arg(long, hide = true, value_name = "PATH")]
    pub drop: Option<PathBuf>,
    /// Resize and minimise the window during a --frames run, as a test of recreation.
    #[arg(long)]
    pub exercise: bool,
    /// A soak run: resize every few frames, switch modes and backends, reload the scene,
    /// and print the process's memory and live Vulkan objects every 500 frames.
    #[arg(long)]
    pub soak: bool,
}

/// The reference's own settings: rays per pixel.
fn parse_spp(s: &str) -> std::result::Result<u32, String> {
    match s.parse::<u32>() {
        Ok(n) if (1..=65536).contains(&n) => Ok(n),
        _ => Err(format!("{s:?} is not a number of rays from 1 to 65536")),
    }
}

#[derive(Args, Clone, Debug)]
pub struct TruthArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// AO radius in metres (0.01 to 100).
    #[arg(long, default_value_t = 2.0)]
    pub radius: f32,
    /// Scene units per metre (1e-4 to 1e4).
    #[arg(long, default_value_t = 1.0)]
    pub units_per_metre: f32,
    /// Hemisphere rays per pixel.
    #[arg(long, default_value = "256", value_parser = parse_spp)]
    pub spp: u32,
    /// Output prefix: PREFIX.png (16-bit grey), PREFIX.f32 (raw little-endian f32, row by
    /// row; NaN where the pixel sees no surface) and PREFIX.json.
    #[arg(long, default_value = "truth")]
    pub output: PathBuf,
    /// Trace the one-bounce reference of the lit views instead of the AO: the light one
    /// diffuse bounce of the sun and the sky brings to each pixel's surface (PREFIX.png
    /// tone-mapped, PREFIX.f32 RGB), with the scene's textures.
    #[arg(long)]
    pub bounce: bool,
    #[command(flatten)]
    pub light: LightArgs,
}

#[derive(Args, Clone, Debug)]
pub struct QualityArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Hemisphere rays per pixel of the reference.
    #[arg(long, default_value = "256", value_parser = parse_spp)]
    pub spp: u32,
    /// Modes to compare; the first is also the baseline of the "vs" column.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Mode::Full, Mode::Deinterleaved])]
    pub modes: Vec<Mode>,
    /// Estimators to compare (disk, gtao), each with its preset.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Estimator::Disk])]
    pub estimators: Vec<Estimator>,
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Backend::Raster])]
    pub backends: Vec<Backend>,
    /// Normals for the AO: depth, gbuffer, or both (depth,gbuffer) side by side.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Normals::Depth])]
    pub normals: Vec<Normals>,
    #[arg(long, default_value = "quality.json")]
    pub json: PathBuf,
    /// The PNG panel: reference and modes above, their fitted errors below.
    #[arg(long, default_value = "quality.png")]
    pub panel: PathBuf,
    /// Fit each estimator's free parameters to the references of the training views
    /// (this project's scenes and the shared ones, several cameras each; --size, --spp,
    /// --frames, the first mode and backend: pass --modes deinterleaved to fit the presets
    /// as they are used), report every view unfitted, before and after, and write the result
    /// to --json; the scene and camera arguments are not used.
    #[arg(long)]
    pub tune: bool,
    /// Where the shared scenes are (Sibenik, the Cornell box, FlightHelmet), for --tune.
    #[arg(long, default_value = "../shared/scenes")]
    pub shared: PathBuf,
    /// With --tune: objective evaluations at most, per estimator (per fit).
    #[arg(long, default_value_t = 120)]
    pub evaluations: usize,
    /// With --tune: also fit once per scene on the other scenes' views alone, and report
    /// each scene's error with the parameters that never saw it beside the whole fit's.
    #[arg(long)]
    pub leave_one_scene_out: bool,
    /// With --tune: the error is multiplied by 1 + this x the squared distance of the
    /// parameters from where they start (each as a share of its range), which keeps them
    /// near the starting values (0: a free fit).
    #[arg(long, default_value_t = 0.0)]
    pub tune_penalty: f64,
    /// With --tune: what the fit minimises over the training views: the worst view's loss of
    /// fitted PSNR against the unfitted configuration (XeGTAO's falloff 0.615, the radius as
    /// given), the mean of those losses plus their spread, or the mean fitted error.
    #[arg(long, value_enum, default_value_t = Objective::Worst)]
    pub tune_objective: Objective,
    /// With --tune: the error the objective weighs: as rendered (raw) or after each view's
    /// gain and offset (fitted).
    #[arg(long, value_enum, default_value_t = Metric::Fitted)]
    pub tune_metric: Metric,
    /// With --tune: fit only these parameters (their flags: radius-multiplier,
    /// falloff-range, thin-occluder, thickness, bias, power); the others keep the values
    /// the other flags give (default: every one the estimator reads).
    #[arg(long, value_delimiter = ',')]
    pub tune_parameters: Vec<String>,
    /// Compare the one bounce the bitmask gathers (with --estimators bitmask) against the
    /// ray-traced one-bounce reference of the lit views (--spp rays, cached), per mode, as
    /// the mean of --frames frames of the jitter sequence; the scene's textures are loaded.
    #[arg(long)]
    pub indirect: bool,
    /// With --indirect: frames of the jitter sequence averaged per mode. With --tune: frames
    /// of a still camera each view is rendered for (a preset's history and jitter as they
    /// are used), its error read after the last.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub frames: u32,
    /// With --indirect: the light.
    #[command(flatten)]
    pub light: LightArgs,
    #[command(flatten)]
    pub ao: AoArgs,
}

/// What `quality --tune` minimises over the training views.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
pub enum Objective {
    /// The mean squared error of the views.
    Mean,
    /// The largest loss of any view's PSNR against the unfitted configuration's.
    Worst,
    /// The mean of those losses plus their standard deviation.
    MeanSpread,
}

/// Which error of a view `quality --tune` weighs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
pub enum Metric {
    /// As rendered: how the AO looks against the truth, its intensity included.
    Raw,
    /// After the least-squares gain and offset: where the occlusion falls, not how dark.
    Fitted,
}

impl Metric {
    pub fn name(self) -> &'static str {
        match self {
            Metric::Raw => "raw",
            Metric::Fitted => "fitted",
        }
    }
}

/// What `converge` measures.
#[derive(Args, Clone, Debug)]
pub struct ConvergeArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    #[arg(long, default_value = "1280x720", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Hemisphere rays per pixel of the still camera's reference.
    #[arg(long, default_value = "256", value_parser = parse_spp)]
    pub spp: u32,
    /// The levels measured (none: every frame alike; or the presets).
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Level::None, Level::Low, Level::Medium, Level::High, Level::Ultra])]
    pub levels: Vec<Level>,
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [Mode::Deinterleaved, Mode::Full])]
    pub modes: Vec<Mode>,
    #[arg(long, value_enum, default_value = "raster")]
    pub backend: Backend,
    /// Frame counts after which the still camera's error is measured.
    #[arg(long, value_delimiter = ',', default_values_t = [1u32, 2, 4, 8, 16, 32])]
    pub checkpoints: Vec<u32>,
    /// The estimator every level (and the sweep) runs: gtao, or bitmask (its preset of each
    /// level: fewer steps, at about GTAO's cost); a level is a shape of slices and steps,
    /// which the disk does not have.
    #[arg(long, value_enum, default_value = "gtao")]
    pub estimator: Estimator,
    /// Also sweep GTAO's slices (2, 4, 8) x steps (2, 3, 4, 6, 8), each with a jitter
    /// sequence and a history of this many frames, measured after as many: the frontier.
    #[arg(long, value_name = "FRAMES")]
    pub sweep: Option<u32>,
    /// Warm-up frames of each cost measurement.
    #[arg(long, default_value_t = 5)]
    pub cost_warmup: u32,
    /// Measured frames of each cost measurement.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..))]
    pub cost_frames: u32,
    /// Also move the camera this many frames (forward, a fast turn, sideways), each frame
    /// against its own reference, with and without the history.
    #[arg(long)]
    pub path_frames: Option<u32>,
    #[arg(long, default_value = "480x270", value_parser = parse_size)]
    pub path_size: (u32, u32),
    /// Hemisphere rays per pixel of each moving frame's reference.
    #[arg(long, default_value = "32", value_parser = parse_spp)]
    pub path_spp: u32,
    /// The level whose history the moving camera measures.
    #[arg(long, value_enum, default_value = "high")]
    pub path_level: Level,
    /// A PNG of a few moving frames: truth, without the history, with it.
    #[arg(long)]
    pub strip: Option<PathBuf>,
    /// Along the path, the scene's node of this name slides and turns on its own (the
    /// project's scene: "crate in the open"); its pixels are reported apart.
    #[arg(long, value_name = "NODE")]
    pub animate: Option<String>,
    /// With --animate: the renderer draws motion vectors and the history reprojects by them
    /// (without, by the camera's motion alone).
    #[arg(long, requires = "animate")]
    pub motion_vectors: bool,
    /// Also fit each preset's power to the truth over `quality --tune`'s views (the held-out
    /// ones reported), each after --fit-frames still frames.
    #[arg(long)]
    pub fit_power: bool,
    /// Where the shared scenes are, for --fit-power.
    #[arg(long, default_value = "../shared/scenes")]
    pub shared: PathBuf,
    #[arg(long, default_value = "640x360", value_parser = parse_size)]
    pub fit_size: (u32, u32),
    #[arg(long, default_value = "128", value_parser = parse_spp)]
    pub fit_spp: u32,
    #[arg(long, default_value_t = 8)]
    pub fit_frames: u32,
    #[arg(long, default_value = "converge.json")]
    pub json: PathBuf,
    /// An SVG of the frontier (with --sweep).
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The AO parameters, over each level's (`--preset` is refused: the levels are
    /// `--levels` and `--path-level`).
    #[command(flatten)]
    pub ao: AoArgs,
}

impl ConvergeArgs {
    /// `level` with `--estimator` (its preset of that level), then what the arguments give.
    pub fn level_params(&self, level: Level) -> AoParams {
        self.ao.over(level.params_for(self.estimator).unwrap_or_else(|| level.params()))
    }
}
