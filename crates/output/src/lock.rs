//! [`DirectoryLock`]: the lock of an output directory, an OS advisory lock (`flock`) on the
//! file [`LOCK_FILE`] in it. The kernel releases it however the process ends (an error, a
//! signal, SIGKILL, an out-of-memory kill), so a dead run never blocks the next one; the file
//! itself stays (it is never unlinked, so that two runs can never lock two different files of
//! the same name).

use std::fs;
use std::io::{self, Read, Seek, Write};
use std::path::{Path, PathBuf};

use super::OutputError;

/// The lock file of every output directory.
pub const LOCK_FILE: &str = ".mecanum.lock";

/// A held lock on an output directory; released when dropped (or when the process ends).
#[derive(Debug)]
pub(super) struct DirectoryLock {
    file: fs::File,
    path: PathBuf,
}

impl DirectoryLock {
    /// Takes the lock of `out` for `command`, without waiting: opens (or creates) `out`'s
    /// [`LOCK_FILE`] without following a symbolic link, locks it exclusively and writes the
    /// process id and the command into it (for the message another run shows).
    ///
    /// # Errors
    /// [`OutputError::Busy`] when another run holds the lock or something that is not a
    /// regular file is at its name; [`OutputError::Unusable`] when it cannot be created.
    pub(super) fn acquire(out: &Path, command: &str) -> Result<Self, OutputError> {
        let path = out.join(LOCK_FILE);
        let file = match open_no_follow(&path) {
            Ok(file) => file,
            Err(e)
                if e.kind() == io::ErrorKind::PermissionDenied
                    || e.kind() == io::ErrorKind::ReadOnlyFilesystem =>
            {
                return Err(super::set::unwritable(out, &e));
            }
            Err(_) if fs::symlink_metadata(&path).is_ok_and(|m| !m.is_file()) => {
                return Err(not_a_lock(out, &path));
            }
            Err(e) => return Err(super::set::unwritable(out, &e)),
        };
        if !fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
            return Err(not_a_lock(out, &path));
        }
        match file.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                return Err(busy(out, &path, &holder(&file)));
            }
            Err(fs::TryLockError::Error(e)) => {
                return Err(OutputError::Busy(format!(
                    "--out {}: cannot lock {}: {e}",
                    out.display(),
                    path.display()
                )));
            }
        }
        let mut lock = Self { file, path };
        // Who holds it, for another run's message; the lock does not depend on it.
        let _ = lock.record(command);
        Ok(lock)
    }

    fn record(&mut self, command: &str) -> io::Result<()> {
        self.file.set_len(0)?;
        self.file.rewind()?;
        write!(self.file, "{}\nmecanum {command}\n", std::process::id())
    }

    /// The lock file.
    pub(super) fn path(&self) -> &Path {
        &self.path
    }
}

/// Who holds the lock, from what it wrote into the file.
fn holder(file: &fs::File) -> String {
    let mut text = String::new();
    let _ = file.take(256).read_to_string(&mut text);
    let mut lines = text.lines();
    match (lines.next(), lines.next()) {
        (Some(pid), Some(command)) => format!("held by `{command}`, process {pid}"),
        _ => "held by another run".to_owned(),
    }
}

fn busy(out: &Path, lock: &Path, holder: &str) -> OutputError {
    OutputError::Busy(format!(
        "--out {}: another run is writing there ({} is locked, {holder}); wait for it to \
         finish",
        out.display(),
        lock.display()
    ))
}

fn not_a_lock(out: &Path, lock: &Path) -> OutputError {
    OutputError::Busy(format!(
        "--out {}: {} is not a lock file mecanum made (expected a regular file; a symbolic \
         link or a directory is never followed); remove it if no mecanum run is using this \
         directory",
        out.display(),
        lock.display()
    ))
}

/// Opens `path` for reading and writing, creating it if missing, never through a symbolic
/// link (`O_NOFOLLOW`: a link planted at the name fails to open and is left alone).
fn open_no_follow(path: &Path) -> io::Result<fs::File> {
    let mut options = fs::OpenOptions::new();
    options.read(true).write(true).create(true).truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.mode(0o666).custom_flags(libc::O_NOFOLLOW);
    }
    options.open(path)
}
