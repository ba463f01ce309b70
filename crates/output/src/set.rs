//! [`OutputSet`]: the files of one command, written into a private staging directory inside
//! `--out` and put in place together, under the directory's lock (see `docs/interfaces.md`,
//! "Outputs").

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::OutputError;
use super::cleanup::{self, Pending};
use super::identity::Inputs;
use super::lock::DirectoryLock;
use super::manifest::{self, Digest, Entry, Hashing, Ownership};
use super::recover;

/// Names beginning with this are the output machinery's own (lock, manifests, staging and
/// previous-set directories); no output file may have one.
pub const RESERVED_PREFIX: &str = ".mecanum";

pub(super) const STAGING_PREFIX: &str = ".mecanum-staging-";
pub(super) const PREVIOUS_PREFIX: &str = ".mecanum-previous-";

/// The manifest of `command`'s files in `--out`: one `<SHA-256>  <name>` line per file,
/// written last.
pub fn manifest_name(command: &str) -> String {
    format!(".mecanum-{command}.files")
}

/// What a set may replace or remove besides the command's own unchanged files, and what it
/// must never: the command's `--force` and its input files.
#[derive(Debug, Clone, Default)]
pub struct SetOptions {
    /// Replace or remove a file at one of the set's names that the command did not write
    /// there, or that changed since it did (`--force`). Without it such a file makes the set
    /// refuse ([`OutputError::Changed`]).
    pub force: bool,
    /// The command's input files (scenario, trajectory files, study; standard input is not
    /// one). A set never replaces or removes one of them, `force` or not
    /// ([`OutputError::Input`]); compared by device and inode, whatever path names them.
    pub inputs: Vec<PathBuf>,
}

/// The file of a set being written, handed to [`OutputSet::write_with`]'s closure: buffered,
/// and hashed on the way for the manifest.
#[derive(Debug)]
pub struct StagedFile(Hashing<io::BufWriter<fs::File>>);

impl Write for StagedFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.0.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.0.flush()
    }
}

/// The output files of one command run: a transaction on `--out`.
///
/// [`OutputSet::begin`] checks `--out` (creating it if missing), takes its lock, puts right
/// what a killed run left, checks that every file the command's previous set has is still
/// what it wrote, and creates the staging directory, all before the command's work, so that
/// an unusable `--out` or a file the user changed is reported before minutes of computing.
/// [`OutputSet::write`] puts files into the staging directory only; [`OutputSet::commit`]
/// moves them into `--out`, replacing the command's previous set (the files its manifest
/// lists) as a whole: on an error in the middle the previous set is restored. Dropped
/// without a commit (an error, a panic) the set removes its staging directory and `--out`
/// is as before. A set never removes a directory other than its own staging ones.
#[derive(Debug)]
pub struct OutputSet {
    out: PathBuf,
    command: String,
    /// The manifest's file name in `out` (see [`manifest_name`]).
    manifest: String,
    force: bool,
    inputs: Inputs,
    lock: DirectoryLock,
    pending: Pending,
    files: Vec<(String, Digest)>,
    finished: bool,
}

impl OutputSet {
    /// Checks `out`, creates it if missing, takes its lock ([`crate::LOCK_FILE`]), recovers
    /// what a killed run left, checks the command's previous set and creates a fresh staging
    /// directory in `out` for the files of `command` (`simulate`, `tune`, ...).
    ///
    /// # Errors
    /// [`OutputError::Unusable`] when `out` exists and is not a directory, is a dangling
    /// symbolic link, or cannot be created or written in; [`OutputError::Busy`] when
    /// another run holds the lock; [`OutputError::Changed`] when a file of the previous set
    /// changed since it was written (unless `options.force`); [`OutputError::Input`] when
    /// one is an input of the command.
    pub fn begin(out: &Path, command: &str, options: &SetOptions) -> Result<Self, OutputError> {
        Self::begin_with_manifest(out, command, manifest_name(command), options, None)
    }

    /// [`OutputSet::begin`] with the manifest file `manifest` (a plain name in `out`); `only`
    /// is the one file name of a set that has one ([`OutputSet::begin_file`]), checked
    /// before the work like the previous set's files.
    pub(super) fn begin_with_manifest(
        out: &Path,
        command: &str,
        manifest: String,
        options: &SetOptions,
        only: Option<&str>,
    ) -> Result<Self, OutputError> {
        check_out(out)?;
        create_missing(out)?;
        let lock = DirectoryLock::acquire(out, command)?;
        recover::leftovers(out);
        let mut set = Self {
            out: out.to_path_buf(),
            command: command.to_owned(),
            manifest,
            force: options.force,
            inputs: Inputs::new(&options.inputs),
            lock,
            pending: Pending::new(PathBuf::new()),
            files: Vec::new(),
            finished: true,
        };
        // Every file of the previous set is replaced or removed by the new one.
        let previous = manifest::read(&out.join(&set.manifest));
        let mut names: Vec<&str> = previous.iter().map(|e| e.name.as_str()).collect();
        names.extend(only);
        set.check_targets(&previous, &names)?;
        let mut registry = cleanup::registry();
        match create_private_dir(out, STAGING_PREFIX) {
            Ok(staging) => set.pending = Pending::new(staging),
            Err(e) => return Err(unwritable(out, &e)),
        }
        registry.push(set.pending.clone());
        set.finished = false;
        Ok(set)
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
        &self.pending.path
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
        fill: impl FnOnce(&mut StagedFile) -> io::Result<()>,
    ) -> Result<(), OutputError> {
        check_name(name)
            .map_err(|m| OutputError::Write(format!("{}: {m}", self.path(name).display())))?;
        if self.files.iter().any(|(f, _)| f == name) {
            return Err(OutputError::Write(format!(
                "{}: written twice in one output set",
                self.path(name).display()
            )));
        }
        let digest = self.write_file(name, fill)?;
        self.files.push((name.to_owned(), digest));
        Ok(())
    }

    fn write_file(
        &self,
        name: &str,
        fill: impl FnOnce(&mut StagedFile) -> io::Result<()>,
    ) -> Result<Digest, OutputError> {
        let staged = self.pending.path.join(name);
        let file = {
            // Creating under the registry's lock: a signal handler removing the staging
            // directory never races with a file appearing in it.
            let _registry = cleanup::registry();
            create_new_file(&staged)
        };
        let result = file.and_then(|file| {
            let mut writer = StagedFile(Hashing::new(io::BufWriter::with_capacity(1 << 20, file)));
            fill(&mut writer)?;
            let (digest, buffered) = writer.0.finish();
            buffered
                .into_inner()
                .map_err(|e| e.into_error())?
                .sync_all()?;
            Ok(digest)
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
    /// is removed and the lock released. Returns the files' final paths, in the order
    /// written.
    ///
    /// # Errors
    /// [`OutputError::Write`] when a file cannot be put in place (the previous set is then
    /// restored) or a file name of the set is a directory in `--out`;
    /// [`OutputError::Changed`] or [`OutputError::Input`] when a file at one of the names
    /// is not the command's to replace (as for [`OutputSet::begin`]); nothing is changed.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        let manifest = self.manifest.clone();
        let list = manifest::render(&self.files);
        self.write_file(&manifest, |file| file.write_all(list.as_bytes()))?;
        let mut registry = cleanup::registry();
        let result = self.swap(&manifest);
        self.finish(&mut registry);
        drop(registry);
        result?;
        Ok(self
            .files
            .iter()
            .map(|(name, _)| self.out.join(name))
            .collect())
    }

    /// Removes the staging directory and forgets it.
    fn finish(&mut self, registry: &mut Vec<Pending>) {
        if self.finished {
            return;
        }
        self.finished = true;
        self.pending.undo();
        cleanup::forget(registry, self.pending.id);
    }

    /// Refuses when a file at one of `names` is a directory, an input of the command, or
    /// (without `force`) not the command's unchanged file per its manifest `previous`.
    fn check_targets(&self, previous: &[Entry], names: &[&str]) -> Result<(), OutputError> {
        let manifest_path = self.out.join(&self.manifest);
        for name in names {
            let target = self.out.join(name);
            if let Some(input) = self.inputs.matching(&target) {
                return Err(OutputError::Input(format!(
                    "--out {}: {} is an input of this command ({}); this run would replace or \
                     remove it: choose another output",
                    self.out.display(),
                    target.display(),
                    input.display()
                )));
            }
            let entry = previous.iter().find(|e| e.name == *name);
            match manifest::ownership(&self.out, name, entry, &self.command) {
                Ownership::Absent | Ownership::Own => {}
                Ownership::Directory => {
                    return Err(OutputError::Write(format!(
                        "cannot replace {}: it is a directory; nothing in {} was changed",
                        target.display(),
                        self.out.display()
                    )));
                }
                Ownership::Foreign(_) if self.force => {}
                Ownership::Foreign(why) => {
                    return Err(OutputError::Changed(format!(
                        "--out {}: {} {why} (its manifest: {}); this run would replace or \
                         remove it: move it away, or give --force to replace it",
                        self.out.display(),
                        target.display(),
                        manifest_path.display()
                    )));
                }
            }
        }
        Ok(())
    }

    /// The renames of [`OutputSet::commit`], undone in reverse order on the first error.
    fn swap(&self, manifest: &str) -> Result<(), OutputError> {
        let out = &self.out;
        let staging = &self.pending.path;
        let old = manifest::read(&out.join(manifest));
        let new: Vec<&str> = self
            .files
            .iter()
            .map(|(name, _)| name.as_str())
            .chain([manifest])
            .collect();
        let stale: Vec<&str> = old
            .iter()
            .map(|e| e.name.as_str())
            .filter(|name| !new.contains(name))
            .collect();
        let files: Vec<&str> = new[..new.len() - 1].iter().chain(&stale).copied().collect();
        self.check_targets(&old, &files)?;
        let previous = create_private_dir(out, PREVIOUS_PREFIX)
            .and_then(|previous| {
                recover::write_journal(&previous, staging, manifest, &stale)
                    .map(|()| previous.clone())
                    .inspect_err(|_| {
                        let _ = fs::remove_dir_all(&previous);
                    })
            })
            .map_err(|e| {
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

    /// The lock file of `--out` (held until the set is committed or dropped).
    pub fn lock_file(&self) -> &Path {
        self.lock.path()
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        if !self.finished {
            let mut registry = cleanup::registry();
            self.finish(&mut registry);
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

/// A file name of a set: one plain path component, on one line, not reserved.
pub(super) fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty()
        || name == "."
        || name == ".."
        || name.contains(['/', '\\', '\0', '\n', '\r'])
        || name.starts_with(RESERVED_PREFIX)
    {
        return Err(format!(
            "{name:?} is not a plain file name (one line, no separators, not starting with \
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

/// Creates `out` and its missing ancestors, one `create_dir` each. A directory another run
/// creates at the same time counts as created; nothing created is ever removed again (a
/// concurrent run may be about to use it).
fn create_missing(out: &Path) -> Result<(), OutputError> {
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
    for dir in missing.into_iter().rev() {
        match fs::create_dir(&dir) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && dir.is_dir() => {}
            Err(e) => {
                return Err(OutputError::Unusable(format!(
                    "--out {}: cannot create the directory {}: {e}; expected a writable \
                     location",
                    out.display(),
                    dir.display()
                )));
            }
        }
    }
    Ok(())
}

pub(super) fn unwritable(out: &Path, e: &io::Error) -> OutputError {
    OutputError::Unusable(format!(
        "--out {}: cannot write in it ({e}); expected a writable directory",
        out.display()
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
