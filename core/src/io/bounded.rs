//! Reading input files safely: only regular files are opened (a device, FIFO, socket or directory,
//! also behind a symbolic link, is refused before it is opened, so nothing blocks or streams
//! without end), and the size limit applies to the bytes actually read, not to what the file system
//! reports.

use std::io::Read;
use std::path::Path;

use crate::error::{Error, Result};

/// Largest text input read: scene, script, task and plan files (bytes).
pub const MAX_TEXT_BYTES: u64 = 64_000_000;

fn io_error(path: &Path, kind: std::io::ErrorKind, message: String) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        error: std::io::Error::new(kind, message),
    }
}

/// The bytes of the regular file `path`, at most `limit` of them; `what` names the kind of file in
/// the message of a file that is larger.
pub fn read_bounded(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>> {
    let io = |error| Error::Io {
        path: path.to_path_buf(),
        error,
    };
    let not_regular = || {
        io_error(
            path,
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a directory, device, FIFO or socket is never read)".into(),
        )
    };
    if !std::fs::metadata(path).map_err(io)?.is_file() {
        return Err(not_regular());
    }
    let file = std::fs::File::open(path).map_err(io)?;
    if !file.metadata().map_err(io)?.is_file() {
        return Err(not_regular());
    }
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(io_error(
            path,
            std::io::ErrorKind::InvalidData,
            format!("larger than {limit} bytes; {what} of at most {limit} bytes are read"),
        ));
    }
    Ok(bytes)
}

/// A text input file (UTF-8, at most [`MAX_TEXT_BYTES`]).
pub fn read_text(path: &Path) -> Result<String> {
    let bytes = read_bounded(path, MAX_TEXT_BYTES, "text inputs")?;
    String::from_utf8(bytes).map_err(|_| {
        io_error(
            path,
            std::io::ErrorKind::InvalidData,
            "not UTF-8 text".into(),
        )
    })
}
