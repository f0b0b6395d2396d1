//! Measure the integrators on the paper's cases: wall time per launch, steps, right-hand-side
//! evaluations, and the take-off values. The numbers behind the default method
//! (ARCHITECTURE.md, "Integrator"). `cargo run --release --example methods`.

use std::time::Instant;
use tipoff::{takeoff, Method, Model, Params, Rigid, SolverOptions};

fn main() {
    let cases = [
        ("E.E. N=10", Params::case3()),
        (
            "E.E. N=50",
            Params {
                n_v: 50,
                n_g: 50,
                ..Params::case3()
            },
        ),
        ("Case 1 R.R. EI=1.2e15", Params::case1()),
        ("Case 2 R.E. EI=1.2e15", Params::case2()),
        (
            "R.R. truly rigid",
            Params::case3().with_model(Model::RigidRigid, Rigid::True),
        ),
    ];
    println!(
        "{:<24} {:<14} {:>10} {:>7} {:>8} {:>7} {:>12} {:>12}",
        "case", "method", "ms/launch", "steps", "rhs", "rejects", "theta deg", "rate deg/s"
    );
    for (name, p) in &cases {
        for method in [
            Method::Esdirk547Fresh,
            Method::Esdirk436Fresh,
            Method::Rodas5p,
            Method::Esdirk436,
            Method::Esdirk547,
            Method::Esdirk34,
            Method::TrBdf2,
            Method::Bdf,
        ] {
            let p = Params {
                solver: SolverOptions {
                    method,
                    ..p.solver.clone()
                },
                ..p.clone()
            };
            let t0 = Instant::now();
            let mut reps = 0;
            let mut last = None;
            while reps < 3 || (t0.elapsed().as_secs_f64() < 0.5 && reps < 200) {
                last = Some(takeoff(&p));
                reps += 1;
                if last.as_ref().is_some_and(|r| r.is_err()) {
                    break;
                }
            }
            let ms = 1e3 * t0.elapsed().as_secs_f64() / reps as f64;
            match last.unwrap() {
                Ok(s) => {
                    let st = s.stats();
                    println!(
                        "{name:<24} {:<14} {ms:>10.3} {:>7} {:>8} {:>7} {:>12.6} {:>12.5}",
                        format!("{method:?}"),
                        st.steps,
                        st.rhs_evals,
                        st.error_test_failures,
                        s.theta_deg(),
                        s.theta_dot_deg()
                    );
                }
                Err(e) => println!(
                    "{name:<24} {:<14} {ms:>10.3} failed: {e}",
                    format!("{method:?}")
                ),
            }
        }
    }
}
