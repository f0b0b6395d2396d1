//! Resting shoes through the real `sweep` binary: a 2 x 2 grid with four modes per
//! beam against its captive twin, a `shoes` axis and set, `sweep launch`'s events, bad
//! values, and 1 vs 2 threads.

use std::path::Path;

use serde_json::Value as Json;
use tempfile::TempDir;

mod common;
use common::{read, stderr, sweep, table, write};

/// The grid: at M_r = 0.1 and 0.3 with R_r = 0.1 the captive rear shoe pulls in tip-off
/// (min_lambda_1 ~ -1500 N), a resting one lifts off; at R_r = 10 the captive forces stay
/// positive and nothing lifts. Four modes per beam: ~2 ms a launch.
const GRID: &str = r#"
[[axis]]
param = "mass_ratio"
values = [0.1, 0.3]

[[axis]]
param = "rigidity_ratio"
values = [0.1, 10.0]

[outputs]
columns = ["theta_deg", "theta_dot_deg", "min_lambda_1", "contact_pulled", "lift_offs", "impacts",
           "t_first_lift_off", "max_gap", "max_impact_impulse", "time_off_rear", "time_off_front"]
"#;

fn run(dir: &Path, study: &Path, out: &str, jobs: &str) {
    let o = sweep(
        dir,
        &[
            "run",
            study.to_str().unwrap(),
            "--out",
            out,
            "--jobs",
            jobs,
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

fn col(t: &(Vec<String>, Vec<Vec<String>>), name: &str) -> Vec<String> {
    let i =
        t.0.iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}: {:?}", t.0));
    t.1.iter().map(|r| r[i].clone()).collect()
}

fn parse_f64(s: &str) -> f64 {
    s.parse()
        .unwrap_or_else(|_| panic!("`{s}` is not a number"))
}

#[test]
fn resting_shoes_lift_off_where_captive_ones_pull_and_change_nothing_elsewhere() {
    let t = TempDir::new().unwrap();
    let base = "[base]\nn_v = 4\nn_g = 4\n";
    let captive = write(t.path(), "captive.toml", &format!("{base}{GRID}"));
    let resting = write(
        t.path(),
        "resting.toml",
        &format!("{base}shoes = \"resting\"\n{GRID}"),
    );
    run(t.path(), &captive, "c", "2");
    run(t.path(), &resting, "r1", "1");
    run(t.path(), &resting, "r2", "2");
    let (c, r) = (table(&t.path().join("c")), table(&t.path().join("r1")));
    assert_eq!(col(&r, "status"), ["ok"; 4]);
    let (c_min, c_pulled) = (col(&c, "min_lambda_1"), col(&c, "contact_pulled"));
    let (lifts, pulled) = (col(&r, "lift_offs"), col(&r, "contact_pulled"));
    let (c_theta, r_theta) = (col(&c, "theta_deg"), col(&r, "theta_deg"));
    let mut lifting = 0;
    for i in 0..4 {
        // Captive: no contact events, ever.
        assert_eq!(col(&c, "lift_offs")[i], "0");
        assert_eq!(col(&c, "t_first_lift_off")[i], "", "empty when none");
        assert_eq!(col(&c, "max_gap")[i], "0.0");
        if parse_f64(&c_min[i]) < 0.0 {
            lifting += 1;
            assert_eq!(c_pulled[i], "true");
            assert!(parse_f64(&lifts[i]) > 0.0, "point {i}: {:?}", r.1[i]);
            assert_eq!(
                pulled[i], "false",
                "a resting shoe never pulls: {:?}",
                r.1[i]
            );
            assert!(parse_f64(&col(&r, "time_off_rear")[i]) > 0.0);
            assert!(parse_f64(&col(&r, "max_gap")[i]) > 0.0);
            assert!(parse_f64(&col(&r, "t_first_lift_off")[i]) > 0.0);
        } else {
            // The captive forces stay positive: the resting launch is the captive one.
            assert_eq!(lifts[i], "0", "point {i}");
            assert_eq!(col(&r, "impacts")[i], "0");
            assert_eq!(r_theta[i], c_theta[i], "point {i}: bit for bit");
            assert_eq!(col(&r, "theta_dot_deg")[i], col(&c, "theta_dot_deg")[i]);
            assert_eq!(col(&r, "time_off_rear")[i], "0.0");
        }
    }
    assert_eq!(lifting, 2, "two pulling points: {:?}", c.1);
    // Determinism: 1 and 2 threads write the same bytes.
    for f in [
        "table.csv",
        "table.json",
        "lift_offs.csv",
        "theta_deg.csv",
        "time_off_rear.csv",
    ] {
        assert_eq!(
            read(&t.path().join("r1").join(f)),
            read(&t.path().join("r2").join(f)),
            "{f}"
        );
    }
    // The shoes are a fixed quantity of the study's table.
    let j: Json = serde_json::from_str(&read(&t.path().join("r1/table.json"))).unwrap();
    assert_eq!(j["metadata"]["fixed"]["shoes"], "resting");
    // Beside the captive twin: the difference maps.
    let o = sweep(t.path(), &["plot", "r1", "--compare", "c", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for f in [
        "compare_theta_deg.png",
        "compare_lift_offs.svg",
        "theta_deg.png",
    ] {
        assert!(t.path().join("r1/figures").join(f).is_file(), "{f}");
    }
    let svg = read(&t.path().join("r1/figures/compare_theta_deg.svg"));
    assert!(
        svg.contains("resting − captive"),
        "the title names both studies"
    );
    let o = sweep(t.path(), &["plot", "r1", "--compare", "nowhere", "--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // A rerun resumes every point (resting keys are stable).
    let o = sweep(
        t.path(),
        &[
            "run",
            resting.to_str().unwrap(),
            "--out",
            "r1",
            "--jobs",
            "1",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("4 resumed")
            || stderr(&o).contains("4 resumed"),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        stderr(&o)
    );
}

#[test]
fn shoes_as_an_axis_and_as_sets() {
    let t = TempDir::new().unwrap();
    // M_r = R_r = 0.1 (the guideway of mass_ratio 0.1, rigidity_ratio 0.1): the rear shoe
    // lifts off in tip-off when it rests.
    let base = "[base]\nn_v = 4\nn_g = 4\nrho_g_a_g = 2000.0\ne_g_i_g = 1.2e8\n";
    let outputs =
        "[outputs]\ncolumns = [\"theta_deg\", \"lift_offs\", \"impacts\", \"contact_pulled\"]\n";
    let axis = write(
        t.path(),
        "axis.toml",
        &format!(
            "{base}[[axis]]\nparam = \"shoes\"\nvalues = [\"captive\", \"resting\"]\n\n[[axis]]\nname = \"variant\"\nsets = [{{ label = \"plastic\" }}, {{ label = \"bouncy\", restitution = 0.5 }}]\n{outputs}"
        ),
    );
    run(t.path(), &axis, "axis", "2");
    let r = table(&t.path().join("axis"));
    assert_eq!(
        col(&r, "shoes"),
        ["captive", "captive", "resting", "resting"]
    );
    assert_eq!(col(&r, "restitution"), ["0.0", "0.5", "0.0", "0.5"]);
    let (lifts, impacts) = (col(&r, "lift_offs"), col(&r, "impacts"));
    assert_eq!(&lifts[..2], ["0", "0"]);
    assert!(
        parse_f64(&lifts[2]) > 0.0 && parse_f64(&lifts[3]) > 0.0,
        "{lifts:?}"
    );
    // Restitution 0.5: the resting shoe bounces, more impacts than the plastic one; captive
    // shoes ignore it.
    assert!(
        parse_f64(&impacts[3]) > parse_f64(&impacts[2]),
        "{impacts:?}"
    );
    assert_eq!(col(&r, "theta_deg")[0], col(&r, "theta_deg")[1]);
    assert_eq!(
        col(&r, "contact_pulled"),
        ["true", "true", "false", "false"]
    );

    // Sets with the per-shoe table: only a resting rear shoe lifts here.
    let sets = write(
        t.path(),
        "sets.toml",
        &format!(
            "{base}[[axis]]\nname = \"variant\"\nsets = [\n  {{ label = \"rear\", shoes = {{ rear = \"resting\" }} }},\n  {{ label = \"front\", shoes = {{ front = \"resting\" }} }},\n  {{ label = \"both\", shoes = \"resting\" }},\n]\n{outputs}"
        ),
    );
    run(t.path(), &sets, "sets", "1");
    let r = table(&t.path().join("sets"));
    assert_eq!(
        col(&r, "shoes"),
        [
            "rear:resting front:captive",
            "rear:captive front:resting",
            "resting"
        ]
    );
    let lifts = col(&r, "lift_offs");
    assert!(parse_f64(&lifts[0]) > 0.0 && lifts[1] == "0", "{lifts:?}");
    assert_eq!(lifts[0], lifts[2]);
    assert_eq!(col(&r, "theta_deg")[0], col(&r, "theta_deg")[2]);
}

#[test]
fn launch_with_resting_shoes_writes_its_events() {
    let t = TempDir::new().unwrap();
    let params = write(
        t.path(),
        "rest.toml",
        "shoes = \"resting\"\nn_v = 4\nn_g = 4\nrho_g_a_g = 2000.0\ne_g_i_g = 1.2e8\nrestitution = 0.3\n",
    );
    let o = sweep(t.path(), &["launch", params.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("lift-offs, impacts"), "{text}");
    assert!(text.contains("time off the guideway"), "{text}");
    let dir = t.path().join("results/rest");
    let events = read(&dir.join("events.csv"));
    let mut lines = events.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,shoe,kind,velocity_before_m_s,velocity_after_m_s,impulse_n_s,energy_lost_j")
    );
    let rows: Vec<&str> = lines.collect();
    let j: Json = serde_json::from_str(&read(&dir.join("history.json"))).unwrap();
    let c = &j["summary"]["contact"];
    let (lift_offs, impacts) = (
        c["lift_offs"].as_u64().unwrap(),
        c["impacts"].as_u64().unwrap(),
    );
    assert!(lift_offs > 0 && impacts > 0, "{c}");
    assert_eq!(rows.len() as u64, lift_offs + impacts);
    assert_eq!(j["events"].as_array().unwrap().len(), rows.len());
    assert!(rows[0].contains(",rear,lift_off,"), "{}", rows[0]);
    // The history says which shoes bear.
    let h = &j["history"];
    let rear_on = h["rear_on"].as_array().unwrap();
    assert!(rear_on.iter().any(|v| v == false) && rear_on.iter().all(Json::is_boolean));
    let header = read(&dir.join("history.csv"));
    assert!(header
        .lines()
        .next()
        .unwrap()
        .ends_with(",g_1_m,g_2_m,rear_on,front_on"));
    // Its figures: the gaps while off, beside the usual three.
    let o = sweep(t.path(), &["plot", "results/rest", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(dir.join("figures/shoe_gaps.png").is_file());
    assert!(dir.join("figures/shoe_forces.svg").is_file());

    // A captive launch writes the header alone, and no gap figure.
    let captive = write(t.path(), "cap.toml", "n_v = 2\nn_g = 2\n");
    let o = sweep(t.path(), &["launch", captive.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        read(&t.path().join("results/cap/events.csv"))
            .lines()
            .count(),
        1
    );
}

#[test]
fn bad_resting_values_exit_2_naming_the_key() {
    let t = TempDir::new().unwrap();
    for (text, key, needle) in [
        ("shoes = \"hooked\"\n", "`shoes`", "`captive`"),
        (
            "shoes = { rear = \"resting\", fornt = \"captive\" }\n",
            "`shoes.fornt`",
            "`front`",
        ),
        (
            "shoes = { rear = \"sliding\" }\n",
            "`shoes.rear`",
            "`resting`",
        ),
        ("shoes = 3\n", "`shoes`", "`captive`"),
        ("restitution = 1.5\n", "`restitution`", "[0, 1]"),
        (
            "solver.chatter_speed = -1.0\n",
            "`solver.chatter_speed`",
            ">= 0",
        ),
        ("solver.max_events = -3\n", "`solver.max_events`", ""),
    ] {
        let p = write(t.path(), "bad.toml", text);
        let o = sweep(t.path(), &["launch", p.to_str().unwrap(), "--quiet"]);
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(key) && e.contains(needle), "{text}: {e}");
    }
    // In a study: [base], a value axis, a set.
    for (study, key) in [
        ("[base]\nshoes = \"hooked\"\n", "base.shoes"),
        (
            "[[axis]]\nparam = \"shoes\"\nvalues = [\"captive\", \"hooked\"]\n",
            "axis[0].values[1]",
        ),
        (
            "[[axis]]\nname = \"s\"\nsets = [{ label = \"a\", shoes = \"hooked\" }]\n",
            "axis[0].sets[0].shoes",
        ),
        (
            "[[axis]]\nparam = \"restitution\"\nvalues = [0.5, 2.0]\n",
            "restitution",
        ),
    ] {
        let p = write(t.path(), "bad_study.toml", study);
        let o = sweep(t.path(), &["check", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{study}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(e.contains(key), "{study}: {e}");
    }
}

/// A design whose static equilibrium needs a resting shoe to pull (the CG 3.8 cm behind the
/// front shoe on a soft, heavy guideway; `tipoff`'s tests/shoes.rs) breaks a rule of the
/// model, found before anything runs (issue 23, item 4): with the default `on_invalid =
/// "error"` both `sweep check` and `sweep run` refuse the study, exit 2, naming the point and
/// where `shoes` was set, nothing run; with `on_invalid = "record"` check counts it invalid
/// (as run will) and run records it as an invalid row with the solver's reason beside a point
/// that runs, exit 1.
#[test]
fn a_design_that_does_not_rest_on_its_shoes_is_invalid_in_check_and_run() {
    let dir = TempDir::new().unwrap();
    let body = r#"
[base]
e_v_i_v = 8939226.384278798
rho_v_a_v = 200.73919526779252
xi_v = 0.07742708529767636
e_g_i_g = 320560.50243332505
rho_g_a_g = 1205.1160412000506
xi_g = 0.07190999921190919
l_g = 13.030584729953837
theta_e = 0.5573258999634604
d = 1.3853533177320334
t_b = 0.08108388675543156
p_max = 97970.16180685505
n_v = 4
n_g = 4
shoes = { rear = "resting", front = "captive" }

[[axis]]
param = "r1_d"
values = [1.3476554039295918, 0.7]

[outputs]
columns = ["theta_deg", "lift_offs"]
"#;
    let study = write(dir.path(), "s.toml", body);
    let s = study.to_str().unwrap();
    for args in [&["check", s][..], &["run", s, "--out", "out", "--quiet"]] {
        let o = sweep(dir.path(), args);
        let e = stderr(&o);
        let cmd = args[0];
        assert_eq!(o.status.code(), Some(2), "{cmd}: {e}");
        assert!(
            e.contains("point 0 (r1_d = 1.3476554039295918) is invalid")
                && e.contains("`shoes` set by base.shoes")
                && e.contains("1 of 2 points are invalid"),
            "{cmd}: {e}"
        );
        assert!(!dir.path().join("out").exists(), "{cmd}: nothing run");
    }

    let study = write(
        dir.path(),
        "r.toml",
        &format!("[study]\non_invalid = \"record\"\n{body}"),
    );
    let o = sweep(dir.path(), &["check", study.to_str().unwrap()]);
    let e = format!("{}{}", stderr(&o), String::from_utf8_lossy(&o.stdout));
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains("1 of 2 points invalid"), "{e}");
    let o = sweep(
        dir.path(),
        &["run", study.to_str().unwrap(), "--out", "out", "--quiet"],
    );
    // An invalid point recorded is a finding: exit 0 (issue 24's exit-code rule).
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = table(&dir.path().join("out"));
    let status = col(&t, "status");
    let error = col(&t, "error");
    assert_eq!(status, ["invalid", "ok"], "errors {error:?}");
    assert!(
        error[0].contains("does not rest on its shoes") && error[0].contains("rear shoe"),
        "{}",
        error[0]
    );
}
