//! Display labels: our names (table columns `theta_dot_deg`, axes `mass_ratio`, parameters
//! `e_v_i_v`) and free text (output descriptions, study names) typeset as a reader expects:
//! Greek letters, subscripts, primes and powers of ten, never a literal underscore.
//!
//! The result is *markup*: `_{...}` is a subscript, which [`super::rich`] draws smaller and
//! lowered (Unicode has no subscript capitals, and `t_R`, `t_F`, `E_g` need them); everything
//! else is literal text. [`markdown`] turns the markup into `<sub>` for `REPRODUCTION.md`.
//! Every glyph used here (θ λ ρ ζ ξ ψ φ α ω ′ × ² ³ ⁰-⁹ ⁻ |) is in the embedded DejaVu Sans.

/// The display label of one of our names (a table column, an axis or a parameter), without
/// its unit; names we have no entry for go through [`typeset`].
pub fn label(name: &str) -> String {
    let fixed = match name {
        // Axes and parameters.
        "mass_ratio" => "mass ratio M_{r} = m_{v}/m_{g}",
        "rigidity_ratio" => "rigidity ratio R_{r} = E_{v}I_{v}/(E_{g}I_{g})",
        "l_g" => "guideway length L_{g}",
        "l_v" => "vehicle length L_{v}",
        "d" => "shoe distance d",
        "d_r" => "rear overhang d_{R}",
        "r1_d" => "rear shoe to CG r_{1}d",
        "e_v_i_v" => "vehicle rigidity E_{v}I_{v}",
        "e_g_i_g" => "guideway rigidity E_{g}I_{g}",
        "rho_v_a_v" => "vehicle mass per length ρ_{v}A_{v}",
        "rho_g_a_g" => "guideway mass per length ρ_{g}A_{g}",
        "xi_v" => "vehicle damping ratio ξ_{v}",
        "xi_g" => "guideway damping ratio ξ_{g}",
        "theta_e" => "elevation θ_{E}",
        "zeta_r" => "start position ζ_{R}",
        "p_max" => "thrust P_{max}",
        "t_b" => "thrust ramp time t_{b}",
        "n_v" => "vehicle modes N_{v}",
        "n_g" => "guideway modes N_{g}",
        "j" => "pitch inertia J",
        "g" => "gravity g",
        // Table outputs (the study engine's output catalogue).
        "t_f" => "end of the two-shoe phase t_{F}",
        "t_r" => "take-off time t_{R}",
        "theta_deg" => "take-off pitch angle θ(t_{R})",
        "theta_dot_deg" => "take-off pitch rate θ′(t_{R})",
        "theta_dot_plain_deg" => "take-off pitch rate dθ/dt at t_{R}",
        "theta_r_deg" => "rigid-body pitch θ_{r}(t_{R})",
        "theta_r_dot_deg" => "rigid-body pitch rate θ′_{r}(t_{R})",
        "theta_t_f_deg" => "pitch angle θ(t_{F})",
        "theta_dot_t_f_deg" => "pitch rate θ′(t_{F})",
        "theta_guideway_t_f_deg" => "guideway-formulation pitch angle at t_{F}",
        "theta_guideway_dot_t_f_deg" => "guideway-formulation pitch rate at t_{F}",
        "speed_t_f" => "axial speed ζ′(t_{F})",
        "speed_t_r" => "take-off speed ζ′(t_{R})",
        "w_cg_t_r" => "CG displacement w_{cg}(t_{R})",
        "w_cg_dot_t_r" => "CG velocity w′_{cg}(t_{R})",
        "min_lambda_1" => "smallest rear-shoe force min λ_{1}",
        "min_lambda_2" => "smallest front-shoe force min λ_{2}",
        "max_abs_theta_deg" => "largest pitch angle max |θ|",
        "t_max_abs_theta" => "time of the largest |θ|",
        "max_drift" => "largest constraint residual",
        "steps" => "accepted steps",
        "x_enu_t_r" => "CG east x_{E}(t_{R})",
        "y_enu_t_r" => "CG north y_{N}(t_{R})",
        "z_enu_t_r" => "CG height z_{U}(t_{R})",
        "vx_enu_t_r" => "CG velocity east v_{E}(t_{R})",
        "vy_enu_t_r" => "CG velocity north v_{N}(t_{R})",
        "vz_enu_t_r" => "CG velocity up v_{U}(t_{R})",
        "cg_speed_t_r" => "CG speed |v|(t_{R})",
        "attitude_deg_t_r" => "attitude θ_{E} + θ_{r}(t_{R})",
        "lift_offs" => "lift-offs of resting shoes",
        "impacts" => "impacts of resting shoes",
        "t_first_lift_off" => "time of the first lift-off",
        "max_gap" => "largest shoe gap",
        "max_impact_impulse" => "largest impact impulse",
        "time_off_rear" => "time the rear shoe is off",
        "time_off_front" => "time the front shoe is off",
        // The wind at the rail.
        "wind_speed" => "wind speed W",
        "wind_from" => "wind direction (from)",
        "air_density" => "air density ρ",
        "e_g_i_g_lateral" => "lateral guideway rigidity E_{g}I_{g}",
        "psi_deg" => "take-off yaw angle ψ(t_{R})",
        "psi_dot_deg" => "take-off yaw rate ψ′(t_{R})",
        "max_abs_psi_deg" => "largest yaw angle max |ψ|",
        "aoa_t_r_deg" => "angle of attack α(t_{R})",
        "aoa_pitch_t_r_deg" => "angle of attack α(t_{R}), pitch plane",
        "aoa_yaw_t_r_deg" => "angle of attack α(t_{R}), yaw plane",
        "airspeed_t_r" => "airspeed U(t_{R})",
        "normal_force_pitch_t_r" => "normal force N(t_{R}), pitch plane",
        "normal_force_yaw_t_r" => "normal force N(t_{R}), yaw plane",
        "min_lateral_1" => "smallest lateral rear-shoe force",
        "max_lateral_1" => "largest lateral rear-shoe force",
        "min_lateral_2" => "smallest lateral front-shoe force",
        "max_lateral_2" => "largest lateral front-shoe force",
        // Parameters of resting shoes.
        "restitution" => "restitution e",
        "thrust_offset" => "thrust-line offset e_{P}",
        "shoes" => "shoes",
        // History columns (sweep launch).
        "lambda_1_n" => "rear-shoe force λ_{1}",
        "lambda_2_n" => "front-shoe force λ_{2}",
        _ => return typeset(name),
    };
    fixed.to_string()
}

/// `label (unit)`, the unit typeset (`N m^2` -> `N m²`); dimensionless (`""`, `"-"`): the label
/// alone.
pub fn with_unit(label: &str, unit: &str) -> String {
    match unit.trim() {
        "" | "-" => label.to_string(),
        u => format!("{label} ({})", unit_text(u)),
    }
}

fn unit_text(u: &str) -> String {
    u.replace("^2", "²").replace("^3", "³").replace("^-1", "⁻¹")
}

/// A Greek letter's name, as our names spell it.
fn greek(w: &str) -> Option<&'static str> {
    Some(match w {
        "theta" => "θ",
        "lambda" => "λ",
        "rho" => "ρ",
        "zeta" => "ζ",
        "xi" => "ξ",
        "psi" => "ψ",
        "phi" => "φ",
        "alpha" => "α",
        "omega" => "ω",
        _ => return None,
    })
}

/// A word that can carry a subscript: a Greek name or a one- or two-letter symbol.
fn symbol(w: &str) -> Option<String> {
    if let Some(g) = greek(w) {
        return Some(g.to_string());
    }
    let short = (1..=2).contains(&w.chars().count())
        && w.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
        && w.chars().all(|c| c.is_ascii_alphanumeric());
    short.then(|| w.to_string())
}

/// One identifier-like word (letters, digits, `_`): `theta` -> θ, `t_R` -> t_{R}, `t_f` ->
/// t_{F} (the paper's switch times), `lambda_1` -> λ_{1}, `guideway_length` -> "guideway
/// length". Returns the text and whether it became a symbol (so a following `'` is a prime).
fn word(w: &str) -> (String, bool) {
    let parts: Vec<&str> = w.split('_').filter(|p| !p.is_empty()).collect();
    let mut out: Vec<String> = Vec::new();
    let mut is_symbol = false;
    let mut i = 0;
    while i < parts.len() {
        let p = parts[i];
        let sub = parts.get(i + 1).filter(|s| {
            (1..=3).contains(&s.chars().count()) && s.chars().all(|c| c.is_ascii_alphanumeric())
        });
        match (symbol(p), sub) {
            (Some(base), Some(&s)) => {
                let s = match (p, s) {
                    ("t", "f") => "F",
                    ("t", "r") => "R",
                    _ => s,
                };
                out.push(format!("{base}_{{{s}}}"));
                is_symbol = true;
                i += 2;
            }
            _ => {
                is_symbol = greek(p).is_some();
                out.push(greek(p).map_or_else(|| p.to_string(), str::to_string));
                i += 1;
            }
        }
    }
    (out.join(" "), is_symbol)
}

/// Free text typeset word by word: identifiers as in [`label`]'s fallback (Greek names,
/// `X_Y` subscripts, other underscores as spaces), a `'` right after a symbol as a prime (θ′),
/// `^2` as ². Text without underscores or Greek names comes back unchanged.
pub fn typeset(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    let mut token = String::new();
    let mut after_symbol = false;
    let flush = |token: &mut String, out: &mut String| -> bool {
        if token.is_empty() {
            return false;
        }
        let (w, sym) = word(token);
        out.push_str(&w);
        token.clear();
        sym
    };
    for c in text.chars() {
        if c.is_ascii_alphanumeric() || c == '_' {
            token.push(c);
            continue;
        }
        if !token.is_empty() {
            after_symbol = flush(&mut token, &mut out);
        }
        if c == '\'' && after_symbol {
            out.push('′');
        } else {
            out.push(c);
            after_symbol = false;
        }
    }
    flush(&mut token, &mut out);
    out.replace("^2", "²").replace("^3", "³")
}

/// A number for a legend: [`crate::format::typeset_number`] (1.2e6 -> 1.2×10⁶).
pub use crate::format::typeset_number as number;

/// The unit of a parameter a set may assign (for legends), when we know it.
pub fn param_unit(name: &str) -> &'static str {
    match name {
        "e_v_i_v" | "e_g_i_g" => "N m²",
        "l_g" | "l_v" | "d" | "d_r" | "zeta_r" => "m",
        "wind_speed" => "m/s",
        "rho_v_a_v" | "rho_g_a_g" => "kg/m",
        "p_max" => "N",
        "t_b" => "s",
        "theta_e" => "rad",
        "j" => "kg m²",
        _ => "",
    }
}

/// The legend of one set of a set axis: its label and what it assigns, e.g. `EI01: E_{v}I_{v}
/// = 1.2×10⁶, E_{g}I_{g} = 1.2×10⁷ N m²` (one unit at the end when all values share it).
pub fn set_legend(label: &str, assigns: &[(String, f64)]) -> String {
    if assigns.is_empty() {
        return label.to_string();
    }
    let units: Vec<&str> = assigns.iter().map(|(k, _)| param_unit(k)).collect();
    let shared = units.iter().all(|u| *u == units[0]);
    let symbol = |k: &str| match k {
        "e_v_i_v" => "E_{v}I_{v}".to_string(),
        "e_g_i_g" => "E_{g}I_{g}".to_string(),
        "rho_v_a_v" => "ρ_{v}A_{v}".to_string(),
        "rho_g_a_g" => "ρ_{g}A_{g}".to_string(),
        "l_g" => "L_{g}".to_string(),
        "l_v" => "L_{v}".to_string(),
        "d_r" => "d_{R}".to_string(),
        k => typeset(k),
    };
    let parts: Vec<String> = assigns
        .iter()
        .zip(&units)
        .map(|((k, v), u)| {
            let value = crate::format::typeset_number(*v);
            if shared || u.is_empty() {
                format!("{} = {value}", symbol(k))
            } else {
                format!("{} = {value} {u}", symbol(k))
            }
        })
        .collect();
    let tail = if shared && !units[0].is_empty() {
        format!(" {}", units[0])
    } else {
        String::new()
    };
    format!("{label}: {}{tail}", parts.join(", "))
}

/// Markup as Markdown: subscripts as `<sub>...</sub>`.
pub fn markdown(markup: &str) -> String {
    super::rich::parse(markup)
        .into_iter()
        .map(|(t, sub)| if sub { format!("<sub>{t}</sub>") } else { t })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_labels_without_underscores() {
        assert_eq!(label("mass_ratio"), "mass ratio M_{r} = m_{v}/m_{g}");
        assert_eq!(label("theta_dot_deg"), "take-off pitch rate θ′(t_{R})");
        assert_eq!(label("e_v_i_v"), "vehicle rigidity E_{v}I_{v}");
        assert_eq!(label("lambda_1_n"), "rear-shoe force λ_{1}");
        // Unknown names fall back to the word rules.
        assert_eq!(label("guideway_length"), "guideway length");
        assert_eq!(label("lambda_1"), "λ_{1}");
        assert_eq!(label("theta_guideway"), "θ guideway");
        assert_eq!(label("t_f"), "end of the two-shoe phase t_{F}");
        // No label of a parameter keeps a literal underscore outside the subscript markup
        // (the outputs' labels are checked against the output catalogue where it is known,
        // in the sweep binary's figures).
        for p in [
            "l_g",
            "d_r",
            "r1_d",
            "rho_g_a_g",
            "xi_v",
            "theta_e",
            "zeta_r",
            "n_g",
        ] {
            assert!(!label(p).replace("_{", "").contains('_'), "{p}");
        }
        assert_eq!(with_unit("E_{g}I_{g}", "N m^2"), "E_{g}I_{g} (N m²)");
        assert_eq!(with_unit("steps", "-"), "steps");
    }

    #[test]
    fn free_text_is_typeset_word_by_word() {
        assert_eq!(
            typeset("pitch angle at t_R, vehicle formulation (Eq. 2.27)"),
            "pitch angle at t_{R}, vehicle formulation (Eq. 2.27)"
        );
        assert_eq!(typeset("theta'(t_R) (deg/s)"), "θ′(t_{R}) (deg/s)");
        assert_eq!(
            typeset("axial speed zeta' at t_F"),
            "axial speed ζ′ at t_{F}"
        );
        assert_eq!(typeset("rho_g A_g L_g"), "ρ_{g} A_{g} L_{g}");
        assert_eq!(typeset("the paper's 'present'"), "the paper's 'present'");
        assert_eq!(
            typeset("mass_rigidity: take-off"),
            "mass rigidity: take-off"
        );
        assert_eq!(typeset("EI_v = 1.2e15"), "EI_{v} = 1.2e15");
    }

    #[test]
    fn numbers_and_set_legends() {
        assert_eq!(number(1.2e6), "1.2×10⁶");
        assert_eq!(number(1.2e15), "1.2×10¹⁵");
        assert_eq!(number(1e15), "10¹⁵");
        assert_eq!(number(3.7), "3.7");
        assert_eq!(number(2.5e-5), "2.5×10⁻⁵");
        let ei = [
            ("e_v_i_v".to_string(), 1.2e6),
            ("e_g_i_g".to_string(), 1.2e7),
        ];
        assert_eq!(
            set_legend("EI01", &ei),
            "EI01: E_{v}I_{v} = 1.2×10⁶, E_{g}I_{g} = 1.2×10⁷ N m²"
        );
        let mixed = [("d".to_string(), 3.0), ("xi_v".to_string(), 0.05)];
        assert_eq!(set_legend("short", &mixed), "short: d = 3 m, ξ_{v} = 0.05");
        assert_eq!(set_legend("normal", &[]), "normal");
        assert_eq!(markdown("θ(t_{R}) (deg)"), "θ(t<sub>R</sub>) (deg)");
    }
}
