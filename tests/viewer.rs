//! The viewer in a real X window (Xvfb) on lavapipe with validation on: a scripted run with
//! a resize and a minimise, then its last frame against the headless render of the same
//! camera and size, pixel for pixel; the control panel driven through egui's input; the
//! panel, charts and split view drawn.

mod common;

fn tmp(name: &str) -> String {
    common::temp_path(name).display().to_string()
}

/// Runs the viewer under Xvfb with validation and `args`; fails on any error or message.
/// Returns what it printed.
fn view(args: &[&str]) -> String {
    let out = common::under_xvfb(&[common::PROGRAM, "--validate", "--device", &common::test_device(), "view"])
        .args(args)
        .output()
        .expect("xvfb-run starts");
    assert!(out.status.success(), "viewer {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The viewer's last frame with `args` (and `--screenshot`), as `name` in the temp dir.
fn screenshot(name: &str, args: &[&str]) -> image::RgbaImage {
    let shot = tmp(name);
    let _ = std::fs::remove_file(&shot);
    view(&[args, &["--screenshot", &shot]].concat());
    image::open(&shot).expect("the viewer wrote its screenshot").to_rgba8()
}

/// A headless render of the default scene at `size` with `args`.
fn render(size: &str, args: &[&str], name: &str) -> image::RgbaImage {
    let path = tmp(name);
    let out = common::program_on_test_device(&["--validate", "render", "--size", size, "--output", &path])
        .args(args)
        .output()
        .expect("render runs");
    assert!(out.status.success(), "render failed: {}", String::from_utf8_lossy(&out.stderr));
    image::open(&path).expect("render wrote a PNG").to_rgba8()
}

/// The radius slider dragged past its end through egui's pointer input (the panel then
/// hides): the AO the viewer draws is the headless render's at the slider's maximum, 3 m,
/// and not the one at the default radius.
#[test]
fn the_panel_radius_slider_changes_the_ao() {
    let viewer = screenshot("viewer-panel-radius.png", &["--size", "641x359", "--frames", "24", "--exercise-panel", "--no-split"]);
    let size = format!("{}x{}", viewer.width(), viewer.height());
    let at_3m = render(&size, &["--radius", "3"], "panel-radius-3.png");
    let differing = viewer.pixels().zip(at_3m.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} pixels differ from the render at --radius 3");
    let at_default = render(&size, &[], "panel-radius-default.png");
    assert_ne!(viewer, at_default, "the slider changed nothing");
}

/// What the user sees by default: the panel (dark, on the left), its charts, the split
/// view with its divider and the magnifier, all under validation, through a shrink, a
/// minimise (the panel laid out, nothing drawn) and a restore.
#[test]
fn the_panel_and_split_view_are_drawn() {
    let viewer = screenshot("viewer-panel.png", &["--size", "960x640", "--frames", "12", "--exercise", "--lens"]);
    let (w, h) = viewer.dimensions();
    let luma = |x: u32, y: u32| {
        let p = viewer.get_pixel(x, y);
        (u32::from(p[0]) + u32::from(p[1]) + u32::from(p[2])) / 3
    };
    let panel_mean = (0..h).step_by(7).flat_map(|y| (0..200).step_by(7).map(move |x| (x, y))).map(|(x, y)| luma(x, y)).sum::<u32>()
        / ((h / 7 + 1) * (200 / 7 + 1));
    assert!(panel_mean < 90, "no dark panel on the left (mean grey {panel_mean})");
    // The divider is one yellow column at half the width.
    let divider = viewer.get_pixel(w / 2, h - 4);
    assert!(divider[0] > 200 && divider[1] > 170 && divider[2] < 100, "no divider at x = {}: {divider:?}", w / 2);
}

#[test]
fn viewer_survives_resize_and_minimise_and_matches_headless_render() {
    let cases = [
        ("deinterleaved", "raster", "ao"),
        ("full", "raster", "ao"),
        ("deinterleaved", "compute", "ao"),
        ("full", "compute", "normals"),
        ("deinterleaved", "raster", "lit"),
    ];
    for (mode, backend, show) in cases {
        let args = ["--mode", mode, "--backend", backend, "--show", show];
        let name = format!("viewer-{mode}-{backend}-{show}.png");
        let viewer =
            screenshot(&name, &[&["--size", "641x359", "--frames", "45", "--exercise", "--no-panel", "--no-split"], &args[..]].concat());
        let size = format!("{}x{}", viewer.width(), viewer.height());
        let headless = render(&size, &args, &format!("headless-{mode}-{backend}-{show}.png"));
        let differing = viewer.pixels().zip(headless.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{mode} ({backend}, {show}): {differing} pixels of the {size} window differ from the headless render");
    }
}

/// A dropped file that is no scene is one line in the panel and on stdout; the window stays
/// and the run ends normally. A dropped scene replaces the one shown.
/// The viewer with the far side (the back-face pass, its images remade on each resize, the
/// bitmask reading it) through a resize and a minimise shows what the headless render does.
#[test]
fn the_viewer_reads_the_far_side_as_the_headless_render_does() {
    let args = ["--far-side", "--estimator", "bitmask"];
    let window = ["--size", "641x359", "--frames", "45", "--exercise", "--no-panel", "--no-split"];
    let viewer = screenshot("viewer-far-side.png", &[&window[..], &args[..]].concat());
    let size = format!("{}x{}", viewer.width(), viewer.height());
    let headless = render(&size, &args, "headless-far-side.png");
    let differing = viewer.pixels().zip(headless.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} pixels differ from the headless render with the far side");
    let without = render(&size, &["--estimator", "bitmask"], "headless-no-far-side.png");
    assert_ne!(viewer, without, "the far side changed nothing");
}

#[test]
fn a_dropped_file_loads_or_says_why_not() {
    let garbage = tmp("dropped-garbage.glb");
    std::fs::write(&garbage, b"not a scene").expect("write");
    let printed = view(&["--size", "320x200", "--frames", "4", "--drop", &garbage]);
    assert!(printed.contains("not a glTF"), "no error for the dropped file in {printed:?}");
    let printed = view(&["--size", "320x200", "--frames", "4", "--drop", "scenes/colonnade.gltf"]);
    assert!(printed.contains("loaded scenes/colonnade.gltf"), "the dropped scene did not load: {printed:?}");
}

/// What the panel's Measure button runs: the benchmark's alternating measurement of the
/// frame's two modes, at the window's size, with medians for each.
#[test]
fn the_measure_button_measures_both_modes() {
    use deinterleaved_ssao::bench::Variant;
    use deinterleaved_ssao::renderer::Renderer;
    use deinterleaved_ssao::ssao::{AoParams, Backend, Mode};
    common::with_gpu(|gpu| {
        let scene = common::default_scene();
        let renderer = Renderer::new(gpu, &scene, &Renderer::default_desc(97, 61)).expect("renderer");
        let variants = [Variant::new(Backend::Raster, Mode::Deinterleaved), Variant::new(Backend::Raster, Mode::Full)];
        let plan = deinterleaved_ssao::bench::Plan { warmup: 1, frames: 4, detail: false, lit: false };
        let results =
            deinterleaved_ssao::bench::measure_variants(&renderer, &AoParams::default(), &scene.default_camera(), &variants, plan)
                .expect("measured");
        assert_eq!(results.len(), 2);
        for r in &results {
            assert_eq!(r.ao_stage.samples, 4, "{}", r.mode.name());
            assert!(r.ao_stage.median_ms > 0.0 && r.ao_pipeline.median_ms >= r.ao_stage.median_ms, "{}", r.mode.name());
        }
    });
}
