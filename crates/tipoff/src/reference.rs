//! Published numbers the model is checked against, in one place, each with its source.
//!
//! Angles in degrees and rates in degrees/s, as printed.

/// One published take-off result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Published {
    /// Model label as in the paper.
    pub model: &'static str,
    /// Pitch angle at `t_R`, deg.
    pub theta_deg: f64,
    /// Pitch rate at `t_R`, deg/s.
    pub theta_dot_deg: f64,
    /// Where the number is printed.
    pub source: &'static str,
}

/// `t_F` of Case 3, s (Sec. 3.3: "The tip-off phase starts at t_F = 0.5136 s").
pub const T_F: f64 = 0.5136;
/// `t_R` of Case 3, s (Sec. 3.3: "and ends at t_R = 0.6876 s").
pub const T_R: f64 = 0.6876;
/// Geometric-convention switch times for Table 1, s (docs/MODEL.md, closed form of
/// Eqs. 2.1-2.3 with `zeta(t_F) = L_g - d`, `zeta(t_R) = L_g`).
pub const T_F_GEOMETRIC: f64 = 0.519196;
/// See [`T_F_GEOMETRIC`].
pub const T_R_GEOMETRIC: f64 = 0.691669;

/// Case 3 E.E. at `t_R` (Sec. 3.3, last paragraph; Table 1, N = 10).
pub const CASE3_EE: Published = Published {
    model: "E.E.",
    theta_deg: -2.3622,
    theta_dot_deg: -27.914,
    source: "Sec. 3.3, end-of-tip-off values",
};

/// Case 3 R.E. at `t_R` (Sec. 3.3). Not reproducible from the paper's equations (docs/MODEL.md: the
/// "guideway formulation" is never defined for the tip-off phase); reported, not asserted.
pub const CASE3_RE: Published = Published {
    model: "R.E.",
    theta_deg: -2.9886,
    theta_dot_deg: -38.181,
    source: "Sec. 3.3, end-of-tip-off values",
};

/// Case 3 R.R. at `t_R` (Sec. 3.3), the Yao & Zhang rigid model.
pub const CASE3_RR: Published = Published {
    model: "R.R.",
    theta_deg: -2.5546,
    theta_dot_deg: -30.410,
    source: "Sec. 3.3, end-of-tip-off values",
};

/// Largest R.E.-E.E. pitch-angle difference claimed in Sec. 3.3 (deg, at t = 0.6350 s).
/// docs/MODEL.md: smaller than the difference of the end values (0.6264 deg), so the paper
/// contradicts itself; informational only.
pub const CASE3_MAX_RE_EE_ANGLE_DIFF_DEG: f64 = 0.5780;

/// Largest R.E.-E.E. pitch-rate difference claimed in Sec. 3.3 (deg/s, at t = 0.6876 s);
/// informational only, as [`CASE3_MAX_RE_EE_ANGLE_DIFF_DEG`].
pub const CASE3_MAX_RE_EE_RATE_DIFF_DEG_S: f64 = 10.2670;
