//! `--quarantine`: the damaged lines of a points file moved to its damaged-lines file
//! ([`crate::record::damaged_path`]), counted for the run's warning and `run.json`.

use std::path::Path;

use crate::error::RunError;
use crate::record::damaged_path;

/// Damaged lines moved out of points files (`--quarantine`): how many, and the first one's
/// file, line number and reason.
#[derive(Clone, Debug, Default)]
pub struct Quarantined {
    /// Lines moved.
    pub count: usize,
    /// The first: the file it was in, its 1-based line number there, what was wrong.
    pub first: Option<(std::path::PathBuf, usize, String)>,
}

impl Quarantined {
    /// Append the damaged lines `scanned` found in `path` to [`damaged_path`] (the caller
    /// then rewrites `path` without them) and count them here.
    pub(super) fn take(
        &mut self,
        path: &Path,
        scanned: &mut crate::record::Scanned,
    ) -> Result<(), RunError> {
        if scanned.damaged.is_empty() {
            return Ok(());
        }
        use std::io::Write;
        let to = damaged_path(path);
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&to)
            .map_err(RunError::io("open", &to))?;
        for (line, why, bytes) in scanned.damaged.drain(..) {
            f.write_all(&bytes)
                .map_err(RunError::io("append to", &to))?;
            self.count += 1;
            self.first.get_or_insert((path.to_path_buf(), line, why));
        }
        f.flush().map_err(RunError::io("append to", &to))
    }

    /// Add the lines another file moved.
    pub(super) fn add(&mut self, other: Quarantined) {
        self.count += other.count;
        if self.first.is_none() {
            self.first = other.first;
        }
    }

    /// The warning a run prints: what was moved where, and the first line's reason.
    pub fn warning(&self) -> Option<String> {
        let (path, line, why) = self.first.as_ref()?;
        Some(format!(
            "WARNING: moved {} damaged record line(s) to {} (the first, line {line} of {}: {why}); their points run again",
            self.count,
            damaged_path(path).display(),
            path.display()
        ))
    }
}
