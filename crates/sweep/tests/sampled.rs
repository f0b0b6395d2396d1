//! Sampled studies through the real `sweep` binary: determinism across thread
//! counts, extension (N then 2N resumes the first N), the statistics files against the
//! per-launch table they summarise, and bad input (exit 2, the key named).

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

use serde_json::Value as Json;
use tempfile::TempDir;

mod common;
use common::{stderr, write, BIN};

/// Two modes per beam (~3 ms a launch in release) and two uncertain quantities.
fn study(design: &str, samples: usize) -> String {
    format!(
        "[study]\nname = \"s\"\ndesign = \"{design}\"\nsamples = {samples}\nseed = 7\n\
         [base]\nn_v = 2\nn_g = 2\n\
         [[uncertain]]\nparam = \"p_max\"\ndistribution = \"normal\"\nsd = 3500.0\n\
         [[uncertain]]\nparam = \"theta_e\"\ndistribution = \"triangular\"\nlow = 0.45\nhigh = 0.55\n\
         [outputs]\ncolumns = [\"theta_deg\", \"theta_dot_deg\", \"t_r\", \"contact_pulled\"]\n\
         [limits]\ntheta_dot_deg = {{ abs_max = 28.0 }}\n"
    )
}

fn run(dir: &Path, study: &Path, out: &str, jobs: &str) -> Output {
    Command::new(BIN)
        .args(["run", study.to_str().unwrap(), "--out", out, "--jobs", jobs])
        .args(["--quiet"])
        .current_dir(dir)
        .output()
        .expect("the sweep binary runs")
}

fn read(dir: &Path, f: &str) -> Vec<u8> {
    fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{}: {e}", dir.join(f).display()))
}

/// `(header, rows)` of a CSV file, read with no options.
fn csv_file(dir: &Path, f: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let bytes = read(dir, f);
    let mut r = csv::Reader::from_reader(bytes.as_slice());
    let head = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (head, rows)
}

fn column(head: &[String], rows: &[Vec<String>], name: &str) -> Vec<String> {
    let i = head
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {head:?}"));
    rows.iter().map(|r| r[i].clone()).collect()
}

/// 1 and 2 threads write byte-identical tables, statistics and indices (Monte Carlo and
/// Saltelli): every file but points.jsonl and run.json, which hold wall times.
#[test]
fn one_and_two_threads_write_the_same_bytes() {
    let t = TempDir::new().unwrap();
    for (design, n) in [("monte_carlo", 24), ("saltelli", 8)] {
        let s = write(t.path(), &format!("{design}.toml"), &study(design, n));
        for jobs in ["1", "2"] {
            let o = run(t.path(), &s, &format!("{design}-{jobs}"), jobs);
            assert_eq!(
                o.status.code(),
                Some(0),
                "{design} --jobs {jobs}: {}",
                stderr(&o)
            );
        }
        let mut files = vec!["table.csv", "table.json", "stats.csv", "stats.json"];
        if design == "saltelli" {
            files.extend(["sensitivity.csv", "sensitivity.json"]);
        }
        let (one, two) = (
            t.path().join(format!("{design}-1")),
            t.path().join(format!("{design}-2")),
        );
        for f in files {
            assert!(
                read(&one, f) == read(&two, f),
                "{design}: {f} differs between 1 and 2 threads"
            );
        }
    }
}

/// Raising `samples` from N to 2N on a finished Monte Carlo study, rerun into the same
/// directory without --force, launches only the N new samples; the first N rows are unchanged.
#[test]
fn doubling_the_samples_resumes_the_first_n() {
    let t = TempDir::new().unwrap();
    let s = write(t.path(), "s.toml", &study("monte_carlo", 10));
    let o = run(t.path(), &s, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    let (head, first) = csv_file(&out, "table.csv");
    write(t.path(), "s.toml", &study("monte_carlo", 20));
    let o = run(t.path(), &s, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run_json: Json = serde_json::from_slice(&read(&out, "run.json")).unwrap();
    assert_eq!(
        (
            run_json["resumed"].as_u64(),
            run_json["launches"]["computed"].as_u64()
        ),
        (Some(10), Some(10)),
        "{run_json}"
    );
    let (head2, second) = csv_file(&out, "table.csv");
    assert_eq!(head, head2);
    assert_eq!(second.len(), 20);
    assert_eq!(first[..], second[..10]);
}

/// stats.csv summarises table.csv: n, mean, min and max of an output recomputed from the
/// per-launch rows (mean to 1e-12 relative: the order of the sums may differ), the exceedance
/// count recounted, and every launch ok here (nothing excluded).
#[test]
fn statistics_agree_with_the_table_they_summarise() {
    let t = TempDir::new().unwrap();
    let s = write(t.path(), "s.toml", &study("lhs", 40));
    let o = run(t.path(), &s, "out", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = t.path().join("out");
    let (th, trows) = csv_file(&out, "table.csv");
    let rate: Vec<f64> = column(&th, &trows, "theta_dot_deg")
        .iter()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(
        column(&th, &trows, "sample"),
        (0..40).map(|i| i.to_string()).collect::<Vec<_>>()
    );
    let (sh, srows) = csv_file(&out, "stats.csv");
    let row = srows
        .iter()
        .find(|r| r[column_index(&sh, "output")] == "theta_dot_deg")
        .unwrap();
    let get = |name: &str| row[column_index(&sh, name)].clone();
    let mean = rate.iter().sum::<f64>() / rate.len() as f64;
    let got_mean: f64 = get("mean").parse().unwrap();
    assert!(
        ((got_mean - mean) / mean).abs() < 1e-12,
        "mean {got_mean} vs {mean}"
    );
    assert_eq!(get("n"), "40");
    assert_eq!(get("failed"), "0");
    let min = rate.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(get("min").parse::<f64>().unwrap(), min);
    let beyond = rate.iter().filter(|x| x.abs() > 28.0).count();
    assert_eq!(get("exceed"), beyond.to_string());
    assert_eq!(get("limit"), "|theta_dot_deg| > 28");
    let p: f64 = get("p_exceed").parse().unwrap();
    assert_eq!(p, beyond as f64 / 40.0);
    let (lo, hi): (f64, f64) = (
        get("p_exceed_lo").parse().unwrap(),
        get("p_exceed_hi").parse().unwrap(),
    );
    assert!(
        lo <= p && p <= hi && (0.0..=1.0).contains(&lo) && hi <= 1.0,
        "{lo} {p} {hi}"
    );
    // stats.json: an object per output, keyed by its name.
    let j: Json = serde_json::from_slice(&read(&out, "stats.json")).unwrap();
    assert_eq!(j["theta_dot_deg"]["n"], 40);
    assert_eq!(j["theta_dot_deg"]["mean"].as_f64(), Some(got_mean));
    assert!(j["theta_dot_deg"]["percentiles"]["50"]["value"].is_number());
    assert!(
        j.get("contact_pulled").is_none(),
        "a flag has no statistics"
    );
    assert_eq!(j["metadata"]["design"], "lhs");
}

fn column_index(head: &[String], name: &str) -> usize {
    head.iter().position(|h| h == name).unwrap()
}

/// Bad sampled-design input exits 2 and names the key.
#[test]
fn bad_designs_exit_2_naming_the_key() {
    let t = TempDir::new().unwrap();
    for (edit, key) in [
        (
            (
                "distribution = \"triangular\"",
                "distribution = \"triangle\"",
            ),
            "uncertain[1].distribution",
        ),
        (("sd = 3500.0", "sd = 0.0"), "uncertain[0].sd"),
        (("samples = 4", "samples = 0"), "study.samples"),
        (
            ("abs_max = 28.0", "abs_max = -1.0"),
            "limits.theta_dot_deg.abs_max",
        ),
    ] {
        let text = study("monte_carlo", 4).replace(edit.0, edit.1);
        assert_ne!(text, study("monte_carlo", 4), "{edit:?} edits the study");
        let s = write(t.path(), "bad.toml", &text);
        let o = run(t.path(), &s, "out", "1");
        assert_eq!(o.status.code(), Some(2), "{key}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(&format!("`{key}`")),
            "{key}: {}",
            stderr(&o)
        );
        assert!(!t.path().join("out").exists(), "nothing ran");
    }
}

/// `--plot` on a Saltelli study draws, per numeric output, the histogram (limit marked, its
/// exceedance in the note), the scatter panels and the index bars; a flag gets none.
#[test]
fn plot_draws_histograms_scatters_and_index_bars() {
    let t = TempDir::new().unwrap();
    let s = write(t.path(), "s.toml", &study("saltelli", 8));
    let o = Command::new(BIN)
        .args([
            "run",
            s.to_str().unwrap(),
            "--out",
            "out",
            "--quiet",
            "--plot",
        ])
        .current_dir(t.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let fig = t.path().join("out/figures");
    for kind in ["hist", "scatter", "sobol"] {
        for out in ["theta_deg", "theta_dot_deg", "t_r"] {
            for ext in ["svg", "png"] {
                let f = fig.join(format!("{kind}_{out}.{ext}"));
                assert!(f.is_file(), "{} missing", f.display());
            }
        }
    }
    assert!(!fig.join("hist_contact_pulled.svg").exists());
    let svg = String::from_utf8(read(&fig, "hist_theta_dot_deg.svg")).unwrap();
    // The limit's event in the note, read as a quantity (symbol and unit), not a column name.
    assert!(
        (svg.contains("P(|θ′(t") && (svg.contains("&gt; 28 deg/s") || svg.contains("> 28 deg/s")))
            && !svg.contains("theta_dot_deg|"),
        "the limit's event in the note"
    );
    let bars = String::from_utf8(read(&fig, "sobol_theta_dot_deg.svg")).unwrap();
    assert!(bars.contains("ST (total)") && bars.contains("of 8 base samples used"));
}

/// A sampled study shards as a grid does: three shards and a merge write the
/// same tables and statistics, byte for byte, as one run.
#[test]
fn a_sharded_sampled_study_merges_to_the_single_run() {
    let t = TempDir::new().unwrap();
    let s = write(t.path(), "s.toml", &study("saltelli", 4));
    let o = run(t.path(), &s, "one", "2");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let sweep = |args: &[&str]| {
        Command::new(BIN)
            .args(args)
            .current_dir(t.path())
            .output()
            .unwrap()
    };
    let study_path = s.to_str().unwrap();
    for k in 0..3 {
        let shard = format!("{k}/3");
        let o = sweep(&[
            "run", study_path, "--out", "many", "--shard", &shard, "--quiet",
        ]);
        assert_eq!(o.status.code(), Some(0), "shard {shard}: {}", stderr(&o));
    }
    let o = sweep(&["merge", study_path, "--out", "many", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "merge: {}", stderr(&o));
    let (one, many) = (t.path().join("one"), t.path().join("many"));
    for f in [
        "table.csv",
        "table.json",
        "stats.csv",
        "stats.json",
        "sensitivity.csv",
        "sensitivity.json",
    ] {
        assert!(
            read(&one, f) == read(&many, f),
            "{f} differs between one run and 3 shards + merge"
        );
    }
}

/// `sweep check` says the design and each quantity's distribution; `--list` each point's
/// sampled values (and its role in Saltelli's scheme).
#[test]
fn check_describes_the_design_and_lists_the_samples() {
    let t = TempDir::new().unwrap();
    let s = write(t.path(), "s.toml", &study("saltelli", 2));
    let o = Command::new(BIN)
        .args(["check", s.to_str().unwrap(), "--list"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for part in [
        "8 = 2 base samples x (k + 2 = 4) (saltelli)",
        "design     saltelli, 2 samples, seed 7",
        "uncertain  p_max: normal(mean = 70000, sd = 3500)",
        "uncertain  theta_e: triangular(low = 0.45, mode = 0.5, high = 0.55)",
        "limit      P(|theta_dot_deg| > 28)",
        "     0  sample 0 (A): p_max = ",
        "     1  sample 1 (AB1): p_max = ",
        "     3  sample 3 (B): p_max = ",
    ] {
        assert!(out.contains(part), "missing `{part}` in:\n{out}");
    }
}

/// With a motor curve the ramp's `p_max` and `t_b` are unused: sampling them is refused
/// (exit 2, the key named); `thrust_scale`, the factor on the curve, is what to sample.
#[test]
fn a_motor_curve_takes_thrust_scale_not_the_ramp() {
    let t = TempDir::new().unwrap();
    let motor = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../motors/progressive.eng");
    fs::copy(&motor, t.path().join("m.eng")).unwrap();
    let text = |param: &str| {
        format!(
            "[study]\ndesign = \"monte_carlo\"\nsamples = 3\n[base]\nn_v = 2\nn_g = 2\nthrust_curve = \"m.eng\"\n[[uncertain]]\nparam = \"{param}\"\ndistribution = \"normal\"\nmean = 1.0\nsd = 0.02\n"
        )
    };
    let bad = write(t.path(), "bad.toml", &text("p_max"));
    let o = run(t.path(), &bad, "bad", "1");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("`uncertain[0].param`") && stderr(&o).contains("thrust_scale"),
        "{}",
        stderr(&o)
    );
    let good = write(t.path(), "good.toml", &text("thrust_scale"));
    let o = run(t.path(), &good, "good", "1");
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (head, rows) = csv_file(&t.path().join("good"), "table.csv");
    let scales = column(&head, &rows, "thrust_scale");
    assert_eq!(scales.len(), 3);
    assert!(
        scales
            .iter()
            .all(|s| (s.parse::<f64>().unwrap() - 1.0).abs() < 0.2),
        "{scales:?}"
    );
}
