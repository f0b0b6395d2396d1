//! How close the default solver settings come to a tight-tolerance solve on random designs:
//! the accuracy check a faster default must pass (take-off pitch angle and rate within
//! `1e-5` relative of the same launch at `rtol = 1e-10`, `atol = 1e-12`).
//!
//! `cargo run --release -p tipoff --example tolerance_check -- [--points 200] [--seed 22]
//! [--jobs 1] [--show 5] [--strict] [--method M] [--reference M] [--tolscale F] [--horizon T]`:
//! `--method` (default: the default method) at `F` times the default tolerances, with
//! `solver.damped_mode_horizon = T` (default 0), against `--reference` (default: `rodas5p`,
//! a Rosenbrock method without Newton iterations, independent of the default ESDIRK's stages
//! and Newton) at the tight ones. (diffsol's `esdirk436`, the reference before, is not
//! converged at `rtol = 1e-10` on every draw: on draw 62 its pitch rate is 5.1e-7 and its
//! angle 4.4e-7 off the value that `esdirk547_fresh` and `rodas5p` agree on to 1e-12 at
//! `rtol = 1e-12`, against 3.4e-9 for `rodas5p` at `1e-10`; crates/tipoff/benches/README.md.)
//!
//! Designs are drawn over the ranges of `scripts/probe.py` (E I 1e5-1e9 N m^2 both beams,
//! log-uniform; rho A 100-1000 kg/m vehicle, 20-2000 kg/m guideway; damping 0-0.1; L_g 4-15 m;
//! d 1-3.9 m; r_1 d inside (0, d); theta_E 0.05-1.4 rad; t_b 0.02-0.3 s; P_max 2e4-2e5 N; N 1-20
//! per beam; Table 1 for the rest), one ChaCha8 stream per draw keyed by the seed, and kept in
//! draw order until `--points` designs have launched to `t_R` at both settings (a design the
//! model rejects, or that leaves the regime, is skipped and counted). The reference has the
//! same mode counts: this measures the integration error, not the modal truncation.
//!
//! Prints the largest relative errors of `theta(t_R)` and `theta'(t_R)` with the designs
//! that give them (a take-off value near zero makes a large relative error of a small
//! absolute one, so the largest absolute errors are printed too), how many designs exceed
//! `1e-5`, and the steps and right-hand sides of both settings. `--strict`: exit 1 if any
//! design exceeds `1e-5` in either value.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng as _, SeedableRng};

use tipoff::{takeoff, Method, Params, SolverOptions, Summary};

/// The accuracy target of the check (relative, both take-off values).
const TARGET: f64 = 1e-5;

/// ChaCha8 keyed by the seed, one stream per draw.
struct Rng(ChaCha8Rng);

impl Rng {
    fn new(seed: u64, index: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        r.set_stream(index);
        Rng(r)
    }
    /// Uniform in [0, 1).
    fn u(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.u()
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.uniform(lo.log10(), hi.log10()))
    }
    fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.0.next_u64() % (hi - lo + 1) as u64) as usize
    }
}

/// Draw `index`: a design over `scripts/probe.py`'s ranges.
fn draw(seed: u64, index: u64) -> Params {
    let mut r = Rng::new(seed, index);
    let d = r.uniform(1.0, 3.9);
    Params {
        e_v_i_v: r.log_uniform(1e5, 1e9),
        e_g_i_g: r.log_uniform(1e5, 1e9),
        rho_v_a_v: r.uniform(100.0, 1000.0),
        rho_g_a_g: r.uniform(20.0, 2000.0),
        xi_v: r.uniform(0.0, 0.1),
        xi_g: r.uniform(0.0, 0.1),
        l_g: r.uniform(4.0, 15.0),
        d,
        r1_d: d * r.uniform(0.001, 0.999),
        theta_e: r.uniform(0.05, 1.4),
        t_b: r.uniform(0.02, 0.3),
        p_max: r.uniform(2e4, 2e5),
        n_v: r.int(1, 20),
        n_g: r.int(1, 20),
        ..Params::default()
    }
}

/// The same launch at `rtol = 1e-10`, `atol = 1e-12`, by `method`.
fn tight(p: &Params, method: Method) -> Params {
    Params {
        solver: SolverOptions {
            method,
            rtol: 1e-10,
            atol: 1e-12,
            max_steps: 5_000_000,
            ..p.solver.clone()
        },
        ..p.clone()
    }
}

/// One design that launched at both settings.
struct Compared {
    draw: u64,
    n: (usize, usize),
    err_angle: f64,
    err_rate: f64,
    default: Summary,
    reference: Summary,
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Launch draw `i` at the tested settings and the reference; `None` if either does not
/// reach `t_R`.
fn compare(a: &Args, i: u64) -> Option<Compared> {
    let mut p = draw(a.seed, i);
    p.validate().ok()?;
    let reference = takeoff(&tight(&p, a.reference)).ok()?;
    p.solver.method = a.method;
    p.solver.damped_mode_horizon = a.horizon;
    p.solver.rtol *= a.tolscale;
    p.solver.atol *= a.tolscale;
    let default = takeoff(&p).ok()?;
    Some(Compared {
        draw: i,
        n: (p.n_v, p.n_g),
        err_angle: rel(default.theta_deg(), reference.theta_deg()),
        err_rate: rel(default.theta_dot_deg(), reference.theta_dot_deg()),
        default,
        reference,
    })
}

struct Args {
    /// The method tested (default: the default method) at `tolscale` times the default
    /// tolerances, and the reference's method (default: our Rodas5P, module docs).
    method: Method,
    reference: Method,
    tolscale: f64,
    /// `solver.damped_mode_horizon` of the tested launches, s (default 0).
    horizon: f64,
    points: usize,
    seed: u64,
    jobs: usize,
    show: usize,
    strict: bool,
}

impl Args {
    fn parse() -> Self {
        let mut a = Args {
            method: Method::default(),
            // An independent implementation: diffsol's SDIRK driver, not our own.
            reference: Method::Rodas5p,
            tolscale: 1.0,
            horizon: 0.0,
            points: 200,
            seed: 22,
            jobs: 1,
            show: 5,
            strict: false,
        };
        let argv: Vec<String> = std::env::args().skip(1).collect();
        let mut it = argv.iter();
        while let Some(flag) = it.next() {
            let mut value = |name: &str| -> usize {
                it.next()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or_else(|| panic!("{name} needs a non-negative integer"))
            };
            let method = |name: Option<&String>| match name.map(String::as_str) {
                Some("esdirk34") => Method::Esdirk34,
                Some("esdirk436") => Method::Esdirk436,
                Some("esdirk547") => Method::Esdirk547,
                Some("esdirk436_fresh") => Method::Esdirk436Fresh,
                Some("esdirk547_fresh") => Method::Esdirk547Fresh,
                Some("tr_bdf2") => Method::TrBdf2,
                Some("rodas5p") => Method::Rodas5p,
                other => panic!("unknown method {other:?}"),
            };
            match flag.as_str() {
                "--method" => a.method = method(it.next()),
                "--reference" => a.reference = method(it.next()),
                "--tolscale" => {
                    a.tolscale = it
                        .next()
                        .and_then(|v| v.parse().ok())
                        .expect("--tolscale needs a number")
                }
                "--horizon" => {
                    a.horizon = it
                        .next()
                        .and_then(|v| v.parse().ok())
                        .expect("--horizon needs a number, s")
                }
                "--points" => a.points = value("--points"),
                "--seed" => a.seed = value("--seed") as u64,
                "--jobs" => a.jobs = value("--jobs").max(1),
                "--show" => a.show = value("--show"),
                "--strict" => a.strict = true,
                other => panic!("unknown argument {other}"),
            }
        }
        a
    }
}

/// Draws in order until `points` designs compared; `(compared, draws skipped)`.
fn run(a: &Args) -> (Vec<Compared>, usize) {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<Compared>>> = Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..a.jobs {
            sc.spawn(|| {
                while done.load(Ordering::Relaxed) < a.points {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let c = compare(a, i as u64);
                    if c.is_some() {
                        done.fetch_add(1, Ordering::Relaxed);
                    }
                    let mut v = out.lock().unwrap();
                    if v.len() <= i {
                        v.resize_with(i + 1, || None);
                    }
                    v[i] = c;
                }
            });
        }
    });
    // Keep the first `points` compared designs in draw order (the same set on any thread
    // count: every draw before the last kept one was tried).
    let all = out.into_inner().unwrap();
    let mut kept = Vec::new();
    let mut skipped = 0;
    for c in all {
        if kept.len() == a.points {
            break;
        }
        match c {
            Some(c) => kept.push(c),
            None => skipped += 1,
        }
    }
    (kept, skipped)
}

fn show_worst(v: &[Compared], show: usize, key: fn(&Compared) -> f64, what: &str) {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| key(&v[b]).total_cmp(&key(&v[a])));
    println!("largest {what} errors:");
    for &i in idx.iter().take(show) {
        let c = &v[i];
        println!(
            "  draw {:>4} (n_v {:>2}, n_g {:>2}): {:.2e}  theta {:.10} deg, rate {:.10} deg/s (ref {:.10}, {:.10}); steps {} vs {}",
            c.draw,
            c.n.0,
            c.n.1,
            key(c),
            c.default.theta_deg(),
            c.default.theta_dot_deg(),
            c.reference.theta_deg(),
            c.reference.theta_dot_deg(),
            c.default.stats().steps,
            c.reference.stats().steps,
        );
    }
}

fn main() {
    let a = Args::parse();
    let (v, skipped) = run(&a);
    let max = |f: fn(&Compared) -> f64| v.iter().map(f).fold(0.0, f64::max);
    let over = |f: fn(&Compared) -> f64| v.iter().filter(|c| f(c) > TARGET).count();
    let total = |f: fn(&Summary) -> usize| -> usize { v.iter().map(|c| f(&c.default)).sum() };
    let total_ref = |f: fn(&Summary) -> usize| -> usize { v.iter().map(|c| f(&c.reference)).sum() };
    let angle = |c: &Compared| c.err_angle;
    let rate = |c: &Compared| c.err_rate;
    println!(
        "{} designs (seed {}; {} draws skipped: invalid or not launched at both settings)",
        v.len(),
        a.seed,
        skipped
    );
    println!(
        "theta(t_R):  max rel error {:.2e}, {} designs over {TARGET:.0e}",
        max(angle),
        over(angle)
    );
    println!(
        "theta'(t_R): max rel error {:.2e}, {} designs over {TARGET:.0e}",
        max(rate),
        over(rate)
    );
    let abs_angle = |c: &Compared| (c.default.theta_deg() - c.reference.theta_deg()).abs();
    let abs_rate = |c: &Compared| (c.default.theta_dot_deg() - c.reference.theta_dot_deg()).abs();
    println!(
        "max abs error: theta(t_R) {:.2e} deg, theta'(t_R) {:.2e} deg/s",
        max(abs_angle),
        max(abs_rate)
    );
    println!(
        "default: {} steps, {} rhs; reference: {} steps, {} rhs",
        total(|s| s.stats().steps),
        total(|s| s.stats().rhs_evals),
        total_ref(|s| s.stats().steps),
        total_ref(|s| s.stats().rhs_evals),
    );
    show_worst(&v, a.show, angle, "angle");
    show_worst(&v, a.show, rate, "rate");
    if a.strict && (over(angle) > 0 || over(rate) > 0) {
        std::process::exit(1);
    }
}
