//! Case 3 of the paper (Table 1): t_F, t_R, pitch angle and rate at t_R for the E.E., R.E. and
//! R.R. models, beside the published values and the relative difference.
//!
//! Run with `cargo run --release --example case3`.

use tipoff::reference::{self, Published};
use tipoff::{takeoff, Model, Params, Rigid, Summary};

/// Relative difference in magnitude: negative when ours is smaller in magnitude.
fn rel(got: f64, published: f64) -> String {
    format!(
        "{:+.2} %",
        100.0 * (got.abs() - published.abs()) / published.abs()
    )
}

fn row(label: &str, s: &Summary, published: Option<&Published>) {
    let (th, rate) = (s.theta_deg(), s.theta_dot_deg());
    match published {
        Some(p) => println!(
            "{label:<28} {th:>9.4} {:>9.4} {:>9}   {rate:>9.3} {:>9.3} {:>9}",
            p.theta_deg,
            rel(th, p.theta_deg),
            p.theta_dot_deg,
            rel(rate, p.theta_dot_deg)
        ),
        None => println!(
            "{label:<28} {th:>9.4} {:>9} {:>9}   {rate:>9.3} {:>9} {:>9}",
            "", "", "", ""
        ),
    }
}

fn main() -> Result<(), tipoff::SolveError> {
    let ee = takeoff(&Params::case3())?;
    println!("Case 3, Table 1 (paper conventions, N = 10, printed equations)");
    println!(
        "t_F = {:.4} s (published {:.4}), t_R = {:.4} s (published {:.4})\n",
        ee.t_f,
        reference::T_F,
        ee.t_r,
        reference::T_R
    );
    println!(
        "{:<28} {:>9} {:>9} {:>9}   {:>9} {:>9} {:>9}",
        "model", "theta", "paper", "diff", "rate", "paper", "diff"
    );
    println!(
        "{:<28} {:>9} {:>9} {:>9}   {:>9} {:>9} {:>9}",
        "", "deg", "deg", "", "deg/s", "deg/s", ""
    );
    row("E.E.", &ee, Some(&reference::CASE3_EE));
    let re_pseudo = takeoff(&Params::case3().with_model(Model::RigidElastic, Rigid::Pseudo))?;
    row(
        "R.E. (EI_v = 1.2e15)",
        &re_pseudo,
        Some(&reference::CASE3_RE),
    );
    let re_true = takeoff(&Params::case3().with_model(Model::RigidElastic, Rigid::True))?;
    row("R.E. (rigid vehicle)", &re_true, Some(&reference::CASE3_RE));
    let rr_pseudo = takeoff(&Params::case3().with_model(Model::RigidRigid, Rigid::Pseudo))?;
    row("R.R. (EI = 1.2e15, printed)", &rr_pseudo, None);
    let rr_true = takeoff(&Params::case3().with_model(Model::RigidRigid, Rigid::True))?;
    row("R.R. (rigid, printed)", &rr_true, None);
    let yz = takeoff(&Params::case3().with_model(Model::YaoZhang, Rigid::True))?;
    row("R.R. Yao & Zhang (full)", &yz, Some(&reference::CASE3_RR));
    println!(
        "\ndiff: (|ours| - |paper|) / |paper|.\n\
         R.E.: the published R.E. numbers use a 'guideway formulation' the paper never defines\n\
         for the tip-off phase (docs/MODEL.md); ours are shown beside them, not tuned to them."
    );
    if ee.contact_pulled() {
        println!("note: a shoe force went negative in E.E. (the rigid contact pulled).");
    }
    Ok(())
}
