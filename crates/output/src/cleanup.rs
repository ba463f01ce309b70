//! What an unfinished output set leaves behind (its staging directory, its lock, the
//! directories it created), and the signal handler that removes it on SIGINT, SIGTERM or
//! SIGHUP: [`install_signal_handler`], for a binary's `main` to call. The library never
//! installs it, so that a program embedding it keeps its own signal handling; without it a
//! signal ends the process by its default action, as SIGKILL does.
//!
//! Every file-system step that creates or commits something of a set is taken while holding
//! [`registry`]; the handler takes it too before it cleans up, so it never runs in the middle
//! of a commit (it waits for the commit to finish, which takes a few renames) and never races
//! with the creation of a file in a staging directory it is removing.

use std::fs;
use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard, Once, PoisonError};

/// What to remove if the set is not committed.
#[derive(Debug, Clone)]
pub(super) struct Pending {
    /// The set's number in this process.
    pub(super) id: u64,
    /// The private staging directory (removed with everything in it).
    pub(super) staging: PathBuf,
    /// The lock file in `--out`.
    pub(super) lock: PathBuf,
    /// Directories the set created, outermost first (each removed only if empty).
    pub(super) created: Vec<PathBuf>,
}

impl Pending {
    /// Removes the staging directory and the lock and, if `remove_created`, the directories
    /// the set created (when they are empty). Errors are ignored: this is the last resort.
    pub(super) fn undo(&self, remove_created: bool) {
        let _ = fs::remove_dir_all(&self.staging);
        let _ = fs::remove_file(&self.lock);
        if remove_created {
            for dir in self.created.iter().rev() {
                let _ = fs::remove_dir(dir);
            }
        }
    }
}

static PENDING: Mutex<Vec<Pending>> = Mutex::new(Vec::new());

/// The sets of this process that are not finished, locked.
pub(super) fn registry() -> MutexGuard<'static, Vec<Pending>> {
    PENDING.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Installs (once per process; later calls do nothing) a thread that, on SIGINT, SIGTERM or
/// SIGHUP, removes what the unfinished sets left and exits the process with status 128 + the
/// signal number, after `error: interrupted by signal N` on standard error.
///
/// For the `main` of a binary that owns its process (the `mecanum` command, xtask): it ends
/// the process, so a library or a language binding must not call it. If the handler cannot
/// be installed the signals keep their default action (the process dies and may leave the
/// staging directory and the lock behind, as after SIGKILL).
///
/// ```no_run
/// fn main() {
///     mecanum_output::install_signal_handler();
///     // ... the command's work, writing through `OutputSet`s ...
/// }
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
                        set.undo(true);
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
