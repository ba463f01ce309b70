//! What an unfinished output set leaves behind (its staging directory; a temporary file of
//! [`crate::write_atomically`]), and the signal handler that removes it on SIGINT, SIGTERM or
//! SIGHUP: [`install_signal_handler`], for a binary's `main` to call. The library never
//! installs it, so that a program embedding it keeps its own signal handling; without it a
//! signal ends the process by its default action, as SIGKILL does, and the next run into the
//! same directory removes what was left (the lock is the kernel's: it goes with the process).
//!
//! Every file-system step that creates or commits something of a set is taken while holding
//! [`registry`]; the handler takes it too before it cleans up, so it never runs in the middle
//! of a commit (it waits for the commit to finish, which takes a few renames) and never races
//! with the creation of a file in a staging directory it is removing.

use std::fs;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, Once, PoisonError};

/// What to remove if the set (or the atomic write) does not finish.
#[derive(Debug, Clone)]
pub(super) struct Pending {
    /// Its number in this process.
    pub(super) id: u64,
    /// The private staging directory (removed with everything in it), or a temporary file.
    pub(super) path: PathBuf,
}

impl Pending {
    /// What `path` is, with a number of its own.
    pub(super) fn new(path: PathBuf) -> Self {
        static NEXT_ID: AtomicU64 = AtomicU64::new(0);
        Self {
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            path,
        }
    }

    /// Removes it. Errors are ignored: this is the last resort. Never follows a symbolic
    /// link (`symlink_metadata`, and `remove_dir_all` does not follow the links inside).
    pub(super) fn undo(&self) {
        match fs::symlink_metadata(&self.path) {
            Ok(meta) if meta.is_dir() => {
                let _ = fs::remove_dir_all(&self.path);
            }
            Ok(_) => {
                let _ = fs::remove_file(&self.path);
            }
            Err(_) => {}
        }
    }
}

static PENDING: Mutex<Vec<Pending>> = Mutex::new(Vec::new());

/// The unfinished sets and writes of this process, locked.
pub(super) fn registry() -> MutexGuard<'static, Vec<Pending>> {
    PENDING.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Forgets the entry `id` (done, or undone by its owner).
pub(super) fn forget(registry: &mut Vec<Pending>, id: u64) {
    registry.retain(|p| p.id != id);
}

/// Installs (once per process; later calls do nothing) a thread that, on SIGINT, SIGTERM or
/// SIGHUP, removes what the unfinished sets and writes left and exits the process with
/// status 128 + the signal number, after `error: interrupted by signal N` on standard error.
///
/// For the `main` of a binary that owns its process (the `mecanum` command, xtask): it ends
/// the process, so a library or a language binding must not call it. If the handler cannot
/// be installed the signals keep their default action (the process dies and leaves its
/// staging directory, which the next run into that directory removes, as after SIGKILL).
///
/// ```no_run
/// // First thing in a binary's `main`:
/// mecanum_output::install_signal_handler();
/// // ... then the command's work, writing through `OutputSet`s ...
/// ```
pub fn install_signal_handler() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("mecanum-signals".to_owned())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    // Waits for a commit in progress; never released: the process exits.
                    let pending = registry();
                    for set in pending.iter() {
                        set.undo();
                    }
                    let left = if pending.is_empty() {
                        ""
                    } else {
                        "; removed the unfinished output"
                    };
                    eprintln!("error: interrupted by signal {signal}{left}");
                    std::process::exit(128 + signal);
                }
            });
    });
}
