//! Parameter validation: every rule of `Params::validate`, broken one at a time from
//! `Params::default()`, names the offending field and value, and stops `takeoff`/`simulate`
//! before any work runs; the paper's cases and every model variant validate.

use std::f64::consts::FRAC_PI_2;

use tipoff::params::MAX_MODES;
use tipoff::{simulate, takeoff, Model, ParamError, Params, Rigid, SolveError};

/// Assert that `p` is rejected on `field`, by `validate` and by the solver entry points (which
/// must return the same `SolveError::Param` before doing any work). Returns the error.
fn expect_field(p: Params, field: &str) -> ParamError {
    let e = match p.validate() {
        Err(e) => e,
        Ok(()) => panic!("validate(): got Ok, expected an error on `{field}` for {p:#?}"),
    };
    assert_eq!(
        e.field, field,
        "validate(): got field `{}`, expected `{field}` (error: {e})",
        e.field
    );
    match takeoff(&p) {
        Err(SolveError::Param(t)) => assert_eq!(
            t, e,
            "takeoff(): got {t}, expected the validate() error {e}"
        ),
        Err(other) => panic!("takeoff(): got {other}, expected SolveError::Param on `{field}`"),
        Ok(s) => panic!(
            "takeoff(): got Ok (t_R = {}), expected SolveError::Param on `{field}`",
            s.t_r
        ),
    }
    match simulate(&p) {
        Err(SolveError::Param(t)) => assert_eq!(
            t, e,
            "simulate(): got {t}, expected the validate() error {e}"
        ),
        Err(other) => panic!("simulate(): got {other}, expected SolveError::Param on `{field}`"),
        Ok(_) => panic!("simulate(): got Ok, expected SolveError::Param on `{field}`"),
    }
    let msg = e.to_string();
    assert!(!e.rule.is_empty(), "empty rule in {msg:?}");
    for part in [field, e.value.as_str(), e.rule.as_str()] {
        assert!(
            msg.contains(part),
            "Display: got {msg:?}, expected it to contain {part:?}"
        );
    }
    e
}

/// `expect_field`, plus: the error's value shows `value` and its rule contains `rule_part`.
/// A number shows as itself: the error's value parses back to exactly `value` (the error
/// writes shortest round-trip digits, `1e-14`, where `to_string()` writes `0.00000000000001`);
/// anything else must appear in the error's value as `to_string()` writes it.
fn expect_rule(p: Params, field: &str, value: impl ToString, rule_part: &str) -> ParamError {
    let e = expect_field(p, field);
    let value = value.to_string();
    let same = match (e.value.parse::<f64>(), value.parse::<f64>()) {
        (Ok(got), Ok(want)) => got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
        _ => e.value.contains(&value),
    };
    assert!(
        same,
        "`{field}`: got value {:?}, expected {value:?} (error: {e})",
        e.value
    );
    assert!(
        e.rule.contains(rule_part),
        "`{field}`: got rule {:?}, expected it to contain {rule_part:?}",
        e.rule
    );
    e
}

fn expect_ok(p: &Params, what: &str) {
    if let Err(e) = p.validate() {
        panic!("{what}: got Err({e}), expected Ok");
    }
}

type Setter = fn(&mut Params, f64);

/// Every `f64` input (the optional ones as `Some`), with the name `validate` reports.
const F64_FIELDS: [(&str, Setter); 22] = [
    ("e_v_i_v", |p, v| p.e_v_i_v = v),
    ("rho_v_a_v", |p, v| p.rho_v_a_v = v),
    ("xi_v", |p, v| p.xi_v = v),
    ("l_v", |p, v| p.l_v = v),
    ("e_g_i_g", |p, v| p.e_g_i_g = v),
    ("rho_g_a_g", |p, v| p.rho_g_a_g = v),
    ("xi_g", |p, v| p.xi_g = v),
    ("l_g", |p, v| p.l_g = v),
    ("theta_e", |p, v| p.theta_e = v),
    ("d", |p, v| p.d = v),
    ("r1_d", |p, v| p.r1_d = v),
    ("d_r", |p, v| p.d_r = Some(v)),
    ("j", |p, v| p.j = Some(v)),
    ("zeta_r", |p, v| p.zeta_r = v),
    ("zeta_f", |p, v| p.zeta_f = Some(v)),
    ("t_b", |p, v| p.t_b = v),
    ("p_max", |p, v| p.p_max = v),
    ("g", |p, v| p.g = v),
    ("output_dt", |p, v| p.output_dt = v),
    ("solver.rtol", |p, v| p.solver.rtol = v),
    ("solver.atol", |p, v| p.solver.atol = v),
    ("solver.baumgarte", |p, v| p.solver.baumgarte = v),
];

fn with(field: &str, v: f64) -> Params {
    let (_, set) = F64_FIELDS
        .iter()
        .find(|(f, _)| *f == field)
        .unwrap_or_else(|| panic!("no setter for `{field}`"));
    let mut p = Params::default();
    set(&mut p, v);
    p
}

#[test]
fn default_is_valid() {
    expect_ok(&Params::default(), "Params::default()");
}

#[test]
fn paper_cases_are_valid() {
    expect_ok(&Params::case1(), "case1");
    expect_ok(&Params::case2(), "case2");
    expect_ok(&Params::case3(), "case3");
}

#[test]
fn every_model_variant_is_valid() {
    for model in [
        Model::ElasticElastic,
        Model::RigidElastic,
        Model::RigidRigid,
        Model::YaoZhang,
    ] {
        for rigid in [Rigid::Pseudo, Rigid::True] {
            let p = Params::default().with_model(model, rigid);
            expect_ok(&p, &format!("with_model({model:?}, {rigid:?})"));
        }
    }
}

#[test]
fn non_finite_values_are_rejected() {
    for (field, _) in F64_FIELDS {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            expect_rule(with(field, v), field, v, "finite");
        }
    }
}

#[test]
fn non_finite_optional_and_nested_values_are_rejected() {
    // Spelled out for the fields most easily missed: the optional ones and a nested one.
    for (field, v) in [
        ("d_r", f64::NAN),
        ("d_r", f64::INFINITY),
        ("j", f64::NAN),
        ("j", f64::INFINITY),
        ("zeta_f", f64::NAN),
        ("zeta_f", f64::NEG_INFINITY),
        ("solver.rtol", f64::NAN),
        ("solver.rtol", f64::INFINITY),
    ] {
        let e = expect_rule(with(field, v), field, v, "must be a finite number");
        assert!(e.to_string().contains("must"), "{e}");
    }
    let p = Params {
        d_r: Some(f64::NAN),
        ..Params::default()
    };
    expect_rule(p, "d_r", "NaN", "finite");
}

#[test]
fn positivity_rules() {
    for field in [
        "e_v_i_v",
        "rho_v_a_v",
        "l_v",
        "e_g_i_g",
        "rho_g_a_g",
        "l_g",
        "d",
        "t_b",
        "p_max",
    ] {
        for v in [0.0, -1.0] {
            expect_rule(with(field, v), field, v, "must be > 0");
        }
    }
}

#[test]
fn damping_ratio_must_lie_in_unit_interval() {
    for field in ["xi_v", "xi_g"] {
        for v in [-0.1, 1.0, 1.5] {
            expect_rule(with(field, v), field, v, "[0, 1)");
        }
        expect_ok(&with(field, 0.0), &format!("{field} = 0"));
        expect_ok(&with(field, 0.99), &format!("{field} = 0.99"));
    }
}

#[test]
fn inclination_must_lie_in_zero_to_half_pi() {
    for v in [-0.1, FRAC_PI_2, 2.0] {
        expect_rule(with("theta_e", v), "theta_e", v, "[0, pi/2)");
    }
    expect_ok(&with("theta_e", 0.0), "theta_e = 0 (horizontal)");
    expect_ok(&with("theta_e", 1.2), "theta_e = 1.2");
}

#[test]
fn gravity_must_be_non_negative() {
    for v in [-9.81, -1e-12] {
        expect_rule(with("g", v), "g", v, ">= 0");
    }
    expect_ok(&with("g", 0.0), "g = 0");
}

#[test]
fn shoe_spacing_must_not_exceed_vehicle() {
    // The next f64 above l_v = 4 (4 + 8.9e-16: no slack on d itself, two equal decimals give
    // the same f64), then well beyond.
    for v in [f64::from_bits(4.0_f64.to_bits() + 1), 4.5, 5.0] {
        expect_rule(with("d", v), "d", v, "<= l_v");
    }
    // Shoes at both ends of the vehicle (Sec. 4.2 runs d up to L_v = 4 m).
    expect_ok(&with("d", 4.0), "d = l_v = 4");
    let p = Params {
        l_v: 3.7,
        ..Params::default()
    };
    expect_ok(&p, "l_v = d = 3.7");
    let p = Params {
        l_v: 3.6,
        ..Params::default()
    };
    expect_rule(p, "d", 3.7, "<= l_v = 3.6");
}

#[test]
fn shoes_at_the_vehicle_ends_by_default() {
    // The default d_R = (L_v - d)/2 is exactly 0 at d = L_v, and for d just below L_v it puts
    // both shoes on the vehicle with no round-off slack needed (params::FRONT_SHOE_SLACK):
    // checked for the 1000 f64 below L_v and a spread of d, for several L_v.
    for l_v in [4.0, 0.3, 1.0, 4.1, 7.7, 1e3] {
        let at = |d: f64| Params {
            l_v,
            d,
            r1_d: 0.5 * d,
            ..Params::default()
        };
        assert_eq!(at(l_v).d_r(), 0.0, "d_R at d = l_v = {l_v}");
        let below = (1..=1000).map(|k| f64::from_bits(l_v.to_bits() - k));
        let spread = (1..=1000).map(|i| l_v * i as f64 / 1000.0);
        for d in below.chain(spread) {
            let p = at(d);
            let d_r = p.d_r();
            assert!(
                d_r >= 0.0 && d_r + d <= l_v,
                "l_v = {l_v}, d = {d:e}: d_R = {d_r:e}, d_R + d = {:e}",
                d_r + d
            );
            if let Err(e) = p.validate() {
                // A short guideway may refuse a long vehicle; never the shoes' position.
                assert!(
                    !["d", "d_r"].contains(&e.field),
                    "l_v = {l_v}, d = {d:e}: {e}"
                );
            }
        }
    }
}

#[test]
fn front_shoe_round_off_slack() {
    // Decimals that add up to l_v, whose f64 sum exceeds it by round-off: 0.1 + 0.2 =
    // 0.30000000000000004 > 0.3 (by 0.83 eps relative), 0.041 + 4.059 = 4.1000000000000005 >
    // 4.1 (0.98 eps; found by a search over three-decimal splits). Accepted, within 2 eps l_v.
    for (l_v, d_r, d) in [(0.3, 0.1, 0.2), (4.1, 0.041, 4.059)] {
        assert!(d_r + d > l_v, "{d_r} + {d} should exceed {l_v} in f64");
        let p = Params {
            l_v,
            d,
            d_r: Some(d_r),
            r1_d: 0.5 * d,
            ..Params::default()
        };
        expect_ok(&p, &format!("d_r = {d_r}, d = {d}, l_v = {l_v}"));
    }
    // With l_v = d = 4 (ulp 8.9e-16, slack 2 eps * 4 = 1.8e-15): d_r = 8.9e-16 puts the front
    // shoe 1 ulp beyond the end (accepted), d_r = 3e-15 3 ulps (2.7e-15, refused), 1e-12 and
    // 0.01 far beyond it (refused).
    let at = |d_r: f64| Params {
        d: 4.0,
        d_r: Some(d_r),
        ..Params::default()
    };
    assert_eq!(8.9e-16 + 4.0, f64::from_bits(4.0_f64.to_bits() + 1));
    expect_ok(&at(8.9e-16), "front shoe 1 ulp beyond l_v = 4");
    for d_r in [3e-15, 1e-12, 0.01] {
        let e = expect_rule(at(d_r), "d_r", d_r, "front shoe must be on the vehicle");
        assert!(e.rule.contains("round-off"), "{e}");
    }
}

#[test]
fn rear_shoe_must_be_on_vehicle() {
    expect_rule(with("d_r", -0.1), "d_r", -0.1, "d_r >= 0");
    expect_ok(&with("d_r", 0.0), "d_r = 0");
}

#[test]
fn front_shoe_must_be_on_vehicle() {
    // d_r + d = 4.01 > l_v = 4.
    expect_rule(with("d_r", 0.31), "d_r", 0.31, "<= l_v");
    expect_rule(with("d_r", 1.0), "d_r", 1.0, "<= l_v");
    expect_ok(&with("d_r", 0.2), "d_r = 0.2");
}

#[test]
fn centre_of_gravity_must_lie_between_shoes() {
    for v in [-0.1, 3.8, 10.0] {
        expect_rule(with("r1_d", v), "r1_d", v, "0 <= r1_d <= d");
    }
    expect_ok(&with("r1_d", 0.0), "r1_d = 0 (at the rear shoe)");
    expect_ok(&with("r1_d", 3.7), "r1_d = d (at the front shoe)");
}

#[test]
fn pitch_inertia_must_be_positive() {
    for v in [0.0, -5.0] {
        expect_rule(with("j", v), "j", v, "must be > 0");
    }
    expect_ok(&with("j", 1000.0), "j = 1000");
}

#[test]
fn rear_shoe_must_start_on_guideway() {
    for v in [-0.1, -1e-9] {
        expect_rule(with("zeta_r", v), "zeta_r", v, "zeta_r >= 0");
    }
    // zeta_r = 0 breaks the slide-back rule instead: with Table 1 the vehicle first slides
    // back 0.36 mm (docs/MODEL.md; Kinematics::min_zeta).
    expect_rule(with("zeta_r", 0.0), "zeta_r", 0.0, "slides back");
    expect_ok(
        &with("zeta_r", 0.001),
        "zeta_r = 1 mm (> 0.36 mm slide-back)",
    );
}

#[test]
fn release_point_must_lie_ahead_of_the_start() {
    // Paper convention: zeta(t_F) = zeta_F must exceed zeta_R, else Eq. 2.4 has no forward
    // root. d = 3.5, zeta_r = 4 gives zeta_f = 8 - 3.5 - 4 = 0.5 < 4 (exact in binary).
    let p = Params {
        d: 3.5,
        zeta_r: 4.0,
        ..Params::default()
    };
    expect_rule(p.clone(), "zeta_f", 0.5, "ahead of the start");
    // Geometric convention: the release is where the front shoe reaches the end: always ahead.
    let p = Params {
        times: tipoff::TimeConvention::Geometric,
        ..p
    };
    expect_ok(&p, "zeta_r = 4, geometric times");
}

#[test]
fn both_shoes_must_start_on_guideway() {
    // zeta_r + d = 8 = l_g, then beyond it.
    for v in [4.3, 5.0] {
        expect_rule(with("zeta_r", v), "zeta_r", v, "< l_g");
    }
    // A guideway no longer than the shoe spacing.
    let p = Params {
        l_g: 3.7,
        ..Params::default()
    };
    expect_rule(p, "zeta_r", 0.1, "< l_g");
    expect_ok(&with("zeta_r", 2.0), "zeta_r = 2.0");
}

#[test]
fn zeta_f_must_match_geometry() {
    // Expected l_g - d - zeta_r = 4.2.
    for v in [4.0, 4.3, 0.0, -4.2] {
        expect_rule(with("zeta_f", v), "zeta_f", v, "l_g - d - zeta_r");
    }
    let p = Params::default();
    let consistent = p.l_g - p.d - p.zeta_r;
    expect_ok(&with("zeta_f", consistent), "zeta_f = l_g - d - zeta_r");
    expect_ok(&with("zeta_f", 4.2), "zeta_f = 4.2 (literal)");
    assert_eq!(with("zeta_f", consistent).zeta_f(), p.zeta_f());
}

#[test]
fn thrust_must_exceed_weight_along_guideway() {
    let p = Params::default();
    let weight = p.m_v() * p.g * p.theta_e.sin();
    for v in [weight, 0.5 * weight, 1000.0] {
        expect_rule(with("p_max", v), "p_max", v, "m_v g sin(theta_e)");
    }
    // Just above the weight the plateau acceleration is ~0 and the vehicle, still sliding
    // back at t_b, slides ~6e6 m before it turns (Kinematics::min_zeta): the slide-back rule
    // rejects it. At 2.5x the weight it slides back 5 mm during the ramp (closed form
    // P t^3/(6 t_b m) - g sin t^2/2 at t* = 0.08 s), inside zeta_r = 0.1 m.
    expect_rule(
        with("p_max", weight * (1.0 + 1e-9)),
        "zeta_r",
        0.1,
        "slides back",
    );
    expect_ok(&with("p_max", 2.5 * weight), "p_max = 2.5 x weight");
    // Steeper guideway, same thrust: weight component 1600 * 9.81 * sin(1.5) = 15.66 kN.
    let steep = Params {
        theta_e: 1.5,
        p_max: 1.5e4,
        ..Params::default()
    };
    expect_rule(steep, "p_max", 15000, "exceed");
}

#[test]
fn zero_modes_need_a_truly_rigid_body() {
    let p = Params {
        n_v: 0,
        ..Params::default()
    };
    expect_rule(p, "n_v", 0, "rigid_vehicle");
    let p = Params {
        n_v: 0,
        rigid_vehicle: true,
        ..Params::default()
    };
    expect_ok(&p, "n_v = 0 with rigid_vehicle");

    let p = Params {
        n_g: 0,
        ..Params::default()
    };
    expect_rule(p, "n_g", 0, "rigid_guideway");
    let p = Params {
        n_g: 0,
        rigid_guideway: true,
        ..Params::default()
    };
    expect_ok(&p, "n_g = 0 with rigid_guideway");

    let p = Params {
        n_v: 0,
        n_g: 0,
        rigid_vehicle: true,
        rigid_guideway: true,
        ..Params::default()
    };
    expect_ok(&p, "no modes at all, both truly rigid");
}

#[test]
fn mode_count_is_bounded() {
    let p = Params {
        n_v: MAX_MODES + 1,
        ..Params::default()
    };
    expect_rule(p, "n_v", MAX_MODES + 1, &format!("at most {MAX_MODES}"));
    let p = Params {
        n_g: MAX_MODES + 1,
        ..Params::default()
    };
    expect_rule(p, "n_g", MAX_MODES + 1, &format!("at most {MAX_MODES}"));
    let p = Params {
        n_v: MAX_MODES,
        n_g: MAX_MODES,
        ..Params::default()
    };
    expect_ok(&p, "MAX_MODES modes");
    // The count of a truly rigid body is ignored.
    let p = Params {
        n_v: MAX_MODES + 1,
        rigid_vehicle: true,
        n_g: MAX_MODES + 1,
        rigid_guideway: true,
        ..Params::default()
    };
    expect_ok(&p, "too many modes on truly rigid bodies");
}

#[test]
fn output_spacing_must_be_positive() {
    for v in [0.0, -1e-4] {
        expect_rule(with("output_dt", v), "output_dt", v, "must be > 0");
    }
}

#[test]
fn output_grid_must_fit_the_sample_limit() {
    // t_R = 0.6876 s for Table 1 (published, Sec. 3.3; Kinematics); the grid holds
    // ceil(t_R / dt) + 3 samples (t_F and t_R added), at most MAX_SAMPLES = 2e7: dt = 1e-7 gives
    // 6.9e6 (accepted), 1e-8 gives 6.9e7 and 5e-324 (the smallest positive f64) inf (refused
    // by validate, as by takeoff and simulate before any work, which expect_rule checks).
    expect_ok(&with("output_dt", 1e-7), "output_dt = 1e-7");
    for dt in [1e-8, 1e-300, 5e-324] {
        let e = expect_rule(with("output_dt", dt), "output_dt", dt, "at most 20000000");
        assert!(e.rule.contains("up to t_R = 0.6876"), "{e}");
    }
    let e = expect_field(with("output_dt", 5e-324), "output_dt");
    assert_eq!(e.value, "5e-324");
    assert!(e.rule.starts_with("gives inf samples"), "{e}");
    // t_R = 0.687626691478104 s (Kinematics, Table 1): ceil(t_R / 1e-8) + 3 = 68762670 + 3.
    let e = expect_field(with("output_dt", 1e-8), "output_dt");
    assert!(e.rule.starts_with("gives 68762673 samples"), "{e}");
}

#[test]
fn relative_tolerance_must_lie_in_unit_interval() {
    for v in [0.0, -1e-6, 1.0, 2.0] {
        expect_rule(with("solver.rtol", v), "solver.rtol", v, "(0, 1)");
    }
}

#[test]
fn relative_tolerance_must_not_be_below_round_off() {
    for v in [1e-14, 1e-300] {
        expect_rule(with("solver.rtol", v), "solver.rtol", v, ">= 1e-13");
    }
    expect_ok(&with("solver.rtol", 1e-13), "rtol = 1e-13");
    expect_ok(&with("solver.rtol", 0.5), "rtol = 0.5");
}

#[test]
fn absolute_tolerance_must_be_positive() {
    for v in [0.0, -1e-8] {
        expect_rule(with("solver.atol", v), "solver.atol", v, "must be > 0");
    }
}

#[test]
fn step_budget_must_be_at_least_one() {
    let mut p = Params::default();
    p.solver.max_steps = 0;
    expect_rule(p, "solver.max_steps", 0, ">= 1");
    let mut p = Params::default();
    p.solver.max_steps = 1;
    expect_ok(&p, "max_steps = 1");
}

#[test]
fn baumgarte_rate_must_be_non_negative() {
    for v in [-1.0, -1e-12] {
        expect_rule(with("solver.baumgarte", v), "solver.baumgarte", v, ">= 0");
    }
    expect_ok(&with("solver.baumgarte", 50.0), "baumgarte = 50");
}

#[test]
fn damped_mode_horizon_must_be_finite_and_non_negative() {
    for v in [-1.0, -1e-12, f64::NAN, f64::INFINITY] {
        let mut p = Params::default();
        p.solver.damped_mode_horizon = v;
        let rule = if v.is_finite() { ">= 0" } else { "finite" };
        expect_rule(p, "solver.damped_mode_horizon", v, rule);
    }
    let mut p = Params::default();
    p.solver.damped_mode_horizon = 0.17;
    expect_ok(&p, "damped_mode_horizon = 0.17");
}

#[test]
fn display_names_field_value_and_rule() {
    let e = expect_field(with("xi_g", 1.0), "xi_g");
    let msg = e.to_string();
    assert_eq!(e.value, "1");
    assert_eq!(msg, format!("invalid parameter `xi_g` = 1: {}", e.rule));
    assert!(msg.contains("must"), "{msg}");

    let mut p = Params::default();
    p.solver.rtol = 1e-14;
    let msg = expect_field(p, "solver.rtol").to_string();
    // Shortest round-trip form: 1e-14, not `Display`'s 0.00000000000001.
    assert!(!msg.contains("0.00000000000001"), "{msg}");
    for part in ["`solver.rtol` = 1e-14", "must"] {
        assert!(msg.contains(part), "got {msg:?}, expected {part:?} in it");
    }

    let msg = expect_field(with("d_r", -0.1), "d_r").to_string();
    for part in ["`d_r`", "-0.1", "must", "rear shoe"] {
        assert!(msg.contains(part), "got {msg:?}, expected {part:?} in it");
    }
}

#[test]
fn first_broken_rule_wins_and_fixing_it_reveals_the_next() {
    let p = Params {
        e_v_i_v: f64::NAN,
        l_v: -1.0,
        ..Params::default()
    };
    expect_field(p.clone(), "e_v_i_v");
    let p = Params {
        e_v_i_v: 1.2e7,
        ..p
    };
    expect_field(p, "l_v");
}

#[test]
fn numbers_in_errors_are_short() {
    // Extreme values in every f64 field: whatever rule they break, the message writes each
    // number in shortest round-trip form, so no run of digits is longer than 21 (17
    // significant digits after the 4 zeros of 0.0000ddd, the longest plain form); Display
    // would write 1e308 with 309 digits and 5e-324 with 323 zeros.
    let longest_digit_run = |s: &str| {
        s.split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0)
    };
    let mut refused = 0;
    for (field, _) in F64_FIELDS {
        for v in [
            1e308,
            -1e308,
            f64::MAX,
            5e-324,
            -5e-324,
            1.2345678901234567e-300,
        ] {
            let Err(e) = with(field, v).validate() else {
                continue;
            };
            refused += 1;
            let msg = e.to_string();
            assert!(longest_digit_run(&msg) <= 21, "{field} = {v:e}: {msg}");
        }
    }
    // 95 of the 132 combinations break a rule (counted with the rules as they are); the
    // others are valid sets (huge rigidities, a tiny positive d_r, j, g or atol, ...).
    assert!(refused >= 95, "only {refused} refused");
    // The value itself, and a number inside the rule.
    let e = expect_field(with("xi_v", 1e308), "xi_v");
    assert_eq!(e.value, "1e308");
    let e = expect_field(with("zeta_r", 1e300), "zeta_r");
    assert!(
        e.rule.contains("zeta_r + d = 1e300 must be < l_g = 8"),
        "{e}"
    );
}

/// The take-off values compared between launches, with names for the messages.
fn takeoff_values(p: &Params) -> [(&'static str, f64); 7] {
    let s = takeoff(p).unwrap_or_else(|e| panic!("d = {}: {e}", p.d));
    [
        ("theta_deg", s.theta_deg()),
        ("theta_dot_deg", s.theta_dot_deg()),
        ("w_cg(t_R)", s.at_t_r.w_cg),
        ("t_F", s.t_f),
        ("t_R", s.t_r),
        ("min lambda_1", s.min_lambda_1.value),
        ("max lambda_2", s.max_lambda_2.value),
    ]
}

#[test]
fn shoes_at_the_vehicle_ends_launch() {
    // d = L_v = 4 m, d_R = 0: the shoes at x = 0 and x = L_v of the free-free modes. Every
    // model runs and gives finite take-off values.
    let ends = Params {
        d: 4.0,
        ..Params::default()
    };
    for model in [
        Model::ElasticElastic,
        Model::RigidElastic,
        Model::RigidRigid,
        Model::YaoZhang,
    ] {
        for rigid in [Rigid::Pseudo, Rigid::True] {
            let p = ends.clone().with_model(model, rigid);
            for (what, v) in takeoff_values(&p) {
                assert!(v.is_finite(), "{model:?} {rigid:?}: {what} = {v}");
            }
        }
    }
    let sol = simulate(&ends).expect("d = l_v launches");
    assert!(sol
        .history
        .iter()
        .all(|s| s.theta.is_finite() && s.lambda_1.is_finite()));

    // Continuity at the end: moving both shoes 0.5e-9 m inwards (d = L_v - 1e-9, d_R =
    // 0.5e-9) changes the take-off values by what their slope in d gives, ~1.3e-9 deg in
    // theta (the slope is ~1.3 deg/m, measured from d = L_v - 1e-3; the integrator takes the
    // same 689 steps for both). Measured relative changes: 6.5e-10 (theta), 3.0e-10 (rate),
    // 3.8e-9 (min lambda_1, the most sensitive). Tolerance 1e-8 relative: above those, and
    // 100x below the integration tolerance rtol = 1e-6, so that anything special about
    // evaluating the modes exactly at the ends would show.
    let inside = Params {
        d: 4.0 - 1e-9,
        ..Params::default()
    };
    // 4 - 1e-9 is rounded to the f64 grid of 8.9e-16 there.
    assert!(
        (inside.d_r() - 0.5e-9).abs() < 1e-15,
        "d_R = {:e}",
        inside.d_r()
    );
    // And the round-off slack (front_shoe_round_off_slack): both shoes moved 8.9e-16 m
    // forwards, the front one 1 ulp beyond the end, gives the same values (same tolerance;
    // measured: at most 5.8e-12 relative).
    let beyond = Params {
        d: 4.0,
        d_r: Some(8.9e-16),
        ..Params::default()
    };
    let at_ends = takeoff_values(&ends);
    for (other, how) in [(&inside, "d = l_v - 1e-9"), (&beyond, "d_r = 8.9e-16")] {
        for ((what, v), (_, near)) in at_ends.into_iter().zip(takeoff_values(other)) {
            let tol = 1e-8 * v.abs();
            assert!(
                (v - near).abs() <= tol,
                "{what}: {v} at d = l_v, {near} at {how} (tol {tol:e})"
            );
        }
    }
}

fn with_curve(points: Vec<[f64; 2]>) -> Params {
    Params {
        thrust_curve: Some(tipoff::ThrustCurve { points }.into()),
        ..Params::default()
    }
}

/// The rules of a thrust curve, each naming the point (from 0) and the value.
#[test]
fn thrust_curve_rules() {
    let ok = vec![[0.0, 0.0], [0.1, 7.0e4], [2.0, 7.0e4]];
    expect_ok(&with_curve(ok.clone()), "the ramp as a curve");
    expect_rule(
        with_curve(vec![[0.0, 7.0e4]]),
        "thrust_curve",
        1usize,
        "at least 2 points",
    );
    expect_rule(
        with_curve(vec![[0.01, 0.0], [0.1, 7.0e4], [2.0, 7.0e4]]),
        "thrust_curve",
        0.01,
        "point 0: the curve must start at t = 0",
    );
    expect_rule(
        with_curve(vec![[0.0, 0.0], [0.1, 7.0e4], [0.1, 7.0e4]]),
        "thrust_curve",
        0.1,
        "point 2: times must increase",
    );
    expect_rule(
        with_curve(vec![[0.0, 0.0], [0.1, 7.0e4], [0.05, 7.0e4]]),
        "thrust_curve",
        0.05,
        "point 2: times must increase",
    );
    expect_rule(
        with_curve(vec![[0.0, 0.0], [0.1, -1.0], [2.0, 7.0e4]]),
        "thrust_curve",
        -1.0,
        "point 1: the thrust must be >= 0",
    );
    expect_rule(
        with_curve(vec![[0.0, 0.0], [f64::NAN, 1.0], [2.0, 7.0e4]]),
        "thrust_curve",
        f64::NAN,
        "point 1: the time must be a finite",
    );
    expect_rule(
        with_curve(vec![[0.0, 0.0], [0.1, f64::INFINITY]]),
        "thrust_curve",
        f64::INFINITY,
        "point 1: the thrust must be a finite",
    );
    // m_v g sin(theta_e) = 1600 * 9.81 * sin(0.5) = 7525.06 N (Table 1).
    let weight = 1600.0 * 9.81 * 0.5_f64.sin();
    expect_rule(
        with_curve(vec![[0.0, 0.0], [1.0, 7000.0], [5.0, 7000.0]]),
        "thrust_curve",
        7000.0,
        "the thrust curve's peak must exceed the weight component",
    );
    expect_rule(
        with_curve(vec![[0.0, weight], [5.0, weight]]),
        "thrust_curve",
        weight,
        "must exceed",
    );
    // A motor that burns out at 0.2 s at 20 kN: 0.2 s at 20000/1600 - 9.81 sin(0.5) = 7.80
    // m/s^2 gives 1.56 m/s, which coasts 0.26 m against 4.70 m/s^2: 0.41 m in all, short of
    // zeta_F - zeta_R = 4.1 m.
    expect_rule(
        with_curve(vec![[0.0, 2.0e4], [0.2, 2.0e4]]),
        "thrust_curve",
        0.2,
        "burns out at t = 0.2 s",
    );
}

/// The thrust factor scales the ramp or the curve; it must be > 0 and finite, and the scaled
/// thrust must exceed the weight; the heading lies in [0, 2 pi).
#[test]
fn thrust_scale_and_heading_rules() {
    for v in [0.0, -1.0] {
        expect_rule(
            Params {
                thrust_scale: v,
                ..Params::default()
            },
            "thrust_scale",
            v,
            "must be > 0",
        );
    }
    expect_rule(
        Params {
            thrust_scale: f64::NAN,
            ..Params::default()
        },
        "thrust_scale",
        f64::NAN,
        "finite",
    );
    // 7e4 * 0.1 = 7000 N < 7525 N.
    expect_rule(
        Params {
            thrust_scale: 0.1,
            ..Params::default()
        },
        "p_max",
        7.0e4,
        "times thrust_scale = 0.1: 7000 N",
    );
    expect_ok(
        &Params {
            thrust_scale: 1.2,
            ..Params::default()
        },
        "scaled up",
    );
    for v in [-0.1, std::f64::consts::TAU, 7.0] {
        expect_rule(
            Params {
                heading: v,
                ..Params::default()
            },
            "heading",
            v,
            "[0, 2 pi)",
        );
    }
    expect_ok(
        &Params {
            heading: 1.5,
            rail_stop: true,
            ..Params::default()
        },
        "heading, rail stop",
    );
}

/// Resting shoes: the restitution lies in [0, 1], the chattering speed is >= 0,
/// both finite; the thrust offset is any finite number.
#[test]
fn restitution_chatter_speed_and_thrust_offset_rules() {
    for v in [-0.1, 1.5] {
        expect_rule(
            Params {
                restitution: v,
                ..Params::default()
            },
            "restitution",
            v,
            "[0, 1]",
        );
    }
    for (field, p) in [
        (
            "restitution",
            Params {
                restitution: f64::NAN,
                ..Params::default()
            },
        ),
        (
            "thrust_offset",
            Params {
                thrust_offset: f64::INFINITY,
                ..Params::default()
            },
        ),
    ] {
        expect_rule(
            p,
            field,
            if field == "restitution" {
                f64::NAN
            } else {
                f64::INFINITY
            },
            "finite",
        );
    }
    let mut p = Params::default();
    p.solver.chatter_speed = -1e-3;
    expect_rule(p, "solver.chatter_speed", -1e-3, ">= 0");
    let mut p = Params::default();
    p.solver.chatter_speed = f64::NAN;
    expect_rule(p, "solver.chatter_speed", f64::NAN, "finite");
    for e in [0.0, 0.7, 1.0] {
        expect_ok(
            &Params {
                restitution: e,
                shoes: tipoff::Shoes::RESTING,
                thrust_offset: -0.2,
                ..Params::default()
            },
            "resting shoes",
        );
    }
}
