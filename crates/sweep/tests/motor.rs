//! Motor files through the real `sweep` binary: a launch file naming a `.eng`
//! curve, a categorical set of motors in a study, resume keys that follow the file's curve,
//! and bad files refused with exit 2 naming the file and the line.

use std::fs;

use serde_json::Value as Json;
use tempfile::TempDir;

mod common;
use common::{sweep, write};

/// Two modes per beam: ~3 ms a launch in release.
const SMALL: &str = "n_v = 2\nn_g = 2\n";

/// A synthetic motor: 60 kN from 0.05 s to 1.5 s (Table 1's weight component is 7.5 kN).
const ENG: &str = "; test motor\nT1 100 500 0 20.0 30.0 test\n0.05 60000\n1.5 60000\n1.6 0\n";

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

#[test]
fn a_launch_file_names_a_motor_file() {
    let dir = TempDir::new().unwrap();
    write(dir.path(), "cfg/motors/t1.eng", ENG);
    write(
        dir.path(),
        "cfg/launch.toml",
        &format!("{SMALL}thrust_curve = \"motors/t1.eng\"\n"),
    );
    let o = sweep(
        dir.path(),
        &["launch", "cfg/launch.toml", "--out", "out/h.csv"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("motors/t1.eng (T1 by test)"), "{out}");
    assert!(out.contains("propellant burnt on the rail"), "{out}");
    let j: Json =
        serde_json::from_str(&fs::read_to_string(dir.path().join("out/h.json")).unwrap()).unwrap();
    let m = &j["motor"];
    assert_eq!(m["file"], "motors/t1.eng");
    assert_eq!(m["header"]["propellant_kg"], 20.0);
    // Impulse: 0.5 * 0.05 * 6e4 + 1.45 * 6e4 + 0.5 * 0.1 * 6e4 = 1500 + 87000 + 3000 N s.
    assert_eq!(m["total_impulse_n_s"], 91500.0);
    // Burnt on the rail: 20 kg times the impulse fraction by t_R (t_R > 0.05 s, < 1.5 s):
    // (1500 + 6e4 (t_R - 0.05)) / 91500.
    let t_r = j["summary"]["t_r"].as_f64().unwrap();
    let burnt = m["propellant_burnt_on_rail_kg"].as_f64().unwrap();
    let expected = 20.0 * (1500.0 + 6e4 * (t_r - 0.05)) / 91500.0;
    assert!((burnt - expected).abs() < 1e-9, "{burnt} vs {expected}");
    assert_eq!(
        j["params"]["thrust_curve"]["points"][0],
        serde_json::json!([0.0, 0.0])
    );
    assert!(dir.path().join("out/h.csv").exists());
    // takeoff.json beside the history: RocketPy's 14 numbers from t_R; the heading default
    // (north) puts the ENU east component of position and velocity at 0 (module takeoff).
    let t: Json =
        serde_json::from_str(&fs::read_to_string(dir.path().join("out/takeoff.json")).unwrap())
            .unwrap();
    let sol = t["rocketpy"]["initial_solution"].as_array().unwrap();
    assert_eq!(sol.len(), 14);
    assert_eq!(sol[0].as_f64(), Some(t_r));
    assert_eq!((sol[1].as_f64(), sol[4].as_f64()), (Some(0.0), Some(0.0)));
    assert_eq!(
        t["attitude"]["theta_r_rad"],
        j["summary"]["at_t_r"]["theta_r"]
    );
    assert_eq!(sol[11], j["summary"]["at_t_r"]["theta_r_dot"]);
}

#[test]
fn a_study_compares_motors_and_resumes_by_curve() {
    let dir = TempDir::new().unwrap();
    write(dir.path(), "m/a.eng", ENG);
    write(
        dir.path(),
        "m/b.csv",
        "time_s,thrust_n\n0,0\n0.02,80000\n2.0,80000\n",
    );
    let study = write(
        dir.path(),
        "s/study.toml",
        &format!("[base]\n{SMALL}\n[[axis]]\nname = \"motor\"\nsets = [\n  {{ label = \"a\", thrust_curve = \"../m/a.eng\" }},\n  {{ label = \"b\", thrust_curve = \"../m/b.csv\", thrust_scale = 0.9 }},\n  {{ label = \"ramp\" }},\n]\n"),
    );
    let run = || {
        sweep(
            dir.path(),
            &["run", study.to_str().unwrap(), "--out", "res", "--quiet"],
        )
    };
    let o = run();
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let table = fs::read_to_string(dir.path().join("res/table.csv")).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines.len(), 4, "{table}");
    assert!(
        lines[1].starts_with("0,a,")
            && lines[2].starts_with("1,b,")
            && lines[3].starts_with("2,ramp,"),
        "{table}"
    );
    let points = || {
        fs::read_to_string(dir.path().join("res/points.jsonl"))
            .unwrap()
            .lines()
            .count()
    };
    assert_eq!(points(), 3);
    // Unchanged: everything resumed. A changed curve in a.eng is a changed study: refused
    // (exit 2) until --force starts over.
    assert_eq!(run().status.code(), Some(0));
    assert_eq!(points(), 3);
    write(
        dir.path(),
        "m/a.eng",
        &ENG.replace("1.5 60000", "1.5 61000"),
    );
    let o = run();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("the study changed"),
        "{}",
        text(&o.stderr)
    );
    let o = sweep(
        dir.path(),
        &[
            "run",
            study.to_str().unwrap(),
            "--out",
            "res",
            "--quiet",
            "--force",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(points(), 3);
    // The records name the new curve by its hash; curves.json holds its points, once.
    let records = fs::read_to_string(dir.path().join("res/points.jsonl")).unwrap();
    let curves = fs::read_to_string(dir.path().join("res/curves.json")).unwrap();
    assert!(curves.contains("[1.5,61000.0]"), "{curves}");
    assert!(!records.contains("61000"), "{records}");
    let c: Json = serde_json::from_str(&curves).unwrap();
    for line in records.lines() {
        let r: Json = serde_json::from_str(line).unwrap();
        match r["params"]["thrust_curve"].as_str() {
            Some(h) => assert!(c["curves"][h]["points"].is_array(), "{h} in curves.json"),
            None => assert_eq!(r["axes"]["motor"], "ramp"),
        }
    }
}

/// The two shipped synthetic motors: the same impulse (113130 N s) and point count (9), so
/// the cell of before, `9 points, 113130 N s`, was the same for both.
const PROGRESSIVE: &str = include_str!("../../../motors/progressive.eng");
const REGRESSIVE: &str = include_str!("../../../motors/regressive.eng");

/// A motor study of four points: the two shipped motors, the ramp, and `extra` sets.
fn motor_study(dir: &std::path::Path, extra: &str) -> std::path::PathBuf {
    write(dir, "m/progressive.eng", PROGRESSIVE);
    write(dir, "m/regressive.eng", REGRESSIVE);
    write(
        dir,
        "s/motors.toml",
        &format!("[base]\n{SMALL}\n[[axis]]\nname = \"motor\"\nsets = [\n  {{ label = \"p\", thrust_curve = \"../m/progressive.eng\" }},\n  {{ label = \"r\", thrust_curve = \"../m/regressive.eng\" }},\n  {{ label = \"ramp\" }},\n{extra}]\n"),
    )
}

fn run_ok(dir: &std::path::Path, args: &[&str]) -> String {
    let o = sweep(dir, args);
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", text(&o.stderr));
    text(&o.stderr)
}

/// Each motor is named in the tables by its file and its curve's hash, the ramp's `t_b` and
/// `p_max` empty on its rows (a curve replaces the ramp) and the ramp row's kept: the column
/// set is the study's.
#[test]
fn the_tables_name_each_motor_by_file_and_hash() {
    let dir = TempDir::new().unwrap();
    let study = motor_study(dir.path(), "");
    run_ok(
        dir.path(),
        &["run", study.to_str().unwrap(), "--out", "res", "--quiet"],
    );
    let mut rows = csv_rows(&dir.path().join("res/table.csv"));
    let header = rows.remove(0);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (curve, p_max, t_b) = (col("thrust_curve"), col("p_max"), col("t_b"));
    let curves: Json =
        serde_json::from_str(&fs::read_to_string(dir.path().join("res/curves.json")).unwrap())
            .unwrap();
    let hashes: Vec<&String> = curves["curves"].as_object().unwrap().keys().collect();
    assert_eq!(hashes.len(), 2, "{curves}");
    for (row, file, hash) in [
        (&rows[0], "../m/progressive.eng", hashes[0]),
        (&rows[1], "../m/regressive.eng", hashes[1]),
    ] {
        // `sha256:` and the first 16 hex digits of the curve's reference in curves.json.
        assert_eq!(row[curve], format!("{file} ({})", &hash[..23]));
        assert_eq!((row[p_max].as_str(), row[t_b].as_str()), ("", ""));
        assert_eq!(curves["curves"][hash]["file"], file);
    }
    assert_ne!(rows[0][curve], rows[1][curve]);
    assert_eq!(
        (
            rows[2][curve].as_str(),
            rows[2][p_max].as_str(),
            rows[2][t_b].as_str()
        ),
        ("", "70000.0", "0.1")
    );
    let j: Json =
        serde_json::from_str(&fs::read_to_string(dir.path().join("res/table.json")).unwrap())
            .unwrap();
    assert_eq!(j["rows"][0]["thrust_curve"], rows[0][curve].as_str());
    assert!(j["rows"][0]["p_max"].is_null());
}

fn csv_rows(path: &std::path::Path) -> Vec<Vec<String>> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// A record's size does not grow with the curve: a 3,001-point static-fire curve gives a
/// record of about the size of a ramp record of the same study.
///
/// The bound: both records are `ok` with the same keys, the same-length labels, keys and
/// checksums; they differ in their numbers and in the curve's field. Every number is written
/// in its shortest round-trip form, 1 to 24 characters (`-1.2345678901234567e-308`), so each
/// of the N numbers of a record may differ by at most 23 characters; the curve's field
/// `,"thrust_curve":"sha256:<64 hex>"` is 89 characters the ramp's parameters lack. So
/// `len(curve record) <= len(ramp record) + 89 + 23 N` (~1.5 KB here), where a record that
/// carried the points would add at least 3,001 x 10 characters (`[0.001,6e4],` is 12).
#[test]
fn a_record_does_not_grow_with_the_curve() {
    let dir = TempDir::new().unwrap();
    // 1 kHz over 3 s: 60 kN with a ripple, then burnout.
    let mut csv = String::from("time_s,thrust_n\n");
    for i in 0..=3000 {
        let thrust = if i == 3000 {
            0.0
        } else {
            60000.0 + f64::from(i % 7) * 100.0
        };
        csv.push_str(&format!("{},{thrust}\n", f64::from(i) / 1000.0));
    }
    write(dir.path(), "m/static_fire.csv", &csv);
    let study = write(
        dir.path(),
        "s.toml",
        &format!("[base]\n{SMALL}\n[[axis]]\nname = \"m\"\nsets = [\n  {{ label = \"c\", thrust_curve = \"m/static_fire.csv\" }},\n  {{ label = \"r\", p_max = 60000.0 }},\n]\n"),
    );
    run_ok(
        dir.path(),
        &["run", study.to_str().unwrap(), "--out", "res", "--quiet"],
    );
    let records = fs::read_to_string(dir.path().join("res/points.jsonl")).unwrap();
    let lines: Vec<&str> = records.lines().collect();
    assert_eq!(lines.len(), 2);
    let by_label = |l: &str| {
        *lines
            .iter()
            .find(|r| r.contains(&format!("\"m\":\"{l}\"")))
            .unwrap()
    };
    let (curve, ramp) = (by_label("c"), by_label("r"));
    let rec: Json = serde_json::from_str(curve).unwrap();
    assert_eq!(rec["status"], "ok", "{curve}");
    assert!(rec["params"]["thrust_curve"]
        .as_str()
        .unwrap()
        .starts_with("sha256:"));
    fn numbers(v: &Json) -> usize {
        match v {
            Json::Number(_) => 1,
            Json::Array(a) => a.iter().map(numbers).sum(),
            Json::Object(o) => o.values().map(numbers).sum(),
            _ => 0,
        }
    }
    let n = numbers(&rec);
    let bound = ramp.len() + 89 + 23 * n;
    assert!(
        curve.len() <= bound,
        "{} bytes against the ramp record's {} (bound {bound}, {n} numbers)",
        curve.len(),
        ramp.len()
    );
    // The points are in curves.json, once.
    let curves = fs::read_to_string(dir.path().join("res/curves.json")).unwrap();
    assert!(curves.len() > 3001 * 10, "{} bytes", curves.len());
    assert_eq!(curves.matches("[2.999,").count(), 1);
}

/// A motor study gives the same bytes whole, resumed after a partial run, on two threads,
/// and sharded then merged: tables and curves.json.
#[test]
fn resume_and_merge_of_a_motor_study_are_byte_identical() {
    let dir = TempDir::new().unwrap();
    let extra = "  { label = \"rs\", thrust_curve = \"../m/regressive.eng\", rail_stop = true },\n";
    let study = motor_study(dir.path(), extra);
    let st = study.to_str().unwrap();
    run_ok(
        dir.path(),
        &["run", st, "--out", "whole", "--quiet", "--jobs", "1"],
    );
    let files = ["table.csv", "table.json", "curves.json"];
    let read = |d: &str, f: &str| fs::read(dir.path().join(d).join(f)).unwrap();
    // Resumed: the first record kept, the rest launched again, on two threads.
    run_ok(
        dir.path(),
        &["run", st, "--out", "resumed", "--quiet", "--jobs", "2"],
    );
    let points = dir.path().join("resumed/points.jsonl");
    let first = fs::read_to_string(&points)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    fs::write(&points, format!("{first}\n")).unwrap();
    for f in ["table.csv", "table.json", "curves.json"] {
        fs::remove_file(dir.path().join("resumed").join(f)).unwrap();
    }
    let e = run_ok(dir.path(), &["run", st, "--out", "resumed", "--jobs", "2"]);
    assert!(e.contains("1 already done, 3 to run"), "{e}");
    // Sharded: two shards, then the merge.
    for k in ["0/2", "1/2"] {
        run_ok(
            dir.path(),
            &["run", st, "--out", "sharded", "--quiet", "--shard", k],
        );
    }
    run_ok(dir.path(), &["merge", st, "--out", "sharded", "--quiet"]);
    for d in ["resumed", "sharded"] {
        for f in files {
            assert!(
                read("whole", f) == read(d, f),
                "{d}/{f} differs from whole/{f}"
            );
        }
    }
}

/// A record whose curve hash the study does not resolve (edited, its checksum removed so
/// that it reads as an earlier build's) is refused: dropped, said so, its point run again,
/// the tables those of an untouched run.
#[test]
fn a_tampered_curve_hash_is_refused() {
    let dir = TempDir::new().unwrap();
    let study = motor_study(dir.path(), "");
    let st = study.to_str().unwrap();
    run_ok(dir.path(), &["run", st, "--out", "res", "--quiet"]);
    let table = fs::read(dir.path().join("res/table.csv")).unwrap();
    let points = dir.path().join("res/points.jsonl");
    let records = fs::read_to_string(&points).unwrap();
    let mut edited = String::new();
    let mut tampered = 0;
    for line in records.lines() {
        let mut r: Json = serde_json::from_str(line).unwrap();
        if let Some(h) = r["params"]["thrust_curve"].as_str().map(String::from) {
            if tampered == 0 {
                // Another curve's hash: the last hex digit changed.
                let last = if h.ends_with('0') { "1" } else { "0" };
                let forged = format!("{}{last}", &h[..h.len() - 1]);
                let params = r["params"].to_string().replace(&h, &forged);
                r["params"] = serde_json::from_str(&params).unwrap();
                r.as_object_mut().unwrap().remove("sum");
                tampered += 1;
            }
        }
        edited.push_str(&format!("{r}\n"));
    }
    assert_eq!(tampered, 1);
    fs::write(&points, edited).unwrap();
    let e = run_ok(dir.path(), &["run", st, "--out", "res"]);
    assert!(
        e.contains("1 record(s) read back") && e.contains("is not a curve of this study"),
        "{e}"
    );
    assert!(e.contains("2 already done, 1 to run"), "{e}");
    assert!(fs::read(dir.path().join("res/table.csv")).unwrap() == table);
    let run: Json =
        serde_json::from_str(&fs::read_to_string(dir.path().join("res/run.json")).unwrap())
            .unwrap();
    assert_eq!(run["rejected_records"], 1, "{run}");
}

/// Exit 2, naming the TOML file, the key, the motor file and its line.
#[test]
fn bad_motor_files_exit_2_naming_file_and_line() {
    let cases: [(&str, &str, &str, &[&str]); 7] = [
        (
            "bad.eng",
            "M 1 1 0 1 2 x\n0.1 5000\n0.1 6000\n",
            "",
            &["bad.eng line 3", "times not increasing"],
        ),
        (
            "bad.eng",
            "M 1 1 0 1 2 x\n0.1 5000\n0.2 -6000\n",
            "",
            &["bad.eng line 3", "negative thrust"],
        ),
        (
            "bad.csv",
            "time_s,thrust_n\n0,0\n0.5,-1\n",
            "",
            &["bad.csv line 3", "negative thrust"],
        ),
        // Peak 7000 N on line 3, below m_v g sin(theta_e) = 7525 N.
        (
            "bad.eng",
            "M 1 1 0 1 2 x\n0.1 5000\n0.5 7000\n2 0\n",
            "",
            &["bad.eng line 3", "peak", "7525"],
        ),
        (
            "ok.eng",
            ENG,
            "p_max = 6e4\n",
            &["`p_max`", "set one or the other"],
        ),
        (
            "ok.eng",
            ENG,
            "t_b = 0.2\n",
            &["`t_b`", "set one or the other"],
        ),
        ("bad.txt", ENG, "", &["`.eng` (RASP) or `.csv`"]),
    ];
    for (file, body, extra, parts) in cases {
        let dir = TempDir::new().unwrap();
        write(dir.path(), file, body);
        write(
            dir.path(),
            "l.toml",
            &format!("{SMALL}{extra}thrust_curve = \"{file}\"\n"),
        );
        let o = sweep(dir.path(), &["launch", "l.toml", "--out", "h.csv"]);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file} {extra}: {e}");
        assert!(e.contains("l.toml"), "{e}");
        for part in parts {
            assert!(e.contains(part), "{file}: expected {part:?} in {e}");
        }
    }
    // In a study's categorical set, and a ramp axis beside a curve.
    let dir = TempDir::new().unwrap();
    write(
        dir.path(),
        "bad.eng",
        "M 1 1 0 1 2 x\n0.1 5000\n0.05 6000\n",
    );
    write(dir.path(), "ok.eng", ENG);
    write(dir.path(), "s.toml", "[[axis]]\nname = \"m\"\nsets = [{ label = \"a\" }, { label = \"b\", thrust_curve = \"bad.eng\" }]\n");
    let o = sweep(dir.path(), &["check", "s.toml"]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("axis[0].sets[1].thrust_curve") && e.contains("bad.eng line 3"),
        "{e}"
    );
    write(
        dir.path(),
        "s.toml",
        "[base]\nthrust_curve = \"ok.eng\"\n[[axis]]\nparam = \"p_max\"\nvalues = [6e4, 7e4]\n",
    );
    let o = sweep(dir.path(), &["check", "s.toml"]);
    let e = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("axis[0].param") && e.contains("thrust_scale"),
        "{e}"
    );
}

/// `sweep ARGS` in `cwd` under a 2 GB address-space limit (`ulimit -v`), killed after
/// `secs` seconds: `None` if it was still running then (it hung), else its exit code and
/// stderr. Before issue 23 a FIFO named `x.eng` hung `sweep check` forever and a `.eng`
/// symlinked to `/dev/zero` read until memory ran out.
fn bounded(cwd: &std::path::Path, args: &[&str], secs: u64) -> Option<(Option<i32>, String)> {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let mut child = Command::new("bash")
        .arg("-c")
        .arg("ulimit -v 2000000 && exec \"$0\" \"$@\"")
        .arg(common::BIN)
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let end = Instant::now() + Duration::from_secs(secs);
    while Instant::now() < end {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return Some((status.code(), err));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    None
}

/// Only regular files are read, within caps (issue 23, item 1): a FIFO named `.eng`, a `.eng`
/// that is a symlink to `/dev/zero`, a motor file above the byte cap (1 MiB) or with
/// more than 10,000 points, and a study file that is a FIFO or `/dev/zero`: each refused with
/// exit 2 naming the file and the rule, within 20 s (a refusal takes milliseconds; the
/// margin is for a loaded machine) and under a 2 GB memory limit, nothing run.
#[cfg(unix)]
#[test]
fn motor_and_study_files_are_regular_files_within_caps() {
    let dir = TempDir::new().unwrap();
    let d = dir.path();
    let mkfifo = |name: &str| {
        let s = std::process::Command::new("mkfifo")
            .arg(d.join(name))
            .status()
            .unwrap();
        assert!(s.success());
    };
    mkfifo("fifo.eng");
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.eng")).unwrap();
    // 1 MiB of comment lines after a valid curve: one byte too many.
    let mut big = ENG.to_string();
    while big.len() < (1 << 20) + 1 {
        big.push_str(";  padding padding padding padding padding padding padding padding\n");
    }
    big.truncate((1 << 20) + 1);
    big.push('\n');
    write(d, "big.eng", &big);
    // 10,001 points in 10,001 short lines (~130 KB, under the byte cap).
    let mut many = String::from("T1 100 500 0 20.0 30.0 test\n");
    for i in 0..=10_000 {
        many.push_str(&format!("{} 60000\n", 0.001 * f64::from(i + 1)));
    }
    write(d, "many.eng", &many);
    for (file, rule) in [
        ("fifo.eng", "not a regular file (a FIFO)"),
        ("zero.eng", "not a regular file (a character device)"),
        ("big.eng", "above the cap of 1048576 bytes"),
        ("many.eng", "line 10002: more than 10000 points"),
    ] {
        write(
            d,
            "s.toml",
            &format!("[base]\n{SMALL}thrust_curve = \"{file}\"\n"),
        );
        for args in [&["check", "s.toml"][..], &["run", "s.toml", "--out", "r"]] {
            let cmd = args[0];
            let (code, err) = bounded(d, args, 20)
                .unwrap_or_else(|| panic!("{cmd} with {file}: still running after 20 s"));
            assert_eq!(code, Some(2), "{cmd} {file}: {err}");
            assert!(
                err.contains("base.thrust_curve") && err.contains(file) && err.contains(rule),
                "{cmd} {file}: {err}"
            );
            assert!(!d.join("r").exists(), "{cmd} {file}: nothing run");
        }
    }
    // The study file itself.
    mkfifo("fifo.toml");
    std::os::unix::fs::symlink("/dev/zero", d.join("zero.toml")).unwrap();
    for (file, rule) in [
        ("fifo.toml", "not a regular file (a FIFO)"),
        ("zero.toml", "not a regular file (a character device)"),
    ] {
        for args in [
            vec!["check", file],
            vec!["run", file, "--out", "r"],
            vec!["launch", file, "--out", "h.csv"],
        ] {
            let (code, err) = bounded(d, &args, 20)
                .unwrap_or_else(|| panic!("{args:?}: still running after 20 s"));
            assert_eq!(code, Some(2), "{args:?}: {err}");
            assert!(err.contains(file) && err.contains(rule), "{args:?}: {err}");
        }
    }
    assert!(!d.join("r").exists() && !d.join("h.csv").exists());
}
