//! `shader-stats`: what the driver compiled, with no image made and nothing run. Every
//! pipeline of the AO stage (every pass of every mode, backend and estimator) is created
//! with its statistics captured (VK_KHR_pipeline_executable_properties) and printed per
//! pipeline and compiled stage. On a driver that compiles to a real instruction set
//! without a GPU (Mesa's RADV as a null device: `RADV_FORCE_FAMILY=navi21`), this is a
//! deterministic, noise-free A/B of arithmetic changes: a proxy for the issue-bound
//! passes, never a replacement for timing them on a GPU.

use std::path::Path;
use std::sync::Arc;

use crate::error::{Error, Result};
use crate::ssao::interface::{
    ESTIMATOR_CONSTANT_ID, FAR_SIDE_CONSTANT_ID, INTERLEAVE_CONSTANT_ID, SHUFFLED_CONSTANT_ID, SPLIT_VIEW_CONSTANT_ID, TAPS_CONSTANT_ID,
    TAPS_HALF, TAPS_MIPS, WORKGROUP_X_CONSTANT_ID, WORKGROUP_Y_CONSTANT_ID,
};
use crate::ssao::stage::Passes;
use crate::ssao::{AoDesc, Estimator};
use crate::vk::stats::PipelineStatistics;
use crate::vk::{DeviceChoice, Gpu};

/// The statistics a table shows of each compiled stage, where the driver names them so
/// (RADV's; every other statistic is in the JSON).
const SHOWN: [&str; 6] = ["Instructions", "VGPRs", "SGPRs", "Latency", "Inverse Throughput", "Subgroups per SIMD"];

/// What `shader-stats` writes.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct CompiledReport {
    pub device: DeviceChoice,
    pub git_commit: String,
    pub samples: u32,
    pub normals: crate::ssao::Normals,
    pub workgroup: (u32, u32),
    pub pipelines: Vec<Compiled>,
}

/// One pipeline: its shader, what it is specialised for, and the driver's numbers.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Compiled {
    /// The shader and its specialisation, in words: `ao_layer (fragment) [interleave 4x4, gtao]`.
    pub name: String,
    #[serde(flatten)]
    pub statistics: PipelineStatistics,
}

/// A pipeline's specialisation constants in this crate's words (the workgroup where it is
/// not the default one, the jitter table's size never: it is fixed).
pub fn describe(constants: &[(u32, u32)], default_workgroup: (u32, u32)) -> String {
    let find = |id| constants.iter().find(|&&(i, _)| i == id).map(|&(_, v)| v);
    let mut words = Vec::new();
    if let (Some(x), Some(y)) = (find(WORKGROUP_X_CONSTANT_ID), find(WORKGROUP_Y_CONSTANT_ID)) {
        if (x, y) != default_workgroup {
            words.push(format!("workgroup {x}x{y}"));
        }
    }
    if let Some(n) = find(INTERLEAVE_CONSTANT_ID) {
        words.push(format!("interleave {n}x{n}"));
    }
    match find(TAPS_CONSTANT_ID).map(|t| t as i32) {
        Some(TAPS_HALF) => words.push("half-res taps".into()),
        Some(TAPS_MIPS) => words.push("mip taps".into()),
        _ => {}
    }
    if find(SHUFFLED_CONSTANT_ID) == Some(1) {
        words.push("shuffled".into());
    }
    if find(SPLIT_VIEW_CONSTANT_ID) == Some(1) {
        words.push("split view".into());
    }
    if let Some(e) = find(ESTIMATOR_CONSTANT_ID) {
        let estimator = Estimator::ALL.into_iter().find(|estimator| estimator.constant().1 == e);
        words.push(estimator.map_or_else(|| format!("estimator {e}"), |estimator| estimator.name().to_string()));
    }
    if find(FAR_SIDE_CONSTANT_ID) == Some(1) {
        words.push("far side".into());
    }
    words.join(", ")
}

/// Creates every pipeline of a stage for `desc`, reads what the driver compiled, prints it
/// and writes it to `json`.
pub fn run(gpu: &Arc<Gpu>, desc: &AoDesc, json: Option<&Path>) -> Result<CompiledReport> {
    let Some(statistics) = &gpu.statistics else {
        return Err(Error::unsupported(
            &gpu.choice.name,
            ["VK_KHR_pipeline_executable_properties with its pipelineExecutableInfo feature (no compiled statistics to read)"],
        ));
    };
    let passes = Passes::new(gpu, desc)?;
    let mut collected = statistics.collect()?;
    drop(passes);
    collected.sort_by(|a, b| (&a.shader, &a.constants).cmp(&(&b.shader, &b.constants)));
    let pipelines = collected
        .into_iter()
        .map(|s| {
            let words = describe(&s.constants, crate::ssao::config::DEFAULT_WORKGROUP);
            let name = if words.is_empty() { s.shader.clone() } else { format!("{} [{words}]", s.shader) };
            Compiled { name, statistics: s }
        })
        .collect();
    let report = CompiledReport {
        device: gpu.choice.clone(),
        git_commit: env!("GIT_COMMIT").to_string(),
        samples: desc.samples,
        normals: desc.normals,
        workgroup: desc.workgroup,
        pipelines,
    };
    print!("{}", report.table());
    if let Some(path) = json {
        crate::output::write_json(path, &report)?;
        println!("wrote {}", path.display());
    }
    Ok(report)
}

impl CompiledReport {
    pub fn table(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let d = &self.device;
        let _ = writeln!(out, "compiled by {} ({}), {} pipelines of the AO stage", d.name, d.driver, self.pipelines.len());
        for p in &self.pipelines {
            for e in &p.statistics.executables {
                let shown: Vec<String> = SHOWN
                    .iter()
                    .filter_map(|&name| e.statistics.iter().find(|(n, _)| n == name).map(|(n, v)| format!("{n} {v}")))
                    .collect();
                let shown = if shown.is_empty() {
                    e.statistics.iter().map(|(n, v)| format!("{n} {v}")).collect::<Vec<_>>().join(", ")
                } else {
                    shown.join(", ")
                };
                let _ = writeln!(out, "  {:<64} {:<9} {shown}", p.name, e.name);
            }
        }
        out
    }

    /// The value of statistic `statistic` of the compiled stage `executable` ("Compute
    /// Shader", "Fragment Shader") of the pipeline named `name`, where the driver reports it
    /// as a number.
    pub fn value(&self, name: &str, executable: &str, statistic: &str) -> Option<f64> {
        let p = self.pipelines.iter().find(|p| p.name == name)?;
        let e = p.statistics.executables.iter().find(|e| e.name == executable)?;
        e.statistics.iter().find(|(n, _)| n == statistic).and_then(|(_, v)| v.parse().ok())
    }
}
