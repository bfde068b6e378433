//! The results page (`report`): built from this repository's own lavapipe results, it is a
//! page a browser draws with its plots (a headless Chromium screenshot holds the plot
//! lines' colours); a file that is not JSON, JSON of another program, or a newer schema
//! gets one clear error naming the file.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

const CHROMIUM: &str = "/usr/bin/chromium";

fn report(files: &[PathBuf], output: &Path) -> std::process::Output {
    common::program().arg("report").args(files).arg("--output").arg(output).output().expect("report runs")
}

fn temp(name: &str) -> PathBuf {
    common::temp_path(name)
}

#[test]
fn the_page_of_the_repository_results_draws_its_plots() {
    let results = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&results)
        .expect("docs/results")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("lavapipe-")) && p.extension().is_some_and(|e| e == "json")
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no lavapipe results in {}", results.display());
    let page = temp("page.html");
    let out = report(&files, &page);
    assert!(out.status.success(), "report failed: {}", String::from_utf8_lossy(&out.stderr));
    let html = std::fs::read_to_string(&page).expect("the page was written");
    assert!(html.matches("<svg").count() >= 2, "the page has no plots");
    assert!(html.contains("llvmpipe"), "the page names the device");

    assert!(Path::new(CHROMIUM).exists(), "Debian's chromium ({CHROMIUM}) is missing: scripts/setup.sh installs it");
    let shot = temp("page.png");
    let profile = temp("chromium-profile");
    let out = Command::new(CHROMIUM)
        .args(["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking"])
        .args(["--disable-component-update", "--disable-sync", "--window-size=1280,1600"])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert!(out.status.success(), "chromium failed: {}", String::from_utf8_lossy(&out.stderr));
    let image = image::open(&shot).expect("the screenshot is a PNG").to_rgb8();
    // The plot lines and points are saturated colours; text, grids and tables are greys.
    let coloured = image.pixels().filter(|p| p.0.iter().max().unwrap_or(&0) - p.0.iter().min().unwrap_or(&0) > 100).count();
    println!("{coloured} coloured pixels of {}", image.width() * image.height());
    assert!(coloured > 200, "the screenshot shows no plot lines ({coloured} coloured pixels)");
    for p in [&page, &shot] {
        let _ = std::fs::remove_file(p);
    }
    let _ = std::fs::remove_dir_all(&profile);
}

#[test]
fn what_is_not_a_bench_result_is_refused_by_name() {
    let cases = [
        ("broken.json", "{\"device\": ", "not JSON"),
        ("foreign.json", "{\"name\": \"something else\", \"version\": 3}", "not a deinterleaved-ssao bench result"),
        ("newer.json", "{\"schema\": 99, \"device\": {\"name\": \"x\", \"driver\": \"y\"}, \"scene\": \"s\", \"results\": []}", "newer"),
    ];
    for (name, text, expected) in cases {
        let path = temp(name);
        std::fs::write(&path, text).expect("write");
        let page = temp("never.html");
        let out = report(std::slice::from_ref(&path), &page);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name} was accepted");
        assert!(stderr.contains(expected) && stderr.contains(name), "{name}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{name}: one line: {stderr}");
        assert!(!page.exists(), "{name}: a page was written");
        let _ = std::fs::remove_file(&path);
    }
}
