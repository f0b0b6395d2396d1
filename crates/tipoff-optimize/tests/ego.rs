//! The surrogate-based method (`method = "ego"`, the cargo feature `ego`) on analytic problems
//! with known optima, through the engine's evaluator seam (no solver): the global optimum of
//! a constrained Branin that a local method misses, a one-dimensional monotone boundary with
//! a region that cannot be launched, the same files on 1 or 2 threads (egobox's own loops
//! and the launches), and a killed search resumed without repeating a launch.

use std::f64::consts::PI;
use std::path::Path;

use tipoff_optimize::{optimize, Report};
use tipoff_study::study::Point;
use tipoff_study::{Evaluate, Evaluation, Plan, SolverId};

mod common;
use common::{optimum, options, Analytic, Outputs};

/// `optimize` on a pool of `threads` threads (egobox-ego's parallel loops run there) with
/// `threads` launch threads.
fn run(plan: &Plan, dir: &Path, threads: usize, e: &Analytic) -> Report {
    let opts = options(dir, threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| optimize(plan, &opts, e)).unwrap()
}

/// Branin (Dixon & Szego) on x1 in [-5, 10], x2 in [0, 15] (global minima 0.397887 at
/// x1 = -pi, pi, 3 pi) subject to |x1 - 6.5| <= 2, which cuts all three off. For any x1,
/// f >= g(x1) = 10 (1 - 1/(8 pi)) cos x1 + 10, with equality at x2 = b x1^2 - c x1 + 6
/// (b = 5.1 / (4 pi^2), c = 5 / pi); on [4.5, 8.5] cos x1 is least at the end x1 = 8.5
/// (cos 8.5 = -0.602 against cos 4.5 = -0.211), so the constrained optimum is (8.5, x2*) with
/// x2* = 1.8054 in [0, 15], f* = g(8.5) = 4.2195 -- and the other end, (4.5, 5.41) with
/// f = 7.976, is a KKT point where a local method can stop. x1 = p_max / 1e4 - 10 on
/// p_max in [50 kN, 200 kN]; x2 = e_v_i_v / 1e6 - 1 on [1e6, 16e6].
fn branin_study(batch: usize, max_evaluations: usize) -> String {
    format!(
        "[study]\ndesign = \"optimize\"\nmethod = \"ego\"\nseed = 3\nbatch = {batch}\n\
         max_evaluations = {max_evaluations}\n\
         [[variable]]\nparam = \"p_max\"\nlow = 50000.0\nhigh = 200000.0\n\
         [[variable]]\nparam = \"e_v_i_v\"\nlow = 1e6\nhigh = 16e6\n\
         [objective]\nminimize = \"theta_dot_deg\"\n\
         [[constraint]]\noutput = \"w_cg_t_r\"\nabs_max = 2.0\n"
    )
}

fn branin(p: &Point) -> Outputs {
    let (x1, x2) = (p.params.p_max / 1e4 - 10.0, p.params.e_v_i_v / 1e6 - 1.0);
    let (b, c, t) = (5.1 / (4.0 * PI * PI), 5.0 / PI, 1.0 / (8.0 * PI));
    let f = (x2 - b * x1 * x1 + c * x1 - 6.0).powi(2) + 10.0 * (1.0 - t) * x1.cos() + 10.0;
    Ok(vec![("theta_dot_deg", f), ("w_cg_t_r", x1 - 6.5)])
}

fn branin_evaluator() -> Analytic {
    Analytic {
        id: SolverId::new("branin", "1", "Branin, |x1 - 6.5| <= 2"),
        f: branin,
    }
}

#[test]
fn branin_with_a_constraint_ends_at_its_global_constrained_optimum() {
    let plan = Plan::from_str(&branin_study(1, 40), Path::new("branin.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let r = run(&plan, dir.path(), 2, &branin_evaluator());
    assert!(r.designs.len() <= 40, "{} designs", r.designs.len());
    let best = &r.designs[r.best.unwrap()];
    let (x1, x2) = (best.values[0] / 1e4 - 10.0, best.values[1] / 1e6 - 1.0);
    let (b, c) = (5.1 / (4.0 * PI * PI), 5.0 / PI);
    let x2_star = b * 8.5 * 8.5 - c * 8.5 + 6.0;
    let f_star = 10.0 * (1.0 - 1.0 / (8.0 * PI)) * 8.5f64.cos() + 10.0;
    // Tolerances: egobox's search of its infill criterion stops at ftol 1e-4 on the unit
    // box, 1.5e-3 in x1; on the boundary f grows 7.7 per unit of x1 into the feasible side
    // (-10 (1 - 1/(8 pi)) sin 8.5), 0.012 in f, so f within 2e-2; f is quadratic in x2 at
    // the optimum, so x2 within sqrt(2e-2) = 0.14. The other KKT point is 3.76 higher.
    assert!((x1 - 8.5).abs() < 2e-3 && x1 <= 8.5, "x1 = {x1}");
    assert!((x2 - x2_star).abs() < 0.15, "x2 = {x2}, expected {x2_star}");
    assert!(
        (best.objective - f_star).abs() < 2e-2,
        "f = {}, expected {f_star}",
        best.objective
    );
    let o = optimum(dir.path());
    assert_eq!(o["status"], "found");
    assert_eq!(o["constraints"][0]["active"], true, "{o}");
}

/// Minimise l_g subject to 100 / l_g <= 12.5: the boundary l_g = 8 in closed form; launches
/// fail below l_g = 6 (a region that cannot be launched, infeasible anyway).
const MONOTONE: &str = "[study]\ndesign = \"optimize\"\nmethod = \"ego\"\nseed = 1\n\
    max_evaluations = 20\n\
    [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n\
    [objective]\nminimize = \"l_g\"\n\
    [[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 12.5\n";

fn monotone(p: &Point) -> Outputs {
    match p.params.l_g < 6.0 {
        true => Err(format!("no launch below 6 m (l_g = {})", p.params.l_g)),
        false => Ok(vec![("theta_dot_deg", 100.0 / p.params.l_g)]),
    }
}

#[test]
fn a_monotone_constraint_is_met_near_its_closed_form_boundary_and_failures_are_infeasible() {
    let plan = Plan::from_str(MONOTONE, Path::new("monotone.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = Analytic {
        id: SolverId::new("monotone", "1", "100 / l_g, failing below 6"),
        f: monotone,
    };
    let r = run(&plan, dir.path(), 1, &e);
    let best = &r.designs[r.best.unwrap()];
    let l = best.values[0];
    // Tolerance: egobox's infill search stops at ftol 1e-4 on the unit range (1e-3 m of the
    // 10 m), from the feasible side (the objective is the variable itself, the constraint's
    // surrogate smooth and monotone).
    assert!(
        (8.0..8.001).contains(&l),
        "l_g = {l}, expected 8 + [0, 1e-3)"
    );
    let failed: Vec<_> = r.designs.iter().filter(|a| a.values[0] < 6.0).collect();
    assert!(
        failed.iter().all(|a| !a.feasible && a.reason.is_some()),
        "{failed:?}"
    );
    let csv = std::fs::read_to_string(dir.path().join("evaluations.csv")).unwrap();
    assert_eq!(csv.lines().count(), r.designs.len() + 1, "{csv}");
    assert_eq!(
        csv.lines().filter(|l| l.contains(",not_assessed,")).count(),
        failed.len()
    );
}

#[test]
fn batches_give_the_same_files_on_1_or_2_threads_and_a_killed_search_resumes() {
    let plan = Plan::from_str(&branin_study(2, 20), Path::new("branin2.toml")).unwrap();
    let e = branin_evaluator();
    let files =
        |d: &Path| ["evaluations.csv", "optimum.json"].map(|f| std::fs::read(d.join(f)).unwrap());
    let one = tempfile::tempdir().unwrap();
    let full = run(&plan, one.path(), 1, &e);
    assert_eq!(full.resumed, 0);
    // 6 initial designs (5, and the remainder of 20 - 5 over batches of 2) and 7 batches of
    // 2: at most 20 designs, each launched once (a deterministic study: no verification
    // launch).
    assert!(full.designs.len() <= 20 && full.computed == full.designs.len());
    let written = files(one.path());
    let two = tempfile::tempdir().unwrap();
    let other = run(&plan, two.path(), 2, &e);
    assert_eq!(other.computed, full.computed);
    assert_eq!(files(two.path()), written, "1 and 2 threads");
    // Killed half way: the records file cut in the middle of a line, the results gone.
    let three = tempfile::tempdir().unwrap();
    let points = std::fs::read(one.path().join("points.jsonl")).unwrap();
    let cut = points.len() / 2;
    std::fs::write(three.path().join("points.jsonl"), &points[..cut]).unwrap();
    let resumed = run(&plan, three.path(), 2, &e);
    let kept = points[..cut].iter().filter(|&&b| b == b'\n').count();
    assert_eq!(resumed.resumed, kept);
    assert_eq!(resumed.computed, full.computed - kept);
    assert_eq!(files(three.path()), written, "the same search");
}

/// An integer variable (egobox's integers): minimise n_v in 2..=40 subject to
/// 100 / n_v <= 13, i.e. n_v >= 7.69, whose least integer solution is n_v = 8 (the boundary
/// between integers, so that the constraint's surrogate decides 7 and 8 by margins of
/// 0.04 and 0.10 limits, not by zero); every design tried an integer.
#[test]
fn an_integer_variable_ends_on_its_least_feasible_integer() {
    let text = "[study]\ndesign = \"optimize\"\nmethod = \"ego\"\nseed = 2\nmax_evaluations = 15\n\
        [[variable]]\nparam = \"n_v\"\nlow = 2\nhigh = 40\ninteger = true\n\
        [objective]\nminimize = \"n_v\"\n\
        [[constraint]]\noutput = \"theta_dot_deg\"\nmax = 13.0\n";
    let plan = Plan::from_str(text, Path::new("modes.toml")).unwrap();
    let e = Analytic {
        id: SolverId::new("modes", "1", "100 / n_v"),
        f: |p| Ok(vec![("theta_dot_deg", 100.0 / p.params.n_v as f64)]),
    };
    let dir = tempfile::tempdir().unwrap();
    let r = run(&plan, dir.path(), 1, &e);
    assert!(r.designs.iter().all(|a| a.values[0].fract() == 0.0));
    let tried: Vec<f64> = r.designs.iter().map(|a| a.values[0]).collect();
    assert_eq!(
        r.designs[r.best.unwrap()].values[0],
        8.0,
        "{tried:?}: {}",
        r.stop
    );
}

/// Breaks the records file after `after` launches (a directory where `points.jsonl` was), so
/// the engine cannot append the next batch's records.
struct BreaksTheRecords {
    inner: Analytic,
    dir: std::path::PathBuf,
    after: usize,
    count: std::sync::atomic::AtomicUsize,
}

impl Evaluate for BreaksTheRecords {
    fn id(&self) -> &SolverId {
        self.inner.id()
    }
    fn evaluate(&self, p: &Point) -> Evaluation {
        use std::sync::atomic::Ordering;
        if self.count.fetch_add(1, Ordering::SeqCst) + 1 == self.after {
            let f = self.dir.join("points.jsonl");
            std::fs::remove_file(&f).unwrap();
            std::fs::create_dir(&f).unwrap();
        }
        self.inner.evaluate(p)
    }
}

/// An engine error (here: the records file cannot be opened for the first iteration's
/// design, after the 5 of the initial design) stops the search and is returned, not folded
/// into egobox's failsafe; nothing is reported as an optimum.
#[test]
fn an_engine_error_stops_the_search_and_is_returned() {
    let plan = Plan::from_str(MONOTONE, Path::new("monotone.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = BreaksTheRecords {
        inner: Analytic {
            id: SolverId::new("monotone", "1", "100 / l_g, failing below 6"),
            f: monotone,
        },
        dir: dir.path().to_path_buf(),
        after: 5,
        count: Default::default(),
    };
    let err = optimize(&plan, &options(dir.path(), 1), &e).unwrap_err();
    assert!(
        matches!(err, tipoff_optimize::OptimizeError::Run(_)),
        "{err:?}"
    );
    assert!(format!("{err}").contains("points.jsonl"), "{err}");
    assert_eq!(e.count.load(std::sync::atomic::Ordering::SeqCst), 5);
    assert!(!dir.path().join("optimum.json").exists());
    let csv = std::fs::read_to_string(dir.path().join("evaluations.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        1 + 5,
        "the initial design logged: {csv}"
    );
}
