//! Which GLSL sources the build compiles and how: the programs under `glsl/` by stage, the
//! sources compiled once per value of a define, and the small path and text helpers.

use std::path::{Path, PathBuf};

#[allow(dead_code)] // the jitter size is the crate's business, not the build's
mod geometry {
    include!("../src/ssao/interleave_constants.rs");
}

/// A shader stage, as the file extension names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    Vertex,
    Fragment,
    Compute,
}

impl Stage {
    /// As `crate::vk::shader::ShaderStage` spells it.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Vertex => "Vertex",
            Stage::Fragment => "Fragment",
            Stage::Compute => "Compute",
        }
    }
}

/// Sources compiled once per value of a define: (file, define, values).
pub fn variants() -> Vec<(&'static str, &'static str, Vec<u32>)> {
    // A deinterleave draw writes one attachment per layer, at most MAX_ATTACHMENTS of them.
    let mut attachments: Vec<u32> = geometry::FACTORS.iter().map(|f| (f * f).min(geometry::MAX_ATTACHMENTS)).collect();
    attachments.sort();
    attachments.dedup();
    vec![
        ("deinterleave.frag", "ATTACHMENTS", attachments.clone()),
        ("deinterleave_radiance.frag", "ATTACHMENTS", attachments.clone()),
        ("deinterleave.comp", "ATTACHMENTS", attachments),
    ]
}

/// `text` with `#define name value` after its `#version` line.
pub fn with_define(text: &str, name: &str, value: u32) -> String {
    match text.split_once('\n') {
        Some((version, rest)) if version.starts_with("#version") => format!("{version}\n#define {name} {value}\n{rest}"),
        _ => format!("#define {name} {value}\n{text}"),
    }
}

/// The files of `dir` that `keep` keeps, sorted by path.
pub fn sorted_files(dir: &Path, keep: impl Fn(&Path) -> bool) -> std::io::Result<Vec<PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_file() && keep(&path) {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// The stage a program's extension names (None: not a program).
pub fn stage_of(path: &Path) -> Option<Stage> {
    match extension(path) {
        "vert" => Some(Stage::Vertex),
        "frag" => Some(Stage::Fragment),
        "comp" => Some(Stage::Compute),
        _ => None,
    }
}

pub fn extension(path: &Path) -> &str {
    path.extension().and_then(|e| e.to_str()).unwrap_or("")
}

/// The file stem as a Rust identifier's part.
pub fn stem(path: &Path) -> String {
    path.file_stem().map(|s| s.to_string_lossy().replace('-', "_")).unwrap_or_default()
}

pub fn file_name(path: &Path) -> String {
    path.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_define_goes_after_the_version_line() {
        assert_eq!(with_define("#version 450\nvoid main() {}\n", "N", 8), "#version 450\n#define N 8\nvoid main() {}\n");
        assert_eq!(with_define("void main() {}", "N", 2), "#define N 2\nvoid main() {}");
    }

    #[test]
    fn the_deinterleave_draws_come_in_the_attachment_counts_of_each_factor() {
        for (_, define, values) in variants() {
            assert_eq!(define, "ATTACHMENTS");
            assert_eq!(values, [4, 8], "2x2: 4 layers in one draw; 4x4: 16 layers in draws of 8");
        }
    }

    #[test]
    fn programs_are_found_by_extension_in_path_order() -> std::io::Result<()> {
        let dir = std::env::temp_dir().join(format!("dssao-discover-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        for name in ["b-pass.frag", "a.comp", "notes.md", "c.vert"] {
            std::fs::write(dir.join(name), "")?;
        }
        let found = sorted_files(&dir, |p| stage_of(p).is_some())?;
        let names: Vec<(String, Option<Stage>, String)> = found.iter().map(|p| (file_name(p), stage_of(p), stem(p))).collect();
        std::fs::remove_dir_all(&dir)?;
        assert_eq!(
            names,
            [
                ("a.comp".to_string(), Some(Stage::Compute), "a".to_string()),
                ("b-pass.frag".to_string(), Some(Stage::Fragment), "b_pass".to_string()),
                ("c.vert".to_string(), Some(Stage::Vertex), "c".to_string()),
            ]
        );
        Ok(())
    }
}
