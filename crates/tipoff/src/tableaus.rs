//! Butcher tableaus of the higher-order ESDIRK methods: run by our own integrator
//! ([`crate::esdirk`], the `_fresh` methods) or handed to diffsol's SDIRK driver (diffsol
//! itself ships TR-BDF2 and ESDIRK34 only).
//!
//! Both are explicit-first-stage, singly diagonally implicit, stiffly accurate (`b` = last row
//! of `A`, `c_s = 1`) and L-stable, from C. A. Kennedy and M. H. Carpenter, "Diagonally
//! implicit Runge-Kutta methods for stiff ODEs", Appl. Numer. Math. 146 (2019) 221-244:
//!
//! - ESDIRK4(3)6L[2]SA2: 6 stages, order 4, embedded order 3, `gamma = 0.248`;
//! - ESDIRK5(4)7L[2]SA2: 7 stages, order 5, embedded order 4, `gamma = 23/125`, from the
//!   paper's rational coefficients (also in SUNDIALS ARKODE as `ESDIRK547L2SA2_7_4_5`).
//!
//! The tests below do not trust the transcription: they check every order condition of the
//! method and of its embedding (all rooted trees up to order 5), the row sums, and the
//! stability function on the imaginary axis and at infinity.
//!
//! diffsol's convention: `d = b - b_hat` (its error estimate is `h sum d_i k_i`, filtered
//! through the Newton matrix), `order` = the order of the advancing method.

use crate::params::Method;
use diffsol::{Tableau, TableauMat, TableauVec};

/// A method's coefficients in the natural orientation (`a[i][j]`: stage `j` in stage `i`).
#[derive(Clone, Debug)]
pub(crate) struct Coefficients {
    pub a: Vec<Vec<f64>>,
    pub b: Vec<f64>,
    pub b_hat: Vec<f64>,
    pub c: Vec<f64>,
    pub order: usize,
}

/// ESDIRK4(3)6L[2]SA2 (Kennedy & Carpenter 2019). `c_5 = 1361/1300`.
fn esdirk436() -> Coefficients {
    let g = 0.248;
    let a = vec![
        vec![0.0; 6],
        vec![g, g, 0.0, 0.0, 0.0, 0.0],
        vec![
            -0.051_362_481_734_263_78,
            -0.051_362_481_734_263_78,
            g,
            0.0,
            0.0,
            0.0,
        ],
        vec![
            -0.085_282_854_266_510_7,
            -0.085_282_854_266_510_7,
            0.533_937_338_075_811_6,
            g,
            0.0,
            0.0,
        ],
        vec![
            -0.689_624_216_609_213_1,
            -0.689_624_216_609_213_1,
            1.504_477_018_787_338_6,
            0.673_694_491_354_164_5,
            g,
            0.0,
        ],
        vec![
            -0.002_473_654_250_984_575_6,
            -0.002_473_654_250_984_575_6,
            0.358_134_870_621_347_7,
            0.496_673_974_536_278_5,
            -0.097_861_536_655_657_01,
            g,
        ],
    ];
    let d = [
        0.080_702_247_226_899_32,
        0.080_702_247_226_899_32,
        -0.134_296_046_278_43,
        -0.020_089_579_465_638_774,
        -0.025_944_248_134_872_158,
        0.018_925_379_425_142_275,
    ];
    let b = a[5].clone();
    let b_hat = b.iter().zip(d).map(|(b, d)| b - d).collect();
    let c = a.iter().map(|row| row.iter().sum()).collect();
    Coefficients {
        a,
        b,
        b_hat,
        c,
        order: 4,
    }
}

/// ESDIRK5(4)7L[2]SA2 (Kennedy & Carpenter 2019), from its rational coefficients; the first
/// column follows from the row sums `c_i`.
fn esdirk547() -> Coefficients {
    let r = |p: f64, q: f64| p / q;
    let g = r(23.0, 125.0);
    let c = vec![
        0.0,
        r(46.0, 125.0),
        r(7_121_331_996_143.0, 11_335_814_405_378.0),
        r(49.0, 353.0),
        r(3_706_679_970_760.0, 5_295_570_149_437.0),
        r(347.0, 382.0),
        1.0,
    ];
    let mut b = vec![
        0.0,
        -r(188_593_204_321.0, 4_778_616_380_481.0),
        r(2_809_310_203_510.0, 10_304_234_040_467.0),
        r(1_021_729_336_898.0, 2_364_210_264_653.0),
        r(870_612_361_811.0, 2_470_410_392_208.0),
        -r(1_307_970_675_534.0, 8_059_683_598_661.0),
        g,
    ];
    b[0] = 1.0 - b[1..].iter().sum::<f64>();
    let mut b_hat = vec![
        0.0,
        -r(582_099_335_757.0, 7_214_068_459_310.0),
        r(615_023_338_567.0, 3_362_626_566_945.0),
        r(3_192_122_436_311.0, 6_174_152_374_399.0),
        r(6_156_034_052_041.0, 14_430_468_657_929.0),
        -r(1_011_318_518_279.0, 9_693_750_372_484.0),
        r(1_914_490_192_573.0, 13_754_262_428_401.0),
    ];
    b_hat[0] = 1.0 - b_hat[1..].iter().sum::<f64>();
    let mut a = vec![vec![0.0; 7]; 7];
    a[1][1] = g;
    a[2][1] = r(791_020_047_304.0, 3_561_426_431_547.0);
    a[2][2] = g;
    a[3][1] = -r(158_159_076_358.0, 11_257_294_102_345.0);
    a[3][2] = -r(85_517_644_447.0, 5_003_708_988_389.0);
    a[3][3] = g;
    a[4][1] = -r(1_653_327_111_580.0, 4_048_416_487_981.0);
    a[4][2] = r(1_514_767_744_496.0, 9_099_671_765_375.0);
    a[4][3] = r(14_283_835_447_591.0, 12_247_432_691_556.0);
    a[4][4] = g;
    a[5][1] = -r(4_540_011_970_825.0, 8_418_487_046_959.0);
    a[5][2] = -r(1_790_937_573_418.0, 7_393_406_387_169.0);
    a[5][3] = r(10_819_093_665_085.0, 7_266_595_846_747.0);
    a[5][4] = r(4_109_463_131_231.0, 7_386_972_500_302.0);
    a[5][5] = g;
    a[6].clone_from(&b);
    for i in 1..6 {
        a[i][0] = c[i] - a[i][1..].iter().sum::<f64>();
    }
    Coefficients {
        a,
        b,
        b_hat,
        c,
        order: 5,
    }
}

/// The coefficients of one of this module's methods; `None` for diffsol's own.
pub(crate) fn coefficients(method: Method) -> Option<Coefficients> {
    match method {
        Method::Esdirk436 | Method::Esdirk436Fresh => Some(esdirk436()),
        Method::Esdirk547 | Method::Esdirk547Fresh => Some(esdirk547()),
        Method::Bdf | Method::TrBdf2 | Method::Esdirk34 | Method::Rodas5p => None,
    }
}

/// The diffsol tableau of one of this module's methods; `None` for diffsol's own.
pub(crate) fn tableau(method: Method) -> Option<Tableau<f64>> {
    let co = coefficients(method)?;
    let s = co.c.len();
    // TableauMat::from_slice takes the matrix column by column.
    let cols: Vec<f64> = (0..s)
        .flat_map(|j| co.a.iter().map(move |row| row[j]))
        .collect();
    let d: Vec<f64> = co.b.iter().zip(&co.b_hat).map(|(b, bh)| b - bh).collect();
    Some(Tableau::new(
        TableauMat::from_slice(s, s, &cols),
        TableauVec::from_slice(&co.b),
        TableauVec::from_slice(&co.c),
        TableauVec::from_slice(&d),
        co.order,
        None,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mv(a: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
        a.iter()
            .map(|row| row.iter().zip(x).map(|(a, x)| a * x).sum())
            .collect()
    }
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(a, b)| a * b).sum()
    }
    fn mul(a: &[f64], b: &[f64]) -> Vec<f64> {
        a.iter().zip(b).map(|(a, b)| a * b).collect()
    }

    /// Residuals of the order conditions `b^T Phi(tree) = 1 / gamma(tree)` for every rooted
    /// tree of order `p` (Hairer, Norsett & Wanner I, Table II.2.2), p = 1..5.
    fn order_residuals(a: &[Vec<f64>], b: &[f64], c: &[f64], p: usize) -> Vec<f64> {
        let pw = |k: i32| c.iter().map(|c| c.powi(k)).collect::<Vec<_>>();
        let ac = mv(a, c);
        let ac2 = mv(a, &pw(2));
        let aac = mv(a, &ac);
        let one = vec![1.0; c.len()];
        match p {
            1 => vec![dot(b, &one) - 1.0],
            2 => vec![dot(b, c) - 0.5],
            3 => vec![dot(b, &pw(2)) - 1.0 / 3.0, dot(b, &ac) - 1.0 / 6.0],
            4 => vec![
                dot(b, &pw(3)) - 0.25,
                dot(b, &mul(c, &ac)) - 1.0 / 8.0,
                dot(b, &ac2) - 1.0 / 12.0,
                dot(b, &aac) - 1.0 / 24.0,
            ],
            5 => vec![
                dot(b, &pw(4)) - 0.2,
                dot(b, &mul(&pw(2), &ac)) - 0.1,
                dot(b, &mul(&ac, &ac)) - 1.0 / 20.0,
                dot(b, &mul(c, &ac2)) - 1.0 / 15.0,
                dot(b, &mul(c, &aac)) - 1.0 / 30.0,
                dot(b, &mv(a, &pw(3))) - 1.0 / 20.0,
                dot(b, &mv(a, &mul(c, &ac))) - 1.0 / 40.0,
                dot(b, &mv(a, &ac2)) - 1.0 / 60.0,
                dot(b, &mv(a, &aac)) - 1.0 / 120.0,
            ],
            _ => unreachable!(),
        }
    }

    fn max_abs(v: &[f64]) -> f64 {
        v.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
    }

    /// `R(z) = 1 + z b^T (I - z A)^-1 1` by forward substitution (A lower triangular), complex.
    fn stability(co: &Coefficients, re: f64, im: f64) -> f64 {
        let s = co.c.len();
        let mut k: Vec<(f64, f64)> = Vec::with_capacity(s);
        let z = (re, im);
        let cmul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        // Y_i = 1 + z sum_j a_ij Y_j  =>  (1 - z a_ii) Y_i = 1 + z sum_{j<i} a_ij Y_j.
        for i in 0..s {
            let mut acc = (0.0, 0.0);
            for (j, kj) in k.iter().enumerate() {
                acc.0 += co.a[i][j] * kj.0;
                acc.1 += co.a[i][j] * kj.1;
            }
            let num = cmul(z, acc);
            let num = (1.0 + num.0, num.1);
            let den = (1.0 - z.0 * co.a[i][i], -z.1 * co.a[i][i]);
            let d2 = den.0 * den.0 + den.1 * den.1;
            k.push((
                (num.0 * den.0 + num.1 * den.1) / d2,
                (num.1 * den.0 - num.0 * den.1) / d2,
            ));
        }
        // Stiffly accurate: R(z) = Y_s.
        let y = k[s - 1];
        (y.0 * y.0 + y.1 * y.1).sqrt()
    }

    #[test]
    fn order_conditions_hold_for_method_and_embedding() {
        // Round-off of ~20 terms of size <= 2 in f64: 1e-14 is 50x the observed 2e-16.
        for (name, co) in [("436", esdirk436()), ("547", esdirk547())] {
            let rows =
                co.a.iter()
                    .zip(&co.c)
                    .map(|(r, c)| r.iter().sum::<f64>() - c);
            assert!(
                max_abs(&rows.collect::<Vec<_>>()) < 1e-14,
                "{name}: row sums"
            );
            assert_eq!(co.a.last().unwrap(), &co.b, "{name}: stiffly accurate");
            assert_eq!(*co.c.last().unwrap(), 1.0);
            for p in 1..=co.order {
                let r = max_abs(&order_residuals(&co.a, &co.b, &co.c, p));
                assert!(r < 1e-14, "{name}: order {p} residual {r:e}");
            }
            for p in 1..co.order {
                let r = max_abs(&order_residuals(&co.a, &co.b_hat, &co.c, p));
                assert!(r < 1e-14, "{name}: embedded order {p} residual {r:e}");
            }
            // The orders are exact: the next conditions fail (a test that can fail).
            if co.order < 5 {
                let r = max_abs(&order_residuals(&co.a, &co.b, &co.c, co.order + 1));
                assert!(
                    r > 1e-6,
                    "{name}: order {} should fail, {r:e}",
                    co.order + 1
                );
            }
            let r = max_abs(&order_residuals(&co.a, &co.b_hat, &co.c, co.order));
            assert!(r > 1e-6, "{name}: embedded order {} should fail", co.order);
        }
    }

    #[test]
    fn l_stable() {
        for (name, co) in [("436", esdirk436()), ("547", esdirk547())] {
            // A-stability on the imaginary axis (the maximum principle gives the half plane):
            // |R(iy)| <= 1 for y in [1e-3, 1e6], log-spaced.
            for k in 0..=900 {
                let y = 10f64.powf(-3.0 + k as f64 / 100.0);
                let r = stability(&co, 0.0, y);
                assert!(r <= 1.0 + 1e-12, "{name}: |R({y}i)| = {r}");
            }
            // L-stability: R(z) -> 0 as z -> -inf (|R| ~ C / |z| for a stiffly accurate
            // ESDIRK, so 1e-6 at |z| = 1e8 allows C up to 100).
            let r = stability(&co, -1e8, 0.0);
            assert!(r < 1e-6, "{name}: |R(-1e8)| = {r}");
            let r = stability(&co, 0.0, 1e8);
            assert!(r < 1e-6, "{name}: |R(1e8 i)| = {r}");
            // ... and keeps falling as C / |z| (measured C: 9.5 for 436, 15.6 for 547), so
            // R(inf) = 0 rather than a small constant.
            let r = stability(&co, -1e12, 0.0);
            assert!(r < 1e-10, "{name}: |R(-1e12)| = {r}");
        }
    }
}
