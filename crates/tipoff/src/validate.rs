//! The rules of the model: [`Params::validate`], which every launch calls before any work,
//! and its checks, in steps that each assume the ones before hold.
//!
//! Above [`crate::params`] (the values checked) and [`crate::kinematics`] (the axial motion,
//! whose switch times the rules check and whose `t_R` bounds the output grid): the parameters
//! themselves know nothing of the motion they give.

use std::f64::consts::FRAC_PI_2;

use crate::kinematics::Kinematics;
use crate::param_error::{Num, ParamError};
use crate::params::{Params, TimeConvention, FRONT_SHOE_SLACK, MAX_MODES, MAX_SAMPLES};

/// `rule!(holds, field, value, "rule", format arguments...)`: unless `holds`, return from the
/// enclosing function the [`ParamError`] of `field` = `value` breaking the rule (the message is
/// formatted only then). One rule of [`Params::validate`] per invocation.
macro_rules! rule {
    ($holds:expr, $field:expr, $value:expr, $($rule:tt)+) => {{
        let holds: bool = $holds;
        if !holds {
            return Err(ParamError::new($field, $value, format!($($rule)+)));
        }
    }};
}

impl Params {
    /// Check every rule of the model; the first broken rule is returned.
    ///
    /// The rules come in steps, each assuming the ones before it hold (the geometry rules
    /// compare finite numbers, the axial motion needs a thrust above the weight): finite
    /// numbers, single-field ranges, the vehicle, the start on the guideway, the derived masses,
    /// the axial motion (which gives `t_R`), the discretisation, the solver options. What a
    /// launch refuses before it integrates, this refuses: [`crate::takeoff`] and
    /// [`crate::simulate`] start by calling it.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_finite()?;
        self.check_single_fields()?;
        self.check_vehicle()?;
        self.check_wind()?;
        self.check_start_on_guideway()?;
        self.check_derived_masses()?;
        self.check_thrust_curve()?;
        let kin = self.check_axial_motion()?;
        self.check_discretisation(&kin)?;
        self.check_solver()?;
        self.regime.validate()?;
        Ok(())
    }

    /// Every `f64` input is a finite number (the optional ones when given).
    fn check_finite(&self) -> Result<(), ParamError> {
        let s = &self.solver;
        for (field, value) in [
            ("e_v_i_v", Some(self.e_v_i_v)),
            ("rho_v_a_v", Some(self.rho_v_a_v)),
            ("xi_v", Some(self.xi_v)),
            ("l_v", Some(self.l_v)),
            ("e_g_i_g", Some(self.e_g_i_g)),
            ("rho_g_a_g", Some(self.rho_g_a_g)),
            ("xi_g", Some(self.xi_g)),
            ("l_g", Some(self.l_g)),
            ("theta_e", Some(self.theta_e)),
            ("d", Some(self.d)),
            ("r1_d", Some(self.r1_d)),
            ("zeta_r", Some(self.zeta_r)),
            ("t_b", Some(self.t_b)),
            ("p_max", Some(self.p_max)),
            ("thrust_scale", Some(self.thrust_scale)),
            ("heading", Some(self.heading)),
            ("thrust_offset", Some(self.thrust_offset)),
            ("restitution", Some(self.restitution)),
            ("wind_speed", Some(self.wind_speed)),
            ("wind_from", Some(self.wind_from)),
            ("air_density", Some(self.air_density)),
            ("e_g_i_g_lateral", self.e_g_i_g_lateral),
            ("aero.ref_area", self.aero.map(|a| a.ref_area)),
            ("aero.c_n_alpha", self.aero.map(|a| a.c_n_alpha)),
            ("aero.cp_from_nose", self.aero.map(|a| a.cp_from_nose)),
            ("d_r", self.d_r),
            ("j", self.j),
            ("zeta_f", self.zeta_f),
            ("g", Some(self.g)),
            ("output_dt", Some(self.output_dt)),
            ("solver.rtol", Some(s.rtol)),
            ("solver.atol", Some(s.atol)),
            ("solver.baumgarte", Some(s.baumgarte)),
            ("solver.damped_mode_horizon", Some(s.damped_mode_horizon)),
            ("solver.chatter_speed", Some(s.chatter_speed)),
        ] {
            if let Some(v) = value {
                rule!(v.is_finite(), field, v, "must be a finite number");
            }
        }
        Ok(())
    }

    /// The rules of one field each: positive quantities, damping ratios, inclination, gravity.
    /// The rigidity and damping of a truly rigid body are ignored.
    #[rustfmt::skip]
    fn check_single_fields(&self) -> Result<(), ParamError> {
        let (rigid_v, rigid_g) = (self.rigid_vehicle, self.rigid_guideway);
        for (field, v, ignored, what) in [
            ("e_v_i_v", self.e_v_i_v, rigid_v, "flexural rigidity"),
            ("rho_v_a_v", self.rho_v_a_v, false, "mass per unit length"),
            ("l_v", self.l_v, false, "length"),
            ("e_g_i_g", self.e_g_i_g, rigid_g, "flexural rigidity"),
            ("rho_g_a_g", self.rho_g_a_g, false, "mass per unit length"),
            ("l_g", self.l_g, false, "length"),
            ("d", self.d, false, "shoe spacing"),
            ("t_b", self.t_b, false, "thrust build-up time"),
            ("p_max", self.p_max, false, "thrust"),
            ("thrust_scale", self.thrust_scale, false, "thrust factor"),
        ] {
            rule!(ignored || v > 0.0, field, v, "a {what} must be > 0");
        }
        for (field, v, ignored) in [("xi_v", self.xi_v, rigid_v), ("xi_g", self.xi_g, rigid_g)] {
            rule!(ignored || (0.0..1.0).contains(&v), field, v,
                  "a damping ratio must lie in [0, 1) (underdamped modes)");
        }
        let (theta_e, g) = (self.theta_e, self.g);
        rule!((0.0..FRAC_PI_2).contains(&theta_e), "theta_e", theta_e,
              "the inclination must lie in [0, pi/2) rad");
        rule!(g >= 0.0, "g", g, "gravity must be >= 0");
        let heading = self.heading;
        rule!((0.0..std::f64::consts::TAU).contains(&heading), "heading", heading,
              "the heading must lie in [0, 2 pi) rad (clockwise from north)");
        let e = self.restitution;
        rule!((0.0..=1.0).contains(&e), "restitution", e,
              "a coefficient of restitution must lie in [0, 1] (0 plastic, 1 elastic)");
        Ok(())
    }

    /// The thrust curve, if any: enough points, from `t = 0`, times increasing, thrusts finite
    /// and `>= 0` (each rule names the point, counted from 0).
    #[rustfmt::skip]
    fn check_thrust_curve(&self) -> Result<(), ParamError> {
        let Some(curve) = &self.thrust_curve else { return Ok(()) };
        let pts = &curve.points;
        rule!(pts.len() >= 2, "thrust_curve", pts.len(),
              "a thrust curve needs at least 2 points (it has {})", pts.len());
        for (i, &[t, f]) in pts.iter().enumerate() {
            rule!(t.is_finite(), "thrust_curve", t, "point {i}: the time must be a finite number");
            rule!(f.is_finite(), "thrust_curve", f,
                  "point {i}: the thrust must be a finite number");
            rule!(f >= 0.0, "thrust_curve", f, "point {i}: the thrust must be >= 0 N");
            if i == 0 {
                rule!(t == 0.0, "thrust_curve", t, "point 0: the curve must start at t = 0 s");
            } else {
                let before = pts[i - 1][0];
                rule!(t > before, "thrust_curve", t,
                      "point {i}: times must increase (after t = {} s at point {})",
                      Num(before), i - 1);
            }
        }
        Ok(())
    }

    /// The vehicle: both shoes on it (at its ends at most, [`FRONT_SHOE_SLACK`]), the centre of
    /// gravity between them, a positive pitch inertia.
    #[rustfmt::skip]
    fn check_vehicle(&self) -> Result<(), ParamError> {
        let (l_v, d, d_r, r1_d, j) = (self.l_v, self.d, self.d_r(), self.r1_d, self.j());
        let (d_f, slack) = (d_r + d, FRONT_SHOE_SLACK * l_v);
        rule!(d <= l_v, "d", d, "the shoe spacing must be <= l_v = {}", Num(l_v));
        rule!(d_r >= 0.0, "d_r", d_r, "the rear shoe must be on the vehicle (d_r >= 0)");
        rule!(d_f - l_v <= slack, "d_r", d_r,
              "the front shoe must be on the vehicle (d_r + d = {} must be <= l_v = {}, up to \
               round-off 2 eps l_v = {})", Num(d_f), Num(l_v), Num(slack));
        rule!((0.0..=d).contains(&r1_d), "r1_d", r1_d,
              "the centre of gravity must lie between the shoes (0 <= r1_d <= d = {})", Num(d));
        rule!(j > 0.0, "j", j, "the pitch inertia must be > 0");
        Ok(())
    }

    /// The wind and the aerodynamics: a speed `>= 0` from a direction in [0, 2 pi), a density
    /// `>= 0`, a positive lateral stiffness; a positive reference area, a normal-force slope
    /// `>= 0` and the centre of pressure on the vehicle; a wind only with aerodynamics to act
    /// through.
    #[rustfmt::skip]
    fn check_wind(&self) -> Result<(), ParamError> {
        let (w, from, rho) = (self.wind_speed, self.wind_from, self.air_density);
        rule!(w >= 0.0, "wind_speed", w, "a wind speed must be >= 0 m/s");
        rule!((0.0..std::f64::consts::TAU).contains(&from), "wind_from", from,
              "the wind's direction must lie in [0, 2 pi) rad (where it blows from, clockwise \
               from north)");
        rule!(rho >= 0.0, "air_density", rho, "an air density must be >= 0 kg/m^3");
        if let Some(ei) = self.e_g_i_g_lateral {
            rule!(self.rigid_guideway || ei > 0.0, "e_g_i_g_lateral", ei,
                  "a flexural rigidity must be > 0");
        }
        let Some(a) = self.aero else {
            rule!(w == 0.0, "wind_speed", w,
                  "a wind needs the vehicle's aerodynamics to act through (set aero.ref_area, \
                   aero.c_n_alpha and aero.cp_from_nose)");
            return Ok(());
        };
        rule!(a.ref_area > 0.0, "aero.ref_area", a.ref_area, "a reference area must be > 0 m^2");
        rule!(a.c_n_alpha >= 0.0, "aero.c_n_alpha", a.c_n_alpha,
              "a normal-force slope must be >= 0 1/rad");
        rule!((0.0..=self.l_v).contains(&a.cp_from_nose), "aero.cp_from_nose", a.cp_from_nose,
              "the centre of pressure must lie on the vehicle (0 <= aero.cp_from_nose <= l_v = \
               {})", Num(self.l_v));
        Ok(())
    }

    /// The start: both shoes on the guideway, `zeta_F` (if given) as the geometry gives it.
    #[rustfmt::skip]
    fn check_start_on_guideway(&self) -> Result<(), ParamError> {
        let (zeta_r, d, l_g) = (self.zeta_r, self.d, self.l_g);
        rule!(zeta_r >= 0.0, "zeta_r", zeta_r,
              "the rear shoe must start on the guideway (zeta_r >= 0)");
        rule!(zeta_r + d < l_g, "zeta_r", zeta_r,
              "both shoes must start on the guideway (zeta_r + d = {} must be < l_g = {})",
              Num(zeta_r + d), Num(l_g));
        if let Some(zeta_f) = self.zeta_f {
            let expected = l_g - d - zeta_r;
            rule!((zeta_f - expected).abs() <= 1e-9 * l_g.max(1.0), "zeta_f", zeta_f,
                  "must equal l_g - d - zeta_r = {} (Fig. 1 geometry); leave it unset to derive \
                   it", Num(expected));
        }
        Ok(())
    }

    /// The masses and the pitch inertia derived from the inputs are finite.
    #[rustfmt::skip]
    fn check_derived_masses(&self) -> Result<(), ParamError> {
        for (field, value, derived) in [
            ("rho_v_a_v", self.rho_v_a_v, self.m_v()),
            ("rho_g_a_g", self.rho_g_a_g, self.m_g()),
            ("j", self.j(), self.j()),
        ] {
            rule!(derived.is_finite(), field, value,
                  "the derived mass or inertia overflows (not finite)");
        }
        Ok(())
    }

    /// The axial motion (module [`crate::kinematics`]): the thrust lifts the vehicle off, the
    /// release point lies ahead of the start, the switch times exist, the vehicle does not
    /// slide off the guideway's lower end while the thrust builds up. Returns the kinematics.
    #[rustfmt::skip]
    fn check_axial_motion(&self) -> Result<Kinematics, ParamError> {
        let (p_max, zeta_r, zeta_f) = (self.p_max, self.zeta_r, self.zeta_f());
        let weight_along = self.m_v() * self.g * self.theta_e.sin();
        let scale = self.thrust_scale;
        // The field that sets the thrust: the curve, or the ramp's plateau.
        let (field, peak) = match &self.thrust_curve {
            Some(c) => ("thrust_curve", c.points.iter().map(|p| p[1]).fold(0.0, f64::max)),
            None => ("p_max", p_max),
        };
        // Not `peak > weight_along`: a NaN weight (m_v g overflowing, times sin 0) passes.
        let too_weak = peak * scale <= weight_along;
        let scaled = if scale == 1.0 { String::new() } else {
            format!(" (times thrust_scale = {}: {} N)", Num(scale), Num(peak * scale))
        };
        let what = if self.thrust_curve.is_some() { "the thrust curve's peak" } else { "the thrust" };
        rule!(!too_weak, field, peak,
              "{what}{scaled} must exceed the weight component along the guideway m_v g \
               sin(theta_e) = {} N, or the vehicle never leaves", Num(weight_along));
        rule!(self.times != TimeConvention::Paper || zeta_f > zeta_r, "zeta_f", zeta_f,
              "with times = paper the release point zeta(t_F) = zeta_f must lie ahead of the \
               start zeta_r = {} (Eq. 2.4)", Num(zeta_r));
        let kin = Kinematics::new(self);
        let (t_f, t_r, min_zeta) = (kin.t_f(), kin.t_r(), kin.min_zeta());
        if let (Some(c), Some(end)) = (&self.thrust_curve, kin.burnout()) {
            let stuck = !(t_f.is_finite() && t_r.is_finite());
            let (zeta, zeta_dot, _) = kin.zeta(end);
            rule!(!stuck, "thrust_curve", end,
                  "the motor burns out at t = {} s (the curve's last point, {} points) with the \
                   vehicle at zeta = {} m, moving at {} m/s: it stops on the rail before {} \
                   (a burnt-out vehicle coasts; this one does not get off)", Num(end),
                  c.points.len(), Num(zeta), Num(zeta_dot),
                  if t_f.is_finite() { "the rear shoe leaves (t_R)" } else { "the front shoe leaves (t_F)" });
        }
        rule!(t_f.is_finite() && t_r.is_finite() && t_r > t_f, field, peak,
              "gives no valid switch times (t_F = {}, t_R = {})", Num(t_f), Num(t_r));
        let slid_off = min_zeta < 0.0; // (a NaN min_zeta passes)
        rule!(!slid_off, "zeta_r", zeta_r,
              "the vehicle slides back {} m while the thrust builds up, off the guideway's \
               lower end; zeta_r must exceed that", Num(zeta_r - min_zeta));
        Ok(kin)
    }

    /// The discretisation: the mode counts, the output grid up to `t_R` (of `kin`).
    #[rustfmt::skip]
    fn check_discretisation(&self, kin: &Kinematics) -> Result<(), ParamError> {
        for (field, n, rigid, flag) in [
            ("n_v", self.n_v, self.rigid_vehicle, "rigid_vehicle"),
            ("n_g", self.n_g, self.rigid_guideway, "rigid_guideway"),
        ] {
            rule!(rigid || n >= 1, field, n,
                  "an elastic body needs at least 1 mode; for a truly rigid body set {flag} = \
                   true");
            rule!(rigid || n <= MAX_MODES, field, n, "at most {MAX_MODES} modes are supported");
        }
        let (dt, t_r) = (self.output_dt, kin.t_r());
        // The grid t_i = i dt up to t_R plus t_F and t_R: what `simulate` reserves room for.
        let samples = (t_r / dt).ceil() + 3.0;
        rule!(dt > 0.0, "output_dt", dt, "the output spacing must be > 0");
        rule!(samples <= MAX_SAMPLES as f64, "output_dt", dt,
              "gives {} samples up to t_R = {} s; at most {MAX_SAMPLES} are allowed",
              Num(samples), Num(t_r));
        Ok(())
    }

    /// The integrator settings ([`crate::SolverOptions`]).
    #[rustfmt::skip]
    fn check_solver(&self) -> Result<(), ParamError> {
        let s = &self.solver;
        let (rtol, atol, rate, horizon) = (s.rtol, s.atol, s.baumgarte, s.damped_mode_horizon);
        rule!(rtol > 0.0 && rtol < 1.0, "solver.rtol", rtol,
              "the relative tolerance must lie in (0, 1)");
        rule!(rtol >= 1e-13, "solver.rtol", rtol,
              "the relative tolerance must be >= 1e-13 (below it round-off dominates)");
        rule!(atol > 0.0, "solver.atol", atol, "the absolute tolerance must be > 0");
        rule!(s.max_steps >= 1, "solver.max_steps", s.max_steps, "the step budget must be >= 1");
        rule!(rate >= 0.0, "solver.baumgarte", rate, "the stabilisation rate must be >= 0");
        rule!(horizon >= 0.0, "solver.damped_mode_horizon", horizon,
              "the horizon must be >= 0 (0 disables per-mode tolerances)");
        let chatter = s.chatter_speed;
        rule!(chatter >= 0.0, "solver.chatter_speed", chatter,
              "the chattering speed must be >= 0 m/s (0: every impact resolved; with restitution > 0 the bounces then never end and the event cap ends the launch)");
        Ok(())
    }
}
