//! What every fuzz target shares: the input written to a file where the real, path-based reader
//! opens it (beside a `models/` link, so that tasks and scripts that name the repository's models
//! reach the object and past it), and the rule checked: read or refused with a one-line error,
//! never a panic, an abort or a hang.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// A private directory per fuzzing process: `models` links to the repository's models, tasks go
/// in `plans/` and scripts in `examples/scripts/`, as in the repository, so `../models/...` and
/// `../../models/...` resolve.
fn root() -> &'static Path {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    ROOT.get_or_init(|| {
        let root = std::env::temp_dir().join(format!("graspless-fuzz-{}", std::process::id()));
        for dir in ["plans", "examples/scripts", "scenes"] {
            std::fs::create_dir_all(root.join(dir)).unwrap();
        }
        let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
        let link = root.join("models");
        if !link.exists() {
            std::os::unix::fs::symlink(models, &link).unwrap();
        }
        root
    })
}

/// Write `data` to `dir/input.ext` under the private root and give `read` its path; an error must
/// be one line.
pub fn check<T>(
    dir: &str,
    ext: &str,
    data: &[u8],
    read: impl FnOnce(&Path) -> graspless::Result<T>,
) {
    let path = root().join(dir).join(format!("input.{ext}"));
    std::fs::write(&path, data).unwrap();
    if let Err(e) = read(&path) {
        let message = e.to_string();
        assert!(!message.contains('\n'), "a multi-line error: {message}");
    }
}
