//! `run.json`: what a run found when it started and, once it is done, what it did; and the
//! `--verbose` line that announces it.

use serde_json::json;

use super::files::POINTS_FILE;
use super::launches::LaunchTimes;
use super::lock;
use super::options::{Part, RunOptions};
use super::quarantine::Quarantined;
use crate::record::{Rejected, SolverId, Totals};
use crate::study::Plan;

/// The contents of `run.json`: what this run found and, once it is done, what it did.
pub(super) struct RunMeta<'a> {
    pub(super) plan: &'a Plan,
    pub(super) opts: &'a RunOptions,
    pub(super) id: &'a SolverId,
    pub(super) started: String,
    pub(super) unique: usize,
    pub(super) resumed: usize,
    pub(super) to_compute: usize,
    pub(super) stale: usize,
    pub(super) truncated_tail: bool,
    /// Records read back that failed the re-check, not resumed.
    pub(super) rejected: Rejected,
    /// Damaged lines moved aside (`--quarantine`).
    pub(super) quarantined: Quarantined,
    pub(super) part: Part,
    /// Shard record files folded into `points.jsonl`.
    pub(super) folded: usize,
}

/// The end of a run, for `run.json`.
pub(super) struct Finished<'a> {
    pub(super) date: String,
    pub(super) totals: &'a Totals,
    pub(super) wall_s: f64,
    pub(super) times: &'a LaunchTimes,
}

impl RunMeta<'_> {
    /// The `--verbose` line: the plan, what is already done and what will run where.
    pub(super) fn announcement(&self) -> String {
        let mut notes = String::new();
        if self.truncated_tail {
            notes.push_str("; dropped the incomplete last line of an interrupted run");
        }
        if let Some((index, why)) = &self.rejected.first {
            notes.push_str(&format!(
                "; WARNING: {} record(s) read back break the model's rules (edited or damaged; the first, point {index}: {why}): dropped, their points run again",
                self.rejected.count
            ));
        }
        if let Some(w) = self.quarantined.warning() {
            notes.push_str(&format!("; {w}"));
        }
        if self.stale > 0 {
            notes.push_str(&format!(
                "; ignored {} points of another solver build",
                self.stale
            ));
        }
        if self.folded > 0 {
            notes.push_str(&format!(
                "; folded {} shard record file(s) into {POINTS_FILE}",
                self.folded
            ));
        }
        let part = match self.part {
            Part::Shard(s) => format!(", shard {s} (indices i % {} = {})", s.count, s.index),
            Part::Merge { .. } => ", merge".into(),
            Part::Whole => String::new(),
        };
        format!(
            "sweep: {}: {} points ({}){part}; {} already done, {} to run on {} thread(s) -> {}{notes}",
            self.plan.name,
            self.plan.len(),
            self.plan.shape_text(),
            self.resumed,
            self.to_compute,
            self.opts.jobs,
            self.opts.out_dir.display()
        )
    }

    /// `run.json`'s bytes: `finished` is null until the run is done.
    pub(super) fn to_bytes(&self, finished: Option<Finished>) -> Vec<u8> {
        let plan = self.plan;
        let mut m = json!({
            "study": plan.name,
            "study_file": plan.path.display().to_string(),
            "study_sha256": plan.study_sha256,
            "plan_sha256": plan.plan_sha256,
            "solver": self.id,
            "sweep_version": env!("CARGO_PKG_VERSION"),
            "started": self.started,
            "jobs": self.opts.jobs,
            "points": plan.len(),
            "unique": self.unique,
            "resumed": self.resumed,
            "to_compute": self.to_compute,
            "stale_ignored": self.stale,
            "truncated_tail_dropped": self.truncated_tail,
            "rejected_records": self.rejected.count,
            "quarantined_lines": self.quarantined.count,
            "finished": null,
        });
        match self.part {
            Part::Shard(s) => {
                m["shard"] = json!({ "index": s.index, "count": s.count, "rule": "grid index % count == index" });
                m["pid"] = json!(std::process::id());
                m["host"] = json!(lock::host_name());
            }
            Part::Merge { .. } | Part::Whole => {
                m["merge"] = json!(matches!(self.part, Part::Merge { .. }));
                m["shard_files_folded"] = json!(self.folded);
            }
        }
        if let Some(f) = finished {
            let (wall, times) = (f.wall_s, f.times);
            m["finished"] = json!(f.date);
            m["wall_s"] = json!((wall * 1e3).round() / 1e3);
            m["totals"] = json!(f.totals);
            m["launches"] = json!({
                "computed": times.count,
                "wall_ms_sum": (times.sum * 1e3).round() / 1e3,
                "wall_ms_max": times.max,
                "launches_per_s": if wall > 0.0 { ((times.count as f64 / wall) * 10.0).round() / 10.0 } else { 0.0 },
            });
        }
        let mut bytes = serde_json::to_vec_pretty(&m).expect("metadata serialises");
        bytes.push(b'\n');
        bytes
    }
}
