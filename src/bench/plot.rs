//! An SVG plot of the AO pipeline's median time against radius, one line per mode and
//! size: where the cache effect grows, the lines part.

use std::path::Path;

use plotters::prelude::*;

use super::report::Report;
use crate::error::{Error, Result};
use crate::ssao::{Backend, Mode};

pub fn write_svg(report: &Report, path: &Path) -> Result<()> {
    let fail = |e: String| Error::Image { path: path.to_path_buf(), message: e };
    let r = &report.results;
    let max_radius = r.iter().map(|x| x.radius_m).fold(0.0f32, f32::max).max(0.1);
    let max_ms = r.iter().map(|x| x.ao_pipeline.median_ms).fold(0.0f64, f64::max).max(1e-3) * 1.1;
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let title = format!("AO pipeline time vs radius: {}", report.device.name);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f32..max_radius * 1.05, 0f64..max_ms)
        .map_err(|e| fail(e.to_string()))?;
    chart.configure_mesh().x_desc("AO radius (m)").y_desc("AO pipeline, median (ms)").draw().map_err(|e| fail(e.to_string()))?;
    let mut sizes: Vec<(u32, u32)> = r.iter().map(|x| (x.width, x.height)).collect();
    sizes.dedup();
    sizes.sort();
    sizes.dedup();
    let mut backends: Vec<Backend> = r.iter().map(|x| x.backend).collect();
    backends.sort();
    backends.dedup();
    let mut modes: Vec<Mode> = r.iter().map(|x| x.mode).collect();
    modes.sort();
    modes.dedup();
    let series = sizes.iter().flat_map(|&s| backends.iter().map(move |&b| (s, b)));
    for (si, ((w, h), backend)) in series.enumerate() {
        for &mode in &modes {
            let mut points: Vec<(f32, f64)> = r
                .iter()
                .filter(|x| x.mode == mode && x.backend == backend && (x.width, x.height) == (w, h))
                .map(|x| (x.radius_m, x.ao_pipeline.median_ms))
                .collect();
            if points.is_empty() {
                continue;
            }
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let color = Palette99::pick(si);
            let style = if mode == report.baseline { color.stroke_width(2) } else { color.stroke_width(1) };
            let label = format!("{} {} {w}x{h}", backend.name(), mode.name());
            chart
                .draw_series(LineSeries::new(points.clone(), style))
                .map_err(|e| fail(e.to_string()))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            let marker = move |p: (f32, f64)| -> DynElement<SVGBackend, (f32, f64)> {
                if mode == report.baseline {
                    Circle::new(p, 4, color.filled()).into_dyn()
                } else {
                    TriangleMarker::new(p, 5, color.filled()).into_dyn()
                }
            };
            chart.draw_series(points.into_iter().map(marker)).map_err(|e| fail(e.to_string()))?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    root.present().map_err(|e| fail(e.to_string()))
}
