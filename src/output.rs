//! Writing result files so that a failed write loses nothing: each file is written to a
//! temporary file beside it and renamed into place only when complete, so an existing file
//! is never left truncated and a failure leaves no empty file behind.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

fn temporary(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Runs `write` on a temporary path beside `path` and renames the result to `path`.
pub fn atomically(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temporary(path);
    let result = write(&tmp).and_then(|()| {
        std::fs::rename(&tmp, path).map_err(|source| Error::Io { context: format!("cannot write {}", path.display()), source })
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Writes `bytes` to `path`, atomically.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    atomically(path, |tmp| {
        std::fs::write(tmp, bytes).map_err(|source| Error::Io { context: format!("cannot write {}", path.display()), source })
    })
}

/// Refuses an image path that does not end in `.png` (only PNG is written).
pub fn check_png(path: &Path, flag: &str) -> Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => Ok(()),
        _ => Err(Error::Usage(format!("{flag} {}: only PNG files are written; name it .png", path.display()))),
    }
}

/// Saves `img` as a PNG at `path`, atomically.
pub fn save_png<P, C>(img: &image::ImageBuffer<P, C>, path: &Path) -> Result<()>
where
    P: image::PixelWithColorType,
    [P::Subpixel]: image::EncodableLayout,
    C: std::ops::Deref<Target = [P::Subpixel]>,
{
    atomically(path, |tmp| {
        img.save_with_format(tmp, image::ImageFormat::Png).map_err(|e| Error::Image { path: path.to_path_buf(), message: e.to_string() })
    })
}

/// `value` as pretty JSON (and a final newline) into `path`, atomically.
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<()> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::Io { context: format!("cannot write {}", path.display()), source: e.into() })?;
    write(path, (text + "\n").as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_nothing_and_a_good_one_replaces() {
        let dir = std::env::temp_dir().join(format!("dssao-output-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("a.json");
        write(&path, b"first").expect("write");
        let failed = atomically(&path, |tmp| {
            std::fs::write(tmp, b"half").expect("tmp");
            Err(Error::Usage("failed".into()))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).expect("read"), b"first");
        assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 1, "no temporary file left");
        assert!(check_png(Path::new("x.jpg"), "--output").is_err() && check_png(Path::new("x.PNG"), "--output").is_ok());
        let _ = std::fs::remove_dir_all(dir);
    }
}
