//! Long runs stay flat. The viewer in a real X window (Xvfb) with validation on, resized
//! every few frames, switching modes and backends, reloading the scene, must hold the same
//! number of live Vulkan objects and GPU allocations throughout and no growing memory once
//! warm; the benchmark over many frames must end holding what it started with. The short
//! form runs on every test run; DSSAO_SOAK_FRAMES=10000 runs the long one.

mod common;

fn frames(default: u64) -> u64 {
    std::env::var("DSSAO_SOAK_FRAMES").ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// The numbers after `label` in `line` ("... resident 1234 KiB ...").
fn number_after(line: &str, label: &str) -> u64 {
    line.split(label).nth(1).and_then(|r| r.split_whitespace().next()).and_then(|n| n.trim_end_matches(',').parse().ok()).unwrap_or(0)
}

#[test]
fn the_viewer_stays_flat_through_resizes_switches_and_reloads() {
    // lavapipe's and the validation layer's caches keep filling for a while after every
    // reload compiles the renderer's pipelines again (both estimators' AO pipelines since
    // GTAO: measured +3.6 MB from frame 500 to 1000, +5.8 to 1500, +3.8 to 2000, +2.3 to
    // 2500, +1.3 to 3000; 5,000 frames without validation flatten from 2,000 on). The
    // masked pipelines' build measured 8.2 MiB per 1000 frames from frame 1500, twice (its
    // parent 7.5 on the same 2-core machine), with the Vulkan objects and allocations
    // flat throughout: the bound leaves those caches room, the counts are the leak test.
    let frames = frames(3001).to_string();
    let out = common::under_xvfb(&[common::PROGRAM, "--validate", "--device", &common::test_device()])
        .args(["view", "--size", "160x90", "--frames", &frames, "--soak", "--no-panel"])
        .output()
        .expect("xvfb-run starts");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "soak failed: {}", String::from_utf8_lossy(&out.stderr));
    let samples: Vec<(u64, u64, u64, u64)> = stdout
        .lines()
        .filter(|l| l.starts_with("soak:"))
        .map(|l| (number_after(l, "frame "), number_after(l, "resident "), number_after(l, "owners "), number_after(l, "allocations ")))
        .collect();
    println!("{samples:?}");
    assert!(samples.len() >= 3, "soak lines: {stdout}");
    let (first, last) = (samples[0], samples[samples.len() - 1]);
    assert!(samples.iter().all(|s| s.2 == first.2 && s.3 == first.3), "Vulkan objects or allocations changed: {samples:?}");
    // Warm from half the run on: pipelines compiled, caches full.
    let warm = samples[samples.len() / 2];
    let growth = last.1.saturating_sub(warm.1);
    let per_1000 = growth * 1000 / (last.0 - warm.0).max(1);
    assert!(
        per_1000 <= 10 * 1024,
        "resident memory grew {growth} KiB from frame {} to {} ({per_1000} KiB per 1000 frames)",
        warm.0,
        last.0
    );
}

#[test]
fn a_long_benchmark_ends_holding_what_it_began_with() {
    let frames = frames(1001).to_string();
    let out = common::program_on_test_device(&["-v", "bench", "--sizes", "64x64", "--warmup", "0", "--frames", &frames])
        .args(["--backends", "raster,compute", "--no-layer-times"])
        .output()
        .expect("the benchmark runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "bench failed: {stderr}");
    let line = stderr.lines().find(|l| l.contains("Vulkan owners before")).unwrap_or_else(|| panic!("no owner line in {stderr}"));
    println!("{line}");
    let before = number_after(line, "radius 2: ");
    let after = number_after(line, "the frames, ");
    assert!(before > 10, "the renderer's objects are counted: {line}");
    assert_eq!(before, after, "{line}");
}
