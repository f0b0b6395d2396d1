//! Prescribed axial motion of the vehicle (Sec. 2.1, Eqs. 2.1-2.5).
//!
//! The thrust ramps linearly from 0 to `P_max` over `t_b` and stays there (Fig. 3). The axial
//! equation 2.15a, `m_v x_r'' = P(t) - m_v g sin(theta_E)`, is integrated in closed form for the
//! rear-shoe position `zeta(t)` (the axial motion does not feel the transverse motion):
//!
//! - `0 <= t <= t_b`: `zeta = (P_max t^3 / (6 t_b) - m_v g sin(theta_E) t^2 / 2) / m_v + zeta_R`
//!   (Eq. 2.1, the vehicle starts at rest);
//! - `t > t_b`: `zeta = a (t - t_b)^2 / 2 + zeta'(t_b) (t - t_b) + zeta(t_b)` with
//!   `a = (P_max - m_v g sin(theta_E)) / m_v` (Eqs. 2.2, 2.3).
//!
//! `t_F` and `t_R` solve `zeta(t) = target` for the targets of [`TimeConvention`]. Eqs. 2.4 and
//! 2.5 are the closed-form roots for targets reached after `t_b`; a target reached during the
//! ramp (a very short guideway) is found by bisection on the cubic, which is monotone after its
//! minimum (the vehicle first slides back while `P(t) < m_v g sin(theta_E)`).

use crate::params::{Params, TimeConvention};

/// Axial kinematics of one launch: thrust, `zeta(t)` and its derivatives, switch times.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    m_v: f64,
    p_max: f64,
    t_b: f64,
    /// `g sin(theta_E)`, m/s^2.
    g_sin: f64,
    zeta_r: f64,
    /// `zeta(t_b)`, `zeta'(t_b)`.
    zeta_b: f64,
    zeta_dot_b: f64,
    /// Plateau acceleration `a`, m/s^2.
    accel: f64,
    t_f: f64,
    t_r: f64,
}

impl Kinematics {
    /// Build from validated parameters (`P_max > m_v g sin(theta_E)` is required).
    pub fn new(p: &Params) -> Self {
        let m_v = p.m_v();
        let g_sin = p.g * p.theta_e.sin();
        let t_b = p.t_b;
        let zeta_r = p.zeta_r;
        let mut k = Self {
            m_v,
            p_max: p.p_max,
            t_b,
            g_sin,
            zeta_r,
            zeta_b: 0.0,
            zeta_dot_b: 0.0,
            accel: p.p_max / m_v - g_sin,
            t_f: 0.0,
            t_r: 0.0,
        };
        k.zeta_b = k.ramp_zeta(t_b);
        k.zeta_dot_b = k.ramp_zeta_dot(t_b);
        let zeta_f = p.zeta_f();
        let (target_f, target_r) = match p.times {
            // Eqs. 2.4, 2.5 as printed: zeta_F - zeta(t_b) with zeta(t_b) including zeta_R.
            TimeConvention::Paper => (zeta_f, zeta_f + p.d),
            // Front shoe at the guideway end (zeta + d = L_g), then the rear shoe (zeta = L_g).
            TimeConvention::Geometric => (zeta_r + zeta_f, zeta_r + zeta_f + p.d),
        };
        k.t_f = k.time_at(target_f);
        k.t_r = k.time_at(target_r);
        k
    }

    fn ramp_zeta(&self, t: f64) -> f64 {
        (self.p_max / (6.0 * self.t_b) * t.powi(3)) / self.m_v - 0.5 * self.g_sin * t * t
            + self.zeta_r
    }

    fn ramp_zeta_dot(&self, t: f64) -> f64 {
        self.p_max / (2.0 * self.t_b) * t * t / self.m_v - self.g_sin * t
    }

    /// Thrust `P(t)`, N.
    pub fn thrust(&self, t: f64) -> f64 {
        if t <= 0.0 {
            0.0
        } else if t < self.t_b {
            self.p_max * t / self.t_b
        } else {
            self.p_max
        }
    }

    /// `(zeta, zeta', zeta'')` at time `t >= 0` (m, m/s, m/s^2).
    pub fn zeta(&self, t: f64) -> (f64, f64, f64) {
        if t <= self.t_b {
            let t = t.max(0.0);
            (
                self.ramp_zeta(t),
                self.ramp_zeta_dot(t),
                self.thrust(t) / self.m_v - self.g_sin,
            )
        } else {
            let tau = t - self.t_b;
            (
                0.5 * self.accel * tau * tau + self.zeta_dot_b * tau + self.zeta_b,
                self.accel * tau + self.zeta_dot_b,
                self.accel,
            )
        }
    }

    /// Time when `zeta` reaches `target` (moving forward).
    fn time_at(&self, target: f64) -> f64 {
        if target >= self.zeta_b {
            // Eqs. 2.4 / 2.5.
            let a = self.accel;
            let v = self.zeta_dot_b;
            self.t_b + ((v * v + 2.0 * (target - self.zeta_b) * a).sqrt() - v) / a
        } else {
            // During the ramp: zeta is decreasing until t* = 2 t_b m_v g sin / P_max, then
            // increasing; target > zeta_R - (slide-back) is reached once after t*.
            let t_star = (2.0 * self.t_b * self.m_v * self.g_sin / self.p_max).min(self.t_b);
            let (mut lo, mut hi) = (t_star, self.t_b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if self.ramp_zeta(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        }
    }

    /// Smallest `zeta` of the launch, m: the vehicle slides back while the thrust builds up
    /// and `P(t) < m_v g sin(theta_E)`; the minimum is where `zeta' = 0`.
    pub fn min_zeta(&self) -> f64 {
        let t_star = 2.0 * self.t_b * self.m_v * self.g_sin / self.p_max;
        if t_star <= self.t_b {
            self.ramp_zeta(t_star)
        } else {
            // Still sliding back at t_b (P_max < 2 m_v g sin(theta_E)): the minimum is on the
            // plateau, zeta' = zeta'(t_b) + a (t - t_b) = 0.
            self.zeta_b - 0.5 * self.zeta_dot_b * self.zeta_dot_b / self.accel
        }
    }

    /// `t_F`: the front shoe leaves the guideway (end of the two-shoe phase), s.
    pub fn t_f(&self) -> f64 {
        self.t_f
    }

    /// `t_R`: the rear shoe leaves the guideway (take-off), s.
    pub fn t_r(&self) -> f64 {
        self.t_r
    }

    /// Thrust build-up time `t_b`, s.
    pub fn t_b(&self) -> f64 {
        self.t_b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(got: f64, expected: f64, tol: f64, what: &str) {
        assert!(
            (got - expected).abs() <= tol,
            "{what}: got {got}, expected {expected} (tol {tol})"
        );
    }

    /// Published switch times, Sec. 3.3: t_F = 0.5136 s, t_R = 0.6876 s, printed to 1e-4 s.
    #[test]
    fn paper_switch_times() {
        let k = Kinematics::new(&Params::default());
        close(k.t_f(), 0.5136, 0.5e-4, "t_F");
        close(k.t_r(), 0.6876, 0.5e-4, "t_R");
    }

    /// Geometric times (docs/MODEL.md): 0.519196 / 0.691669 s.
    #[test]
    fn geometric_switch_times() {
        let p = Params {
            times: TimeConvention::Geometric,
            ..Params::default()
        };
        let k = Kinematics::new(&p);
        close(k.t_f(), 0.519196, 1e-6, "t_F");
        close(k.t_r(), 0.691669, 1e-6, "t_R");
        // The front shoe is exactly at the guideway end at t_F, the rear shoe at t_R.
        close(k.zeta(k.t_f()).0 + p.d, p.l_g, 1e-12, "front shoe at t_F");
        close(k.zeta(k.t_r()).0, p.l_g, 1e-12, "rear shoe at t_R");
    }

    /// zeta is C^1 at t_b and its derivatives agree with finite differences of zeta.
    #[test]
    fn derivatives_are_consistent() {
        let k = Kinematics::new(&Params::default());
        for &t in &[0.01, 0.05, 0.0999, 0.1, 0.1001, 0.3, 0.6] {
            let h = 1e-6;
            let (_, zd, zdd) = k.zeta(t);
            let fd1 = (k.zeta(t + h).0 - k.zeta(t - h).0) / (2.0 * h);
            let fd2 = (k.zeta(t + h).1 - k.zeta(t - h).1) / (2.0 * h);
            close(zd, fd1, 1e-8, "zeta'");
            // zeta'' is continuous (P is), but the jerk jumps at t_b from P_max/(m t_b) to 0,
            // so there the central difference of zeta' is off by up to h * jerk / 2
            // (elsewhere by O(h^2)).
            let jerk = Params::default().p_max / (Params::default().m_v() * 0.1);
            close(zdd, fd2, 0.5 * h * jerk + 1e-6, "zeta''");
        }
        // Newton's law along the guideway (Eq. 2.15a): m zeta'' = P - m g sin(theta_E).
        let p = Params::default();
        for &t in &[0.0, 0.05, 0.2] {
            let lhs = p.m_v() * k.zeta(t).2;
            let rhs = k.thrust(t) - p.m_v() * p.g * p.theta_e.sin();
            close(lhs, rhs, 1e-9, "Eq. 2.15a");
        }
    }

    /// docs/MODEL.md: the vehicle first slides back; minimum zeta - zeta_R = -0.36 mm at t = 0.0215 s.
    /// Closed form: zeta' = 0 at t* = 2 t_b m g sin(theta_E) / P_max.
    #[test]
    fn initial_slide_back() {
        let p = Params::default();
        let k = Kinematics::new(&p);
        let t_star = 2.0 * p.t_b * p.m_v() * p.g * p.theta_e.sin() / p.p_max;
        close(t_star, 0.0215, 0.5e-4, "t*");
        close(
            (k.zeta(t_star).0 - p.zeta_r) * 1e3,
            -0.36,
            0.005,
            "slide-back (mm)",
        );
    }

    /// A target reached during the ramp is found on the cubic.
    #[test]
    fn switch_during_ramp() {
        let p = Params {
            l_g: 3.9,
            d: 3.7,
            zeta_r: 0.1,
            t_b: 1.0,
            ..Params::default()
        };
        let k = Kinematics::new(&p);
        // zeta_F = 0.1 m: paper target zeta = 0.1 = zeta_R, reached after the slide-back.
        assert!(k.t_f() < p.t_b, "t_F = {} should fall in the ramp", k.t_f());
        close(k.zeta(k.t_f()).0, p.zeta_f(), 1e-12, "zeta(t_F)");
        assert!(k.zeta(k.t_f()).1 > 0.0);
    }
}
