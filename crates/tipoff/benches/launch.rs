//! Criterion benchmarks of single launches: the cost a sweep pays per point.
//!
//! `cargo bench -p tipoff --bench launch`; medians are recorded in
//! `crates/tipoff/benches/README.md`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use tipoff::{takeoff, Method, Model, Params, Rigid, Shoes, SolverOptions};

fn with_method(p: Params, method: Method) -> Params {
    Params {
        solver: SolverOptions {
            method,
            ..p.solver.clone()
        },
        ..p
    }
}

fn bench(c: &mut Criterion, group: &str, samples: usize, cases: Vec<(String, Params)>) {
    let mut g = c.benchmark_group(group);
    g.sample_size(samples);
    for (name, p) in cases {
        g.bench_function(name, |b| {
            b.iter(|| takeoff(std::hint::black_box(&p)).expect("launch"))
        });
    }
    g.finish();
}

fn launches(c: &mut Criterion) {
    // The three of the targets: E.E. N = 10, E.E. N = 50, pseudo-rigid (EI = 1.2e15) -- Case 2 (R.E.)
    // and Case 1 (R.R.) -- all with the default method; and the truly rigid R.R. for scale.
    bench(
        c,
        "launch",
        20,
        vec![
            ("ee_n10".into(), Params::case3()),
            ("re_pseudo_rigid_case2".into(), Params::case2()),
            ("rr_pseudo_rigid_case1".into(), Params::case1()),
            (
                "rr_truly_rigid".into(),
                Params::case3().with_model(Model::RigidRigid, Rigid::True),
            ),
        ],
    );
    bench(
        c,
        "launch_slow",
        10,
        vec![(
            "ee_n50".into(),
            Params {
                n_v: 50,
                n_g: 50,
                ..Params::case3()
            },
        )],
    );
    // Method comparison on E.E. N = 10 and the pseudo-rigid R.R. (the measurement behind the
    // default; BDF cannot do the pseudo-rigid cases at all, see ARCHITECTURE.md).
    let mut cases = Vec::new();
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
        cases.push((
            format!("ee_n10/{method:?}"),
            with_method(Params::case3(), method),
        ));
    }
    for method in [
        Method::Esdirk547Fresh,
        Method::Esdirk436Fresh,
        Method::Rodas5p,
        Method::Esdirk436,
        Method::Esdirk547,
        Method::Esdirk34,
        Method::TrBdf2,
    ] {
        cases.push((
            format!("rr_pseudo_rigid/{method:?}"),
            with_method(Params::case1(), method),
        ));
    }
    bench(c, "method", 10, cases);
    // Resting shoes against captive ones on the same designs of the Figs. 17-18
    // grid: M_r = R_r = 5 (the rear shoe lifts off in tip-off and stays off), M_r = R_r =
    // 0.1 (two lift-offs and two plastic closures), the same with restitution 0.5 (14
    // impacts: bounces until the chattering closure).
    let point = |m_r: f64, r_r: f64| {
        let mut p = Params::case3();
        p.rho_g_a_g = p.m_v() / (m_r * p.l_g);
        p.e_g_i_g = p.e_v_i_v / r_r;
        p
    };
    let resting = |p: &Params, e: f64| Params {
        shoes: Shoes::RESTING,
        restitution: e,
        ..p.clone()
    };
    let (soft, stiff) = (point(5.0, 5.0), point(0.1, 0.1));
    bench(
        c,
        "shoes",
        20,
        vec![
            ("captive_mr5_rr5".into(), soft.clone()),
            ("resting_mr5_rr5".into(), resting(&soft, 0.0)),
            ("captive_mr0.1_rr0.1".into(), stiff.clone()),
            ("resting_mr0.1_rr0.1".into(), resting(&stiff, 0.0)),
            ("resting_e0.5_mr0.1_rr0.1".into(), resting(&stiff, 0.5)),
        ],
    );
}

criterion_group!(benches, launches);
criterion_main!(benches);
