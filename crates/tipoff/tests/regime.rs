//! The validity regime end to end: launches outside the linear model's assumptions are
//! `SolveError::OutOfRegime`, naming the check, the value, the limit and the instant, and a
//! NaN never comes back as a result.
//!
//! The parameter sets come from random probing over wide ranges; the hand estimates in the comments use the simply supported beam under a central load `P`:
//! `w_max = P L^3 / (48 E I)`, support slope `P L^2 / (16 E I)`.

use tipoff::regime::{Beam, Check, Instant};
use tipoff::{simulate, takeoff, Params, Phase, Regime, SolveError};

/// A design whose launch computes NaN pitch outputs (an arcsine argument beyond 1): it must be
/// out of regime, never `ok`. Guideway E I = 3.7e5 N m^2 over 13.1 m carrying a 3 660 kg
/// vehicle: `P L^2 / (16 E I)` with `P = m_v g cos(theta_E)` = 31 kN gives a support slope
/// near 0.9 rad, far past 0.15.
fn nan_pitch_design() -> Params {
    Params {
        e_v_i_v: 121392.0,
        e_g_i_g: 372190.0,
        rho_v_a_v: 937.136,
        rho_g_a_g: 24.1069,
        xi_v: 0.0191771,
        xi_g: 0.015569,
        l_g: 13.1137,
        d: 2.38007,
        r1_d: 1.0598,
        theta_e: 0.510845,
        t_b: 0.0762325,
        p_max: 170091.0,
        n_v: 16,
        n_g: 18,
        ..Params::default()
    }
}

/// Designs whose launches fail outside the regime: (a) step budget, (b) static equilibrium,
/// (c) error-test failures.
fn failing_designs() -> [(&'static str, Params); 3] {
    [
        (
            "a (step budget)",
            Params {
                e_v_i_v: 10326500.0,
                e_g_i_g: 116025.0,
                rho_v_a_v: 917.75,
                rho_g_a_g: 63.4741,
                xi_v: 0.0264526,
                xi_g: 0.0582186,
                l_g: 11.5785,
                d: 1.82583,
                r1_d: 0.891246,
                theta_e: 1.01113,
                t_b: 0.0499844,
                p_max: 102451.0,
                n_v: 10,
                n_g: 18,
                ..Params::default()
            },
        ),
        (
            "b (equilibrium)",
            Params {
                e_v_i_v: 11009700.0,
                e_g_i_g: 145492.0,
                rho_v_a_v: 915.183,
                rho_g_a_g: 86.7234,
                xi_v: 0.0267662,
                xi_g: 0.0492327,
                l_g: 6.90114,
                d: 3.01685,
                r1_d: 2.9957,
                theta_e: 0.944171,
                t_b: 0.211943,
                p_max: 47453.6,
                n_v: 1,
                n_g: 3,
                ..Params::default()
            },
        ),
        (
            "c (error-test failures)",
            Params {
                e_v_i_v: 45215400.0,
                e_g_i_g: 175672.0,
                rho_v_a_v: 546.904,
                rho_g_a_g: 926.729,
                xi_v: 0.0185215,
                xi_g: 0.00257653,
                l_g: 12.3806,
                d: 1.70197,
                r1_d: 1.47559,
                theta_e: 0.842113,
                t_b: 0.262522,
                p_max: 124410.0,
                n_v: 10,
                n_g: 2,
                ..Params::default()
            },
        ),
    ]
}

fn out_of_regime(r: Result<impl std::fmt::Debug, SolveError>, name: &str) -> tipoff::OutOfRegime {
    match r {
        Err(SolveError::OutOfRegime(o)) => *o,
        other => panic!("{name}: expected out of regime, got {other:?}"),
    }
}

#[test]
fn nan_pitch_design_is_out_of_regime_from_its_static_sag() {
    let p = nan_pitch_design();
    for o in [
        out_of_regime(takeoff(&p), "takeoff"),
        out_of_regime(simulate(&p).map(|s| s.summary), "simulate"),
    ] {
        let v = &o.violation;
        assert_eq!(v.check, Check::Slope(Beam::Guideway), "{v}");
        assert_eq!(v.at, Instant::StaticEquilibrium, "{v}");
        assert!(v.value > 0.15 && v.limit == 0.15, "{v}");
        // Nothing was integrated: no values to look at.
        assert!(o.summary.is_none() && o.history.is_empty());
        let text = SolveError::OutOfRegime(Box::new(o.clone())).to_string();
        assert!(
            text.starts_with("out of regime: guideway elastic slope"),
            "{text}"
        );
        assert!(!text.contains("NaN"), "{text}");
    }
}

/// All three failure classes start outside the regime: the static sag alone (the first
/// fixed-point iterate, lever-rule shoe loads) breaks the slope limit, so the launch is not
/// integrated and no step budget is spent. (c): P = 2 190 kg g cos(0.84) = 14.3 kN on
/// E I = 1.76e5 over 12.4 m: support slope about 0.8 rad by the central-load formula.
#[test]
fn failing_designs_are_out_of_regime_before_integration() {
    for (name, p) in failing_designs() {
        let o = out_of_regime(takeoff(&p), name);
        let v = &o.violation;
        assert_eq!(v.at, Instant::StaticEquilibrium, "{name}: {v}");
        assert!(
            matches!(
                v.check,
                Check::Slope(_) | Check::Deflection(_) | Check::StaticPitch
            ),
            "{name}: {v}"
        );
        assert!(v.value > v.limit, "{name}: {v}");
        assert!(o.summary.is_none(), "{name}");
    }
}

/// Only the arcsine's domain checked: the NaN-pitch design must still never give `Ok` with a
/// non-finite output; its guideway chord arcsine (or a non-finite output) is reported.
#[test]
fn without_limits_a_nan_is_still_never_a_result() {
    let p = Params {
        regime: Regime::unchecked(),
        ..nan_pitch_design()
    };
    let o = out_of_regime(takeoff(&p), "unchecked");
    assert!(
        matches!(
            o.violation.check,
            Check::PitchArcsine | Check::GuidewayArcsine | Check::NonFinite
        ),
        "{}",
        o.violation
    );
}

/// A violation during the launch: the short guideway of Fig. 13 (L_g = 4 m, EI01: vehicle
/// 1.2e6, guideway 1.2e7) pitches to 11.7 deg in tip-off (results/guideway_length), inside the
/// default 15 deg; with a 10 deg limit it is out of regime in the tip-off phase, and the
/// launch went on to t_R, so its values are there to look at, finite.
#[test]
fn a_pitch_beyond_the_limit_in_tip_off_keeps_the_values() {
    let base = Params {
        l_g: 4.0,
        e_v_i_v: 1.2e6,
        e_g_i_g: 1.2e7,
        ..Params::default()
    };
    let ok = takeoff(&base).expect("inside the default regime");
    let max = ok.max_abs_theta.value.to_degrees();
    assert!(max > 10.0 && max < 15.0, "max |theta| {max} deg");
    let p = Params {
        regime: Regime {
            max_abs_theta: 10f64.to_radians(),
            ..Regime::default()
        },
        ..base
    };
    let o = out_of_regime(takeoff(&p), "10 deg");
    let v = &o.violation;
    assert_eq!(v.check, Check::Pitch, "{v}");
    match v.at {
        Instant::Step { t, phase } => {
            assert_eq!(phase, Phase::TipOff, "{v}");
            assert!(t > ok.t_f && t <= ok.t_r, "{v}");
        }
        _ => panic!("{v}"),
    }
    let s = o.summary.expect("the launch went on to t_R");
    // The same launch: the regime only labels it.
    assert_eq!(format!("{s:?}"), format!("{ok:?}"));
    let text = v.to_string();
    assert!(
        text.contains("exceeds regime.max_abs_theta = 0.17453292519943295 rad = 10.00 deg"),
        "{text}"
    );
}

/// Table 1 (Case 3) is well inside every limit, and so are the pseudo-rigid cases.
#[test]
fn the_paper_cases_are_inside_the_regime() {
    for p in [Params::case3(), Params::case2(), Params::case1()] {
        takeoff(&p).unwrap();
    }
}

/// A step budget exhausted by a small `solver.max_steps` says so (and does not blame the
/// problem's stiffness). Case 3 takes ~570 steps; 5 run out at t ~ 5e-6 s with steps
/// near the 1e-6 s start, so ~1e5 more steps of that size are "needed": not a collapse.
#[test]
fn a_small_step_budget_is_named_as_such() {
    let mut p = Params::case3();
    p.solver.max_steps = 5;
    let e = takeoff(&p).unwrap_err();
    assert!(
        matches!(e, SolveError::StepBudget { max_steps: 5, .. }),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with("step budget solver.max_steps = 5 exhausted at t = ")
            && text.contains("raise solver.max_steps")
            && !text.contains("stiffer"),
        "{text}"
    );
}
