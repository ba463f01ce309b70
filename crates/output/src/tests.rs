//! Unit tests of [`super::OutputSet`] and [`super::write_atomically`].

use std::ffi::OsString;
use std::fs;
use std::path::Path;

use super::*;

fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .expect("list")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn writes_whole_file_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let path = dir.path().join("sub").join("out.json");
    write_atomically(&path, b"{\"a\": 1}").expect("write");
    assert_eq!(fs::read(&path).expect("read back"), b"{\"a\": 1}");
    let entries: Vec<_> = fs::read_dir(path.parent().expect("parent"))
        .expect("list")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(entries, vec![OsString::from("out.json")]);
}

#[test]
fn unwritable_target_is_a_write_error_naming_the_path() {
    let dir = tempfile::tempdir().expect("temporary directory");
    // A directory cannot be replaced by a file.
    let target = dir.path().join("taken");
    fs::create_dir(&target).expect("mkdir");
    let error = write_atomically(&target, b"x").expect_err("must fail");
    assert!(
        matches!(error, OutputError::Write(ref m) if m.contains("taken")),
        "{error}"
    );
}

#[cfg(unix)]
#[test]
fn write_atomically_never_writes_through_a_planted_link() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let victim = dir.path().join("victim");
    fs::write(&victim, b"precious").expect("victim");
    let path = dir.path().join("out.json");
    for attempt in 0..3 {
        let planted = dir
            .path()
            .join(format!(".out.json.tmp{}-{attempt}", std::process::id()));
        std::os::unix::fs::symlink(&victim, planted).expect("plant");
    }
    write_atomically(&path, b"new").expect("write");
    assert_eq!(fs::read(&victim).expect("victim"), b"precious");
    assert_eq!(fs::read(&path).expect("out"), b"new");
}

fn digest(bytes: &[u8]) -> manifest::Digest {
    use sha2::Digest as _;
    sha2::Sha256::digest(bytes).into()
}

/// Commits `files` as `command`'s set in `out`.
fn commit(out: &Path, command: &str, files: &[(&str, &str)]) -> Result<(), OutputError> {
    let mut set = OutputSet::begin(out, command, &SetOptions::default())?;
    for (name, contents) in files {
        set.write(name, contents.as_bytes())?;
    }
    set.commit().map(|_| ())
}

#[test]
fn a_set_replaces_the_previous_one_and_removes_its_stale_files() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("a").join("out");
    commit(&out, "study", &[("x.txt", "1"), ("old.svg", "1")]).expect("first");
    fs::write(out.join("mine.txt"), "user's").expect("a file of the user");
    commit(&out, "other", &[("y.txt", "other")]).expect("another command");
    commit(&out, "study", &[("x.txt", "2"), ("new.svg", "2")]).expect("second");
    assert_eq!(
        names(&out),
        [
            ".mecanum-other.files",
            ".mecanum-study.files",
            LOCK_FILE,
            "mine.txt",
            "new.svg",
            "x.txt",
            "y.txt"
        ]
    );
    assert_eq!(fs::read_to_string(out.join("x.txt")).expect("x"), "2");
    assert_eq!(
        fs::read_to_string(out.join(".mecanum-study.files")).expect("manifest"),
        manifest::render(&[
            ("x.txt".to_owned(), digest(b"2")),
            ("new.svg".to_owned(), digest(b"2"))
        ])
    );
}

#[test]
fn a_failure_midway_leaves_the_previous_set_and_no_temporary() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("out");
    commit(&out, "study", &[("a.txt", "old a"), ("b.txt", "old b")]).expect("first");
    let before = names(&out);
    // A name too long for the file system, after one good file.
    let long = format!("{}.svg", "n".repeat(300));
    let error = commit(&out, "study", &[("a.txt", "new a"), (&long, "x")]).expect_err("too long");
    assert!(matches!(error, OutputError::Write(_)), "{error}");
    assert_eq!(names(&out), before);
    assert_eq!(fs::read_to_string(out.join("a.txt")).expect("a"), "old a");
    // A target that is a directory: refused at the commit, nothing replaced.
    fs::create_dir(out.join("c.txt")).expect("mkdir");
    let error = commit(&out, "study", &[("a.txt", "new a"), ("c.txt", "x")]).expect_err("dir");
    assert!(error.to_string().contains("is a directory"), "{error}");
    assert_eq!(fs::read_to_string(out.join("a.txt")).expect("a"), "old a");
    assert_eq!(fs::read_to_string(out.join("b.txt")).expect("b"), "old b");
    let mut expected = before.clone();
    expected.push("c.txt".to_owned());
    expected.sort();
    assert_eq!(names(&out), expected);
}

#[test]
fn a_set_dropped_without_commit_removes_its_staging_directory_and_no_directory_else() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("new").join("out");
    let mut set = OutputSet::begin(&out, "study", &SetOptions::default()).expect("begin");
    set.write("a.txt", b"a").expect("write");
    assert!(set.staging_dir().is_dir());
    drop(set);
    // A concurrent run may be about to use the directories: they stay, with the lock file.
    assert_eq!(names(&out), [LOCK_FILE]);
}

#[test]
fn a_second_run_on_a_locked_directory_fails_naming_the_lock() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("out");
    let first = OutputSet::begin(&out, "study", &SetOptions::default()).expect("begin");
    let error = OutputSet::begin(&out, "other", &SetOptions::default()).expect_err("locked");
    assert!(
        matches!(error, OutputError::Busy(ref m) if m.contains(LOCK_FILE) && m.contains("mecanum study")),
        "{error}"
    );
    drop(first);
    commit(&out, "other", &[("a.txt", "a")]).expect("free again");
    assert_eq!(names(&out), [".mecanum-other.files", LOCK_FILE, "a.txt"]);
}

#[cfg(unix)]
#[test]
fn planted_links_at_the_temporary_names_are_never_written_through() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("out");
    fs::create_dir(&out).expect("mkdir");
    let victim = dir.path().join("victim");
    fs::write(&victim, b"precious").expect("victim");
    let victim_dir = dir.path().join("victim-dir");
    fs::create_dir(&victim_dir).expect("victim dir");
    // Links at the staging names this process tries first, and at the final names.
    for staging in staging_candidates(&out).into_iter().take(2) {
        std::os::unix::fs::symlink(&victim_dir, staging).expect("plant");
    }
    std::os::unix::fs::symlink(&victim, out.join("a.txt")).expect("plant");
    // A link the command did not write is not its to replace, unless forced.
    assert!(matches!(
        commit(&out, "study", &[("a.txt", "new")]),
        Err(OutputError::Changed(_))
    ));
    commit_with(&out, "study", &[("a.txt", "new")], &force()).expect("commit");
    assert_eq!(fs::read(&victim).expect("victim"), b"precious");
    assert!(names(&victim_dir).is_empty());
    assert_eq!(fs::read(out.join("a.txt")).expect("a"), b"new");
    assert!(
        !fs::symlink_metadata(out.join("a.txt"))
            .expect("a")
            .file_type()
            .is_symlink()
    );
    // A link planted at the lock (in place of the lock file): the run refuses, the target is
    // untouched.
    fs::remove_file(out.join(LOCK_FILE)).expect("the lock file");
    std::os::unix::fs::symlink(&victim, out.join(LOCK_FILE)).expect("plant");
    let error = commit(&out, "study", &[("a.txt", "newer")]).expect_err("locked");
    assert!(error.to_string().contains(LOCK_FILE), "{error}");
    assert_eq!(fs::read(&victim).expect("victim"), b"precious");
}

#[test]
fn out_must_be_a_directory_or_missing() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let file = dir.path().join("file");
    fs::write(&file, "x").expect("file");
    let error = OutputSet::begin(&file, "study", &SetOptions::default()).expect_err("a file");
    assert!(
        matches!(error, OutputError::Unusable(ref m) if m.contains("not a directory")),
        "{error}"
    );
    let error = OutputSet::begin(&file.join("sub"), "study", &SetOptions::default())
        .expect_err("under a file");
    assert!(matches!(error, OutputError::Unusable(_)), "{error}");
    #[cfg(unix)]
    {
        let link = dir.path().join("dangling");
        std::os::unix::fs::symlink(dir.path().join("nowhere"), &link).expect("link");
        let error = OutputSet::begin(&link, "study", &SetOptions::default()).expect_err("dangling");
        assert!(
            matches!(error, OutputError::Unusable(ref m) if m.contains("dangling")),
            "{error}"
        );
        assert!(!dir.path().join("nowhere").exists());
    }
}

#[test]
fn reserved_and_path_names_are_refused() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let mut set = OutputSet::begin(dir.path(), "study", &SetOptions::default()).expect("begin");
    for name in ["", "..", "a/b", ".mecanum.lock", ".mecanum-study.files"] {
        assert!(set.write(name, b"x").is_err(), "{name:?}");
    }
    set.write("a", b"x").expect("a");
    assert!(set.write("a", b"x").is_err(), "twice");
}

#[test]
fn single_file_sets_have_a_manifest_each_and_refuse_a_directory() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let commit_file = |name: &str, contents: &str| {
        let (mut set, file) =
            OutputSet::begin_file(&dir.path().join(name), "design", &SetOptions::default())?;
        assert_eq!(file, name);
        set.write(&file, contents.as_bytes())?;
        set.commit().map(|_| ())
    };
    commit_file("a.json", "a1").expect("a");
    commit_file("b.json", "b1").expect("b");
    commit_file("a.json", "a2").expect("a again");
    // Another name in the same directory is another set: b.json is not stale for a.json.
    assert_eq!(
        names(dir.path()),
        [
            ".mecanum-design-a.json.files",
            ".mecanum-design-b.json.files",
            LOCK_FILE,
            "a.json",
            "b.json"
        ]
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("a.json")).expect("a"),
        "a2"
    );
    assert_eq!(
        fs::read_to_string(dir.path().join("b.json")).expect("b"),
        "b1"
    );
    let error = OutputSet::begin_file(dir.path(), "design", &SetOptions::default())
        .expect_err("a directory");
    assert!(
        matches!(error, OutputError::Unusable(ref m) if m.contains("is a directory")),
        "{error}"
    );
    let reserved = dir.path().join(LOCK_FILE);
    let error =
        OutputSet::begin_file(&reserved, "design", &SetOptions::default()).expect_err("reserved");
    assert!(matches!(error, OutputError::Unusable(_)), "{error}");
    // A name whose manifest would not fit in a file name is refused before any work.
    let long = dir.path().join(format!("{}.json", "g".repeat(240)));
    let error =
        OutputSet::begin_file(&long, "design", &SetOptions::default()).expect_err("too long");
    assert!(
        matches!(error, OutputError::Unusable(ref m) if m.contains("expected at most")),
        "{error}"
    );
    // Refused before the lock: nothing of the run is left.
    assert!(!dir.path().join(".mecanum-design-g").exists());
}

fn force() -> SetOptions {
    SetOptions {
        force: true,
        inputs: Vec::new(),
    }
}

/// Commits `files` as `command`'s set in `out` with `options`.
fn commit_with(
    out: &Path,
    command: &str,
    files: &[(&str, &str)],
    options: &SetOptions,
) -> Result<(), OutputError> {
    let mut set = OutputSet::begin(out, command, options)?;
    for (name, contents) in files {
        set.write(name, contents.as_bytes())?;
    }
    set.commit().map(|_| ())
}

#[test]
fn the_manifest_records_each_files_sha256_in_sha256sum_form() {
    let dir = tempfile::tempdir().expect("temporary directory");
    commit(dir.path(), "study", &[("a.txt", "abc")]).expect("commit");
    // SHA-256("abc"), FIPS 180-2 appendix B.1.
    assert_eq!(
        fs::read_to_string(dir.path().join(".mecanum-study.files")).expect("manifest"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad  a.txt\n"
    );
}

#[test]
fn a_file_the_user_changed_is_refused_before_the_work_and_force_overrides() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path();
    commit(out, "study", &[("a.txt", "1"), ("plot.svg", "1")]).expect("first");
    fs::write(out.join("plot.svg"), "the user's own figure").expect("user");
    // The next set would remove plot.svg (it has a.txt only): refused at `begin`, before any
    // work, naming the file.
    let error = OutputSet::begin(out, "study", &SetOptions::default()).expect_err("changed");
    assert!(
        matches!(error, OutputError::Changed(ref m) if m.contains("plot.svg") && m.contains("--force")),
        "{error}"
    );
    assert_eq!(
        fs::read_to_string(out.join("plot.svg")).expect("kept"),
        "the user's own figure"
    );
    // Replaced by a file of the same size: the digest, not the size, tells.
    fs::write(out.join("plot.svg"), "2").expect("user");
    assert!(OutputSet::begin(out, "study", &SetOptions::default()).is_err());
    commit_with(out, "study", &[("a.txt", "2")], &force()).expect("forced");
    assert!(!out.join("plot.svg").exists());
    assert_eq!(fs::read_to_string(out.join("a.txt")).expect("a"), "2");
}

#[test]
fn a_file_the_command_did_not_write_is_never_replaced_without_force() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path();
    fs::write(out.join("x.txt"), "mine").expect("user");
    let error = commit(out, "study", &[("x.txt", "new"), ("y.txt", "new")]).expect_err("foreign");
    assert!(
        matches!(error, OutputError::Changed(ref m) if m.contains("x.txt")),
        "{error}"
    );
    assert_eq!(fs::read_to_string(out.join("x.txt")).expect("x"), "mine");
    assert!(!out.join("y.txt").exists(), "the set is all or nothing");
    commit_with(out, "study", &[("x.txt", "new")], &force()).expect("forced");
    assert_eq!(fs::read_to_string(out.join("x.txt")).expect("x"), "new");
    // Once written by the command, it is the command's to replace.
    commit(out, "study", &[("x.txt", "newer")]).expect("own");
}

#[test]
fn manifests_of_names_alone_are_read_as_before() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path();
    fs::write(out.join(".mecanum-study.files"), "x.txt\nold.svg\n").expect("old manifest");
    fs::write(out.join("x.txt"), "anything").expect("x");
    fs::write(out.join("old.svg"), "anything").expect("old");
    commit(out, "study", &[("x.txt", "new")]).expect("commit");
    assert_eq!(fs::read_to_string(out.join("x.txt")).expect("x"), "new");
    assert!(!out.join("old.svg").exists());
    let manifest = fs::read_to_string(out.join(".mecanum-study.files")).expect("manifest");
    assert!(
        manifest.ends_with("  x.txt\n") && manifest.len() == 64 + 2 + 6,
        "{manifest}"
    );
}

#[cfg(unix)]
#[test]
fn an_input_of_the_command_is_never_replaced_even_forced() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let input = dir.path().join("victim.toml");
    fs::write(&input, "[robot]").expect("input");
    // Named through a link: the same file by device and inode.
    let link = dir.path().join("link.toml");
    std::os::unix::fs::symlink(&input, &link).expect("link");
    let options = SetOptions {
        force: true,
        inputs: vec![link],
    };
    let error = OutputSet::begin_file(&input, "design", &options).expect_err("input");
    assert!(
        matches!(error, OutputError::Input(ref m) if m.contains("victim.toml")),
        "{error}"
    );
    assert_eq!(fs::read_to_string(&input).expect("input"), "[robot]");
    // In a directory set: refused when the set would replace it.
    let options = SetOptions {
        force: true,
        inputs: vec![input.clone()],
    };
    let mut set = OutputSet::begin(dir.path(), "study", &options).expect("begin");
    set.write("victim.toml", b"{}").expect("staged");
    let error = set.commit().expect_err("input");
    assert!(matches!(error, OutputError::Input(_)), "{error}");
    assert_eq!(fs::read_to_string(&input).expect("input"), "[robot]");
}

#[test]
fn the_lock_file_stays_and_is_free_once_a_set_ends() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("out");
    commit(&out, "study", &[("a.txt", "1")]).expect("first");
    assert!(out.join(LOCK_FILE).is_file(), "never unlinked");
    let held = OutputSet::begin(&out, "study", &SetOptions::default()).expect("free");
    assert!(matches!(
        OutputSet::begin(&out, "other", &SetOptions::default()),
        Err(OutputError::Busy(_))
    ));
    drop(held);
    commit(&out, "other", &[("b.txt", "1")]).expect("free again");
}

/// The state a commit of `new` over the set `old` leaves when it is killed after `placed`
/// of its renames: the staging directory (with the manifest unless it was placed), the
/// previous-set directory with its journal and the kept files.
fn killed_commit(out: &Path, new: &[(&str, &str)], placed: usize, stale: &[&str]) {
    let staging = out.join(".mecanum-staging-4000000-0");
    let previous = out.join(".mecanum-previous-4000000-0");
    fs::create_dir(&staging).expect("staging");
    fs::create_dir(&previous).expect("previous");
    let manifest_name = ".mecanum-study.files";
    recover::write_journal(&previous, &staging, manifest_name, stale).expect("journal");
    let mut entries = Vec::new();
    for (name, contents) in new {
        fs::write(staging.join(name), contents).expect("staged");
        entries.push(((*name).to_owned(), digest(contents.as_bytes())));
    }
    fs::write(staging.join(manifest_name), manifest::render(&entries)).expect("manifest");
    let names: Vec<&str> = new.iter().map(|(n, _)| *n).chain([manifest_name]).collect();
    for name in names.iter().take(placed) {
        if out.join(name).exists() {
            fs::hard_link(out.join(name), previous.join(name)).expect("kept");
        }
        fs::rename(staging.join(name), out.join(name)).expect("placed");
    }
}

#[test]
fn a_commit_killed_midway_is_rolled_back_by_the_next_run() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path();
    commit(out, "study", &[("a.txt", "old a"), ("b.txt", "old b")]).expect("first");
    let before = snapshot(out);
    // Killed after placing a.txt (replacing the old one) and c.txt (new), before the manifest.
    killed_commit(
        out,
        &[("a.txt", "new a"), ("c.txt", "new c")],
        2,
        &["b.txt"],
    );
    commit(out, "other", &[("z.txt", "z")]).expect("the next run");
    let mut expected = before;
    expected.push((".mecanum-other.files".to_owned(), Vec::new()));
    expected.push(("z.txt".to_owned(), b"z".to_vec()));
    expected.sort();
    let after: Vec<(String, Vec<u8>)> = snapshot(out)
        .into_iter()
        .map(|(name, bytes)| {
            if name == ".mecanum-other.files" {
                (name, Vec::new())
            } else {
                (name, bytes)
            }
        })
        .collect();
    assert_eq!(after, expected);
}

#[test]
fn a_commit_killed_after_its_manifest_is_rolled_forward_by_the_next_run() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path();
    commit(out, "study", &[("a.txt", "old a"), ("b.txt", "old b")]).expect("first");
    // Every file and the manifest placed; the stale b.txt not yet removed.
    killed_commit(
        out,
        &[("a.txt", "new a"), ("c.txt", "new c")],
        3,
        &["b.txt"],
    );
    commit(out, "other", &[("z.txt", "z")]).expect("the next run");
    assert_eq!(
        names(out),
        [
            ".mecanum-other.files",
            ".mecanum-study.files",
            LOCK_FILE,
            "a.txt",
            "c.txt",
            "z.txt"
        ]
    );
    assert_eq!(fs::read_to_string(out.join("a.txt")).expect("a"), "new a");
    // And the study's next run finds its set intact.
    commit(out, "study", &[("a.txt", "newer")]).expect("study again");
}

/// Every entry of `dir` but the lock, with its bytes, sorted.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut entries: Vec<(String, Vec<u8>)> = names(dir)
        .into_iter()
        .filter(|name| name != LOCK_FILE)
        .map(|name| {
            let bytes = fs::read(dir.join(&name)).expect("a file");
            (name, bytes)
        })
        .collect();
    entries.sort();
    entries
}

#[test]
fn a_run_killed_before_its_commit_leaves_only_a_staging_directory_the_next_run_removes() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path();
    fs::create_dir(out.join(".mecanum-staging-4000000-3")).expect("staging");
    fs::write(out.join(".mecanum-staging-4000000-3").join("log.csv"), "x").expect("staged");
    commit(out, "study", &[("a.txt", "a")]).expect("next run");
    assert_eq!(names(out), [".mecanum-study.files", LOCK_FILE, "a.txt"]);
}
