//! Thrust curves through whole launches: a curve equal to the paper's ramp reproduces the
//! built-in ramp, and the thrust of a curve reaches the pitch equation (full pivot term).
//! Every expected number names its source; every tolerance says why.

use tipoff::{takeoff, Kinematics, Model, Params, Rigid, Sample, Summary, ThrustCurve};

fn run(p: &Params) -> Summary {
    takeoff(p).unwrap_or_else(|e| panic!("launch failed: {e}"))
}

fn assert_rel(got: f64, expected: f64, tol: f64, what: &str) {
    let r = (got - expected).abs() / expected.abs().max(f64::MIN_POSITIVE);
    assert!(
        r <= tol,
        "{what}: got {got}, expected {expected}, relative difference {r:.3e} > {tol:.1e}"
    );
}

/// The take-off values compared (the ones a sweep tabulates).
fn values(s: &Sample) -> [(&'static str, f64); 8] {
    [
        ("zeta", s.zeta),
        ("zeta_dot", s.zeta_dot),
        ("theta_r", s.theta_r),
        ("theta_r_dot", s.theta_r_dot),
        ("theta", s.theta),
        ("theta_dot", s.theta_dot),
        ("w_cg", s.w_cg),
        ("w_cg_dot", s.w_cg_dot),
    ]
}

/// The acceptance test of thrust curves: the curve (0, 0), (t_b, P_max), P_max held past t_R (to 5 s)
/// reproduces the built-in ramp: t_F, t_R to 1e-12 s and the take-off values to 1e-9
/// relative, for Case 3 (E.E., printed forms), the Lagrangian vehicle form with the full pivot
/// term (both use P(t) in the equations) and Yao & Zhang's truly rigid R.R. The integrator
/// stops at the same kinks (t_b; 5 s is beyond t_R), so the two launches differ by the
/// round-off of the two kinematics only.
#[test]
fn ramp_curve_launch_is_the_ramp_launch() {
    let lagrangian = Params {
        vehicle_form: tipoff::VehicleForm::Lagrangian,
        pivot: tipoff::PivotTerm::Full,
        ..Params::case3()
    };
    let yao = Params::case3().with_model(Model::YaoZhang, Rigid::True);
    for (name, ramp) in [
        ("Case 3", Params::case3()),
        ("Lagrangian", lagrangian),
        ("Yao-Zhang", yao),
    ] {
        let curve = Params {
            thrust_curve: Some(ThrustCurve::ramp(ramp.t_b, ramp.p_max, 5.0).into()),
            ..ramp.clone()
        };
        let (a, b) = (run(&ramp), run(&curve));
        assert!(
            (a.t_f - b.t_f).abs() <= 1e-12,
            "{name}: t_F {} vs {}",
            a.t_f,
            b.t_f
        );
        assert!(
            (a.t_r - b.t_r).abs() <= 1e-12,
            "{name}: t_R {} vs {}",
            a.t_r,
            b.t_r
        );
        for ((what, x), (_, y)) in values(&a.at_t_r).into_iter().zip(values(&b.at_t_r)) {
            println!("{name} {what}: ramp {x}, curve {y}");
            assert_rel(y, x, 1e-9, &format!("{name}: {what}(t_R)"));
        }
    }
}

/// A thrust varying through tip-off reaches the pitch equation: Yao & Zhang's truly rigid
/// R.R. (full pivot term `P(t) r_1 d sin(theta)`) against the same one-degree-of-freedom
/// pivot as `tests/paper.rs` (rigid_rigid_equals_independent_pivot_integration), integrated
/// here by RK4 with its own linear interpolation of the curve (2 * 10^5 steps; the steps
/// straddling a point err by O(h^2), ~1e-10 relative). Tolerance 1e-6 relative as there
/// (both integrations ~1e-8 accurate at rtol 1e-9).
#[test]
fn curve_thrust_drives_the_full_pivot_term() {
    let pts = vec![
        [0.0, 0.0],
        [0.1, 70000.0],
        [0.4, 50000.0],
        [0.6, 90000.0],
        [1.0, 30000.0],
    ];
    let mut p = Params::case3().with_model(Model::YaoZhang, Rigid::True);
    p.thrust_curve = Some(
        ThrustCurve {
            points: pts.clone(),
        }
        .into(),
    );
    p.solver.rtol = 1e-9;
    p.solver.atol = 1e-11;
    let s = run(&p);
    let k = Kinematics::new(&p);
    assert!(k.t_f() < 0.6 && k.t_r() > 0.6, "a kink inside tip-off");
    let thrust = |t: f64| -> f64 {
        for w in pts.windows(2) {
            if t <= w[1][0] {
                return w[0][1] + (w[1][1] - w[0][1]) * (t - w[0][0]) / (w[1][0] - w[0][0]);
            }
        }
        0.0
    };
    let (m, l, j) = (p.m_v(), p.r1_d, p.j());
    let f = |t: f64, th: f64, w: f64| {
        let (sn, cs) = th.sin_cos();
        (-m * p.g * p.theta_e.cos() * l * cs + m * l * l * sn * cs * w * w + thrust(t) * l * sn)
            / (j + m * l * l * cs * cs)
    };
    let n = 200_000;
    let h = (k.t_r() - k.t_f()) / n as f64;
    let (mut th, mut w) = (0.0_f64, 0.0_f64);
    for i in 0..n {
        let t = k.t_f() + i as f64 * h;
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
    }
    println!(
        "theta {} vs {th}, rate {} vs {w}",
        s.at_t_r.theta, s.at_t_r.theta_dot
    );
    assert_rel(s.at_t_r.theta, th, 1e-6, "theta(t_R)");
    assert_rel(s.at_t_r.theta_dot, w, 1e-6, "theta'(t_R)");
    // The same launch under the ramp differs: the curve matters.
    let ramp = run(&Params::case3().with_model(Model::YaoZhang, Rigid::True));
    assert!((ramp.at_t_r.theta - th).abs() > 1e-3 * th.abs());
}

/// A motor that burns out before t_F coasts off: the launch runs (t_F after the burnout) and
/// the kinematics says so.
#[test]
fn burnt_out_motor_coasts_off() {
    let p = Params {
        thrust_curve: Some(
            ThrustCurve {
                points: vec![[0.0, 0.0], [0.05, 90000.0], [0.3, 90000.0], [0.35, 0.0]],
            }
            .into(),
        ),
        ..Params::case3()
    };
    let s = run(&p);
    let k = Kinematics::new(&p);
    assert_eq!(k.burnout(), Some(0.35));
    assert!(s.t_f > 0.35 && s.t_r > s.t_f);
    assert!(s.at_t_r.zeta_dot > 0.0);
}
