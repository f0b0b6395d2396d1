//! Wind at the rail (issue 25; docs/MODEL.md, "Wind at the rail"): the aerodynamic normal
//! force in the pitch and the yaw plane, checked against an independent integration of the
//! rigid tip-off, the symmetry of the yaw plane, the limits (no aerodynamics, no crosswind, a
//! zero normal-force slope) and the regime. Every expected number names its source; every
//! tolerance says why.

use tipoff::regime::{Check, Instant};
use tipoff::{takeoff, Aero, Kinematics, Model, Params, Rigid, SolveError, Summary};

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

/// A finned vehicle's aerodynamics on Table 1's 4 m vehicle: `S` = 0.3 m^2, `C_N_alpha` = 8,
/// the centre of pressure 3 m from the nose (1 m from the tail, 1.65 m behind the CG at
/// 2.65 m: statically stable).
const AERO: Aero = Aero {
    ref_area: 0.3,
    c_n_alpha: 8.0,
    cp_from_nose: 3.0,
};

/// Table 1 with [`AERO`] and a wind of `speed` m/s from `from_deg`, the launcher heading
/// north-east (45 deg).
fn windy(speed: f64, from_deg: f64) -> Params {
    Params {
        aero: Some(AERO),
        wind_speed: speed,
        wind_from: from_deg.to_radians(),
        heading: 45f64.to_radians(),
        ..Params::default()
    }
}

/// Tight integrator tolerances: the comparisons below are then limited by the reference.
fn tight(mut p: Params) -> Params {
    p.solver.rtol = 1e-10;
    p.solver.atol = 1e-12;
    p
}

/// The rigid tip-off with the normal force, derived independently of `tipoff::model`: a
/// rigid vehicle on a rigid rail stays on it until `t_F` (`theta = 0`), then turns about the
/// rear shoe, whose constraint gives the CG's transverse position `y = r_1 d sin(theta)`.
/// With `T = (m y'^2 + J theta'^2) / 2 = (m r^2 cos^2 + J) theta'^2 / 2` and the generalised
/// force of gravity across the rail, the printed pivot term and the normal force `N` at the
/// centre of pressure (lever `l_a` from the CG), Lagrange's equation is
/// `(J + m r^2 cos^2) theta'' = m r^2 cos sin theta'^2 - m g_n r cos + m g sin(theta_E) r sin +
/// N (r cos + l_a)`, with `N = (rho S C_N_alpha / 2) |U| (W_n - (r cos + l_a) theta' +
/// U theta)`, `U = zeta' - W_x` (module `tipoff::aero`), `g_n` = `g cos(theta_E)` in the
/// pitch plane, 0 in the yaw plane. Classical RK4 from `t_F` to `t_R` in `steps` steps; returns
/// `(theta, theta')` at `t_R`.
fn rigid_tip_off(p: &Params, w_x: f64, w_n: f64, g_n: f64, steps: usize) -> (f64, f64) {
    let kin = Kinematics::new(p);
    let a = p.aero.expect("aerodynamics");
    let (m, j, r) = (p.m_v(), p.j(), p.r1_d);
    let lever = (p.l_v - a.cp_from_nose) - (p.d_r() + p.r1_d);
    let k = 0.5 * p.air_density * a.ref_area * a.c_n_alpha;
    let g_s = p.g * p.theta_e.sin();
    let f = |t: f64, th: f64, om: f64| -> (f64, f64) {
        let u = kin.zeta(t).1 - w_x;
        let (s, c) = th.sin_cos();
        let arm = r * c + lever;
        let n = k * u.abs() * (w_n - arm * om + u * th);
        let q = m * r * r * c * s * om * om - m * g_n * r * c + m * g_s * r * s + n * arm;
        (om, q / (j + m * r * r * c * c))
    };
    let (t0, t1) = (kin.t_f(), kin.t_r());
    let h = (t1 - t0) / steps as f64;
    let (mut th, mut om) = (0.0, 0.0);
    for i in 0..steps {
        let t = t0 + i as f64 * h;
        let k1 = f(t, th, om);
        let k2 = f(t + h / 2.0, th + h / 2.0 * k1.0, om + h / 2.0 * k1.1);
        let k3 = f(t + h / 2.0, th + h / 2.0 * k2.0, om + h / 2.0 * k2.1);
        let k4 = f(t + h, th + h * k3.0, om + h * k3.1);
        th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        om += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
    }
    (th, om)
}

/// The acceptance check of item 4: a truly rigid vehicle on a truly rigid rail (Yao & Zhang's
/// R.R. with the printed pivot term) in a 6 m/s wind from 60 deg off the heading (a head
/// and a cross component), pitch and yaw plane each against [`rigid_tip_off`]. The RK4
/// reference converges as `h^4`: 4 000 and 8 000 steps agree to 1e-11 (checked below), so
/// the comparison is limited by the launch's own tolerance (rtol 1e-10, Baumgarte drift
/// below 1e-10 m): 1e-7 relative.
#[test]
fn rigid_tip_off_in_a_wind_matches_an_independent_integration() {
    let mut p = tight(windy(6.0, 345.0)).with_model(Model::RigidRigid, Rigid::True);
    p.pivot = tipoff::PivotTerm::Printed;
    let s = run(&p);
    let w = p.wind();
    assert!(w.along < 0.0 && w.pitch > 0.0 && w.yaw > 0.0, "{w:?}");
    let wind = s.wind.expect("aerodynamics give a wind summary");
    let g_n = p.g * p.theta_e.cos();
    let (th, om) = rigid_tip_off(&p, w.along, w.pitch, g_n, 8000);
    let (th_half, _) = rigid_tip_off(&p, w.along, w.pitch, g_n, 4000);
    assert_rel(th_half, th, 1e-11, "RK4 reference converged");
    assert_rel(s.at_t_r.theta, th, 1e-7, "theta(t_R), pitch plane");
    assert_rel(s.at_t_r.theta_dot, om, 1e-7, "theta_dot(t_R), pitch plane");
    let (psi, psi_dot) = rigid_tip_off(&p, w.along, w.yaw, 0.0, 8000);
    assert_rel(wind.psi, psi, 1e-7, "psi(t_R), yaw plane");
    assert_rel(wind.psi_dot, psi_dot, 1e-7, "psi_dot(t_R), yaw plane");
    // The wind changes the pitch plane's answer by far more than the tolerance.
    let still = run(&Params {
        aero: None,
        wind_speed: 0.0,
        ..p.clone()
    });
    assert!((still.at_t_r.theta_dot - om).abs() > 1e-3 * om.abs());
}

/// The mechanism the issue names: during tip-off the rear shoe is a pivot with the centre of
/// pressure ahead of it (1 m from the tail, the shoe at 0.15 m), so a crosswind from the left
/// pushes the centre of pressure right and turns the nose downwind, to the right: `psi` and
/// its rate at take-off > 0, while a stable vehicle in free flight would weathercock into the
/// wind (left). On the rail the shoes carry the side force: the lateral shoe loads sum to
/// about `-N` (they push back left).
#[test]
fn a_crosswind_turns_the_vehicle_downwind_on_the_rail() {
    let p = windy(5.0, 45.0 - 90.0 + 360.0);
    let w = p.wind();
    assert_rel(w.yaw, 5.0, 1e-12, "a wind from the left blows to the right");
    let s = run(&p);
    let wind = s.wind.unwrap();
    assert!(wind.psi > 0.0 && wind.psi_dot > 0.0, "{wind:?}");
    assert!(wind.cross_flow_yaw > 0.0 && wind.normal_force_yaw > 0.0);
    assert!(wind.min_lateral_1.value < 0.0, "{wind:?}");
}

/// The yaw plane is antisymmetric in the crosswind's sign: a wind from the left and the same
/// from the right give opposite yaw angles, rates, forces (the lateral shoe forces' extrema
/// swapped and negated), to round-off of the launch (1e-9 relative: the two launches take
/// the same steps on mirrored states). The pitch plane does not see the difference: the
/// head-wind component is `-W cos(+-90 deg)`, 6e-16 m/s, which moves it by < 1e-12.
#[test]
fn the_yaw_plane_is_antisymmetric_in_the_crosswind() {
    let left = run(&windy(5.0, 315.0));
    let right = run(&windy(5.0, 135.0));
    let (l, r) = (left.wind.unwrap(), right.wind.unwrap());
    for (what, a, b) in [
        ("psi", l.psi, r.psi),
        ("psi_dot", l.psi_dot, r.psi_dot),
        ("cross flow", l.cross_flow_yaw, r.cross_flow_yaw),
        ("normal force", l.normal_force_yaw, r.normal_force_yaw),
        ("rear shoe", l.min_lateral_1.value, r.max_lateral_1.value),
        ("front shoe", l.max_lateral_2.value, r.min_lateral_2.value),
    ] {
        assert_rel(-b, a, 1e-9, what);
    }
    assert_rel(right.at_t_r.theta, left.at_t_r.theta, 1e-12, "pitch theta");
    assert_rel(
        right.at_t_r.theta_dot,
        left.at_t_r.theta_dot,
        1e-12,
        "pitch rate",
    );
}

/// A wind along the heading has no crosswind: the yaw plane stays exactly at rest (it is not
/// integrated) and the pitch plane alone moves.
#[test]
fn a_head_wind_leaves_the_yaw_plane_at_rest() {
    let s = run(&windy(8.0, 45.0));
    let w = s.wind.unwrap();
    assert_eq!((w.psi, w.psi_dot, w.cross_flow_yaw), (0.0, 0.0, 0.0));
    assert!(
        w.airspeed > s.at_t_r.zeta_dot,
        "a head wind adds airspeed: {w:?}"
    );
}

/// Without aerodynamics the launch is the paper's: no wind summary (the numbers are the
/// paper's bit for bit: tests/paper.rs and every committed table, regenerated by CI's
/// clean-tree guard).
#[test]
fn without_aerodynamics_nothing_changes() {
    let s = run(&Params::default());
    assert!(s.wind.is_none());
}

/// A zero normal-force slope in a wind is the paper's launch: the force is `0 * w_n`. The
/// launch goes through the reduced LU instead of the low-rank solve (a rank more), which
/// solves the same Newton systems to round-off, so the integrator takes the same steps:
/// 1e-9 relative.
#[test]
fn a_zero_normal_force_slope_is_no_force() {
    let mut p = windy(5.0, 100.0);
    p.aero = Some(Aero {
        c_n_alpha: 0.0,
        ..AERO
    });
    let s = run(&p);
    let paper = run(&Params::default());
    assert_rel(s.at_t_r.theta, paper.at_t_r.theta, 1e-9, "theta");
    assert_rel(
        s.at_t_r.theta_dot,
        paper.at_t_r.theta_dot,
        1e-9,
        "theta_dot",
    );
    assert_eq!(s.wind.unwrap().psi, 0.0);
}

/// A wind too strong for the take-off speed: the angle of attack at take-off beyond the
/// linear normal force's 15 deg ([`tipoff::Regime::max_aoa`]) is out of regime, with the
/// summary kept. Table 1's take-off speed is about 21 m/s (`zeta'(t_R)`); a 10 m/s
/// crosswind gives `atan(10 / 21)` = 25 deg.
#[test]
fn a_large_angle_of_attack_is_out_of_regime() {
    let p = windy(10.0, 135.0);
    match takeoff(&p) {
        Err(SolveError::OutOfRegime(o)) => {
            assert_eq!(o.violation.check, Check::AngleOfAttack);
            assert_eq!(o.violation.at, Instant::Summary);
            assert!(o.violation.value > 20f64.to_radians(), "{}", o.violation);
            let s = o.summary.expect("the summary is kept");
            assert_rel(
                s.wind.unwrap().aoa(),
                o.violation.value,
                0.0,
                "the violation's value",
            );
        }
        other => panic!("expected out of regime, got {other:?}"),
    }
    // Switched off, the same launch is a result.
    let mut off = p;
    off.regime.max_aoa = f64::INFINITY;
    assert!(takeoff(&off).is_ok());
}

/// Bad inputs name the field and the rule.
#[test]
fn bad_wind_inputs_are_refused() {
    let cases: [(Params, &str); 6] = [
        (
            Params {
                wind_speed: 5.0,
                ..Params::default()
            },
            "wind_speed",
        ),
        (windy(-1.0, 0.0), "wind_speed"),
        (
            Params {
                wind_from: 7.0,
                ..windy(5.0, 0.0)
            },
            "wind_from",
        ),
        (
            Params {
                air_density: -1.0,
                ..windy(5.0, 0.0)
            },
            "air_density",
        ),
        (
            Params {
                aero: Some(Aero {
                    cp_from_nose: 4.5,
                    ..AERO
                }),
                ..windy(5.0, 0.0)
            },
            "aero.cp_from_nose",
        ),
        (
            Params {
                aero: Some(Aero {
                    ref_area: 0.0,
                    ..AERO
                }),
                ..windy(5.0, 0.0)
            },
            "aero.ref_area",
        ),
    ];
    for (p, field) in cases {
        match p.validate() {
            Err(e) => assert_eq!(e.field, field, "{e}"),
            Ok(()) => panic!("{field}: accepted"),
        }
    }
}

/// Convergence in modes: the yaw plane's take-off values with 10 and 20 modes a beam against
/// 40. Measured (default tolerances, 5 m/s crosswind): psi 1.2972e-4, 1.2969e-4, 1.2969e-4
/// rad; psi_dot 1.6974e-3, 1.6975e-3, 1.6971e-3 rad/s; the rear shoe's lateral load -129.21,
/// -129.16, -129.28 N. They agree to 3e-4 relative, the level of the pitch plane's own
/// take-off rate over the same modes (-0.485891 to -0.485917 rad/s, 5e-5) and of the
/// default tolerance's error (rtol 1e-6 gives take-off rates within 2e-5 of a tight solve,
/// issue 22): 1e-3 asserted.
#[test]
fn the_yaw_plane_converges_in_modes() {
    let at = |n: usize| {
        let s = run(&Params {
            n_v: n,
            n_g: n,
            ..windy(5.0, 315.0)
        });
        s.wind.unwrap()
    };
    let fine = at(40);
    for n in [10, 20] {
        let w = at(n);
        assert_rel(w.psi, fine.psi, 1e-3, &format!("psi, N = {n}"));
        assert_rel(w.psi_dot, fine.psi_dot, 1e-3, &format!("psi_dot, N = {n}"));
        let (a, b) = (w.min_lateral_1.value, fine.min_lateral_1.value);
        assert_rel(a, b, 1e-3, &format!("rear shoe's lateral load, N = {n}"));
    }
}

/// The work of the aerodynamic force is the energy it adds: on a truly rigid vehicle on a
/// truly rigid rail in tip-off, the only other forces are gravity across the rail (potential
/// `m g cos(theta_E) y`), the printed pivot term (`m g sin(theta_E) r_1 d sin(theta)`, a
/// moment with potential `m g sin(theta_E) r_1 d cos(theta)`) and the rear shoe, whose point
/// does not move across the rigid rail (no work). So `T + V` changes from `t_F` to `t_R` by
/// `int N (y' + l_a theta') dt`, `N = (rho S C_N_alpha / 2) |U| (W_y - y' - l_a theta' + U
/// theta)` from the history's samples (`w_cg = y_r`, `theta_r`). The trapezoid rule on the
/// 1e-5 s output grid is exact to `h^2 |f''| T / 12` ~ 1e-8 of the work; the constraint drift
/// (Baumgarte, below 1e-9 m) does work of the same order: 1e-7 relative.
#[test]
fn the_aerodynamic_work_is_the_energy_added() {
    let mut p = tight(windy(6.0, 20.0)).with_model(Model::RigidRigid, Rigid::True);
    p.pivot = tipoff::PivotTerm::Printed;
    p.output_dt = 1e-5;
    let sol = tipoff::simulate(&p).expect("a launch");
    let a = p.aero.unwrap();
    let w = p.wind();
    let (m, j) = (p.m_v(), p.j());
    let lever = (p.l_v - a.cp_from_nose) - (p.d_r() + p.r1_d);
    let k = 0.5 * p.air_density * a.ref_area * a.c_n_alpha;
    let (g_n, g_s) = (p.g * p.theta_e.cos(), p.g * p.theta_e.sin());
    let energy = |s: &tipoff::Sample| {
        0.5 * m * s.w_cg_dot * s.w_cg_dot
            + 0.5 * j * s.theta_r_dot * s.theta_r_dot
            + m * g_n * s.w_cg
            + m * g_s * p.r1_d * s.theta_r.cos()
    };
    let power = |s: &tipoff::Sample| {
        let u = s.zeta_dot - w.along;
        let y_cp_dot = s.w_cg_dot + lever * s.theta_r_dot;
        k * u.abs() * (w.pitch - y_cp_dot + u * s.theta_r) * y_cp_dot
    };
    let tip_off: Vec<&tipoff::Sample> = sol
        .history
        .iter()
        .filter(|s| s.t >= sol.summary.t_f)
        .collect();
    let work: f64 = tip_off
        .windows(2)
        .map(|x| 0.5 * (power(x[0]) + power(x[1])) * (x[1].t - x[0].t))
        .sum();
    let gained = energy(tip_off[tip_off.len() - 1]) - energy(tip_off[0]);
    let last = tip_off[tip_off.len() - 1];
    let kinetic = 0.5 * m * last.w_cg_dot.powi(2) + 0.5 * j * last.theta_r_dot.powi(2);
    // Measured: -3.31 J of work (the force damps the tip-off) against 263 J of kinetic energy
    // at take-off; the balance holds to 2e-10.
    assert!(
        work.abs() > 1e-3 * kinetic,
        "the wind does work: {work} J of {kinetic} J"
    );
    assert_rel(
        gained,
        work,
        1e-7,
        "T + V gained in tip-off = the aerodynamic work",
    );
}

/// The two planes are one model: without gravity (`g = 0`), the pitch plane of a head wind
/// `W_h` (across the rail `W_y = W_h sin(theta_E)`) is the yaw plane of a wind with the same
/// head component and a crosswind `W_c = W_h sin(theta_E)`: the same axial airspeed, the same
/// wind across the rail, the same equations (the yaw plane is the pitch plane without gravity
/// across the rail; `e_g_i_g_lateral` defaults to `e_g_i_g`). So `psi` of the second launch
/// is `theta` of the first, to round-off of the two launches (1e-12 relative: the same
/// arithmetic but for the wind components' trigonometry). Checks the yaw plane's wiring
/// (its wind, its stiffness, its outputs) against the pitch plane's.
#[test]
fn without_gravity_the_yaw_plane_is_the_pitch_plane() {
    let heading = 45f64.to_radians();
    let base = Params {
        g: 0.0,
        aero: Some(AERO),
        heading,
        ..Params::default()
    };
    let w_h = 6.0;
    let w_c = w_h * base.theta_e.sin();
    // The wind of components (head w_h: blowing towards -heading; cross w_c: to the right).
    let wind = |head: f64, cross: f64| {
        let speed = head.hypot(cross);
        // Blowing towards the azimuth of the vector -head e_h + cross e_r; from the opposite.
        let toward = heading + cross.atan2(-head);
        let from = (toward + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
        Params {
            wind_speed: speed,
            wind_from: from,
            ..base.clone()
        }
    };
    let pitch = wind(w_h, 0.0);
    let both = wind(w_h, w_c);
    let (a, b) = (pitch.wind(), both.wind());
    assert_rel(a.pitch, w_c, 1e-12, "the head wind across the rail");
    assert_rel(b.yaw, w_c, 1e-12, "the crosswind");
    assert_rel(b.along, a.along, 1e-12, "the same wind along the rail");
    let sa = run(&pitch);
    let sb = run(&both).wind.unwrap();
    assert_rel(sb.psi, sa.at_t_r.theta, 1e-12, "psi = theta");
    assert_rel(
        sb.psi_dot,
        sa.at_t_r.theta_dot,
        1e-12,
        "psi_dot = theta_dot",
    );
    assert_rel(
        sb.min_lateral_1.value,
        sa.min_lambda_1.value,
        1e-12,
        "lateral = normal rear-shoe force",
    );
    assert!(sa.at_t_r.theta.abs() > 1e-6, "the wind turns the vehicle");
}
