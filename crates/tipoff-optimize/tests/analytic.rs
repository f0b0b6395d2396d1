//! The searches on analytic problems with known optima, through the engine's evaluator seam
//! (no solver): the optimum found, the files written, resume without repeating a launch, the
//! same files on 1 or 2 threads.

use std::f64::consts::PI;
use std::path::Path;

use serde_json::json;
use tipoff_optimize::cobyla_search::CONSTRAINT_MARGIN;
use tipoff_optimize::optimize;
use tipoff_study::study::Point;
use tipoff_study::{Plan, SolverId};

mod common;
use common::{optimum, options, Analytic};

/// Minimise l_g subject to 100 / l_g <= 12.5: the boundary l_g = 8 in closed form. COBYLA
/// searches it [`CONSTRAINT_MARGIN`] (0.1 %) inside, 100 / l_g <= 12.5 (1 - m), whose boundary
/// is 8 / (1 - m) = 8.008, and stops when its simplex is 1e-4 of the range (10 m): feasible,
/// and no further from 8 than the margin and 1e-3 m (its last iterates may lie a little
/// inside the margin: measured 1.5e-3 m).
const MONOTONE: &str = "[study]\ndesign = \"optimize\"\nmax_evaluations = 60\n\
    [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n\
    [objective]\nminimize = \"l_g\"\n\
    [[constraint]]\noutput = \"theta_dot_deg\"\nabs_max = 12.5\n";

fn monotone(p: &Point) -> Vec<(&'static str, f64)> {
    vec![("theta_dot_deg", 100.0 / p.params.l_g)]
}

#[test]
fn a_monotone_constraint_is_met_on_its_closed_form_boundary() {
    let plan = Plan::from_str(MONOTONE, Path::new("monotone.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = Analytic {
        id: SolverId::new("monotone", "1", "100 / l_g"),
        f: |p| Ok(monotone(p)),
    };
    let r = optimize(&plan, &options(dir.path(), 1), &e).unwrap();
    let best = &r.designs[r.best.unwrap()];
    let l = best.values[0];
    let searched = 8.0 / (1.0 - CONSTRAINT_MARGIN);
    assert!(
        l >= 8.0 && l < searched + 1e-3,
        "l_g = {l}, expected in [8, {searched} + 1e-3)"
    );
    let o = optimum(dir.path());
    assert_eq!(o["status"], "found");
    assert_eq!(o["design"]["l_g"], json!(l));
    assert_eq!(o["constraints"][0]["active"], true, "{o}");
    assert_eq!(o["verification"]["kind"], "deterministic");
    let csv = std::fs::read_to_string(dir.path().join("evaluations.csv")).unwrap();
    assert_eq!(csv.lines().count(), r.designs.len() + 1, "{csv}");
    assert!(csv.starts_with("evaluation,l_g,status,objective,constraint_0_theta_dot_deg,"));
}

/// Branin (Dixon & Szego) on x1 in [-5, 10], x2 in [0, 15], its global minima 0.397887 at
/// (-pi, 12.275), (pi, 2.275), (9.42478, 2.475); with x1 >= 4 the constrained problem has a
/// KKT point on the bound: f(4, x2) is least at x2 = 16 b - 4 c + 6 (b = 5.1 / (4 pi^2),
/// c = 5 / pi), where f = 10 (1 - 1/(8 pi)) cos 4 + 10 = 3.72372 and df/dx1 = -10 (1 - 1/(8 pi))
/// sin 4 > 0, so f grows into the feasible side. A local method from the box's centre
/// (2.5, 7.5) descends towards (pi, 2.275), which the bound cuts off, and ends there: at
/// x1 = 4 (1 + m), the bound searched [`CONSTRAINT_MARGIN`] inside.
/// x1 = p_max / 1e4 - 10 on p_max in [50 kN, 200 kN]; x2 = e_v_i_v / 1e6 - 1 on [1e6, 16e6].
const BRANIN: &str = "[study]\ndesign = \"optimize\"\nmax_evaluations = 300\n\
    [[variable]]\nparam = \"p_max\"\nlow = 50000.0\nhigh = 200000.0\n\
    [[variable]]\nparam = \"e_v_i_v\"\nlow = 1e6\nhigh = 16e6\n\
    [objective]\nminimize = \"theta_dot_deg\"\n\
    [[constraint]]\noutput = \"w_cg_t_r\"\nmin = 4.0\n";

fn branin(p: &Point) -> Vec<(&'static str, f64)> {
    let (x1, x2) = (p.params.p_max / 1e4 - 10.0, p.params.e_v_i_v / 1e6 - 1.0);
    let (b, c, t) = (5.1 / (4.0 * PI * PI), 5.0 / PI, 1.0 / (8.0 * PI));
    let f = (x2 - b * x1 * x1 + c * x1 - 6.0).powi(2) + 10.0 * (1.0 - t) * x1.cos() + 10.0;
    vec![("theta_dot_deg", f), ("w_cg_t_r", x1)]
}

#[test]
fn branin_with_a_bound_ends_on_its_kkt_point() {
    let plan = Plan::from_str(BRANIN, Path::new("branin.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = Analytic {
        id: SolverId::new("branin", "1", "Branin"),
        f: |p| Ok(branin(p)),
    };
    let r = optimize(&plan, &options(dir.path(), 2), &e).unwrap();
    let best = &r.designs[r.best.unwrap()];
    let (x1, x2) = (best.values[0] / 1e4 - 10.0, best.values[1] / 1e6 - 1.0);
    let (b, c) = (5.1 / (4.0 * PI * PI), 5.0 / PI);
    let x1_kkt = 4.0 * (1.0 + CONSTRAINT_MARGIN);
    let x2_kkt = b * x1_kkt * x1_kkt - c * x1_kkt + 6.0;
    let f_kkt = 10.0 * (1.0 - 1.0 / (8.0 * PI)) * x1_kkt.cos() + 10.0;
    // Tolerances: the stop is 1e-4 of each range (1.5e-3 in x); f is flat in x2 at the
    // optimum (quadratic), linear in x1 with slope 7.27.
    assert!(
        (x1 - x1_kkt).abs() < 2e-3 && x1 >= 4.0,
        "x1 = {x1}, expected {x1_kkt}"
    );
    assert!((x2 - x2_kkt).abs() < 2e-2, "x2 = {x2}, expected {x2_kkt}");
    assert!(
        (best.objective - f_kkt).abs() < 2e-2,
        "f = {}, expected {f_kkt}",
        best.objective
    );
}

#[test]
fn a_killed_search_resumes_without_repeating_a_launch_and_threads_do_not_matter() {
    let plan = Plan::from_str(BRANIN, Path::new("branin.toml")).unwrap();
    let e = Analytic {
        id: SolverId::new("branin", "1", "Branin"),
        f: |p| Ok(branin(p)),
    };
    let one = tempfile::tempdir().unwrap();
    let full = optimize(&plan, &options(one.path(), 1), &e).unwrap();
    assert_eq!(full.resumed, 0);
    let files =
        |d: &Path| ["evaluations.csv", "optimum.json"].map(|f| std::fs::read(d.join(f)).unwrap());
    let written = files(one.path());
    // Rerun, on 2 threads: everything found, the same files.
    let again = optimize(&plan, &options(one.path(), 2), &e).unwrap();
    assert_eq!((again.computed, again.resumed), (0, full.computed));
    assert_eq!(files(one.path()), written);
    // Killed half way: the records file cut in the middle of a line, the results gone.
    let two = tempfile::tempdir().unwrap();
    let points = std::fs::read(one.path().join("points.jsonl")).unwrap();
    let cut = points.len() / 2;
    std::fs::write(two.path().join("points.jsonl"), &points[..cut]).unwrap();
    let resumed = optimize(&plan, &options(two.path(), 2), &e).unwrap();
    let kept = points[..cut].iter().filter(|&&b| b == b'\n').count();
    assert_eq!(resumed.resumed, kept);
    assert_eq!(resumed.computed, full.computed - kept);
    assert_eq!(files(two.path()), written, "the same search");
}

/// Under a +-5 % uniform tolerance on p_max, theta_dot_deg = 100 / l_g * p_max / 70 kN, and
/// P(|theta_dot_deg| > 12.5) <= 0.05 at 95 % confidence on 200 inner samples: at most 4 of
/// them beyond (`allowed_exceedances`), so the boundary is where the 5th largest p_max
/// factor q5 of the fixed sample meets 12.5: l_g = 8 q5, searched [`CONSTRAINT_MARGIN`]
/// inside, at 8 q5 / (1 - m). The fresh sample (2000 on
/// another seed) then confirms: its probability is about 4/200 = 2 % (at most the 5 % a
/// sample exactly at the bound would have), far enough below 5 % for its one-sided upper
/// bound.
#[test]
fn a_probability_constraint_holds_with_confidence_and_the_fresh_sample_confirms_it() {
    let text = format!(
        "{}probability_max = 0.05\n[[uncertain]]\nparam = \"p_max\"\ntolerance = 0.05\n",
        MONOTONE.replace("[study]\n", "[study]\nsamples = 200\nseed = 5\n")
    );
    let plan = Plan::from_str(&text, Path::new("robust.toml")).unwrap();
    let e = Analytic {
        id: SolverId::new("robust", "1", "100 / l_g * p_max / 70000"),
        f: |p| {
            Ok(vec![(
                "theta_dot_deg",
                100.0 / p.params.l_g * p.params.p_max / 70000.0,
            )])
        },
    };
    let dir = tempfile::tempdir().unwrap();
    let r = optimize(&plan, &options(dir.path(), 2), &e).unwrap();
    let l = r.designs[r.best.unwrap()].values[0];
    let mut q: Vec<f64> = plan.points[..200]
        .iter()
        .map(|p| p.params.p_max / 70000.0)
        .collect();
    q.sort_by(|a, b| b.total_cmp(a));
    let boundary = 8.0 * q[4];
    let searched = boundary / (1.0 - CONSTRAINT_MARGIN);
    assert!(
        l >= boundary && l < searched + 1e-3,
        "l_g = {l}, expected in [{boundary}, {searched} + 1e-3)"
    );
    let o = optimum(dir.path());
    let v = &o["verification"];
    assert_eq!(
        (v["kind"].as_str(), v["samples"].as_u64()),
        (Some("fresh_sample"), Some(2000))
    );
    assert_eq!(v["confirmed"], true, "{v}");
    // Two-sided 95 % intervals reported beside it.
    assert!(v["constraints"][0]["wilson_95"].is_array());
}

/// The baseline on the monotone problem: a Latin hypercube of 20 designs over [4, 14] puts
/// one design in each 0.5 m stratum, so the best feasible one lies in the stratum above the
/// boundary l_g = 8: [8, 8.5). COBYLA, with the same budget, ends within 1e-2 of 8.
#[test]
fn the_random_baseline_finds_the_stratum_above_the_boundary() {
    let text = MONOTONE
        .replace("max_evaluations = 60", "max_evaluations = 20")
        .replace("[study]\n", "[study]\nmethod = \"random\"\nseed = 4\n");
    let plan = Plan::from_str(&text, Path::new("random.toml")).unwrap();
    let e = Analytic {
        id: SolverId::new("monotone", "1", "100 / l_g"),
        f: |p| Ok(monotone(p)),
    };
    let dir = tempfile::tempdir().unwrap();
    let r = optimize(&plan, &options(dir.path(), 2), &e).unwrap();
    assert_eq!(r.designs.len(), 20);
    let mut strata: Vec<usize> = r
        .designs
        .iter()
        .map(|d| ((d.values[0] - 4.0) / 0.5) as usize)
        .collect();
    strata.sort();
    assert_eq!(
        strata,
        (0..20).collect::<Vec<_>>(),
        "one design per stratum"
    );
    let l = r.designs[r.best.unwrap()].values[0];
    assert!((8.0..8.5).contains(&l), "best l_g = {l}");
    assert!(r.stop.contains("20 Latin-hypercube designs"), "{}", r.stop);
    let cobyla = Plan::from_str(
        &MONOTONE.replace("max_evaluations = 60", "max_evaluations = 20"),
        Path::new("c.toml"),
    )
    .unwrap();
    let d2 = tempfile::tempdir().unwrap();
    let c = optimize(&cobyla, &options(d2.path(), 2), &e).unwrap();
    let lc = c.designs[c.best.unwrap()].values[0];
    assert!(
        c.designs.len() <= 20 && lc < l && lc - 8.0 < 1e-2,
        "cobyla {lc}, random {l}"
    );
}

/// Minimise l_g on [4, 14] with no constraint, where every design below l_g = 8 cannot be
/// launched (a failed launch, as a design out of the model's regime is): the optimum is the
/// region's edge, l_g = 8 in closed form. With no constraint to carry the violation of a
/// design that cannot be assessed, the search used to see l_g = 4 as the best design (the
/// objective is the variable, known without a launch), converge onto it, and report the start
/// design (l_g = 9, the box's middle, its only feasible one) as a converged optimum. The
/// search's stop is 1e-4 of the range (1e-3 m) around the edge; its iterates that cross it
/// are infeasible, so the best feasible one lies in [8, 8 + 1e-2).
#[test]
fn an_unconstrained_search_ends_at_the_edge_of_the_designs_it_can_assess() {
    let text = "[study]\ndesign = \"optimize\"\nmax_evaluations = 60\n\
        [[variable]]\nparam = \"l_g\"\nlow = 4.0\nhigh = 14.0\n\
        [objective]\nminimize = \"l_g\"\n";
    let plan = Plan::from_str(text, Path::new("edge.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = Analytic {
        id: SolverId::new("edge", "1", "fails below l_g = 8"),
        f: |p| match p.params.l_g < 8.0 {
            true => Err(format!("l_g = {} below 8", p.params.l_g)),
            false => Ok(monotone(p)),
        },
    };
    let r = optimize(&plan, &options(dir.path(), 1), &e).unwrap();
    let l = r.designs[r.best.unwrap()].values[0];
    assert!((8.0..8.01).contains(&l), "l_g = {l}, expected in [8, 8.01)");
    assert!(r.designs.iter().all(|d| d.feasible == d.reason.is_none()));
    assert_eq!(optimum(dir.path())["design"]["l_g"], json!(l));
}
