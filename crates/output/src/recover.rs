//! What a killed run (SIGKILL, an out-of-memory kill, a power loss) left in `--out`, put
//! right by the next run while it holds the directory's lock, before it does anything else.
//!
//! A commit first creates its `.mecanum-previous-*` directory with a [`JOURNAL`] in it that
//! names the staging directory, the manifest and the files the previous set loses; then it
//! keeps each old file there and renames the new ones into place, the manifest last. So a
//! staging directory that still holds the manifest means the commit did not finish: it is
//! rolled back (the kept files return, the new files it had placed go). A staging directory
//! without the manifest means the new set is complete: the commit is rolled forward (the lost
//! files go). A staging directory without a previous-set directory is a run killed before its
//! commit: it is removed. Only real directories with the reserved names are touched, never
//! symbolic links.

use std::fs;
use std::io::{self, Read, Write};
use std::path::Path;

use super::manifest;
use super::set::{PREVIOUS_PREFIX, STAGING_PREFIX};

/// The journal file of a commit inside its previous-set directory (a reserved name, which no
/// output file can have).
pub(super) const JOURNAL: &str = ".mecanum-commit";

/// Writes the journal of a commit into `previous`: the staging directory's name, the
/// manifest's, and the names the new set loses.
pub(super) fn write_journal(
    previous: &Path,
    staging: &Path,
    manifest: &str,
    stale: &[&str],
) -> io::Result<()> {
    let mut text = String::new();
    let staging_name = staging
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| io::Error::other("staging directory without a UTF-8 name"))?;
    text.push_str(&format!("staging {staging_name}\nmanifest {manifest}\n"));
    for name in stale {
        text.push_str(&format!("stale {name}\n"));
    }
    let mut file = super::set::create_new_file(&previous.join(JOURNAL))?;
    file.write_all(text.as_bytes())?;
    file.sync_all()
}

/// Puts right what killed runs left in `out` (the caller holds `out`'s lock).
pub(super) fn leftovers(out: &Path) {
    let Ok(entries) = fs::read_dir(out) else {
        return;
    };
    let mut previous = Vec::new();
    let mut staging = Vec::new();
    for entry in entries.flatten() {
        let Ok(name) = entry.file_name().into_string() else {
            continue;
        };
        // `file_type` does not follow symbolic links.
        if !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        if name.starts_with(PREVIOUS_PREFIX) {
            previous.push(name);
        } else if name.starts_with(STAGING_PREFIX) {
            staging.push(name);
        }
    }
    for name in previous {
        finish_commit(out, &out.join(name));
    }
    for name in staging {
        let _ = fs::remove_dir_all(out.join(name));
    }
}

/// Rolls the interrupted commit whose previous-set directory is `previous` back or forward,
/// then removes `previous` (and its staging directory).
fn finish_commit(out: &Path, previous: &Path) {
    let mut text = String::new();
    let journal = fs::File::open(previous.join(JOURNAL))
        .and_then(|f| f.take(1 << 20).read_to_string(&mut text));
    if journal.is_ok() {
        let mut staging = None;
        let mut manifest_name = None;
        let mut stale = Vec::new();
        for line in text.lines() {
            match line.split_once(' ') {
                Some(("staging", name)) if name.starts_with(STAGING_PREFIX) => {
                    staging = Some(out.join(name));
                }
                Some(("manifest", name)) => manifest_name = Some(name.to_owned()),
                Some(("stale", name)) if super::set::check_name(name).is_ok() => {
                    stale.push(name.to_owned());
                }
                _ => {}
            }
        }
        if let (Some(staging), Some(manifest_name)) = (staging, manifest_name) {
            let staged_manifest = staging.join(&manifest_name);
            if fs::symlink_metadata(&staged_manifest).is_ok_and(|m| m.is_file()) {
                roll_back(out, previous, &staging, &staged_manifest);
            } else {
                for name in stale {
                    let _ = fs::remove_file(out.join(name));
                }
            }
            let _ = fs::remove_dir_all(&staging);
        }
    }
    // Without a journal the commit had renamed nothing yet.
    let _ = fs::remove_dir_all(previous);
}

/// Undoes an unfinished commit: the files it placed (those of its staged manifest that have
/// left the staging directory) are removed if they are still what it wrote, then the kept
/// old files return to their names.
fn roll_back(out: &Path, previous: &Path, staging: &Path, staged_manifest: &Path) {
    for entry in manifest::read(staged_manifest) {
        let placed = !staging.join(&entry.name).exists();
        let kept = fs::symlink_metadata(previous.join(&entry.name)).is_ok();
        if placed
            && !kept
            && manifest::ownership(out, &entry.name, Some(&entry), "") == manifest::Ownership::Own
        {
            let _ = fs::remove_file(out.join(&entry.name));
        }
    }
    let Ok(entries) = fs::read_dir(previous) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        if name == JOURNAL {
            continue;
        }
        let _ = fs::rename(entry.path(), out.join(name));
    }
    if let Ok(dir) = fs::File::open(out) {
        let _ = dir.sync_all();
    }
}
