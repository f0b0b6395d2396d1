//! Wind at the rail: the aerodynamic normal force on the vehicle in the pitch and the yaw
//! plane (ours, issue 25; the paper has no aerodynamics). docs/MODEL.md, "Wind at the rail",
//! derives every term; this module holds the inputs ([`Aero`]), the wind's components in the
//! launcher's planes ([`WindComponents`]) and the per-plane constants the equations use
//! ([`AeroTerms`], which `crate::model` builds). A leaf module: [`crate::params`] holds its
//! inputs, [`crate::model`] its terms.
//!
//! # The force (linear, per plane)
//! In a plane with transverse axis `y` (the pitch plane's normal to the guideway, or the yaw
//! plane's to its right), the air moves past the centre of pressure with the velocity
//! `(W_x - zeta', W_n - y_cp')` in rail axes (`W_x` the wind along the rail, `W_n` across it).
//! In the vehicle's axes, tilted by the local slope `theta_cp = theta_r + sum phi_j'(x_cp) Y_j`,
//! its component across the body is, to first order in the angles,
//! `w_n = W_n - y_cp' + U theta_cp` with `U = zeta' - W_x` the axial airspeed and
//! `y_cp' = y_r' + l_a theta_r' + sum phi_j(x_cp) Y_j'`. The normal force
//! `N = q S C_N_alpha alpha`, `q = rho U^2 / 2`, `alpha = w_n / U`, is then
//!
//! `N = (rho S C_N_alpha / 2) |U| w_n`
//!
//! acting across the body at `x_cp`, with generalised forces `N [phi_j(x_cp), 0, 1, l_a]` on
//! `[Y^v_j, Y^g, y_r, theta_r]` (the transverse velocity of the centre of pressure is the same
//! vector dotted with `q'`). It is linear in the state with time-varying coefficients; the two
//! planes decouple (their only coupling, `|V| = sqrt(U^2 + w_n^2 + w_z^2)` in place of `|U|`,
//! is of second order in the angles). At the start (`zeta' ~ 0`) `alpha` is large but the
//! force vanishes with `|U|`: the linear model neglects the cross-flow drag of the vehicle at
//! rest, which the shoes carry (docs/MODEL.md gives its size).

/// The vehicle's aerodynamics, for the normal force at its centre of pressure. Absent
/// (`Params::aero = None`, the default): no aerodynamic force at all, the paper's model.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Aero {
    /// `S`: reference area of the normal-force coefficient, m^2, > 0 (usually the body's
    /// cross-section, `pi D^2 / 4`).
    pub ref_area: f64,
    /// `C_N_alpha`: normal-force slope of the whole vehicle (body and fins), 1/rad, >= 0,
    /// referred to `ref_area` (Barrowman's method gives it; a finned sounding rocket has
    /// about 8-12).
    pub c_n_alpha: f64,
    /// `x_cp`, measured from the nose: the centre of pressure, m, in `[0, L_v]`. Behind the
    /// centre of gravity (`cp_from_nose > L_v - d_R - r_1 d`) the vehicle is statically stable
    /// (it weathercocks into the wind).
    pub cp_from_nose: f64,
}

/// Default `air_density`, kg/m^3: the ISA sea-level value.
pub const DEFAULT_AIR_DENSITY: f64 = 1.225;

/// Which plane of the launcher a [`crate::model`] system describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Plane {
    /// The guideway's vertical plane: the paper's model, gravity across the rail.
    Pitch,
    /// The plane through the rail and its horizontal normal: no gravity across the rail,
    /// the guideway's lateral bending stiffness, the crosswind.
    Yaw,
}

/// The wind's velocity in the launcher's axes, m/s: along the rail (upward positive),
/// across it in the pitch plane (away from the guideway positive) and across it in the yaw
/// plane (to the right of the heading positive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindComponents {
    /// `W_x`: along the rail, positive in the direction of motion (a tail wind).
    pub along: f64,
    /// `W_y`: across the rail in the pitch plane, positive away from the guideway.
    pub pitch: f64,
    /// `W_z`: horizontal and across the rail, positive to the right of the heading.
    pub yaw: f64,
}

impl WindComponents {
    /// The wind of `speed` (m/s) blowing from `from` (rad, clockwise from north), on a
    /// guideway at `heading` (rad) inclined at `theta_e` (rad) ([`crate::Params::wind`]). With the wind's horizontal
    /// components along the heading, `W_h = -W cos(phi - h)`, and to its right,
    /// `W_c = -W sin(phi - h)`: `W_x = W_h cos(theta_E)`, `W_y = -W_h sin(theta_E)`,
    /// `W_z = W_c`. A head wind (`wind_from = heading`, `W_h = -W`) blows down the rail
    /// (`W_x < 0`: more airspeed) and pushes the vehicle away from the guideway
    /// (`W_y = W sin(theta_E) > 0`); a wind from the left (`wind_from = heading - 90 deg`)
    /// pushes it to the right (`W_z = W`).
    pub fn new(speed: f64, from: f64, heading: f64, theta_e: f64) -> Self {
        let (s, c) = (from - heading).sin_cos();
        let w_h = -speed * c;
        let w_c = -speed * s;
        let (se, ce) = theta_e.sin_cos();
        Self {
            along: w_h * ce,
            pitch: -w_h * se,
            yaw: w_c,
        }
    }
}

/// The constants of the aerodynamic force in one plane ([`crate::model::System`]).
#[derive(Clone, Debug)]
pub(crate) struct AeroTerms {
    /// `rho S C_N_alpha / 2`, kg/m.
    pub(crate) k: f64,
    /// The wind along the rail `W_x` and across it in this plane `W_n`, m/s.
    pub(crate) w_x: f64,
    pub(crate) w_n: f64,
    /// `l_a = x_cp - x_G`: the centre of pressure ahead of the centre of gravity, m (negative
    /// behind it), along the vehicle from its rear end.
    pub(crate) lever: f64,
    /// `phi_j(x_cp)` and `phi_j'(x_cp)` of the vehicle modes.
    pub(crate) phi: Vec<f64>,
    pub(crate) slope: Vec<f64>,
}

impl AeroTerms {
    /// The axial airspeed `U = zeta' - W_x` (m/s) and the force per unit of `w_n`,
    /// `c = k |U|` (kg/s), at axial speed `zeta_dot`.
    pub(crate) fn coefficients(&self, zeta_dot: f64) -> (f64, f64) {
        let u = zeta_dot - self.w_x;
        (u, self.k * u.abs())
    }

    /// `w_n = W_n - y_cp' + U theta_cp` (m/s) at the state `(q, v)` (`nv` vehicle modes, the
    /// rigid coordinates last).
    pub(crate) fn cross_flow(&self, u: f64, q: &[f64], v: &[f64]) -> f64 {
        let nq = q.len();
        let mut y_dot = v[nq - 2] + self.lever * v[nq - 1];
        let mut slope = q[nq - 1];
        for ((&phi, &s), (&qj, &vj)) in self.phi.iter().zip(&self.slope).zip(q.iter().zip(v)) {
            y_dot += phi * vj;
            slope += s * qj;
        }
        self.w_n - y_dot + u * slope
    }
}
