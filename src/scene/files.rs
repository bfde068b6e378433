//! Where a scene's external buffers come from, and the rules for reaching them: a URI is
//! percent-decoded, a `data:` URI decoded in memory, and a file URI resolved inside the
//! scene's folder only (absolute paths, `..` escapes and other schemes are refused unless
//! the caller allows outside paths); only regular files are read (no FIFOs or devices),
//! and never more than the bytes the glTF declares.

use std::io::Read as _;
use std::path::{Component, Path, PathBuf};

use base64::Engine as _;

/// The bytes behind a buffer URI (a relative file path, already percent-decoded).
pub trait Files {
    /// Exactly `len` bytes from the start of the file at `path`, or why not.
    fn read(&self, path: &str, len: u64) -> Result<Vec<u8>, String>;

    /// The whole file at `path` if it has at most `max` bytes, or why not (an image's
    /// length is not in the glTF). Sources without such files refuse.
    fn read_all(&self, path: &str, max: u64) -> Result<Vec<u8>, String> {
        let _ = max;
        Err(format!("{path:?}: this scene's source holds no image files"))
    }
}

/// The files of a scene's folder on disk.
pub struct Folder {
    pub base: PathBuf,
    /// Follow absolute paths and `..` out of the folder.
    pub allow_outside: bool,
}

/// Reads at most `len` bytes of the regular file at `path`; an error if it has fewer.
pub fn read_regular_file(path: &Path, len: u64) -> Result<Vec<u8>, String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!("{} is not a regular file", path.display()));
    }
    if meta.len() < len {
        return Err(format!("{} has {} bytes, fewer than the {len} it should have", path.display(), meta.len()));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut bytes = Vec::with_capacity(len as usize);
    file.take(len).read_to_end(&mut bytes).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if (bytes.len() as u64) < len {
        return Err(format!("{} ended after {} of its {len} bytes", path.display(), bytes.len()));
    }
    Ok(bytes)
}

impl Folder {
    /// `path` in the folder, if it exists and may be followed.
    fn resolve(&self, path: &str) -> Result<PathBuf, String> {
        let relative = Path::new(path);
        let escapes = relative.components().any(|c| matches!(c, Component::ParentDir | Component::RootDir | Component::Prefix(_)));
        if escapes && !self.allow_outside {
            return Err(format!("{path:?} lies outside the scene's folder (pass --allow-outside-paths to follow it)"));
        }
        let full = self.base.join(relative);
        if !self.allow_outside {
            // A symbolic link inside the folder may still point out of it.
            let (Ok(base), Ok(real)) = (self.base.canonicalize(), full.canonicalize()) else {
                return Err(format!("{path:?} is missing"));
            };
            if !real.starts_with(&base) {
                return Err(format!("{path:?} leads outside the scene's folder (pass --allow-outside-paths to follow it)"));
            }
        }
        if !full.exists() {
            return Err(format!("{path:?} is missing"));
        }
        Ok(full)
    }
}

impl Files for Folder {
    fn read(&self, path: &str, len: u64) -> Result<Vec<u8>, String> {
        read_regular_file(&self.resolve(path)?, len)
    }

    fn read_all(&self, path: &str, max: u64) -> Result<Vec<u8>, String> {
        let full = self.resolve(path)?;
        let len = std::fs::metadata(&full).map_err(|e| format!("cannot read {}: {e}", full.display()))?.len();
        if len > max {
            return Err(format!("{path:?} has {len} bytes, more than the {max} left of the scene's budget"));
        }
        read_regular_file(&full, len)
    }
}

/// Where a buffer's bytes come from.
#[derive(Debug, PartialEq, Eq)]
pub enum Source {
    /// Decoded from a `data:` URI.
    Data(Vec<u8>),
    /// A file path relative to the scene (percent-decoded).
    File(String),
}

/// Decodes a buffer URI; `max_bytes` bounds what a `data:` URI may decode to.
pub fn parse_uri(uri: &str, max_bytes: u64) -> Result<Source, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest.split_once(',').ok_or("its data: URI has no ','")?;
        if !header.ends_with(";base64") {
            return Err("its data: URI is not base64".into());
        }
        if payload.len() as u64 / 4 * 3 > max_bytes {
            return Err(format!("its data: URI holds more than the {max_bytes} bytes a scene may have"));
        }
        return base64::engine::general_purpose::STANDARD
            .decode(payload)
            .map(Source::Data)
            .map_err(|e| format!("its data: URI is not valid base64: {e}"));
    }
    if let Some((scheme, _)) = uri.split_once(':') {
        // A Windows drive letter is a path, any other scheme is not a file.
        if scheme.len() > 1 && scheme.chars().all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)) {
            return Err(format!("{uri:?}: only relative file paths and data: URIs are read, not {scheme}: URIs"));
        }
    }
    let decoded =
        percent_encoding::percent_decode_str(uri).decode_utf8().map_err(|_| format!("{uri:?} is not UTF-8 once percent-decoded"))?;
    if decoded.is_empty() || decoded.contains('\0') {
        return Err(format!("{uri:?} is not a file name"));
    }
    Ok(Source::File(decoded.into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uris_decode_and_refuse_what_they_should() {
        assert_eq!(parse_uri("my%20mesh.bin", 100), Ok(Source::File("my mesh.bin".into())));
        assert_eq!(parse_uri("data:application/octet-stream;base64,AAEC", 100), Ok(Source::Data(vec![0, 1, 2])));
        assert!(parse_uri("%FF%FE.bin", 100).unwrap_err().contains("UTF-8"));
        assert!(parse_uri("http://example.com/x.bin", 100).unwrap_err().contains("http"));
        assert!(parse_uri("data:text/plain,hello", 100).unwrap_err().contains("base64"));
        assert!(parse_uri(&format!("data:;base64,{}", "A".repeat(400)), 100).unwrap_err().contains("more than"));
    }

    #[test]
    fn a_folder_keeps_to_itself() {
        let dir = std::env::temp_dir().join(format!("dssao-files-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("inner")).expect("dir");
        std::fs::write(dir.join("inner/a.bin"), [7u8; 16]).expect("write");
        let folder = Folder { base: dir.join("inner"), allow_outside: false };
        assert_eq!(folder.read("a.bin", 4), Ok(vec![7; 4]));
        assert!(folder.read("a.bin", 17).unwrap_err().contains("fewer"));
        assert!(folder.read("../inner/a.bin", 4).unwrap_err().contains("outside"));
        assert!(folder.read("/etc/hostname", 1).unwrap_err().contains("outside"));
        assert!(folder.read("b.bin", 1).unwrap_err().contains("missing"));
        let open = Folder { base: dir.join("inner"), allow_outside: true };
        assert_eq!(open.read("../inner/a.bin", 2), Ok(vec![7; 2]));
        assert!(read_regular_file(Path::new("/dev/zero"), 4).unwrap_err().contains("not a regular file"));
        let _ = std::fs::remove_dir_all(dir);
    }
}
