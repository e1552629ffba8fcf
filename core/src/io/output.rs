//! Writing output files without ever losing one: an output that is one of the command's inputs is
//! refused, and every output is written to a temporary file beside its target, then renamed over it
//! (atomic on one file system), so a failed or concurrent run never leaves a mixed or truncated file.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};

/// The path as the file system resolves it (the parent resolved when the file does not exist yet).
fn resolved(p: &Path) -> PathBuf {
    if let Ok(c) = p.canonicalize() {
        return c;
    }
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (parent.canonicalize(), p.file_name()) {
        (Ok(d), Some(f)) => d.join(f),
        _ => p.to_path_buf(),
    }
}

/// Whether two existing paths are one file (same device and inode: also a hard link).
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

/// Refuse an output `field` at `output` that is one of `inputs` (the same file, however spelled,
/// through a symbolic or a hard link).
pub fn refuse_overwrite(field: &str, output: &Path, inputs: &[&Path]) -> Result<()> {
    let out = resolved(output);
    match inputs
        .iter()
        .find(|i| resolved(i) == out || same_file(i, output))
    {
        Some(i) => Err(Error::invalid(
            field,
            format!(
                "{} is an input of this command ({}); it is not overwritten",
                output.display(),
                i.display()
            ),
        )),
        None => Ok(()),
    }
}

/// Refuse an output path whose extension is not one of `extensions` (case-insensitive).
pub fn require_extension(field: &str, output: &Path, extensions: &[&str]) -> Result<()> {
    let ext = output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if ext.as_deref().is_some_and(|e| extensions.contains(&e)) {
        return Ok(());
    }
    Err(Error::invalid(
        field,
        format!(
            "{}: the file name must end in .{}",
            output.display(),
            extensions.join(" or .")
        ),
    ))
}

/// Write `bytes` to `path` atomically: a temporary file beside it, flushed, then renamed over it.
/// A symbolic link is written through (the file it names is replaced, the link kept); a path that
/// is not a regular file (a device such as `/dev/stdout`, a FIFO) is written to directly, as a
/// stream; a directory is an error.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let io = |error| Error::Io {
        path: path.to_path_buf(),
        error,
    };
    if let Ok(meta) = std::fs::metadata(path) {
        if meta.is_dir() {
            return Err(Error::invalid(
                "output",
                format!("{} is a directory", path.display()),
            ));
        }
        if !meta.is_file() {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(io)?;
            return f.write_all(bytes).and_then(|()| f.flush()).map_err(io);
        }
        if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink()) {
            let target = path.canonicalize().map_err(io)?;
            return write_atomic(&target, bytes);
        }
    }
    let name = path
        .file_name()
        .map_or_else(|| std::ffi::OsString::from("output"), |n| n.to_os_string());
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(&name);
    tmp_name.push(format!(
        ".{}.{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let tmp = path.with_file_name(tmp_name);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}
