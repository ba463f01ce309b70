//! [`OutputSet::begin_file`]: the transaction of a command whose output is one file the user
//! names (`mecanum design --out GAINS.json`), with the same lock, staging directory and
//! manifest as a directory of files.

use std::fs;
use std::path::Path;

use super::set::check_name;
use super::{MAX_FILE_NAME_BYTES, OutputError, OutputSet, SetOptions, manifest_name};

impl OutputSet {
    /// Begins a set of the one file `file` in its directory: checks that `file` is not a
    /// directory, then [`OutputSet::begin`] on the parent (the current directory when there is
    /// none), with a manifest of its own per file name (`.mecanum-<command>-<name>.files`), so
    /// that files of the same command under different names in one directory are separate
    /// sets and never replace each other. The file itself is checked before the work, like
    /// the previous set's files: a file there that the command did not write (or that changed
    /// since) is refused without `options.force`, an input of the command always. Returns the
    /// set and the file name to write.
    ///
    /// # Errors
    /// [`OutputError::Unusable`] when `file` is a directory (or a link to one), has no file
    /// name, or has one that is not UTF-8, reserved ([`super::RESERVED_PREFIX`]) or too long for
    /// its manifest's name; otherwise as [`OutputSet::begin`] for the parent.
    pub fn begin_file(
        file: &Path,
        command: &str,
        options: &SetOptions,
    ) -> Result<(Self, String), OutputError> {
        let shown = file.display();
        let expected = "expected the path of a file to write";
        if fs::metadata(file).is_ok_and(|meta| meta.is_dir()) {
            return Err(OutputError::Unusable(format!(
                "--out {shown}: is a directory; {expected}"
            )));
        }
        let name = file
            .file_name()
            .ok_or_else(|| OutputError::Unusable(format!("--out {shown}: {expected}")))?
            .to_str()
            .ok_or_else(|| {
                OutputError::Unusable(format!("--out {shown}: the file name is not UTF-8"))
            })?
            .to_owned();
        check_name(&name).map_err(|why| OutputError::Unusable(format!("--out {shown}: {why}")))?;
        let manifest = manifest_name(&format!("{command}-{name}"));
        if manifest.len() > MAX_FILE_NAME_BYTES {
            return Err(OutputError::Unusable(format!(
                "--out {shown}: the file name has {} bytes; expected at most {} (its manifest \
                 {manifest:?} must fit in a file name of {MAX_FILE_NAME_BYTES} bytes)",
                name.len(),
                name.len() - (manifest.len() - MAX_FILE_NAME_BYTES)
            )));
        }
        let parent = file
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let set = Self::begin_with_manifest(parent, command, manifest, options, Some(&name))?;
        Ok((set, name))
    }
}
