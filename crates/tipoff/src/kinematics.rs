//! Prescribed axial motion of the vehicle (Sec. 2.1, Eqs. 2.1-2.5), for the paper's thrust
//! ramp and for a piecewise-linear thrust curve.
//!
//! The axial equation 2.15a, `m_v x_r'' = P(t) - m_v g sin(theta_E)`, is integrated in closed
//! form for the rear-shoe position `zeta(t)` (the axial motion does not feel the transverse
//! motion); the vehicle starts at rest at `zeta_R`. The vehicle mass stays constant, as in the
//! paper (the propellant burnt on the rail is neglected; the sweep reports how much it is).
//!
//! **The paper's ramp** (default, [`crate::Params::thrust_curve`] `None`): the thrust ramps
//! linearly from 0 to `P_max` over `t_b` and stays there (Fig. 3):
//!
//! - `0 <= t <= t_b`: `zeta = (P_max t^3 / (6 t_b) - m_v g sin(theta_E) t^2 / 2) / m_v + zeta_R`
//!   (Eq. 2.1);
//! - `t > t_b`: `zeta = a (t - t_b)^2 / 2 + zeta'(t_b) (t - t_b) + zeta(t_b)` with
//!   `a = (P_max - m_v g sin(theta_E)) / m_v` (Eqs. 2.2, 2.3).
//!
//! `t_F` and `t_R` solve `zeta(t) = target` for the targets of [`TimeConvention`]. Eqs. 2.4 and
//! 2.5 are the closed-form roots for targets reached after `t_b`; a target reached during the
//! ramp (a very short guideway) is found by bisection on the cubic, which is monotone after its
//! minimum (the vehicle first slides back while `P(t) < m_v g sin(theta_E)`).
//!
//! **A thrust curve** ([`crate::ThrustCurve`], points `(t_i, P_i)` from `t_0 = 0`, times
//! increasing): `P(t)` is linear between the points and zero after the last one (burnout),
//! times [`crate::Params::thrust_scale`]. On each segment `zeta''` is linear in `t`, so `zeta`
//! is a cubic, exactly: `zeta = z_i + v_i tau + c_i tau^2 / 2 + j_i tau^3 / 6`, `tau = t - t_i`,
//! `c_i = P_i / m_v - g sin(theta_E)`, `j_i = (P_{i+1} - P_i) / (m_v (t_{i+1} - t_i))`, with
//! `z_i`, `v_i` carried from the end of the segment before; after burnout `zeta'' = -g
//! sin(theta_E)`. `t_F`, `t_R` are the first times `zeta` reaches its targets: each segment is
//! split at the roots of `zeta'` (a quadratic) into monotone pieces and the first piece that
//! brackets the target is bisected to adjacent doubles (far below 1e-12 s).
//!
//! **The rail stop** ([`crate::Params::rail_stop`]): a launcher's detent holds the vehicle at
//! `zeta_R` (no slide-back) until the thrust first exceeds the weight component
//! `m_v g sin(theta_E)`, at the release time `t_h` (linear on the segment where it crosses);
//! from then on Eq. 2.1 as above, from rest at `zeta_R`. Only the axial motion changes: the
//! transverse model sees the same `P(t)`. With the paper's ramp it is the curve
//! `(0, 0), (t_b, P_max)` held at `P_max`, `t_h = t_b m_v g sin(theta_E) / P_max`.
//!
//! **Burnout on the rail**: a curve whose last point comes before `t_R` leaves the vehicle to
//! coast (`P = 0`, decelerating at `g sin(theta_E)`); if it still reaches the release points it
//! coasts off and [`Kinematics::burnout`] says so; if it stops first, `t_F` or `t_R` is NaN and
//! [`crate::Params::validate`] refuses the launch (field `thrust_curve`, the burnout time in
//! the rule).

use crate::params::{Params, TimeConvention};

/// Axial kinematics of one launch: thrust, `zeta(t)` and its derivatives, switch times.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematics {
    law: Law,
    t_f: f64,
    t_r: f64,
    /// Instants where `P(t)` has a kink or a jump (the integrator stops there), increasing.
    kinks: Vec<f64>,
    /// End of the thrust curve, when it comes before `t_R`.
    burnout: Option<f64>,
    /// When the rail stop lets go (0 without one).
    release: f64,
}

#[derive(Clone, Debug, PartialEq)]
enum Law {
    Ramp(Ramp),
    Pieces(Pieces),
}

/// The paper's ramp in closed form (Eqs. 2.1-2.5).
#[derive(Clone, Debug, PartialEq)]
struct Ramp {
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
}

/// A piecewise-linear thrust and the piecewise-cubic `zeta(t)` it gives.
#[derive(Clone, Debug, PartialEq)]
struct Pieces {
    /// `(t_i, P_i)`, scaled; `P(t)` linear between them.
    points: Vec<(f64, f64)>,
    /// The thrust after the last point: 0 for a curve (burnout), `P_max` for the ramp.
    tail: f64,
    /// The cubic pieces of `zeta`, in time order; the last one lasts forever.
    pieces: Vec<Piece>,
}

/// `zeta(t0 + tau) = z0 + v0 tau + c0 tau^2 / 2 + c1 tau^3 / 6` for `0 <= tau <= len`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    t0: f64,
    len: f64,
    z0: f64,
    v0: f64,
    c0: f64,
    c1: f64,
}

impl Piece {
    fn z(&self, tau: f64) -> f64 {
        self.z0 + tau * (self.v0 + tau * (0.5 * self.c0 + tau * self.c1 / 6.0))
    }

    fn v(&self, tau: f64) -> f64 {
        self.v0 + tau * (self.c0 + 0.5 * tau * self.c1)
    }

    fn a(&self, tau: f64) -> f64 {
        self.c0 + tau * self.c1
    }

    /// The roots of `zeta'` strictly inside `(0, end)`, increasing.
    fn turning_points(&self, end: f64) -> Vec<f64> {
        let (a, b, c) = (0.5 * self.c1, self.c0, self.v0);
        let mut r = Vec::with_capacity(2);
        if a == 0.0 {
            if b != 0.0 {
                r.push(-c / b);
            }
        } else {
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                // Stable quadratic roots.
                let q = -0.5 * (b + b.signum() * disc.sqrt());
                if q != 0.0 {
                    r.push(q / a);
                    r.push(c / q);
                } else {
                    r.push(0.0);
                }
            }
        }
        r.retain(|&x| x > 0.0 && x < end);
        r.sort_by(f64::total_cmp);
        r
    }

    /// The first `tau` in the piece where `zeta` reaches `target` (from below), if any.
    fn first_reach(&self, target: f64) -> Option<f64> {
        let f = |tau: f64| self.z(tau) - target;
        if f(0.0) >= 0.0 {
            return Some(0.0);
        }
        let end = if self.len.is_finite() {
            self.len
        } else if self.c0 < 0.0 {
            // Decelerating forever (c1 = 0 on the last piece): up to the turning point.
            (-self.v0 / self.c0).max(0.0)
        } else if self.c0 == 0.0 && self.v0 <= 0.0 {
            return None;
        } else {
            let mut l = 1.0_f64;
            while f(l) < 0.0 {
                l *= 2.0;
                if !l.is_finite() {
                    return None;
                }
            }
            l
        };
        let mut nodes = vec![0.0];
        nodes.extend(self.turning_points(end));
        nodes.push(end);
        for w in nodes.windows(2) {
            let (mut lo, mut hi) = (w[0], w[1]);
            if f(lo) < 0.0 && f(hi) >= 0.0 {
                // Monotone increasing between turning points: bisect to adjacent doubles.
                loop {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if f(mid) < 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                return Some(hi);
            }
        }
        None
    }
}

impl Pieces {
    /// Build the pieces of `zeta` for thrust `points` (scaled, from `t = 0`), `tail` after the
    /// last one, starting at rest at `zeta_r`; `hold`: the rail stop. Returns the pieces and the
    /// release time (0 without a stop; infinite if the thrust never exceeds the weight).
    fn new(
        points: Vec<(f64, f64)>,
        tail: f64,
        m_v: f64,
        g_sin: f64,
        zeta_r: f64,
        hold: bool,
    ) -> (Self, f64) {
        let weight = m_v * g_sin;
        // Segments (t0, t1, P(t0), slope), the last one infinite at the tail thrust.
        let mut segs: Vec<(f64, f64, f64, f64)> = points
            .windows(2)
            .map(|w| {
                (
                    w[0].0,
                    w[1].0,
                    w[0].1,
                    (w[1].1 - w[0].1) / (w[1].0 - w[0].0),
                )
            })
            .collect();
        let t_last = points.last().map_or(0.0, |p| p.0);
        segs.push((t_last, f64::INFINITY, tail, 0.0));
        let release = if hold {
            segs.iter()
                .find_map(|&(t0, t1, p0, s)| {
                    if p0 > weight {
                        Some(t0)
                    } else if s > 0.0 && p0 + s * (t1 - t0) > weight {
                        Some((t0 + (weight - p0) / s).max(t0))
                    } else {
                        None
                    }
                })
                .unwrap_or(f64::INFINITY)
        } else {
            0.0
        };
        let mut pieces = Vec::with_capacity(segs.len() + 2);
        let (mut z, mut v) = (zeta_r, 0.0);
        let mut push = |t0: f64, t1: f64, c0: f64, c1: f64, pieces: &mut Vec<Piece>| {
            let piece = Piece {
                t0,
                len: t1 - t0,
                z0: z,
                v0: v,
                c0,
                c1,
            };
            if piece.len.is_finite() {
                z = piece.z(piece.len);
                v = piece.v(piece.len);
            }
            pieces.push(piece);
        };
        for &(t0, t1, p0, s) in &segs {
            if t1 <= release {
                push(t0, t1, 0.0, 0.0, &mut pieces);
            } else if t0 < release {
                push(t0, release, 0.0, 0.0, &mut pieces);
                let p_h = p0 + s * (release - t0);
                push(release, t1, p_h / m_v - g_sin, s / m_v, &mut pieces);
            } else {
                push(t0, t1, p0 / m_v - g_sin, s / m_v, &mut pieces);
            }
        }
        pieces.retain(|p| p.len > 0.0);
        (
            Self {
                points,
                tail,
                pieces,
            },
            release,
        )
    }

    fn thrust(&self, t: f64) -> f64 {
        let pts = &self.points;
        if t <= pts[0].0 {
            return pts[0].1;
        }
        if t > pts[pts.len() - 1].0 {
            return self.tail;
        }
        let i = pts.partition_point(|p| p.0 < t);
        let (a, b) = (pts[i - 1], pts[i]);
        a.1 + (b.1 - a.1) * ((t - a.0) / (b.0 - a.0))
    }

    fn piece_at(&self, t: f64) -> &Piece {
        let i = self.pieces.partition_point(|p| p.t0 <= t);
        &self.pieces[i.saturating_sub(1)]
    }

    fn zeta(&self, t: f64) -> (f64, f64, f64) {
        let p = self.piece_at(t.max(0.0));
        let tau = (t - p.t0).max(0.0);
        (p.z(tau), p.v(tau), p.a(tau))
    }

    fn time_at(&self, target: f64) -> f64 {
        self.pieces
            .iter()
            .find_map(|p| p.first_reach(target).map(|tau| p.t0 + tau))
            .unwrap_or(f64::NAN)
    }

    /// Smallest `zeta` over `[0, t_end]`.
    fn min_zeta(&self, t_end: f64) -> f64 {
        if !t_end.is_finite() {
            return f64::NAN;
        }
        let mut m = f64::INFINITY;
        for p in self.pieces.iter().take_while(|p| p.t0 <= t_end) {
            let end = p.len.min(t_end - p.t0);
            m = m.min(p.z(0.0)).min(p.z(end));
            for tau in p.turning_points(end) {
                m = m.min(p.z(tau));
            }
        }
        m
    }
}

impl Ramp {
    fn ramp_zeta(&self, t: f64) -> f64 {
        (self.p_max / (6.0 * self.t_b) * t.powi(3)) / self.m_v - 0.5 * self.g_sin * t * t
            + self.zeta_r
    }

    fn ramp_zeta_dot(&self, t: f64) -> f64 {
        self.p_max / (2.0 * self.t_b) * t * t / self.m_v - self.g_sin * t
    }

    fn thrust(&self, t: f64) -> f64 {
        if t <= 0.0 {
            0.0
        } else if t < self.t_b {
            self.p_max * t / self.t_b
        } else {
            self.p_max
        }
    }

    fn zeta(&self, t: f64) -> (f64, f64, f64) {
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

    fn min_zeta(&self) -> f64 {
        let t_star = 2.0 * self.t_b * self.m_v * self.g_sin / self.p_max;
        if t_star <= self.t_b {
            self.ramp_zeta(t_star)
        } else {
            // Still sliding back at t_b (P_max < 2 m_v g sin(theta_E)): the minimum is on the
            // plateau, zeta' = zeta'(t_b) + a (t - t_b) = 0.
            self.zeta_b - 0.5 * self.zeta_dot_b * self.zeta_dot_b / self.accel
        }
    }
}

impl Kinematics {
    /// Build from parameters that passed the thrust rules of [`Params::validate`] (a thrust
    /// above `m_v g sin(theta_E)`, a well-formed curve). Without a curve or a rail stop this is
    /// the paper's closed form, as printed.
    pub fn new(p: &Params) -> Self {
        let m_v = p.m_v();
        let g_sin = p.g * p.theta_e.sin();
        let zeta_r = p.zeta_r;
        let scale = p.thrust_scale;
        let p_max = p.p_max * scale;
        let (law, kinks, release, curve_end) = match (&p.thrust_curve, p.rail_stop) {
            (None, false) => {
                let mut r = Ramp {
                    m_v,
                    p_max,
                    t_b: p.t_b,
                    g_sin,
                    zeta_r,
                    zeta_b: 0.0,
                    zeta_dot_b: 0.0,
                    accel: p_max / m_v - g_sin,
                };
                r.zeta_b = r.ramp_zeta(p.t_b);
                r.zeta_dot_b = r.ramp_zeta_dot(p.t_b);
                (Law::Ramp(r), vec![p.t_b], 0.0, None)
            }
            (curve, hold) => {
                let (points, tail, end) = match curve {
                    Some(c) => {
                        let pts: Vec<(f64, f64)> =
                            c.points.iter().map(|&[t, f]| (t, f * scale)).collect();
                        let end = pts.last().map(|q| q.0);
                        (pts, 0.0, end)
                    }
                    None => (vec![(0.0, 0.0), (p.t_b, p_max)], p_max, None),
                };
                let (pieces, release) = Pieces::new(points, tail, m_v, g_sin, zeta_r, hold);
                let kinks = pieces
                    .pieces
                    .iter()
                    .map(|q| q.t0)
                    .filter(|&t| t > 0.0)
                    .collect();
                (Law::Pieces(pieces), kinks, release, end)
            }
        };
        let mut k = Self {
            law,
            t_f: 0.0,
            t_r: 0.0,
            kinks,
            burnout: None,
            release,
        };
        let zeta_f = p.zeta_f();
        let (target_f, target_r) = match p.times {
            // Eqs. 2.4, 2.5 as printed: zeta_F - zeta(t_b) with zeta(t_b) including zeta_R.
            TimeConvention::Paper => (zeta_f, zeta_f + p.d),
            // Front shoe at the guideway end (zeta + d = L_g), then the rear shoe (zeta = L_g).
            TimeConvention::Geometric => (zeta_r + zeta_f, zeta_r + zeta_f + p.d),
        };
        k.t_f = k.time_at(target_f);
        k.t_r = k.time_at(target_r);
        // Before t_R, or the vehicle never leaves (t_R NaN).
        k.burnout = curve_end.filter(|&e| e < k.t_r || k.t_r.is_nan());
        k
    }

    /// Thrust `P(t)`, N (times [`Params::thrust_scale`]).
    pub fn thrust(&self, t: f64) -> f64 {
        match &self.law {
            Law::Ramp(r) => r.thrust(t),
            Law::Pieces(p) => p.thrust(t),
        }
    }

    /// `(zeta, zeta', zeta'')` at time `t >= 0` (m, m/s, m/s^2).
    pub fn zeta(&self, t: f64) -> (f64, f64, f64) {
        match &self.law {
            Law::Ramp(r) => r.zeta(t),
            Law::Pieces(p) => p.zeta(t),
        }
    }

    /// Time when `zeta` first reaches `target` (moving forward); NaN if it never does.
    fn time_at(&self, target: f64) -> f64 {
        match &self.law {
            Law::Ramp(r) => r.time_at(target),
            Law::Pieces(p) => p.time_at(target),
        }
    }

    /// Smallest `zeta` of the launch (up to `t_R`), m: the vehicle slides back while
    /// `P(t) < m_v g sin(theta_E)` (unless the rail stop holds it); the minimum is where
    /// `zeta' = 0`. NaN when `t_R` does not exist.
    pub fn min_zeta(&self) -> f64 {
        match &self.law {
            Law::Ramp(r) => r.min_zeta(),
            Law::Pieces(p) => p.min_zeta(self.t_r),
        }
    }

    /// `t_F`: the front shoe leaves the guideway (end of the two-shoe phase), s. NaN if the
    /// vehicle never gets there (a motor that burns out and leaves it on the rail).
    pub fn t_f(&self) -> f64 {
        self.t_f
    }

    /// `t_R`: the rear shoe leaves the guideway (take-off), s. NaN as [`Kinematics::t_f`].
    pub fn t_r(&self) -> f64 {
        self.t_r
    }

    /// The instants where the right-hand side has a kink or a jump in `t` (the thrust's
    /// breakpoints, the rail stop's release), increasing: the integrator stops at each. The
    /// ramp has one, `t_b`.
    pub fn kinks(&self) -> &[f64] {
        &self.kinks
    }

    /// The end of the thrust curve (the motor's burnout) when it comes before `t_R` -- the
    /// vehicle coasts off the rail with `P = 0` -- else `None` (always `None` for the ramp).
    pub fn burnout(&self) -> Option<f64> {
        self.burnout
    }

    /// When the rail stop lets the vehicle go: the first instant the thrust reaches
    /// `m_v g sin(theta_E)`; 0 without a rail stop.
    pub fn release(&self) -> f64 {
        self.release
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

    use crate::params::ThrustCurve;

    /// A curve through the ramp's points, held at `P_max` to 5 s (beyond `t_R`), is the ramp.
    /// The two are computed by different code (the closed form of Eqs. 2.1-2.5 and the
    /// piecewise cubic with bisection), so 1e-12 s / 1e-12 m is a test of both.
    #[test]
    fn ramp_curve_is_the_ramp() {
        for times in [TimeConvention::Paper, TimeConvention::Geometric] {
            let ramp = Params {
                times,
                ..Params::default()
            };
            let curve = Params {
                thrust_curve: Some(ThrustCurve::ramp(ramp.t_b, ramp.p_max, 5.0).into()),
                ..ramp.clone()
            };
            curve.validate().unwrap();
            let (a, b) = (Kinematics::new(&ramp), Kinematics::new(&curve));
            close(b.t_f(), a.t_f(), 1e-12, "t_F");
            close(b.t_r(), a.t_r(), 1e-12, "t_R");
            close(b.min_zeta(), a.min_zeta(), 1e-12, "min zeta");
            assert_eq!(b.kinks(), &[0.1, 5.0]);
            assert_eq!(b.burnout(), None);
            for &t in &[0.0, 0.01, 0.0215, 0.05, 0.1, 0.3, 0.6, 0.69] {
                let (za, zb) = (a.zeta(t), b.zeta(t));
                close(zb.0, za.0, 1e-12, "zeta");
                close(zb.1, za.1, 1e-12, "zeta'");
                close(zb.2, za.2, 1e-12, "zeta''");
                close(b.thrust(t), a.thrust(t), 1e-9, "P");
            }
        }
    }

    /// The non-trivial curve of the tests: a slow start (the vehicle slides back 3.2 mm), a
    /// dip, a second peak, and burnout at 0.5 s, before t_F (it coasts off).
    fn test_curve() -> Vec<[f64; 2]> {
        vec![
            [0.0, 0.0],
            [0.03, 5000.0],
            [0.08, 45000.0],
            [0.2, 90000.0],
            [0.3, 40000.0],
            [0.42, 110000.0],
            [0.5, 0.0],
        ]
    }

    /// An independent integration of Eq. 2.15a, `zeta'' = P(t)/m_v - g sin(theta_E)` (zeta''
    /// = 0 while a rail stop holds), by classical RK4 with step 1e-5 s and its own linear
    /// interpolation of the points; the crossing of a target is refined by bisection on the
    /// length of one RK4 sub-step from the step before it. RK4 is exact for a thrust linear
    /// in the step (y'' = f(t) with f linear: both updates are Simpson's rule); the steps that
    /// straddle a point err by O(h^3 jump of P'/m) ~ 1e-13 m, so the times are good to ~1e-13 s
    /// (measured: 1e-14 to 7e-13 s). With the rail stop the reference lets go at the first
    /// step after the thrust exceeds the weight, up to h late, which costs up to
    /// `P'/m h^2 / 2` = 2.5e-8 m/s of speed, ~2e-10 s at t_R (measured: 1.1e-10 to 1.7e-10 s).
    fn rk4_times(p: &Params, pts: &[[f64; 2]], targets: [f64; 2]) -> [f64; 2] {
        let (m, gs) = (p.m_v(), p.g * p.theta_e.sin());
        let thrust = |t: f64| -> f64 {
            if t > pts[pts.len() - 1][0] {
                return 0.0;
            }
            for w in pts.windows(2) {
                if t <= w[1][0] {
                    return w[0][1] + (w[1][1] - w[0][1]) * (t - w[0][0]) / (w[1][0] - w[0][0]);
                }
            }
            unreachable!()
        };
        let held = std::cell::Cell::new(p.rail_stop);
        let acc = |t: f64| {
            let f = thrust(t) / m - gs;
            if held.get() {
                0.0
            } else {
                f
            }
        };
        let step = |t: f64, z: f64, v: f64, h: f64| {
            let (a1, a2, a3) = (acc(t), acc(t + 0.5 * h), acc(t + h));
            (
                z + h * v + h * h / 6.0 * (a1 + 2.0 * a2),
                v + h / 6.0 * (a1 + 4.0 * a2 + a3),
            )
        };
        let h = 1e-5;
        let (mut t, mut z, mut v) = (0.0_f64, p.zeta_r, 0.0_f64);
        let mut out = [f64::NAN; 2];
        let mut k = 0;
        let mut i = 0u64;
        while k < 2 && t < 10.0 {
            if held.get() && thrust(t) > m * gs {
                held.set(false);
            }
            let (z1, v1) = step(t, z, v, h);
            if z1 >= targets[k] {
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if step(t, z, v, mid).0 < targets[k] {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                out[k] = t + hi;
                k += 1;
                continue;
            }
            (z, v) = (z1, v1);
            i += 1;
            t = i as f64 * h;
        }
        out
    }

    /// t_F, t_R of the non-trivial curve against the RK4 integration, to 1e-9 s (the acceptance
    /// tolerance), in both conventions, free and with the rail stop.
    #[test]
    fn curve_times_match_an_independent_integration() {
        for times in [TimeConvention::Paper, TimeConvention::Geometric] {
            for rail_stop in [false, true] {
                let p = Params {
                    times,
                    rail_stop,
                    thrust_curve: Some(
                        ThrustCurve {
                            points: test_curve(),
                        }
                        .into(),
                    ),
                    ..Params::default()
                };
                p.validate().unwrap();
                let k = Kinematics::new(&p);
                let (tf, tr) = match times {
                    TimeConvention::Paper => (p.zeta_f(), p.zeta_f() + p.d),
                    TimeConvention::Geometric => (p.l_g - p.d, p.l_g),
                };
                let [rf, rr] = rk4_times(&p, &test_curve(), [tf, tr]);
                println!(
                    "{times:?} stop {rail_stop}: t_F {} vs {rf}, t_R {} vs {rr}",
                    k.t_f(),
                    k.t_r()
                );
                close(k.t_f(), rf, 1e-9, "t_F");
                close(k.t_r(), rr, 1e-9, "t_R");
                close(k.zeta(k.t_f()).0, tf, 1e-12, "zeta(t_F)");
                close(k.zeta(k.t_r()).0, tr, 1e-12, "zeta(t_R)");
                // Burnout at the last point (0.5 s), before t_F: the vehicle coasts off.
                assert_eq!(k.burnout(), Some(0.5));
                assert!(k.t_f() > 0.5);
                assert_eq!(k.zeta(0.7).2, -p.g * p.theta_e.sin());
            }
        }
    }

    /// The curve's pieces join with continuous zeta, zeta' (C^1), zeta'' follows P (Eq.
    /// 2.15a) and the slide-back minimum is where zeta' = 0; the rail stop holds the vehicle
    /// at zeta_R until P = m g sin(theta_E), found on the segment where P crosses it.
    #[test]
    fn curve_pieces_are_continuous_and_the_stop_holds() {
        let mut p = Params {
            thrust_curve: Some(
                ThrustCurve {
                    points: test_curve(),
                }
                .into(),
            ),
            ..Params::default()
        };
        let k = Kinematics::new(&p);
        let w = p.m_v() * p.g * p.theta_e.sin();
        for &t in &test_curve().iter().map(|q| q[0]).collect::<Vec<_>>()[1..] {
            // Across 2 ns: zeta and zeta' move by zeta' dt and zeta'' dt (the rest is O(dt^2)).
            let (a, b) = (k.zeta(t - 1e-9), k.zeta(t + 1e-9));
            close(a.0 + 2e-9 * a.1, b.0, 1e-12, "zeta continuous");
            close(a.1 + 2e-9 * a.2, b.1, 1e-9, "zeta' continuous");
            close(
                p.m_v() * k.zeta(t - 1e-9).2,
                k.thrust(t - 1e-9) - w,
                1e-6,
                "Eq. 2.15a",
            );
        }
        assert!(
            k.min_zeta() < p.zeta_r - 1e-3,
            "slides back: {}",
            k.min_zeta()
        );
        // P crosses w on the second segment: 5000 + 40000 (t - 0.03) / 0.05 = w.
        let t_h = 0.03 + (w - 5000.0) / 40000.0 * 0.05;
        p.rail_stop = true;
        let k = Kinematics::new(&p);
        close(k.release(), t_h, 1e-15, "release");
        assert_eq!(k.zeta(0.5 * t_h), (p.zeta_r, 0.0, 0.0));
        assert_eq!(k.min_zeta(), p.zeta_r);
        assert!(k.kinks().contains(&k.release()));
        // The ramp with a stop: released at P(t_h) = w, t_h = t_b w / P_max.
        let ramp = Kinematics::new(&Params {
            rail_stop: true,
            ..Params::default()
        });
        close(ramp.release(), 0.1 * w / 7.0e4, 1e-15, "ramp release");
        assert_eq!(ramp.min_zeta(), 0.1);
        assert!(ramp.t_r() < Kinematics::new(&Params::default()).t_r());
    }
}
