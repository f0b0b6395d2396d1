//! Sampled designs: the [`Sampling`] a study's `[study] design`, `samples`, `seed`, its
//! `[[uncertain]]` quantities and its `[limits]` check into (`design.rs`, `limits.rs`), the
//! rows of uncertain values that a [`Plan`](super::Plan) runs at every grid point.
//!
//! The sample set is a function of (study, seed) alone: row `r`'s value of uncertain quantity
//! `j` is the quantile, under `j`'s distribution, of a uniform number that depends only on
//! (seed, r, j) for Monte Carlo and Sobol' (and on N for the Latin hypercube), never on the
//! thread count or the order of work (`tipoff_stats`). The same rows run at every grid point
//! (common random numbers): a difference between two grid points is the design's, not the
//! samples'. Monte Carlo, Sobol' and Saltelli rows are extendable: raising `samples` keeps
//! every earlier row, so a rerun resumes them by key; a Latin hypercube of another size is
//! another set (its strata change).

use serde::Deserialize;

use crate::outputs::Output;
use crate::overrides;
use crate::text::num;
use tipoff_stats::{self as sample, Distribution};

/// How the points of a study are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignKind {
    /// The axes' grid, one launch per point (default).
    #[default]
    Grid,
    /// Independent pseudo-random samples (ChaCha8 streams per quantity).
    MonteCarlo,
    /// A Latin hypercube: each quantity's N strata hold one sample each.
    Lhs,
    /// Owen-scrambled Sobol' points (quasi-random, lower-discrepancy than Monte Carlo).
    Sobol,
    /// Saltelli's scheme for Sobol' indices: N base samples, N (k + 2) launches.
    Saltelli,
}

impl DesignKind {
    /// Every design, in the order messages list them.
    pub const ALL: [DesignKind; 5] = [
        DesignKind::Grid,
        DesignKind::MonteCarlo,
        DesignKind::Lhs,
        DesignKind::Sobol,
        DesignKind::Saltelli,
    ];

    /// The study-file name.
    pub fn as_str(self) -> &'static str {
        match self {
            DesignKind::Grid => "grid",
            DesignKind::MonteCarlo => "monte_carlo",
            DesignKind::Lhs => "lhs",
            DesignKind::Sobol => "sobol",
            DesignKind::Saltelli => "saltelli",
        }
    }

    /// Whether raising `samples` keeps the earlier rows.
    pub fn extendable(self) -> bool {
        !matches!(self, DesignKind::Lhs)
    }
}

/// What an uncertain quantity sets.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// A real-valued `Params` field (dotted).
    Field(String),
    /// `M_r`: sets `rho_g_a_g = m_v / (M_r l_g)` from the point's own `m_v`, `l_g`.
    MassRatio,
    /// `R_r`: sets `e_g_i_g = e_v_i_v / R_r`.
    RigidityRatio,
}

/// One `[[uncertain]]` quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertain {
    /// The name the study gives (`param`): a `Params` field, `mass_ratio` or `rigidity_ratio`;
    /// the column of the sampled values.
    pub param: String,
    /// What it sets.
    pub target: Target,
    /// Its distribution (checked).
    pub distribution: Distribution,
    /// The value `[base]` (or Table 1) gives, the default centre of the distribution.
    pub nominal: f64,
    /// How it was given, for `sweep check` and the metadata (`normal(mean = 70000, sd = 1750)`).
    pub spec: String,
    /// Whether its spread is a fraction of the value (`tolerance`, `lognormal`) rather than
    /// in the parameter's units: how a tolerance moves with the design ([`Uncertain::about`]).
    pub relative: bool,
    /// In an optimization, whether it is also a design variable: each sample is then the
    /// design's value moved by the sample's deviation from `nominal` ([`Uncertain::about`]).
    pub about_design: bool,
}

impl Uncertain {
    /// Sample `x` of this quantity moved to a design whose value is `design`: multiplied by
    /// `x / nominal` when the spread is relative (a `tolerance` or a log-normal stays that
    /// fraction of the design's value, and a positive quantity positive), else `design +
    /// (x - nominal)` (a spread in the parameter's units stays in them). The same random
    /// numbers at every design, so the statistics are smooth in it.
    pub fn about(&self, design: f64, x: f64) -> f64 {
        match self.relative && self.nominal != 0.0 {
            true => design * (x / self.nominal),
            false => design + (x - self.nominal),
        }
    }
}

/// One `[limits]` entry: the values of an output the flight control takes. A sampled design
/// counts the launches beyond it (`stats.csv`); a two-dimensional study's contour maps draw
/// it and grey the side beyond.
#[derive(Clone, Debug, PartialEq)]
pub struct Limit {
    /// The output.
    pub output: &'static Output,
    /// Exceeded when the value is below.
    pub min: Option<f64>,
    /// Exceeded when the value is above.
    pub max: Option<f64>,
    /// Exceeded when the magnitude is above.
    pub abs_max: Option<f64>,
}

impl Limit {
    /// Whether `x` lies beyond the limit (strictly: a value on the bound is inside).
    pub fn exceeded(&self, x: f64) -> bool {
        self.min.is_some_and(|m| x < m)
            || self.max.is_some_and(|m| x > m)
            || self.abs_max.is_some_and(|m| x.abs() > m)
    }

    /// `|theta_dot_deg| > 30`, `theta_deg < -5 or theta_deg > 5`: the event counted.
    pub fn text(&self) -> String {
        let n = self.output.name;
        let mut parts = Vec::new();
        if let Some(m) = self.abs_max {
            parts.push(format!("|{n}| > {}", num(m)));
        }
        if let Some(m) = self.min {
            parts.push(format!("{n} < {}", num(m)));
        }
        if let Some(m) = self.max {
            parts.push(format!("{n} > {}", num(m)));
        }
        parts.join(" or ")
    }
}

/// A checked sampled design: the uncertain quantities and how their rows are drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampling {
    /// The design (never [`DesignKind::Grid`]).
    pub kind: DesignKind,
    /// `[study] samples`: N, the base sample count.
    pub samples: usize,
    /// `[study] seed`.
    pub seed: u64,
    /// The uncertain quantities, in file order (their index is the stream / dimension).
    pub uncertain: Vec<Uncertain>,
}

impl Sampling {
    /// Launches per grid point: N, or N (k + 2) for Saltelli.
    pub fn rows(&self) -> usize {
        match self.kind {
            DesignKind::Saltelli => self.samples * (self.uncertain.len() + 2),
            _ => self.samples,
        }
    }

    /// The uncertain values of row `r`, in [`Sampling::uncertain`] order.
    ///
    /// One row alone: for the Latin hypercube this draws the permutation of every quantity
    /// (O(N k)) on each call, so a whole design is [`Sampling::draws`], O(N k) in all.
    pub fn values(&self, r: usize) -> Vec<f64> {
        let k = self.uncertain.len();
        let u: Vec<f64> = match self.kind {
            DesignKind::Grid => unreachable!("a sampled design"),
            DesignKind::MonteCarlo => (0..k)
                .map(|j| sample::monte_carlo_u(self.seed, r as u64, j as u32))
                .collect(),
            DesignKind::Sobol => (0..k)
                .map(|j| sample::sobol_u(self.seed, r as u64, j as u32))
                .collect(),
            DesignKind::Lhs => (0..k)
                .map(|j| sample::lhs_u(self.seed, self.samples as u64, r as u64, j as u32))
                .collect(),
            DesignKind::Saltelli => sample::saltelli_u(self.seed, r as u64, k as u32).1,
        };
        self.uncertain
            .iter()
            .zip(u)
            .map(|(q, u)| q.distribution.quantile(u))
            .collect()
    }

    /// Every row's uncertain values, row `r` at index `r` for `r` in `0..rows()`: equal to
    /// [`Sampling::values`]`(r)` row by row, the Latin hypercube's permutations drawn once
    /// ([`tipoff_stats::LatinHypercube`], `k N` words) rather than once a row, so the whole
    /// design costs O(N k) for every kind (it was O(N^2 k) for the Latin hypercube).
    pub fn draws(&self) -> Vec<Vec<f64>> {
        let rows = self.rows();
        if self.kind != DesignKind::Lhs {
            return (0..rows).map(|r| self.values(r)).collect();
        }
        let k = self.uncertain.len();
        let lhs = sample::LatinHypercube::new(self.seed, self.samples as u64, k as u32);
        (0..rows)
            .map(|r| {
                self.uncertain
                    .iter()
                    .enumerate()
                    .map(|(j, q)| q.distribution.quantile(lhs.u(r as u64, j as u32)))
                    .collect()
            })
            .collect()
    }

    /// `p_max = 70123.4, theta_e = 0.5012`: the uncertain quantities' values in `p`, as
    /// `sweep check --list` shows a sampled point.
    pub fn values_text(&self, p: &tipoff::Params) -> String {
        let json = overrides::to_json(p);
        let value = |q: &Uncertain| match &q.target {
            Target::MassRatio => p.mass_ratio(),
            Target::RigidityRatio => p.rigidity_ratio(),
            Target::Field(f) if f == "d_r" => p.d_r(),
            Target::Field(f) if f == "j" => p.j(),
            Target::Field(f) if crate::alternatives::by_key(f).is_some() => {
                crate::alternatives::by_key(f).map_or(f64::NAN, |a| a.value_of(p))
            }
            Target::Field(f) => f
                .split('.')
                .try_fold(&json, |node, seg| node.get(seg))
                .and_then(|v| v.as_f64())
                .or_else(|| overrides::default_at(f).and_then(|v| v.as_f64()))
                .unwrap_or(f64::NAN),
        };
        self.uncertain
            .iter()
            .map(|q| format!("{} = {}", q.param, num(value(q))))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The role of row `r` in Saltelli's scheme: `A`, `AB<j>` (1-based, A with quantity j's
    /// column from B) or `B`; `None` for the other designs.
    pub fn saltelli_role(&self, r: usize) -> Option<String> {
        if self.kind != DesignKind::Saltelli {
            return None;
        }
        let k = self.uncertain.len();
        Some(match r % (k + 2) {
            0 => "A".into(),
            m if m == k + 1 => "B".into(),
            m => format!("AB{m}"),
        })
    }
}

/// The seed of a sampled design that gives none.
pub const DEFAULT_SEED: u64 = 1;

/// `normal(mean = 70000, sd = 1750)`: a distribution as `sweep check` and the metadata show it.
pub fn distribution_text(d: &Distribution) -> String {
    match *d {
        Distribution::Normal { mean, sd } => {
            format!("normal(mean = {}, sd = {})", num(mean), num(sd))
        }
        Distribution::TruncatedNormal {
            mean,
            sd,
            low,
            high,
        } => format!(
            "truncated_normal(mean = {}, sd = {}, low = {}, high = {})",
            num(mean),
            num(sd),
            num(low),
            num(high)
        ),
        Distribution::Uniform { low, high } => {
            format!("uniform(low = {}, high = {})", num(low), num(high))
        }
        Distribution::LogNormal { mean, sd } => {
            format!("lognormal(mean = {}, sd = {})", num(mean), num(sd))
        }
        Distribution::Triangular { low, mode, high } => format!(
            "triangular(low = {}, mode = {}, high = {})",
            num(low),
            num(mode),
            num(high)
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::{DesignKind, Sampling, Target, Uncertain};
    use crate::study::testing::{mc, p_max, plan};
    use tipoff_stats::Distribution;

    /// A design of `n` rows over two quantities (a normal and a uniform(0, 1)).
    fn sampling(kind: DesignKind, n: usize) -> Sampling {
        let q = |param: &str, distribution| Uncertain {
            param: param.into(),
            target: Target::Field(param.into()),
            distribution,
            nominal: 0.0,
            spec: String::new(),
            relative: false,
            about_design: false,
        };
        Sampling {
            kind,
            samples: n,
            seed: 7,
            uncertain: vec![
                q("p_max", Distribution::normal(70_000.0, 1_750.0).unwrap()),
                q("theta_e", Distribution::uniform(0.0, 1.0).unwrap()),
            ],
        }
    }

    /// `draws` (the permutations drawn once) is `values` (row by row, the code that drew
    /// every committed table) exactly, for every design: at a small N for every row, at a
    /// large N (10^5, where row by row would take minutes) for rows at both ends and inside,
    /// each of those `values(r)` calls O(N) alone. Exact equality: the same ChaCha8 words and
    /// the same arithmetic, so no tolerance.
    #[test]
    fn draws_are_the_rows_one_by_one() {
        for kind in [
            DesignKind::MonteCarlo,
            DesignKind::Lhs,
            DesignKind::Sobol,
            DesignKind::Saltelli,
        ] {
            let sm = sampling(kind, 50);
            let all = sm.draws();
            assert_eq!(all.len(), sm.rows(), "{kind:?}");
            for (r, row) in all.iter().enumerate() {
                assert_eq!(*row, sm.values(r), "{kind:?} row {r}");
            }
        }
        let n = 100_000;
        let sm = sampling(DesignKind::Lhs, n);
        let all = sm.draws();
        assert_eq!(all.len(), n);
        for r in [0, 1, 2, 12_345, n / 2, n - 2, n - 1] {
            assert_eq!(all[r], sm.values(r), "row {r} of {n}");
        }
        // Still a Latin hypercube at that N: the uniform(0, 1) quantity is its u itself, and
        // each of the N strata of width 1 / N holds exactly one sample.
        let mut seen = vec![false; n];
        for row in &all {
            let stratum = (row[1] * n as f64) as usize;
            assert!(!seen[stratum], "stratum {stratum} twice");
            seen[stratum] = true;
        }
    }

    /// Row r depends on (seed, r, quantity) only: raising `samples` keeps every earlier row
    /// (Monte Carlo, Sobol', Saltelli); a Latin hypercube of another size is another set.
    #[test]
    fn more_samples_keep_the_earlier_rows_except_lhs() {
        let study = |design: &str, n: usize| {
            plan(&format!("[study]\ndesign = \"{design}\"\nsamples = {n}\n[[uncertain]]\nparam = \"p_max\"\ndistribution = \"normal\"\nsd = 1750.0\n[[uncertain]]\nparam = \"theta_e\"\ntolerance = 0.02\n")).unwrap()
        };
        for design in ["monte_carlo", "sobol", "saltelli"] {
            let (a, b) = (p_max(&study(design, 8)), p_max(&study(design, 16)));
            assert_eq!(b.len(), 2 * a.len(), "{design}");
            assert_eq!(a[..], b[..a.len()], "{design}");
        }
        let (a, b) = (p_max(&study("lhs", 8)), p_max(&study("lhs", 16)));
        assert_ne!(a[..], b[..8]);
        // Another seed is another set.
        let other = plan("[study]\ndesign = \"monte_carlo\"\nsamples = 8\nseed = 2\n[[uncertain]]\nparam = \"p_max\"\ndistribution = \"normal\"\nsd = 1750.0\n[[uncertain]]\nparam = \"theta_e\"\ntolerance = 0.02\n").unwrap();
        assert_ne!(p_max(&other), p_max(&study("monte_carlo", 8)));
    }

    /// The same rows at every grid point (common random numbers), grid-major order, and the
    /// axis value applied as well as the sampled one.
    #[test]
    fn every_grid_point_runs_the_same_rows() {
        let p = plan(&format!(
            "{}[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0, 10.0]\n",
            mc("param = \"p_max\"\ndistribution = \"normal\"\nsd = 1750.0")
        ))
        .unwrap();
        assert_eq!(p.len(), 18);
        let v = p_max(&p);
        assert_eq!(v[0..6], v[6..12]);
        assert_eq!(v[0..6], v[12..18]);
        assert!(v[..6].windows(2).all(|w| w[0] != w[1]), "{v:?}");
        for (i, pt) in p.points.iter().enumerate() {
            assert_eq!((pt.index, pt.sample), (i, Some(i % 6)));
            assert_eq!(pt.params.l_g, [6.0, 8.0, 10.0][i / 6]);
        }
        assert_eq!(p.shape_text(), "3 (l_g) x 6 samples (monte_carlo)");
    }
}
