//! Launching: the points still to do, one rayon task each, their records appended to the record
//! file as they arrive.
//!
//! One launch is one rayon task (`with_max_len(1)`, so a slow pseudo-rigid launch never holds
//! up a batch of others) in the run's pool; each evaluation is sequential. Workers evaluate and
//! serialise, and send the records over a channel to the calling thread, which appends each as
//! one line and flushes it ([`Appender`]), so a killed run loses only the launches in flight.

use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use rayon::prelude::*;

use super::options::Stop;
use crate::error::RunError;
use crate::evaluate::{self, Evaluate};
use crate::record::{Kept, LineAt, PointRecord, Status, Totals};
use crate::study::Plan;

/// A record as a worker sends it: its line (newline included) and the record.
type Sent = (Result<String, serde_json::Error>, PointRecord);

/// The launches of a run.
pub(super) struct Launches<'a, E: ?Sized> {
    /// The study.
    pub(super) plan: &'a Plan,
    /// The resume key of each point, in plan order.
    pub(super) keys: &'a [String],
    /// What evaluates the points.
    pub(super) evaluator: &'a E,
    /// The record file the lines are appended to.
    pub(super) points_path: &'a Path,
    /// Whether to show a progress bar.
    pub(super) progress: bool,
    /// Set by another thread to stop: no point starts after it.
    pub(super) stop: &'a Stop,
}

impl<E: Evaluate + ?Sized> Launches<'_, E> {
    /// Launch the points `todo` on `pool`, appending each record to the record file as it
    /// arrives and adding it to `records`. The first write error stops the launching of further
    /// points and is returned once the points in flight are done; so does a stop
    /// ([`RunOptions::stop`](super::RunOptions::stop)) that leaves points not started
    /// ([`RunError::Stopped`]).
    pub(super) fn run(
        &self,
        todo: &[usize],
        pool: &rayon::ThreadPool,
        records: &mut HashMap<String, Kept>,
    ) -> Result<LaunchTimes, RunError> {
        let mut out = Appender::open(self.points_path)?;
        out.pb = progress_bar(todo.len(), self.progress, &self.plan.name);
        let abort = AtomicBool::new(false);
        std::thread::scope(|s| {
            // Workers compute and serialise; this thread only appends lines.
            let (tx, rx) = mpsc::channel::<Sent>();
            let abort = &abort;
            s.spawn(move || self.evaluate_all(todo, pool, tx, abort));
            for (line, rec) in rx {
                if out.append(line) {
                    abort.store(true, Ordering::Relaxed);
                }
                let at = out.count(&rec);
                records.insert(rec.key.clone(), Kept::of(rec, self.plan, at));
            }
        });
        let done = out.launched.points;
        let times = out.finish()?;
        if done < todo.len() && self.stop.is_stopped() {
            return Err(RunError::Stopped {
                path: self.points_path.to_path_buf(),
                done,
                left: todo.len() - done,
            });
        }
        Ok(times)
    }

    /// Evaluate the points `todo` on `pool`, sending each record to `tx`; once `abort` is set,
    /// the points not yet started are skipped.
    fn evaluate_all(
        &self,
        todo: &[usize],
        pool: &rayon::ThreadPool,
        tx: mpsc::Sender<Sent>,
        abort: &AtomicBool,
    ) {
        pool.install(|| {
            todo.par_iter().with_max_len(1).for_each_with(tx, |tx, &i| {
                if abort.load(Ordering::Relaxed) || self.stop.is_stopped() {
                    return;
                }
                let plan = self.plan;
                let rec = evaluate::record(self.evaluator, plan, &plan.points[i], &self.keys[i]);
                let line = crate::record::line(&rec);
                let _ = tx.send((line, rec));
            })
        })
    }
}

/// The calling thread's side of the launches: appends each line to the record file, knows
/// where it went, counts the launches and shows them on the progress bar.
struct Appender<'a> {
    file: File,
    path: &'a Path,
    /// Where the next line goes, for the records held ([`Kept::line`]).
    next: LineAt,
    write_error: Option<RunError>,
    times: LaunchTimes,
    launched: Totals,
    pb: ProgressBar,
}

impl<'a> Appender<'a> {
    /// Open the record file `path` for appending (creating it); no progress bar yet.
    fn open(path: &'a Path) -> Result<Appender<'a>, RunError> {
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(RunError::io("open", path))?;
        let offset = file.metadata().map_err(RunError::io("open", path))?.len();
        let shared: Arc<Path> = Arc::from(path);
        Ok(Appender {
            file,
            path,
            next: LineAt {
                file: shared,
                offset,
                len: 0,
            },
            write_error: None,
            times: LaunchTimes::default(),
            launched: Totals::default(),
            pb: ProgressBar::hidden(),
        })
    }

    /// Append a record's `line`, unless an earlier write failed; `true` if this one fails (the
    /// launches are to stop). Where the line goes is noted for [`Appender::count`].
    fn append(&mut self, line: Result<String, serde_json::Error>) -> bool {
        self.next.len = line.as_ref().map_or(0, |l| l.len() as u64);
        if self.write_error.is_some() {
            return false;
        }
        let result = line
            .map_err(|source| RunError::Serialise {
                what: "a point record",
                source,
            })
            .and_then(|line| {
                self.file
                    .write_all(line.as_bytes())
                    .and_then(|_| self.file.flush())
                    .map_err(RunError::io("append to", self.path))
            });
        match result {
            Ok(()) => false,
            Err(e) => {
                self.write_error = Some(e);
                true
            }
        }
    }

    /// Count the launch of `rec` and show it; where its line is.
    fn count(&mut self, rec: &PointRecord) -> LineAt {
        if rec.status != Status::Invalid {
            // Invalid points never launched: keep them out of the launch count and rate.
            self.times.add(rec.wall_ms);
        }
        self.launched.add(rec.status);
        if rec.status != Status::Ok {
            self.pb.set_message(not_ok_text(&self.launched));
        }
        self.pb.inc(1);
        let at = self.next.clone();
        self.next.offset += self.next.len;
        at
    }

    /// Clear the progress bar; the launch times, or the first write error.
    fn finish(self) -> Result<LaunchTimes, RunError> {
        self.pb.finish_and_clear();
        match self.write_error {
            Some(e) => Err(e),
            None => Ok(self.times),
        }
    }
}

/// The progress bar of `len` launches of study `name` (hidden unless `show` and stderr is a
/// terminal).
fn progress_bar(len: usize, show: bool, name: &str) -> ProgressBar {
    if !show || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr());
    let style =
        ProgressStyle::with_template("{prefix} {wide_bar} {pos}/{len} {rate} ETA {eta} {msg}")
            .expect("valid template")
            .with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                let _ = write!(w, "{:.1} launches/s", s.per_sec());
            });
    pb.set_style(style);
    pb.set_prefix(name.to_string());
    pb.set_message(not_ok_text(&Totals::default()));
    pb
}

/// The progress bar's message: the count of every status but `ok` (`2 failed, 0 invalid`).
fn not_ok_text(totals: &Totals) -> String {
    let parts: Vec<String> = totals
        .counts()
        .filter(|(s, _)| *s != Status::Ok)
        .map(|(s, n)| format!("{n} {}", s.as_str()))
        .collect();
    parts.join(", ")
}

/// Wall times of the launches of this run (invalid points excluded: they never launch).
#[derive(Default)]
pub(super) struct LaunchTimes {
    /// Launches.
    pub(super) count: usize,
    /// Their wall times' sum, ms.
    pub(super) sum: f64,
    /// The longest, ms.
    pub(super) max: f64,
}

impl LaunchTimes {
    fn add(&mut self, ms: f64) {
        self.count += 1;
        self.sum += ms;
        self.max = self.max.max(ms);
    }
}
