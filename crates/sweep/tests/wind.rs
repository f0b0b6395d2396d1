//! Wind at the rail through the real `sweep` binary (issue 25): the wind's keys in a study
//! and a parameter file, the yaw plane's outputs, bad inputs with exit 2, `sweep launch`'s
//! lines and its take-off state with a yaw, and the tables of a study without wind untouched
//! by the new keys.

use serde_json::Value as Json;
use tempfile::TempDir;

mod common;
use common::{read, stderr, sweep, table, write};

/// Table 1 on four modes a beam, with a finned vehicle's aerodynamics (S = 0.3 m^2,
/// C_N_alpha = 8, the centre of pressure 1 m from the tail: stable) and a wind from the west
/// on a rail heading north: a crosswind from the left.
const BASE: &str = r#"
[base]
n_v = 4
n_g = 4
heading_deg = 0.0
wind_from_deg = 270.0
aero = { ref_area = 0.3, c_n_alpha = 8.0, cp_from_nose = 3.0 }
"#;

fn col(head: &[String], rows: &[Vec<String>], name: &str) -> Vec<f64> {
    let i = head.iter().position(|h| h == name).expect(name);
    rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

/// A crosswind axis of -4, 0 and 4 m/s given as a wind of 4 m/s from the east, none, and 4
/// m/s from the west (a set axis: the direction and the speed together): the yaw plane's
/// angle, rate and lateral loads antisymmetric (same magnitudes to 1e-9, the launches mirror
/// each other), zero without wind, and the take-off pitch the same in all three (the
/// crosswind does not reach the pitch plane; the head-wind component `-W cos(+-90 deg)` is
/// 2.4e-16 m/s). Identical tables on 1 and 2 threads.
#[test]
fn a_crosswind_study_gives_the_yaw_plane() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "wind.toml",
        &format!(
            "{BASE}\n[[axis]]\nname = \"crosswind\"\nsets = [\n  {{ label = \"from_east\", wind_speed = 4.0, wind_from_deg = 90.0 }},\n  {{ label = \"calm\", wind_speed = 0.0 }},\n  {{ label = \"from_west\", wind_speed = 4.0 }},\n]\n\n[outputs]\ncolumns = [\"theta_deg\", \"theta_dot_deg\", \"psi_deg\", \"psi_dot_deg\", \"aoa_t_r_deg\", \"aoa_yaw_t_r_deg\", \"min_lateral_1\", \"max_lateral_1\"]\n"
        ),
    );
    for (out, jobs) in [("one", "1"), ("two", "2")] {
        let o = sweep(
            t.path(),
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
    let (one, two) = (t.path().join("one"), t.path().join("two"));
    assert_eq!(read(&one.join("table.csv")), read(&two.join("table.csv")));
    let (head, rows) = table(&one);
    // The aerodynamics are fixed quantities of the study, listed in table.json.
    let meta: Json = serde_json::from_str(&read(&one.join("table.json"))).unwrap();
    let fixed = &meta["metadata"]["fixed"];
    assert_eq!(fixed["aero.c_n_alpha"], 8.0, "{fixed}");
    assert_eq!(fixed["air_density"], 1.225, "{fixed}");
    let psi = col(&head, &rows, "psi_deg");
    let psi_dot = col(&head, &rows, "psi_dot_deg");
    let aoa_yaw = col(&head, &rows, "aoa_yaw_t_r_deg");
    let theta = col(&head, &rows, "theta_deg");
    // From the west (the left) the vehicle turns right: psi > 0.
    assert!(psi[2] > 0.0 && psi_dot[2] > 0.0, "{psi:?} {psi_dot:?}");
    assert_eq!((psi[1], psi_dot[1]), (0.0, 0.0));
    for (what, v) in [("psi", &psi), ("psi_dot", &psi_dot), ("aoa_yaw", &aoa_yaw)] {
        let r = (v[0] + v[2]).abs() / v[2].abs();
        assert!(r <= 1e-9, "{what} antisymmetric: {v:?} ({r:e})");
    }
    let (lo, hi) = (
        col(&head, &rows, "min_lateral_1"),
        col(&head, &rows, "max_lateral_1"),
    );
    assert!((lo[2] + hi[0]).abs() <= 1e-9 * lo[2].abs(), "{lo:?} {hi:?}");
    for th in &theta {
        assert!((th - theta[1]).abs() <= 1e-12 * theta[1].abs(), "{theta:?}");
    }
}

/// Bad wind inputs are bad input: exit 2, the key named, nothing run.
#[test]
fn bad_wind_inputs_exit_2_naming_the_key() {
    let t = TempDir::new().unwrap();
    for (body, key) in [
        ("[base]\nwind_speed = 5.0\n", "wind_speed"),
        (
            "[base]\naero = { ref_area = 0.3, cp_from_nose = 3.0 }\n",
            "aero.c_n_alpha",
        ),
        (
            "[base]\naero.ref_area = 0.3\naero.c_n_alpha = 8.0\naero.cp_from_nose = 9.0\n",
            "aero.cp_from_nose",
        ),
        (
            "[base]\nwind_from = 1.0\nwind_from_deg = 57.0\n",
            "wind_from",
        ),
        (
            "[base]\naero = { ref_area = 0.3, c_n_alpha = 8.0, cp_from_nose = 3.0, cd = 0.5 }\n",
            "cd",
        ),
    ] {
        let study = write(
            t.path(),
            "bad.toml",
            &format!("{body}\n[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n"),
        );
        let o = sweep(
            t.path(),
            &["run", study.to_str().unwrap(), "--out", "bad", "--quiet"],
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{body}: {err}");
        assert!(err.contains(key), "{body}: {err}");
        assert!(
            !t.path().join("bad/points.jsonl").exists(),
            "{body}: something ran"
        );
    }
}

/// `sweep launch` of a parameter file with a crosswind prints the wind, the angle of attack
/// and the yaw, and its take-off state carries the yaw: RocketPy's yaw rate `w2` is the
/// rigid-body yaw rate, the quaternion a unit one.
#[test]
fn launch_prints_the_wind_and_hands_on_the_yaw() {
    let t = TempDir::new().unwrap();
    let params = write(
        t.path(),
        "gusty.toml",
        "n_v = 4\nn_g = 4\nwind_speed = 4.0\nwind_from_deg = 270.0\naero = { ref_area = 0.3, c_n_alpha = 8.0, cp_from_nose = 3.0 }\n",
    );
    let o = sweep(t.path(), &["launch", params.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for line in [
        "wind",
        "angle of attack at t_R",
        "yaw angle, rate at t_R",
        "lateral shoe loads",
    ] {
        assert!(text.contains(line), "{line}: {text}");
    }
    let doc: Json =
        serde_json::from_str(&read(&t.path().join("results/gusty/takeoff.json"))).unwrap();
    let sol: Vec<f64> = doc["rocketpy"]["initial_solution"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let psi_r_dot = doc["yaw"]["psi_r_dot_rad_s"].as_f64().unwrap();
    assert!(psi_r_dot > 0.0, "{doc}");
    assert_eq!(sol[12], psi_r_dot);
    let norm: f64 = sol[7..11].iter().map(|e| e * e).sum();
    assert!((norm - 1.0).abs() < 1e-14, "{norm}");
    assert!(doc["wind"]["aoa_deg"].as_f64().unwrap() > 0.0);
    // The CG moved to the right (east: the rail heads north).
    assert!(sol[1] > 0.0, "{sol:?}");
}

/// A wind too strong for the take-off speed is out of regime (the angle of attack at take-off
/// beyond 15 deg: Table 1 leaves at about 24 m/s, a 10 m/s crosswind gives about 23 deg): a
/// finding (exit 0), its row and its matrix cell empty, the calm point's values there.
#[test]
fn a_large_angle_of_attack_is_a_finding_with_empty_cells() {
    let t = TempDir::new().unwrap();
    let study = write(
        t.path(),
        "strong.toml",
        &format!("{BASE}\n[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n\n[[axis]]\nparam = \"wind_speed\"\nvalues = [0.0, 10.0]\n\n[outputs]\ncolumns = [\"aoa_t_r_deg\", \"psi_deg\"]\nmatrices = [\"aoa_t_r_deg\"]\n"),
    );
    let o = sweep(
        t.path(),
        &["run", study.to_str().unwrap(), "--out", "s", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let dir = t.path().join("s");
    let (head, rows) = table(&dir);
    let status = head.iter().position(|h| h == "status").unwrap();
    let aoa = head.iter().position(|h| h == "aoa_t_r_deg").unwrap();
    let error = head.iter().position(|h| h == "error").unwrap();
    assert_eq!(rows[0][status], "ok");
    assert_eq!(rows[1][status], "out_of_regime");
    assert!(
        rows[1][error].contains("regime.max_aoa"),
        "{}",
        rows[1][error]
    );
    assert_eq!(rows[1][aoa], "");
    let matrix = read(&dir.join("aoa_t_r_deg.csv"));
    let cells: Vec<&str> = matrix.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(cells.len(), 3, "{matrix}");
    assert_eq!(cells[1], rows[0][aoa], "{matrix}");
    assert_eq!(cells[2], "", "the out-of-regime point's cell: {matrix}");
}
