//! Steps, work and take-off error against a tight reference for the benchmarked cases: the
//! measurement behind the solver settings (ARCHITECTURE.md "Integrator").
//!
//! `cargo run --release --example accuracy` prints the table (`-- <T>`: with
//! `damped_mode_horizon = T` s); `... -- once <case> [T] [full]` runs one launch of `ee`, `case2`,
//! `case1` or `rigid` (for `valgrind --tool=callgrind`; `full` prints the whole summary).

use tipoff::{takeoff, Method, Model, Params, Rigid, SolverOptions, Summary};

fn cases(horizon: f64) -> Vec<(&'static str, Params)> {
    let mut cases = vec![
        ("ee", Params::case3()),
        ("case2", Params::case2()),
        ("case1", Params::case1()),
        (
            "rigid",
            Params::case3().with_model(Model::RigidRigid, Rigid::True),
        ),
    ];
    let m = match std::env::var("METHOD").as_deref() {
        Ok("34") => Method::Esdirk34,
        Ok("547") => Method::Esdirk547,
        Ok("436f") => Method::Esdirk436Fresh,
        Ok("547f") => Method::Esdirk547Fresh,
        Ok("trbdf2") => Method::TrBdf2,
        Ok("rodas") => Method::Rodas5p,
        _ => Method::default(),
    };
    for (_, p) in &mut cases {
        p.solver.method = m;
        if let Ok(f) = std::env::var("TOLSCALE") {
            let f: f64 = f.parse().unwrap();
            p.solver.rtol *= f;
            p.solver.atol *= f;
        }
        p.solver.damped_mode_horizon = horizon;
    }
    cases
}

/// rtol 1e-10, atol 1e-12 (the tolerance test's reference); TR-BDF2 for the pseudo-rigid
/// cases (ESDIRK34 needs too many Newton re-formations there at this tolerance).
fn reference(p: &Params, name: &str) -> Summary {
    let method = if name == "case1" || name == "case2" {
        Method::TrBdf2
    } else {
        Method::Esdirk34
    };
    takeoff(&Params {
        solver: SolverOptions {
            method,
            rtol: 1e-10,
            atol: 1e-12,
            max_steps: 2_000_000,
            damped_mode_horizon: 0.0,
            ..p.solver.clone()
        },
        ..p.clone()
    })
    .expect("reference launch")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let horizon = |i: usize| args.get(i).map_or(0.0, |a| a.parse().expect("horizon, s"));
    if args.get(1).map(String::as_str) == Some("once") {
        let name = args.get(2).map(String::as_str).unwrap_or("ee");
        let (_, p) = cases(horizon(3))
            .into_iter()
            .find(|(n, _)| *n == name)
            .expect("case: ee, case2, case1 or rigid");
        let s = takeoff(&p).expect("launch");
        println!("{name}: {} deg, {} deg/s", s.theta_deg(), s.theta_dot_deg());
        if args.get(4).map(String::as_str) == Some("full") {
            // Every summary value, to compare builds bit for bit.
            println!("{s:?}");
        }
        return;
    }
    println!(
        "{:<6} {:>6} {:>6} {:>7} {:>6} {:>6} {:>6} {:>10} {:>10} {:>9}",
        "case",
        "steps",
        "rejct",
        "rhs",
        "newton",
        "nfail",
        "setup",
        "rel d.th",
        "rel d.rate",
        "drift"
    );
    let rel = |a: f64, b: f64| (a - b) / b;
    for (name, p) in cases(horizon(1)) {
        let r = reference(&p, name);
        let s = takeoff(&p).expect("launch");
        let st = s.stats();
        println!(
            "{name:<6} {:>6} {:>6} {:>7} {:>6} {:>6} {:>6} {:>10.2e} {:>10.2e} {:>9.2e}",
            st.steps,
            st.error_test_failures,
            st.rhs_evals,
            st.newton_iterations,
            st.newton_failures,
            st.linear_setups,
            (s.theta_deg() - r.theta_deg()) / r.theta_deg(),
            (s.theta_dot_deg() - r.theta_dot_deg()) / r.theta_dot_deg(),
            s.max_drift
        );
        println!(
            "       extrema rel: min l1 {:.1e} max l1 {:.1e} min l2 {:.1e} max l2 {:.1e} max|th| {:.1e}  theta(t_F) {:.1e}",
            rel(s.min_lambda_1.value, r.min_lambda_1.value),
            rel(s.max_lambda_1.value, r.max_lambda_1.value),
            rel(s.min_lambda_2.value, r.min_lambda_2.value),
            rel(s.max_lambda_2.value, r.max_lambda_2.value),
            rel(s.max_abs_theta.value, r.max_abs_theta.value),
            s.at_t_f.theta - r.at_t_f.theta,
        );
    }
}
