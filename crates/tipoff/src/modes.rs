//! Assumed modes of the vehicle (free-free beam) and of the guideway (simply supported beam),
//! and the modal integrals of Chou, Cheng & Huang (2013), Eqs. 2.9-2.11 and 2.16a-d.
//!
//! # Vehicle: uniform free-free Euler-Bernoulli beam, length `L` (= `L_v`)
//!
//! Eq. 2.9 gives, with `t = beta L`,
//!
//! ```text
//! phi(x) = cos(beta x) + cosh(beta x) - Ups [sin(beta x) + sinh(beta x)],
//! Ups    = (cos t - cosh t) / (sin t - sinh t)                              (Eq. 2.10)
//! ```
//!
//! The form satisfies `phi''(0) = phi'''(0) = 0` for every `beta`, and `Ups` is chosen so that
//! `phi''(L) = 0` too; `phi'''(L) = 0` holds only when `cos t cosh t = 1`
//! ([`RootChoice::Exact`]: `t = 4.730041, 7.853205, ...`). The paper approximates `t = (j + 1/2) pi` (1-based `j`, [`RootChoice::Paper`]), where
//! `cos t = 0`; the two differ by about `2 e^{-t}`.
//!
//! ## Stable evaluation
//!
//! `cosh t` overflows f64 at `t ~ 710` and, long before that, `cosh - Ups sinh` cancels
//! catastrophically (`t ~ 160` for 50 modes). With `E = e^{-t}`, `s = sin t`, `c = cos t` and
//! multiplying numerator and denominator of Eq. 2.10 by `2E`:
//!
//! ```text
//! D     = 2 E s - 1 + E^2           (in [-1.02, -0.98] since t >= 4.7)
//! Ups   = (2 E c - 1 - E^2) / D
//! 1-Ups = 2E (s - c + E) / D,       1+Ups = (2E (s + c) - 2) / D
//! cosh(bx) - Ups sinh(bx) = e^{bx} (1-Ups)/2 + e^{-bx} (1+Ups)/2
//!                         = A e^{b(x-L)} + B e^{-bx},
//!       A = (s - c + E) / D,        B = (E (s + c) - 1) / D.
//! ```
//!
//! Hence `phi = (cos bx - Ups sin bx) + A e^{b(x-L)} + B e^{-bx}` contains only bounded
//! trigonometric terms and decaying exponentials (`x - L <= 0`, `-x <= 0`); derivatives follow
//! term by term (`T = cos bx - Ups sin bx`, `T' / b = -sin bx - Ups cos bx`):
//!
//! ```text
//! phi    =       T        + P + Q          P = A e^{b(x-L)}
//! phi'   = b   ( T'/b     + P - Q )        Q = B e^{-bx}
//! phi''  = b^2 (-T        + P + Q )
//! phi''' = b^3 (-T'/b     + P - Q )
//! ```
//!
//! Check: at `x = 0`, `A E + B = (2Es + E^2 - 1)/D = 1`, so `phi(0) = 2`, `phi''(0) = 0`.
//!
//! ## Exact roots
//!
//! Newton on `f(b) = cos b - sech b` with `sech b = 2E/(1+E^2)` and
//! `f'(b) = -sin b + sech b tanh b`, `tanh b = (1-E^2)/(1+E^2)`, started at `(j + 1/2) pi`.
//!
//! ## Modal integrals
//!
//! `Ha = int phi^2`, `Hb = int phi phi'`, `Hc = int phi phi''`, `Hd = int phi`,
//! `C = int phi'^2`, `D = int phi''^2` over `0..L`, by composite 16-point Gauss-Legendre on
//! panels no wider than `pi / beta` (accurate to ~1e-13 relative), precomputed in
//! [`FreeFreeModes::new`].
//!
//! For exact roots the standard identities hold: with `phi'''' = beta^4 phi`,
//! `4 beta^4 int phi^2 = [x (beta^4 phi^2 - 2 phi' phi''' + phi''^2) + 3 phi phi''' - phi' phi'']_0^L`
//! (differentiate the bracket), so with free ends `int phi^2 = L phi(L)^2 / 4 = L` because
//! `phi(L)^2 = 4` when `cos t cosh t = 1`. Further `int phi = [phi''']/beta^4 = 0`,
//! `int phi phi' = [phi^2/2] = 0`, `int phi''^2 = beta^4 int phi^2`, and, for any `beta`,
//! `int phi phi'' = [phi phi'] - int phi'^2`.
//!
//! ## The printed closed forms 2.16a-d
//!
//! Integrating term by term (with `u = beta x`, `C = cosh t`, `S = sinh t`) gives, for *any*
//! `beta`:
//!
//! ```text
//! Ha = (1/b) [ t + (1+U^2) C S/2 - U (S^2 + s^2) + (1+U^2) s C - 2 U s S + (1-U^2)(s c/2 + c S) ]
//! Hb = (phi(L)^2 - 4) / 2,             phi(L) = c + C - U (s + S)
//! Hc =  b  [ (1+U^2) C S/2 - U (S^2 - s^2) - t U^2 - (1-U^2) s c/2 ]
//! Hd = (1/b) [ s + S - U (C - c) ]
//! ```
//!
//! Setting `c = 0`, `s^2 = 1` (paper roots) reproduces the printed 2.16a, 2.16b, 2.16d exactly,
//! so those are exact only for the paper's approximate roots. The printed 2.16c,
//! `(b/2)[(U^2+1) C S - 2 U C^2 + 4 U - 2 t U^2]`, differs from the general form by
//! `-b c [U c + (1-U^2) s / 2]`, which vanishes both when `c = 0` *and* when `c C = 1`
//! (then `U = (1 + c)/s`); so 2.16c is correct as printed (it is `int phi phi''`, not
//! `-int phi'^2`) for both root choices. All printed forms cancel terms of size `cosh^2 t`
//! and are usable in f64 only for the first few modes ([`FreeFreeModes::printed_closed_forms`]).
//!
//! # Guideway: simply supported beam, length `L_g`
//!
//! `psi_j(x) = sin(beta_j x)`, `beta_j = j pi / L_g` (Eq. 2.11, 1-based `j`), zero outside
//! `[0, L_g]` (a contact point beyond the guideway carries no load).
//! [`SimplySupportedModes::eval_all`] uses the angle-addition recurrence.

use gauss_quad::GaussLegendre;
use std::f64::consts::PI;

/// Number of Gauss-Legendre points per panel of the modal-integral quadrature.
const GL_POINTS: usize = 16;

/// How the free-free roots beta_j L_v are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum RootChoice {
    /// beta_j L = (j + 1/2) pi, as printed in Eq. 2.10 (default)
    #[default]
    Paper,
    /// exact roots of cos(bL) cosh(bL) = 1 (4.730041, 7.853205, 10.995608, ...)
    Exact,
}

impl RootChoice {
    /// The dimensionless root `beta_j L` of mode `j` (0-based: `j = 0` is the paper's mode 1).
    pub fn root(self, j: usize) -> f64 {
        match self {
            RootChoice::Paper => (j as f64 + 1.5) * PI,
            RootChoice::Exact => exact_free_free_root(j),
        }
    }
}

/// Root of `cos(b) cosh(b) = 1` near `(j + 3/2) pi` (0-based `j`), by Newton on
/// `cos b - sech b`, with `sech` written through `E = e^{-b}` so it never overflows.
fn exact_free_free_root(j: usize) -> f64 {
    let mut b = (j as f64 + 1.5) * PI;
    for _ in 0..100 {
        let e = (-b).exp();
        let den = 1.0 + e * e;
        let sech = 2.0 * e / den;
        let tanh = (1.0 - e * e) / den;
        let (sn, cs) = b.sin_cos();
        let f = cs - sech;
        let fp = -sn + sech * tanh;
        let delta = f / fp;
        b -= delta;
        if delta.abs() <= 2.0 * f64::EPSILON * b {
            break;
        }
    }
    b
}

/// Values of a mode shape and its first three x-derivatives at one point.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ModeValue {
    /// mode shape value
    pub f: f64,
    /// first x-derivative
    pub d1: f64,
    /// second x-derivative
    pub d2: f64,
    /// third x-derivative
    pub d3: f64,
}

/// Modal integrals of one free-free mode over 0..L_v.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalIntegrals {
    /// `int phi^2` (Eq. 2.16a; `= L` for exact roots)
    pub ha: f64,
    /// `int phi phi'` (Eq. 2.16b; `= 0` for exact roots)
    pub hb: f64,
    /// `int phi phi''` (Eq. 2.16c)
    pub hc: f64,
    /// `int phi` (Eq. 2.16d; `= 0` for exact roots)
    pub hd: f64,
    /// `int phi'^2`
    pub c: f64,
    /// `int phi''^2` (equals `beta^4 * ha` for exact roots)
    pub d: f64,
}

/// Per-mode constants of the stable free-free form (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
struct FreeFreeMode {
    /// beta (1/m)
    beta: f64,
    /// t = beta L
    bl: f64,
    /// sin t
    s: f64,
    /// cos t
    c: f64,
    /// E = exp(-t)
    e: f64,
    /// D = 2 E s - 1 + E^2
    den: f64,
    /// Upsilon of Eq. 2.10
    ups: f64,
    /// A = (s - c + E) / D, coefficient of exp(beta (x - L))
    a: f64,
    /// B = (E (s + c) - 1) / D, coefficient of exp(-beta x)
    b: f64,
}

impl FreeFreeMode {
    fn new(l: f64, bl: f64) -> Self {
        let (s, c) = bl.sin_cos();
        let e = (-bl).exp();
        let den = 2.0 * e * s - 1.0 + e * e;
        FreeFreeMode {
            beta: bl / l,
            bl,
            s,
            c,
            e,
            den,
            ups: (2.0 * e * c - 1.0 - e * e) / den,
            a: (s - c + e) / den,
            b: (e * (s + c) - 1.0) / den,
        }
    }

    #[inline]
    fn eval(&self, x: f64) -> ModeValue {
        let u = self.beta * x;
        let (sn, cs) = u.sin_cos();
        let p = self.a * (u - self.bl).exp();
        let q = self.b * (-u).exp();
        let t0 = cs - self.ups * sn;
        let t1 = -sn - self.ups * cs;
        let b = self.beta;
        let b2 = b * b;
        ModeValue {
            f: t0 + p + q,
            d1: b * (t1 + p - q),
            d2: b2 * (p + q - t0),
            d3: b2 * b * (p - q - t1),
        }
    }

    /// Composite Gauss-Legendre quadrature of all six integrands at once.
    fn integrals(&self, l: f64, rule: &GaussLegendre) -> ModalIntegrals {
        let panels = ((self.bl / PI).ceil() as usize).max(1);
        let h = l / panels as f64;
        let mut acc = [0.0_f64; 6];
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * h;
            let mut part = [0.0_f64; 6];
            for &(node, w) in rule.as_node_weight_pairs() {
                let v = self.eval(mid + 0.5 * h * node);
                part[0] += w * v.f * v.f;
                part[1] += w * v.f * v.d1;
                part[2] += w * v.f * v.d2;
                part[3] += w * v.f;
                part[4] += w * v.d1 * v.d1;
                part[5] += w * v.d2 * v.d2;
            }
            for (a, q) in acc.iter_mut().zip(part) {
                *a += 0.5 * h * q;
            }
        }
        ModalIntegrals {
            ha: acc[0],
            hb: acc[1],
            hc: acc[2],
            hd: acc[3],
            c: acc[4],
            d: acc[5],
        }
    }
}

/// Modes of a uniform free-free Euler-Bernoulli beam (the vehicle), Eqs. 2.9-2.10, with their
/// modal integrals precomputed.
#[derive(Clone, Debug, PartialEq)]
pub struct FreeFreeModes {
    l: f64,
    roots: RootChoice,
    modes: Vec<FreeFreeMode>,
    integrals: Vec<ModalIntegrals>,
}

impl FreeFreeModes {
    /// n modes (n may be 0: then it is empty) of a free-free beam of length l (> 0).
    ///
    /// # Panics
    /// If `l` is not finite and positive.
    pub fn new(l: f64, n: usize, roots: RootChoice) -> Self {
        assert!(
            l.is_finite() && l > 0.0,
            "free-free beam length must be finite and > 0, got {l}"
        );
        let modes: Vec<FreeFreeMode> = (0..n)
            .map(|j| FreeFreeMode::new(l, roots.root(j)))
            .collect();
        let integrals = if n == 0 {
            Vec::new()
        } else {
            let rule = GaussLegendre::new(GL_POINTS).expect("16-point Gauss-Legendre rule");
            modes.iter().map(|m| m.integrals(l, &rule)).collect()
        };
        FreeFreeModes {
            l,
            roots,
            modes,
            integrals,
        }
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// True when there are no modes.
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }

    /// Beam length `L_v` (m).
    pub fn length(&self) -> f64 {
        self.l
    }

    /// The root choice the modes were built with.
    pub fn root_choice(&self) -> RootChoice {
        self.roots
    }

    /// beta_j (1/m), j is 0-based (j = 0 is the paper's mode 1)
    ///
    /// # Panics
    /// If `j >= len()` (as do all per-mode accessors).
    pub fn beta(&self, j: usize) -> f64 {
        self.modes[j].beta
    }

    /// Upsilon_j of Eq. 2.10
    pub fn upsilon(&self, j: usize) -> f64 {
        self.modes[j].ups
    }

    /// phi_j(x) and derivatives, Eq. 2.9, evaluated stably (see the module docs), 0 <= x <= l.
    ///
    /// Outside `[0, l]` the formula is extrapolated (and overflows far outside).
    pub fn eval(&self, j: usize, x: f64) -> ModeValue {
        self.modes[j].eval(x)
    }

    /// Fill `out[j] = eval(j, x)` for all modes at once.
    ///
    /// # Panics
    /// If `out.len() < len()`; entries beyond `len()` are left untouched.
    pub fn eval_all(&self, x: f64, out: &mut [ModeValue]) {
        assert!(
            out.len() >= self.modes.len(),
            "eval_all: output holds {} entries, need {}",
            out.len(),
            self.modes.len()
        );
        for (o, m) in out.iter_mut().zip(&self.modes) {
            *o = m.eval(x);
        }
    }

    /// modal integrals by composite Gauss-Legendre quadrature (precomputed in new())
    pub fn integrals(&self, j: usize) -> ModalIntegrals {
        self.integrals[j]
    }

    /// Printed closed forms 2.16a (ha), 2.16b (hb), 2.16c (hc), 2.16d (hd) as printed (for tests)
    ///
    /// Evaluated literally with `cosh`, `sinh` of `beta L` and this mode's `Upsilon`. They cancel
    /// terms of size `cosh^2(beta L)`, so they lose about `2 beta L / ln 10` digits and are
    /// non-finite once `cosh` overflows. 2.16a, b, d are exact integrals only for
    /// [`RootChoice::Paper`]; 2.16c is exact for both root choices (see the module docs).
    pub fn printed_closed_forms(&self, j: usize) -> [f64; 4] {
        let m = &self.modes[j];
        let (b, t, s, u) = (m.beta, m.bl, m.s, m.ups);
        let (ch, sh) = (t.cosh(), t.sinh());
        let u2 = u * u;
        let ha = (1.0 / (2.0 * b))
            * ((u2 + 1.0) * ch * sh - 2.0 * u * ch * ch + 2.0 * (u2 + 1.0) * s * ch + 2.0 * t
                - 4.0 * u * s * sh);
        let hb = 0.5 * (u2 + 1.0) * ch * ch - u * ch * s - 2.0 - u * ch * sh + u2 * s * sh;
        let hc = 0.5 * b * ((u2 + 1.0) * ch * sh - 2.0 * u * ch * ch + 4.0 * u - 2.0 * t * u2);
        let hd = (1.0 / b) * (s + sh - u * ch);
        [ha, hb, hc, hd]
    }
}

/// Modes of a simply supported beam (the guideway), Eq. 2.11.
#[derive(Clone, Debug, PartialEq)]
pub struct SimplySupportedModes {
    l: f64,
    n: usize,
    /// pi / l
    k: f64,
}

impl SimplySupportedModes {
    /// n modes (n may be 0) of a simply supported beam of length l (> 0).
    ///
    /// # Panics
    /// If `l` is not finite and positive.
    pub fn new(l: f64, n: usize) -> Self {
        assert!(
            l.is_finite() && l > 0.0,
            "simply supported beam length must be finite and > 0, got {l}"
        );
        SimplySupportedModes { l, n, k: PI / l }
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when there are no modes.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Beam length `L_g` (m).
    pub fn length(&self) -> f64 {
        self.l
    }

    /// beta_j = (j+1) pi / l, j 0-based
    ///
    /// # Panics
    /// If `j >= len()`.
    pub fn beta(&self, j: usize) -> f64 {
        assert!(j < self.n, "mode index {j} out of range (n = {})", self.n);
        (j + 1) as f64 * self.k
    }

    /// psi_j(x) = sin(beta_j x) and derivatives (Eq. 2.11). For x outside [0, l] return all zeros
    /// (the contact point has left the guideway: it carries no load there).
    ///
    /// # Panics
    /// If `j >= len()`.
    pub fn eval(&self, j: usize, x: f64) -> ModeValue {
        let b = self.beta(j);
        if x < 0.0 || x > self.l {
            return ModeValue::default();
        }
        let (s, c) = (b * x).sin_cos();
        ModeValue {
            f: s,
            d1: b * c,
            d2: -b * b * s,
            d3: -b * b * b * c,
        }
    }

    /// Fill `out[j] = eval(j, x)` for all modes at once (one `sin_cos`, then the angle-addition
    /// recurrence `sin((j+1)a) = sin(ja) cos a + cos(ja) sin a`, `cos((j+1)a) = cos(ja) cos a -
    /// sin(ja) sin a`).
    ///
    /// # Panics
    /// If `out.len() < len()`; entries beyond `len()` are left untouched.
    pub fn eval_all(&self, x: f64, out: &mut [ModeValue]) {
        assert!(
            out.len() >= self.n,
            "eval_all: output holds {} entries, need {}",
            out.len(),
            self.n
        );
        let out = &mut out[..self.n];
        if x < 0.0 || x > self.l {
            out.fill(ModeValue::default());
            return;
        }
        let (s1, c1) = (self.k * x).sin_cos();
        let (mut sj, mut cj) = (s1, c1);
        for (j, o) in out.iter_mut().enumerate() {
            let b = (j + 1) as f64 * self.k;
            let b2 = b * b;
            *o = ModeValue {
                f: sj,
                d1: b * cj,
                d2: -b2 * sj,
                d3: -b2 * b * cj,
            };
            let sn = sj * c1 + cj * s1;
            cj = cj * c1 - sj * s1;
            sj = sn;
        }
    }

    /// The mode values `psi_j(x)` alone into `out[j]`: the `f` of [`Self::eval_all`], bit for
    /// bit (the same recurrence), without the derivatives.
    ///
    /// # Panics
    /// If `out.len() < len()`.
    pub fn eval_all_values(&self, x: f64, out: &mut [f64]) {
        assert!(
            out.len() >= self.n,
            "eval_all_values: output holds {} entries, need {}",
            out.len(),
            self.n
        );
        let out = &mut out[..self.n];
        if x < 0.0 || x > self.l {
            out.fill(0.0);
            return;
        }
        let (s1, c1) = (self.k * x).sin_cos();
        let (mut sj, mut cj) = (s1, c1);
        for o in out.iter_mut() {
            *o = sj;
            let sn = sj * c1 + cj * s1;
            cj = cj * c1 - sj * s1;
            sj = sn;
        }
    }

    /// int_0^l psi_j^2 = l/2
    pub fn mass_integral(&self) -> f64 {
        0.5 * self.l
    }
}

#[cfg(test)]
// Reference values are pasted as printed by mpmath (20 digits), more than f64 holds.
#[allow(clippy::excessive_precision)]
mod tests {
    use super::*;

    /// Vehicle length of Table 1 (L_v = 4 m); the mpmath reference values below use it too.
    const LV: f64 = 4.0;

    /// `|got - expected| <= tol`, printing both on failure.
    #[track_caller]
    fn check(what: &str, got: f64, expected: f64, tol: f64) {
        let err = (got - expected).abs();
        assert!(
            err <= tol,
            "{what}: got {got:e}, expected {expected:e}, |err| = {err:e} > tol {tol:e}"
        );
    }

    /// Composite Gauss-Legendre of `g` over [0, l] with `panels` panels (independent of the
    /// module's own quadrature loop).
    fn quad(l: f64, panels: usize, g: impl Fn(f64) -> f64) -> f64 {
        let rule = GaussLegendre::new(20).unwrap();
        let h = l / panels as f64;
        (0..panels)
            .map(|p| rule.integrate(p as f64 * h, (p + 1) as f64 * h, &g))
            .sum()
    }

    /// Naive Eq. 2.9/2.10 with cosh/sinh (only usable for low modes).
    fn naive(beta: f64, l: f64, x: f64) -> ModeValue {
        let t = beta * l;
        let u = (t.cos() - t.cosh()) / (t.sin() - t.sinh());
        let z = beta * x;
        let (s, c, sh, ch) = (z.sin(), z.cos(), z.sinh(), z.cosh());
        ModeValue {
            f: c + ch - u * (s + sh),
            d1: beta * (-s + sh - u * (c + ch)),
            d2: beta.powi(2) * (-c + ch - u * (-s + sh)),
            d3: beta.powi(3) * (s + sh - u * (-c + ch)),
        }
    }

    fn components(v: ModeValue) -> [f64; 4] {
        [v.f, v.d1, v.d2, v.d3]
    }

    #[test]
    fn exact_roots_match_known_values() {
        // Roots of cos x cosh x = 1 (e.g. Blevins, "Formulas for natural frequency and mode
        // shape", Table 8-1); confirmed with mpmath findroot at 40 digits:
        // 4.730040744862704026024, 7.853204624095837556477, 10.99560783800167090667.
        let expected = [4.730040744862704, 7.853204624095838, 10.995607838001671];
        for (j, &e) in expected.iter().enumerate() {
            check(
                &format!("root {j}"),
                RootChoice::Exact.root(j),
                e,
                2.0 * f64::EPSILON * e,
            );
        }
        let m = FreeFreeModes::new(LV, 3, RootChoice::Exact);
        check("beta_0", m.beta(0), expected[0] / LV, 1e-15);
    }

    #[test]
    fn exact_roots_stable_to_many_modes() {
        // For large t the roots approach (j + 1/2) pi with |t - (j+1/2) pi| ~ 2 e^{-t}
        // (from cos t = sech t), so the spacing tends to pi; residual cos t - sech t ~ eps.
        let n = 200;
        let roots: Vec<f64> = (0..n).map(|j| RootChoice::Exact.root(j)).collect();
        for j in 0..n {
            let t = roots[j];
            let sech = 2.0 * (-t).exp() / (1.0 + (-2.0 * t).exp());
            check(
                &format!("residual {j}"),
                t.cos() - sech,
                0.0,
                4.0 * f64::EPSILON * t,
            );
            let paper = RootChoice::Paper.root(j);
            check(
                &format!("near paper root {j}"),
                t,
                paper,
                2.5 * (-paper).exp() + 4.0 * f64::EPSILON * t,
            );
            if j > 0 {
                assert!(t > roots[j - 1], "roots not monotone at {j}");
                let gap = t - roots[j - 1];
                let tol = if j >= 10 { 1e-12 } else { 0.05 };
                check(&format!("spacing {j}"), gap, PI, tol);
            }
        }
    }

    #[test]
    fn paper_roots_and_sizes() {
        // Eq. 2.10: beta_j L = (j + 1/2) pi, 1-based j.
        let m = FreeFreeModes::new(LV, 5, RootChoice::Paper);
        assert_eq!(m.len(), 5);
        assert!(!m.is_empty());
        assert_eq!(m.length(), LV);
        assert_eq!(m.root_choice(), RootChoice::Paper);
        for j in 0..5 {
            check("beta", m.beta(j), (j as f64 + 1.5) * PI / LV, 1e-15);
        }
        let e = FreeFreeModes::new(LV, 0, RootChoice::Exact);
        assert!(e.is_empty());
        assert_eq!(e.len(), 0);
        let mut out: [ModeValue; 0] = [];
        e.eval_all(1.0, &mut out);
        assert_eq!(RootChoice::default(), RootChoice::Paper);
    }

    #[test]
    fn upsilon_matches_printed_formula() {
        // Eq. 2.10 evaluated directly (fine for low modes).
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, 5, roots);
            for j in 0..5 {
                let t = m.beta(j) * LV;
                let u = (t.cos() - t.cosh()) / (t.sin() - t.sinh());
                check(&format!("ups {j}"), m.upsilon(j), u, 1e-14);
            }
        }
    }

    #[test]
    fn stable_eval_matches_naive_low_modes() {
        // The naive formula cancels terms of size cosh(beta x) ~ e^{beta L}/2, so it is only
        // accurate to ~ eps cosh(beta L): tolerance 1e-12 + 16 eps cosh(beta L), on the scale
        // beta^k of the k-th derivative (~1e-12 for mode 1, ~1e-9 for mode 5).
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, 5, roots);
            for j in 0..5 {
                let b = m.beta(j);
                let tol = 1e-12 + 16.0 * f64::EPSILON * (b * LV).cosh();
                for i in 0..=40 {
                    let x = LV * i as f64 / 40.0;
                    let got = components(m.eval(j, x));
                    let exp = components(naive(b, LV, x));
                    for k in 0..4 {
                        check(
                            &format!("{roots:?} j={j} x={x} d{k}"),
                            got[k] / b.powi(k as i32),
                            exp[k] / b.powi(k as i32),
                            tol,
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn stable_eval_matches_mpmath_reference() {
        // Reference values computed with mpmath 1.3.0 (dps = 200, enough to survive the
        // ~70-digit cancellation of cosh - Ups sinh at beta L ~ 160; printed to 20 digits):
        //
        // from mpmath import mp, mpf, cos, cosh, sin, sinh, pi, findroot
        // mp.dps = 200
        // L = mpf(4)
        // xs = [mpf(v) for v in (0.0, 0.375, 1.5, 2.8125, 3.90625, 4.0)]
        // def ref(j, exact):
        //     t = (j + mpf(3)/2)*pi            # 0-based j
        //     if exact: t = findroot(lambda z: cos(z)*cosh(z) - 1, t)
        //     b = t/L
        //     U = (cos(t) - cosh(t))/(sin(t) - sinh(t))
        //     for x in xs:
        //         u = b*x
        //         f  = cos(u) + cosh(u) - U*(sin(u) + sinh(u))
        //         d1 = b*(-sin(u) + sinh(u) - U*(cos(u) + cosh(u)))
        //         d2 = b**2*(-cos(u) + cosh(u) - U*(-sin(u) + sinh(u)))
        //         d3 = b**3*(sin(u) + sinh(u) - U*(-cos(u) + cosh(u)))
        //         print("(%s, [%s])," % (mp.nstr(x, 10),
        //               ", ".join(mp.nstr(v, 20) for v in (f, d1, d2, d3))))
        // for j, e in ((29, False), (49, False), (2, True)):
        //     print(j, e); ref(j, e)
        //
        // Tolerance 1e-12 on the scale beta^k: the f64 phase beta x carries an error of
        // ~ beta L eps ~ 3e-14 at mode 50.
        type Row = (f64, [f64; 4]);
        let paper30: [Row; 6] = [
            (0.0, [2.0, -47.909287967244346887, 0.0, 0.0]),
            (
                0.375,
                [
                    -1.3314188597810256128,
                    11.409804686121192898,
                    764.14544590991115479,
                    -6550.6817382616222922,
                ],
            ),
            (
                1.5,
                [
                    0.78569495838710242956,
                    28.167681424982984157,
                    -450.85138465444313507,
                    -16163.31890308753858,
                ],
            ),
            (
                2.8125,
                [
                    0.81431575362819743158,
                    27.697306328459721757,
                    -467.27471157924285149,
                    -15893.405928209517457,
                ],
            ),
            (
                3.90625,
                [
                    1.2997483671215161814,
                    -6.2695553077185737505,
                    -867.30491738512979497,
                    687.69264109036208402,
                ],
            ),
            (
                4.0,
                [
                    -2.0,
                    -47.909287967244346887,
                    0.0,
                    -1.3389068432938027578e-37,
                ],
            ),
        ];
        let paper50: [Row; 6] = [
            (0.0, [2.0, -79.325214503142279271, 0.0, 0.0]),
            (
                0.375,
                [
                    -1.4125097330411620706,
                    -2.7522881744935845911,
                    2222.0518132823701276,
                    4329.6428954634530985,
                ],
            ),
            (
                1.5,
                [
                    -1.175875602419358717,
                    31.162710554047163772,
                    1849.7962662326898287,
                    -49022.758453328602551,
                ],
            ),
            (
                2.8125,
                [
                    1.0242400472191165081,
                    38.677292507431846083,
                    -1611.2549755890094763,
                    -60844.115755980715029,
                ],
            ),
            (
                3.90625,
                [
                    0.26862620186848857038,
                    53.912437222693539977,
                    -498.95232100228484228,
                    -87839.913435740293014,
                ],
            ),
            (
                4.0,
                [
                    -2.0,
                    -79.325214503142279271,
                    0.0,
                    -3.1347138358461661819e-64,
                ],
            ),
        ];
        let exact3: [Row; 6] = [
            (0.0, [2.0, -5.4976194683688257718, 0.0, 0.0]),
            (
                0.375,
                [
                    0.013147469691790879691,
                    -4.7513886455206676365,
                    5.292170247493850976,
                    21.086838998491153851,
                ],
            ),
            (
                1.5,
                [
                    0.29311492210228129825,
                    3.7711196061967543139,
                    -1.9545767208198408604,
                    -29.125868369607586996,
                ],
            ),
            (
                2.8125,
                [
                    -0.83140075478252345081,
                    -2.960793410063338422,
                    6.8667305687924732656,
                    23.942792880406952914,
                ],
            ),
            (
                3.90625,
                [
                    1.4849468017989281042,
                    5.482946754810374708,
                    0.45875279949277018048,
                    -9.3271406569854053722,
                ],
            ),
            (4.0, [2.0, 5.4976194683688257718, 0.0, 0.0]),
        ];
        let paper = FreeFreeModes::new(LV, 50, RootChoice::Paper);
        let exact = FreeFreeModes::new(LV, 3, RootChoice::Exact);
        for (m, j, rows) in [
            (&paper, 29, &paper30),
            (&paper, 49, &paper50),
            (&exact, 2, &exact3),
        ] {
            let b = m.beta(j);
            for &(x, exp) in rows.iter() {
                let got = components(m.eval(j, x));
                for k in 0..4 {
                    let scale = b.powi(k as i32);
                    check(
                        &format!("{:?} mode {} x={x} d{k}", m.root_choice(), j + 1),
                        got[k] / scale,
                        exp[k] / scale,
                        1e-12,
                    );
                }
            }
        }
    }

    #[test]
    fn high_modes_are_finite() {
        // N = 200: beta L ~ 630, where cosh(beta L) ~ 1e273 and cosh overflows near 710.
        // Values stay O(1) on the beta^k scale and int phi^2 -> L (E = e^{-beta L} ~ 0).
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, 200, roots);
            let mut out = vec![ModeValue::default(); 200];
            for i in 0..=16 {
                let x = LV * i as f64 / 16.0;
                m.eval_all(x, &mut out);
                for (j, v) in out.iter().enumerate() {
                    let b = m.beta(j);
                    for (k, c) in components(*v).iter().enumerate() {
                        assert!(c.is_finite(), "{roots:?} j={j} x={x} d{k} = {c}");
                        assert!(c.abs() / b.powi(k as i32) <= 2.5, "j={j} x={x} d{k} = {c}");
                    }
                }
            }
            for j in [150, 199] {
                let ints = m.integrals(j);
                check(&format!("ha {j}"), ints.ha, LV, 1e-11 * LV);
                check(&format!("hd {j}"), ints.hd, 0.0, 1e-11 * LV);
                check(&format!("hb {j}"), ints.hb, 0.0, 1e-11);
            }
            // Boundary values phi(0) = 2, phi(L) = 2 (-1)^j (0-based j).
            check("phi_199(0)", m.eval(199, 0.0).f, 2.0, 1e-12);
            check("phi_199(L)", m.eval(199, LV).f, -2.0, 1e-12);
        }
    }

    #[test]
    fn eval_all_matches_eval_free_free() {
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, 12, roots);
            let mut out = vec![ModeValue::default(); 13];
            out[12].f = 7.0;
            m.eval_all(1.234, &mut out);
            for (j, v) in out.iter().take(12).enumerate() {
                assert_eq!(*v, m.eval(j, 1.234));
            }
            assert_eq!(out[12].f, 7.0, "entries beyond len() must be untouched");
        }
    }

    #[test]
    fn exact_roots_orthonormality() {
        // int phi_i phi_j = L delta_ij for exact roots (module docs: 4 beta^4 int phi^2 =
        // [x(beta^4 phi^2 - 2 phi' phi''' + phi''^2) + 3 phi phi''' - phi' phi'']_0^L = beta^4 L
        // phi(L)^2 with phi(L)^2 = 4). Independent 20-point quadrature, 64 panels.
        let n = 12;
        let m = FreeFreeModes::new(LV, n, RootChoice::Exact);
        for i in 0..n {
            for j in 0..=i {
                let got = quad(LV, 64, |x| m.eval(i, x).f * m.eval(j, x).f);
                let exp = if i == j { LV } else { 0.0 };
                check(&format!("<phi_{i}, phi_{j}>"), got, exp, 1e-12 * LV);
            }
        }
    }

    #[test]
    fn exact_roots_integral_identities() {
        // Exact roots, module docs: ha = L, hd = [phi''']/beta^4 = 0, hb = [phi^2/2] = 0
        // (phi(0)^2 = phi(L)^2 = 4), d = beta^4 ha. Tolerances: 1e-12 on the natural scale
        // (L for ha, hd; 1 for hb; beta^4 L for d).
        let n = 50;
        let m = FreeFreeModes::new(LV, n, RootChoice::Exact);
        for j in 0..n {
            let b = m.beta(j);
            let h = m.integrals(j);
            check(&format!("ha {j}"), h.ha, LV, 1e-12 * LV);
            check(&format!("hd {j}"), h.hd, 0.0, 1e-12 * LV);
            check(&format!("hb {j}"), h.hb, 0.0, 1e-12);
            check(&format!("d {j}"), h.d / b.powi(4), h.ha, 1e-12 * LV);
            let f0 = m.eval(j, 0.0).f;
            let fl = m.eval(j, LV).f;
            check(&format!("phi(0)^2 {j}"), f0 * f0, 4.0, 1e-12);
            check(&format!("phi(L)^2 {j}"), fl * fl, 4.0, 1e-12);
        }
    }

    #[test]
    fn exact_roots_free_end_conditions() {
        // phi''(0) = phi'''(0) = phi''(L) = 0 for any beta (Eq. 2.9 with Ups of Eq. 2.10);
        // phi'''(L) = 0 only for cos(bL) cosh(bL) = 1. Checked relative to the beta^2, beta^3
        // scale.
        let n = 50;
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, n, roots);
            for j in 0..n {
                let b = m.beta(j);
                for x in [0.0, LV] {
                    let v = m.eval(j, x);
                    check(
                        &format!("{roots:?} phi'' j={j} x={x}"),
                        v.d2 / (b * b),
                        0.0,
                        1e-13,
                    );
                    if roots == RootChoice::Exact || x == 0.0 {
                        check(&format!("phi''' j={j} x={x}"), v.d3 / b.powi(3), 0.0, 1e-13);
                    }
                }
            }
        }
        // Paper roots violate phi'''(L) = 0 by O(e^{-bL}); since phi'''' = beta^4 phi for any
        // beta, phi'''(L) - phi'''(0) = beta^4 int phi, i.e. phi'''(L) = beta^4 hd
        // (mode 1: phi'''(L)/beta^3 = beta hd = -0.0353, hd from the mpmath table below).
        let p = FreeFreeModes::new(LV, 4, RootChoice::Paper);
        for j in 0..4 {
            let b = p.beta(j);
            let v = p.eval(j, LV);
            let hd = p.integrals(j).hd;
            check(
                &format!("phi'''(L) mode {}", j + 1),
                v.d3 / b.powi(3),
                b * hd,
                1e-13,
            );
            if j == 0 {
                assert!((v.d3 / b.powi(3)).abs() > 1e-2);
            }
        }
    }

    #[test]
    fn integration_by_parts_hc() {
        // hc = int phi phi'' = [phi phi']_0^L - int phi'^2 holds for any beta.
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, 50, roots);
            for j in 0..50 {
                let b = m.beta(j);
                let (v0, vl) = (m.eval(j, 0.0), m.eval(j, LV));
                let h = m.integrals(j);
                let rhs = vl.f * vl.d1 - v0.f * v0.d1 - h.c;
                check(&format!("{roots:?} hc {j}"), h.hc, rhs, 1e-12 * b * b * LV);
            }
        }
    }

    #[test]
    fn paper_root_integrals_match_mpmath() {
        // mpmath 1.3.0, dps = 40, mpmath.quad on 16 sub-intervals of [0, 4], naive Eq. 2.9 with
        // t = (j + 3/2) pi (0-based j), U from Eq. 2.10:
        // [int phi^2, int phi phi', int phi phi'', int phi, int phi'^2, int phi''^2]
        let expected: [[f64; 6]; 4] = [
            [
                3.9558386396323116225,
                -0.069357307545873124245,
                -3.064580163866215683,
                -0.029965065347919319355,
                12.242774074574645077,
                7.7335673535808865641,
            ],
            [
                4.0011881063366581206,
                0.0031104541782720836012,
                -11.513670280194425545,
                -0.00079145568354989481943,
                27.239950891997905171,
                59.447904462164491822,
            ],
            [
                3.9999633860196134482,
                -0.00013419724702571714884,
                -24.726124907696339466,
                -0.000024410139214809689551,
                46.716166788598987734,
                228.39838005543045151,
            ],
            [
                4.0000012307122469154,
                5.7995948303825372709e-6,
                -42.896418324857704632,
                -8.204736416741259885e-7,
                71.170813699516355731,
                624.12205149248007996,
            ],
        ];
        let m = FreeFreeModes::new(LV, 4, RootChoice::Paper);
        for (j, e) in expected.iter().enumerate() {
            let b = m.beta(j);
            let h = m.integrals(j);
            // Tolerance 1e-12 on the natural scale of each integral.
            let scale = [LV, 1.0, b * b * LV, LV, b * b * LV, b.powi(4) * LV];
            let got = [h.ha, h.hb, h.hc, h.hd, h.c, h.d];
            for k in 0..6 {
                check(
                    &format!("mode {} int {k}", j + 1),
                    got[k],
                    e[k],
                    1e-12 * scale[k],
                );
            }
        }
    }

    #[test]
    fn printed_closed_forms_paper_roots() {
        // Eqs. 2.16a-d as printed equal the integrals for beta L = (j + 1/2) pi (module docs:
        // they are the general closed forms with cos(bL) = 0, sin^2(bL) = 1). The printed forms
        // cancel terms of size cosh^2(bL), so the f64 rounding error is ~ eps cosh^2(bL) times
        // the prefactor: tolerance 16 eps cosh^2(bL) * [1/beta, 1, beta, 1/beta] plus 1e-12 of
        // the natural scale [L, 1, beta^2 L, L]. Modes 1-3 only: at mode 3, eps cosh^2 ~ 2e-7 is
        // still below hb ~ 1.3e-4; by mode 4 (eps cosh^2 ~ 1e-4 > hb ~ 6e-6) nothing is left.
        let m = FreeFreeModes::new(LV, 3, RootChoice::Paper);
        for j in 0..3 {
            let b = m.beta(j);
            let ch2 = (b * LV).cosh().powi(2);
            let h = m.integrals(j);
            let printed = m.printed_closed_forms(j);
            let quad = [h.ha, h.hb, h.hc, h.hd];
            let pref = [1.0 / b, 1.0, b, 1.0 / b];
            let scale = [LV, 1.0, b * b * LV, LV];
            for k in 0..4 {
                let tol = 16.0 * f64::EPSILON * ch2 * pref[k] + 1e-12 * scale[k];
                check(
                    &format!("2.16{} mode {}", ["a", "b", "c", "d"][k], j + 1),
                    printed[k],
                    quad[k],
                    tol,
                );
            }
        }
    }

    #[test]
    fn printed_closed_forms_exact_roots() {
        // Module docs: 2.16c is exact also when cos(bL) cosh(bL) = 1, whereas 2.16a, b, d are
        // off by O(e^{-bL}) (mpmath, mode 1: printed ha = 3.9706691793838383023 vs int phi^2 = 4,
        // printed hb = -0.034995546998470067352 vs 0, printed hd = -0.014665410308080848829
        // vs 0). Tolerance as in `printed_closed_forms_paper_roots`.
        let m = FreeFreeModes::new(LV, 3, RootChoice::Exact);
        for j in 0..3 {
            let b = m.beta(j);
            let ch2 = (b * LV).cosh().powi(2);
            let h = m.integrals(j);
            let printed = m.printed_closed_forms(j);
            let tol = 16.0 * f64::EPSILON * ch2 * b + 1e-12 * b * b * LV;
            check(
                &format!("2.16c exact mode {}", j + 1),
                printed[2],
                h.hc,
                tol,
            );
        }
        let p = m.printed_closed_forms(0);
        check("printed ha mode 1", p[0], 3.9706691793838383023, 1e-10);
        check("printed hb mode 1", p[1], -0.034995546998470067352, 1e-10);
        check("printed hd mode 1", p[3], -0.014665410308080848829, 1e-10);
        assert!((p[0] - m.integrals(0).ha).abs() > 1e-2);
    }

    #[test]
    fn general_closed_forms_match_quadrature() {
        // The general closed forms derived in the module docs (any beta) against the
        // quadrature, both root choices, modes 1-3; tolerance as for the printed forms.
        for roots in [RootChoice::Paper, RootChoice::Exact] {
            let m = FreeFreeModes::new(LV, 3, roots);
            for j in 0..3 {
                let b = m.beta(j);
                let t = b * LV;
                let (s, c, ch, sh, u) = (t.sin(), t.cos(), t.cosh(), t.sinh(), m.upsilon(j));
                let u2 = u * u;
                let ha = (t + (1.0 + u2) * ch * sh / 2.0 - u * (sh * sh + s * s)
                    + (1.0 + u2) * s * ch
                    - 2.0 * u * s * sh
                    + (1.0 - u2) * (s * c / 2.0 + c * sh))
                    / b;
                let phil = c + ch - u * (s + sh);
                let hb = (phil * phil - 4.0) / 2.0;
                let hc = b
                    * ((1.0 + u2) * ch * sh / 2.0
                        - u * (sh * sh - s * s)
                        - t * u2
                        - (1.0 - u2) * s * c / 2.0);
                let hd = (s + sh - u * (ch - c)) / b;
                let h = m.integrals(j);
                let ch2 = ch * ch;
                let pairs = [
                    (ha, h.ha, 1.0 / b, LV),
                    (hb, h.hb, 1.0, 1.0),
                    (hc, h.hc, b, b * b * LV),
                    (hd, h.hd, 1.0 / b, LV),
                ];
                for (k, (cf, q, pref, scale)) in pairs.into_iter().enumerate() {
                    let tol = 16.0 * f64::EPSILON * ch2 * pref + 1e-12 * scale;
                    check(&format!("{roots:?} general {k} mode {}", j + 1), cf, q, tol);
                }
            }
        }
    }

    #[test]
    fn quadrature_converged() {
        // Doubling the panels (independent 20-point rule) changes nothing beyond 1e-12.
        let m = FreeFreeModes::new(LV, 30, RootChoice::Paper);
        for j in [0, 7, 29] {
            let b = m.beta(j);
            let panels = 2 * ((b * LV / PI).ceil() as usize);
            let h = m.integrals(j);
            let d = quad(LV, panels, |x| m.eval(j, x).d2.powi(2));
            check(&format!("d {j}"), h.d, d, 1e-12 * b.powi(4) * LV);
            let ha = quad(LV, panels, |x| m.eval(j, x).f.powi(2));
            check(&format!("ha {j}"), h.ha, ha, 1e-12 * LV);
        }
    }

    #[test]
    fn simply_supported_basics() {
        // Eq. 2.11: psi_j = sin(j pi x / L_g); psi(0) = psi(L) = 0; zero outside [0, L_g].
        let lg = 10.0;
        let g = SimplySupportedModes::new(lg, 8);
        assert_eq!(g.len(), 8);
        assert!(!g.is_empty());
        assert!(SimplySupportedModes::new(lg, 0).is_empty());
        assert_eq!(g.length(), lg);
        for j in 0..8 {
            let b = g.beta(j);
            check("beta", b, (j + 1) as f64 * PI / lg, 1e-15);
            check(&format!("psi_{j}(0)"), g.eval(j, 0.0).f, 0.0, 1e-15);
            check(&format!("psi_{j}(L)"), g.eval(j, lg).f, 0.0, 1e-14);
            check(&format!("psi_{j}'(0)"), g.eval(j, 0.0).d1, b, 1e-15);
            for x in [-1e-9, -3.0, lg + 1e-9, 25.0] {
                assert_eq!(g.eval(j, x), ModeValue::default(), "x = {x}");
            }
            let v = g.eval(j, 3.7);
            check("f", v.f, (b * 3.7).sin(), 1e-15);
            check("d2", v.d2, -b * b * v.f, 1e-15 * b * b);
            check("d3", v.d3, -b * b * v.d1, 1e-15 * b * b * b);
        }
        let mut out = vec![
            ModeValue {
                f: 1.0,
                ..Default::default()
            };
            8
        ];
        g.eval_all(-0.5, &mut out);
        assert!(out.iter().all(|v| *v == ModeValue::default()));
        g.eval_all(lg + 0.5, &mut out);
        assert!(out.iter().all(|v| *v == ModeValue::default()));
    }

    #[test]
    fn simply_supported_eval_all_recurrence() {
        // Angle-addition recurrence vs direct sin/cos, N = 50 and N = 200; 1e-12 on the beta^k
        // scale (the recurrence error grows ~ j eps).
        let lg = 12.5;
        for n in [50, 200] {
            let g = SimplySupportedModes::new(lg, n);
            let mut out = vec![ModeValue::default(); n];
            for i in 0..=97 {
                let x = lg * i as f64 / 97.0;
                g.eval_all(x, &mut out);
                for (j, v) in out.iter().enumerate() {
                    let b = g.beta(j);
                    let got = components(*v);
                    let exp = components(g.eval(j, x));
                    for k in 0..4 {
                        let scale = b.powi(k as i32);
                        check(
                            &format!("n={n} j={j} x={x} d{k}"),
                            got[k] / scale,
                            exp[k] / scale,
                            1e-12,
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn simply_supported_mass_integral() {
        // int_0^L sin^2(j pi x / L) dx = L/2 and orthogonality.
        let lg = 7.0;
        let g = SimplySupportedModes::new(lg, 6);
        check("mass", g.mass_integral(), lg / 2.0, 0.0);
        for i in 0..6 {
            for j in 0..=i {
                let got = quad(lg, 16, |x| g.eval(i, x).f * g.eval(j, x).f);
                let exp = if i == j { g.mass_integral() } else { 0.0 };
                check(&format!("<psi_{i}, psi_{j}>"), got, exp, 1e-13 * lg);
            }
        }
    }

    #[test]
    fn guideway_values_equal_eval_all_bit_for_bit() {
        let g = SimplySupportedModes::new(7.9, 50);
        let mut full = vec![ModeValue::default(); 50];
        let mut values = vec![0.0_f64; 50];
        for &x in &[-0.1, 0.0, 0.37, 4.2, 7.9, 8.0] {
            g.eval_all(x, &mut full);
            g.eval_all_values(x, &mut values);
            for (j, (f, v)) in full.iter().zip(&values).enumerate() {
                assert_eq!(f.f.to_bits(), v.to_bits(), "x {x}, mode {j}");
            }
        }
    }
}
