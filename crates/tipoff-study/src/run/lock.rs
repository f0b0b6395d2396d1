//! The lock of a results directory: one run at a time writes into it.
//!
//! A run holds an exclusive advisory lock on `<dir>/.sweep.lock` from before it reads
//! `points.jsonl` until after it writes `run.json` (`flock(2)` on Unix, `LockFileEx` on
//! Windows, through the `fs4` crate). The operating system is the truth: the lock belongs to
//! the open file, so it goes when the process does, however it ends (`kill -9` included), and
//! a lock file left behind never blocks anyone.
//!
//! Once it holds the lock, a run writes who it is into the file (pid, host, start time,
//! command line, study) so that a second run can name the holder when it refuses, or says
//! whom it waits for. That text is only read while another process holds the lock, and it is
//! cleared when the lock is released. The file itself is never deleted: a process blocked on
//! the old file would then get "the" lock while a third one locked a new file of that name.
//!
//! Shards (`sweep run --shard K/N`, [`super::shard`]) must not block each other, on one
//! machine or on a shared filesystem: a shard holds `.sweep.lock` *shared* (no text written:
//! shared holders would overwrite each other's) and its own `.sweep.K-of-N.lock` exclusive,
//! holder text and all. Shards of one directory thus run side by side, a second copy of the
//! same shard is refused naming the first, and a whole-directory run or `sweep merge` (which
//! holds `.sweep.lock` exclusive, and rewrites `points.jsonl` from the shard files) waits for
//! or refuses while any shard runs, naming the shards from their lock files. On NFS, Linux
//! emulates `flock` by POSIX byte-range locks, which the server arbitrates across clients;
//! Lustre needs the `flock` mount option (README, "On a cluster").

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

use fs4::{FileExt, TryLockError};
use serde::{Deserialize, Serialize};

use crate::error::RunError;

/// The lock file of a results directory.
pub const LOCK_FILE: &str = ".sweep.lock";

/// Who holds a results directory: the contents of its lock file.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Holder {
    /// Process id.
    pub pid: u32,
    /// Host name (`unknown host` where it cannot be found).
    pub host: String,
    /// When it took the lock (RFC 3339, seconds).
    pub since: String,
    /// Its command line.
    pub command: String,
    /// The study it runs.
    pub study: String,
}

impl Holder {
    /// This process, running `study`.
    fn this_process(study: &str) -> Holder {
        Holder {
            pid: std::process::id(),
            host: host_name(),
            since: humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string(),
            command: std::env::args().collect::<Vec<_>>().join(" "),
            study: study.to_string(),
        }
    }

    /// `pid 4242 on host h since 2026-05-01T12:00:00Z, study s: sweep run s.toml`.
    pub fn text(&self) -> String {
        format!(
            "pid {} on host {} since {}, study {}: {}",
            self.pid, self.host, self.since, self.study, self.command
        )
    }
}

/// The host name, from the kernel where it tells (Linux), else from the environment.
pub(crate) fn host_name() -> String {
    ["/proc/sys/kernel/hostname", "/etc/hostname"]
        .iter()
        .filter_map(|p| std::fs::read_to_string(p).ok())
        .chain(
            ["HOSTNAME", "COMPUTERNAME"]
                .iter()
                .filter_map(|v| std::env::var(v).ok()),
        )
        .map(|h| h.trim().to_string())
        .find(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown host".into())
}

/// An exclusive lock on a results directory, released when dropped (or when the process
/// ends).
#[derive(Debug)]
pub struct DirLock {
    file: File,
    path: PathBuf,
    /// Whether this process wrote its text into the file (cleared on drop): the exclusive
    /// holders only.
    wrote_text: bool,
}

/// The locks a shard holds: `.sweep.lock` shared and its own lock file exclusive.
#[derive(Debug)]
pub struct ShardLock {
    /// The shared lock on the directory's lock file.
    pub dir: DirLock,
    /// The exclusive lock on the shard's own lock file.
    pub own: DirLock,
}

impl DirLock {
    /// Lock `dir` (which must exist) for a run of `study`. If another process holds it:
    /// without `wait`, refuse with [`RunError::Locked`] naming the holder; with `wait`, call
    /// `waiting` with the holder's text and block until it is released.
    pub fn acquire(
        dir: &Path,
        study: &str,
        wait: bool,
        waiting: impl FnOnce(&str),
    ) -> Result<DirLock, RunError> {
        DirLock::take(dir, LOCK_FILE, Some(study), wait, waiting)
    }

    /// Lock `dir` for shard `own_file` (`.sweep.K-of-N.lock`) of `study`: `.sweep.lock`
    /// shared, then the shard's file exclusive. Refuses (or with `wait` waits) while a
    /// whole-directory run holds `.sweep.lock`, or another process runs this shard.
    pub fn acquire_shard(
        dir: &Path,
        own_file: &str,
        study: &str,
        wait: bool,
        waiting: impl FnMut(&str),
    ) -> Result<ShardLock, RunError> {
        let mut waiting = waiting;
        let shared = DirLock::take(dir, LOCK_FILE, None, wait, &mut waiting)?;
        let own = DirLock::take(dir, own_file, Some(study), wait, &mut waiting)?;
        other_count_running(dir, own_file)?;
        Ok(ShardLock { dir: shared, own })
    }

    /// Lock `dir/name`: exclusive, writing this process's text, when `study` is given; shared
    /// and silent otherwise.
    fn take(
        dir: &Path,
        name: &str,
        study: Option<&str>,
        wait: bool,
        waiting: impl FnOnce(&str),
    ) -> Result<DirLock, RunError> {
        let path = dir.join(name);
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(RunError::io("open the lock file", &path))?;
        // Called through the trait: std's inherent `File::try_lock` (Rust 1.89) is newer than
        // the workspace's rust-version.
        let attempt = match study {
            Some(_) => FileExt::try_lock(&file),
            None => FileExt::try_lock_shared(&file),
        };
        match attempt {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let holder = holder_text(&path);
                if !wait {
                    return Err(RunError::Locked {
                        dir: dir.to_path_buf(),
                        lock: path,
                        holder,
                    });
                }
                waiting(&holder);
                match study {
                    Some(_) => FileExt::lock(&file),
                    None => FileExt::lock_shared(&file),
                }
                .map_err(RunError::io("lock", &path))?;
            }
            Err(TryLockError::Error(e)) => return Err(RunError::io("lock", &path)(e)),
        }
        let mut lock = DirLock {
            file,
            path,
            wrote_text: false,
        };
        if let Some(study) = study {
            lock.record(&Holder::this_process(study))?;
            lock.wrote_text = true;
        }
        Ok(lock)
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Replace the lock file's text by `holder`.
    fn record(&mut self, holder: &Holder) -> Result<(), RunError> {
        let mut text = serde_json::to_string(holder).expect("holder serialises");
        text.push('\n');
        self.file
            .set_len(0)
            .and_then(|()| self.file.seek(SeekFrom::Start(0)))
            .and_then(|_| self.file.write_all(text.as_bytes()))
            .map_err(RunError::io("write the lock file", &self.path))
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        // Clear the holder's text while still holding the lock; closing the file releases it.
        // A shared holder wrote nothing, and another shared holder may still be there.
        if self.wrote_text {
            let _ = self.file.set_len(0);
        }
    }
}

/// The shard count `N` of a shard lock file name `.sweep.K-of-N.lock`, and its `K-of-N`.
fn shard_count(name: &str) -> Option<(usize, &str)> {
    let tag = name.strip_prefix(".sweep.")?.strip_suffix(".lock")?;
    let (_, n) = tag.split_once("-of-")?;
    Some((n.parse().ok()?, tag))
}

/// Refuse while a shard of another count than `own_file`'s runs in `dir` (its lock file held:
/// a shared lock on it would block). Called holding the own lock, so of two shards of
/// different counts starting together at least one sees the other (both may refuse).
fn other_count_running(dir: &Path, own_file: &str) -> Result<(), RunError> {
    let Some((count, _)) = shard_count(own_file) else {
        return Ok(());
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for e in entries.filter_map(Result::ok) {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some((n, tag)) = shard_count(&name) else {
            continue;
        };
        if n == count {
            continue;
        }
        let Ok(file) = File::open(e.path()) else {
            continue;
        };
        if let Err(TryLockError::WouldBlock) = FileExt::try_lock_shared(&file) {
            let path = e.path();
            return Err(RunError::ShardCount {
                dir: dir.to_path_buf(),
                holder: holder_text(&path),
                lock: path,
                other: tag.to_string(),
                count,
            });
        }
    }
    Ok(())
}

/// The holder's text from the lock file another process holds. It writes it just after
/// taking the lock, so an empty or partial file is read again a few times before giving up.
/// `.sweep.lock` held shared by shards has no text: the shards' own lock files name them.
fn holder_text(path: &Path) -> String {
    let shards = shard_holders(path);
    if !shards.is_empty() {
        return format!("shards, as their lock files say: {}", shards.join("; "));
    }
    for attempt in 0..20 {
        let mut text = String::new();
        let read = File::open(path).and_then(|mut f| f.read_to_string(&mut text));
        if read.is_ok() {
            if let Ok(h) = serde_json::from_str::<Holder>(text.trim()) {
                return h.text();
            }
        }
        if attempt < 19 {
            std::thread::sleep(Duration::from_millis(10));
        }
    }
    "a process that has not said who it is".into()
}

/// The texts of the shard lock files (`.sweep.K-of-N.lock`) beside the directory lock
/// `path`, when it is empty: the shards that hold it shared (a shard killed with SIGKILL
/// leaves its text behind, so one of these may be gone; at least one is there).
fn shard_holders(path: &Path) -> Vec<String> {
    if path.file_name().is_none_or(|n| n != LOCK_FILE)
        || std::fs::metadata(path).is_ok_and(|m| m.len() > 0)
    {
        return Vec::new();
    }
    let Some(dir) = path.parent() else {
        return Vec::new();
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<String> = entries
        .filter_map(Result::ok)
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let tag = name.strip_prefix(".sweep.")?.strip_suffix(".lock")?;
            let text = std::fs::read_to_string(e.path()).ok()?;
            let h = serde_json::from_str::<Holder>(text.trim()).ok()?;
            Some(format!("shard {tag}: {}", h.text()))
        })
        .collect();
    found.sort();
    found
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::mpsc;
    use std::time::Instant;

    #[test]
    fn a_second_lock_is_refused_naming_the_holder_until_the_first_is_dropped() {
        let t = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(t.path(), "s1", false, |_| panic!("no wait")).unwrap();
        let text = std::fs::read_to_string(first.path()).unwrap();
        let holder: Holder = serde_json::from_str(text.trim()).unwrap();
        assert_eq!(holder.pid, std::process::id());
        assert_eq!(holder.study, "s1");
        // flock locks belong to the open file, so a second open in this process conflicts.
        match DirLock::acquire(t.path(), "s2", false, |_| panic!("no wait")) {
            Err(RunError::Locked { dir, holder, .. }) => {
                assert_eq!(dir, t.path());
                assert!(
                    holder.contains(&format!("pid {} on host", std::process::id())),
                    "{holder}"
                );
                assert!(holder.contains("study s1"), "{holder}");
            }
            other => panic!("{other:?}"),
        }
        drop(first);
        // Released: the text is cleared, the file stays, the next run gets the lock.
        assert_eq!(
            std::fs::read_to_string(t.path().join(LOCK_FILE)).unwrap(),
            ""
        );
        let again = DirLock::acquire(t.path(), "s2", false, |_| panic!("no wait")).unwrap();
        let text = std::fs::read_to_string(again.path()).unwrap();
        assert!(text.contains("\"study\":\"s2\""), "{text}");
    }

    #[test]
    fn waiting_blocks_until_the_holder_releases() {
        let t = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(t.path(), "s1", false, |_| ()).unwrap();
        let (tx, rx) = mpsc::channel();
        let dir = t.path().to_path_buf();
        let waiter = std::thread::spawn(move || {
            let mut told = String::new();
            let lock = DirLock::acquire(&dir, "s2", true, |h| told = h.to_string()).unwrap();
            tx.send(Instant::now()).unwrap();
            drop(lock);
            told
        });
        // Still waiting after a while.
        assert!(rx.recv_timeout(Duration::from_millis(300)).is_err());
        let released = Instant::now();
        drop(first);
        let got = rx.recv_timeout(Duration::from_secs(10)).unwrap();
        assert!(got >= released);
        let told = waiter.join().unwrap();
        assert!(told.contains("study s1"), "{told}");
    }

    #[test]
    fn an_unreadable_holder_text_still_refuses() {
        let t = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(t.path(), "s1", false, |_| ()).unwrap();
        std::fs::write(first.path(), "garbage").unwrap();
        match DirLock::acquire(t.path(), "s2", false, |_| ()) {
            Err(e @ RunError::Locked { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains("has not said who it is"), "{msg}");
                assert!(msg.contains(LOCK_FILE), "{msg}");
            }
            other => panic!("{other:?}"),
        }
    }
}
