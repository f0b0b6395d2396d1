//! Atomic writes of results files, whole or streamed, and their temporaries.
//!
//! Every file a run, a merge or `sweep launch` writes goes through here: the bytes go to a
//! temporary file of its own beside the target (`.sweep-<file name>.<random>.tmp`, a unique
//! name per write, so concurrent writers never share one), which is flushed to disk and then
//! renamed over the target. A reader sees the old file or the new one, never half of one; on
//! every error the temporary is removed and the target left as it was. A run that is killed
//! mid-write leaves its temporary behind: [`is_temporary`] recognises it, and a whole run
//! deletes such files when it starts (holding the directory's lock, so no one is writing them).
//!
//! [`write_atomic`] writes bytes held in memory; [`AtomicFile`] (and [`write_atomic_with`] on
//! top of it) streams a file too large to hold, such as a 10^6-point `table.json` or
//! `points.jsonl`.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::RunError;

/// How the temporary files of an atomic write begin: `.sweep-<file name>.<random>.tmp`.
pub const TEMP_PREFIX: &str = ".sweep-";
/// How they end.
pub const TEMP_SUFFIX: &str = ".tmp";

/// Whether a file name is that of an atomic write's temporary ([`TEMP_PREFIX`], [`TEMP_SUFFIX`]).
pub fn is_temporary(name: &str) -> bool {
    name.starts_with(TEMP_PREFIX) && name.ends_with(TEMP_SUFFIX)
}

/// A file being written atomically: written through [`AtomicFile::file`], it replaces its
/// target only on [`AtomicFile::commit`]; dropped uncommitted (an error on the way), it is
/// deleted and the target stays as it was.
pub struct AtomicFile {
    tmp: tempfile::NamedTempFile,
    path: PathBuf,
}

impl AtomicFile {
    /// Start writing `path`: create its temporary beside it, with the permissions
    /// `std::fs::write` gives (0666 less the umask; not tempfile's 0600).
    pub fn create(path: &Path) -> Result<AtomicFile, RunError> {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = path
            .file_name()
            .map_or_else(|| "file".into(), |n| n.to_string_lossy().into_owned());
        let prefix = format!("{TEMP_PREFIX}{name}.");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(TEMP_SUFFIX);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let tmp = builder
            .tempfile_in(dir)
            .map_err(RunError::io("create a temporary file in", dir))?;
        Ok(AtomicFile {
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// The temporary file, to write the contents into.
    pub fn file(&mut self) -> &mut File {
        self.tmp.as_file_mut()
    }

    /// Flush the temporary to disk and rename it over the target.
    pub fn commit(self) -> Result<(), RunError> {
        let path = self.path;
        self.tmp
            .as_file()
            .sync_all()
            .map_err(RunError::io("write", &path))?;
        self.tmp
            .persist(&path)
            .map_err(|e| RunError::io("rename a temporary file into", &path)(e.error))?;
        Ok(())
    }
}

/// Write `bytes` to `path` atomically (module docs).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// Write `path` atomically with the contents `write` streams into it (module docs).
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut File) -> std::io::Result<()>,
) -> Result<(), RunError> {
    let mut out = AtomicFile::create(path)?;
    write(out.file()).map_err(RunError::io("write", path))?;
    out.commit()
}

/// Delete `path`; one that does not exist is fine.
pub fn remove_if_exists(path: &Path) -> Result<(), RunError> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(RunError::io("remove", path)(e)),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The files of `dir`, sorted.
    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn atomic_writes_leave_no_temporary_file_whatever_fails() {
        let t = tempfile::TempDir::new().unwrap();
        let path = t.path().join("table.csv");
        write_atomic(&path, b"first\n").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"first\n");
        assert_eq!(listing(t.path()), ["table.csv"]);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode();
            assert_ne!(
                mode & 0o044,
                0,
                "readable beyond the owner, as std::fs::write makes it: {mode:o}"
            );
        }

        // A disk that fills up half way through: the old file stays, the temporary goes.
        let e = write_atomic_with(&path, |f| {
            f.write_all(&[b'x'; 200_000])?;
            let names = listing(t.path());
            assert_eq!(names.len(), 2, "the temporary exists while writing");
            assert!(names.iter().any(|n| is_temporary(n)), "{names:?}");
            Err(std::io::Error::from_raw_os_error(28)) // ENOSPC
        })
        .unwrap_err();
        let msg = format!("{e}: {}", std::error::Error::source(&e).unwrap());
        assert!(
            msg.contains("cannot write") && msg.contains("table.csv"),
            "{msg}"
        );
        assert_eq!(std::fs::read(&path).unwrap(), b"first\n");
        assert_eq!(listing(t.path()), ["table.csv"]);

        // The rename fails (the target is a directory): the temporary goes too.
        let target = t.path().join("table.json");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep"), "x").unwrap();
        let e = write_atomic(&target, b"{}").unwrap_err();
        assert!(
            e.to_string().contains("rename a temporary file into"),
            "{e}"
        );
        assert_eq!(listing(t.path()), ["table.csv", "table.json"]);

        // The directory is gone: the error names it.
        let gone = t.path().join("gone").join("x.csv");
        let e = write_atomic(&gone, b"x").unwrap_err();
        assert!(e.to_string().contains("gone"), "{e}");
    }

    #[test]
    fn concurrent_atomic_writes_of_one_file_never_collide() {
        let t = tempfile::TempDir::new().unwrap();
        let path = t.path().join("run.json");
        std::thread::scope(|s| {
            for i in 0..8 {
                let path = &path;
                s.spawn(move || {
                    for _ in 0..50 {
                        write_atomic(path, format!("{i}\n").as_bytes()).unwrap();
                    }
                });
            }
        });
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.trim().parse::<u32>().unwrap() < 8, "{text}");
        assert_eq!(listing(t.path()), ["run.json"]);
    }

    #[test]
    fn temporaries_are_recognised_by_their_name() {
        assert!(is_temporary(".sweep-table.csv.a1B2c3.tmp"));
        assert!(!is_temporary("table.csv"));
        assert!(!is_temporary("table.csv.tmp"));
        assert!(!is_temporary(".sweep.lock"));
    }
}
