//! The validation launches of Sec. 3: Cases 1-3 under each model, the mode-count and
//! tolerance convergence runs (Figs. 9-10) and the output-grid runs, computed in parallel
//! across launches (each launch is sequential).

use rayon::prelude::*;
use tipoff::{simulate, Model, Params, Rigid, Sample, Solution};

use super::claims::{GridRun, ToleranceRun};
use super::error::ReproduceError;

/// A named launch of the reproduction.
#[derive(Clone, Debug)]
pub struct Case {
    /// Key the figures and claims refer to.
    pub key: &'static str,
    /// What it is, for the report.
    pub label: &'static str,
    /// Its parameters.
    pub params: Params,
}

/// The launches with full histories. Cases 1 and 3 share the rigid-body models (R.R. does
/// not see the rigidities), and Case 2's E.E. with `EI_v = 1.2e15` is also the pseudo-rigid
/// R.E. of Case 3.
pub fn cases() -> Vec<Case> {
    let n = |n: usize| Params {
        n_v: n,
        n_g: n,
        ..Params::case3()
    };
    vec![
        Case {
            key: "c3_ee",
            label: "Case 3 E.E. (Table 1, N = 10)",
            params: Params::case3(),
        },
        Case {
            key: "c3_n1",
            label: "Case 3 E.E., N = 1",
            params: n(1),
        },
        Case {
            key: "c3_n50",
            label: "Case 3 E.E., N = 50",
            params: n(50),
        },
        Case {
            key: "c3_re",
            label: "R.E., truly rigid vehicle on the Table 1 guideway",
            params: Params::case3().with_model(Model::RigidElastic, Rigid::True),
        },
        Case {
            key: "c2_ee",
            label: "Case 2: E.E. with EI_v = 1.2e15 (= pseudo-rigid R.E.)",
            params: Params::case2(),
        },
        Case {
            key: "c1_pseudo",
            label: "Case 1: E.E. with EI_v = EI_g = 1.2e15 (= pseudo-rigid R.R.)",
            params: Params::case1(),
        },
        Case {
            key: "c1_re",
            label: "Case 1: R.E., truly rigid vehicle, EI_g = 1.2e15",
            params: Params {
                e_g_i_g: 1.2e15,
                ..Params::case3().with_model(Model::RigidElastic, Rigid::True)
            },
        },
        Case {
            key: "rr_true",
            label: "R.R., truly rigid bodies, printed pivot term",
            params: Params::case3().with_model(Model::RigidRigid, Rigid::True),
        },
        Case {
            key: "yao_zhang",
            label: "R.R. of Yao & Zhang: truly rigid bodies, full pivot term",
            params: Params::case3().with_model(Model::YaoZhang, Rigid::True),
        },
    ]
}

/// Tolerances of the Fig. 10 runs (`atol = rtol / 100`, the default's ratio). The smallest is
/// the reference.
pub const TOLERANCES: [f64; 4] = [1e-4, 1e-6, 1e-8, 1e-10];

/// Output grids of the output-grid runs, s. 1e-4 s is the paper's and the default.
pub const GRIDS: [f64; 4] = [1e-2, 1e-3, 1e-4, 1e-5];

/// Every launch of the reproduction, computed.
#[derive(Clone, Debug)]
pub struct CaseRuns {
    /// The [`cases`] with their labels and solutions.
    pub runs: Vec<(Case, Solution)>,
    /// Case 3 at each of [`TOLERANCES`].
    pub tolerance: Vec<ToleranceRun>,
    /// The histories of those runs, by rtol.
    pub tolerance_histories: Vec<(f64, Vec<Sample>)>,
    /// Case 3 summaries at each of [`GRIDS`].
    pub grid: Vec<GridRun>,
    /// The histories of those runs, by output spacing.
    pub grid_histories: Vec<(f64, Vec<Sample>)>,
}

impl CaseRuns {
    /// The solution of case `key` (a key of [`cases`]; panics on an unknown key, which is a
    /// programming error in this module).
    pub fn get(&self, key: &str) -> &Solution {
        &self
            .runs
            .iter()
            .find(|(c, _)| c.key == key)
            .unwrap_or_else(|| panic!("no case {key}"))
            .1
    }
}

#[allow(clippy::large_enum_variant)] // a dozen jobs, moved once each
enum Job {
    Case(Case),
    Tol(f64),
    Grid(f64),
}

#[allow(clippy::large_enum_variant)]
enum Done {
    Case(Case, Solution),
    Tol(f64, Solution),
    Grid(f64, Solution),
}

/// Run every launch on `jobs` threads. Results are collected in a fixed order, so they do not
/// depend on the thread count.
pub fn run_all(jobs: usize) -> Result<CaseRuns, ReproduceError> {
    let mut work: Vec<Job> = cases().into_iter().map(Job::Case).collect();
    work.extend(TOLERANCES.iter().map(|&t| Job::Tol(t)));
    work.extend(GRIDS.iter().map(|&g| Job::Grid(g)));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| ReproduceError::Pool(e.to_string()))?;
    let done: Vec<Result<Done, ReproduceError>> = pool.install(|| {
        work.into_par_iter()
            .map(|job| match job {
                Job::Case(c) => {
                    let s = solve(c.label.to_string(), simulate(&c.params))?;
                    Ok(Done::Case(c, s))
                }
                Job::Tol(rtol) => {
                    let mut p = Params::case3();
                    p.solver.rtol = rtol;
                    p.solver.atol = rtol / 100.0;
                    let s = solve(format!("Case 3 at rtol {rtol:e}"), simulate(&p))?;
                    Ok(Done::Tol(rtol, s))
                }
                Job::Grid(dt) => {
                    let p = Params {
                        output_dt: dt,
                        ..Params::case3()
                    };
                    let s = solve(format!("Case 3 on a {dt:e} s grid"), simulate(&p))?;
                    Ok(Done::Grid(dt, s))
                }
            })
            .collect()
    });
    let mut out = CaseRuns {
        runs: Vec::new(),
        tolerance: Vec::new(),
        tolerance_histories: Vec::new(),
        grid: Vec::new(),
        grid_histories: Vec::new(),
    };
    for d in done {
        match d? {
            Done::Case(c, s) => out.runs.push((c, s)),
            Done::Tol(rtol, s) => {
                let sm = &s.summary;
                out.tolerance.push(ToleranceRun {
                    rtol,
                    theta_t_r: sm.at_t_r.theta,
                    theta_dot_t_r: sm.at_t_r.theta_dot,
                    steps: sm.stats().steps,
                });
                out.tolerance_histories.push((rtol, s.history));
            }
            Done::Grid(dt, s) => {
                out.grid.push(GridRun {
                    dt,
                    min_lambda_1: s.summary.min_lambda_1.value,
                    max_abs_theta: s.summary.max_abs_theta.value,
                });
                out.grid_histories.push((dt, s.history));
            }
        }
    }
    Ok(out)
}

fn solve<T>(case: String, r: Result<T, tipoff::SolveError>) -> Result<T, ReproduceError> {
    r.map_err(|source| ReproduceError::Solve { case, source })
}
