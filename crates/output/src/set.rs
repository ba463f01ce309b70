//! [`OutputSet`]: the files of one command, written into a private staging directory inside
//! `--out` and put in place together, under a lock (see `docs/interfaces.md`, "Outputs").

use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::OutputError;
use super::cleanup::{self, Pending};

/// The lock file every command creates in `--out` before its work and removes when it ends.
pub const LOCK_FILE: &str = ".mecanum.lock";

/// Names beginning with this are the output machinery's own (lock, manifests, staging and
/// previous-set directories); no output file may have one.
pub const RESERVED_PREFIX: &str = ".mecanum";

const STAGING_PREFIX: &str = ".mecanum-staging-";
const PREVIOUS_PREFIX: &str = ".mecanum-previous-";

/// The manifest of `command`'s files in `--out`: one file name per line, written last.
pub fn manifest_name(command: &str) -> String {
    format!(".mecanum-{command}.files")
}

static NEXT_ID: AtomicU64 = AtomicU64::new(0);

/// The output files of one command run: a transaction on `--out`.
///
/// [`OutputSet::begin`] checks `--out` (creating it if missing), takes its lock and creates
/// the staging directory, all before the command's work, so that an unusable `--out` is
/// reported before minutes of computing. [`OutputSet::write`] puts files into the staging
/// directory only; [`OutputSet::commit`] moves them into `--out`, replacing the command's
/// previous set (the files its manifest lists) as a whole: on an error in the middle the
/// previous set is restored. Dropped without a commit (an error, a panic), or interrupted by
/// SIGINT/SIGTERM/SIGHUP, the set removes its staging directory, its lock and the directories
/// it created, and `--out` is as before.
#[derive(Debug)]
pub struct OutputSet {
    out: PathBuf,
    /// The manifest's file name in `out` (see [`manifest_name`]).
    manifest: String,
    pending: Pending,
    files: Vec<String>,
    finished: bool,
}

impl OutputSet {
    /// Checks `out`, creates it if missing, takes its lock ([`LOCK_FILE`]) and creates a
    /// fresh staging directory in it for the files of `command` (`simulate`, `tune`, ...).
    ///
    /// # Errors
    /// [`OutputError::Unusable`] when `out` exists and is not a directory, is a dangling
    /// symbolic link, or cannot be created or written in; [`OutputError::Busy`] when
    /// another run holds the lock.
    pub fn begin(out: &Path, command: &str) -> Result<Self, OutputError> {
        Self::begin_with_manifest(out, command, manifest_name(command))
    }

    /// [`OutputSet::begin`] with the manifest file `manifest` (a plain name in `out`), for a
    /// command whose set is one file the user names ([`OutputSet::begin_file`]).
    pub(super) fn begin_with_manifest(
        out: &Path,
        command: &str,
        manifest: String,
    ) -> Result<Self, OutputError> {
        check_out(out)?;
        let mut registry = cleanup::registry();
        let created = create_missing(out)?;
        let mut pending = Pending {
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            staging: PathBuf::new(),
            lock: PathBuf::new(),
            created,
        };
        let lock = out.join(LOCK_FILE);
        if let Err(e) = create_lock(&lock, command) {
            pending.undo(true);
            return Err(lock_error(out, &lock, e));
        }
        pending.lock = lock;
        match create_private_dir(out, STAGING_PREFIX) {
            Ok(staging) => pending.staging = staging,
            Err(e) => {
                pending.undo(true);
                return Err(unwritable(out, &e));
            }
        }
        registry.push(pending.clone());
        Ok(Self {
            out: out.to_path_buf(),
            manifest,
            pending,
            files: Vec::new(),
            finished: false,
        })
    }

    /// `--out`.
    pub fn dir(&self) -> &Path {
        &self.out
    }

    /// Where `name` will be once the set is committed.
    pub fn path(&self, name: &str) -> PathBuf {
        self.out.join(name)
    }

    /// The staging directory (private to this run; removed when the run ends).
    pub fn staging_dir(&self) -> &Path {
        &self.pending.staging
    }

    /// Writes the file `name` of the set (into the staging directory; nothing in `--out`
    /// changes before [`OutputSet::commit`]).
    ///
    /// # Errors
    /// [`OutputError::Write`] naming the file when `name` is not a plain file name, is given
    /// twice, or cannot be written (a full disk, a name too long for the file system).
    pub fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), OutputError> {
        self.write_with(name, |file| file.write_all(contents))
    }

    /// Writes the file `name` of the set by streaming into it (buffered), like
    /// [`OutputSet::write`].
    ///
    /// # Errors
    /// As [`OutputSet::write`], and whatever `fill` returns.
    pub fn write_with(
        &mut self,
        name: &str,
        fill: impl FnOnce(&mut io::BufWriter<fs::File>) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        check_name(name)
            .map_err(|m| OutputError::Write(format!("{}: {m}", self.path(name).display())))?;
        if self.files.iter().any(|f| f == name) {
            return Err(OutputError::Write(format!(
                "{}: written twice in one output set",
                self.path(name).display()
            )));
        }
        self.write_file(name, fill)?;
        self.files.push(name.to_owned());
        Ok(())
    }

    fn write_file(
        &self,
        name: &str,
        fill: impl FnOnce(&mut io::BufWriter<fs::File>) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        let staged = self.pending.staging.join(name);
        let file = {
            // Creating under the registry's lock: a signal handler removing the staging
            // directory never races with a file appearing in it.
            let _registry = cleanup::registry();
            create_new_file(&staged)
        };
        let result = file.and_then(|file| {
            let mut writer = io::BufWriter::with_capacity(1 << 20, file);
            fill(&mut writer)?;
            writer.into_inner().map_err(|e| e.into_error())?.sync_all()
        });
        result.map_err(|e| {
            let _ = fs::remove_file(&staged);
            OutputError::Write(format!(
                "cannot write {}: {e}; the previous files in {} are unchanged",
                self.path(name).display(),
                self.out.display()
            ))
        })
    }

    /// Puts the set in place: the files written replace the command's previous set in
    /// `--out` (the files of its manifest, stale ones removed), then the staging directory
    /// and the lock are removed. Returns the files' final paths, in the order written.
    ///
    /// # Errors
    /// [`OutputError::Write`] when a file cannot be put in place (the previous set is then
    /// restored) or a file name of the set is a directory in `--out`.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        let manifest = self.manifest.clone();
        let mut list = String::new();
        for name in &self.files {
            list.push_str(name);
            list.push('\n');
        }
        self.write_file(&manifest, |file| file.write_all(list.as_bytes()))?;
        let mut registry = cleanup::registry();
        let result = self.swap(&manifest);
        self.finish(&mut registry, result.is_err());
        drop(registry);
        result?;
        Ok(self.files.iter().map(|name| self.out.join(name)).collect())
    }

    /// Removes what is left of the run (staging directory, lock, and on failure the
    /// directories it created) and forgets it.
    fn finish(&mut self, registry: &mut Vec<Pending>, failed: bool) {
        if self.finished {
            return;
        }
        self.finished = true;
        self.pending.undo(failed);
        registry.retain(|p| p.id != self.pending.id);
    }

    /// The renames of [`OutputSet::commit`], undone in reverse order on the first error.
    fn swap(&self, manifest: &str) -> Result<(), OutputError> {
        let out = &self.out;
        let staging = &self.pending.staging;
        let old = read_manifest(&out.join(manifest));
        let new: Vec<&str> = self
            .files
            .iter()
            .map(String::as_str)
            .chain([manifest])
            .collect();
        let stale: Vec<&str> = old
            .iter()
            .map(String::as_str)
            .filter(|name| !new.contains(name))
            .collect();
        for name in new.iter().chain(&stale) {
            if fs::symlink_metadata(out.join(name)).is_ok_and(|m| m.is_dir()) {
                return Err(OutputError::Write(format!(
                    "cannot replace {}: it is a directory; nothing in {} was changed",
                    out.join(name).display(),
                    out.display()
                )));
            }
        }
        let previous = create_private_dir(out, PREVIOUS_PREFIX).map_err(|e| {
            OutputError::Write(format!(
                "cannot put the files in place in {}: {e}; nothing was changed",
                out.display()
            ))
        })?;
        let mut journal = Vec::new();
        let result = apply(out, staging, &previous, &new, &stale, &mut journal);
        if result.is_err() {
            undo(out, staging, &previous, &journal);
        }
        let _ = fs::remove_dir_all(&previous);
        if let Ok(dir) = fs::File::open(out) {
            let _ = dir.sync_all();
        }
        result.map_err(|(name, e)| {
            OutputError::Write(format!(
                "cannot put {} in place: {e}; the previous files in {} were restored",
                out.join(name).display(),
                out.display()
            ))
        })
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.finished {
            let mut registry = cleanup::registry();
            self.finish(&mut registry, true);
        }
    }
}

/// One step of a commit, as it must be undone.
#[derive(Debug)]
enum Step {
    /// The old `out/name` was kept as `previous/name` (a hard link, or moved there).
    Kept(String),
    /// `staging/name` was renamed to `out/name`.
    Placed(String),
}

fn apply(
    out: &Path,
    staging: &Path,
    previous: &Path,
    new: &[&str],
    stale: &[&str],
    journal: &mut Vec<Step>,
) -> Result<(), (String, io::Error)> {
    let fail = |name: &str| {
        let name = name.to_owned();
        move |e| (name, e)
    };
    for name in new {
        let target = out.join(name);
        if fs::symlink_metadata(&target).is_ok() {
            // A hard link keeps the old file for a rollback while `target` stays in place
            // until the rename replaces it; where links are not supported, move it aside.
            let kept = previous.join(name);
            fs::hard_link(&target, &kept)
                .or_else(|_| fs::rename(&target, &kept))
                .map_err(fail(name))?;
            journal.push(Step::Kept((*name).to_owned()));
        }
        fs::rename(staging.join(name), &target).map_err(fail(name))?;
        journal.push(Step::Placed((*name).to_owned()));
    }
    for name in stale {
        match fs::rename(out.join(name), previous.join(name)) {
            Ok(()) => journal.push(Step::Kept((*name).to_owned())),
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err((name.to_string(), e)),
        }
    }
    Ok(())
}

fn undo(out: &Path, staging: &Path, previous: &Path, journal: &[Step]) {
    for step in journal.iter().rev() {
        match step {
            Step::Placed(name) => {
                let kept = journal
                    .iter()
                    .any(|s| matches!(s, Step::Kept(k) if k == name));
                if !kept {
                    let _ = fs::rename(out.join(name), staging.join(name));
                }
            }
            Step::Kept(name) => {
                let _ = fs::rename(previous.join(name), out.join(name));
            }
        }
    }
}

/// The names of a manifest; a missing, unreadable or non-regular manifest lists nothing,
/// and lines that are not plain file names (or are reserved) are ignored.
fn read_manifest(path: &Path) -> Vec<String> {
    if !fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        return Vec::new();
    }
    let mut text = String::new();
    let read = fs::File::open(path).and_then(|f| f.take(1 << 20).read_to_string(&mut text));
    if read.is_err() {
        return Vec::new();
    }
    text.lines()
        .filter(|name| check_name(name).is_ok())
        .map(str::to_owned)
        .collect()
}

/// A file name of a set: one plain path component, not reserved.
pub(super) fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty()
        || name == "."
        || name == ".."
        || name.contains(['/', '\\', '\0'])
        || name.starts_with(RESERVED_PREFIX)
    {
        return Err(format!(
            "{name:?} is not a plain file name (no separators, not starting with \
             {RESERVED_PREFIX:?})"
        ));
    }
    Ok(())
}

/// `--out` must be a directory, a symbolic link to one, or missing.
fn check_out(out: &Path) -> Result<(), OutputError> {
    let shown = out.display();
    let expected = "expected a directory (created if missing)";
    match fs::symlink_metadata(out) {
        Ok(meta) if meta.file_type().is_symlink() => {
            let target = fs::read_link(out)
                .map(|t| t.display().to_string())
                .unwrap_or_else(|_| "?".to_owned());
            match fs::metadata(out) {
                Ok(meta) if meta.is_dir() => Ok(()),
                Ok(_) => Err(OutputError::Unusable(format!(
                    "--out {shown}: is a symbolic link to {target}, which is not a directory; \
                     {expected}"
                ))),
                Err(e) if e.kind() == io::ErrorKind::NotFound => {
                    Err(OutputError::Unusable(format!(
                        "--out {shown}: is a dangling symbolic link (to {target}, which does not \
                     exist); {expected}: remove the link or create its target"
                    )))
                }
                Err(e) => Err(OutputError::Unusable(format!(
                    "--out {shown}: {e}; {expected}"
                ))),
            }
        }
        Ok(meta) if meta.is_dir() => Ok(()),
        Ok(_) => Err(OutputError::Unusable(format!(
            "--out {shown}: exists and is not a directory; {expected}"
        ))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(OutputError::Unusable(format!(
            "--out {shown}: {e}; {expected}"
        ))),
    }
}

/// Creates `out` and its missing ancestors, one `create_dir` each; returns those it created,
/// outermost first (removed again if the run fails).
fn create_missing(out: &Path) -> Result<Vec<PathBuf>, OutputError> {
    let mut missing = Vec::new();
    let mut dir = out;
    loop {
        match fs::symlink_metadata(dir) {
            Ok(_) => break,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {
                missing.push(dir.to_path_buf());
                match dir.parent() {
                    Some(parent) if !parent.as_os_str().is_empty() => dir = parent,
                    _ => break,
                }
            }
            Err(e) => return Err(unwritable(out, &e)),
        }
    }
    let mut created = Vec::new();
    for dir in missing.into_iter().rev() {
        match fs::create_dir(&dir) {
            Ok(()) => created.push(dir),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && dir.is_dir() => {}
            Err(e) => {
                for dir in created.iter().rev() {
                    let _ = fs::remove_dir(dir);
                }
                return Err(OutputError::Unusable(format!(
                    "--out {}: cannot create the directory {}: {e}; expected a writable \
                     location",
                    out.display(),
                    dir.display()
                )));
            }
        }
    }
    Ok(created)
}

fn unwritable(out: &Path, e: &io::Error) -> OutputError {
    OutputError::Unusable(format!(
        "--out {}: cannot write in it ({e}); expected a writable directory",
        out.display()
    ))
}

/// The lock file: created exclusively (a symbolic link planted there counts as taken and is
/// never followed), holding the process id and the command.
fn create_lock(lock: &Path, command: &str) -> io::Result<()> {
    let mut file = create_new_file(lock)?;
    let written = writeln!(file, "{}\nmecanum {command}", std::process::id());
    if let Err(e) = written {
        let _ = fs::remove_file(lock);
        return Err(e);
    }
    Ok(())
}

fn lock_error(out: &Path, lock: &Path, e: io::Error) -> OutputError {
    if e.kind() != io::ErrorKind::AlreadyExists {
        return unwritable(out, &e);
    }
    let holder = match fs::symlink_metadata(lock) {
        Ok(meta) if meta.is_file() => {
            let mut text = String::new();
            let _ = fs::File::open(lock).and_then(|f| f.take(256).read_to_string(&mut text));
            let mut lines = text.lines();
            match (lines.next(), lines.next()) {
                (Some(pid), Some(command)) => format!("held by `{command}`, process {pid}"),
                _ => "held by another run".to_owned(),
            }
        }
        _ => "not a file mecanum made".to_owned(),
    };
    OutputError::Busy(format!(
        "--out {}: another run is writing there ({} exists, {holder}); wait for it to \
         finish, or remove that file if no mecanum run is using this directory",
        out.display(),
        lock.display()
    ))
}

/// Opens a new file exclusively: `O_CREAT | O_EXCL`, which fails on any existing entry,
/// a symbolic link included (never followed).
pub(super) fn create_new_file(path: &Path) -> io::Result<fs::File> {
    let mut options = fs::OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.mode(0o666);
    }
    options.open(path)
}

/// A new directory `dir/<prefix><pid>-<n>`, created exclusively (`mkdir` fails on an
/// existing entry, a symbolic link included), private to the user on Unix.
fn create_private_dir(dir: &Path, prefix: &str) -> io::Result<PathBuf> {
    let mut builder = fs::DirBuilder::new();
    #[cfg(unix)]
    {
        use std::os::unix::fs::DirBuilderExt;
        builder.mode(0o700);
    }
    let pid = std::process::id();
    let mut last = None;
    for attempt in 0..64 {
        let path = dir.join(format!("{prefix}{pid}-{attempt}"));
        match builder.create(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("no free name")))
}

/// The staging directory names this process tries, in order (for tests that plant links).
pub fn staging_candidates(dir: &Path) -> Vec<PathBuf> {
    let pid = std::process::id();
    (0..3)
        .map(|attempt| dir.join(format!("{STAGING_PREFIX}{pid}-{attempt}")))
        .collect()
}
