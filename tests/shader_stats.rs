//! What the driver compiles for the deinterleaved layer passes, held to a recorded baseline
//! (`tests/shader-stats-baseline.json`): Mesa's RADV as a null device (no AMD GPU needed)
//! compiles every pipeline to real RDNA2 code and counts its instructions, the same count
//! every run. A change that makes a layer pass longer fails here until the baseline is
//! updated on purpose (with the new count, from `deinterleaved-ssao shader-stats`).

mod common;

use std::path::Path;

use deinterleaved_ssao::bench::compiled::CompiledReport;

const RADV: &str = "/usr/share/vulkan/icd.d/radeon_icd.x86_64.json";

#[derive(serde::Deserialize)]
struct Baseline {
    driver: String,
    statistic: String,
    pipelines: Vec<(String, String, f64)>,
}

/// What `shader-stats` (with `flags` before it) reports on RADV's null device.
fn compiled(flags: &[&str]) -> CompiledReport {
    let json = common::temp_path(&format!("shader-stats{}.json", flags.join("")));
    let out = common::program()
        .args(flags)
        .args(["shader-stats", "--json"])
        .arg(&json)
        .env("RADV_FORCE_FAMILY", "navi21")
        .env("VK_ICD_FILENAMES", RADV)
        .output()
        .expect("shader-stats runs");
    assert!(out.status.success(), "shader-stats {flags:?} on RADV's null device failed: {}", String::from_utf8_lossy(&out.stderr));
    let report = serde_json::from_slice(&std::fs::read(&json).expect("the JSON was written")).expect("it parses");
    let _ = std::fs::remove_file(&json);
    report
}

/// The layer passes as every context builds them, and the bitmask's as a context with a
/// far side builds them (`--far-side`: the baseline's rows named "far side").
#[test]
fn the_layer_passes_compile_to_no_more_instructions_than_recorded() {
    assert!(Path::new(RADV).exists(), "Mesa's RADV driver ({RADV}) is missing: scripts/setup.sh installs it (mesa-vulkan-drivers)");
    let report = compiled(&[]);
    let far_side = compiled(&["--far-side"]);
    let baseline: Baseline = serde_json::from_str(include_str!("shader-stats-baseline.json")).expect("the baseline parses");
    if report.device.driver != baseline.driver {
        use std::io::Write as _;
        let _ = writeln!(
            std::io::stderr(),
            "NOT RUN: the baseline was recorded with {}, this machine compiles with {}",
            baseline.driver,
            report.device.driver
        );
        return;
    }
    let mut grew = Vec::new();
    for (name, executable, recorded) in &baseline.pipelines {
        let from = if name.contains("far side") { &far_side } else { &report };
        let now = from
            .value(name, executable, &baseline.statistic)
            .unwrap_or_else(|| panic!("{name} ({executable}) reports no {:?}: was it renamed?", baseline.statistic));
        println!("{name} ({executable}): {} {now} (baseline {recorded})", baseline.statistic);
        if now > *recorded {
            grew.push(format!("{name} ({executable}): {recorded} -> {now}"));
        }
    }
    assert!(
        grew.is_empty(),
        "the layer passes grew ({}); if that is meant, record the new counts in tests/shader-stats-baseline.json:\n{}",
        baseline.statistic,
        grew.join("\n")
    );
}
