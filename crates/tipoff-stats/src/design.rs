//! Uniform points in `(0, 1)^k` by sample index: Monte Carlo, Latin hypercube, Sobol', Saltelli.
//!
//! Every coordinate is a pure function of `(seed, sample index i, parameter index j)` (and,
//! for the Latin hypercube, the sample count `n`): no generator state is carried between
//! samples, so the values never depend on the thread count or the order of work.
//!
//! | design | function | extendable (raising `n` keeps the first `n`) |
//! |---|---|---|
//! | Monte Carlo | [`monte_carlo_u`] | yes |
//! | Sobol' (Owen-scrambled) | [`sobol_u`] | yes, up to [`SOBOL_MAX_POINTS`] |
//! | Latin hypercube | [`lhs_u`], [`LatinHypercube`] | **no**: the strata depend on `n` |
//! | Saltelli (for Sobol' indices) | [`saltelli_row`], [`saltelli_u`] | yes, by whole base samples |
//!
//! RNG streams. Monte Carlo coordinate `(i, j)` is the `i`-th 64-bit word pair of ChaCha8
//! (`rand_chacha::ChaCha8Rng::seed_from_u64(seed)`) on stream `j`; the Latin hypercube's
//! permutation of dimension `j` is drawn from stream `2^32 + j` of the same key, its jitter
//! is the Monte Carlo coordinate `(i, j)`. The Sobol' scramble seed is the first `u32` of
//! `ChaCha8Rng::seed_from_u64(seed)` on stream `2^33`.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};

/// The most points [`sobol_u`] (and so the Saltelli design's base samples) supports:
/// `sobol_burley` computes the first `2^16` points of its sequence.
pub const SOBOL_MAX_POINTS: u64 = 1 << 16;

/// The most dimensions [`sobol_u`] supports (`sobol_burley::NUM_DIMENSIONS`); the Saltelli
/// design uses `2k` of them for `k` parameters.
pub const SOBOL_MAX_DIMENSIONS: u32 = sobol_burley::NUM_DIMENSIONS;

/// Stream offset of the Latin hypercube permutations.
const LHS_STREAM: u64 = 1 << 32;
/// Stream of the Sobol' scramble seed.
const SOBOL_SEED_STREAM: u64 = 1 << 33;

/// 2^-53.
const EPS53: f64 = 1.0 / (1u64 << 53) as f64;
/// 2^-52.
const EPS52: f64 = 1.0 / (1u64 << 52) as f64;

/// The midpoint map of a 64-bit word into `(0, 1)`: its top 52 bits `m`, `(m + 0.5) 2^-52`,
/// in `[2^-53, 1 - 2^-53]`, never 0 or 1 (so every quantile is finite). (With 53 bits,
/// `((x >> 11) + 0.5) 2^-53`, the largest word would round to exactly 1: `2^53 - 0.5` is not
/// a double.)
fn unit(x: u64) -> f64 {
    ((x >> 12) as f64 + 0.5) * EPS52
}

/// An unbiased integer in `0..m` (`m >= 1`) from `rng`, by Lemire's multiply-and-reject
/// ("Fast random integer generation in an interval", ACM TOMACS 2019).
pub(crate) fn below(rng: &mut ChaCha8Rng, m: u64) -> u64 {
    debug_assert!(m >= 1);
    let mut product = u128::from(rng.next_u64()) * u128::from(m);
    if (product as u64) < m {
        let threshold = m.wrapping_neg() % m;
        while (product as u64) < threshold {
            product = u128::from(rng.next_u64()) * u128::from(m);
        }
    }
    (product >> 64) as u64
}

/// Monte Carlo coordinate `j` of sample `i`, uniform in `(0, 1)`.
///
/// ChaCha8 keyed by `seed` (`ChaCha8Rng::seed_from_u64`), stream `j` (`set_stream`), word
/// position `2i` (`set_word_pos`, a word is 32 bits), one `next_u64` `x`, mapped to the
/// midpoint `((x >> 12) + 0.5) 2^-52` of its cell, strictly inside `(0, 1)`. Counter-based: sample `i` is the same whatever else is drawn,
/// and raising the sample count keeps every earlier sample.
pub fn monte_carlo_u(seed: u64, i: u64, j: u32) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(u64::from(j));
    rng.set_word_pos(u128::from(i) * 2);
    unit(rng.next_u64())
}

/// The `u32` scramble seed that [`sobol_u`] passes to `sobol_burley` for a study seed.
pub fn sobol_seed(seed: u64) -> u32 {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(SOBOL_SEED_STREAM);
    rng.next_u32()
}

/// Coordinate `j` of point `i` of the Owen-scrambled Sobol' sequence (`sobol_burley::sample`,
/// scramble seed [`sobol_seed`]`(seed)`), strictly inside `(0, 1)`.
///
/// `sobol_burley` returns multiples of `2^-23` in `[0, 1)`; we add half a cell (`2^-24`), so
/// the point is the centre of its cell, in `[2^-24, 1 - 2^-24]` (symmetric, never 0 or 1). The
/// resolution bounds how far into a tail a Sobol' sample can reach: `u >= 6e-8`, i.e. about
/// 5.3 sd for a normal. Extendable by index: the first `n` points of any longer run are the
/// same. No points are skipped (scrambled Sobol' points need no burn-in; Owen, "On dropping
/// the first Sobol' point", 2020).
///
/// # Panics
///
/// If `i >= SOBOL_MAX_POINTS` or `j >= SOBOL_MAX_DIMENSIONS` (check a design before running).
pub fn sobol_u(seed: u64, i: u64, j: u32) -> f64 {
    assert!(
        i < SOBOL_MAX_POINTS,
        "Sobol' point {i}: at most {SOBOL_MAX_POINTS}"
    );
    assert!(
        j < SOBOL_MAX_DIMENSIONS,
        "Sobol' dimension {j}: at most {SOBOL_MAX_DIMENSIONS}"
    );
    let x = sobol_burley::sample(i as u32, j, sobol_seed(seed));
    f64::from(x) + 1.0 / f64::from(1u32 << 24)
}

/// The random permutation of `0..n` of Latin hypercube dimension `j`: Fisher-Yates driven by
/// ChaCha8 keyed by `seed` on stream `2^32 + j` (unbiased integers, [`below`]).
fn lhs_permutation(seed: u64, n: u64, j: u32) -> Vec<u64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(LHS_STREAM + u64::from(j));
    let mut perm: Vec<u64> = (0..n).collect();
    for a in (1..n).rev() {
        let b = below(&mut rng, a + 1);
        perm.swap(a as usize, b as usize);
    }
    perm
}

fn lhs_point(stratum: u64, n: u64, jitter: f64) -> f64 {
    // (stratum + jitter)/n, kept strictly below 1 against rounding in the last stratum
    ((stratum as f64 + jitter) / n as f64).min(1.0 - EPS53)
}

/// Latin hypercube coordinate `j` of sample `i` of `n`: stratum `pi_j(i)` of `n` equal strata
/// (`pi_j` a seeded permutation, see the module docs), jittered uniformly inside it by
/// [`monte_carlo_u`]`(seed, i, j)`. Each of the `n` strata of each dimension holds exactly one
/// of the `n` samples.
///
/// Not extendable: the strata, and so every sample, change with `n`. This builds the
/// permutation of dimension `j` (O(n)) on every call; to fill a whole design, use
/// [`LatinHypercube`].
///
/// # Panics
///
/// If `i >= n`.
pub fn lhs_u(seed: u64, n: u64, i: u64, j: u32) -> f64 {
    assert!(i < n, "Latin hypercube sample {i} of {n}");
    let perm = lhs_permutation(seed, n, j);
    lhs_point(perm[i as usize], n, monte_carlo_u(seed, i, j))
}

/// A Latin hypercube of `n` samples in `k` dimensions with its permutations drawn once
/// (`k n` words); [`LatinHypercube::u`] equals [`lhs_u`] coordinate by coordinate.
#[derive(Debug, Clone)]
pub struct LatinHypercube {
    seed: u64,
    n: u64,
    perms: Vec<Vec<u64>>,
}

impl LatinHypercube {
    /// The design of `n` samples of `k` coordinates for `seed`.
    pub fn new(seed: u64, n: u64, k: u32) -> Self {
        let perms = (0..k).map(|j| lhs_permutation(seed, n, j)).collect();
        Self { seed, n, perms }
    }

    /// The sample count.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// Whether the design has no samples.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Coordinate `j` of sample `i`.
    ///
    /// # Panics
    ///
    /// If `i >= n` or `j >= k`.
    pub fn u(&self, i: u64, j: u32) -> f64 {
        assert!(i < self.n, "Latin hypercube sample {i} of {}", self.n);
        lhs_point(
            self.perms[j as usize][i as usize],
            self.n,
            monte_carlo_u(self.seed, i, j),
        )
    }
}

/// Which matrix a Saltelli row comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SaltelliMatrix {
    /// `A`: Sobol' dimensions `0..k`.
    A,
    /// `AB^(j)`: `A` with column `j` taken from `B` (`j` in `0..k`).
    AB(u32),
    /// `B`: Sobol' dimensions `k..2k`.
    B,
}

/// Where a launch sits in the Saltelli design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SaltelliRow {
    /// The base sample `i` (the Sobol' point index).
    pub base: u64,
    /// The matrix of the row.
    pub matrix: SaltelliMatrix,
}

/// The number of launches of a Saltelli design: `n_base (k + 2)`.
pub fn saltelli_rows(n_base: u64, k: u32) -> u64 {
    n_base * (u64::from(k) + 2)
}

/// The row of launch `launch` in a Saltelli design with `k` parameters.
///
/// Layout, as SALib's `saltelli.sample(problem, N, calc_second_order=False)`: for base sample
/// `i` the `k + 2` consecutive rows `A_i, AB_i^(0), ..., AB_i^(k-1), B_i`, so launch
/// `i (k + 2) + r` is row `r` of base sample `i`, and raising `n_base` appends whole base
/// samples (the design is extendable). `A_i` is coordinates `0..k` and `B_i` coordinates
/// `k..2k` of point `i` of one Owen-scrambled Sobol' sequence ([`sobol_u`]), as SALib takes
/// them from one `2k`-dimensional Sobol' sequence. Unlike SALib, which skips the first
/// `skip_values` points (by default the power of two `>= N`, at least 16) of its unscrambled
/// sequence, we start at point 0: scrambling removes the reason to skip, and skipping by a
/// function of `N` would break extension.
///
/// # Panics
///
/// If `k == 0`.
pub fn saltelli_row(launch: u64, k: u32) -> SaltelliRow {
    assert!(k > 0, "a Saltelli design needs parameters");
    let per = u64::from(k) + 2;
    let base = launch / per;
    let r = (launch % per) as u32;
    let matrix = match r {
        0 => SaltelliMatrix::A,
        r if r <= k => SaltelliMatrix::AB(r - 1),
        _ => SaltelliMatrix::B,
    };
    SaltelliRow { base, matrix }
}

/// The uniform point (`k` coordinates in `(0, 1)`) of launch `launch` of a Saltelli design, and
/// its row. Coordinate `j` is `sobol_u(seed, i, j)` (from `A`) or `sobol_u(seed, i, k + j)`
/// (from `B`) as the row's matrix says.
///
/// # Panics
///
/// If `k == 0`, the base sample `>= SOBOL_MAX_POINTS` or `2k > SOBOL_MAX_DIMENSIONS`.
pub fn saltelli_u(seed: u64, launch: u64, k: u32) -> (SaltelliRow, Vec<f64>) {
    assert!(
        2 * u64::from(k) <= u64::from(SOBOL_MAX_DIMENSIONS),
        "a Saltelli design of {k} parameters needs {} Sobol' dimensions, at most {SOBOL_MAX_DIMENSIONS}",
        2 * k
    );
    let row = saltelli_row(launch, k);
    let from_b = |j: u32| match row.matrix {
        SaltelliMatrix::A => false,
        SaltelliMatrix::AB(c) => c == j,
        SaltelliMatrix::B => true,
    };
    let u = (0..k)
        .map(|j| sobol_u(seed, row.base, if from_b(j) { k + j } else { j }))
        .collect();
    (row, u)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monte_carlo_is_a_function_of_seed_index_parameter() {
        let a = monte_carlo_u(1, 5, 2);
        assert_eq!(a, monte_carlo_u(1, 5, 2));
        assert_ne!(a, monte_carlo_u(2, 5, 2));
        assert_ne!(a, monte_carlo_u(1, 6, 2));
        assert_ne!(a, monte_carlo_u(1, 5, 3));
        // the counter position matches sequential drawing of the stream
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        rng.set_stream(3);
        for i in 0..100 {
            assert_eq!(unit(rng.next_u64()), monte_carlo_u(7, i, 3));
        }
        // far indices are as cheap and inside (0, 1)
        let u = monte_carlo_u(7, u64::MAX / 4, 0);
        assert!(u > 0.0 && u < 1.0);
        assert!(unit(0) > 0.0 && unit(u64::MAX) < 1.0);
    }

    #[test]
    fn monte_carlo_moments() {
        let n = 100_000;
        let xs: Vec<f64> = (0..n).map(|i| monte_carlo_u(42, i, 1)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        // sd of the mean: sqrt(1/12/n) = 9e-4
        assert!((mean - 0.5).abs() < 4e-3, "{mean}");
        assert!((var - 1.0 / 12.0).abs() < 2e-3, "{var}");
        // independence of two streams: correlation ~ 1/sqrt(n) = 3e-3
        let ys: Vec<f64> = (0..n).map(|i| monte_carlo_u(42, i, 2)).collect();
        let cov = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| (x - 0.5) * (y - 0.5))
            .sum::<f64>()
            / n as f64;
        assert!((cov * 12.0).abs() < 0.015, "{cov}");
    }

    #[test]
    fn sobol_points_stratify_and_stay_inside() {
        // the first 2^m points of a (scrambled) Sobol' sequence put one point in each of the
        // 2^m elementary intervals of every single dimension
        let m = 10;
        for j in [0, 1, 5, 255] {
            let mut seen = vec![false; 1 << m];
            for i in 0..(1u64 << m) {
                let u = sobol_u(3, i, j);
                assert!(u > 0.0 && u < 1.0);
                let cell = (u * f64::from(1u32 << m)) as usize;
                assert!(!seen[cell], "dimension {j}: cell {cell} twice");
                seen[cell] = true;
            }
        }
        assert_ne!(sobol_u(3, 1, 0), sobol_u(4, 1, 0));
        assert_eq!(sobol_u(3, 1, 0), sobol_u(3, 1, 0));
        assert!(sobol_u(3, SOBOL_MAX_POINTS - 1, 0) < 1.0);
    }

    #[test]
    #[should_panic(expected = "at most 65536")]
    fn sobol_refuses_points_beyond_the_sequence() {
        sobol_u(0, SOBOL_MAX_POINTS, 0);
    }

    #[test]
    fn latin_hypercube_strata() {
        for n in [1u64, 2, 7, 100, 1000] {
            let lhs = LatinHypercube::new(9, n, 4);
            for j in 0..4 {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let u = lhs.u(i, j);
                    assert!(u > 0.0 && u < 1.0);
                    let stratum = (u * n as f64) as usize;
                    assert!(
                        !seen[stratum],
                        "n = {n}, dimension {j}: stratum {stratum} twice"
                    );
                    seen[stratum] = true;
                }
            }
        }
        let lhs = LatinHypercube::new(9, 50, 3);
        for (i, j) in [(0, 0), (17, 2), (49, 1)] {
            assert_eq!(lhs.u(i, j), lhs_u(9, 50, i, j));
        }
        // dimensions are permuted independently
        let a: Vec<u64> = (0..50).map(|i| (lhs.u(i, 0) * 50.0) as u64).collect();
        let b: Vec<u64> = (0..50).map(|i| (lhs.u(i, 1) * 50.0) as u64).collect();
        assert_ne!(a, b);
    }

    #[test]
    fn unbiased_below() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut counts = [0u32; 3];
        for _ in 0..30_000 {
            counts[below(&mut rng, 3) as usize] += 1;
        }
        assert!(
            counts.iter().all(|&c| (c as i32 - 10_000).abs() < 400),
            "{counts:?}"
        );
        assert_eq!(below(&mut rng, 1), 0);
    }

    #[test]
    fn saltelli_layout() {
        let k = 3;
        assert_eq!(saltelli_rows(4, k), 20);
        let rows: Vec<SaltelliRow> = (0..10).map(|l| saltelli_row(l, k)).collect();
        use SaltelliMatrix::*;
        let want = [A, AB(0), AB(1), AB(2), B, A, AB(0), AB(1), AB(2), B];
        for (l, (row, m)) in rows.iter().zip(want).enumerate() {
            assert_eq!(row.matrix, m, "launch {l}");
            assert_eq!(row.base, l as u64 / 5);
        }
        // AB^(j) is A with column j from B
        for i in 0..4u64 {
            let a = saltelli_u(5, i * 5, k).1;
            let b = saltelli_u(5, i * 5 + 4, k).1;
            for j in 0..k as usize {
                let ab = saltelli_u(5, i * 5 + 1 + j as u64, k).1;
                for c in 0..k as usize {
                    assert_eq!(ab[c], if c == j { b[c] } else { a[c] });
                }
            }
            for c in 0..k {
                assert_eq!(a[c as usize], sobol_u(5, i, c));
                assert_eq!(b[c as usize], sobol_u(5, i, k + c));
            }
        }
    }
}
