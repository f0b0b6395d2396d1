//! Criterion benchmarks of single launches: the cost a sweep pays per point.
//!
//! `cargo bench -p tipoff`; medians are recorded in `crates/tipoff/benches/README.md`.

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, Criterion};
use tipoff::{takeoff, Method, Model, Params, Rigid, SolverOptions};

fn with_method(p: Params, method: Method) -> Params {
    Params {
        solver: SolverOptions {
            method,
            ..p.solver.clone()
        },
        ..p
    }
}

fn launches(c: &mut Criterion) {
    let mut g = c.benchmark_group("launch");
    g.sample_size(30);
    let cases = [
        ("ee_n10", Params::case3()),
        (
            "ee_n50",
            Params {
                n_v: 50,
                n_g: 50,
                ..Params::case3()
            },
        ),
        ("rr_pseudo_rigid", Params::case1()),
        ("re_pseudo_rigid", Params::case2()),
        (
            "rr_truly_rigid",
            Params::case3().with_model(Model::RigidRigid, Rigid::True),
        ),
    ];
    for (name, p) in cases {
        for method in [Method::Esdirk34, Method::TrBdf2, Method::Bdf] {
            let p = with_method(p.clone(), method);
            // A method that cannot do a case (BDF on the pseudo-rigid ones) is skipped, not
            // benchmarked; the skip is printed.
            if let Err(e) = takeoff(&p) {
                eprintln!("skip {name}/{method:?}: {e}");
                continue;
            }
            g.bench_function(format!("{name}/{method:?}"), |b| {
                b.iter(|| takeoff(std::hint::black_box(&p)).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, launches);
criterion_main!(benches);
