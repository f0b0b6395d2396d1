//! Puts the git commit into `sweep --version`: `SWEEP_COMMIT` = `abc1234 2026-12-16`, or
//! `unknown commit` when git or the repository is unavailable (a tarball). Never fails the
//! build.
//!
//! Only what changes with a commit is watched (HEAD and the ref it names), never the index:
//! `git status` after a study rewrote a committed table with the same bytes refreshes the
//! index, and watching it made the next `cargo run` rebuild `sweep` (30-50 s) for nothing.
//! So the version names the commit, not whether the tree had edits (a `-dirty` flag would need
//! the index, and so the rebuilds).

use std::process::Command;

/// `git ARGS` in this crate's directory: its trimmed stdout, or `None` if git is missing or fails.
fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    // Rerun when HEAD moves: HEAD itself and the branch it points to (loose or packed).
    // `--git-path` resolves them in a worktree too, where `.git` is a file and the branch refs
    // live in the main repository. Only existing files: cargo reruns the script on every
    // build for a missing one.
    let head_ref = git(&["symbolic-ref", "-q", "HEAD"]);
    let mut watched = vec!["HEAD", "packed-refs"];
    watched.extend(head_ref.as_deref());
    for f in watched {
        let path = git(&["rev-parse", "--git-path", f]);
        if let Some(path) = path.filter(|p| std::path::Path::new(p).exists()) {
            println!("cargo:rerun-if-changed={path}");
        }
    }
    let commit = git(&["log", "-1", "--date=short", "--format=%h %cd"])
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown commit".to_string());
    println!("cargo:rustc-env=SWEEP_COMMIT={commit}");
}
