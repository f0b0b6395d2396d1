//! Equations of motion of the vehicle-guideway system (Secs. 2.2-2.4) in first-order form.
//!
//! # Coordinates
//! Generalised coordinates `q = [Y^v_1..N_v, Y^g_1..N_g, y_r, theta_r]`: vehicle and guideway
//! modal amplitudes (m), transverse CG displacement of the rigid vehicle (m) and its rigid
//! pitch (rad). The state is `z = [q, q']`. The axial motion `zeta(t)` is prescribed
//! ([`crate::Kinematics`]).
//!
//! # Equations (derived again from the Lagrangian 2.13, 2.20)
//! Every equation has the form `M_i q_i'' = F_i(t, q, q') + sum_k lambda_k dG_k/dq_i` with
//! - vehicle modes, `M = rho_v A_v Ha_i`, `F` from 2.17a (printed Galerkin form) or the
//!   Lagrangian form (see [`VehicleForm`]);
//! - guideway modes, `M = m_g / 2`, `F = -(m_g/2)(2 xi_g w_gi Y' + w_gi^2 Y)` (2.17b);
//! - `y_r`: `M = m_v`, `F = -m_v g cos(theta_E)` (2.15b);
//! - `theta_r`: `M = J`, `F = m_v g r_1 d sin(theta_E) sin(theta_r)` (printed 2.15c) or
//!   `P(t) r_1 d sin(theta_r)` (full pivot term, [`PivotTerm`]).
//!
//! The contact constraints 2.15f,g, `G_k = sum phi_j(x_k) Y^v_j - sum psi_j(s_k) Y^g_j + y_r +
//! l_k sin(theta_r) = 0` with `(x_1, s_1, l_1) = (d_R, zeta, -r_1 d)` (rear) and
//! `(x_2, s_2, l_2) = (d_F, zeta + d, r_2 d)` (front), give the generalised forces: the
//! gradients `dG_k/dq = [phi(x_k), -psi(s_k), 1, l_k cos(theta_r)]` reproduce the multiplier
//! terms of 2.15b-e exactly (e.g. `(r_1 lambda_1 - r_2 lambda_2) d cos(theta_r)` in 2.15c).
//!
//! Index reduction: the accelerations are affine in the multipliers,
//! `q'' = a_0 + sum_k lambda_k M^-1 dG_k/dq`; `G_k'' = dG_k/dq . q'' + c_k` with the
//! velocity/time terms
//! `c_k = -sum [2 s' psi_j'(s_k) Y^g_j' + (s'' psi_j'(s_k) + s'^2 psi_j''(s_k)) Y^g_j]
//!        - l_k sin(theta_r) theta_r'^2`
//! (the shoe points move along the guideway: `s' = zeta'`, `s'' = zeta''`). Setting
//! `G'' + 2 alpha G' + alpha^2 G = 0` (Baumgarte, `alpha = 0` by default) gives the 2x2
//! (two-shoe, Eq. 2.18) or 1x1 (tip-off, Eq. 2.22) symmetric positive-definite system
//! `W lambda = r`, `W_kl = dG_k/dq . M^-1 dG_l/dq`, solved at every right-hand-side evaluation.

use crate::kinematics::Kinematics;
use crate::modes::{FreeFreeModes, ModeValue, SimplySupportedModes};
use crate::output::{Phase, Sample};
use crate::params::{Params, PivotTerm, VehicleForm};

/// Per-mode constants of the vehicle.
#[derive(Clone, Debug)]
struct VehicleMode {
    /// `1 / (rho_v A_v Ha)`.
    inv_mass: f64,
    omega: f64,
    ha: f64,
    hb: f64,
    hc: f64,
    hd: f64,
    c: f64,
    /// phi and derivatives at the rear shoe, front shoe and CG.
    at_r: ModeValue,
    at_f: ModeValue,
    at_g: ModeValue,
}

/// The assembled model of one launch: all constants, ready to evaluate the right-hand side.
#[derive(Clone, Debug)]
pub(crate) struct System {
    pub(crate) kin: Kinematics,
    nv: usize,
    ng: usize,
    veh: Vec<VehicleMode>,
    guide: SimplySupportedModes,
    /// Guideway circular frequencies `w_gj`, rad/s.
    omega_g: Vec<f64>,
    /// `2 / m_g`.
    inv_mass_g: f64,
    xi_v: f64,
    xi_g: f64,
    m_v: f64,
    j: f64,
    rho_a_v: f64,
    l_v: f64,
    d: f64,
    r1_d: f64,
    r2_d: f64,
    g_cos: f64,
    g_sin: f64,
    form: VehicleForm,
    pivot: PivotTerm,
    baumgarte: f64,
}

/// One active contact, evaluated at a state.
#[derive(Clone, Copy, Debug, Default)]
struct Contact {
    /// `dG/dq . a_0 + c_k` (everything in `G''` that does not multiply a lambda).
    free: f64,
    /// `G`, `G'`.
    g: f64,
    g_dot: f64,
}

/// Scratch space for one right-hand-side evaluation (no allocation on the hot path).
#[derive(Clone, Debug)]
pub(crate) struct Scratch {
    psi: [Vec<ModeValue>; 2],
    acc: Vec<f64>,
}

impl System {
    /// Assemble from validated parameters.
    pub(crate) fn new(p: &Params) -> Self {
        let nv = p.vehicle_modes();
        let ng = p.guideway_modes();
        let l_v = p.l_v;
        let d_r = p.d_r();
        let d_f = d_r + p.d;
        let d_g = d_r + p.r1_d;
        let modes = FreeFreeModes::new(l_v, nv, p.roots);
        let wv = (p.e_v_i_v / p.rho_v_a_v).sqrt();
        let veh = (0..nv)
            .map(|j| {
                let b = modes.beta(j);
                let h = modes.integrals(j);
                VehicleMode {
                    inv_mass: 1.0 / (p.rho_v_a_v * h.ha),
                    omega: b * b * wv,
                    ha: h.ha,
                    hb: h.hb,
                    hc: h.hc,
                    hd: h.hd,
                    c: h.c,
                    at_r: modes.eval(j, d_r),
                    at_f: modes.eval(j, d_f),
                    at_g: modes.eval(j, d_g),
                }
            })
            .collect();
        let guide = SimplySupportedModes::new(p.l_g, ng);
        let wg = (p.e_g_i_g / p.rho_g_a_g).sqrt();
        let omega_g = (0..ng)
            .map(|j| {
                let b = guide.beta(j);
                b * b * wg
            })
            .collect();
        Self {
            kin: Kinematics::new(p),
            nv,
            ng,
            veh,
            guide,
            omega_g,
            inv_mass_g: 2.0 / p.m_g(),
            xi_v: p.xi_v,
            xi_g: p.xi_g,
            m_v: p.m_v(),
            j: p.j(),
            rho_a_v: p.rho_v_a_v,
            l_v,
            d: p.d,
            r1_d: p.r1_d,
            r2_d: p.d - p.r1_d,
            g_cos: p.g * p.theta_e.cos(),
            g_sin: p.g * p.theta_e.sin(),
            form: p.vehicle_form,
            pivot: p.pivot,
            baumgarte: p.solver.baumgarte,
        }
    }

    /// Number of generalised coordinates.
    pub(crate) fn nq(&self) -> usize {
        self.nv + self.ng + 2
    }

    /// Length of the first-order state.
    pub(crate) fn nstates(&self) -> usize {
        2 * self.nq()
    }

    pub(crate) fn scratch(&self) -> Scratch {
        Scratch {
            psi: [
                vec![ModeValue::default(); self.ng],
                vec![ModeValue::default(); self.ng],
            ],
            acc: vec![0.0; self.nq()],
        }
    }

    fn iy(&self) -> usize {
        self.nv + self.ng
    }

    fn ith(&self) -> usize {
        self.nv + self.ng + 1
    }

    /// Guideway contact point and rigid lever of contact `k` (0 rear, 1 front).
    fn contact_geometry(&self, k: usize, zeta: f64) -> (f64, f64) {
        match k {
            0 => (zeta, -self.r1_d),
            _ => (zeta + self.d, self.r2_d),
        }
    }

    fn phi_at(&self, k: usize, j: usize) -> ModeValue {
        match k {
            0 => self.veh[j].at_r,
            _ => self.veh[j].at_f,
        }
    }

    /// Free accelerations `a_0` (all lambdas zero) into `acc`.
    fn free_accelerations(&self, t: f64, z: &[f64], acc: &mut [f64]) {
        let nq = self.nq();
        let (q, v) = z.split_at(nq);
        let (zeta_dot, zeta_ddot) = {
            let (_, zd, zdd) = self.kin.zeta(t);
            (zd, zdd)
        };
        let thrust = self.kin.thrust(t);
        for (j, m) in self.veh.iter().enumerate() {
            let (damp, stiff, load) = match self.form {
                VehicleForm::Galerkin => (
                    2.0 * zeta_dot * m.hb / m.ha + 2.0 * self.xi_v * m.omega,
                    m.omega * m.omega
                        + ((self.l_v * zeta_ddot + zeta_dot * zeta_dot) * m.hc + zeta_ddot * m.hb)
                            / m.ha,
                    self.g_cos * m.hd / m.ha,
                ),
                VehicleForm::Lagrangian => (
                    2.0 * self.xi_v * m.omega,
                    m.omega * m.omega
                        + (zeta_ddot * m.hb - (zeta_dot * zeta_dot + thrust / self.rho_a_v) * m.c)
                            / m.ha,
                    self.g_cos * m.hd / m.ha,
                ),
            };
            acc[j] = -(damp * v[j] + stiff * q[j] + load);
        }
        for j in 0..self.ng {
            let i = self.nv + j;
            let w = self.omega_g[j];
            acc[i] = -(2.0 * self.xi_g * w * v[i] + w * w * q[i]);
        }
        acc[self.iy()] = -self.g_cos;
        let th = q[self.ith()];
        let moment = match self.pivot {
            PivotTerm::Printed => self.m_v * self.g_sin * self.r1_d * th.sin(),
            PivotTerm::Full => thrust * self.r1_d * th.sin(),
        };
        acc[self.ith()] = moment / self.j;
    }

    /// Evaluate contact `k` at the state: its free part of `G''`, `G`, `G'`. `psi` receives the
    /// guideway modes at the contact point.
    fn contact(&self, k: usize, t: f64, z: &[f64], acc: &[f64], psi: &mut [ModeValue]) -> Contact {
        let nq = self.nq();
        let (q, v) = z.split_at(nq);
        let (zeta, zd, zdd) = self.kin.zeta(t);
        let (s, lever) = self.contact_geometry(k, zeta);
        self.guide.eval_all(s, psi);
        let th = q[self.ith()];
        let (sin, cos) = th.sin_cos();
        let mut free = 0.0;
        let mut g = 0.0;
        let mut g_dot = 0.0;
        for j in 0..self.nv {
            let phi = self.phi_at(k, j).f;
            free += phi * acc[j];
            g += phi * q[j];
            g_dot += phi * v[j];
        }
        for (j, ps) in psi.iter().enumerate() {
            let i = self.nv + j;
            free -=
                ps.f * acc[i] + 2.0 * zd * ps.d1 * v[i] + (zdd * ps.d1 + zd * zd * ps.d2) * q[i];
            g -= ps.f * q[i];
            g_dot -= ps.f * v[i] + zd * ps.d1 * q[i];
        }
        let iy = self.iy();
        let it = self.ith();
        free += acc[iy] + lever * (cos * acc[it] - sin * v[it] * v[it]);
        g += q[iy] + lever * sin;
        g_dot += v[iy] + lever * cos * v[it];
        Contact { free, g, g_dot }
    }

    /// `dG_k/dq . M^-1 dG_l/dq`.
    fn coupling(&self, k: usize, l: usize, psi: &[Vec<ModeValue>; 2], cos: f64) -> f64 {
        let mut w = 0.0;
        for (j, m) in self.veh.iter().enumerate() {
            w += self.phi_at(k, j).f * self.phi_at(l, j).f * m.inv_mass;
        }
        for (pk, pl) in psi[k].iter().zip(&psi[l]) {
            w += pk.f * pl.f * self.inv_mass_g;
        }
        let (_, lk) = self.contact_geometry(k, 0.0);
        let (_, ll) = self.contact_geometry(l, 0.0);
        w + 1.0 / self.m_v + lk * ll * cos * cos / self.j
    }

    /// Contact multipliers and accelerations at a state. Returns `(lambda, [G_1, G_2])`;
    /// `scratch.acc` holds `q''` afterwards.
    pub(crate) fn solve_contacts(
        &self,
        t: f64,
        z: &[f64],
        phase: Phase,
        scratch: &mut Scratch,
    ) -> Option<([f64; 2], [f64; 2])> {
        let Scratch { psi, acc } = scratch;
        self.free_accelerations(t, z, acc);
        let n = phase.contacts();
        let mut c = [Contact::default(); 2];
        for (k, ck) in c.iter_mut().enumerate().take(n) {
            *ck = self.contact(k, t, z, acc, &mut psi[k]);
        }
        let a = self.baumgarte;
        let rhs: [f64; 2] =
            std::array::from_fn(|k| -(c[k].free + 2.0 * a * c[k].g_dot + a * a * c[k].g));
        let cos = z[self.ith()].cos();
        let lambda = if n == 2 {
            let w11 = self.coupling(0, 0, psi, cos);
            let w12 = self.coupling(0, 1, psi, cos);
            let w22 = self.coupling(1, 1, psi, cos);
            let det = w11 * w22 - w12 * w12;
            if det.is_nan() || det.abs() <= 1e-14 * w11 * w22 {
                return None;
            }
            [
                (w22 * rhs[0] - w12 * rhs[1]) / det,
                (w11 * rhs[1] - w12 * rhs[0]) / det,
            ]
        } else {
            let w11 = self.coupling(0, 0, psi, cos);
            [rhs[0] / w11, 0.0]
        };
        // q'' = a_0 + sum_k lambda_k M^-1 dG_k/dq.
        for k in 0..n {
            let lam = lambda[k];
            for (j, m) in self.veh.iter().enumerate() {
                acc[j] += lam * self.phi_at(k, j).f * m.inv_mass;
            }
            for j in 0..self.ng {
                acc[self.nv + j] -= lam * psi[k][j].f * self.inv_mass_g;
            }
            let (_, lever) = self.contact_geometry(k, 0.0);
            acc[self.iy()] += lam / self.m_v;
            acc[self.ith()] += lam * lever * cos / self.j;
        }
        Some((lambda, [c[0].g, c[1].g]))
    }

    /// Right-hand side `z' = f(t, z)` of the phase. Returns false if the contact matrix is
    /// singular (the output is then NaN, which the integrator rejects).
    pub(crate) fn rhs(
        &self,
        t: f64,
        z: &[f64],
        phase: Phase,
        scratch: &mut Scratch,
        dz: &mut [f64],
    ) -> bool {
        let nq = self.nq();
        let ok = self.solve_contacts(t, z, phase, scratch).is_some();
        dz[..nq].copy_from_slice(&z[nq..]);
        if ok {
            dz[nq..].copy_from_slice(&scratch.acc);
        } else {
            dz[nq..].fill(f64::NAN);
        }
        ok
    }

    /// Static equilibrium under the vehicle weight at `zeta = zeta_R`, at rest, with
    /// `zeta' = zeta'' = 0` and `P = 0` (Sec. 2.2, last paragraph). Returns the state `z_0`.
    ///
    /// For a given pitch `theta_r`, force and moment balance of the rigid vehicle (2.15b,c)
    /// give the shoe forces; the modal equations then give the static modal amplitudes and the
    /// two constraints fix `y_r` and `theta_r`. The pitch enters only through `sin`/`cos`
    /// (weakly), so a fixed-point iteration on it converges to round-off in a few steps.
    pub(crate) fn static_equilibrium(&self) -> Result<(Vec<f64>, [f64; 2]), (usize, f64)> {
        let nq = self.nq();
        let mut z = vec![0.0; 2 * nq];
        let zeta = self.kin.zeta(0.0).0;
        let s = [zeta, zeta + self.d];
        let mut psi = [
            vec![ModeValue::default(); self.ng],
            vec![ModeValue::default(); self.ng],
        ];
        for k in 0..2 {
            self.guide.eval_all(s[k], &mut psi[k]);
        }
        let (l1, l2) = (-self.r1_d, self.r2_d);
        let mut th = 0.0_f64;
        let mut lambda;
        let mut last = f64::INFINITY;
        for it in 0..100 {
            let (sin, cos) = th.sin_cos();
            // lambda_1 + lambda_2 = m g cos(theta_E);
            // (l_1 lambda_1 + l_2 lambda_2) cos(theta) + M_pivot = 0 with M_pivot the printed
            // term (P = 0 makes the full term vanish).
            let pivot = match self.pivot {
                PivotTerm::Printed => self.m_v * self.g_sin * self.r1_d * sin,
                PivotTerm::Full => 0.0,
            };
            let wsum = self.m_v * self.g_cos;
            // l1 L1 + l2 (W - L1) = -pivot / cos
            let lam1 = (-pivot / cos - l2 * wsum) / (l1 - l2);
            lambda = [lam1, wsum - lam1];
            // Static modal amplitudes.
            for (j, m) in self.veh.iter().enumerate() {
                let load = lambda[0] * m.at_r.f + lambda[1] * m.at_f.f;
                z[j] = (load * m.inv_mass - self.g_cos * m.hd / m.ha) / (m.omega * m.omega);
            }
            for j in 0..self.ng {
                let w = self.omega_g[j];
                let load = lambda[0] * psi[0][j].f + lambda[1] * psi[1][j].f;
                z[self.nv + j] = -load * self.inv_mass_g / (w * w);
            }
            // Elastic parts of the constraints: e_k = sum phi Y^v - sum psi Y^g.
            let e: [f64; 2] = std::array::from_fn(|k| {
                let vehicle: f64 = (0..self.nv).map(|j| self.phi_at(k, j).f * z[j]).sum();
                let guideway: f64 = psi[k]
                    .iter()
                    .zip(&z[self.nv..self.nv + self.ng])
                    .map(|(p, y)| p.f * y)
                    .sum();
                vehicle - guideway
            });
            // e_k + y + l_k sin(theta) = 0  =>  sin(theta) = (e_1 - e_2) / (l_2 - l_1).
            let new_th = ((e[0] - e[1]) / (l2 - l1)).clamp(-1.0, 1.0).asin();
            z[self.iy()] = -e[0] - l1 * new_th.sin();
            z[self.ith()] = new_th;
            last = (new_th - th).abs();
            th = new_th;
            if last <= 1e-15 * (1.0 + th.abs()) && it > 0 {
                return Ok((z, lambda));
            }
        }
        Err((100, last))
    }

    /// Everything the outputs need at one instant.
    pub(crate) fn sample(
        &self,
        t: f64,
        z: &[f64],
        phase: Phase,
        scratch: &mut Scratch,
    ) -> Option<Sample> {
        let (lambda, g) = self.solve_contacts(t, z, phase, scratch)?;
        let nq = self.nq();
        let (q, v) = z.split_at(nq);
        let (zeta, zd, _) = self.kin.zeta(t);
        let th_r = q[self.ith()];
        let th_r_dot = v[self.ith()];
        // Eq. 2.27, 2.28.
        let mut rel = 0.0;
        let mut rel_dot = 0.0;
        let mut rel_conv = 0.0;
        let mut w_cg = q[self.iy()];
        let mut w_cg_dot = v[self.iy()];
        for (j, m) in self.veh.iter().enumerate() {
            let dphi = m.at_f.f - m.at_r.f;
            let dphi1 = m.at_f.d1 - m.at_r.d1;
            rel += dphi * q[j];
            rel_dot += dphi * v[j];
            rel_conv += zd * dphi1 * q[j];
            w_cg += m.at_g.f * q[j];
            w_cg_dot += m.at_g.f * v[j] + zd * m.at_g.d1 * q[j];
        }
        let asin_arg = rel / self.d;
        let theta = th_r + asin_arg.asin();
        let cos_rel = (theta - th_r).cos();
        let theta_dot = th_r_dot + (rel_dot + rel_conv) / (self.d * cos_rel);
        let theta_dot_plain = th_r_dot + rel_dot / (self.d * cos_rel);
        let (theta_guideway, theta_guideway_dot) = match phase {
            Phase::TwoShoe => {
                // Chord of the guideway between the contact points (psi at both is in
                // scratch from solve_contacts).
                let mut dw = 0.0;
                let mut dw_dot = 0.0;
                for j in 0..self.ng {
                    let i = self.nv + j;
                    let (p0, p1) = (scratch.psi[0][j], scratch.psi[1][j]);
                    dw += (p1.f - p0.f) * q[i];
                    dw_dot += (p1.f - p0.f) * v[i] + zd * (p1.d1 - p0.d1) * q[i];
                }
                let arg = dw / self.d;
                (arg.asin(), dw_dot / (self.d * (1.0 - arg * arg).sqrt()))
            }
            Phase::TipOff => (f64::NAN, f64::NAN),
        };
        Some(Sample {
            t,
            phase,
            zeta,
            zeta_dot: zd,
            theta_r: th_r,
            theta_r_dot: th_r_dot,
            theta,
            theta_dot,
            theta_dot_plain,
            theta_guideway,
            theta_guideway_dot,
            w_cg,
            w_cg_dot,
            lambda_1: lambda[0],
            lambda_2: lambda[1],
            g_1: g[0],
            g_2: if phase == Phase::TwoShoe { g[1] } else { 0.0 },
        })
    }
}
