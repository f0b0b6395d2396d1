//! Acceptance tests against the paper (Chou, Cheng & Huang 2013) and against identities of
//! the model. Every expected number names its source; every tolerance says why.

use tipoff::reference::{CASE3_EE, CASE3_RR, T_F, T_R};
use tipoff::{
    simulate, takeoff, Method, Model, Params, Phase, PivotTerm, Rigid, SolverOptions, Summary,
    TimeConvention,
};

fn rel_diff(got: f64, expected: f64) -> f64 {
    (got - expected).abs() / expected.abs()
}

fn assert_rel(got: f64, expected: f64, tol: f64, what: &str) {
    let r = rel_diff(got, expected);
    assert!(
        r <= tol,
        "{what}: got {got}, expected {expected}, relative difference {r:.3e} > {tol:.1e}"
    );
}

fn assert_abs(got: f64, expected: f64, tol: f64, what: &str) {
    let d = (got - expected).abs();
    assert!(
        d <= tol,
        "{what}: got {got}, expected {expected}, difference {d:.3e} > {tol:.1e}"
    );
}

fn run(p: &Params) -> Summary {
    takeoff(p).unwrap_or_else(|e| panic!("launch failed: {e}"))
}

/// `p` solved tightly, the reference of the force tests: rtol 1e-10, atol 1e-12 with the same
/// method, and a step budget for it (up to ~15 000 steps on the pseudo-rigid launches here).
fn tight(p: &Params) -> Params {
    Params {
        solver: SolverOptions {
            rtol: 1e-10,
            atol: 1e-12,
            max_steps: 2_000_000,
            ..p.solver.clone()
        },
        ..p.clone()
    }
}

/// Sec. 3.3: t_F = 0.5136 s, t_R = 0.6876 s, printed to 1e-4 s (half a unit of rounding).
#[test]
fn case3_switch_times() {
    let s = run(&Params::case3());
    assert_abs(s.t_f, T_F, 0.5e-4, "t_F");
    assert_abs(s.t_r, T_R, 0.5e-4, "t_R");
}

/// Sec. 3.3, E.E. at t_R: -2.3622 deg, -27.914 deg/s. Tolerance 1 %: docs/MODEL.md (reproduced to ~0.5 % with the unstated inputs J, d_R at their defaults; a
/// 0.012 deg angle bias is unexplained).
#[test]
fn case3_elastic_elastic_matches_paper() {
    let s = run(&Params::case3());
    println!(
        "E.E.: theta {:.5} deg (paper {}), rate {:.4} deg/s (paper {})",
        s.theta_deg(),
        CASE3_EE.theta_deg,
        s.theta_dot_deg(),
        CASE3_EE.theta_dot_deg
    );
    assert_rel(s.theta_deg(), CASE3_EE.theta_deg, 0.01, "theta(t_R)");
    assert_rel(
        s.theta_dot_deg(),
        CASE3_EE.theta_dot_deg,
        0.01,
        "theta'(t_R)",
    );
}

/// Sec. 3.3, R.R. at t_R: -2.5546 deg, -30.410 deg/s, the Yao & Zhang rigid model (full pivot
/// term, truly rigid bodies). Tolerance 0.5 % (the acceptance tolerance; docs/MODEL.md reports ~0.1 %).
#[test]
fn yao_zhang_rigid_rigid_matches_paper() {
    let s = run(&Params::case3().with_model(Model::YaoZhang, Rigid::True));
    println!(
        "Yao & Zhang R.R.: theta {:.5} deg (paper {}), rate {:.4} deg/s (paper {})",
        s.theta_deg(),
        CASE3_RR.theta_deg,
        s.theta_dot_deg(),
        CASE3_RR.theta_dot_deg
    );
    assert_rel(s.theta_deg(), CASE3_RR.theta_deg, 0.005, "theta(t_R)");
    assert_rel(
        s.theta_dot_deg(),
        CASE3_RR.theta_dot_deg,
        0.005,
        "theta'(t_R)",
    );
}

/// The truly rigid R.R. tip-off is a one-degree-of-freedom pivot about the rear shoe. With
/// `y_r = r_1 d sin(theta)` (rear shoe on a rigid rail) Eqs. 2.21b,c give
/// `(J + m (r_1 d)^2 cos^2) theta'' = -m g cos(theta_E) r_1 d cos + m (r_1 d)^2 sin cos theta'^2 + T sin`
/// with `T = P r_1 d` (full) or `m g sin(theta_E) r_1 d` (printed). Integrated here
/// independently with classical RK4 (10^5 steps: truncation error ~ (h/T)^4 ~ 1e-12). The
/// launch runs at rtol 1e-9 so that both integrations are accurate to ~1e-8; the bound 1e-6
/// relative then tests the equations (index reduction, phases, pivot terms), not a tolerance.
#[test]
fn rigid_rigid_equals_independent_pivot_integration() {
    for model in [Model::RigidRigid, Model::YaoZhang] {
        let mut p = Params::case3().with_model(model, Rigid::True);
        p.solver.rtol = 1e-9;
        p.solver.atol = 1e-11;
        let s = run(&p);
        let m = p.m_v();
        let l = p.r1_d;
        let j = p.j();
        let k = tipoff::Kinematics::new(&p);
        let moment = |t: f64, th: f64| match p.pivot {
            tipoff::PivotTerm::Full => k.thrust(t) * l * th.sin(),
            tipoff::PivotTerm::Printed => m * p.g * p.theta_e.sin() * l * th.sin(),
        };
        let f = |t: f64, th: f64, w: f64| {
            let (sn, cs) = th.sin_cos();
            (-m * p.g * p.theta_e.cos() * l * cs + m * l * l * sn * cs * w * w + moment(t, th))
                / (j + m * l * l * cs * cs)
        };
        let n = 100_000;
        let h = (k.t_r() - k.t_f()) / n as f64;
        let (mut t, mut th, mut w) = (k.t_f(), 0.0_f64, 0.0_f64);
        for _ in 0..n {
            let k1 = (w, f(t, th, w));
            let k2 = (
                w + 0.5 * h * k1.1,
                f(t + 0.5 * h, th + 0.5 * h * k1.0, w + 0.5 * h * k1.1),
            );
            let k3 = (
                w + 0.5 * h * k2.1,
                f(t + 0.5 * h, th + 0.5 * h * k2.0, w + 0.5 * h * k2.1),
            );
            let k4 = (w + h * k3.1, f(t + h, th + h * k3.0, w + h * k3.1));
            th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            w += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            t += h;
        }
        println!(
            "{model:?}: theta {} vs {}, rate {} vs {}",
            s.at_t_r.theta, th, s.at_t_r.theta_dot, w
        );
        assert_rel(s.at_t_r.theta, th, 1e-6, "theta(t_R)");
        assert_rel(s.at_t_r.theta_dot, w, 1e-6, "theta'(t_R)");
        // Two-shoe phase of R.R.: both shoes on a rigid rail, so the pitch is identically zero
        // (Sec. 3.1); the only deviation is constraint drift, bounded by the integrator error.
        assert_abs(s.at_t_f.theta, 0.0, 1e-12, "theta(t_F) of R.R.");
    }
}

/// Sec. 3.1/3.3: the R.R. two-shoe phase has zero pitch, also with the paper's pseudo-rigid
/// bodies (EI = 1.2e15): the static sag under 1.6 t is ~1e-12 m, so the physical pitch is
/// < 1e-9 rad. The integrator error of the pseudo-rigid modes comes on top: with TrBdf2 at
/// rtol 1e-9 it is measured at ~1e-8 rad; the bound is 1e-7 rad (0.2 % of the take-off pitch).
#[test]
fn pseudo_rigid_rigid_two_shoe_pitch_is_zero() {
    let p = Params {
        solver: SolverOptions {
            method: Method::TrBdf2,
            rtol: 1e-9,
            atol: 1e-11,
            ..SolverOptions::default()
        },
        ..Params::case1()
    };
    let sol = simulate(&p).expect("Case 1 runs");
    let max_two_shoe = sol
        .history
        .iter()
        .filter(|s| s.phase == Phase::TwoShoe)
        .fold(0.0_f64, |m, s| m.max(s.theta.abs()));
    println!("max |theta| in the two-shoe phase: {max_two_shoe:e} rad");
    assert!(
        max_two_shoe < 1e-7,
        "max |theta| in two-shoe phase = {max_two_shoe:e} rad"
    );
}

/// The shoe forces the summary reads off the dense output, on the pseudo-rigid R.R. (Case 1)
/// at the default settings. In the two-shoe phase rigid bodies carry their weight across the
/// rail by the lever rule (the thrust is along the rail; the pivot moment vanishes at
/// `theta_r = 0`): `lambda_1 = m_v g cos(theta_E) r_2`, `lambda_2 = m_v g cos(theta_E) r_1`
/// (4467.417 N, 9307.119 N); the pseudo-rigid bodies' static sag (~1e-12 m) and the guideway
/// modes' response to the moving load change that by < 1e-7 relative (a solve at rtol 1e-10:
/// 4467.4173 N, 9307.1186 N). The largest rear and the smallest and largest front force fall in
/// the two-shoe phase. Their error is what the integrators' force check allows,
/// `FORCE_TOL_FACTOR rtol (|lambda| + m_v g)` = 1e-4 (|lambda| + 15 696 N) (`esdirk.rs`):
/// measured 1.2, 1.8 and 1.5 N against 2.0, 2.5 and 2.5 N. Without the check the stiff
/// modes' Hermite error puts them 7 400-13 600 N off (`crates/tipoff/benches/README.md`).
///
/// The same with a coarse output grid (`output_dt` = 0.01 s, 0.005 s: 51 and 103 two-shoe
/// grid points), whose points fall in long steps: the grid's forces are the dense output's
/// all the same, to the same tolerance (review of session 14: the force check in the steps
/// holding a grid point, or near a zero, put `max lambda_2` 8.5 N = 3.4x the tolerance off
/// (9 315.6 N) and `min lambda_2` 2.6 N (9 304.5 N) at 0.01 s, `max lambda_2` 7.3 N off
/// (9 314.4 N) at 0.005 s; the check in every step: 1.4 N, 1.1 N and 1.4 N).
#[test]
fn pseudo_rigid_shoe_forces_follow_the_lever_rule() {
    for dt in [Params::case1().output_dt, 1e-2, 5e-3] {
        let p = Params {
            output_dt: dt,
            ..Params::case1()
        };
        let s = run(&p);
        let w_n = p.m_v() * p.g * p.theta_e.cos();
        let r_1 = p.r1_d / p.d;
        let (rear, front) = (w_n * (1.0 - r_1), w_n * r_1);
        let tol = |lambda: f64| 1e-4 * (lambda + p.m_v() * 9.81);
        for (what, got, expected) in [
            ("max lambda_1", s.max_lambda_1.value, rear),
            ("min lambda_2", s.min_lambda_2.value, front),
            ("max lambda_2", s.max_lambda_2.value, front),
        ] {
            println!("output_dt {dt}: {what}: {got} N, lever rule {expected} N");
            assert_abs(
                got,
                expected,
                tol(expected),
                &format!("output_dt {dt}: {what}"),
            );
        }
        assert!(
            s.max_lambda_1.t < s.t_f && s.min_lambda_2.t < s.t_f,
            "the extrema are the two-shoe phase's"
        );
    }
}

/// Case 1's full history of shoe forces (every output grid point, both phases) within the
/// force check's tolerance 1e-4 (|lambda| + m_v g) (`esdirk.rs`) of the same launch at
/// rtol 1e-10, atol 1e-12 (same grid; its own force error, 1e-8 relative, negligible).
/// Measured with the check in every step: 0.71x the tolerance at worst (two-shoe phase),
/// 0.62x in the tip-off phase. Checking it only in the steps holding a grid point, or near
/// a zero (review of session 14): 17x in the tip-off phase (2 460.6 N against 2 429.4 N at
/// 0.5139 s): the release at `t_F` rings the stiff modes, and the unchecked steps between the
/// grid points carry a force error at their ends that no check at a grid point sees.
#[test]
fn pseudo_rigid_history_forces_match_a_tight_solve() {
    let p = Params::case1();
    let tight = tight(&p);
    let (h, r) = (simulate(&p).unwrap(), simulate(&tight).unwrap());
    assert_eq!(h.history.len(), r.history.len(), "the same grid");
    let w = p.m_v() * p.g;
    let mut worst = (0.0, 0.0, 0);
    for (a, b) in h.history.iter().zip(&r.history) {
        assert_eq!(a.t, b.t, "the same grid");
        for (k, (x, y)) in [(a.lambda_1, b.lambda_1), (a.lambda_2, b.lambda_2)]
            .into_iter()
            .enumerate()
        {
            let ratio = (x - y).abs() / (1e-4 * (y.abs() + w));
            if ratio > worst.0 {
                worst = (ratio, a.t, k + 1);
            }
        }
    }
    println!(
        "worst: {:.2}x the tolerance, lambda_{} at t = {} s",
        worst.0, worst.2, worst.1
    );
    assert!(
        worst.0 <= 1.0,
        "lambda_{} at t = {} s: {:.2}x the tolerance 1e-4 (|lambda| + m_v g)",
        worst.2,
        worst.1,
        worst.0
    );
}

/// The shoe forces ring after `t_F`: the front shoe's release excites the pseudo-rigid modes
/// (EI = 1.2e15, ~2.4e6 rad/s, damped within ~1e-4 s), and on the 5.6 m guideway of Table 2's
/// EI03 (`studies/guideway_length.toml`) the launch's smallest rear force is a grid point
/// inside that ringing. The summary has it right only if the integrator resolves the ringing
/// in every step up to that grid point, also in the steps between grid points: a force check
/// left out of those steps (measured, not kept: crates/tipoff/benches/README.md) put it at
/// 236 N instead of 654 N. Reference: the same launch at rtol 1e-10 (2 961-14 200 steps; at
/// 1e-8 it is within 6e-4 N of it). Tolerance: the force check's `1e-4 (|lambda| + m_v g)`,
/// 1.6 N (measured: 0.93 N off).
#[test]
fn release_ringing_forces_on_the_grid_are_resolved() {
    let p = Params {
        l_g: 5.6,
        e_v_i_v: 1.2e15,
        e_g_i_g: 1.2e15,
        ..Params::case3()
    };
    let tight = tight(&p);
    let (s, r) = (run(&p), run(&tight));
    println!(
        "min lambda_1: {} N at {} s; tight {} N at {} s; t_F = {} s",
        s.min_lambda_1.value, s.min_lambda_1.t, r.min_lambda_1.value, r.min_lambda_1.t, s.t_f
    );
    assert!(
        r.min_lambda_1.t > r.t_f && r.min_lambda_1.t - r.t_f < 1e-3,
        "the smallest rear force is in the ringing after t_F"
    );
    assert_eq!(s.min_lambda_1.t, r.min_lambda_1.t, "at the same grid point");
    let tol = 1e-4 * (r.min_lambda_1.value.abs() + p.m_v() * 9.81);
    assert_abs(
        s.min_lambda_1.value,
        r.min_lambda_1.value,
        tol,
        "min lambda_1",
    );
}

/// The tip-off phase's largest rear-shoe force on pseudo-rigid R.R. vehicles whose largest
/// rear force falls at the first output grid point after `t_F`, where the release's ringing
/// of the stiff modes (~1e6 rad/s) has not yet died out: within the force check's tolerance
/// `FORCE_TOL_FACTOR rtol (|lambda| + m_v g)` = 1e-4 (|lambda| + m_v g) (`esdirk.rs`) of the
/// same launch at rtol 1e-10, atol 1e-12 (whose own force error, 1e-8 relative, is
/// negligible). Two designs drawn by the review of session 14 (`tolerance_check`'s ranges,
/// seed 5, draws 156 and 141): rtol 1e-10 gives 203.2 N and 1 070.8 N; the force check in
/// every step 203.2 N and 1 070.1 N; checking it only in the steps holding a grid point (or
/// near a zero) 213.4 N (12x the tolerance) and 1 054.7 N (13x): the steps between `t_F`
/// and that grid point are left free to grow, and the force's error at the grid point is
/// then more than its check at one instant of the grid point's step bounds.
#[test]
fn pseudo_rigid_tip_off_forces_match_a_tight_solve() {
    let designs = [
        Params {
            rho_v_a_v: 204.15223984237403,
            xi_v: 0.02157521073057266,
            rho_g_a_g: 1580.38290457814,
            xi_g: 0.07817046925412022,
            l_g: 11.757228748374839,
            theta_e: 1.370205820596531,
            d: 3.1780556145525374,
            r1_d: 3.0247577448010072,
            t_b: 0.18537948708323188,
            p_max: 188297.60664900957,
            n_v: 10,
            n_g: 15,
            ..Params::default()
        },
        Params {
            rho_v_a_v: 282.05974544375067,
            xi_v: 0.08675741790440028,
            rho_g_a_g: 1614.8786561016298,
            xi_g: 0.02180151727846885,
            l_g: 4.865700033894809,
            theta_e: 1.3802532074995406,
            d: 2.0997987130592497,
            r1_d: 1.1492530246582946,
            t_b: 0.05646839602049662,
            p_max: 147771.6682141319,
            n_v: 16,
            n_g: 10,
            ..Params::default()
        },
    ];
    for (i, p) in designs.into_iter().enumerate() {
        let p = p.with_model(Model::RigidRigid, Rigid::Pseudo);
        let tight = tight(&p);
        let (s, r) = (run(&p), run(&tight));
        assert!(
            r.max_lambda_1.t > r.t_f && r.max_lambda_1.t < r.t_f + 2.0 * p.output_dt,
            "design {i}: the precondition, the largest rear force right after t_F: {:?}, t_F {}",
            r.max_lambda_1,
            r.t_f
        );
        let (got, expected) = (s.max_lambda_1.value, r.max_lambda_1.value);
        let tol = 1e-4 * (expected.abs() + p.m_v() * p.g);
        println!("design {i}: max lambda_1 {got} N, rtol 1e-10: {expected} N, tolerance {tol} N");
        assert_abs(got, expected, tol, &format!("design {i}: max lambda_1"));
    }
}

/// docs/MODEL.md: truly rigid bodies agree with EI = 1.2e15 to 5e-7 deg. Physically the
/// stiffness ratio is 1e8, so the static deflections differ by ~1e-8 relative; we allow
/// 1e-5 deg (4e-6 of the take-off angle) and 1e-4 deg/s. This tests the model, so the
/// pseudo-rigid integration error must sit below that bound: at the default tolerance it does
/// not for R.R. (measured 1e-4 deg with ESDIRK34 at rtol 1e-6, see ARCHITECTURE.md
/// "Integrator"); TrBdf2 at rtol 1e-10 leaves 5e-7 deg / 2e-6 deg/s (measured).
#[test]
fn truly_rigid_agrees_with_pseudo_rigid() {
    let tight = SolverOptions {
        method: Method::TrBdf2,
        rtol: 1e-10,
        atol: 1e-12,
        // ~60 000 steps at this tolerance; the default budget is sized for default tolerances.
        max_steps: 1_000_000,
        ..SolverOptions::default()
    };
    for model in [Model::RigidElastic, Model::RigidRigid] {
        let pseudo = run(&Params {
            solver: tight.clone(),
            ..Params::case3().with_model(model, Rigid::Pseudo)
        });
        let truly = run(&Params {
            solver: tight.clone(),
            ..Params::case3().with_model(model, Rigid::True)
        });
        println!(
            "{model:?}: pseudo {} deg / {} deg/s, rigid {} deg / {} deg/s",
            pseudo.theta_deg(),
            pseudo.theta_dot_deg(),
            truly.theta_deg(),
            truly.theta_dot_deg()
        );
        assert_abs(
            pseudo.theta_deg(),
            truly.theta_deg(),
            1e-5,
            "theta(t_R), deg",
        );
        assert_abs(
            pseudo.theta_dot_deg(),
            truly.theta_dot_deg(),
            1e-4,
            "theta'(t_R), deg/s",
        );
    }
}

/// Fig. 9: N = 10 modes is converged; N = 10 vs N = 50 agree within 0.1 % at t_R.
#[test]
fn modes_converged_n10_vs_n50() {
    let n10 = run(&Params::case3());
    let n50 = run(&Params {
        n_v: 50,
        n_g: 50,
        ..Params::case3()
    });
    println!(
        "N=10: {} deg {} deg/s; N=50: {} deg {} deg/s",
        n10.theta_deg(),
        n10.theta_dot_deg(),
        n50.theta_deg(),
        n50.theta_dot_deg()
    );
    assert_rel(n10.theta_deg(), n50.theta_deg(), 1e-3, "theta(t_R)");
    assert_rel(
        n10.theta_dot_deg(),
        n50.theta_dot_deg(),
        1e-3,
        "theta'(t_R)",
    );
}

/// Fig. 10 analogue: the result does not depend on the integrator tolerance. rtol 1e-6
/// (default) vs 1e-10: the take-off angle and rate agree within 1e-5 relative, i.e. the
/// default tolerance leaves a numerical error 10x below the paper's 5-digit printing.
#[test]
fn tolerance_independent() {
    let base = run(&Params::case3());
    let tight = run(&Params {
        solver: SolverOptions {
            rtol: 1e-10,
            atol: 1e-12,
            ..SolverOptions::default()
        },
        ..Params::case3()
    });
    assert_rel(base.theta_deg(), tight.theta_deg(), 1e-5, "theta(t_R)");
    assert_rel(
        base.theta_dot_deg(),
        tight.theta_dot_deg(),
        1e-5,
        "theta'(t_R)",
    );
}

/// Per-mode tolerances (`SolverOptions::damped_mode_horizon`, here `t_R - t_F` = 0.174 s)
/// relax the error control on modes whose ringing has died out before `t_R`; the take-off
/// values must keep the tolerance test's accuracy: 1e-5 relative against rtol 1e-10 with
/// uniform tolerances (measured: 3e-9 angle, 5e-6 rate for Case 3; 2e-7, 9e-7 for Case 2).
#[test]
fn damped_mode_horizon_keeps_take_off_values() {
    for p in [Params::case3(), Params::case2()] {
        let tight = run(&Params {
            solver: SolverOptions {
                rtol: 1e-10,
                atol: 1e-12,
                ..p.solver.clone()
            },
            ..p.clone()
        });
        let mut relaxed = p.clone();
        relaxed.solver.damped_mode_horizon = 0.174;
        let s = run(&relaxed);
        assert_rel(s.theta_deg(), tight.theta_deg(), 1e-5, "theta(t_R)");
        assert_rel(
            s.theta_dot_deg(),
            tight.theta_dot_deg(),
            1e-5,
            "theta'(t_R)",
        );
        assert!(s.stats().steps < run(&p).stats().steps, "fewer steps");
    }
}

/// The three integrators agree (they solve the same equations), each to its error control.
#[test]
fn methods_agree() {
    let base = run(&Params::case3());
    for method in [Method::Bdf, Method::TrBdf2] {
        let s = run(&Params {
            solver: SolverOptions {
                method,
                ..SolverOptions::default()
            },
            ..Params::case3()
        });
        assert_rel(s.theta_deg(), base.theta_deg(), 1e-4, "theta(t_R)");
        assert_rel(s.theta_dot_deg(), base.theta_dot_deg(), 1e-4, "theta'(t_R)");
    }
}

/// Constraint drift: the index-reduced equations only keep G'' = 0, so G drifts with the
/// integration error; Baumgarte stabilisation (default alpha = 200 1/s) pulls it back. What
/// matters is its effect on the pitch: a drift `G` of one shoe tilts the vehicle by ~`G / d`.
/// Bound 1e-6 m, i.e. < 2.7e-7 rad, below 1e-5 of the Case 3 take-off angle (0.041 rad) --
/// the accuracy the tolerance test asks for. Measured at the defaults: 1.6e-9 m (Case 3),
/// 9e-8 m (Case 3, N = 50), 2.5e-7 m (Case 1, pseudo-rigid), 6e-9 m (Case 2).
#[test]
fn constraint_drift_is_small() {
    for (name, p) in [
        ("Case 3", Params::case3()),
        (
            "Case 3, N = 50",
            Params {
                n_v: 50,
                n_g: 50,
                ..Params::case3()
            },
        ),
        ("Case 2", Params::case2()),
        ("Case 1", Params::case1()),
    ] {
        let s = run(&p);
        println!("{name}: max drift {:e} m", s.max_drift);
        assert!(s.max_drift < 1e-6, "{name}: max |G| = {:e} m", s.max_drift);
    }
}

/// Baumgarte stabilisation vanishes on the exact solution, so switching it off must not
/// change the result beyond the integration error: 1e-5 relative (the tolerance test's bound).
#[test]
fn stabilisation_does_not_change_the_result() {
    let on = run(&Params::case3());
    let mut p = Params::case3();
    p.solver.baumgarte = 0.0;
    let off = run(&p);
    assert_rel(off.theta_deg(), on.theta_deg(), 1e-5, "theta(t_R)");
    assert_rel(off.theta_dot_deg(), on.theta_dot_deg(), 1e-5, "theta'(t_R)");
}

/// docs/MODEL.md: the printed Galerkin form and the Lagrangian form of the vehicle
/// equation differ by < 0.1 % on Case 3 (measured: 0.012 % angle, 0.038 % rate).
/// docs/MODEL.md: the root choice moves Case 3 by "at most 0.1 %"; measured here
/// 0.008 % on the angle but 0.108 % on the rate -- slightly above the note, which we report
/// rather than hide: the rate bound is 0.2 % (twice the note's figure), the angle's 0.1 %.
#[test]
fn equation_form_and_root_choice_effects_are_small() {
    let base = run(&Params::case3());
    for (what, p) in [
        (
            "Lagrangian form",
            Params {
                vehicle_form: tipoff::VehicleForm::Lagrangian,
                ..Params::case3()
            },
        ),
        (
            "exact roots",
            Params {
                roots: tipoff::RootChoice::Exact,
                ..Params::case3()
            },
        ),
    ] {
        let s = run(&p);
        println!(
            "{what}: {} deg {} deg/s (printed: {} {})",
            s.theta_deg(),
            s.theta_dot_deg(),
            base.theta_deg(),
            base.theta_dot_deg()
        );
        assert_rel(s.theta_deg(), base.theta_deg(), 1e-3, what);
        assert_rel(s.theta_dot_deg(), base.theta_dot_deg(), 2e-3, what);
    }
}

/// docs/MODEL.md: Eq. 2.28 is not the time derivative of 2.27; the plain derivative comes
/// closer to the published rate (-27.914 deg/s).
#[test]
fn plain_derivative_rate_is_closer_to_the_published_rate() {
    let s = run(&Params::case3());
    let printed = s.at_t_r.theta_dot.to_degrees();
    let plain = s.at_t_r.theta_dot_plain.to_degrees();
    println!("2.28: {printed} deg/s, plain derivative: {plain} deg/s");
    assert!(
        (plain - CASE3_EE.theta_dot_deg).abs() < (printed - CASE3_EE.theta_dot_deg).abs(),
        "plain {plain}, printed {printed}, published {}",
        CASE3_EE.theta_dot_deg
    );
}

/// Geometric switch times end to end: t_F, t_R as in docs/MODEL.md (0.519196 / 0.691669 s) and the
/// rear shoe exactly at the guideway end at take-off.
#[test]
fn geometric_convention_end_to_end() {
    let p = Params {
        times: tipoff::TimeConvention::Geometric,
        ..Params::case3()
    };
    let s = run(&p);
    assert_abs(s.t_f, tipoff::reference::T_F_GEOMETRIC, 1e-6, "t_F");
    assert_abs(s.t_r, tipoff::reference::T_R_GEOMETRIC, 1e-6, "t_R");
    assert_abs(s.at_t_r.zeta, p.l_g, 1e-12, "zeta(t_R)");
    println!(
        "geometric: {} deg, {} deg/s",
        s.theta_deg(),
        s.theta_dot_deg()
    );
}

/// The full history holds the regular grid plus t_F and t_R, in time order, and its values
/// at t_R equal the summary's (the summary does not depend on whether the history is kept).
#[test]
fn history_grid_and_summary_consistent() {
    let p = Params::case3();
    let sol = simulate(&p).unwrap();
    let h = &sol.history;
    assert!(h.windows(2).all(|w| w[0].t < w[1].t), "times increase");
    assert_eq!(h[0].t, 0.0);
    let last = h.last().unwrap();
    assert_eq!(last.t, sol.summary.t_r);
    assert!(h.iter().any(|s| s.t == sol.summary.t_f));
    // 0.6876 s / 1e-4 s = 6876 grid points (0 included), plus t_F and t_R.
    let grid = h
        .iter()
        .filter(|s| (s.t / p.output_dt - (s.t / p.output_dt).round()).abs() < 1e-6)
        .count();
    assert_eq!(grid, 6877, "grid points");
    // NaN (the guideway formulation in tip-off) is not == NaN: compare the printed forms.
    let s = takeoff(&p).unwrap();
    assert_eq!(format!("{s:?}"), format!("{:?}", sol.summary));
}

/// The summary-only path screens the shoe forces (module `grid`: exact values at 5 nodes per
/// step, interpolated to the grid, exact evaluation only of the steps that may hold an
/// extremum); the full history evaluates every grid point. The screening's guarantee is that
/// both give the same extrema, so the summaries must agree bit for bit: for elastic,
/// pseudo-rigid and truly rigid bodies, N = 50, a pulling contact (EI02 on a long guideway),
/// the geometric convention, coarse and fine output grids and the other integrators.
#[test]
fn screened_summary_equals_full_grid_summary() {
    let mut cases = vec![
        ("case3", Params::case3()),
        ("case2", Params::case2()),
        ("case1", Params::case1()),
        (
            "truly rigid",
            Params::case3().with_model(Model::RigidRigid, Rigid::True),
        ),
        (
            "yao-zhang",
            Params {
                pivot: PivotTerm::Full,
                ..Params::case3().with_model(Model::RigidRigid, Rigid::True)
            },
        ),
        (
            "N = 50",
            Params {
                n_v: 50,
                n_g: 50,
                ..Params::case3()
            },
        ),
        (
            // Outside the regime (static guideway slope 0.157 rad > 0.15): the screening is
            // about the numbers, so the regime is reduced to the arcsine's domain.
            "EI02, L_g = 20 m (pulls)",
            Params {
                l_g: 20.0,
                e_g_i_g: 1.2e6,
                regime: tipoff::Regime::unchecked(),
                ..Params::case3().with_model(Model::RigidElastic, Rigid::Pseudo)
            },
        ),
        (
            "geometric",
            Params {
                times: TimeConvention::Geometric,
                ..Params::case3()
            },
        ),
        (
            "dt 1e-3",
            Params {
                output_dt: 1e-3,
                ..Params::case3()
            },
        ),
        (
            "dt 1e-5",
            Params {
                output_dt: 1e-5,
                ..Params::case3()
            },
        ),
    ];
    for method in [Method::Esdirk34, Method::Esdirk547, Method::TrBdf2] {
        let mut p = Params::case3();
        p.solver.method = method;
        cases.push(("method", p));
    }
    // Resting shoes: segments cut at events, whose steps are evaluated exactly.
    // M_r = R_r = 0.1 (lift-offs and closures in tip-off), the same with bounces, and the
    // pseudo-rigid Case 1 (a lift-off 8 us after t_F).
    let grid_point = |m_r: f64, r_r: f64, e: f64| {
        let mut p = Params::case3();
        p.rho_g_a_g = p.m_v() / (m_r * p.l_g);
        p.e_g_i_g = p.e_v_i_v / r_r;
        p.shoes = tipoff::Shoes::RESTING;
        p.restitution = e;
        p
    };
    cases.push(("resting, M_r = R_r = 0.1", grid_point(0.1, 0.1, 0.0)));
    cases.push(("resting, bounces", grid_point(0.1, 0.1, 0.5)));
    cases.push((
        "resting, Case 1",
        Params {
            shoes: tipoff::Shoes::RESTING,
            ..Params::case1()
        },
    ));
    for (name, p) in cases {
        let full = simulate(&p)
            .unwrap_or_else(|e| panic!("{name}: {e}"))
            .summary;
        let screened = takeoff(&p).unwrap();
        // NaN != NaN: compare the printed forms, which hold every bit that matters.
        assert_eq!(
            format!("{screened:?}"),
            format!("{full:?}"),
            "{name} ({:?}): screened vs full-grid summary",
            p.solver.method
        );
    }
}
