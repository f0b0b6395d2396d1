//! The numbers of a take-off [`Summary`], named once: [`FIELDS`].
//!
//! The one list of them. The regime's finite-output check reports the first non-finite one by
//! its name ([`crate::regime::Detail::Output`], e.g. `"theta at t_R"`, `"max drift"`), tests
//! compare summaries field by field with [`Summary::fields`], and a study's output catalogue
//! (`tipoff_study::outputs`) reads its summary columns from these fields, converting the
//! angles to degrees.

use crate::output::{Sample, Summary};

/// The SI unit of a [`Field`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    /// An angle, rad.
    Rad,
    /// An angular rate, rad/s.
    RadPerS,
    /// A length, m.
    M,
    /// A speed, m/s.
    MPerS,
    /// A force, N.
    N,
    /// A time, s.
    S,
}

impl Unit {
    /// The unit's symbol (`rad`, `rad/s`, `m`, `m/s`, `N`, `s`).
    pub const fn symbol(self) -> &'static str {
        match self {
            Unit::Rad => "rad",
            Unit::RadPerS => "rad/s",
            Unit::M => "m",
            Unit::MPerS => "m/s",
            Unit::N => "N",
            Unit::S => "s",
        }
    }

    /// True for an angle or an angular rate (a catalogue shows these in degrees).
    pub const fn is_angular(self) -> bool {
        matches!(self, Unit::Rad | Unit::RadPerS)
    }
}

/// One number of a [`Summary`]: its name, its SI unit and how to read it.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    /// The name, e.g. `"theta_dot at t_R"`.
    pub name: &'static str,
    /// The SI unit of [`Field::of`].
    pub unit: Unit,
    get: fn(&Summary) -> f64,
}

impl Field {
    /// The field's value in `s`, in [`Field::unit`].
    pub fn of(&self, s: &Summary) -> f64 {
        (self.get)(s)
    }
}

impl PartialEq for Field {
    /// Fields are equal when their names are (each name is in [`FIELDS`] once).
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
    }
}

/// A field of the response at `t_F` (`at_t_f`) or `t_R` (`at_t_r`).
macro_rules! at {
    ($name:literal, $unit:ident, $at:ident . $f:ident) => {
        Field {
            name: $name,
            unit: Unit::$unit,
            get: |s: &Summary| -> f64 {
                let x: &Sample = &s.$at;
                x.$f
            },
        }
    };
}

/// A field of the summary itself.
macro_rules! own {
    ($name:literal, $unit:ident, $($path:tt)+) => {
        Field {
            name: $name,
            unit: Unit::$unit,
            get: |s: &Summary| -> f64 { s.$($path)+ },
        }
    };
}

/// Pitch angle at `t_F`, vehicle formulation (Eq. 2.27).
pub const THETA_T_F: Field = at!("theta at t_F", Rad, at_t_f.theta);
/// Pitch rate at `t_F`, Eq. 2.28 as printed.
pub const THETA_DOT_T_F: Field = at!("theta_dot at t_F", RadPerS, at_t_f.theta_dot);
/// Pitch rate at `t_F`, the plain time derivative of Eq. 2.27.
pub const THETA_DOT_PLAIN_T_F: Field =
    at!("theta_dot_plain at t_F", RadPerS, at_t_f.theta_dot_plain);
/// Rigid-body pitch `theta_r` at `t_F`.
pub const THETA_R_T_F: Field = at!("theta_r at t_F", Rad, at_t_f.theta_r);
/// Rigid-body pitch rate at `t_F`.
pub const THETA_R_DOT_T_F: Field = at!("theta_r_dot at t_F", RadPerS, at_t_f.theta_r_dot);
/// Transverse displacement of the CG at `t_F` (Eq. 2.25).
pub const W_CG_T_F: Field = at!("w_cg at t_F", M, at_t_f.w_cg);
/// Transverse velocity of the CG at `t_F` (Eq. 2.26).
pub const W_CG_DOT_T_F: Field = at!("w_cg_dot at t_F", MPerS, at_t_f.w_cg_dot);
/// Rear-shoe force at `t_F`.
pub const LAMBDA_1_T_F: Field = at!("lambda_1 at t_F", N, at_t_f.lambda_1);
/// Front-shoe force at `t_F`.
pub const LAMBDA_2_T_F: Field = at!("lambda_2 at t_F", N, at_t_f.lambda_2);
/// Axial speed `zeta'` at `t_F`.
pub const ZETA_DOT_T_F: Field = at!("zeta_dot at t_F", MPerS, at_t_f.zeta_dot);
/// Pitch angle at `t_F`, guideway formulation (the chord between the shoes).
pub const THETA_GUIDEWAY_T_F: Field = at!("theta_guideway at t_F", Rad, at_t_f.theta_guideway);
/// Rate of the guideway-formulation pitch angle at `t_F`.
pub const THETA_GUIDEWAY_DOT_T_F: Field = at!(
    "theta_guideway_dot at t_F",
    RadPerS,
    at_t_f.theta_guideway_dot
);
/// Pitch angle at take-off `t_R`, vehicle formulation (Eq. 2.27).
pub const THETA_T_R: Field = at!("theta at t_R", Rad, at_t_r.theta);
/// Pitch rate at take-off, Eq. 2.28 as printed.
pub const THETA_DOT_T_R: Field = at!("theta_dot at t_R", RadPerS, at_t_r.theta_dot);
/// Pitch rate at take-off, the plain time derivative of Eq. 2.27.
pub const THETA_DOT_PLAIN_T_R: Field =
    at!("theta_dot_plain at t_R", RadPerS, at_t_r.theta_dot_plain);
/// Rigid-body pitch `theta_r` at take-off.
pub const THETA_R_T_R: Field = at!("theta_r at t_R", Rad, at_t_r.theta_r);
/// Rigid-body pitch rate at take-off.
pub const THETA_R_DOT_T_R: Field = at!("theta_r_dot at t_R", RadPerS, at_t_r.theta_r_dot);
/// Transverse displacement of the CG at take-off (Eq. 2.25).
pub const W_CG_T_R: Field = at!("w_cg at t_R", M, at_t_r.w_cg);
/// Transverse velocity of the CG at take-off (Eq. 2.26).
pub const W_CG_DOT_T_R: Field = at!("w_cg_dot at t_R", MPerS, at_t_r.w_cg_dot);
/// Rear-shoe force at take-off.
pub const LAMBDA_1_T_R: Field = at!("lambda_1 at t_R", N, at_t_r.lambda_1);
/// Front-shoe force at take-off (zero: the front shoe has left).
pub const LAMBDA_2_T_R: Field = at!("lambda_2 at t_R", N, at_t_r.lambda_2);
/// Axial speed `zeta'` at take-off.
pub const ZETA_DOT_T_R: Field = at!("zeta_dot at t_R", MPerS, at_t_r.zeta_dot);
/// End of the two-shoe phase `t_F`.
pub const T_F: Field = own!("t_F", S, t_f);
/// Take-off time `t_R`.
pub const T_R: Field = own!("t_R", S, t_r);
/// Largest `|theta|` over the launch.
pub const MAX_ABS_THETA: Field = own!("max |theta|", Rad, max_abs_theta.value);
/// Smallest rear-shoe force.
pub const MIN_LAMBDA_1: Field = own!("min lambda_1", N, min_lambda_1.value);
/// Largest rear-shoe force.
pub const MAX_LAMBDA_1: Field = own!("max lambda_1", N, max_lambda_1.value);
/// Smallest front-shoe force over the two-shoe phase.
pub const MIN_LAMBDA_2: Field = own!("min lambda_2", N, min_lambda_2.value);
/// Largest front-shoe force over the two-shoe phase.
pub const MAX_LAMBDA_2: Field = own!("max lambda_2", N, max_lambda_2.value);
/// Largest constraint residual `max(|G_1|, |G_2|)`.
pub const MAX_DRIFT: Field = own!("max drift", M, max_drift);

/// Every number of a summary that must be finite, in a fixed order (30 of them): the response
/// at `t_F` (every number of [`Sample`] but its time, `zeta` and the constraint values `g_1`,
/// `g_2`), the same at `t_R` less the guideway-formulation pitch and its rate (NaN in tip-off
/// by design), then `t_F`, `t_R`, the values of the extrema and the drift. Integrator
/// statistics and the contact log are not among them.
pub const FIELDS: [Field; 30] = [
    THETA_T_F,
    THETA_DOT_T_F,
    THETA_DOT_PLAIN_T_F,
    THETA_R_T_F,
    THETA_R_DOT_T_F,
    W_CG_T_F,
    W_CG_DOT_T_F,
    LAMBDA_1_T_F,
    LAMBDA_2_T_F,
    ZETA_DOT_T_F,
    THETA_GUIDEWAY_T_F,
    THETA_GUIDEWAY_DOT_T_F,
    THETA_T_R,
    THETA_DOT_T_R,
    THETA_DOT_PLAIN_T_R,
    THETA_R_T_R,
    THETA_R_DOT_T_R,
    W_CG_T_R,
    W_CG_DOT_T_R,
    LAMBDA_1_T_R,
    LAMBDA_2_T_R,
    ZETA_DOT_T_R,
    T_F,
    T_R,
    MAX_ABS_THETA,
    MIN_LAMBDA_1,
    MAX_LAMBDA_1,
    MIN_LAMBDA_2,
    MAX_LAMBDA_2,
    MAX_DRIFT,
];

impl Summary {
    /// Every field of [`FIELDS`] with its value in this summary, in that order.
    pub fn fields(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        FIELDS.iter().map(move |f| (f.name, f.of(self)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique() {
        for (i, f) in FIELDS.iter().enumerate() {
            assert!(FIELDS[..i].iter().all(|g| g.name != f.name), "{}", f.name);
        }
    }

    /// Each field reads the member its name says: on a launch every `at_t_f`/`at_t_r` field
    /// equals the sample member spelled in its name.
    #[test]
    fn each_field_reads_its_member() {
        let s = crate::takeoff(&crate::Params::case3()).unwrap();
        let (a, b) = (&s.at_t_f, &s.at_t_r);
        let by_hand = [
            a.theta,
            a.theta_dot,
            a.theta_dot_plain,
            a.theta_r,
            a.theta_r_dot,
            a.w_cg,
            a.w_cg_dot,
            a.lambda_1,
            a.lambda_2,
            a.zeta_dot,
            a.theta_guideway,
            a.theta_guideway_dot,
            b.theta,
            b.theta_dot,
            b.theta_dot_plain,
            b.theta_r,
            b.theta_r_dot,
            b.w_cg,
            b.w_cg_dot,
            b.lambda_1,
            b.lambda_2,
            b.zeta_dot,
            s.t_f,
            s.t_r,
            s.max_abs_theta.value,
            s.min_lambda_1.value,
            s.max_lambda_1.value,
            s.min_lambda_2.value,
            s.max_lambda_2.value,
            s.max_drift,
        ];
        for ((name, got), want) in s.fields().zip(by_hand) {
            assert_eq!(got.to_bits(), want.to_bits(), "{name}: {got} vs {want}");
        }
    }
}
