//! # mecanum-output
//!
//! Writing the output files of the `mecanum` commands: [`OutputSet`], the transaction every
//! command writes its files through (a private staging directory inside `--out`, a lock, a
//! manifest, and a commit that replaces the previous set as a whole; [`OutputSet::begin_file`]
//! for a set of one named file), [`OutputFile`] for a file rendered in memory, and
//! [`write_atomically`] for a single file on its own. Failures are [`OutputError`]s, by kind.
//!
//! A set replaces or removes only what it wrote itself: its manifest records each file's
//! SHA-256, and a file at one of its names that the command did not write, or that changed
//! since, is refused ([`OutputError::Changed`]) unless [`SetOptions::force`]; the command's
//! input files never ([`OutputError::Input`]). The directory's lock is an OS advisory lock
//! that the kernel releases however the process ends, and the next run puts right what a
//! killed one left.
//!
//! A set left unfinished by an error or a panic cleans up after itself when dropped. On
//! SIGINT, SIGTERM or SIGHUP it does so only if the binary called [`install_signal_handler`]
//! in its `main`: the library never installs a handler (nor ends the process) on its own.
//!
//! ```
//! # fn main() -> Result<(), mecanum_output::OutputError> {
//! # let dir = tempfile::tempdir().expect("temporary directory");
//! # let out = dir.path().join("out");
//! let options = mecanum_output::SetOptions::default();
//! let mut set = mecanum_output::OutputSet::begin(&out, "example", &options)?;
//! set.write("a.txt", b"one")?;
//! set.write("b.txt", b"two")?;
//! // Nothing is in `out` yet; the commit puts both files in place together.
//! let written = set.commit()?;
//! assert_eq!(written, [out.join("a.txt"), out.join("b.txt")]);
//! # Ok(())
//! # }
//! ```
//!
//! The contract (where files go, what is atomic, the lock, the exit statuses) is in
//! `docs/interfaces.md`, section "Outputs".

mod cleanup;
mod error;
mod file;
mod identity;
mod lock;
mod manifest;
mod recover;
mod set;
mod single;

pub use cleanup::install_signal_handler;
pub use error::OutputError;
pub use file::OutputFile;
pub use lock::LOCK_FILE;
pub use set::{
    OutputSet, RESERVED_PREFIX, SetOptions, StagedFile, manifest_name, staging_candidates,
};

/// The longest file name most file systems accept, in bytes: output file names (and their
/// manifests) are checked against it before any work.
pub const MAX_FILE_NAME_BYTES: usize = 255;

use std::fs;
use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically, creating the parent directory if needed: to a new
/// temporary file beside it (created exclusively, so a symbolic link planted at that name is
/// never followed), then renamed over `path` (atomic within one directory on POSIX file
/// systems). For one file on its own; the commands write through [`OutputSet`]. Until the
/// rename, the temporary file is in the registry that [`install_signal_handler`]'s handler
/// removes.
///
/// # Errors
/// [`OutputError::Write`] naming the path when the directory cannot be created or the file
/// cannot be written or renamed; [`OutputError::Unusable`] when `path` has no file name.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), OutputError> {
    let io_error = |what: &str, e: std::io::Error| {
        OutputError::Write(format!("cannot {what} {}: {e}", path.display()))
    };
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(parent).map_err(|e| io_error("create the directory of", e))?;
    let file_name = path
        .file_name()
        .ok_or_else(|| OutputError::Unusable(format!("{} is not a file path", path.display())))?;
    let mut attempt = 0u32;
    let (pending, mut file) = loop {
        let mut temporary_name = std::ffi::OsString::from(".");
        temporary_name.push(file_name);
        temporary_name.push(format!(".tmp{}-{attempt}", std::process::id()));
        let temporary = parent.join(temporary_name);
        let mut registry = cleanup::registry();
        match set::create_new_file(&temporary) {
            Ok(file) => {
                let pending = cleanup::Pending::new(temporary);
                registry.push(pending.clone());
                break (pending, file);
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && attempt < 64 => {
                attempt += 1;
            }
            Err(e) => return Err(io_error("write", e)),
        }
    };
    let result = file.write_all(contents).and_then(|()| file.sync_all());
    let mut registry = cleanup::registry();
    let result = result.and_then(|()| fs::rename(&pending.path, path));
    if result.is_err() {
        pending.undo();
    }
    cleanup::forget(&mut registry, pending.id);
    result.map_err(|e| io_error("write", e))
}

#[cfg(test)]
mod tests;
