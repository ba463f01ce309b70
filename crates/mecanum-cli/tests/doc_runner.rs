//! The doc-runner: every shell example in `README.md` and `docs/*.md` is run against the built
//! `mecanum` binary, and its stated output is compared, so that no example can rot.
//!
//! # The convention (also stated in `docs/guide.md`, "How the examples are checked")
//!
//! * **Blocks.** Fenced blocks whose info string is `sh`, `bash`, `shell` or `console` are run;
//!   every other block is ignored. In `sh`/`bash`/`shell` blocks every line that is not blank
//!   and not a `#` comment is a command (a line ending in `\` continues on the next). In a
//!   `console` block a command starts with `$ ` (continued by a trailing `\`, the next line
//!   optionally starting with `> `), and the lines after it, up to the next `$ ` or the end of
//!   the block, are its **expected output**; a command without lines after it is only checked
//!   for its exit status.
//! * **Commands.** `mecanum ARGS`, `target/release/mecanum ARGS` and
//!   `cargo run [--release] [-q] [-p mecanum-cli] [--bin mecanum] -- ARGS` run the binary under
//!   test; `cargo build [--release] -p mecanum-cli` (or `--bin mecanum`) is satisfied by the
//!   test's own build; `cat FILE..`, `head [-n N] FILE` and `ls DIR` are done by the runner. A leading
//!   `time` and leading `NAME=value` environment assignments are honoured, and `< FILE`
//!   redirects standard input. Anything else (another program, a pipe, `>`, `&&`, `;`) fails
//!   the test unless its block is marked not run (below).
//! * **Where.** Each document runs in a fresh temporary directory holding a copy of the
//!   repository's `fixtures/`, its commands in document order (a later block may read what an
//!   earlier one wrote).
//! * **Exit status.** 0, unless the command ends with the comment `# exit N`.
//! * **Expected output** is matched against the command's standard output followed by its
//!   standard error, line by line, trailing white space and trailing blank lines ignored. A
//!   line that is exactly `...` matches any number of lines (none included); `...` inside a
//!   line matches any text; a number written `~X` (`~2.57e-3`, `~23.21`) matches any number
//!   within one unit of X's last stated digit (2.56e-3 ..= 2.58e-3): enough for the rounding
//!   of the shown digits and for the last bits of floating point that another platform's
//!   `libm` may change, and far below any difference that would matter to a reader.
//! * **Markers**, HTML comments on the lines before a block (not shown by a Markdown viewer):
//!   `<!-- doc-runner: not run: REASON -->` skips the whole block (for `cargo xtask
//!   reproduce`, `cargo test`, ...; the reason is required); `<!-- doc-runner: shorten
//!   SUBCOMMAND --OPTION VALUE ... -->` runs the block's `mecanum SUBCOMMAND` commands with
//!   each `--OPTION` set to `VALUE` (replaced when given, appended otherwise), for the full
//!   budgets the README quotes. Only blocks without expected output can be shortened (a
//!   shortened run's output is not the one shown). A marker not followed by a runnable block is
//!   an error.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

/// The binary under test.
const MECANUM: &str = env!("CARGO_BIN_EXE_mecanum");

/// The subcommands every run of the documentation must exercise at least once: a runner that
/// silently extracted nothing would otherwise pass.
const SUBCOMMANDS: [&str; 7] = [
    "lqr",
    "simulate",
    "tune",
    "robustness",
    "compare-tuners",
    "design",
    "kinematics",
];

/// The repository root: the first ancestor of this crate holding `fixtures/` and `docs/` (so
/// the test keeps working if it moves to another crate).
fn repository_root() -> PathBuf {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest
        .ancestors()
        .find(|dir| dir.join("fixtures").is_dir() && dir.join("docs").is_dir())
        .expect("a repository root with fixtures/ and docs/ above the crate")
        .to_path_buf()
}

/// `README.md` and every `docs/*.md`, sorted.
fn documents(root: &Path) -> Vec<PathBuf> {
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .expect("docs/")
        .map(|entry| entry.expect("docs/ entry").path())
        .filter(|path| path.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    docs.insert(0, root.join("README.md"));
    docs
}

/// What a marker comment asks of the next block.
#[derive(Debug, Clone, PartialEq)]
enum Marker {
    NotRun(String),
    Shorten {
        subcommand: String,
        options: Vec<(String, String)>,
    },
}

/// One runnable command of a block, with what the document says it does.
#[derive(Debug, Clone, PartialEq)]
struct DocCommand {
    /// 1-based line of the command in the document.
    line: usize,
    text: String,
    /// Expected output lines (console blocks); `None` when nothing is stated.
    expected: Option<Vec<String>>,
}

/// A fenced shell block and its markers.
#[derive(Debug, Clone, PartialEq)]
struct Block {
    line: usize,
    markers: Vec<Marker>,
    commands: Vec<DocCommand>,
}

const MARKER_START: &str = "<!-- doc-runner:";

fn parse_marker(text: &str) -> Result<Marker, String> {
    let body = text
        .trim()
        .strip_prefix(MARKER_START)
        .and_then(|rest| rest.strip_suffix("-->"))
        .ok_or_else(|| format!("malformed marker `{text}`: expected `{MARKER_START} ... -->`"))?
        .trim();
    if let Some(reason) = body.strip_prefix("not run:") {
        let reason = reason.trim();
        if reason.is_empty() {
            return Err("`not run:` needs a reason".to_owned());
        }
        return Ok(Marker::NotRun(reason.to_owned()));
    }
    if let Some(rest) = body.strip_prefix("shorten ") {
        let words: Vec<&str> = rest.split_whitespace().collect();
        let Some((subcommand, pairs)) = words.split_first() else {
            return Err("`shorten` needs a subcommand".to_owned());
        };
        if pairs.is_empty()
            || pairs.len() % 2 != 0
            || pairs.iter().step_by(2).any(|o| !o.starts_with("--"))
        {
            return Err(format!(
                "`shorten {subcommand}` needs pairs `--OPTION VALUE`, found `{}`",
                pairs.join(" ")
            ));
        }
        let options = pairs
            .chunks(2)
            .map(|pair| (pair[0].to_owned(), pair[1].to_owned()))
            .collect();
        return Ok(Marker::Shorten {
            subcommand: (*subcommand).to_owned(),
            options,
        });
    }
    Err(format!(
        "unknown marker `{body}`: expected `not run: REASON` or `shorten SUBCOMMAND --OPTION VALUE ...`"
    ))
}

/// The runnable blocks of a Markdown text.
fn parse_blocks(text: &str) -> Result<Vec<Block>, String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut blocks = Vec::new();
    let mut pending: Vec<(usize, Marker)> = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i].trim_start();
        if line.starts_with(MARKER_START) {
            pending.push((
                i + 1,
                parse_marker(line).map_err(|e| format!("line {}: {e}", i + 1))?,
            ));
            i += 1;
            continue;
        }
        let Some(info) = line.strip_prefix("```") else {
            i += 1;
            continue;
        };
        let kind = info.split_whitespace().next().unwrap_or("").to_owned();
        let start = i + 1;
        let mut body = Vec::new();
        i += 1;
        while i < lines.len() && !lines[i].trim_start().starts_with("```") {
            body.push((i + 1, lines[i]));
            i += 1;
        }
        i += 1; // the closing fence
        let commands = match kind.as_str() {
            "sh" | "bash" | "shell" => shell_commands(&body)?,
            "console" => console_commands(&body)?,
            _ => {
                if let Some((marker_line, _)) = pending.first() {
                    return Err(format!(
                        "line {marker_line}: marker before a ```{kind} block at line {start} \
                         (markers apply to sh, bash, shell and console blocks)"
                    ));
                }
                continue;
            }
        };
        blocks.push(Block {
            line: start,
            markers: pending.drain(..).map(|(_, m)| m).collect(),
            commands,
        });
    }
    if let Some((line, _)) = pending.first() {
        return Err(format!("line {line}: marker not followed by a shell block"));
    }
    Ok(blocks)
}

/// Joins `\`-continued lines; returns (first line number, joined text) per logical line.
fn logical_lines(body: &[(usize, &str)]) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    let mut continuing = false;
    for &(number, line) in body {
        let (text, continues) = match line.trim_end().strip_suffix('\\') {
            Some(head) => (head.trim_end().to_owned(), true),
            None => (line.trim_end().to_owned(), false),
        };
        if continuing {
            let last = out.last_mut().expect("a line to continue");
            let text = text.trim_start();
            let text = text.strip_prefix("> ").unwrap_or(text);
            last.1.push(' ');
            last.1.push_str(text.trim());
        } else {
            out.push((number, text));
        }
        continuing = continues;
    }
    out
}

fn shell_commands(body: &[(usize, &str)]) -> Result<Vec<DocCommand>, String> {
    Ok(logical_lines(body)
        .into_iter()
        .filter(|(_, text)| !text.trim().is_empty() && !text.trim_start().starts_with('#'))
        .map(|(line, text)| DocCommand {
            line,
            text: text.trim().to_owned(),
            expected: None,
        })
        .collect())
}

fn console_commands(body: &[(usize, &str)]) -> Result<Vec<DocCommand>, String> {
    let mut commands: Vec<DocCommand> = Vec::new();
    let mut i = 0;
    while i < body.len() {
        let (number, line) = body[i];
        if let Some(first) = line.strip_prefix("$ ") {
            // The command and its continuation lines.
            let mut j = i + 1;
            let mut command_lines = vec![(number, first)];
            while command_lines
                .last()
                .is_some_and(|(_, l)| l.trim_end().ends_with('\\'))
                && j < body.len()
            {
                command_lines.push(body[j]);
                j += 1;
            }
            let text = logical_lines(&command_lines).remove(0).1;
            commands.push(DocCommand {
                line: number,
                text: text.trim().to_owned(),
                expected: None,
            });
            i = j;
        } else {
            let Some(command) = commands.last_mut() else {
                if line.trim().is_empty() {
                    i += 1;
                    continue;
                }
                return Err(format!(
                    "line {number}: output `{line}` before any `$ ` command in a console block"
                ));
            };
            command
                .expected
                .get_or_insert_with(Vec::new)
                .push(line.to_owned());
            i += 1;
        }
    }
    for command in &mut commands {
        if let Some(expected) = &mut command.expected {
            while expected.last().is_some_and(|l| l.trim().is_empty()) {
                expected.pop();
            }
            if expected.is_empty() {
                command.expected = None;
            }
        }
    }
    Ok(commands)
}

/// Shell-like words: single and double quotes, backslash escapes; a trailing ` # comment` is
/// returned apart.
fn split_words(text: &str) -> Result<(Vec<String>, Option<String>), String> {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\'' => {
                let w = word.get_or_insert_with(String::new);
                loop {
                    match chars.next() {
                        Some('\'') => break,
                        Some(c) => w.push(c),
                        None => return Err("unclosed single quote".to_owned()),
                    }
                }
            }
            '"' => {
                let w = word.get_or_insert_with(String::new);
                loop {
                    match chars.next() {
                        Some('"') => break,
                        Some('\\') => w.push(chars.next().ok_or("trailing backslash")?),
                        Some(c) => w.push(c),
                        None => return Err("unclosed double quote".to_owned()),
                    }
                }
            }
            '\\' => word
                .get_or_insert_with(String::new)
                .push(chars.next().ok_or("trailing backslash")?),
            '#' if word.is_none() => {
                let comment: String = chars.collect();
                return Ok((words, Some(comment.trim().to_owned())));
            }
            c if c.is_whitespace() => {
                if let Some(w) = word.take() {
                    words.push(w);
                }
            }
            '|' | '>' | '&' | ';' | '`' | '$' => {
                return Err(format!(
                    "`{c}` (pipes, output redirection, `&&`, `;` and substitutions are not run)"
                ));
            }
            c => word.get_or_insert_with(String::new).push(c),
        }
    }
    if let Some(w) = word {
        words.push(w);
    }
    Ok((words, None))
}

/// What the runner does for one command.
#[derive(Debug, Clone, PartialEq)]
enum Action {
    /// Run the binary under test.
    Mecanum {
        args: Vec<String>,
        env: Vec<(String, String)>,
        stdin: Option<String>,
    },
    /// `cargo build` of the binary: done by the test's own build.
    Built,
    /// `cat`, `head`, `ls`, done by the runner.
    View { program: String, args: Vec<String> },
}

/// A parsed command: the action and its expected exit status.
#[derive(Debug, Clone, PartialEq)]
struct Plan {
    action: Action,
    status: i32,
}

fn plan(text: &str) -> Result<Plan, String> {
    let (mut words, comment) = split_words(text)?;
    let status = match comment.as_deref().and_then(|c| c.strip_prefix("exit ")) {
        Some(rest) => rest
            .split(|c: char| !c.is_ascii_digit())
            .next()
            .and_then(|n| n.parse().ok())
            .ok_or_else(|| format!("`# exit {rest}`: expected an exit status"))?,
        None => 0,
    };
    let mut env = Vec::new();
    while let Some(first) = words.first() {
        if first == "time" {
            words.remove(0);
        } else if let Some((name, value)) = first.split_once('=').filter(|(n, _)| {
            !n.is_empty()
                && n.chars()
                    .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        }) {
            env.push((name.to_owned(), value.to_owned()));
            words.remove(0);
        } else {
            break;
        }
    }
    let mut stdin = None;
    if let Some(at) = words.iter().position(|w| w.starts_with('<')) {
        let redirect = words.remove(at);
        let file = match redirect.strip_prefix('<').filter(|f| !f.is_empty()) {
            Some(file) => file.to_owned(),
            None if at < words.len() => words.remove(at),
            None => return Err("`<` without a file".to_owned()),
        };
        stdin = Some(file);
    }
    let program = words.first().cloned().ok_or("an empty command")?;
    let rest = words[1..].to_vec();
    let action = match program.as_str() {
        "mecanum" | "target/release/mecanum" | "./target/release/mecanum" => Action::Mecanum {
            args: rest,
            env,
            stdin,
        },
        "cargo" => cargo_action(&rest, env, stdin)?,
        "cat" | "head" | "ls" if env.is_empty() && stdin.is_none() => Action::View {
            program,
            args: rest,
        },
        _ => return Err(format!("`{program}` is not a command the runner can run")),
    };
    Ok(Plan { action, status })
}

/// `cargo run ... --bin mecanum -- ARGS` and `cargo build` of the binary.
fn cargo_action(
    args: &[String],
    env: Vec<(String, String)>,
    stdin: Option<String>,
) -> Result<Action, String> {
    let refuse = || {
        format!(
            "`cargo {}` is not a command the runner can run",
            args.join(" ")
        )
    };
    let (cargo_args, binary_args) = match args.iter().position(|a| a == "--") {
        Some(at) => (&args[..at], Some(args[at + 1..].to_vec())),
        None => (args, None),
    };
    let Some((verb, options)) = cargo_args.split_first() else {
        return Err(refuse());
    };
    // Only options that select the `mecanum` binary or its profile are understood.
    let mut names_binary = false;
    let mut i = 0;
    while i < options.len() {
        match options[i].as_str() {
            "--release" | "-q" | "--quiet" => i += 1,
            // The binary `mecanum` of the package `mecanum-cli`.
            "--bin" if options.get(i + 1).is_some_and(|v| v == "mecanum") => {
                names_binary = true;
                i += 2;
            }
            "-p" | "--package" if options.get(i + 1).is_some_and(|v| v == "mecanum-cli") => {
                names_binary = true;
                i += 2;
            }
            _ => return Err(refuse()),
        }
    }
    match (verb.as_str(), binary_args) {
        ("run", Some(args)) if names_binary => Ok(Action::Mecanum { args, env, stdin }),
        ("build", None) if names_binary && stdin.is_none() => Ok(Action::Built),
        _ => Err(refuse()),
    }
}

/// Applies `shorten` markers to a mecanum command.
fn shorten(args: &mut Vec<String>, markers: &[Marker]) {
    for marker in markers {
        let Marker::Shorten {
            subcommand,
            options,
        } = marker
        else {
            continue;
        };
        if args.first() != Some(subcommand) {
            continue;
        }
        for (option, value) in options {
            match args.iter().position(|a| a == option) {
                Some(at) if at + 1 < args.len() => args[at + 1] = value.clone(),
                _ => {
                    args.push(option.clone());
                    args.push(value.clone());
                }
            }
        }
    }
}

/// One piece of an expected line.
#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Text(String),
    Anything,
    About {
        value: f64,
        unit: f64,
        written: String,
    },
}

/// The unit of the last stated digit of a number as written (`2.24e-3` → 1e-5, `23` → 1).
fn last_digit_unit(written: &str) -> Option<f64> {
    let (mantissa, exponent) = match written.find(['e', 'E']) {
        Some(at) => (&written[..at], written[at + 1..].parse::<i32>().ok()?),
        None => (written, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, frac)| frac.len());
    let decimals = i32::try_from(decimals).ok()?;
    Some(10f64.powi(exponent - decimals))
}

/// The longest prefix of `text` that is a number, with its length.
fn leading_number(text: &str) -> Option<(f64, usize)> {
    let end = text
        .char_indices()
        .find(|(_, c)| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
        .map_or(text.len(), |(i, _)| i);
    (1..=end)
        .rev()
        .find_map(|len| text[..len].parse::<f64>().ok().map(|v| (v, len)))
}

fn pieces(line: &str) -> Result<Vec<Piece>, String> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut rest = line.trim_end();
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix("...") {
            out.push(Piece::Text(std::mem::take(&mut text)));
            out.push(Piece::Anything);
            rest = after;
        } else if let Some((value, len)) = rest.strip_prefix('~').and_then(leading_number) {
            let written = &rest[1..=len];
            let unit =
                last_digit_unit(written).ok_or_else(|| format!("`~{written}`: not a number"))?;
            out.push(Piece::Text(std::mem::take(&mut text)));
            out.push(Piece::About {
                value,
                unit,
                written: written.to_owned(),
            });
            rest = &rest[1 + len..];
        } else {
            let c = rest.chars().next().expect("a character");
            text.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out.push(Piece::Text(text));
    out.retain(|p| !matches!(p, Piece::Text(t) if t.is_empty()));
    Ok(out)
}

fn line_matches(pieces: &[Piece], actual: &str) -> bool {
    match pieces.split_first() {
        None => actual.is_empty(),
        Some((Piece::Text(t), rest)) => actual
            .strip_prefix(t.as_str())
            .is_some_and(|a| line_matches(rest, a)),
        Some((Piece::Anything, rest)) => actual
            .char_indices()
            .map(|(i, _)| i)
            .chain([actual.len()])
            .any(|i| line_matches(rest, &actual[i..])),
        Some((Piece::About { value, unit, .. }, rest)) => {
            leading_number(actual).is_some_and(|(x, len)| {
                // 1e-9 relative slack: the unit itself (10^-k) is not exact in binary.
                (x - value).abs() <= unit * (1.0 + 1e-9) && line_matches(rest, &actual[len..])
            })
        }
    }
}

/// Whether the actual lines match the expected ones (`...` lines match any run of lines).
fn output_matches(expected: &[String], actual: &[&str]) -> Result<bool, String> {
    fn go(expected: &[Vec<Piece>], wild: &[bool], actual: &[&str]) -> bool {
        match expected.split_first() {
            None => actual.is_empty(),
            Some((_, rest)) if wild[0] => {
                (0..=actual.len()).any(|skip| go(rest, &wild[1..], &actual[skip..]))
            }
            Some((first, rest)) => {
                actual
                    .first()
                    .is_some_and(|a| line_matches(first, a.trim_end()))
                    && go(rest, &wild[1..], &actual[1..])
            }
        }
    }
    let wild: Vec<bool> = expected.iter().map(|l| l.trim() == "...").collect();
    let parsed = expected
        .iter()
        .map(|l| pieces(l))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(go(&parsed, &wild, actual))
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("create the copy");
    for entry in std::fs::read_dir(from).expect("read fixtures") {
        let entry = entry.expect("entry");
        let target = to.join(entry.file_name());
        if entry.file_type().expect("file type").is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).expect("copy a fixture");
        }
    }
}

/// `cat`, `head` and `ls` in `dir`: (stdout, stderr, status).
fn view(dir: &Path, program: &str, args: &[String]) -> Result<(String, String, i32), String> {
    let read = |file: &str| {
        std::fs::read_to_string(dir.join(file)).map_err(|e| format!("{program} {file}: {e}"))
    };
    match program {
        "cat" if !args.is_empty() => Ok((
            args.iter()
                .map(|f| read(f))
                .collect::<Result<String, _>>()?,
            String::new(),
            0,
        )),
        "head" => {
            let (count, file) = match args {
                [file] => (10, file),
                [n, count, file] if n == "-n" => {
                    (count.parse().map_err(|_| format!("head -n {count}"))?, file)
                }
                [count, file] if count.starts_with('-') => (
                    count[1..].parse().map_err(|_| format!("head {count}"))?,
                    file,
                ),
                _ => {
                    return Err(format!(
                        "head {}: expected `head [-n N] FILE`",
                        args.join(" ")
                    ));
                }
            };
            let text = read(file)?;
            let lines: String = text.lines().take(count).map(|l| format!("{l}\n")).collect();
            Ok((lines, String::new(), 0))
        }
        "ls" if args.len() == 1 => {
            let names: BTreeSet<String> = std::fs::read_dir(dir.join(&args[0]))
                .map_err(|e| format!("ls {}: {e}", args[0]))?
                .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
                .filter(|n| !n.starts_with('.'))
                .collect();
            Ok((
                names.into_iter().map(|n| n + "\n").collect(),
                String::new(),
                0,
            ))
        }
        _ => Err(format!(
            "`{program} {}`: expected `cat FILE..`, `head [-n N] FILE` or `ls DIR`",
            args.join(" ")
        )),
    }
}

/// What running the documentation found.
#[derive(Default)]
struct Report {
    failures: Vec<String>,
    skipped: Vec<String>,
    subcommands_run: BTreeSet<String>,
    log: String,
}

fn run_document(root: &Path, document: &Path, report: &mut Report) {
    let name = document
        .strip_prefix(root)
        .unwrap_or(document)
        .display()
        .to_string();
    let text = std::fs::read_to_string(document).expect("read the document");
    let blocks = match parse_blocks(&text) {
        Ok(blocks) => blocks,
        Err(e) => {
            report.failures.push(format!("{name}: {e}"));
            return;
        }
    };
    let dir = tempfile::tempdir().expect("a temporary directory");
    copy_dir(&root.join("fixtures"), &dir.path().join("fixtures"));
    for block in blocks {
        if let Some(Marker::NotRun(reason)) = block
            .markers
            .iter()
            .find(|m| matches!(m, Marker::NotRun(_)))
        {
            report
                .skipped
                .push(format!("{name}:{}: not run ({reason})", block.line));
            continue;
        }
        let shortened = block
            .markers
            .iter()
            .any(|m| matches!(m, Marker::Shorten { .. }));
        for command in &block.commands {
            let at = format!("{name}:{}", command.line);
            if shortened && command.expected.is_some() {
                report
                    .failures
                    .push(format!("{at}: a shortened block cannot state output"));
                continue;
            }
            if let Err(e) = run_command(dir.path(), &block.markers, command, report) {
                report
                    .failures
                    .push(format!("{at}: `{}`: {e}", command.text));
            }
        }
    }
}

fn run_command(
    dir: &Path,
    markers: &[Marker],
    command: &DocCommand,
    report: &mut Report,
) -> Result<(), String> {
    let plan = plan(&command.text).map_err(|e| {
        format!("{e}; mark the block `<!-- doc-runner: not run: REASON -->` if it cannot be run")
    })?;
    let started = Instant::now();
    let (stdout, stderr, status) = match plan.action {
        Action::Built => return Ok(()),
        Action::View { program, args } => view(dir, &program, &args)?,
        Action::Mecanum {
            mut args,
            env,
            stdin,
        } => {
            shorten(&mut args, markers);
            if let Some(subcommand) = args.first() {
                report.subcommands_run.insert(subcommand.clone());
            }
            let input = match stdin {
                Some(file) => Stdio::from(
                    std::fs::File::open(dir.join(&file)).map_err(|e| format!("< {file}: {e}"))?,
                ),
                None => Stdio::null(),
            };
            let output = Command::new(MECANUM)
                .args(&args)
                .envs(env)
                .current_dir(dir)
                .stdin(input)
                .output()
                .map_err(|e| format!("cannot start {MECANUM}: {e}"))?;
            let _ = writeln!(
                report.log,
                "{:>7.2} s  mecanum {}",
                started.elapsed().as_secs_f64(),
                args.join(" ")
            );
            (
                String::from_utf8_lossy(&output.stdout).into_owned(),
                String::from_utf8_lossy(&output.stderr).into_owned(),
                output.status.code().unwrap_or(-1),
            )
        }
    };
    let shown = || format!("\n--- stdout:\n{stdout}--- stderr:\n{stderr}---");
    if status != plan.status {
        return Err(format!(
            "exit status {status}, expected {}{}",
            plan.status,
            shown()
        ));
    }
    if let Some(expected) = &command.expected {
        let combined = format!("{stdout}{stderr}");
        let mut actual: Vec<&str> = combined.lines().collect();
        while actual.last().is_some_and(|l| l.trim().is_empty()) {
            actual.pop();
        }
        if !output_matches(expected, &actual)? {
            return Err(format!(
                "the output differs from the document's\n--- expected:\n{}{}",
                expected.join("\n"),
                shown()
            ));
        }
    }
    Ok(())
}

#[test]
fn every_documented_command_runs_and_prints_what_the_document_says() {
    let root = repository_root();
    let mut report = Report::default();
    for document in documents(&root) {
        run_document(&root, &document, &mut report);
    }
    eprintln!("{}", report.log);
    for skipped in &report.skipped {
        eprintln!("{skipped}");
    }
    let missing: Vec<&str> = SUBCOMMANDS
        .iter()
        .copied()
        .filter(|s| !report.subcommands_run.contains(*s))
        .collect();
    assert!(
        missing.is_empty(),
        "no documented command runs `mecanum {}`",
        missing.join("`, `mecanum ")
    );
    assert!(
        report.failures.is_empty(),
        "{} documented commands failed:\n\n{}",
        report.failures.len(),
        report.failures.join("\n\n")
    );
}

// The runner's own rules: each can fail, so a runner that stopped checking would be caught.

#[test]
fn console_blocks_give_commands_and_expected_output() {
    let doc = "text\n<!-- doc-runner: shorten tune --ants 2 -->\n```sh\n# a comment\nmecanum tune a.toml \\\n    --out o\n```\n\n```console\n$ mecanum lqr x.json\n{\"p\": ...}\n\n$ mecanum kinematics --twist 1,0,0 # exit 2\n```\n```toml\nx = 1\n```\n";
    let blocks = parse_blocks(doc).expect("parses");
    assert_eq!(blocks.len(), 2);
    assert_eq!(
        blocks[0].markers,
        vec![Marker::Shorten {
            subcommand: "tune".into(),
            options: vec![("--ants".into(), "2".into())]
        }]
    );
    assert_eq!(
        blocks[0].commands,
        vec![DocCommand {
            line: 5,
            text: "mecanum tune a.toml --out o".into(),
            expected: None
        }]
    );
    assert_eq!(
        blocks[1].commands[0].expected,
        Some(vec!["{\"p\": ...}".to_owned()])
    );
    assert_eq!(blocks[1].commands[1].expected, None);
    assert_eq!(plan(&blocks[1].commands[1].text).expect("plan").status, 2);
}

#[test]
fn markers_are_checked() {
    assert!(parse_blocks("<!-- doc-runner: not run: -->\n```sh\ncargo test\n```\n").is_err());
    assert!(parse_blocks("<!-- doc-runner: skip -->\n```sh\ncargo test\n```\n").is_err());
    assert!(parse_blocks("<!-- doc-runner: not run: slow -->\n```toml\nx = 1\n```\n").is_err());
    assert!(
        parse_blocks("<!-- doc-runner: shorten tune --ants -->\n```sh\nmecanum tune\n```\n")
            .is_err()
    );
    assert!(parse_blocks("```console\nstray output\n$ mecanum lqr x\n```\n").is_err());
    let blocks = parse_blocks(
        "<!-- doc-runner: not run: the full reproduction -->\n```sh\ncargo xtask reproduce\n```\n",
    )
    .expect("parses");
    assert_eq!(
        blocks[0].markers,
        vec![Marker::NotRun("the full reproduction".into())]
    );
}

#[test]
fn only_known_commands_are_planned() {
    for refused in [
        "cargo xtask reproduce",
        "cargo test --workspace",
        "cargo run --release -p mecanum-sim --example energy_drift",
        "mecanum simulate x.toml | head",
        "mecanum simulate x.toml > out.txt",
        "rm -rf out",
        "cd out && ls",
    ] {
        assert!(plan(refused).is_err(), "`{refused}` must not be planned");
    }
    let run = plan("time RAYON_NUM_THREADS=2 cargo run --release --bin mecanum -- lqr - < fixtures/lqr/continuous.json").expect("plan");
    assert_eq!(
        run.action,
        Action::Mecanum {
            args: vec!["lqr".into(), "-".into()],
            env: vec![("RAYON_NUM_THREADS".into(), "2".into())],
            stdin: Some("fixtures/lqr/continuous.json".into()),
        }
    );
    assert_eq!(
        plan("cargo build --release -p mecanum-cli")
            .expect("plan")
            .action,
        Action::Built
    );
    assert!(matches!(
        plan("cargo run --release -p mecanum-cli -- lqr x.json")
            .expect("plan")
            .action,
        Action::Mecanum { .. }
    ));
    // `mecanum` is the library's package, not the binary's.
    assert!(plan("cargo build -p mecanum").is_err());
    assert!(matches!(
        plan("target/release/mecanum kinematics --twist '0.2,0,0'")
            .expect("plan")
            .action,
        Action::Mecanum { .. }
    ));
}

#[test]
fn shorten_replaces_or_appends_options_of_its_subcommand_only() {
    let markers = [Marker::Shorten {
        subcommand: "tune".into(),
        options: vec![
            ("--ants".into(), "2".into()),
            ("--iterations".into(), "1".into()),
        ],
    }];
    let mut tune: Vec<String> = ["tune", "a.toml", "--ants", "30"]
        .map(String::from)
        .to_vec();
    shorten(&mut tune, &markers);
    assert_eq!(tune, ["tune", "a.toml", "--ants", "2", "--iterations", "1"]);
    let mut simulate: Vec<String> = ["simulate", "a.toml"].map(String::from).to_vec();
    shorten(&mut simulate, &markers);
    assert_eq!(simulate, ["simulate", "a.toml"]);
}

#[test]
fn expected_output_matching() {
    let expected = |lines: &[&str]| lines.iter().map(|l| (*l).to_owned()).collect::<Vec<_>>();
    let actual = [
        "scenario x: 500 steps",
        "objective (RMS)   2.5694e-3",
        "torque   -0.6580  23.2105",
        "wrote out",
    ];
    assert_eq!(
        output_matches(
            &expected(&["scenario x: ... steps", "...", "wrote out"]),
            &actual
        ),
        Ok(true)
    );
    assert_eq!(
        output_matches(
            &expected(&["...", "objective (RMS)   ~2.57e-3", "..."]),
            &actual
        ),
        Ok(true)
    );
    assert_eq!(
        output_matches(
            &expected(&["...", "torque   ~-0.66  ~23.21", "..."]),
            &actual
        ),
        Ok(true)
    );
    // One unit of the last digit, no more.
    assert_eq!(
        output_matches(
            &expected(&["...", "objective (RMS)   ~2.55e-3", "..."]),
            &actual
        ),
        Ok(false)
    );
    assert_eq!(
        output_matches(
            &expected(&["...", "torque   -0.6580  ~23.23", "..."]),
            &actual
        ),
        Ok(false)
    );
    // Lines are matched whole, and nothing may be left over without a `...`.
    assert_eq!(
        output_matches(&expected(&["scenario x"]), &actual[..1]),
        Ok(false)
    );
    assert_eq!(
        output_matches(&expected(&["scenario x: 500 steps"]), &actual),
        Ok(false)
    );
    assert_eq!(
        output_matches(&expected(&["...", "wrote out", "..."]), &actual),
        Ok(true)
    );
    assert_eq!(
        output_matches(&expected(&["...", "missing line", "..."]), &actual),
        Ok(false)
    );
    assert_eq!(last_digit_unit("2.24e-3"), Some(1e-5));
    assert_eq!(last_digit_unit("23"), Some(1.0));
}
