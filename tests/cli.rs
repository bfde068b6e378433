//! The binary as a user runs it: bad input gives one clear line and a non-zero exit,
//! never a panic; a validated render and a short benchmark succeed.

mod common;

use std::path::Path;
use std::process::Output;

fn run(args: &[&str], env: &[(&str, &str)]) -> Output {
    common::program_on_test_device(args).envs(env.iter().copied()).output().expect("the binary runs")
}

fn tmp(name: &str) -> String {
    common::temp_path(name).display().to_string()
}

/// Fails unless the run failed with an `error:` line naming `needle`, and no panic.
fn assert_clear_error(args: &[&str], env: &[(&str, &str)], needle: &str) {
    let out = run(args, env);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    let first = stderr.lines().find(|l| l.starts_with("error")).unwrap_or_else(|| panic!("{args:?}: no error line in {stderr:?}"));
    assert!(first.contains(needle), "{args:?}: {first:?} should mention {needle:?}");
    // clap adds a hint line to its own usage errors; the first line names the problem.
    let own_error = !stderr.contains("For more information");
    if own_error {
        assert_eq!(stderr.lines().count(), 1, "{args:?}: one line expected, got {stderr:?}");
    }
}

#[test]
fn bad_input_gives_one_clear_error() {
    let garbage = tmp("garbage.glb");
    std::fs::write(&garbage, b"garbage \x00\x01\x02").expect("write");
    let out = tmp("never.png");
    assert_clear_error(&["render", "--scene", "no/such/scene.gltf", "--output", &out], &[], "no/such/scene.gltf");
    assert_clear_error(&["render", "--scene", &garbage, "--output", &out], &[], "not a glTF");
    assert_clear_error(&["render", "--size", "0x5", "--output", &out], &[], "at least 1");
    assert_clear_error(&["render", "--size", "12x", "--output", &out], &[], "12x");
    assert_clear_error(&["render", "--size", "100000x100", "--output", &out], &[], "100000x100");
    assert_clear_error(&["render", "--bias", "0.9", "--output", &out], &[], "--bias 0.9 is out of range: allowed 0 to 0.5");
    assert_clear_error(&["render", "--radius=-1", "--output", &out], &[], "--radius -1 is out of range");
    assert_clear_error(&["render", "--fov", "0", "--output", &out], &[], "--fov 0 is out of range");
    assert_clear_error(&["render", "--eye", "1,2", "--output", &out], &[], "x,y,z");
    assert_clear_error(&["--device", "no-such-gpu", "render", "--output", &out], &[], "no-such-gpu");
    assert_clear_error(&["bench", "--sizes", "64x64", "--modes", "fast"], &[], "fast");
    assert_clear_error(&["render", "--indirect", "--show", "lit", "--output", &out], &[], "--indirect gathers with --estimator bitmask");
    let bitmask = ["render", "--indirect", "--estimator", "bitmask", "--output", &out];
    assert_clear_error(&[&bitmask[..], &["--backend", "compute"]].concat(), &[], "--backend raster");
    assert_clear_error(&["render", "--show", "indirect", "--estimator", "bitmask", "--output", &out], &[], "--indirect");
    assert_clear_error(&["quality", "--tune", "--estimators", "gtao", "--tune-parameters", "bias"], &[], "--tune-parameters bias");
    assert!(!Path::new(&out).exists(), "a failed run wrote its output");
}

#[test]
fn no_vulkan_driver_is_a_clear_error() {
    let env = [("VK_DRIVER_FILES", "/nonexistent/icd.json"), ("VK_ICD_FILENAMES", "/nonexistent/icd.json")];
    assert_clear_error(&["render", "--output", &tmp("none.png")], &env, "no Vulkan device");
}

#[test]
fn validated_render_of_every_view_succeeds() {
    for (show, backend) in
        [("ao", "raster"), ("composite", "compute"), ("diff", "raster"), ("diff", "compute"), ("depth", "raster"), ("normals", "compute")]
    {
        let png = tmp(&format!("render-{show}-{backend}.png"));
        let out = run(&["--validate", "render", "--size", "97x61", "--show", show, "--backend", backend, "--output", &png], &[]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "render --show {show} failed: {stderr}");
        let img = image::open(&png).expect("a PNG was written");
        assert_eq!((img.width(), img.height()), (97, 61));
    }
}

#[test]
fn the_compute_workgroup_shape_changes_nothing_but_speed() {
    // 1x1 and 2x7: workgroups narrower than a 4x4 block, which start past the image's
    // edge and reach outside their shared-memory tiles.
    let shapes = ["8x8", "16x4", "32x2", "3x5", "1x1", "2x7"];
    let pngs: Vec<Vec<u8>> = shapes
        .iter()
        .map(|wg| {
            let png = tmp(&format!("workgroup-{wg}.png"));
            let out = run(&["--validate", "--workgroup", wg, "render", "--backend", "compute", "--size", "101x59", "--output", &png], &[]);
            assert!(out.status.success(), "--workgroup {wg}: {}", String::from_utf8_lossy(&out.stderr));
            image::open(&png).expect("PNG").to_rgba8().into_raw()
        })
        .collect();
    assert!(pngs.iter().all(|p| *p == pngs[0]), "a workgroup shape changed the picture");
    assert_clear_error(&["--workgroup", "64x64", "render", "--backend", "compute", "--output", &tmp("never.png")], &[], "does not fit");
    assert_clear_error(&["--workgroup", "1024x1", "render", "--backend", "compute", "--output", &tmp("never.png")], &[], "shared memory");
}

#[test]
fn validated_bench_writes_consistent_json() {
    let json = tmp("bench.json");
    let csv = tmp("bench.csv");
    let svg = tmp("bench.svg");
    let out = run(
        &[
            "--validate",
            "bench",
            "--backends",
            "raster,compute",
            "--sizes",
            "67x43,31x17",
            "--radii",
            "1,2",
            "--warmup",
            "2",
            "--frames",
            "5",
            "--json",
            &json,
            "--csv",
            &csv,
            "--plot",
            &svg,
            "--pipeline-stats",
        ],
        &[],
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "bench failed: {}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("full / deinterleaved"), "no ratio in the table:\n{stdout}");
    // Statistics where the driver reports them, else a line saying it does not.
    assert!(stdout.contains("pipeline statistics"), "--pipeline-stats said nothing:\n{stdout}");
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(&json).expect("json written")).expect("valid JSON");
    let results = report["results"].as_array().expect("results");
    assert_eq!(results.len(), 2 * 2 * 2 * 2, "sizes x radii x backends x modes");
    for r in results {
        let passes = r["passes"].as_array().expect("passes");
        let top: f64 = passes.iter().filter(|p| p["depth"] == 1).map(|p| p["mean_ms"].as_f64().expect("mean")).sum();
        let frame = r["frame"]["mean_ms"].as_f64().expect("frame");
        assert!((top - frame).abs() <= frame * 1e-6, "passes {top} ms do not add up to the frame {frame} ms");
        assert_eq!(r["frame"]["samples"], 5);
        assert!(r["gpu_memory_bytes"].as_u64().expect("memory") > 0);
    }
    assert_eq!(report["ratios"].as_array().expect("ratios").len(), 8);
    assert!(std::fs::read_to_string(&csv).expect("csv").lines().count() > 8);
    assert!(std::fs::read_to_string(&svg).expect("svg").contains("<svg"));
}

#[test]
fn quality_and_truth_write_their_files_under_validation() {
    let cache = tmp("cli-truth-cache");
    let env = [("DSSAO_TRUTH_CACHE", cache.as_str())];
    let (json, panel) = (tmp("quality.json"), tmp("quality.png"));
    let out = run(
        &[
            "--validate",
            "quality",
            "--size",
            "161x91",
            "--spp",
            "16",
            "--modes",
            "full,deinterleaved-2x2",
            "--json",
            &json,
            "--panel",
            &panel,
        ],
        &env,
    );
    assert!(out.status.success(), "quality failed: {}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("deinterleaved-2x2") && stdout.contains("PSNR fit"), "{stdout}");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("valid JSON");
    assert_eq!(report["rows"].as_array().map(Vec::len), Some(4), "2 modes x blur on and off");
    let img = image::open(&panel).expect("the panel is a PNG");
    assert_eq!((img.width(), img.height()), (161 * 3, 2 * (91 + 14)));

    let prefix = tmp("truth");
    let out = run(&["truth", "--size", "33x17", "--spp", "8", "--output", &prefix], &env);
    assert!(out.status.success(), "truth failed: {}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::metadata(format!("{prefix}.f32")).map(|m| m.len()).unwrap_or(0), 33 * 17 * 4);
    assert_eq!(image::open(format!("{prefix}.png")).map(|i| i.color()).ok(), Some(image::ColorType::L16));
    assert_clear_error(&["truth", "--spp", "0"], &env, "spp");
}

/// `quality --indirect`: the bounce of both modes against the ray-traced one, under
/// validation, its reference cached (a second run traces nothing); the bounce wants the
/// bitmask, and says so.
#[test]
fn quality_compares_the_gathered_bounce_under_validation() {
    let cache = tmp("cli-bounce-cache");
    let _ = std::fs::remove_dir_all(&cache);
    let env = [("DSSAO_TRUTH_CACHE", cache.as_str())];
    let (json, panel) = (tmp("bounce.json"), tmp("bounce.png"));
    let args = ["--validate", "quality", "--indirect", "--estimators", "bitmask", "--size", "97x55", "--spp", "8", "--frames", "2"];
    let out = run(&[&args[..], &["--json", &json, "--panel", &panel]].concat(), &env);
    assert!(out.status.success(), "quality --indirect failed: {}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("one bounce") && stdout.contains("deinterleaved"), "{stdout}");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).expect("json")).expect("valid JSON");
    assert_eq!(report["rows"].as_array().map(Vec::len), Some(2), "full and deinterleaved");
    let correlation = report["rows"][0]["against_reference"]["correlation"].as_f64().expect("a correlation");
    assert!(correlation > 0.0, "the gathered bounce follows the reference: r {correlation}");
    assert_eq!(image::open(&panel).map(|i| (i.width(), i.height())).ok(), Some((97 * 3, 55)));
    let cached: Vec<_> = std::fs::read_dir(&cache).expect("the cache").flatten().map(|e| e.file_name()).collect();
    assert_eq!(cached.len(), 1, "one cached bounce reference: {cached:?}");
    assert_clear_error(&["quality", "--indirect", "--estimators", "gtao", "--size", "97x55"], &env, "bitmask");
}

/// A failure at any checked Vulkan call of a render that creates nothing (a submit, a
/// wait, a bind; made there by DSSAO_FAIL_VULKAN_CALL) ends the run with one line and a
/// non-zero exit: no panic, no hang, no second message.
#[test]
fn a_lost_or_full_gpu_at_any_call_is_one_clear_error() {
    if !cfg!(feature = "fault-injection") {
        panic!("this test injects Vulkan failures: run the tests with --features fault-injection (scripts/test.sh does)");
    }
    let png = tmp("lost.png");
    let render = |plan: &str| run(&["render", "--size", "64x36", "--output", &png], &[("DSSAO_FAIL_VULKAN_CALL", plan)]);
    let mut failed = 0;
    for n in 1..=64 {
        for (kind, needle) in [("device-lost", "the GPU was lost"), ("out-of-memory", "ran out of memory")] {
            let out = render(&format!("{n}:{kind}"));
            let stderr = String::from_utf8_lossy(&out.stderr);
            if out.status.success() {
                // Past the render's last call: nothing failed.
                assert!(stderr.trim().is_empty(), "call {n} {kind}: {stderr}");
                continue;
            }
            failed += 1;
            assert_eq!(stderr.lines().count(), 1, "call {n} {kind}: one line expected, got {stderr:?}");
            assert!(stderr.starts_with("error: ") && stderr.contains(needle), "call {n} {kind}: {stderr:?}");
        }
    }
    assert!(failed > 90, "only {failed} injected failures hit a call");
    let out = render("40:panic");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "an injected panic must fail the run");
    assert!(stderr.starts_with("error: internal error:") && stderr.contains("please report"), "{stderr:?}");
    assert_eq!(stderr.lines().count(), 1, "{stderr:?}");
}

#[test]
fn impossible_requests_are_refused_before_anything_runs() {
    let jpg = tmp("refused.jpg");
    let _ = std::fs::remove_file(&jpg);
    assert_clear_error(&["render", "--output", &jpg], &[], "only PNG");
    assert!(!Path::new(&jpg).exists(), "a refused write leaves no file");
    assert_clear_error(&["render", "--size", "16384x16384", "--output", &tmp("huge.png")], &[], "GiB of GPU memory");
    assert_clear_error(&["render", "--eye", "1e7,0,0", "--output", &tmp("far.png")], &[], "beyond the far plane");
    assert_clear_error(&["render", "--eye", "0,2,30", "--target", "0,2,60", "--output", &tmp("behind.png")], &[], "behind the camera");
    assert_clear_error(&["bench", "--frames", "0"], &[], "--frames");
    let out = run(&["render", "--output", &tmp("missing-dir/x.png")], &[]);
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("cannot write"));
}

/// MSAA, an orthographic view and G-buffer normals from the command line, validated; a
/// sample count lavapipe lacks (2) or no MSAA count at all is one clear line.
#[test]
fn msaa_ortho_and_gbuffer_render_under_validation() {
    let msaa = |n: &str, extra: &[&str]| {
        let png = tmp(&format!("msaa-{n}{}.png", extra.join("")));
        let mut args = vec!["--validate", "render", "--size", "97x61", "--msaa", n, "--show", "composite", "--output", &png];
        args.extend_from_slice(extra);
        let out = run(&args, &[]);
        assert!(out.status.success(), "--msaa {n} {extra:?}: {}", String::from_utf8_lossy(&out.stderr));
        image::open(&png).expect("PNG").to_rgba8().into_raw()
    };
    let (one, four) = (msaa("1", &[]), msaa("4", &[]));
    // Antialiasing shows at the silhouettes: some pixels are between one sample's values.
    assert_ne!(one, four, "4x MSAA changed nothing");
    msaa("4", &["--msaa-ao", "sample0", "--backend", "compute"]);
    msaa("4", &["--normals", "gbuffer", "--mode", "full"]);
    msaa("1", &["--ortho", "8", "--normals", "gbuffer", "--backend", "compute"]);
    let out = tmp("never.png");
    assert_clear_error(&["render", "--msaa", "2", "--output", &out], &[], "2x MSAA");
    assert_clear_error(&["render", "--msaa", "3", "--output", &out], &[], "3");
    assert_clear_error(&["render", "--ortho", "0", "--output", &out], &[], "--ortho 0");
}
