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
//! `G'' + 2 alpha G' + alpha^2 G = 0` (Baumgarte, `alpha` = `SolverOptions::baumgarte`,
//! default 200 1/s) gives the 2x2 (two-shoe, Eq. 2.18) or 1x1 (tip-off, Eq. 2.22) symmetric
//! positive-definite system
//! `W lambda = r`, `W_kl = dG_k/dq . M^-1 dG_l/dq`, solved at every right-hand-side evaluation.

use crate::aero::{AeroTerms, Plane};
use crate::kinematics::Kinematics;
use crate::linsolve::LowRank;
use crate::modes::{FreeFreeModes, ModeValue, SimplySupportedModes};
use crate::output::{Contacts, Phase, Sample};
use crate::params::{Params, PivotTerm, VehicleForm};
use crate::regime::{Check, Instant, Monitor, Violation};

/// Per-mode constants of the vehicle.
#[derive(Clone, Debug)]
struct VehicleMode {
    /// `1 / (rho_v A_v Ha)`.
    inv_mass: f64,
    omega: f64,
    ha: f64,
    hd: f64,
    /// Stiffness of the Lagrangian form, `E_v I_v int phi''^2 / (rho_v A_v Ha)` (1/s^2): from
    /// the strain energy of 2.6c; equals `omega^2` for exact roots, differs by up to 1.5 %
    /// (mode 1) for the paper's roots, whose modes are not exact eigenfunctions.
    k_lagrangian: f64,
    /// Per-mode constants of the coefficients ([`System::vehicle_coefficients`]):
    /// `2 xi_v omega`, `omega^2`, `Hb/Ha`, `Hc/Ha`, `C/Ha`, `g cos(theta_E) Hd/Ha`.
    damp0: f64,
    omega2: f64,
    hb_ha: f64,
    hc_ha: f64,
    c_ha: f64,
    load: f64,
    /// phi and derivatives at the rear shoe, front shoe and CG.
    at_r: ModeValue,
    at_f: ModeValue,
    at_g: ModeValue,
}

/// The per-mode constants of the vehicle of `p` with the gravity `g_cos` across the rail.
fn vehicle_modes(p: &Params, modes: &FreeFreeModes, g_cos: f64) -> Vec<VehicleMode> {
    let d_r = p.d_r();
    let d_f = d_r + p.d;
    let d_g = d_r + p.r1_d;
    let wv = (p.e_v_i_v / p.rho_v_a_v).sqrt();
    (0..p.vehicle_modes())
        .map(|j| {
            let b = modes.beta(j);
            let h = modes.integrals(j);
            let omega = b * b * wv;
            VehicleMode {
                inv_mass: 1.0 / (p.rho_v_a_v * h.ha),
                omega,
                damp0: 2.0 * p.xi_v * omega,
                omega2: omega * omega,
                hb_ha: h.hb / h.ha,
                hc_ha: h.hc / h.ha,
                c_ha: h.c / h.ha,
                load: g_cos * h.hd / h.ha,
                k_lagrangian: p.e_v_i_v * h.d / (p.rho_v_a_v * h.ha),
                ha: h.ha,
                hd: h.hd,
                at_r: modes.eval(j, d_r),
                at_f: modes.eval(j, d_f),
                at_g: modes.eval(j, d_g),
            }
        })
        .collect()
}

/// The aerodynamic terms of `p` in `plane` ([`AeroTerms`]), `None` without aerodynamics.
fn aero_terms(p: &Params, plane: Plane, modes: &FreeFreeModes) -> Option<AeroTerms> {
    let a = p.aero?;
    let wind = p.wind();
    let x_cp = p.l_v - a.cp_from_nose;
    let (phi, slope) = (0..p.vehicle_modes())
        .map(|j| {
            let m = modes.eval(j, x_cp);
            (m.f, m.d1)
        })
        .unzip();
    Some(AeroTerms {
        k: 0.5 * p.air_density * a.ref_area * a.c_n_alpha,
        w_x: wind.along,
        w_n: match plane {
            Plane::Pitch => wind.pitch,
            Plane::Yaw => wind.yaw,
        },
        lever: x_cp - (p.d_r() + p.r1_d),
        phi,
        slope,
    })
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
    /// `2 xi_g w_gj` and `w_gj^2`.
    damp_g: Vec<f64>,
    /// Vehicle modes at the rear and front shoes (`phi_j(d_R)`, `phi_j(d_F)`) and their
    /// `1 / (rho_v A_v Ha_j)`, contiguous for the hot loops.
    phi: [Vec<f64>; 2],
    inv_mass_v: Vec<f64>,
    /// `phi_j(d_F) - phi_j(d_R)` (the pitch, Eq. 2.27).
    phi_diff: Vec<f64>,
    stiff_g: Vec<f64>,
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
    /// The thrust line's offset from the CG, `e` (m): a pitching moment `P(t) e`.
    thrust_offset: f64,
    form: VehicleForm,
    pivot: PivotTerm,
    baumgarte: f64,
    /// Vehicle part of `W_kl`: `sum_j phi_j(x_k) phi_j(x_l) / (rho_v A_v Ha_j)` (constant).
    w_vehicle: [[f64; 2]; 2],
    /// The validity-regime checks ([`crate::regime`]).
    pub(crate) monitor: Monitor,
    /// The aerodynamic normal force in this system's plane ([`crate::aero`]), if any.
    aero: Option<AeroTerms>,
}

/// Why the static equilibrium was not found: the iterations and last correction, the first
/// iterate (the balance at `theta_r = 0`: lever-rule shoe loads, the static sag) and the
/// last, with the `sin(theta_r)` each asked for (beyond +-1: no equilibrium).
#[derive(Clone, Debug)]
pub(crate) struct EquilibriumFailure {
    pub(crate) iterations: usize,
    pub(crate) last_correction: f64,
    pub(crate) first: (Vec<f64>, f64),
    pub(crate) last: (Vec<f64>, f64),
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

/// The terms of the Jacobian at one state that all its parts share ([`System::jacobian`]).
#[derive(Clone, Copy, Debug)]
struct JacobianTerms {
    /// `zeta'`, `zeta''`.
    zd: f64,
    zdd: f64,
    /// `sin(theta_r)`, `cos(theta_r)`, `theta_r'`.
    sin: f64,
    cos: f64,
    th_dot: f64,
    /// The free pitch acceleration `a0_theta` and its derivative in `theta_r`.
    a0_th: f64,
    da0_th: f64,
    /// The multipliers at the state.
    lambda: [f64; 2],
    /// The bearing shoes, `active[..count]`.
    active: [usize; 2],
    count: usize,
    /// The rigid levers `l_k` of the shoes, `[-r_1 d, r_2 d]`.
    levers: [f64; 2],
}

impl JacobianTerms {
    fn active(&self) -> &[usize] {
        &self.active[..self.count]
    }
}

/// One lower column of the Jacobian being written (rows `nq..`, `da/dz_j`): its diagonal
/// entry's row `r` and value `da0/dz`, and whether its entries have been written yet.
struct LowerColumn<'c> {
    lower: &'c mut [f64],
    r: usize,
    diag: f64,
    written: bool,
}

/// The phase and the shoes bearing in it: which constraints the equations hold. Captive
/// shoes bear throughout the phase ([`Stage::captive`]); a resting shoe that lifted off does
/// not, and its `G` is then the gap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Stage {
    pub(crate) phase: Phase,
    pub(crate) on: Contacts,
}

impl Stage {
    /// Every shoe of the phase bearing (the paper's model).
    pub(crate) fn captive(phase: Phase) -> Self {
        Stage {
            phase,
            on: Contacts::of(phase),
        }
    }
}

/// Scratch space for one right-hand-side evaluation (no allocation on the hot path).
#[derive(Clone, Debug)]
pub(crate) struct Scratch {
    psi: [Vec<ModeValue>; 2],
    acc: Vec<f64>,
    /// Gradients `dr_k/dz`, then `dlambda_k/dz` (Jacobian only).
    dr: [Vec<f64>; 2],
    /// The multipliers where the last Jacobian was formed (Jacobian only).
    lambda: [f64; 2],
    /// The terms of one evaluation that depend on `t` only (reused across Newton iterations).
    tt: TimeTerms,
    /// The last Jacobian's acceleration rows as diagonal plus low rank (Jacobian only).
    low_rank: LowRank,
    /// With aerodynamics: `dN/dz` and `b_a = M^-1 dy_cp/dq` (Jacobian only).
    aero_grad: Vec<f64>,
    aero_b: Vec<f64>,
}

impl Scratch {
    /// The factors of the last [`System::jacobian`] (`da/dz = diag + sum_k b_k l_k^T`).
    pub(crate) fn low_rank(&self) -> &LowRank {
        &self.low_rank
    }

    /// The accelerations `q''` of the last [`System::solve_contacts`] (or
    /// [`System::low_rank_jacobian`]).
    pub(crate) fn accelerations(&self) -> &[f64] {
        &self.acc
    }
}

/// Everything in a right-hand side that depends on `t` (and the number of contacts) but not
/// on the state, kept from the last evaluation: Newton iterations evaluate several states at
/// one stage time. The cached values are computed by the same expressions as before, so a hit
/// gives bit-identical results.
#[derive(Clone, Debug)]
struct TimeTerms {
    /// Key: `t` and the number of contacts (NaN: empty).
    t: f64,
    contacts: usize,
    zeta: f64,
    /// `zeta'` (m/s) and `zeta''` (m/s^2).
    zeta_dot: f64,
    zeta_ddot: f64,
    thrust: f64,
    /// Per vehicle mode: damping, stiffness, load ([`System::vehicle_coefficients`]).
    veh: Vec<(f64, f64, f64)>,
    /// Per contact and guideway mode: `2 s' psi'`, `s'' psi' + s'^2 psi''`, `s' psi'`.
    gv: [Vec<f64>; 2],
    gq: [Vec<f64>; 2],
    gd: [Vec<f64>; 2],
    /// `W_kl` without its rigid-body terms (vehicle + guideway modes).
    w_modes: [[f64; 2]; 2],
    /// The axial airspeed `U` (m/s) and the aerodynamic force per unit cross-flow `c`
    /// (kg/s), [`AeroTerms::coefficients`] (0 without aerodynamics).
    aero_u: f64,
    aero_c: f64,
}

impl System {
    /// Assemble the pitch plane (the paper's model) from validated parameters.
    pub(crate) fn new(p: &Params) -> Self {
        Self::new_in(p, Plane::Pitch)
    }

    /// Assemble the equations of `plane` from validated parameters. The yaw plane is the same
    /// system without gravity across the rail (no static sag, no gravity load on the modes),
    /// with the guideway's lateral stiffness and the crosswind (docs/MODEL.md, "Wind at the
    /// rail").
    pub(crate) fn new_in(p: &Params, plane: Plane) -> Self {
        let nv = p.vehicle_modes();
        let ng = p.guideway_modes();
        let l_v = p.l_v;
        let modes = FreeFreeModes::new(l_v, nv, p.roots);
        // Gravity across the rail: `g cos(theta_E)` in the pitch plane, none in the yaw plane.
        let g_cos = match plane {
            Plane::Pitch => p.g * p.theta_e.cos(),
            Plane::Yaw => 0.0,
        };
        let e_g_i_g = match plane {
            Plane::Pitch => p.e_g_i_g,
            Plane::Yaw => p.e_g_i_g_lateral.unwrap_or(p.e_g_i_g),
        };
        let veh = vehicle_modes(p, &modes, g_cos);
        let guide = SimplySupportedModes::new(p.l_g, ng);
        let monitor = Monitor::new(&p.regime, &modes, &guide);
        let aero = aero_terms(p, plane, &modes);
        let wg = (e_g_i_g / p.rho_g_a_g).sqrt();
        let omega_g: Vec<f64> = (0..ng)
            .map(|j| {
                let b = guide.beta(j);
                b * b * wg
            })
            .collect();
        let damp_g = omega_g.iter().map(|w| 2.0 * p.xi_g * w).collect();
        let stiff_g = omega_g.iter().map(|w| w * w).collect();
        let w_vehicle = {
            let at = |m: &VehicleMode, k: usize| if k == 0 { m.at_r.f } else { m.at_f.f };
            let veh: &[VehicleMode] = &veh;
            std::array::from_fn(|k| {
                std::array::from_fn(|l| {
                    veh.iter()
                        .map(|m| at(m, k) * at(m, l) * m.inv_mass)
                        .sum::<f64>()
                })
            })
        };
        let phi = [
            veh.iter().map(|m| m.at_r.f).collect(),
            veh.iter().map(|m| m.at_f.f).collect(),
        ];
        let inv_mass_v = veh.iter().map(|m| m.inv_mass).collect();
        let phi_diff = veh.iter().map(|m| m.at_f.f - m.at_r.f).collect();
        Self {
            phi,
            phi_diff,
            inv_mass_v,
            w_vehicle,
            kin: Kinematics::new(p),
            nv,
            ng,
            veh,
            guide,
            omega_g,
            damp_g,
            stiff_g,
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
            g_cos,
            g_sin: p.g * p.theta_e.sin(),
            thrust_offset: p.thrust_offset,
            form: p.vehicle_form,
            pivot: p.pivot,
            baumgarte: p.solver.baumgarte,
            monitor,
            aero,
        }
    }

    /// Modal decay rate `xi w` (1/s) of every generalised coordinate: vehicle modes, guideway
    /// modes, then 0 for `y_r`, `theta_r`.
    pub(crate) fn decay_rates(&self) -> Vec<f64> {
        let vehicle = self.veh.iter().map(|m| self.xi_v * m.omega);
        let guideway = self.omega_g.iter().map(|w| self.xi_g * w);
        vehicle.chain(guideway).chain([0.0, 0.0]).collect()
    }

    /// Number of generalised coordinates.
    pub(crate) fn nq(&self) -> usize {
        self.nv + self.ng + 2
    }

    /// Length of the first-order state.
    pub(crate) fn nstates(&self) -> usize {
        2 * self.nq()
    }

    /// The scale of the contact forces in tolerances, N: the vehicle's weight at 9.81 m/s^2.
    pub(crate) fn force_scale(&self) -> f64 {
        self.m_v * 9.81
    }

    /// A buffer of guideway mode values for [`System::theta_and_g`].
    pub(crate) fn psi_buffer(&self) -> Vec<f64> {
        vec![0.0; self.ng]
    }

    pub(crate) fn scratch(&self) -> Scratch {
        Scratch {
            psi: [
                vec![ModeValue::default(); self.ng],
                vec![ModeValue::default(); self.ng],
            ],
            acc: vec![0.0; self.nq()],
            dr: [vec![0.0; self.nstates()], vec![0.0; self.nstates()]],
            lambda: [0.0; 2],
            tt: TimeTerms {
                t: f64::NAN,
                contacts: 0,
                zeta: 0.0,
                zeta_dot: 0.0,
                zeta_ddot: 0.0,
                thrust: 0.0,
                veh: vec![(0.0, 0.0, 0.0); self.nv],
                gv: [vec![0.0; self.ng], vec![0.0; self.ng]],
                gq: [vec![0.0; self.ng], vec![0.0; self.ng]],
                gd: [vec![0.0; self.ng], vec![0.0; self.ng]],
                w_modes: [[0.0; 2]; 2],
                aero_u: 0.0,
                aero_c: 0.0,
            },
            low_rank: LowRank::default(),
            aero_grad: vec![0.0; self.nstates()],
            aero_b: vec![0.0; self.nq()],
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

    /// Bring the time-only terms up to date for `(t, contacts)`; `psi` receives the guideway
    /// modes at the contact points (left as they are on a hit: they were computed at `t`).
    fn time_terms(&self, t: f64, n: usize, tt: &mut TimeTerms, psi: &mut [Vec<ModeValue>; 2]) {
        if tt.t.to_bits() == t.to_bits() && tt.contacts == n {
            return;
        }
        let (zeta, zd, zdd) = self.kin.zeta(t);
        let thrust = self.kin.thrust(t);
        tt.zeta = zeta;
        tt.zeta_dot = zd;
        tt.zeta_ddot = zdd;
        tt.thrust = thrust;
        if let Some(a) = &self.aero {
            (tt.aero_u, tt.aero_c) = a.coefficients(zd);
        }
        for (c, m) in tt.veh.iter_mut().zip(&self.veh) {
            *c = self.vehicle_coefficients(m, zd, zdd, thrust);
        }
        for (k, pk) in psi.iter_mut().enumerate().take(n) {
            let (s, _) = self.contact_geometry(k, zeta);
            self.guide.eval_all(s, pk);
            for (j, ps) in pk.iter().enumerate() {
                tt.gv[k][j] = 2.0 * zd * ps.d1;
                tt.gq[k][j] = zdd * ps.d1 + zd * zd * ps.d2;
                tt.gd[k][j] = zd * ps.d1;
            }
        }
        // Symmetric: each pair once (`W_lk` has the same bits, its products commute exactly).
        let w = |k: usize, l: usize| {
            let mut w = self.w_vehicle[k][l];
            for (pk, pl) in psi[k].iter().zip(&psi[l]) {
                w += pk.f * pl.f * self.inv_mass_g;
            }
            w
        };
        match n {
            2 => {
                let w01 = w(0, 1);
                tt.w_modes = [[w(0, 0), w01], [w01, w(1, 1)]];
            }
            1 => tt.w_modes[0][0] = w(0, 0),
            _ => {}
        }
        tt.t = t;
        tt.contacts = n;
    }

    /// [`System::free_accelerations`] from up-to-date time terms.
    /// `sin` is `sin(theta_r)`.
    fn free_accelerations_at(&self, tt: &TimeTerms, z: &[f64], sin: f64, acc: &mut [f64]) {
        let (nv, nq) = (self.nv, self.nq());
        let (q, v) = z.split_at(nq);
        let (acc_v, acc_g) = acc[..nq - 2].split_at_mut(nv);
        for (((a, &(damp, stiff, load)), &qj), &vj) in
            acc_v.iter_mut().zip(&tt.veh).zip(&q[..nv]).zip(&v[..nv])
        {
            *a = -(damp * vj + stiff * qj + load);
        }
        for ((((a, &dg), &sg), &qi), &vi) in acc_g
            .iter_mut()
            .zip(&self.damp_g)
            .zip(&self.stiff_g)
            .zip(&q[nv..nq - 2])
            .zip(&v[nv..nq - 2])
        {
            *a = -(dg * vi + sg * qi);
        }
        acc[self.iy()] = -self.g_cos;
        acc[self.ith()] = self.pitch_moment(tt.thrust, sin) / self.j;
        self.add_aero_force(tt.aero_u, tt.aero_c, z, acc);
    }

    /// The free pitch acceleration `a0_theta`: the `theta_r` entry of
    /// [`System::free_accelerations_at`], by the same operations (bit for bit).
    fn free_pitch_acceleration(&self, tt: &TimeTerms, z: &[f64], sin: f64) -> f64 {
        let mut a = self.pitch_moment(tt.thrust, sin) / self.j;
        if let Some(aero) = &self.aero {
            let (q, v) = z.split_at(self.nq());
            let n = tt.aero_c * aero.cross_flow(tt.aero_u, q, v);
            a += n * aero.lever / self.j;
        }
        a
    }

    /// Add the aerodynamic normal force's accelerations `N M^-1 dy_cp/dq` to `acc`
    /// (nothing without aerodynamics); `(u, c)` from [`AeroTerms::coefficients`]. Returns `N`.
    fn add_aero_force(&self, u: f64, c: f64, z: &[f64], acc: &mut [f64]) -> f64 {
        let Some(a) = &self.aero else {
            return 0.0;
        };
        let (q, v) = z.split_at(self.nq());
        let n = c * a.cross_flow(u, q, v);
        for ((x, &phi), &inv_mass) in acc.iter_mut().zip(&a.phi).zip(&self.inv_mass_v) {
            *x += n * phi * inv_mass;
        }
        acc[self.iy()] += n / self.m_v;
        acc[self.ith()] += n * a.lever / self.j;
        n
    }

    /// The aerodynamic normal force `N` at `(t, z)`, N (0 without aerodynamics).
    pub(crate) fn aero_force(&self, t: f64, z: &[f64]) -> f64 {
        let Some(a) = &self.aero else {
            return 0.0;
        };
        let (q, v) = z.split_at(self.nq());
        let (u, c) = a.coefficients(self.kin.zeta(t).1);
        c * a.cross_flow(u, q, v)
    }

    /// The air at the centre of pressure at `(t, z)`: the axial airspeed `U` and the
    /// cross-flow `w_n` (m/s), the normal force `N` (N); `None` without aerodynamics.
    pub(crate) fn aero_state(&self, t: f64, z: &[f64]) -> Option<(f64, f64, f64)> {
        let a = self.aero.as_ref()?;
        let (q, v) = z.split_at(self.nq());
        let (u, c) = a.coefficients(self.kin.zeta(t).1);
        let w_n = a.cross_flow(u, q, v);
        Some((u, w_n, c * w_n))
    }

    /// Damping, stiffness and load coefficients of a vehicle mode's mass-normalised equation
    /// `Y'' + damp Y' + stiff Y + load = (multiplier terms)`.
    fn vehicle_coefficients(
        &self,
        m: &VehicleMode,
        zeta_dot: f64,
        zeta_ddot: f64,
        thrust: f64,
    ) -> (f64, f64, f64) {
        match self.form {
            VehicleForm::Galerkin => (
                2.0 * zeta_dot * m.hb_ha + m.damp0,
                m.omega2
                    + (self.l_v * zeta_ddot + zeta_dot * zeta_dot) * m.hc_ha
                    + zeta_ddot * m.hb_ha,
                m.load,
            ),
            VehicleForm::Lagrangian => (
                m.damp0,
                m.k_lagrangian + zeta_ddot * m.hb_ha
                    - (zeta_dot * zeta_dot + thrust / self.rho_a_v) * m.c_ha,
                m.load,
            ),
        }
    }

    /// The part of a vehicle mode's stiffness coefficient that survives at rest
    /// (`zeta' = zeta'' = P = 0`), 1/s^2.
    fn static_stiffness(&self, m: &VehicleMode) -> f64 {
        match self.form {
            VehicleForm::Galerkin => m.omega * m.omega,
            VehicleForm::Lagrangian => m.k_lagrangian,
        }
    }

    /// Every moment on the rigid pitch but the shoes': the pivot term and the thrust offset's
    /// `P e` (added only when `e != 0`, so that the paper's launches keep their bits).
    fn pitch_moment(&self, thrust: f64, sin: f64) -> f64 {
        let m = self.pivot_moment(thrust, sin);
        if self.thrust_offset == 0.0 {
            m
        } else {
            m + thrust * self.thrust_offset
        }
    }

    /// Pivot moment of 2.15c/2.21c as a multiple of `sin(theta_r)` (pass `sin` = `cos` for
    /// its derivative).
    fn pivot_moment(&self, thrust: f64, sin: f64) -> f64 {
        match self.pivot {
            PivotTerm::Printed => self.m_v * self.g_sin * self.r1_d * sin,
            PivotTerm::Full => thrust * self.r1_d * sin,
        }
    }

    /// Evaluate contact `k` at the state: its free part of `G''`, `G`, `G'`. `psi` receives the
    /// guideway modes at the contact point.
    /// `(sin, cos)` of `theta_r`.
    fn contact(
        &self,
        k: usize,
        tt: &TimeTerms,
        z: &[f64],
        acc: &[f64],
        psi: &[ModeValue],
        (sin, cos): (f64, f64),
    ) -> Contact {
        let (nv, nq) = (self.nv, self.nq());
        let (q, v) = z.split_at(nq);
        let (_, lever) = self.contact_geometry(k, tt.zeta);
        let (gv, gq, gd) = (&tt.gv[k], &tt.gq[k], &tt.gd[k]);
        let mut free = 0.0;
        let mut g = 0.0;
        let mut g_dot = 0.0;
        for (((&phi, &a), &qj), &vj) in self.phi[k]
            .iter()
            .zip(&acc[..nv])
            .zip(&q[..nv])
            .zip(&v[..nv])
        {
            free += phi * a;
            g += phi * qj;
            g_dot += phi * vj;
        }
        let guide = nv..nq - 2;
        for (((((ps, &a), &qi), &vi), &gvj), (&gqj, &gdj)) in psi
            .iter()
            .zip(&acc[guide.clone()])
            .zip(&q[guide.clone()])
            .zip(&v[guide])
            .zip(gv)
            .zip(gq.iter().zip(gd))
        {
            free -= ps.f * a + gvj * vi + gqj * qi;
            g -= ps.f * qi;
            g_dot -= ps.f * vi + gdj * qi;
        }
        let iy = self.iy();
        let it = self.ith();
        free += acc[iy] + lever * (cos * acc[it] - sin * v[it] * v[it]);
        g += q[iy] + lever * sin;
        g_dot += v[iy] + lever * cos * v[it];
        Contact { free, g, g_dot }
    }

    /// `dG_k/dq . M^-1 dG_l/dq`.
    /// `tt` must be up to date ([`System::time_terms`]).
    fn coupling(&self, k: usize, l: usize, tt: &TimeTerms, cos: f64) -> f64 {
        let w = tt.w_modes[k][l];
        let (_, lk) = self.contact_geometry(k, 0.0);
        let (_, ll) = self.contact_geometry(l, 0.0);
        w + 1.0 / self.m_v + lk * ll * cos * cos / self.j
    }

    /// `x` with `W x = r` on the bearing shoes of `set` (`W_kl = dG_k/dq . M^-1 dG_l/dq`, the
    /// matrix of the multipliers and of the impulses), 0 elsewhere; `None` if `W` is singular.
    /// `tt` must be up to date ([`System::time_terms`]).
    fn solve_w(&self, set: Contacts, tt: &TimeTerms, cos: f64, r: [f64; 2]) -> Option<[f64; 2]> {
        let (active, count) = set.active();
        let mut x = [0.0; 2];
        match count {
            2 => {
                let w11 = self.coupling(0, 0, tt, cos);
                let w12 = self.coupling(0, 1, tt, cos);
                let w22 = self.coupling(1, 1, tt, cos);
                let det = w11 * w22 - w12 * w12;
                if det.is_nan() || det.abs() <= 1e-14 * w11 * w22 {
                    return None;
                }
                x = [
                    (w22 * r[0] - w12 * r[1]) / det,
                    (w11 * r[1] - w12 * r[0]) / det,
                ];
            }
            1 => {
                let k = active[0];
                x[k] = r[k] / self.coupling(k, k, tt, cos);
            }
            _ => {}
        }
        Some(x)
    }

    /// Contact multipliers and accelerations at a state. Returns `(lambda, [G_1, G_2])`;
    /// `scratch.acc` holds `q''` afterwards. A shoe that does not bear has `lambda = 0` and
    /// its `G` is the gap.
    pub(crate) fn solve_contacts(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
    ) -> Option<([f64; 2], [f64; 2])> {
        self.contact_forces(t, z, st, scratch, true)
            .map(|(l, g, _)| (l, g))
    }

    /// The constraint velocities `[G_1', G_2']` at a state (0 for a shoe the phase does not
    /// have); `scratch.acc` then holds the free accelerations.
    pub(crate) fn constraint_velocities(
        &self,
        t: f64,
        z: &[f64],
        phase: Phase,
        scratch: &mut Scratch,
    ) -> [f64; 2] {
        let st = Stage {
            phase,
            on: Contacts {
                rear: false,
                front: false,
            },
        };
        self.contact_forces(t, z, st, scratch, false)
            .map_or([f64::NAN; 2], |(_, _, gd)| gd)
    }

    /// [`System::solve_contacts`]; with `accelerations == false` the multipliers and `G`
    /// only (`scratch.acc` then holds the free accelerations `a_0`). Also returns `G'`.
    fn contact_forces(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
        accelerations: bool,
    ) -> Option<([f64; 2], [f64; 2], [f64; 2])> {
        let Scratch { psi, acc, tt, .. } = scratch;
        let n = st.phase.contacts();
        self.time_terms(t, n, tt, psi);
        let sin_cos = z[self.ith()].sin_cos();
        let cos = sin_cos.1;
        self.free_accelerations_at(tt, z, sin_cos.0, acc);
        let mut c = [Contact::default(); 2];
        for (k, ck) in c.iter_mut().enumerate().take(n) {
            *ck = self.contact(k, tt, z, acc, &psi[k], sin_cos);
        }
        let a = self.baumgarte;
        let rhs: [f64; 2] =
            std::array::from_fn(|k| -(c[k].free + 2.0 * a * c[k].g_dot + a * a * c[k].g));
        let (active, count) = st.on.active();
        let lambda = self.solve_w(st.on, tt, cos, rhs)?;
        let g = [c[0].g, c[1].g];
        let g_dot = [c[0].g_dot, c[1].g_dot];
        if !accelerations {
            return Some((lambda, g, g_dot));
        }
        // q'' = a_0 + sum_k lambda_k M^-1 dG_k/dq.
        let (nv, nq) = (self.nv, self.nq());
        for &k in &active[..count] {
            let lam = lambda[k];
            let (acc_v, acc_g) = acc[..nq - 2].split_at_mut(nv);
            for ((a, &phi), &inv_mass) in acc_v.iter_mut().zip(&self.phi[k]).zip(&self.inv_mass_v) {
                *a += lam * phi * inv_mass;
            }
            for (a, ps) in acc_g.iter_mut().zip(&psi[k]) {
                *a -= lam * ps.f * self.inv_mass_g;
            }
            let (_, lever) = self.contact_geometry(k, 0.0);
            acc[self.iy()] += lam / self.m_v;
            acc[self.ith()] += lam * lever * cos / self.j;
        }
        Some((lambda, g, g_dot))
    }

    /// Jacobian `df/dz` of [`System::rhs`], column-major `n x n` into `jac`, derived by hand
    /// (module docs): `a = a_0 + sum_k lambda_k b_k`, `lambda = W^-1 r`, so
    /// `da/dz = da_0/dz + sum_k b_k (dlambda_k/dz) + sum_k lambda_k db_k/dz` with
    /// `dlambda/dz = W^-1 (dr/dz - dW/dz lambda)`; only `theta_r` enters `b_k`, `W` and the
    /// gradients nonlinearly. Returns false where the right-hand side is undefined.
    ///
    /// In steps: the terms the parts share ([`JacobianTerms`]), `dr_k/dz` per bearing shoe,
    /// `dlambda/dz`, the diagonal part, the columns, the low-rank factors
    /// ([`Scratch::low_rank`]) the linear solver is given.
    pub(crate) fn jacobian(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
        jac: &mut [f64],
    ) -> bool {
        let Some(terms) = self.jacobian_parts(t, z, st, scratch) else {
            return false;
        };
        for (j, col) in jac.chunks_exact_mut(self.nstates()).enumerate() {
            self.jacobian_column(&terms, scratch, j, col);
            if self.aero.is_some() {
                // The aerodynamic force's term `b_a dN/dz_j` of the acceleration rows.
                let d = scratch.aero_grad[j];
                for (x, &b) in col[self.nq()..].iter_mut().zip(&scratch.aero_b) {
                    *x += b * d;
                }
            }
        }
        self.low_rank_factors(&terms, scratch);
        true
    }

    /// The Jacobian at `(t, z)` as its diagonal-plus-low-rank factors only
    /// ([`Scratch::low_rank`]: the factors [`System::jacobian`] publishes, without forming
    /// the `n x n` matrix), and the right-hand side there: `scratch` then holds the
    /// accelerations `q''` ([`Scratch::accelerations`]). Returns false where the right-hand
    /// side is undefined.
    pub(crate) fn low_rank_jacobian(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
    ) -> bool {
        let Some(terms) = self.jacobian_parts(t, z, st, scratch) else {
            return false;
        };
        self.low_rank_factors(&terms, scratch);
        true
    }

    /// The contact forces where the last [`System::low_rank_jacobian`] (or
    /// [`System::jacobian`]) was formed, and their gradients `dlambda_k/dz` there, into
    /// `lambda` and `grad` (rear, front; a shoe that does not bear has force and gradient 0).
    /// The forces are affine in the state but for `theta_r` and `theta_r'` (the lever arms
    /// and the `theta_r'^2` term), so `lambda + grad (z - z_J)` is the forces at a nearby state
    /// `z` to second order in its pitch's distance from `z_J`'s.
    pub(crate) fn force_linearisation(
        &self,
        st: Stage,
        scratch: &Scratch,
        lambda: &mut [f64; 2],
        grad: &mut [Vec<f64>; 2],
    ) {
        let (active, count) = st.on.active();
        for k in 0..2 {
            let bears = active[..count].contains(&k);
            lambda[k] = if bears { scratch.lambda[k] } else { 0.0 };
            if bears {
                grad[k].clone_from(&scratch.dr[k]);
            } else {
                grad[k].clear();
                grad[k].resize(self.nstates(), 0.0);
            }
        }
    }

    /// The parts both forms of the Jacobian share: the multipliers, the shared terms,
    /// `dlambda/dz` per bearing shoe (with the aerodynamic force's share) and the diagonal
    /// part; `None` where the right-hand side is undefined.
    fn jacobian_parts(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
    ) -> Option<JacobianTerms> {
        let (lambda, _) = self.solve_contacts(t, z, st, scratch)?;
        scratch.lambda = lambda;
        let terms = self.jacobian_terms(t, z, st, lambda, scratch);
        for &k in terms.active() {
            self.residual_gradient(k, &terms, scratch);
        }
        self.aero_gradients(&terms, scratch);
        self.multiplier_gradients(&terms, scratch);
        self.diagonal_part(&terms, &scratch.tt, &mut scratch.low_rank);
        Some(terms)
    }

    /// With aerodynamics: `dN/dz` and `b_a = M^-1 [phi(x_cp), 0, 1, l_a]` into `scratch`, and
    /// the force's share of each bearing shoe's `dr_k/dz`: `N b_a` is part of the free
    /// accelerations, so `free_k` gains `(dG_k/dq . b_a) N` and `r_k` loses it.
    fn aero_gradients(&self, jt: &JacobianTerms, scratch: &mut Scratch) {
        let Some(a) = &self.aero else {
            return;
        };
        let (nv, nq) = (self.nv, self.nq());
        let (iy, it) = (self.iy(), self.ith());
        let (u, c) = a.coefficients(jt.zd);
        let grad = &mut scratch.aero_grad;
        grad.fill(0.0);
        // N = c (W_n - y_cp' + U theta_cp).
        for (j, (&phi, &slope)) in a.phi.iter().zip(&a.slope).enumerate() {
            grad[j] = c * u * slope;
            grad[nq + j] = -c * phi;
        }
        grad[it] = c * u;
        grad[nq + iy] = -c;
        grad[nq + it] = -c * a.lever;
        let b = &mut scratch.aero_b;
        b.fill(0.0);
        for ((x, &phi), &inv_mass) in b.iter_mut().zip(&a.phi).zip(&self.inv_mass_v) {
            *x = phi * inv_mass;
        }
        b[iy] = 1.0 / self.m_v;
        b[it] = a.lever / self.j;
        for &k in jt.active() {
            // dG_k/dq . b_a: the vehicle modes, y_r and theta_r (b_a has no guideway part).
            let mut gb = b[iy] + jt.levers[k] * jt.cos * b[it];
            for (&phi, &bj) in self.phi[k].iter().zip(&b[..nv]) {
                gb += phi * bj;
            }
            for (r, &g) in scratch.dr[k].iter_mut().zip(grad.iter()) {
                *r -= gb * g;
            }
        }
    }

    /// The terms every part of the Jacobian at `(t, z)` shares, with the multipliers `lambda`
    /// found there.
    fn jacobian_terms(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        lambda: [f64; 2],
        scratch: &mut Scratch,
    ) -> JacobianTerms {
        let nq = self.nq();
        let (q, v) = z.split_at(nq);
        // The time terms are those of `t`: the multipliers were just found there.
        debug_assert_eq!(scratch.tt.t.to_bits(), t.to_bits());
        let tt = &scratch.tt;
        let (zd, zdd, thrust) = (tt.zeta_dot, tt.zeta_ddot, tt.thrust);
        let it = self.ith();
        let th = q[it];
        let th_dot = v[it];
        let (sin, cos) = th.sin_cos();
        let a0_th = self.free_pitch_acceleration(tt, z, sin);
        // d a0_theta / d theta.
        let da0_th = self.pivot_moment(thrust, cos) / self.j;
        let (active, count) = st.on.active();
        JacobianTerms {
            zd,
            zdd,
            sin,
            cos,
            th_dot,
            a0_th,
            da0_th,
            lambda,
            active,
            count,
            levers: [-self.r1_d, self.r2_d],
        }
    }

    /// `dr_k/dz` of bearing shoe `k` into `scratch.dr[k]`,
    /// `r_k = -(free_k + 2 alpha G_k' + alpha^2 G_k)`.
    fn residual_gradient(&self, k: usize, jt: &JacobianTerms, scratch: &mut Scratch) {
        let (nv, nq) = (self.nv, self.nq());
        let (iy, it) = (self.iy(), self.ith());
        let (zd, zdd, sin, cos, th_dot) = (jt.zd, jt.zdd, jt.sin, jt.cos, jt.th_dot);
        let alpha = self.baumgarte;
        let (_, lever) = self.contact_geometry(k, 0.0);
        // Every entry is written below (vehicle and guideway modes, y_r, theta_r).
        let dr = &mut scratch.dr[k];
        for (j, &(damp, stiff, _)) in scratch.tt.veh.iter().enumerate() {
            let phi = self.phi_at(k, j).f;
            // free: phi a0_j; G: phi q_j; G': phi v_j.
            dr[j] = -(phi * (-stiff) + alpha * alpha * phi);
            dr[nq + j] = -(phi * (-damp) + 2.0 * alpha * phi);
        }
        for (j, ps) in scratch.psi[k].iter().enumerate() {
            let i = nv + j;
            let w = self.omega_g[j];
            // free: -psi a0_i - 2 s' psi' v_i - (s'' psi' + s'^2 psi'') q_i;
            // G: -psi q_i; G': -psi v_i - s' psi' q_i.
            let dfree_q = ps.f * w * w - (zdd * ps.d1 + zd * zd * ps.d2);
            let dfree_v = ps.f * 2.0 * self.xi_g * w - 2.0 * zd * ps.d1;
            dr[i] = -(dfree_q + 2.0 * alpha * (-zd * ps.d1) + alpha * alpha * (-ps.f));
            dr[nq + i] = -(dfree_v + 2.0 * alpha * (-ps.f));
        }
        // y_r: free has a0_y (constant); G: q_y; G': v_y.
        dr[iy] = -(alpha * alpha);
        dr[nq + iy] = -(2.0 * alpha);
        // theta_r: free = ... + l (cos a0_th - sin th'^2); G: l sin; G': l cos th'.
        let dfree_th = lever * (-sin * jt.a0_th + cos * jt.da0_th - cos * th_dot * th_dot);
        let dfree_thd = lever * (-2.0 * sin * th_dot);
        dr[it] = -(dfree_th + 2.0 * alpha * (-lever * sin * th_dot) + alpha * alpha * lever * cos);
        dr[nq + it] = -(dfree_thd + 2.0 * alpha * lever * cos);
    }

    /// `dlambda/dz = W^-1 (dr/dz - dW/dtheta lambda e_theta)`, in place of `dr/dz` in
    /// `scratch.dr`.
    fn multiplier_gradients(&self, jt: &JacobianTerms, scratch: &mut Scratch) {
        let it = self.ith();
        let (sin, cos, lambda, levers) = (jt.sin, jt.cos, jt.lambda, jt.levers);
        let dw = |k: usize, l: usize| -2.0 * levers[k] * levers[l] * sin * cos / self.j;
        if jt.count == 2 {
            let tt = &scratch.tt;
            let w11 = self.coupling(0, 0, tt, cos);
            let w12 = self.coupling(0, 1, tt, cos);
            let w22 = self.coupling(1, 1, tt, cos);
            let det = w11 * w22 - w12 * w12;
            for k in 0..2 {
                scratch.dr[k][it] -= dw(k, 0) * lambda[0] + dw(k, 1) * lambda[1];
            }
            let [d0, d1] = &mut scratch.dr;
            for (a, b) in d0.iter_mut().zip(d1.iter_mut()) {
                let (r0, r1) = (*a, *b);
                *a = (w22 * r0 - w12 * r1) / det;
                *b = (w11 * r1 - w12 * r0) / det;
            }
        } else if let [k] = *jt.active() {
            let w11 = self.coupling(k, k, &scratch.tt, cos);
            scratch.dr[k][it] -= dw(k, k) * lambda[k];
            for a in scratch.dr[k].iter_mut() {
                *a /= w11;
            }
        }
    }

    /// The diagonal part of the acceleration rows, `[diag(dq), diag(dv)]`, and the rank: the
    /// same matrix as diagonal plus one rank-one term per contact (linsolve.rs); its diagonal
    /// is also the diagonal of `da0/dz` (except the `theta_r` entries, whose `dq` is set by
    /// [`System::low_rank_factors`]).
    fn diagonal_part(&self, jt: &JacobianTerms, tt: &TimeTerms, lr: &mut LowRank) {
        lr.rank = jt.count;
        lr.dq.clear();
        lr.dv.clear();
        for &(damp, stiff, _) in &tt.veh {
            lr.dq.push(-stiff);
            lr.dv.push(-damp);
        }
        for j in 0..self.ng {
            let w = self.omega_g[j];
            lr.dq.push(-w * w);
            lr.dv.push(-2.0 * self.xi_g * w);
        }
        lr.dq.extend([0.0, 0.0]);
        lr.dv.extend([0.0, 0.0]);
    }

    /// Column `j` of the Jacobian, every entry written once where it can be: rows `0..nq` are
    /// `dq'/dz = [0 I]`; rows `nq..` are `da/dz = da0/dz` (diagonal) `+ sum_k b_k
    /// dlambda_k/dz + lambda_k db_k/dtheta`. Each entry gets the operations of "zero, set the
    /// diagonal, add the contact terms in order" (`0 + x` where the first term lands on a
    /// zero). `b_k = [phi/(rho A Ha), -psi 2/m_g, 1/m, l cos/J]`.
    fn jacobian_column(&self, jt: &JacobianTerms, scratch: &Scratch, j: usize, col: &mut [f64]) {
        let (nq, it) = (self.nq(), self.ith());
        let lr = &scratch.low_rank;
        let (upper, lower) = col.split_at_mut(nq);
        upper.fill(0.0);
        let r = if j < nq { j } else { j - nq };
        if j >= nq {
            upper[r] = 1.0;
        }
        let diag = if j == it {
            0.0 + jt.da0_th
        } else if j < nq {
            lr.dq[r]
        } else {
            lr.dv[r]
        };
        // Column theta_r also takes the lambda_k db_k/dtheta terms: the plain order.
        let mut c = LowerColumn {
            lower,
            r,
            diag,
            written: j == it,
        };
        if c.written {
            c.lower.fill(0.0);
            c.lower[r] = diag;
        }
        for &k in jt.active() {
            let d = scratch.dr[k][j];
            if d != 0.0 {
                self.add_contact_column(&mut c, jt, k, d, &scratch.psi[k]);
            }
            if j == it {
                c.lower[r] += jt.lambda[k] * jt.levers[k] * (-jt.sin) / self.j;
            }
        }
        if !c.written {
            c.lower.fill(0.0);
            c.lower[r] = diag;
        }
    }

    /// Add `b_k d` (`d = dlambda_k/dz_j != 0`) to a lower column: onto the values written, or,
    /// as its first term, onto zeros (the diagonal entry: its value first, then this term).
    fn add_contact_column(
        &self,
        c: &mut LowerColumn<'_>,
        jt: &JacobianTerms,
        k: usize,
        d: f64,
        psi: &[ModeValue],
    ) {
        let (nv, ng) = (self.nv, self.ng);
        let (lever, cos, r, diag) = (jt.levers[k], jt.cos, c.r, c.diag);
        let (lower_v, rest) = c.lower.split_at_mut(nv);
        let (lower_g, rigid) = rest.split_at_mut(ng);
        let vehicle = lower_v.iter_mut().zip(&self.phi[k]).zip(&self.inv_mass_v);
        let guideway = lower_g.iter_mut().zip(psi);
        if c.written {
            for ((x, &phi), &inv_mass) in vehicle {
                *x += d * phi * inv_mass;
            }
            for (x, ps) in guideway {
                *x -= d * ps.f * self.inv_mass_g;
            }
            rigid[0] += d / self.m_v;
            rigid[1] += d * lever * cos / self.j;
        } else {
            for ((x, &phi), &inv_mass) in vehicle {
                *x = 0.0 + d * phi * inv_mass;
            }
            for (x, ps) in guideway {
                *x = 0.0 - d * ps.f * self.inv_mass_g;
            }
            rigid[0] = 0.0 + d / self.m_v;
            rigid[1] = 0.0 + d * lever * cos / self.j;
            // The diagonal entry: its value first, then this term.
            c.lower[r] = if r < nv {
                diag + d * self.phi[k][r] * self.inv_mass_v[r]
            } else if r < nv + ng {
                diag - d * psi[r - nv].f * self.inv_mass_g
            } else if r == self.iy() {
                diag + d / self.m_v
            } else {
                diag + d * lever * cos / self.j
            };
            c.written = true;
        }
    }

    /// The low-rank factors of the acceleration rows into `scratch.low_rank`: the `theta_r`
    /// diagonal entry (`da0_theta/dtheta + sum_k lambda_k db_k/dtheta`), `b_k` and
    /// `l_k = dlambda_k/dz` per bearing shoe.
    fn low_rank_factors(&self, jt: &JacobianTerms, scratch: &mut Scratch) {
        let Scratch {
            dr,
            psi,
            low_rank,
            aero_b,
            aero_grad,
            ..
        } = scratch;
        let lr = low_rank;
        let mut d_th = jt.da0_th;
        for &k in jt.active() {
            d_th += jt.lambda[k] * jt.levers[k] * (-jt.sin) / self.j;
        }
        lr.dq[self.ith()] = d_th;
        for (slot, &k) in jt.active().iter().enumerate() {
            let lever = &jt.levers[k];
            let b = &mut lr.b[slot];
            b.clear();
            b.extend(self.phi[k].iter().zip(&self.inv_mass_v).map(|(p, m)| p * m));
            b.extend(psi[k].iter().map(|ps| -ps.f * self.inv_mass_g));
            b.extend([1.0 / self.m_v, lever * jt.cos / self.j]);
            lr.l[slot].clone_from(&dr[k]);
        }
        if self.aero.is_some() {
            // The aerodynamic force's term `b_a (dN/dz)^T`, after the shoes'.
            let slot = jt.count;
            lr.b[slot].clone_from(aero_b);
            lr.l[slot].clone_from(aero_grad);
            lr.rank = jt.count + 1;
        }
    }

    /// Right-hand side `z' = f(t, z)` of the phase. Returns false if the contact matrix is
    /// singular (the output is then NaN, which the integrator rejects).
    pub(crate) fn rhs(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
        dz: &mut [f64],
    ) -> bool {
        let nq = self.nq();
        let ok = self.solve_contacts(t, z, st, scratch).is_some();
        dz[..nq].copy_from_slice(&z[nq..]);
        if ok {
            dz[nq..].copy_from_slice(&scratch.acc);
        } else {
            dz[nq..].fill(f64::NAN);
        }
        ok
    }

    /// Kinetic energy of the transverse motion `T = v^T M v / 2`, J, with the diagonal mass
    /// matrix of the equations (`rho_v A_v Ha_j`, `m_g / 2`, `m_v`, `J`); the axial motion
    /// is prescribed and not in it.
    pub(crate) fn kinetic_energy(&self, z: &[f64]) -> f64 {
        let nq = self.nq();
        let v = &z[nq..];
        let mut t = 0.0;
        for (vj, m) in v[..self.nv].iter().zip(&self.inv_mass_v) {
            t += vj * vj / m;
        }
        for vi in &v[self.nv..nq - 2] {
            t += vi * vi / self.inv_mass_g;
        }
        t += self.m_v * v[self.iy()] * v[self.iy()] + self.j * v[self.ith()] * v[self.ith()];
        0.5 * t
    }

    /// An impact: the impulses `Lambda_k` at the shoes of `set` (of the phase's) that take
    /// their constraint velocities `G_k'` to `target[k]`, applied to the velocities of `z` in
    /// place: `M dv = sum_k Lambda_k dG_k/dq` (the positions do not jump), so
    /// `dG_k' = sum_l W_kl Lambda_l` with the matrix `W` of the multipliers. Returns the
    /// impulses (N s; 0 outside `set`) and the constraint velocities before, or `None` if `W`
    /// is singular.
    pub(crate) fn impulse(
        &self,
        t: f64,
        z: &mut [f64],
        phase: Phase,
        set: Contacts,
        target: [f64; 2],
        scratch: &mut Scratch,
    ) -> Option<([f64; 2], [f64; 2])> {
        let before = self.constraint_velocities(t, z, phase, scratch);
        let cos = z[self.ith()].cos();
        let tt = &scratch.tt;
        let dv: [f64; 2] = std::array::from_fn(|k| target[k] - before[k]);
        let (active, count) = set.active();
        let imp = self.solve_w(set, tt, cos, dv)?;
        let (nv, nq) = (self.nv, self.nq());
        for &k in &active[..count] {
            let p = imp[k];
            let v = &mut z[nq..];
            for ((vj, &phi), &inv_mass) in
                v[..nv].iter_mut().zip(&self.phi[k]).zip(&self.inv_mass_v)
            {
                *vj += p * phi * inv_mass;
            }
            for (vi, ps) in v[nv..nq - 2].iter_mut().zip(&scratch.psi[k]) {
                *vi -= p * ps.f * self.inv_mass_g;
            }
            let (_, lever) = self.contact_geometry(k, 0.0);
            v[nq - 2] += p / self.m_v;
            v[nq - 1] += p * lever * cos / self.j;
        }
        Some((imp, before))
    }

    /// Static equilibrium under the vehicle weight at `zeta = zeta_R`, at rest, with
    /// `zeta' = zeta'' = 0` and `P = 0` (Sec. 2.2, last paragraph). Returns the state `z_0`.
    ///
    /// For a given pitch `theta_r`, force and moment balance of the rigid vehicle (2.15b,c)
    /// give the shoe forces; the modal equations then give the static modal amplitudes and the
    /// two constraints fix `y_r` and `theta_r`. The pitch enters only through `sin`/`cos`
    /// (weakly), so a fixed-point iteration on it converges to round-off in a few steps.
    pub(crate) fn static_equilibrium(&self) -> Result<(Vec<f64>, [f64; 2]), EquilibriumFailure> {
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
        let mut last_sine = 0.0_f64;
        let mut first = None;
        for it in 0..100 {
            let (sin, cos) = th.sin_cos();
            // lambda_1 + lambda_2 = m g cos(theta_E);
            // (l_1 lambda_1 + l_2 lambda_2) cos(theta) + M_pivot = 0 with M_pivot the printed
            // term (P = 0 makes the full term vanish).
            let pivot = match self.pivot {
                PivotTerm::Printed => self.m_v * self.g_sin * self.r1_d * sin,
                PivotTerm::Full => 0.0,
            };
            let mut wsum = self.m_v * self.g_cos;
            let mut moment = -pivot / cos;
            // The wind's normal force at rest (at the last iterate): `lambda_1 + lambda_2 = m g
            // cos(theta_E) - N`, its moment `N l_a` beside the pivot term, its modal loads.
            let aero = self.aero.as_ref().map(|a| (a, self.aero_force(0.0, &z)));
            if let Some((a, n)) = aero {
                wsum -= n;
                moment = -(pivot + n * a.lever) / cos;
            }
            // l1 L1 + l2 (W - L1) = moment
            let lam1 = (moment - l2 * wsum) / (l1 - l2);
            lambda = [lam1, wsum - lam1];
            // Static modal amplitudes.
            for (j, m) in self.veh.iter().enumerate() {
                let mut load = lambda[0] * m.at_r.f + lambda[1] * m.at_f.f;
                if let Some((a, n)) = aero {
                    load += n * a.phi[j];
                }
                z[j] = (load * m.inv_mass - self.g_cos * m.hd / m.ha) / self.static_stiffness(m);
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
            let sine = (e[0] - e[1]) / (l2 - l1);
            last_sine = sine;
            if it == 0 {
                first = Some((z.clone(), sine));
            }
            let new_th = sine.clamp(-1.0, 1.0).asin();
            z[self.iy()] = -e[0] - l1 * new_th.sin();
            z[self.ith()] = new_th;
            last = (new_th - th).abs();
            th = new_th;
            if last <= 1e-15 * (1.0 + th.abs()) && it > 0 && sine.abs() <= 1.0 {
                return Ok((z, lambda));
            }
        }
        Err(EquilibriumFailure {
            iterations: 100,
            last_correction: last,
            first: first.expect("at least one iteration"),
            last: (z, last_sine),
        })
    }

    /// The regime checks at one instant from the coordinates `q` ([`crate::regime`]): both
    /// beams' deflection and slope, the arcsine arguments of the pitch (Eq. 2.27) and of the
    /// guideway chord between the shoes (two-shoe phase), and `|theta|`. The largest excess
    /// over its limit is returned. `psi` is scratch ([`System::psi_buffer`]).
    pub(crate) fn regime_check(
        &self,
        t: f64,
        q: &[f64],
        phase: Phase,
        at: Instant,
        psi: &mut [f64],
    ) -> Option<Violation> {
        let m = &self.monitor;
        let r = &m.regime;
        let (nv, ng) = (self.nv, self.ng);
        let mut found: Vec<Violation> = Vec::new();
        found.extend(m.check_beams(&q[..nv], &q[nv..nv + ng], at));
        let mut rel = 0.0;
        for (j, &diff) in self.phi_diff.iter().enumerate() {
            rel += diff * q[j];
        }
        let arg = rel / self.d;
        found.extend(m.check_scalar(Check::PitchArcsine, arg, r.max_asin_argument, at));
        if phase == Phase::TwoShoe && ng > 0 {
            let zeta = self.kin.zeta(t).0;
            let mut chord = 0.0;
            for (k, sign) in [(0, -1.0), (1, 1.0)] {
                let (s, _) = self.contact_geometry(k, zeta);
                self.guide.eval_all_values(s, psi);
                for (&p, &y) in psi.iter().zip(&q[nv..nv + ng]) {
                    chord += sign * p * y;
                }
            }
            found.extend(m.check_scalar(
                Check::GuidewayArcsine,
                chord / self.d,
                r.max_asin_argument,
                at,
            ));
        }
        // The pitch of Eq. 2.27 where the arcsine is defined (otherwise that check failed).
        if arg.abs() <= 1.0 {
            let theta = q[self.ith()] + arg.asin();
            found.extend(m.check_scalar(Check::Pitch, theta, r.max_abs_theta, at));
        }
        found
            .into_iter()
            .max_by(|a, b| (a.value / a.limit).total_cmp(&(b.value / b.limit)))
    }

    /// The pitch angle (Eq. 2.27) and the constraint values `[G_1, G_2]` (`G_2 = 0` in
    /// tip-off) from the coordinates `q` alone: the same values, bit for bit, as
    /// [`System::sample_extrema`] gives, at a fraction of the cost (no accelerations, no
    /// multipliers). `psi` is scratch for the guideway mode values ([`System::psi_buffer`]).
    pub(crate) fn theta_and_g(
        &self,
        t: f64,
        q: &[f64],
        phase: Phase,
        psi: &mut [f64],
    ) -> (f64, [f64; 2]) {
        let nv = self.nv;
        let nq = self.nq();
        let (zeta, _, _) = self.kin.zeta(t);
        let sin = q[self.ith()].sin();
        let mut g = [0.0; 2];
        for (k, gk) in g.iter_mut().enumerate().take(phase.contacts()) {
            let (s, lever) = self.contact_geometry(k, zeta);
            self.guide.eval_all_values(s, psi);
            // The order of `System::contact`'s sums.
            let mut acc = 0.0;
            for (&phi, &qj) in self.phi[k].iter().zip(&q[..nv]) {
                acc += phi * qj;
            }
            for (&ps, &qi) in psi.iter().zip(&q[nv..nq - 2]) {
                acc -= ps * qi;
            }
            acc += q[self.iy()] + lever * sin;
            *gk = acc;
        }
        (self.pitch(q), g)
    }

    /// Eq. 2.27: `theta_r + asin((w_f - w_r) / d)`.
    fn pitch(&self, q: &[f64]) -> f64 {
        let mut rel = 0.0;
        for (j, &diff) in self.phi_diff.iter().enumerate() {
            rel += diff * q[j];
        }
        q[self.ith()] + (rel / self.d).asin()
    }

    /// What the summary's extrema need at one instant: `(theta, lambda, [G_1, G_2])`, with
    /// `G_2 = 0` in tip-off; the same values, bit for bit, as [`System::sample`] gives.
    pub(crate) fn sample_extrema(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
    ) -> Option<(f64, [f64; 2], [f64; 2])> {
        let (lambda, g, _) = self.contact_forces(t, z, st, scratch, false)?;
        let theta = self.pitch(&z[..self.nq()]);
        let g_2 = if st.phase == Phase::TwoShoe {
            g[1]
        } else {
            0.0
        };
        Some((theta, lambda, [g[0], g_2]))
    }

    /// Everything the outputs need at one instant.
    pub(crate) fn sample(
        &self,
        t: f64,
        z: &[f64],
        st: Stage,
        scratch: &mut Scratch,
    ) -> Option<Sample> {
        let phase = st.phase;
        let (lambda, g) = self.solve_contacts(t, z, st, scratch)?;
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
            on: st.on,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The hand-derived Jacobian equals central differences of the right-hand side at an
    /// arbitrary state, in both phases, for every option that changes the equations, with and
    /// without Baumgarte terms. The right-hand side is affine in every state but `theta_r`
    /// (smooth, O(1) curvature), so central differences with step `h = 1e-4` are exact up to
    /// `h^2 ~ 1e-8` (relative) plus round-off `eps max|f| / h`; the tolerance is 1e-6 of the
    /// column's largest entry plus 100 times that round-off.
    #[test]
    fn jacobian_matches_finite_differences() {
        let variants = [
            Params::default(),
            Params {
                vehicle_form: VehicleForm::Lagrangian,
                pivot: PivotTerm::Full,
                solver: crate::params::SolverOptions {
                    baumgarte: 50.0,
                    ..Default::default()
                },
                n_v: 3,
                n_g: 4,
                thrust_offset: 0.3,
                ..Params::default()
            },
            Params::default().with_model(crate::Model::YaoZhang, crate::Rigid::True),
        ];
        // With the wind: a strong one (the aerodynamic terms as large as the others), on a
        // stable and an unstable vehicle, in both planes.
        let windy = |cp_from_nose: f64| Params {
            aero: Some(crate::Aero {
                ref_area: 0.5,
                c_n_alpha: 10.0,
                cp_from_nose,
            }),
            wind_speed: 15.0,
            wind_from: 2.0,
            heading: 0.5,
            n_v: 4,
            n_g: 3,
            ..Params::default()
        };
        let variants = variants.into_iter().map(|p| (p, Plane::Pitch)).chain([
            (windy(3.5), Plane::Pitch),
            (windy(3.5), Plane::Yaw),
            (windy(0.5), Plane::Pitch),
        ]);
        for (p, plane) in variants {
            let sys = System::new_in(&p, plane);
            let n = sys.nstates();
            let mut scratch = sys.scratch();
            // A state with every component non-zero: theta_r = 0.03 rad, theta_r' = -0.4.
            let z: Vec<f64> = (0..n)
                .map(|i| 1e-3 * ((i as f64 * 0.7).sin() + 0.3))
                .collect::<Vec<_>>();
            let mut z = z;
            z[sys.ith()] = 0.03;
            z[sys.nq() + sys.ith()] = -0.4;
            // Every set of bearing shoes a phase can have (resting shoes lift off).
            let set = |rear, front| Contacts { rear, front };
            for (phase, t, on) in [
                (Phase::TwoShoe, 0.3, set(true, true)),
                (Phase::TwoShoe, 0.3, set(true, false)),
                (Phase::TwoShoe, 0.3, set(false, true)),
                (Phase::TwoShoe, 0.3, set(false, false)),
                (Phase::TipOff, 0.6, set(true, false)),
                (Phase::TipOff, 0.6, set(false, false)),
            ] {
                let stage = Stage { phase, on };
                let mut jac = vec![0.0; n * n];
                assert!(sys.jacobian(t, &z, stage, &mut scratch, &mut jac));
                // The low-rank factors handed to the linear solver reproduce the acceleration
                // rows (round-off: 1e-12 of the column's largest entry).
                let lr = scratch.low_rank();
                let nq = sys.nq();
                // The shoes' terms, then the aerodynamic force's.
                let aero_rank = usize::from(sys.aero.is_some());
                assert_eq!(lr.rank, on.active().1 + aero_rank);
                for col in 0..n {
                    let column = &jac[col * n..(col + 1) * n];
                    let scale = column.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
                    for i in 0..nq {
                        let mut a: f64 = (0..lr.rank).map(|k| lr.b[k][i] * lr.l[k][col]).sum();
                        if col == i {
                            a += lr.dq[i];
                        }
                        if col == nq + i {
                            a += lr.dv[i];
                        }
                        assert!(
                            (column[nq + i] - a).abs() <= 1e-12 * scale,
                            "{phase} {on:?} low rank: d a_{i} / d z_{col}: {} vs {a}",
                            column[nq + i]
                        );
                    }
                }
                let mut fp = vec![0.0; n];
                let mut fm = vec![0.0; n];
                for col in 0..n {
                    let h = 1e-4 * (1.0 + z[col].abs());
                    let mut zp = z.clone();
                    zp[col] += h;
                    let mut zm = z.clone();
                    zm[col] -= h;
                    sys.rhs(t, &zp, stage, &mut scratch, &mut fp);
                    sys.rhs(t, &zm, stage, &mut scratch, &mut fm);
                    let fd: Vec<f64> = (0..n).map(|r| (fp[r] - fm[r]) / (2.0 * h)).collect();
                    let scale = fd
                        .iter()
                        .chain(&jac[col * n..(col + 1) * n])
                        .fold(1e-12_f64, |m, x| m.max(x.abs()));
                    let fmax = fp.iter().chain(&fm).fold(0.0_f64, |m, x| m.max(x.abs()));
                    let tol = 1e-6 * scale + 100.0 * f64::EPSILON * fmax / h;
                    for r in 0..n {
                        let got = jac[col * n + r];
                        assert!(
                            (got - fd[r]).abs() <= tol,
                            "{phase} {on:?} d f_{r} / d z_{col}: got {got}, finite difference {}, scale {scale}",
                            fd[r]
                        );
                    }
                }
            }
        }
    }

    /// With a wind the static start includes its normal force at rest (`zeta' = 0`, so
    /// `U = -W_x`: the head-wind component gives the force): held by the rail stop
    /// (`zeta'' = 0`, `P = 0`), the state is at rest, every acceleration of the right-hand
    /// side 0 to round-off (1e-9 of `g` for the rigid coordinates, of `omega^2 |Y|` for the
    /// modes), in both planes; and the force is there (the shoe loads differ from the
    /// windless lever rule by about `N`).
    #[test]
    fn static_equilibrium_with_wind_is_at_rest() {
        let p = Params {
            aero: Some(crate::Aero {
                ref_area: 2.0,
                c_n_alpha: 10.0,
                cp_from_nose: 3.0,
            }),
            wind_speed: 20.0,
            wind_from: 0.3,
            rail_stop: true,
            ..Params::default()
        };
        for plane in [Plane::Pitch, Plane::Yaw] {
            let sys = System::new_in(&p, plane);
            let (z, lambda) = sys.static_equilibrium().expect("converges");
            let n = sys.aero_force(0.0, &z);
            assert!(n.abs() > 10.0, "{plane:?}: a force at rest: {n} N");
            let weight = match plane {
                Plane::Pitch => p.m_v() * p.g * p.theta_e.cos(),
                Plane::Yaw => 0.0,
            };
            let sum = lambda[0] + lambda[1] + n - weight;
            assert!(sum.abs() <= 1e-9 * (weight + n.abs()), "{plane:?}: {sum} N");
            let mut scratch = sys.scratch();
            let mut dz = vec![0.0; sys.nstates()];
            assert!(sys.rhs(
                0.0,
                &z,
                Stage::captive(Phase::TwoShoe),
                &mut scratch,
                &mut dz
            ));
            let nq = sys.nq();
            for (i, a) in dz[nq..].iter().enumerate() {
                let scale = if i < sys.nv {
                    sys.veh[i].omega2 * z[i].abs()
                } else if i < sys.nv + sys.ng {
                    sys.stiff_g[i - sys.nv] * z[i].abs()
                } else {
                    p.g
                };
                assert!(
                    a.abs() <= 1e-9 * scale.max(1e-300),
                    "{plane:?}: a_{i} = {a}"
                );
            }
        }
    }

    /// Static equilibrium (Sec. 2.2, last paragraph): force balance normal to the guideway
    /// `lambda_1 + lambda_2 = m_v g cos(theta_E)` (2.15b), moment balance about the CG (2.15c
    /// with the printed pivot term), both constraints satisfied (2.15f,g) and every modal
    /// equation in static balance (2.17a,b with zero velocities and accelerations). For truly
    /// rigid bodies the shoe loads follow the lever rule `lambda_1 = W r_2 / d`,
    /// `lambda_2 = W r_1 / d` (W = 13 774 N, r_1 d = 2.5 m, r_2 d = 1.2 m: 4 467 N, 9 307 N).
    /// Tolerances: 1e-9 relative (round-off of sums over 20 modes with 1e6 stiffness ratios).
    #[test]
    fn static_equilibrium_balances_forces_and_moments() {
        for p in [
            Params::default(),
            Params::case1(),
            Params {
                pivot: PivotTerm::Full,
                vehicle_form: VehicleForm::Lagrangian,
                ..Params::default()
            },
            Params::default().with_model(crate::Model::RigidRigid, crate::Rigid::True),
        ] {
            let sys = System::new(&p);
            let (z, lambda) = sys.static_equilibrium().expect("converges");
            let weight = p.m_v() * p.g * p.theta_e.cos();
            let tol = 1e-9 * weight;
            assert!(
                (lambda[0] + lambda[1] - weight).abs() <= tol,
                "force balance: {} + {} vs {weight}",
                lambda[0],
                lambda[1]
            );
            let th = z[sys.ith()];
            let pivot = sys.pivot_moment(0.0, th.sin());
            let moment = (-p.r1_d * lambda[0] + (p.d - p.r1_d) * lambda[1]) * th.cos() + pivot;
            assert!(moment.abs() <= tol * p.d, "moment balance: {moment} N m");
            // Constraints.
            let zeta = p.zeta_r;
            let mut psi = [
                vec![ModeValue::default(); sys.ng],
                vec![ModeValue::default(); sys.ng],
            ];
            for (k, pk) in psi.iter_mut().enumerate() {
                let (s, lever) = sys.contact_geometry(k, zeta);
                sys.guide.eval_all(s, pk);
                let mut g = z[sys.iy()] + lever * th.sin();
                for (j, y) in z[..sys.nv].iter().enumerate() {
                    g += sys.phi_at(k, j).f * y;
                }
                for (ps, y) in pk.iter().zip(&z[sys.nv..sys.nv + sys.ng]) {
                    g -= ps.f * y;
                }
                assert!(g.abs() <= 1e-12, "G_{} = {g:e} m", k + 1);
            }
            // Modal balance: rho A (w^2 Ha Y + g cos Hd) = sum lambda phi and
            // (m_g/2) w_g^2 Y = -sum lambda psi.
            for (j, m) in sys.veh.iter().enumerate() {
                let lhs = p.rho_v_a_v * (sys.static_stiffness(m) * m.ha * z[j] + sys.g_cos * m.hd);
                let rhs = lambda[0] * m.at_r.f + lambda[1] * m.at_f.f;
                assert!(
                    (lhs - rhs).abs() <= 1e-9 * weight,
                    "vehicle mode {j}: {lhs} vs {rhs}"
                );
            }
            for j in 0..sys.ng {
                let w = sys.omega_g[j];
                let lhs = w * w * z[sys.nv + j] / sys.inv_mass_g;
                let rhs = -(lambda[0] * psi[0][j].f + lambda[1] * psi[1][j].f);
                assert!(
                    (lhs - rhs).abs() <= 1e-9 * weight,
                    "guideway mode {j}: {lhs} vs {rhs}"
                );
            }
            if p.rigid_vehicle && p.rigid_guideway {
                let r2 = (p.d - p.r1_d) / p.d;
                assert!((lambda[0] - weight * r2).abs() <= tol, "lever rule rear");
                assert!(
                    (lambda[1] - weight * (1.0 - r2)).abs() <= tol,
                    "lever rule front"
                );
                assert_eq!(th, 0.0, "rigid bodies on a rigid rail do not pitch");
            }
        }
    }

    /// The outputs at a constructed state equal Eqs. 2.25-2.28 and the guideway chord written
    /// out directly from the mode shapes (evaluated here through the public mode types, not
    /// the System's stored values). Exact formulas: tolerance 1e-12 relative (round-off).
    #[test]
    fn sample_outputs_follow_eqs_2_25_to_2_28() {
        use crate::modes::{FreeFreeModes, SimplySupportedModes};
        let p = Params {
            n_v: 4,
            n_g: 5,
            ..Params::default()
        };
        let sys = System::new(&p);
        let (nv, ng, nq) = (sys.nv, sys.ng, sys.nq());
        let mut z: Vec<f64> = (0..2 * nq)
            .map(|i| 1e-3 * ((i as f64 * 1.3).cos() + 0.2))
            .collect();
        z[sys.ith()] = -0.02;
        z[nq + sys.ith()] = -0.3;
        let t = 0.4;
        let (zeta, zd, _) = sys.kin.zeta(t);
        let veh = FreeFreeModes::new(p.l_v, nv, p.roots);
        let gw = SimplySupportedModes::new(p.l_g, ng);
        let (d_r, d) = (p.d_r(), p.d);
        let (d_f, d_g) = (d_r + d, d_r + p.r1_d);
        let y = |j: usize| z[j];
        let yd = |j: usize| z[nq + j];
        let sum = |f: &dyn Fn(usize) -> f64, n: usize| (0..n).map(f).sum::<f64>();
        let dphi = |j: usize| veh.eval(j, d_f).f - veh.eval(j, d_r).f;
        let dphi1 = |j: usize| veh.eval(j, d_f).d1 - veh.eval(j, d_r).d1;
        let th_r = z[sys.ith()];
        let th_r_dot = z[nq + sys.ith()];
        // Eq. 2.27.
        let rel = sum(&|j| dphi(j) * y(j), nv) / d;
        let theta = th_r + rel.asin();
        // Eq. 2.28 and the plain derivative of 2.27.
        let cos_rel = rel.asin().cos();
        let theta_dot =
            th_r_dot + sum(&|j| dphi(j) * yd(j) + zd * dphi1(j) * y(j), nv) / (d * cos_rel);
        let theta_dot_plain = th_r_dot + sum(&|j| dphi(j) * yd(j), nv) / (d * cos_rel);
        // Eqs. 2.25, 2.26 at the CG d_G = d_R + r_1 d.
        let w_cg = z[sys.iy()] + sum(&|j| veh.eval(j, d_g).f * y(j), nv);
        let w_cg_dot = z[nq + sys.iy()]
            + sum(
                &|j| veh.eval(j, d_g).f * yd(j) + zd * veh.eval(j, d_g).d1 * y(j),
                nv,
            );
        // Guideway chord between zeta and zeta + d, and its rate (contact points move at zeta').
        let dpsi = |j: usize| gw.eval(j, zeta + d).f - gw.eval(j, zeta).f;
        let dpsi1 = |j: usize| gw.eval(j, zeta + d).d1 - gw.eval(j, zeta).d1;
        let chord = sum(&|j| dpsi(j) * y(nv + j), ng) / d;
        let chord_rate = sum(&|j| dpsi(j) * yd(nv + j) + zd * dpsi1(j) * y(nv + j), ng)
            / (d * (1.0 - chord * chord).sqrt());
        let mut scratch = sys.scratch();
        let s = sys
            .sample(t, &z, Stage::captive(Phase::TwoShoe), &mut scratch)
            .unwrap();
        for (what, got, expected) in [
            ("theta (2.27)", s.theta, theta),
            ("theta_dot (2.28)", s.theta_dot, theta_dot),
            ("theta_dot_plain", s.theta_dot_plain, theta_dot_plain),
            ("w_cg (2.25)", s.w_cg, w_cg),
            ("w_cg_dot (2.26)", s.w_cg_dot, w_cg_dot),
            ("theta_guideway", s.theta_guideway, chord.asin()),
            ("theta_guideway_dot", s.theta_guideway_dot, chord_rate),
            ("zeta", s.zeta, zeta),
        ] {
            assert!(
                (got - expected).abs() <= 1e-12 * expected.abs().max(1e-6),
                "{what}: got {got}, expected {expected}"
            );
        }
        // Tip-off: the guideway formulation is undefined, lambda_2 and G_2 are zero.
        let s = sys
            .sample(t, &z, Stage::captive(Phase::TipOff), &mut scratch)
            .unwrap();
        assert!(s.theta_guideway.is_nan() && s.theta_guideway_dot.is_nan());
        assert_eq!((s.lambda_2, s.g_2), (0.0, 0.0));
    }

    /// A rigid vehicle on a rigid guideway (state `[y_r, theta_r, y_r', theta_r']`), by hand.
    /// One shoe: the front strikes (`G_2' = y' + r_2 d cos(theta) theta'`), `W = 1/m +
    /// (r_2 d cos)^2 / J`, `Lambda = -(1 + e) G_2' / W`, `y'+ = y' + Lambda / m`, `theta'+ =
    /// theta' + Lambda r_2 d cos / J`, energy lost `(1 - e^2) G_2'^2 / (2 W)` (no moving-contact
    /// term on a rigid guideway). Numbers for `m` = 1600 kg, `J` = 2133.33 kg m^2, `r_2 d` =
    /// 1.2 m, `theta` = 0.01 rad, `y'` = -0.1 m/s, `theta'` = 0.05 rad/s, `e` = 0.5 (evaluated
    /// in double precision from these formulas): `G_2'` = -0.040003 m/s, `Lambda` = 46.15970
    /// N s, `y'+` = -0.0711502 m/s, `theta'+` = 0.0759635 rad/s, 0.461632 J lost.
    /// Two shoes: the vehicle pivots on the bearing rear shoe (`y' = r_1 d cos theta'`,
    /// `theta'` = -0.02 rad/s) and the front strikes; the rear keeps `G_1' = 0`, so the
    /// vehicle turns about the rear shoe and its angular momentum about it,
    /// `I_p theta'` with `I_p = J + m (r_1 d cos)^2`, changes by the front impulse's moment
    /// `Lambda_2 d cos`: `theta'+ = -e theta'` exactly and `Lambda_2 = (1 + e) (-theta') I_p /
    /// (d cos)` = 98.37519 N s.
    #[test]
    fn impact_law_on_a_hand_computed_rigid_vehicle() {
        let p = Params {
            restitution: 0.5,
            ..Params::default().with_model(crate::Model::RigidRigid, crate::Rigid::True)
        };
        let sys = System::new(&p);
        let mut scratch = sys.scratch();
        assert_eq!(sys.nstates(), 4);
        let (m, j, e) = (1600.0, 1600.0 * 16.0 / 12.0, 0.5);
        let (r1d, r2d, d) = (2.5, 1.2, 3.7);
        let th: f64 = 0.01;
        let c = th.cos();
        let close = |got: f64, want: f64, what: &str| {
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{what}: got {got}, expected {want}"
            );
        };
        // One shoe (the front), nothing bearing.
        let (vy, w) = (-0.1, 0.05);
        let mut z = vec![0.0, th, vy, w];
        let g2 = vy + r2d * c * w;
        let wk = 1.0 / m + (r2d * c).powi(2) / j;
        let lam = -(1.0 + e) * g2 / wk;
        let front = Contacts {
            rear: false,
            front: true,
        };
        let t0 = sys.kinetic_energy(&z);
        let (imp, before) = sys
            .impulse(
                0.3,
                &mut z,
                Phase::TwoShoe,
                front,
                [0.0, -e * g2],
                &mut scratch,
            )
            .unwrap();
        close(before[1], g2, "G_2' before");
        close(imp[1], lam, "front impulse");
        close(imp[0], 0.0, "rear impulse");
        close(z[2], vy + lam / m, "y' after");
        close(z[3], w + lam * r2d * c / j, "theta' after");
        close(
            t0 - sys.kinetic_energy(&z),
            0.5 * (1.0 - e * e) * g2 * g2 / wk,
            "energy lost",
        );
        // The hand numbers (formulas above, to 1e-6 relative: printed digits).
        for (got, want, what) in [
            (g2, -0.040003, "G_2'"),
            (lam, 46.15970, "Lambda"),
            (z[2], -0.0711502, "y'+"),
            (z[3], 0.0759635, "theta'+"),
        ] {
            assert!((got / want - 1.0).abs() < 1e-6, "{what}: {got} vs {want}");
        }
        // Two shoes: pivoting on the rear, the front strikes.
        let w = -0.02;
        let mut z = vec![0.0, th, r1d * c * w, w];
        let g2 = (r1d + r2d) * c * w;
        let both = Contacts {
            rear: true,
            front: true,
        };
        let (imp, before) = sys
            .impulse(
                0.3,
                &mut z,
                Phase::TwoShoe,
                both,
                [0.0, -e * g2],
                &mut scratch,
            )
            .unwrap();
        close(before[0], 0.0, "G_1' before");
        close(z[3], -e * w, "theta' after: -e theta'");
        let i_p = j + m * (r1d * c).powi(2);
        close(
            imp[1],
            (1.0 + e) * (-w) * i_p / (d * c),
            "front impulse about the pivot",
        );
        assert!(
            (imp[1] / 98.37519 - 1.0).abs() < 1e-6,
            "Lambda_2 = {}",
            imp[1]
        );
        let after = sys.constraint_velocities(0.3, &z, Phase::TwoShoe, &mut scratch);
        close(after[0], 0.0, "G_1' after");
        close(after[1], -e * g2, "G_2' after");
    }

    /// Newton's law through the mass matrix on the elastic system (Case 3's modes, an
    /// arbitrary state, both shoes on the guideway): the impacting shoe's `G'` becomes `-e`
    /// times what it was, and the kinetic energy lost is the law's. With `Delta v = M^-1
    /// dG/dq Lambda`, `T+ - T- = Lambda u + W Lambda^2 / 2`, `u = dG/dq . v` the part of `G'`
    /// the velocities give; `G' = u + c` with `c = -sum zeta' psi_j'(s) Y^g_j` (the contact
    /// point moves along the deflected guideway). With `Lambda = -(1 + e) G'/W`:
    /// `T- - T+ = (1 - e^2) G'^2 / (2 W) - (1 + e) G' c / W` -- the classical
    /// `(1 - e^2) m_eff G'^2 / 2` plus the work of the moving contact point. `W` and `c` are
    /// evaluated here from the mode values directly, not by the code under test.
    #[test]
    fn impact_energy_loss_is_the_restitution_law() {
        let p = Params::default();
        let sys = System::new(&p);
        let mut scratch = sys.scratch();
        let n = sys.nstates();
        let nq = sys.nq();
        let (nv, ng) = (sys.nv, sys.ng);
        let base: Vec<f64> = (0..n)
            .map(|i| 1e-3 * ((i as f64 * 0.7).sin() + 0.3))
            .collect();
        let t = 0.3;
        let (zeta, zd, _) = sys.kin.zeta(t);
        for k in 0..2 {
            for e in [0.0, 0.5, 1.0] {
                let mut z = base.clone();
                z[sys.ith()] = 0.03;
                // A closing shoe.
                z[nq + sys.iy()] = -0.05;
                let th = z[sys.ith()];
                let (s, lever) = sys.contact_geometry(k, zeta);
                let mut psi = vec![ModeValue::default(); ng];
                sys.guide.eval_all(s, &mut psi);
                let mut w = 1.0 / sys.m_v + (lever * th.cos()).powi(2) / sys.j;
                let mut u = z[nq + sys.iy()] + lever * th.cos() * z[nq + sys.ith()];
                let mut c = 0.0;
                for jj in 0..nv {
                    let phi = sys.phi_at(k, jj).f;
                    w += phi * phi * sys.veh[jj].inv_mass;
                    u += phi * z[nq + jj];
                }
                for (i, ps) in psi.iter().enumerate() {
                    w += ps.f * ps.f * 2.0 / (p.rho_g_a_g * p.l_g);
                    u -= ps.f * z[nq + nv + i];
                    c -= zd * ps.d1 * z[nv + i];
                }
                let g_dot = u + c;
                assert!(g_dot < 0.0, "the shoe closes: G' = {g_dot}");
                // The moving-contact term is exercised (at e = 1 it is all of the loss).
                assert!(c.abs() > 1e-3 * g_dot.abs(), "c = {c}, G' = {g_dot}");
                let set = Contacts {
                    rear: false,
                    front: false,
                }
                .with(k, true);
                let mut target = [0.0; 2];
                target[k] = -e * g_dot;
                let t_before = sys.kinetic_energy(&z);
                let (imp, before) = sys
                    .impulse(t, &mut z, Phase::TwoShoe, set, target, &mut scratch)
                    .unwrap();
                let tol = 1e-12;
                assert!(
                    (before[k] - g_dot).abs() <= tol * g_dot.abs(),
                    "G' {} vs {g_dot}",
                    before[k]
                );
                let lam = -(1.0 + e) * g_dot / w;
                assert!(
                    (imp[k] - lam).abs() <= 1e-10 * lam.abs(),
                    "shoe {k} e {e}: impulse {} vs {lam}",
                    imp[k]
                );
                let after = sys.constraint_velocities(t, &z, Phase::TwoShoe, &mut scratch);
                assert!(
                    (after[k] + e * g_dot).abs() <= 1e-10 * g_dot.abs(),
                    "shoe {k} e {e}: G' after {} vs {}",
                    after[k],
                    -e * g_dot
                );
                let lost = t_before - sys.kinetic_energy(&z);
                let law = (1.0 - e * e) * g_dot * g_dot / (2.0 * w) - (1.0 + e) * g_dot * c / w;
                // Round-off: T ~ 1e2 J here against a loss of ~1 J; 1e-9 of T.
                assert!(
                    (lost - law).abs() <= 1e-9 * t_before,
                    "shoe {k} e {e}: energy lost {lost} J, law {law} J"
                );
            }
        }
    }
}
