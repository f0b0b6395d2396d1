//! Shards: one study split over independent processes (a SLURM job array, a Kubernetes
//! Indexed Job, an AWS Batch array job), and their records folded back together.
//!
//! **The partition.** Shard `K` of `N` (0-based, `0 <= K < N`) is the grid indices `i` with
//! `i % N == K` (round-robin). Every index is in exactly one shard, on every machine, for any
//! `N` (shards beyond the number of points are empty). Round-robin, not blocks, because the
//! grid is in axis order, first axis slowest: the costly regions of a design space (soft
//! guideways, many modes, pseudo-rigid sets at 2-3x the work of a launch) are contiguous runs
//! of indices, and blocks would hand them all to a few shards, while round-robin deals each
//! region out to all of them. A point whose parameters repeat an earlier point's (same resume
//! key) is launched only by the shard of the first index with that key, so each distinct
//! launch is made once across all shards.
//!
//! **Files.** Shard `K` of `N` appends its records to `points.K-of-N.jsonl` and writes
//! `run.K-of-N.json` (as `run.json`, with `"shard"`), never a table, and never touches a file
//! another shard writes; it locks `.sweep.K-of-N.lock` (and `.sweep.lock` shared, [`super::lock`]).
//! It resumes from its own file and from `points.jsonl` (read only), so a rerun of a shard,
//! with the same `N` or another, launches only what no merged record holds.
//!
//! **Merge.** A whole-directory run (`sweep run` without a shard, and `sweep merge`, which
//! launches nothing) folds every `points.*-of-*.jsonl` file into `points.jsonl` (each key
//! once, the first record found; rewritten atomically, in grid order) and deletes them, then
//! tabulates: the tables are those of a single run, byte for byte, since they are written from
//! the same records by the same function. `run.K-of-N.json` files stay, and tell the missing
//! points' report which shards never started or never finished.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde_json::Value as Json;

use super::quarantine::Quarantined;
use crate::atomic::{remove_if_exists, AtomicFile};
use crate::error::RunError;
use crate::record::{self, Kept, LineAt, Rejected};
use crate::study::Plan;

/// Shard `index` of `count` (0-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shard {
    /// K, `0 <= K < N`.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`; the message names the rule broken.
    pub fn new(index: usize, count: usize) -> Result<Shard, String> {
        if count == 0 {
            return Err("the shard count N must be at least 1, not 0".into());
        }
        if index >= count {
            return Err(format!(
                "the shard index K must be below the shard count N = {count} (shards are numbered 0 to {}), not {index}",
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }

    /// Whether grid index `i` belongs to this shard: `i % N == K`.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index
    }

    /// `K-of-N`, as the shard's file names carry it.
    pub fn tag(&self) -> String {
        format!("{}-of-{}", self.index, self.count)
    }

    /// `points.K-of-N.jsonl`.
    pub fn points_file(&self) -> String {
        format!("points.{}.jsonl", self.tag())
    }

    /// `run.K-of-N.json`.
    pub fn run_file(&self) -> String {
        format!("run.{}.json", self.tag())
    }

    /// `.sweep.K-of-N.lock`.
    pub fn lock_file(&self) -> String {
        format!(".sweep.{}.lock", self.tag())
    }

    /// The shard a file name `<prefix>K-of-N<suffix>` names, if it names one.
    pub fn from_file_name(name: &str, prefix: &str, suffix: &str) -> Option<Shard> {
        let tag = name.strip_prefix(prefix)?.strip_suffix(suffix)?;
        let (k, n) = tag.split_once("-of-")?;
        let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
        if !digits(k) || !digits(n) {
            return None;
        }
        Shard::new(k.parse().ok()?, n.parse().ok()?).ok()
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// `K/N`: two decimal integers.
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("expected K/N (shard K of N, 0 <= K < N, e.g. 0/4), not `{s}`");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

/// Which shard this process runs, and from where it knows: `--shard K/N`; else `--shards N`
/// with the index from `JOB_COMPLETION_INDEX` (Kubernetes Indexed Job),
/// `AWS_BATCH_JOB_ARRAY_INDEX` or `SLURM_ARRAY_TASK_ID`, the first set; else, inside a SLURM
/// array task, `K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN`, `N = SLURM_ARRAY_TASK_COUNT`
/// (a contiguous array, step 1); else none (a whole-directory run). `env` reads a variable.
pub fn select(
    flag: Option<Shard>,
    count: Option<usize>,
    env: impl Fn(&str) -> Option<String>,
) -> Result<Option<(Shard, String)>, String> {
    if let Some(s) = flag {
        return Ok(Some((s, format!("--shard {s}"))));
    }
    let number = |var: &str| -> Result<Option<usize>, String> {
        match env(var) {
            None => Ok(None),
            Some(v) => v.trim().parse().map(Some).map_err(|_| {
                format!("{var} = `{v}` is not a whole number (the shard index variables must be)")
            }),
        }
    };
    if let Some(n) = count {
        const INDEX_VARS: [&str; 3] = [
            "JOB_COMPLETION_INDEX",
            "AWS_BATCH_JOB_ARRAY_INDEX",
            "SLURM_ARRAY_TASK_ID",
        ];
        for var in INDEX_VARS {
            if let Some(k) = number(var)? {
                let s =
                    Shard::new(k, n).map_err(|e| format!("--shards {n} with {var} = {k}: {e}"))?;
                return Ok(Some((s, format!("--shards {n}, {var} = {k}"))));
            }
        }
        return Err(format!(
            "--shards {n} takes the shard index from {}, and none is set; give --shard K/{n} instead",
            INDEX_VARS.join(", ")
        ));
    }
    let Some(id) = number("SLURM_ARRAY_TASK_ID")? else {
        return Ok(None);
    };
    let need = |var: &str| -> Result<usize, String> {
        number(var)?
            .ok_or_else(|| format!("SLURM_ARRAY_TASK_ID is set but {var} is not; give --shard K/N"))
    };
    let (n, min) = (
        need("SLURM_ARRAY_TASK_COUNT")?,
        need("SLURM_ARRAY_TASK_MIN")?,
    );
    if let Some(step) = number("SLURM_ARRAY_TASK_STEP")? {
        if step != 1 {
            return Err(format!(
                "SLURM_ARRAY_TASK_STEP = {step}: shards from a SLURM array need a contiguous array (--array=0-{}); give --shard K/N",
                n.saturating_sub(1)
            ));
        }
    }
    let k = id.checked_sub(min).ok_or_else(|| {
        format!("SLURM_ARRAY_TASK_ID = {id} is below SLURM_ARRAY_TASK_MIN = {min}")
    })?;
    let s = Shard::new(k, n).map_err(|e| {
        format!(
            "SLURM array task {id} (min {min}, count {n}): {e}; the array is not contiguous (--array=A-B without a step or list); give --shard K/N"
        )
    })?;
    Ok(Some((
        s,
        format!("SLURM array task {id} of {min}..{}", min + n - 1),
    )))
}

/// For every grid index, the first index with the same resume key (the one that launches it).
pub fn first_of_key(keys: &[String]) -> Vec<usize> {
    let mut first: HashMap<&str, usize> = HashMap::with_capacity(keys.len());
    keys.iter()
        .enumerate()
        .map(|(i, k)| *first.entry(k.as_str()).or_insert(i))
        .collect()
}

/// Add the wanted records of a points file to `records` without modifying the file (the first
/// record of a key wins; a truncated last line is ignored; unwanted records are never held, and
/// of the wanted ones only what a run needs, [`Kept`]). Records of another plan are an error;
/// the others not wanted (another solver build's, or another shard's) are counted and skipped,
/// and so are `ok` records that fail [`record::recheck`] when `checking` (records of the
/// tipoff solver; their points run again).
/// A damaged line is refused, or with `quarantine` appended to the file's damaged-lines file
/// ([`super::files::damaged_path`]) and counted there (the caller rewrites or deletes `path`).
/// Returns (read, skipped, rejected).
pub fn read_into(
    plan: &Plan,
    wanted: &HashSet<&str>,
    path: &Path,
    records: &mut HashMap<String, Kept>,
    checking: bool,
    quarantine: Option<&mut Quarantined>,
) -> Result<(usize, usize, Rejected), RunError> {
    let mut other_plan: Option<(String, String)> = None;
    let (mut read, mut skipped) = (0, 0);
    let mut rejected = Rejected::new(checking);
    let damage = if quarantine.is_some() {
        record::Damage::Skip
    } else {
        record::Damage::Refuse
    };
    let scanned = record::scan_points(path, damage, |rec, at| {
        if rec.plan != plan.resume_sha256 {
            other_plan.get_or_insert_with(|| (rec.study.clone(), rec.plan.clone()));
            return;
        }
        if !wanted.contains(rec.key.as_str()) {
            skipped += 1;
            return;
        }
        read += 1;
        if !records.contains_key(&rec.key) && rejected.passes(&rec, plan) {
            let key = rec.key.clone();
            records.insert(key, Kept::of(rec, plan, at));
        }
    })?;
    if let Some((study, found)) = other_plan {
        return Err(RunError::StudyChanged {
            path: path.to_path_buf(),
            study,
            found: found.chars().take(16).collect(),
            expected: plan.resume_sha256[..16].to_string(),
        });
    }
    if let (Some(q), Some(mut s)) = (quarantine, scanned) {
        q.take(path, &mut s)?;
    }
    Ok((read, skipped, rejected))
}

/// The files in `dir` named `<prefix>K-of-N<suffix>`, by shard.
pub fn files(dir: &Path, prefix: &str, suffix: &str) -> Result<Vec<(Shard, PathBuf)>, RunError> {
    let mut out = Vec::new();
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(out),
        Err(e) => return Err(RunError::io("list", dir)(e)),
    };
    for entry in entries {
        let entry = entry.map_err(RunError::io("list", dir))?;
        let name = entry.file_name();
        if let Some(s) = Shard::from_file_name(&name.to_string_lossy(), prefix, suffix) {
            out.push((s, entry.path()));
        }
    }
    out.sort();
    Ok(out)
}

/// The shard record files in `dir`.
pub fn points_files(dir: &Path) -> Result<Vec<(Shard, PathBuf)>, RunError> {
    files(dir, "points.", ".jsonl")
}

/// The shard run files in `dir`.
pub fn run_files(dir: &Path) -> Result<Vec<(Shard, PathBuf)>, RunError> {
    files(dir, "run.", ".json")
}

/// What folding the shard files found.
#[derive(Clone, Debug, Default)]
pub struct Folded {
    /// Shard files read (and deleted).
    pub files: usize,
    /// Records taken from them (before deduplication against `points.jsonl`).
    pub records: usize,
    /// Records of another solver build in them, dropped.
    pub stale: usize,
    /// `ok` records in them that fail [`record::recheck`], dropped (their points run again).
    pub rejected: Rejected,
    /// Damaged lines in them moved aside (`quarantine`).
    pub quarantined: Quarantined,
}

/// Fold every shard record file of `dir` into `records` and, if there was any, rewrite
/// `points_path` atomically from `records` (grid order) and delete the shard files. Only call
/// it holding the directory's lock exclusively (no shard is running).
pub fn fold(
    plan: &Plan,
    keys: &[String],
    dir: &Path,
    points_path: &Path,
    records: &mut HashMap<String, Kept>,
    checking: bool,
    quarantine: bool,
) -> Result<Folded, RunError> {
    let shard_files = points_files(dir)?;
    let mut out = Folded::default();
    if shard_files.is_empty() {
        return Ok(out);
    }
    let wanted: HashSet<&str> = keys.iter().map(String::as_str).collect();
    for (_, path) in &shard_files {
        let q = quarantine.then_some(&mut out.quarantined);
        let (read, stale, rejected) = read_into(plan, &wanted, path, records, checking, q)?;
        out.files += 1;
        out.records += read;
        out.stale += stale;
        out.rejected.add(rejected);
    }
    write_records(points_path, records)?;
    for (_, path) in &shard_files {
        remove_if_exists(path)?;
    }
    Ok(out)
}

/// Write the records held in `records` to `path` atomically, one line each, in grid order
/// (then key order), streamed: each record is read back from where its line is
/// ([`Kept::line`]; `path` itself may be one of those files, it is replaced only at the end)
/// and serialised again, one at a time, into an [`AtomicFile`] (so a whole run's start removes
/// the temporary a kill left), which then replaces `path`. Each record's `line` then points into
/// the new file. A 10^6-point study's records are ~2 GB of JSON, never held in memory.
pub fn write_records(path: &Path, records: &mut HashMap<String, Kept>) -> Result<(), RunError> {
    use std::io::Write;
    let mut kept: Vec<(&String, &mut Kept)> = records.iter_mut().collect();
    kept.sort_by(|a, b| (a.1.index, a.0).cmp(&(b.1.index, b.0)));
    let mut out = AtomicFile::create(path)?;
    let mut sources = Sources::default();
    let new_file: std::sync::Arc<Path> = std::sync::Arc::from(path);
    let mut moved: Vec<LineAt> = Vec::with_capacity(kept.len());
    {
        let mut w = std::io::BufWriter::with_capacity(1 << 20, out.file());
        let mut offset = 0u64;
        let mut line = Vec::new();
        for (_, held) in &kept {
            let rec = sources.read(held)?;
            line.clear();
            line.extend_from_slice(
                record::line(&rec)
                    .map_err(|source| RunError::Serialise {
                        what: "a point record",
                        source,
                    })?
                    .as_bytes(),
            );
            w.write_all(&line).map_err(RunError::io("write", path))?;
            moved.push(LineAt {
                file: std::sync::Arc::clone(&new_file),
                offset,
                len: line.len() as u64,
            });
            offset += line.len() as u64;
        }
        w.flush().map_err(RunError::io("write", path))?;
    }
    out.commit()?;
    for ((_, held), at) in kept.into_iter().zip(moved) {
        held.line = at;
    }
    Ok(())
}

/// The files records are read back from, each opened once.
#[derive(Default)]
struct Sources {
    open: HashMap<std::sync::Arc<Path>, std::fs::File>,
}

impl Sources {
    /// The whole record `held` stands for, read back from its line.
    fn read(&mut self, held: &Kept) -> Result<record::PointRecord, RunError> {
        let at = &held.line;
        let file = match self.open.entry(std::sync::Arc::clone(&at.file)) {
            std::collections::hash_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::hash_map::Entry::Vacant(e) => {
                let f = std::fs::File::open(&at.file).map_err(RunError::io("read", &*at.file))?;
                e.insert(f)
            }
        };
        record::read_line_at(file, at)
    }
}

/// The points without a record, by the shard that launches them.
#[derive(Clone, Debug)]
pub struct Missing {
    /// Grid points without a record.
    pub points: usize,
    /// Grid points.
    pub of: usize,
    /// The shard count they are grouped by, if one is known.
    pub count: Option<usize>,
    /// Per shard (or all under index 0 when no count is known): the missing grid indices and
    /// what the shard's `run.K-of-N.json` says.
    pub by_shard: BTreeMap<usize, (Vec<usize>, String)>,
}

/// The shard count to group the missing points by: `given` (`sweep merge --shards N`), else
/// the one count every `run.K-of-N.json` in `dir` has, if they agree.
pub fn known_count(dir: &Path, given: Option<usize>) -> Result<Option<usize>, RunError> {
    if given.is_some() {
        return Ok(given);
    }
    let counts: HashSet<usize> = run_files(dir)?.iter().map(|(s, _)| s.count).collect();
    Ok(if counts.len() == 1 {
        counts.into_iter().next()
    } else {
        None
    })
}

/// What `run.K-of-N.json` in `dir` says of shard `s`.
fn shard_state(dir: &Path, s: Shard) -> String {
    let path = dir.join(s.run_file());
    let Ok(text) = std::fs::read_to_string(&path) else {
        return format!("no {}: never started", s.run_file());
    };
    let Ok(meta) = serde_json::from_str::<Json>(&text) else {
        return format!("{} unreadable", s.run_file());
    };
    let started = meta["started"].as_str().unwrap_or("?").to_string();
    match meta["finished"].as_str() {
        None => format!(
            "started {started} (pid {} on {}), never finished: killed, out of time or lost with its node",
            meta["pid"], meta["host"].as_str().unwrap_or("?")
        ),
        Some(f) => format!("ran {started} to {f}, yet its records are not here"),
    }
}

/// The points of `plan` without a record in `records`, grouped by the shard of `count` that
/// launches each (the shard of the first index with its key).
pub fn missing(
    dir: &Path,
    keys: &[String],
    records: &HashMap<String, Kept>,
    count: Option<usize>,
) -> Missing {
    let first = first_of_key(keys);
    let mut by_shard: BTreeMap<usize, (Vec<usize>, String)> = BTreeMap::new();
    let mut points = 0;
    for (i, k) in keys.iter().enumerate() {
        if !records.contains_key(k) {
            points += 1;
            let s = count.map_or(0, |n| first[i] % n);
            by_shard.entry(s).or_default().0.push(i);
        }
    }
    if let Some(n) = count {
        for (k, (_, state)) in by_shard.iter_mut() {
            *state = shard_state(
                dir,
                Shard {
                    index: *k,
                    count: n,
                },
            );
        }
    }
    Missing {
        points,
        of: keys.len(),
        count,
        by_shard,
    }
}

impl Missing {
    /// The report `sweep merge` prints: one line per shard with missing points.
    pub fn text(&self, study: &Path) -> String {
        let list = |v: &[usize]| {
            let mut s: Vec<String> = v.iter().take(8).map(usize::to_string).collect();
            if v.len() > 8 {
                s.push(format!("... ({} more)", v.len() - 8));
            }
            s.join(", ")
        };
        let mut t = format!("{} of {} points have no record:\n", self.points, self.of);
        match self.count {
            Some(n) => {
                for (k, (idx, state)) in &self.by_shard {
                    t.push_str(&format!(
                        "  shard {k}/{n}: {} missing ({state}): indices {}\n",
                        idx.len(),
                        list(idx)
                    ));
                }
                let shards: Vec<String> = self.by_shard.keys().map(usize::to_string).collect();
                t.push_str(&format!(
                    "rerun those shards (sweep run {} --shard K/{n}; SLURM: sbatch --array={} with the same template), or launch the rest here with a plain `sweep run`",
                    study.display(),
                    shards.join(",")
                ));
            }
            None => {
                for (idx, _) in self.by_shard.values() {
                    t.push_str(&format!("  indices {}\n", list(idx)));
                }
                t.push_str("(no shard count known: give --shards N to group them by shard); launch them with `sweep run --shard K/N` or a plain `sweep run`");
            }
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shard_parsing_names_the_rule() {
        assert_eq!("1/4".parse::<Shard>(), Ok(Shard { index: 1, count: 4 }));
        assert_eq!("0/1".parse::<Shard>().unwrap().to_string(), "0/1");
        let e = "4/4".parse::<Shard>().unwrap_err();
        assert!(
            e.contains("below the shard count N = 4") && e.contains("0 to 3"),
            "{e}"
        );
        let e = "1/0".parse::<Shard>().unwrap_err();
        assert!(e.contains("at least 1, not 0"), "{e}");
        for bad in ["", "3", "a/b", "1/2/3", "-1/4", "1.5/4", "1/"] {
            let e = bad.parse::<Shard>().unwrap_err();
            assert!(e.contains("expected K/N"), "{bad}: {e}");
        }
    }

    #[test]
    fn every_index_is_in_exactly_one_shard() {
        for n in [1, 2, 3, 7, 64] {
            for i in 0..500 {
                let owners = (0..n)
                    .filter(|&k| Shard::new(k, n).unwrap().contains(i))
                    .count();
                assert_eq!(owners, 1, "index {i}, N = {n}");
            }
        }
    }

    #[test]
    fn file_names_round_trip() {
        let s = Shard::new(3, 12).unwrap();
        assert_eq!(s.points_file(), "points.3-of-12.jsonl");
        assert_eq!(
            Shard::from_file_name(&s.points_file(), "points.", ".jsonl"),
            Some(s)
        );
        assert_eq!(
            Shard::from_file_name(&s.run_file(), "run.", ".json"),
            Some(s)
        );
        for other in [
            "points.jsonl",
            "points.4-of-4.jsonl",
            "points.a-of-4.jsonl",
            "points.1-of-4.jsonl.tmp",
            "points.+1-of-4.jsonl",
        ] {
            assert_eq!(
                Shard::from_file_name(other, "points.", ".jsonl"),
                None,
                "{other}"
            );
        }
    }

    fn env(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn the_shard_comes_from_the_flag_then_the_index_variables_then_slurm() {
        let s = |k, n| Shard::new(k, n).unwrap();
        let slurm = [
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(select(None, None, env(&[])).unwrap(), None);
        assert_eq!(select(None, None, env(&slurm)).unwrap().unwrap().0, s(2, 4));
        assert_eq!(
            select(Some(s(1, 3)), None, env(&slurm)).unwrap().unwrap().0,
            s(1, 3)
        );
        // --shards N: the index variable as it is (Kubernetes first).
        let k8s = [("JOB_COMPLETION_INDEX", "3"), ("SLURM_ARRAY_TASK_ID", "1")];
        assert_eq!(
            select(None, Some(5), env(&k8s)).unwrap().unwrap().0,
            s(3, 5)
        );
        assert_eq!(
            select(None, Some(10), env(&slurm)).unwrap().unwrap().0,
            s(7, 10)
        );
        let e = select(None, Some(3), env(&k8s)).unwrap_err();
        assert!(
            e.contains("JOB_COMPLETION_INDEX = 3") && e.contains("below"),
            "{e}"
        );
        let e = select(None, Some(3), env(&[])).unwrap_err();
        assert!(
            e.contains("none is set") && e.contains("--shard K/3"),
            "{e}"
        );
        let e = select(None, None, env(&[("SLURM_ARRAY_TASK_ID", "x")])).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_ID = `x`"), "{e}");
        let e = select(None, None, env(&[("SLURM_ARRAY_TASK_ID", "2")])).unwrap_err();
        assert!(e.contains("SLURM_ARRAY_TASK_COUNT is not"), "{e}");
        // A list or stepped array has no contiguous K.
        let stepped = [
            ("SLURM_ARRAY_TASK_ID", "9"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ];
        let e = select(None, None, env(&stepped)).unwrap_err();
        assert!(e.contains("not contiguous"), "{e}");
        let mut with_step = slurm.to_vec();
        with_step.push(("SLURM_ARRAY_TASK_STEP", "2"));
        assert!(select(None, None, env(&with_step))
            .unwrap_err()
            .contains("SLURM_ARRAY_TASK_STEP = 2"));
    }

    #[test]
    fn duplicates_launch_from_the_first_index() {
        let keys: Vec<String> = ["a", "b", "a", "c", "b"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(first_of_key(&keys), [0, 1, 0, 3, 1]);
    }
}
