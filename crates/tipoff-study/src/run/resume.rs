//! Resuming: what an earlier run left in `points.jsonl` that this run can use, and the points
//! still to launch.

use std::collections::{HashMap, HashSet};
use std::fs::OpenOptions;
use std::path::Path;

use super::quarantine::Quarantined;
use super::shard;
use crate::error::RunError;
use crate::record::{self, Kept, Rejected};
use crate::study::Plan;

/// What an earlier run left in `points.jsonl` that this run can use.
pub(super) struct Resumed {
    /// The records of this plan and solver build, by key (the first of each key).
    pub(super) records: HashMap<String, Kept>,
    /// Records of another solver build, dropped from the file.
    pub(super) stale: usize,
    /// Whether an incomplete last line was cut off.
    pub(super) truncated_tail: bool,
    /// `ok` records that fail [`record::recheck`] (edited or damaged), dropped from the file:
    /// their points run again.
    pub(super) rejected: Rejected,
    /// Damaged lines moved to the damaged-lines file (`quarantine`), dropped from the file.
    pub(super) quarantined: Quarantined,
}

/// Read `points.jsonl` (if any): refuse records of another plan, keep the wanted ones (what a
/// run needs of them, [`Kept`]) that pass [`record::recheck`], cut off an incomplete last
/// line, and rewrite the file without the records of another solver build and the rejected
/// ones (their points run again; the run says so, and `run.json` counts them). A damaged line
/// is refused, or with `quarantine` moved to the damaged-lines file
/// ([`super::files::damaged_path`]) and dropped from the file.
pub(super) fn resume(
    plan: &Plan,
    keys: &[String],
    points_path: &Path,
    checking: bool,
    quarantine: bool,
) -> Result<Resumed, RunError> {
    let wanted: HashSet<&str> = keys.iter().map(String::as_str).collect();
    let mut out = Resumed {
        records: HashMap::new(),
        stale: 0,
        truncated_tail: false,
        rejected: Rejected::new(checking),
        quarantined: Quarantined::default(),
    };
    let mut other_plan: Option<(String, String)> = None;
    let damage = if quarantine {
        record::Damage::Skip
    } else {
        record::Damage::Refuse
    };
    let scanned = record::scan_points(points_path, damage, |rec, at| {
        if rec.plan != plan.resume_sha256 {
            other_plan.get_or_insert_with(|| (rec.study.clone(), rec.plan.clone()));
        } else if !wanted.contains(rec.key.as_str()) {
            out.stale += 1;
        } else if !out.records.contains_key(&rec.key) && out.rejected.passes(&rec, plan) {
            let key = rec.key.clone();
            out.records.insert(key, Kept::of(rec, plan, at));
        }
    })?;
    if let Some((study, found)) = other_plan {
        return Err(RunError::StudyChanged {
            path: points_path.to_path_buf(),
            study,
            found: found.chars().take(16).collect(),
            expected: plan.resume_sha256[..16].to_string(),
        });
    }
    let Some(mut scanned) = scanned else {
        return Ok(out);
    };
    out.quarantined.take(points_path, &mut scanned)?;
    if scanned.truncated_tail {
        out.truncated_tail = true;
        let f = OpenOptions::new()
            .write(true)
            .open(points_path)
            .map_err(RunError::io("open", points_path))?;
        f.set_len(scanned.valid_len)
            .map_err(RunError::io("truncate", points_path))?;
    }
    if out.stale > 0 || out.rejected.count > 0 || out.quarantined.count > 0 {
        // Keep only the records of this solver build that pass the re-check.
        shard::write_records(points_path, &mut out.records)?;
    }
    Ok(out)
}

/// The grid indices to launch (the first point of each key without a record), and the number
/// of distinct keys.
pub(super) fn to_do(keys: &[String], records: &HashMap<String, Kept>) -> (Vec<usize>, usize) {
    let mut seen = HashSet::new();
    let todo: Vec<usize> = (0..keys.len())
        .filter(|&i| seen.insert(keys[i].as_str()) && !records.contains_key(&keys[i]))
        .collect();
    (todo, seen.len())
}
