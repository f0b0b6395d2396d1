//! The parameter reference and a designer's inputs, through the binary (issue 24): `sweep
//! params` is docs/PARAMETERS.md; `m_v` and `theta_e_deg` give the same launches, bit for
//! bit, as `rho_v_a_v = m_v / l_v` and `theta_e` in radians; both spellings at once are
//! refused (exit 2); `sweep check` on a newcomer's study written from the page says what
//! the study did not (the resolved design, the Table 1 defaults, warnings).

mod common;

use std::fs;
use std::path::{Path, PathBuf};

use common::{stderr, sweep, write};
use tempfile::TempDir;

/// The repository's root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The newcomer's study (crates/sweep/tests/data/first_vehicle.toml).
fn first_vehicle() -> String {
    fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/first_vehicle.toml"))
        .unwrap()
}

fn stdout(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn the_parameter_page_is_what_sweep_params_prints() {
    let t = TempDir::new().unwrap();
    let o = sweep(t.path(), &["params", "--markdown"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let page = fs::read_to_string(root().join("docs/PARAMETERS.md")).unwrap();
    assert!(
        stdout(&o) == page,
        "docs/PARAMETERS.md is stale; regenerate it with `cargo run --release --bin sweep -- params --markdown > docs/PARAMETERS.md`"
    );
    let o = sweep(t.path(), &["params", "--json"]);
    let rows: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let m_v = rows
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["key"] == "m_v")
        .unwrap();
    assert_eq!(
        (m_v["unit"].as_str(), m_v["default"].as_str()),
        (Some("kg"), Some("1600"))
    );
    let text = stdout(&sweep(t.path(), &["params"]));
    assert!(text.contains("theta_e_deg [deg] (theta_E)"), "{text}");
}

/// The records of a study run into `dir`: each point's resume key (the SHA-256 of the
/// solver identity and the resolved `Params`' canonical JSON: equal keys are bit-identical
/// parameters) and its outputs, by index.
fn records(dir: &Path) -> Vec<(u64, String, serde_json::Value)> {
    let mut out: Vec<_> = fs::read_to_string(dir.join("points.jsonl"))
        .unwrap()
        .lines()
        .map(|l| {
            let r: serde_json::Value = serde_json::from_str(l).unwrap();
            (
                r["index"].as_u64().unwrap(),
                r["key"].as_str().unwrap().to_string(),
                r["outputs"].clone(),
            )
        })
        .collect();
    out.sort_by_key(|r| r.0);
    out
}

/// `m_v = 80, theta_e_deg = 85` against `rho_v_a_v = 80 / 3` and `theta_e = 85 deg in
/// radians`, each number written with Rust's shortest round-trip `{:?}` of the conversion the
/// engine makes (`m_v / l_v`, `f64::to_radians`): the same resolved parameters (resume keys)
/// and the same outputs at every point, and the same table but for the parameter columns.
#[test]
fn mass_and_degree_inputs_equal_the_fields_bit_for_bit() {
    let t = TempDir::new().unwrap();
    let designer = first_vehicle();
    let fields = designer
        .replace("m_v = 80 ", &format!("rho_v_a_v = {:?} ", 80.0f64 / 3.0))
        .replace(
            "theta_e_deg = 85 ",
            &format!("theta_e = {:?} ", 85f64.to_radians()),
        );
    assert!(
        fields.contains("rho_v_a_v = 26.666666666666668")
            && fields.contains("theta_e = 1.48352986419518"),
        "{fields}"
    );
    let a = write(t.path(), "a.toml", &designer);
    let b = write(t.path(), "b.toml", &fields);
    for (study, out) in [(&a, "ra"), (&b, "rb")] {
        let o = sweep(
            t.path(),
            &["run", study.to_str().unwrap(), "--out", out, "--quiet"],
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let (ra, rb) = (records(&t.path().join("ra")), records(&t.path().join("rb")));
    assert_eq!(ra.len(), 4);
    assert_eq!(ra, rb);
    let table = |d: &str| fs::read_to_string(t.path().join(d).join("table.csv")).unwrap();
    assert_eq!(table("ra"), table("rb"));
    // The same in a parameter file for `sweep launch`: the same history, byte for byte.
    let launch = |name: &str, keys: &str| {
        let f = write(
            t.path(),
            name,
            &format!("l_v = 3.0\nd = 2.0\nr1_d = 1.0\np_max = 5000.0\n{keys}\n"),
        );
        let out = f.with_extension("csv");
        let o = sweep(
            t.path(),
            &[
                "launch",
                f.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ],
        );
        assert!(o.status.success(), "{}", stderr(&o));
        fs::read(out).unwrap()
    };
    let x = launch("x.toml", "m_v = 80\ntheta_e_deg = 85");
    let y = launch(
        "y.toml",
        &format!(
            "rho_v_a_v = {:?}\ntheta_e = {:?}",
            80.0f64 / 3.0,
            85f64.to_radians()
        ),
    );
    assert!(x == y, "the histories differ");
}

/// Both spellings in one table: refused, exit 2, naming both keys; a derived name and an
/// unknown one say what they are and where the list is.
#[test]
fn both_spellings_and_derived_names_are_refused_clearly() {
    let t = TempDir::new().unwrap();
    for (text, says) in [
        ("[base]\nm_v = 80\nrho_v_a_v = 20\n", "`base.m_v`: `m_v` and `rho_v_a_v` are the same parameter (rho_v_a_v = m_v / l_v); give one of them, not both"),
        ("[base]\ntheta_e = 1.0\ntheta_e_deg = 85\n", "`theta_e_deg` and `theta_e` are the same parameter"),
        ("[[axis]]\nname = \"s\"\nsets = [{ label = \"a\", heading = 1.0, heading_deg = 90 }]\n", "axis[0].sets[0].heading_deg"),
        ("[base]\nm_g = 900\n", "`m_g` is derived (m_g = rho_g_a_g * l_g), not an input"),
        ("[base]\nshoe_spacing = 2.0\n", "docs/PARAMETERS.md (`sweep params`)"),
        // A rule broken through a designer's key names the key and value as written (it
        // said `set by base.theta_e`, a key the file does not have, and only 1.745 rad).
        ("[base]\ntheta_e_deg = 100\n", "(`theta_e` set by base.theta_e_deg = 100: theta_e = theta_e_deg in radians)"),
        ("m_v = -5\n", "`m_v`: invalid parameter `rho_v_a_v` = -1.25: a mass per unit length must be > 0 (given as `m_v` = -5: rho_v_a_v = m_v / l_v)"),
    ] {
        let f = write(t.path(), "s.toml", text);
        let o = sweep(t.path(), &["check", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        assert!(stderr(&o).contains(says), "{text}: {}", stderr(&o));
    }
}

/// `sweep check` on the newcomer's study: the resolved design (the numbers follow from the
/// study: m_v = 80 kg; J = m_v l_v^2 / 12 = 80 x 9 / 12 = 60 kg m^2; CG at d_r + r1_d =
/// (3 - d)/2 + d/2 = 1.5 m; m_g = 5 kg/m x 4..8 m = 20..40 kg; thrust-to-weight 5000 /
/// (80 x 9.81) = 6.371), the Table 1 defaults it leaves, no warning. With Table 1's rail and
/// thrust it warns (exit 0) and says they are defaults.
#[test]
fn check_says_what_the_user_did_not() {
    let t = TempDir::new().unwrap();
    let f = write(t.path(), "first_vehicle.toml", &first_vehicle());
    let o = sweep(t.path(), &["check", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for line in [
        "vehicle    m_v = 80 kg (3 m x 26.67 kg/m), J = 60 kg m^2 (m_v l_v^2 / 12), CG 1.5 m from the tail (d_r + r1_d), e_v_i_v = 5e5 N m^2",
        "guideway   m_g = 20 to 40 kg (rho_g_a_g x l_g), 0.25 to 0.5 vehicles; e_g_i_g = 1e5 N m^2",
        "thrust-to-weight (peak / (m_v g)) 6.371",
        "defaults   Table 1's, not set by this study: xi_v = 0.03, xi_g = 0.03, zeta_r = 0.1 m, g = 9.81 m/s^2 (docs/PARAMETERS.md)",
        "|theta| <= 15 deg",
        "check      all 4 points valid",
    ] {
        assert!(s.contains(line), "missing `{line}` in:\n{s}");
    }
    assert!(s.contains("take-off   speed zeta'(t_R) "), "{s}");
    assert!(!s.contains("warning"), "{s}");
    // Table 1's rail (150 kg/m x 8 m = 1200 kg = 15 vehicles) and ramp (70 kN: 89 x the weight).
    let heavy = first_vehicle()
        .replace("rho_g_a_g = 5.0\n", "")
        .replace("p_max = 5000.0\n", "");
    let f = write(t.path(), "heavy.toml", &heavy);
    let o = sweep(t.path(), &["check", f.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("warning    thrust-to-weight 89.19 is far from a launcher's (1.5 to 50): p_max = 70000 N suits a vehicle of 142.7 to 4757 kg, not m_v = 80 kg (p_max is Table 1's default"), "{s}");
    assert!(s.contains("warning    the guideway weighs up to 15 vehicles (m_g = 600 to 1200 kg, more than 10): rho_g_a_g = 150 kg/m is Table 1's default"), "{s}");
    // An invalid default says it is one: r1_d = 2.5 with shoes 1 to 2.5 m apart.
    let bad = first_vehicle()
        .replace("r1_d = 1.0\n", "")
        .replace("[couplings]\nr1_d = \"follows_d\"\n", "");
    let f = write(t.path(), "bad.toml", &bad);
    let o = sweep(t.path(), &["check", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("(`r1_d` = 2.5 is Table 1's default, not set in this study; set `r1_d` in [base] to the design's value"), "{}", stderr(&o));
}
