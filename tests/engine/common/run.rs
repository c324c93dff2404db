//! The `bounce` binary run as a user runs it, and what its runs must show: one runner for every
//! module, one assertion of a success and one of a refusal.

use std::ffi::OsStr;
use std::path::Path;
use std::process::{Command, Output};

pub const BIN: &str = env!("CARGO_BIN_EXE_bounce");

/// `bounce ARGS` from the repository root (so the shipped paths resolve), not yet run. Without an
/// `XDG_RUNTIME_DIR` (a root shell) the drivers warn on stderr, which some tests read.
pub fn command<S: AsRef<OsStr>>(args: &[S]) -> Command {
    let mut command = Command::new(BIN);
    command.args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        command.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    command
}

/// Runs `bounce ARGS` to completion.
pub fn bounce<S: AsRef<OsStr>>(args: &[S]) -> Output {
    command(args).output().expect("bounce runs")
}

/// `bounce render ARGS` at 32x24 into `out`, unless `args` name a `--size` or an `--out`.
pub fn render(out: &Path, args: &[&str]) -> Output {
    let mut command = command(&["render"]);
    if !args.contains(&"--size") {
        command.args(["--size", "32x24"]);
    }
    if !args.contains(&"--out") {
        command.arg("--out").arg(out);
    }
    command.args(args).output().expect("bounce runs")
}

/// What a run wrote to stderr.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// What a run wrote to stdout.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The first line of stderr, where every error of `bounce` puts its reason.
pub fn first_line(o: &Output) -> String {
    stderr(o).lines().next().unwrap_or_default().to_owned()
}

/// The run exited 0; otherwise the test fails with its stderr (a render that crashes, or that
/// finds no adapter, fails the test that asked for it). Returns stderr.
pub fn assert_ran(o: &Output, what: &str) -> String {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{what}: status {:?}\n{err}",
        o.status
    );
    err
}

/// A refusal: exit status 1 (not clap's 2 for usage, not 101 for a panic), no panic message, and
/// stderr names every one of `culprits`. Returns stderr.
pub fn assert_refused(o: &Output, what: &str, culprits: &[&str]) -> String {
    let err = stderr(o);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{what}: status {:?}\n{err}",
        o.status
    );
    assert!(!err.contains("panicked"), "{what} panicked:\n{err}");
    for c in culprits {
        assert!(
            err.contains(c),
            "{what}: stderr does not name `{c}`:\n{err}"
        );
    }
    err
}

/// [`assert_refused`], and the refused run wrote nothing at `out`.
pub fn assert_refused_writing_nothing(o: &Output, out: &Path, what: &str, culprits: &[&str]) {
    assert_refused(o, what, culprits);
    assert!(
        !out.exists(),
        "{what}: {} was written despite the error",
        out.display()
    );
}
