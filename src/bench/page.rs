//! `report`: benchmark results from any number of machines (the JSON `bench --json`
//! writes) as one self-contained HTML page: per card and driver, every mode's speed-up over
//! the baseline against radius and size (inline SVG), the pass breakdown, the GPU memory,
//! and the quality against the baseline where the run measured it. Files from before the
//! schema had a version (this project's first GPU runs) read as version 0.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::report::{QualityResult, Report, RunResult};
use crate::error::{Error, Result};
use crate::ssao::config::ShaderVariant;
use crate::ssao::{Backend, Estimator, Mode, MsaaAo};
use crate::vk::DeviceChoice;

/// A result file as the page shows it: the report `bench` wrote, and where it was read.
pub struct ResultFile {
    pub report: Report,
    pub path: PathBuf,
}

/// Reads one result file (`Report::read`: the same type `bench --json` writes).
pub fn read(path: &Path) -> Result<ResultFile> {
    Ok(ResultFile { report: Report::read(path)?, path: path.to_path_buf() })
}

/// The page for `files`, written to `output`.
pub fn write(files: &[ResultFile], output: &Path) -> Result<()> {
    if files.is_empty() {
        return Err(Error::Usage("report needs at least one result file".into()));
    }
    crate::output::write(output, html(files, output)?.as_bytes())
}

/// One card and driver's runs, from however many files.
struct Machine<'a> {
    device: &'a DeviceChoice,
    files: Vec<&'a ResultFile>,
}

fn machines(files: &[ResultFile]) -> Vec<Machine<'_>> {
    let mut out: Vec<Machine> = Vec::new();
    for f in files {
        let d = &f.report.device;
        match out.iter_mut().find(|m| m.device.name == d.name && m.device.driver == d.driver) {
            Some(m) => m.files.push(f),
            None => out.push(Machine { device: d, files: vec![f] }),
        }
    }
    out
}

/// A scene path's file name.
fn scene_name(path: &str) -> String {
    Path::new(path).file_name().map_or(path.to_string(), |n| n.to_string_lossy().into_owned())
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A group of one file's runs that a plot shows: all but the mode, size and radius alike.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct Group {
    file: usize,
    /// The file's name and the scene's.
    scene: String,
    backend: Backend,
    estimator: Estimator,
    variant: ShaderVariant,
    samples: u32,
    msaa_ao: MsaaAo,
}

fn group(file: usize, scene: &str, r: &RunResult) -> Group {
    let s = &r.setup;
    Group { file, scene: scene.to_string(), backend: s.backend, estimator: s.estimator, variant: s.variant, samples: s.samples, msaa_ao: s.msaa_ao }
}

impl Group {
    fn title(&self) -> String {
        let mut t = format!("{}, {}", self.scene, self.backend);
        if self.estimator != Estimator::Disk {
            t += &format!(", {}", self.estimator);
        }
        if self.variant != ShaderVariant::DEFAULT {
            t += &format!(", shaders {}", self.variant.name());
        }
        if self.samples > 1 {
            t += &format!(", {}x MSAA ({})", self.samples, self.msaa_ao);
        }
        t
    }
}

/// Every mode's AO-stage speed-up over the baseline at each size, per radius: ("mode at
/// size", [(radius, ratio)]).
fn speedups(runs: &[&RunResult], baseline: Mode) -> Vec<(String, Vec<(f32, f64)>)> {
    let mut by_mode: BTreeMap<String, Vec<(f32, f64)>> = BTreeMap::new();
    let at = |r: &RunResult| (r.setup.radius_m, r.setup.width, r.setup.height);
    for base in runs.iter().filter(|r| r.mode == baseline) {
        let alike = |r: &&&RunResult| at(r) == at(base) && r.mode != baseline;
        for r in runs.iter().filter(alike) {
            if r.ao_stage.median_ms > 0.0 {
                let line = format!("{} {}x{}", r.mode, r.setup.width, r.setup.height);
                by_mode.entry(line).or_default().push((r.setup.radius_m, base.ao_stage.median_ms / r.ao_stage.median_ms));
            }
        }
    }
    let mut out: Vec<_> = by_mode.into_iter().collect();
    for (_, points) in &mut out {
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    out
}

fn plot(title: &str, lines: &[(String, Vec<(f32, f64)>)]) -> Result<String> {
    let mut svg = String::new();
    let fail = |e: String| Error::Internal(format!("the plot of {title}: {e}"));
    {
        let root = SVGBackend::with_string(&mut svg, (560, 320)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let max_r = lines.iter().flat_map(|(_, p)| p.iter().map(|x| x.0)).fold(0.0f32, f32::max).max(0.1);
        let min_r = lines.iter().flat_map(|(_, p)| p.iter().map(|x| x.0)).fold(max_r, f32::min);
        let max_y = lines.iter().flat_map(|(_, p)| p.iter().map(|x| x.1)).fold(1.0f64, f64::max) * 1.15;
        let (lo, hi) = if max_r - min_r < 1e-3 { (min_r * 0.5, max_r * 1.5) } else { (min_r * 0.9, max_r * 1.05) };
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(48)
            .build_cartesian_2d(lo..hi, 0f64..max_y)
            .map_err(|e| fail(e.to_string()))?;
        chart.configure_mesh().x_desc("AO radius (m)").y_desc("AO stage speed-up").draw().map_err(|e| fail(e.to_string()))?;
        chart.draw_series(LineSeries::new([(lo, 1.0), (hi, 1.0)], BLACK.mix(0.3))).map_err(|e| fail(e.to_string()))?;
        let styled = lines.iter().enumerate().map(|(i, (mode, points))| (mode.clone(), points.clone(), Palette99::pick(i).stroke_width(2)));
        super::plot::draw_lines(&mut chart, styled).map_err(fail)?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    Ok(svg)
}

fn html(files: &[ResultFile], output: &Path) -> Result<String> {
    let mut h = String::from(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>deinterleaved-ssao results</title>\n<style>\n\
         body { font-family: sans-serif; margin: 24px; max-width: 1240px; }\n\
         table { border-collapse: collapse; margin: 8px 0 20px; font-size: 13px; }\n\
         td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }\n\
         th:first-child, td:first-child { text-align: left; }\n\
         .plots { display: flex; flex-wrap: wrap; gap: 12px; }\n\
         code { font-size: 12px; }\n</style></head><body>\n<h1>deinterleaved-ssao: benchmark results</h1>\n",
    );
    let _ = writeln!(
        h,
        "<p>{} file(s), {} machine(s). AO stage: the AO passes alone; AO pipeline: everything after the linear depth. Speed-ups are \
         the baseline mode's median over each mode's, in one run. Built with <code>deinterleaved-ssao report</code> into {}.</p>",
        files.len(),
        machines(files).len(),
        escape(&output.display().to_string())
    );
    for m in machines(files) {
        let _ = writeln!(h, "<h2>{} &mdash; {}</h2>\n<ul>", escape(&m.device.name), escape(&m.device.driver));
        for f in &m.files {
            let r = &f.report;
            let command = if r.command.is_empty() { "(not recorded)".to_string() } else { r.command.join(" ") };
            let _ = writeln!(
                h,
                "<li><code>{}</code>: schema {}, commit {}, <code>{}</code></li>",
                escape(&f.path.display().to_string()),
                r.schema,
                escape(&r.git_commit),
                escape(&command)
            );
        }
        let _ = writeln!(h, "</ul>");
        // Every group of runs of every file of this machine.
        let mut groups: BTreeMap<Group, (&ResultFile, Vec<&RunResult>)> = BTreeMap::new();
        for (i, f) in m.files.iter().enumerate() {
            let stem = f.path.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
            let scene = scene_name(&f.report.scene);
            for r in &f.report.results {
                groups.entry(group(i, &format!("{stem}: {scene}"), r)).or_insert((f, Vec::new())).1.push(r);
            }
        }
        let _ = writeln!(h, "<h3>Speed-up over the baseline, against radius and size</h3>\n<div class=\"plots\">");
        for (g, (f, runs)) in &groups {
            let lines = speedups(runs, f.report.baseline);
            if lines.is_empty() {
                continue;
            }
            let _ = writeln!(h, "<div>{}</div>", plot(&format!("{} (over {})", g.title(), f.report.baseline), &lines)?);
        }
        let _ = writeln!(h, "</div>");
        for (g, (_, runs)) in &groups {
            write_breakdown(&mut h, g, runs);
        }
        write_quality(&mut h, &m);
    }
    h += "</body></html>\n";
    Ok(h)
}

/// The pass breakdown of one group at each size, at the sample's 2 m radius where it was
/// measured (else the first): passes down, modes across (medians, ms), then the stage,
/// pipeline and memory rows.
fn write_breakdown(h: &mut String, g: &Group, runs: &[&RunResult]) {
    let mut sizes: Vec<(u32, u32)> = runs.iter().map(|r| (r.setup.width, r.setup.height)).collect();
    sizes.sort();
    sizes.dedup();
    for (w, ht) in sizes {
        let at_size: Vec<&RunResult> = runs.iter().copied().filter(|r| (r.setup.width, r.setup.height) == (w, ht)).collect();
        let radius_of = |r: &&RunResult| r.setup.radius_m;
        let Some(radius) = at_size.iter().map(radius_of).find(|&r| r == 2.0).or(at_size.first().map(radius_of)) else {
            continue;
        };
        let here: Vec<&RunResult> = at_size.into_iter().filter(|r| r.setup.radius_m == radius).collect();
        let mut names: Vec<String> = Vec::new();
        for r in &here {
            for p in r.passes.iter().filter(|p| p.depth == 1) {
                if !names.contains(&p.name) {
                    names.push(p.name.clone());
                }
            }
        }
        let _ = writeln!(h, "<h4>{} {w}x{ht}, radius {radius} m: median GPU times (ms)</h4>\n<table><tr><th>pass</th>", escape(&g.title()));
        for r in &here {
            let _ = write!(h, "<th>{}</th>", escape(r.mode.name()));
        }
        let _ = writeln!(h, "</tr>");
        for name in &names {
            let _ = write!(h, "<tr><td>{}</td>", escape(name));
            for r in &here {
                match r.passes.iter().find(|p| p.depth == 1 && &p.name == name) {
                    Some(p) => {
                        let _ = write!(h, "<td>{:.3}</td>", p.stats.median_ms);
                    }
                    None => h.push_str("<td>&ndash;</td>"),
                }
            }
            let _ = writeln!(h, "</tr>");
        }
        type Cell = fn(&RunResult) -> String;
        let rows: [(&str, Cell); 4] = [
            ("<b>AO stage</b> (p95)", |r| format!("{:.3} ({:.3})", r.ao_stage.median_ms, r.ao_stage.p95_ms)),
            ("<b>AO pipeline</b> (p95)", |r| format!("{:.3} ({:.3})", r.ao_pipeline.median_ms, r.ao_pipeline.p95_ms)),
            ("GPU memory (MiB)", |r| format!("{:.1}", r.gpu_memory_bytes as f64 / 1048576.0)),
            ("library context (MiB)", |r| match r.library_memory_bytes {
                0 => "&ndash;".into(),
                b => format!("{:.1}", b as f64 / 1048576.0),
            }),
        ];
        for (label, cell) in rows {
            let _ = write!(h, "<tr><td>{label}</td>");
            for r in &here {
                let _ = write!(h, "<td>{}</td>", cell(r));
            }
            let _ = writeln!(h, "</tr>");
        }
        let _ = writeln!(h, "</table>");
    }
}

/// How close each mode's image is to the baseline's, where the runs measured it.
fn write_quality(h: &mut String, m: &Machine) {
    let rows: Vec<(&ResultFile, &QualityResult)> = m.files.iter().flat_map(|f| f.report.quality.iter().map(move |q| (*f, q))).collect();
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(
        h,
        "<h3>Quality against the baseline</h3>\n<table><tr><th>scene, size, radius</th><th>estimator</th><th>mode</th><th>PSNR (dB)</th><th>largest difference</th></tr>"
    );
    for (f, q) in rows {
        let scene = scene_name(&f.report.scene);
        let psnr = if q.agreement.psnr_db.is_finite() { format!("{:.1}", q.agreement.psnr_db) } else { "identical".to_string() };
        let _ = writeln!(
            h,
            "<tr><td>{} {}x{}, {} m</td><td>{}</td><td>{} vs {}</td><td>{psnr}</td><td>{:.4}</td></tr>",
            escape(&scene),
            q.width,
            q.height,
            q.radius_m,
            escape(q.estimator.name()),
            escape(q.mode.name()),
            escape(q.baseline.name()),
            q.agreement.max_diff
        );
    }
    let _ = writeln!(h, "</table>");
}
