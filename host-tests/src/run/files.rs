//! Output files written atomically: through `<file>.partial` next to the target, renamed
//! onto it when complete, removed on failure or on a signal, so that an interrupted or failed
//! run leaves no partial file. Symbolic links are followed (a link stays a link).

use std::io::Write;
use std::path::{Path, PathBuf};

/// A file could not be written: its path and the I/O error.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct FileError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    #[source]
    pub source: std::io::Error,
}

impl FileError {
    /// The error `source` on `path`.
    pub fn new(path: &Path, source: std::io::Error) -> Self {
        Self {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Partial files of this process not yet committed or removed: what the signal handler of
/// [`remove_partial_files_on_signal`] deletes.
static PARTIAL: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

pub(crate) fn partial_files() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    PARTIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// On SIGINT, SIGTERM or SIGHUP: removes every partial output file and exits with status
/// `128 + signal` (130 for SIGINT, 143 for SIGTERM), so an interrupted run leaves no file.
pub fn remove_partial_files_on_signal() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            for p in partial_files().drain(..) {
                let _ = std::fs::remove_file(p);
            }
            std::process::exit(128 + sig);
        }
    });
    Ok(())
}

/// The file a path names, following symbolic links (also dangling ones, whose target is
/// created): output written "to a link" goes to its target and the link stays.
pub(crate) fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

/// The partial file of `target`: `<name>.partial` beside it.
pub(crate) fn partial_of(target: &Path) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    target.with_file_name(name)
}

/// Writes `bytes` to `path` atomically (through its partial file).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    let target = follow_links(path).map_err(|e| FileError::new(path, e))?;
    let tmp = partial_of(&target);
    partial_files().push(tmp.clone());
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.flush()))
        .map_err(|e| FileError::new(&tmp, e))
        .and_then(|()| std::fs::rename(&tmp, &target).map_err(|e| FileError::new(&target, e)));
    partial_files().retain(|p| p != &tmp);
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
