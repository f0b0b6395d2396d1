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
    let records = fs::read_to_string(dir.path().join("res/points.jsonl")).unwrap();
    assert!(
        records.contains("[1.5,61000.0]"),
        "the records carry the new curve"
    );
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
