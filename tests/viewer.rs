//! The viewer in a real X window (Xvfb) on lavapipe with validation on: a scripted run with
//! a resize and a minimise, then its last frame against the headless render of the same
//! camera and size, pixel for pixel.

mod common;

use std::process::Command;

fn tmp(name: &str) -> String {
    std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name).display().to_string()
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_deinterleaved-ssao")
}

#[test]
fn viewer_survives_resize_and_minimise_and_matches_headless_render() {
    let have_xvfb = Command::new("sh").args(["-c", "command -v xvfb-run"]).output().map(|o| o.status.success()).unwrap_or(false);
    assert!(have_xvfb, "xvfb-run is needed for the viewer test (Debian: xvfb); scripts/setup.sh installs it");
    for (mode, backend) in [("deinterleaved", "raster"), ("full", "raster"), ("deinterleaved", "compute")] {
        let shot = tmp(&format!("viewer-{mode}-{backend}.png"));
        let _ = std::fs::remove_file(&shot);
        let out = Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 1280x800x24", bin(), "--validate", "--device", &common::test_device(), "view"])
            .args([
                "--size",
                "641x359",
                "--frames",
                "45",
                "--exercise",
                "--no-overlay",
                "--mode",
                mode,
                "--backend",
                backend,
                "--screenshot",
                &shot,
            ])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("xvfb-run starts");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "viewer ({mode}, {backend}) failed: {stderr}");
        let viewer = image::open(&shot).expect("the viewer wrote its screenshot").to_rgba8();

        let headless = tmp(&format!("headless-{mode}-{backend}.png"));
        let size = format!("{}x{}", viewer.width(), viewer.height());
        let out = Command::new(bin())
            .args(["--validate", "--device", &common::test_device(), "render", "--size", &size, "--mode", mode, "--backend", backend])
            .args(["--output", &headless])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .expect("render runs");
        assert!(out.status.success(), "render failed: {}", String::from_utf8_lossy(&out.stderr));
        let headless = image::open(&headless).expect("render wrote a PNG").to_rgba8();
        let differing = viewer.pixels().zip(headless.pixels()).filter(|(a, b)| a != b).count();
        assert_eq!(differing, 0, "{mode} ({backend}): {differing} pixels of the {size} window differ from the headless render");
    }
}
