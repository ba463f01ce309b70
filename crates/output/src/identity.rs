//! [`FileId`]: which file a path names (its device and inode on Unix), so that a set can
//! refuse to replace or remove one of the command's own input files, whatever path or link
//! the input was given by.

use std::fs;
use std::path::{Path, PathBuf};

/// The identity of a file on disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct FileId {
    device: u64,
    inode: u64,
}

impl FileId {
    /// The file `path` names (following symbolic links, as reading it does); `None` when it
    /// cannot be examined.
    pub(super) fn of(path: &Path) -> Option<Self> {
        Self::from_metadata(&fs::metadata(path).ok()?)
    }

    /// The file at `path` itself (a symbolic link there is a file of its own).
    pub(super) fn at(path: &Path) -> Option<Self> {
        Self::from_metadata(&fs::symlink_metadata(path).ok()?)
    }

    #[cfg(unix)]
    fn from_metadata(meta: &fs::Metadata) -> Option<Self> {
        use std::os::unix::fs::MetadataExt;
        Some(Self {
            device: meta.dev(),
            inode: meta.ino(),
        })
    }

    #[cfg(not(unix))]
    fn from_metadata(_: &fs::Metadata) -> Option<Self> {
        None
    }
}

/// The command's input files, by identity, with the paths they were given by.
#[derive(Debug, Clone, Default)]
pub(super) struct Inputs {
    files: Vec<(FileId, PathBuf)>,
}

impl Inputs {
    /// The inputs among `paths` that exist (standard input, `-`, is not a file and is left
    /// out by the caller; a path that cannot be examined is read, and reported, by the
    /// command itself).
    pub(super) fn new(paths: &[PathBuf]) -> Self {
        let files = paths
            .iter()
            .filter_map(|path| FileId::of(path).map(|id| (id, path.clone())))
            .collect();
        Self { files }
    }

    /// The input that `target` is, if any.
    pub(super) fn matching(&self, target: &Path) -> Option<&Path> {
        let id = FileId::at(target)?;
        self.files
            .iter()
            .find(|(input, _)| *input == id)
            .map(|(_, path)| path.as_path())
    }
}
