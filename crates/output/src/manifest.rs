//! A command's manifest in `--out`: the files of its last set with the SHA-256 of each, one
//! `<hex digest>  <name>` line per file (the format of `sha256sum`, so `sha256sum -c` checks
//! it from `--out`), written last by the commit. Manifests of names alone (one per line,
//! from before the digests were recorded) are read too: their files count as the command's,
//! as they always did.
//!
//! [`Ownership`] is what a new set may do with a file at one of its names: replace or remove
//! it only if it is the command's, unchanged since it was written.

use std::fs;
use std::io::{self, Read};
use std::path::Path;

use sha2::{Digest as _, Sha256};

use super::set::check_name;

/// A SHA-256 digest.
pub(super) type Digest = [u8; 32];

/// The longest manifest read, in bytes (a set's file names with their digests fit many times).
const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// One line of a manifest.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Entry {
    /// The file's name in `--out`.
    pub(super) name: String,
    /// Its content's digest when written; `None` in a manifest of names alone.
    pub(super) digest: Option<Digest>,
}

/// The entries of a manifest; a missing, unreadable or non-regular manifest lists nothing,
/// and lines that are not plain file names (or are reserved) are ignored.
pub(super) fn read(path: &Path) -> Vec<Entry> {
    if !fs::symlink_metadata(path).is_ok_and(|m| m.is_file()) {
        return Vec::new();
    }
    let mut text = String::new();
    let read =
        fs::File::open(path).and_then(|f| f.take(MAX_MANIFEST_BYTES).read_to_string(&mut text));
    if read.is_err() {
        return Vec::new();
    }
    text.lines().filter_map(parse_line).collect()
}

fn parse_line(line: &str) -> Option<Entry> {
    let hashed = line
        .get(..64)
        .and_then(from_hex)
        .zip(line.get(64..).and_then(|rest| rest.strip_prefix("  ")));
    let (digest, name) = match hashed {
        Some((digest, name)) => (Some(digest), name),
        None => (None, line),
    };
    check_name(name).ok()?;
    Some(Entry {
        name: name.to_owned(),
        digest,
    })
}

/// The text of a manifest of `files` (name and digest), in the order given.
pub(super) fn render(files: &[(String, Digest)]) -> String {
    let mut text = String::new();
    for (name, digest) in files {
        text.push_str(&to_hex(digest));
        text.push_str("  ");
        text.push_str(name);
        text.push('\n');
    }
    text
}

fn to_hex(digest: &Digest) -> String {
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

fn from_hex(text: &str) -> Option<Digest> {
    let mut digest = [0u8; 32];
    for (i, byte) in digest.iter_mut().enumerate() {
        *byte = u8::from_str_radix(text.get(2 * i..2 * i + 2)?, 16).ok()?;
    }
    text.bytes()
        .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        .then_some(digest)
}

/// A writer that computes the SHA-256 of what passes through it.
#[derive(Debug)]
pub(super) struct Hashing<W> {
    pub(super) inner: W,
    hasher: Sha256,
}

impl<W> Hashing<W> {
    pub(super) fn new(inner: W) -> Self {
        Self {
            inner,
            hasher: Sha256::new(),
        }
    }

    /// The digest of everything written, and the inner writer.
    pub(super) fn finish(self) -> (Digest, W) {
        (self.hasher.finalize().into(), self.inner)
    }
}

impl<W: io::Write> io::Write for Hashing<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let written = self.inner.write(buf)?;
        self.hasher.update(&buf[..written]);
        Ok(written)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

/// The digest of the regular file at `path` (never through a symbolic link).
fn digest_of(path: &Path) -> io::Result<Digest> {
    let mut file = fs::File::open(path)?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    loop {
        let n = file.read(&mut buffer)?;
        if n == 0 {
            return Ok(hasher.finalize().into());
        }
        hasher.update(&buffer[..n]);
    }
}

/// What is at one name of a set in `--out`, as the set may treat it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Ownership {
    /// Nothing: the name is free.
    Absent,
    /// The command's file, unchanged since it was written (or listed by a manifest of names
    /// alone): the set may replace or remove it.
    Own,
    /// A directory: no set replaces one.
    Directory,
    /// Something the set must not replace or remove without `force`: why, for the message.
    Foreign(String),
}

/// What `out/name` is to `command`, whose previous manifest entry for it is `entry`.
pub(super) fn ownership(out: &Path, name: &str, entry: Option<&Entry>, command: &str) -> Ownership {
    let path = out.join(name);
    let meta = match fs::symlink_metadata(&path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ownership::Absent,
        Err(e) => return Ownership::Foreign(format!("cannot be examined ({e})")),
    };
    if meta.is_dir() {
        return Ownership::Directory;
    }
    let Some(entry) = entry else {
        return Ownership::Foreign(format!(
            "exists and was not written there by `mecanum {command}`"
        ));
    };
    let Some(expected) = entry.digest else {
        return Ownership::Own;
    };
    if !meta.is_file() {
        return Ownership::Foreign(format!(
            "was replaced by a symbolic link or a special file after `mecanum {command}` wrote it"
        ));
    }
    match digest_of(&path) {
        Ok(digest) if digest == expected => Ownership::Own,
        Ok(_) => Ownership::Foreign(format!(
            "was changed after `mecanum {command}` wrote it (its content no longer matches the \
             SHA-256 recorded)"
        )),
        Err(e) => Ownership::Foreign(format!("cannot be read to check it ({e})")),
    }
}
