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

/// Commits `files` as `command`'s set in `out`.
fn commit(out: &Path, command: &str, files: &[(&str, &str)]) -> Result<(), OutputError> {
    let mut set = OutputSet::begin(out, command)?;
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
            "mine.txt",
            "new.svg",
            "x.txt",
            "y.txt"
        ]
    );
    assert_eq!(fs::read_to_string(out.join("x.txt")).expect("x"), "2");
    assert_eq!(
        fs::read_to_string(out.join(".mecanum-study.files")).expect("manifest"),
        "x.txt\nnew.svg\n"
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
fn a_set_dropped_without_commit_removes_what_it_created() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("new").join("out");
    let mut set = OutputSet::begin(&out, "study").expect("begin");
    set.write("a.txt", b"a").expect("write");
    assert!(out.join(LOCK_FILE).exists());
    drop(set);
    assert!(!dir.path().join("new").exists());
}

#[test]
fn a_second_run_on_a_locked_directory_fails_naming_the_lock() {
    let dir = tempfile::tempdir().expect("temporary directory");
    let out = dir.path().join("out");
    let first = OutputSet::begin(&out, "study").expect("begin");
    let error = OutputSet::begin(&out, "other").expect_err("locked");
    assert!(
        matches!(error, OutputError::Busy(ref m) if m.contains(LOCK_FILE) && m.contains("mecanum study")),
        "{error}"
    );
    drop(first);
    commit(&out, "other", &[("a.txt", "a")]).expect("free again");
    assert_eq!(names(&out), [".mecanum-other.files", "a.txt"]);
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
    commit(&out, "study", &[("a.txt", "new")]).expect("commit");
    assert_eq!(fs::read(&victim).expect("victim"), b"precious");
    assert!(names(&victim_dir).is_empty());
    assert_eq!(fs::read(out.join("a.txt")).expect("a"), b"new");
    assert!(
        !fs::symlink_metadata(out.join("a.txt"))
            .expect("a")
            .file_type()
            .is_symlink()
    );
    // A link planted at the lock: the run refuses, the target is untouched.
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
    let error = OutputSet::begin(&file, "study").expect_err("a file");
    assert!(
        matches!(error, OutputError::Unusable(ref m) if m.contains("not a directory")),
        "{error}"
    );
    let error = OutputSet::begin(&file.join("sub"), "study").expect_err("under a file");
    assert!(matches!(error, OutputError::Unusable(_)), "{error}");
    #[cfg(unix)]
    {
        let link = dir.path().join("dangling");
        std::os::unix::fs::symlink(dir.path().join("nowhere"), &link).expect("link");
        let error = OutputSet::begin(&link, "study").expect_err("dangling");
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
    let mut set = OutputSet::begin(dir.path(), "study").expect("begin");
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
        let (mut set, file) = OutputSet::begin_file(&dir.path().join(name), "design")?;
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
    let error = OutputSet::begin_file(dir.path(), "design").expect_err("a directory");
    assert!(
        matches!(error, OutputError::Unusable(ref m) if m.contains("is a directory")),
        "{error}"
    );
    let reserved = dir.path().join(LOCK_FILE);
    let error = OutputSet::begin_file(&reserved, "design").expect_err("reserved");
    assert!(matches!(error, OutputError::Unusable(_)), "{error}");
    // A name whose manifest would not fit in a file name is refused before any work.
    let long = dir.path().join(format!("{}.json", "g".repeat(240)));
    let error = OutputSet::begin_file(&long, "design").expect_err("too long");
    assert!(
        matches!(error, OutputError::Unusable(ref m) if m.contains("expected at most")),
        "{error}"
    );
    assert!(!dir.path().join(LOCK_FILE).exists());
}
