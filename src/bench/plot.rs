//! An SVG plot of the AO pipeline's median time against radius: one panel per resolution
//! (rows) and backend (columns), one line per mode. Where a strategy's cache behaviour
//! matters, its line rises with the radius; where the cache effect is gone, it stays flat.
//! With MSAA, the fewest samples measured are plotted (per-sample AO).

use std::path::Path;

use plotters::coord::types::{RangedCoordf32, RangedCoordf64};
use plotters::prelude::*;

use super::report::Report;
use crate::error::{Error, Result};
use crate::ssao::{Backend, Mode, MsaaAo};

const PANEL: (u32, u32) = (640, 420);

fn sorted<T: Ord + Copy>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut v: Vec<T> = items.collect();
    v.sort();
    v.dedup();
    v
}

pub fn write_svg(report: &Report, path: &Path) -> Result<()> {
    let fail = |e: String| Error::Image { path: path.to_path_buf(), message: e };
    let fewest = report.results.iter().map(|x| x.setup.samples).min().unwrap_or(1);
    let r: Vec<_> = report.results.iter().filter(|x| x.setup.samples == fewest && x.setup.msaa_ao == MsaaAo::PerSample).collect();
    let sizes = sorted(r.iter().map(|x| (x.setup.width, x.setup.height)));
    let backends: Vec<Backend> = sorted(r.iter().map(|x| x.setup.backend));
    let modes: Vec<Mode> = sorted(r.iter().map(|x| x.mode));
    let (cols, rows) = (backends.len().max(1), sizes.len().max(1));
    let root = SVGBackend::new(path, (PANEL.0 * cols as u32, PANEL.1 * rows as u32 + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let root = root
        .titled(&format!("AO pipeline time against radius: {}", report.device.name), ("sans-serif", 22))
        .map_err(|e| fail(e.to_string()))?;
    let panels = root.split_evenly((rows, cols));
    for (i, panel) in panels.iter().enumerate() {
        let ((w, h), backend) = (sizes[i / cols], backends[i % cols]);
        let here: Vec<_> = r.iter().copied().filter(|x| x.setup.backend == backend && (x.setup.width, x.setup.height) == (w, h)).collect();
        let max_radius = here.iter().map(|x| x.setup.radius_m).fold(0.0f32, f32::max).max(0.1);
        let max_ms = here.iter().map(|x| x.ao_pipeline.median_ms).fold(0.0f64, f64::max).max(1e-3) * 1.15;
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{w}x{h}, {}", backend.name()), ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(56)
            .build_cartesian_2d(0f32..max_radius * 1.05, 0f64..max_ms)
            .map_err(|e| fail(e.to_string()))?;
        chart.configure_mesh().x_desc("AO radius (m)").y_desc("AO pipeline, median (ms)").draw().map_err(|e| fail(e.to_string()))?;
        let lines = modes.iter().enumerate().filter_map(|(mi, &mode)| {
            let mut points: Vec<(f32, f64)> =
                here.iter().filter(|x| x.mode == mode).map(|x| (x.setup.radius_m, x.ao_pipeline.median_ms)).collect();
            if points.is_empty() {
                return None;
            }
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let width = if mode == report.baseline { 3 } else { 2 };
            Some((mode.name().to_string(), points, Palette99::pick(mi).stroke_width(width)))
        });
        draw_lines(&mut chart, lines).map_err(fail)?;
    }
    root.present().map_err(|e| fail(e.to_string()))
}

/// Draws each (label, points, style) as a line with its points marked, and the legend of
/// them all.
pub fn draw_lines<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf32, RangedCoordf64>>,
    lines: impl IntoIterator<Item = (String, Vec<(f32, f64)>, ShapeStyle)>,
) -> std::result::Result<(), String> {
    for (label, points, style) in lines {
        chart
            .draw_series(LineSeries::new(points.clone(), style))
            .map_err(|e| e.to_string())?
            .label(label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        chart.draw_series(points.into_iter().map(|p| Circle::new(p, 3, style.filled()))).map_err(|e| e.to_string())?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| e.to_string())
}
