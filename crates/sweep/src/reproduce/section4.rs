//! Section 4 of the paper from its three studies: the textual claims of Secs. 4.1-4.3 and the
//! Conclusions, and Figs. 13-18. Both read the studies' tables as [`SetCurves`] (a numeric
//! axis by rigidity set) and [`RatioMaps`] (mass ratio x rigidity ratio).

use tipoff_plot::format::four_digits;
use tipoff_plot::{ContourMap, LineChart, Marker, Series};

use super::claims::{self, Claim, Curves, Grid};

/// A study over a numeric axis by rigidity set (`guideway_length`, `shoe_distance`): the
/// curves the claims and figures read.
pub struct SetCurves {
    /// t_F, s.
    pub t_f: Curves,
    /// t_R, s.
    pub t_r: Curves,
    /// The take-off pitch angle, deg.
    pub theta: Curves,
    /// The take-off pitch rate, deg/s.
    pub rate: Curves,
    /// 1 where the point is out of the model's regime (no value on the other curves), else 0.
    pub out_of_regime: Curves,
    /// The legend of each set (its label and what it assigns), in the order of the curves.
    pub legends: Vec<String>,
}

/// The `mass_rigidity` study: take-off angle and rate over M_r (rows) x R_r (columns).
pub struct RatioMaps {
    /// The take-off pitch angle, deg.
    pub theta: Grid,
    /// The take-off pitch rate, deg/s.
    pub rate: Grid,
}

/// The textual claims of Section 4, in the report's order.
pub fn claims(lg: &SetCurves, sd: &SetCurves, mr: &RatioMaps) -> Vec<Claim> {
    let mut out = guideway_length_claims(lg);
    out.extend(shoe_distance_claims(sd));
    out.extend(mass_rigidity_claims(mr));
    out
}

/// Sec. 4.1 (Figs. 13-14): the guideway length.
fn guideway_length_claims(lg: &SetCurves) -> Vec<Claim> {
    let (lg_t, lg_r) = (&lg.theta, &lg.rate);
    let lg_text = "Both the pitch angle and pitch rate of the vehicle at take-off generally \
                   decrease as the guideway length increases. [Conclusions:] Increasing the \
                   length of the guideway reduces the pitch angle and pitch rate of the \
                   vehicle at take-off.";
    vec![
        claims::two_shoe_period_grows(&lg.t_f),
        claims::tipoff_duration(
            "Sec. 4.1",
            "Increasing the length of the guideway ... the duration t_R - t_F is reduced.",
            "L_g",
            &lg.t_f,
            &lg.t_r,
            false,
        ),
        claims::magnitude_falls(
            "Sec. 4.1, Fig. 13; Conclusions",
            lg_text,
            "the pitch angle",
            lg_t,
            false,
        ),
        claims::magnitude_falls(
            "Sec. 4.1, Fig. 14; Conclusions",
            lg_text,
            "the pitch rate",
            lg_r,
            false,
        ),
        claims::always_smaller(
            "Sec. 4.1, Fig. 13",
            "EI02 always yields a smaller pitch angle and pitch rate of the vehicle than EI03.",
            "pitch angle",
            lg_t,
            "EI02",
            "EI03",
        ),
        claims::always_smaller(
            "Sec. 4.1, Fig. 14",
            "EI02 always yields a smaller pitch angle and pitch rate of the vehicle than EI03.",
            "pitch rate",
            lg_r,
            "EI02",
            "EI03",
        ),
        claims::ei01_crosses(lg_t, lg_r),
    ]
}

/// Sec. 4.2 (Figs. 15-16): the distance between the shoes.
fn shoe_distance_claims(sd: &SetCurves) -> Vec<Claim> {
    let (sd_t, sd_r) = (&sd.theta, &sd.rate);
    let sd_text = "As the distance between the shoes of the vehicle increases, the magnitudes \
                   of the pitch angle and pitch rate of the vehicle at take-off increases. \
                   [Conclusions:] Reducing the distance between the shoes of the vehicle has a \
                   similar effect.";
    vec![
        claims::tipoff_duration(
            "Sec. 4.2",
            "The distance between the shoes of the vehicle is a design factor that critically \
             influences t_R - t_F.",
            "d",
            &sd.t_f,
            &sd.t_r,
            true,
        ),
        claims::magnitude_falls(
            "Sec. 4.2, Fig. 15; Conclusions",
            sd_text,
            "the pitch angle",
            sd_t,
            true,
        ),
        claims::magnitude_falls(
            "Sec. 4.2, Fig. 16; Conclusions",
            sd_text,
            "the pitch rate",
            sd_r,
            true,
        ),
        claims::always_smaller(
            "Sec. 4.2, Fig. 15",
            "Again, EI02 always gives a smaller pitch angle and pitch rate for the vehicle than \
             EI03.",
            "pitch angle",
            sd_t,
            "EI02",
            "EI03",
        ),
        claims::always_smaller(
            "Sec. 4.2, Fig. 16",
            "Again, EI02 always gives a smaller pitch angle and pitch rate for the vehicle than \
             EI03.",
            "pitch rate",
            sd_r,
            "EI02",
            "EI03",
        ),
        claims::always_larger(
            "Sec. 4.2, Fig. 15",
            "Combination EI01 yields a larger pitch angle than combination EI02.",
            "pitch angle",
            sd_t,
            "EI01",
            "EI02",
        ),
    ]
}

/// Sec. 4.3 (Figs. 17-18): the mass and rigidity ratios.
fn mass_rigidity_claims(mr: &RatioMaps) -> Vec<Claim> {
    vec![
        claims::angle_rr_not_mr(&mr.theta),
        claims::rate_falls_with_both(&mr.rate),
        claims::rigidity_ratio_reduces_both(&mr.theta, &mr.rate),
        claims::mass_ratio_reduces_rate(&mr.rate),
    ]
}

/// A chart of `c` over its numeric axis, one curve per set labelled with `legends`; the
/// Table 1 value marked.
fn curve_chart(
    title: &str,
    (x_label, y_label): (&str, &str),
    (c, legends, regime): (&Curves, &[String], &Curves),
    table1: f64,
) -> LineChart {
    LineChart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        series: legends
            .iter()
            .zip(&c.y)
            .map(|(l, y)| Series {
                label: l.clone(),
                points: c.x.iter().copied().zip(y.iter().copied()).collect(),
                dashed: false,
                points_only: false,
            })
            .collect(),
        markers: vec![Marker {
            x: table1,
            label: "Table 1".into(),
        }],
        log_x: false,
        note: regime_note(regime, "m"),
    }
}

/// Why a curve has gaps: `EI02: 14 point(s) out of the model's regime, 10.70 to 12.00 m (no
/// value there; docs/REGIME.md)` per set with such points (`unit`: the x axis's), joined by
/// `; `; empty when none.
fn regime_note(regime: &Curves, unit: &str) -> String {
    let parts: Vec<String> = regime
        .labels
        .iter()
        .zip(&regime.y)
        .filter_map(|(label, flags)| {
            let xs: Vec<f64> = regime
                .x
                .iter()
                .zip(flags)
                .filter(|(_, f)| **f == 1.0)
                .map(|(x, _)| *x)
                .collect();
            let (lo, hi) = (xs.first()?, xs.last()?);
            let span = match xs.len() {
                1 => format!("at {} {unit}", four_digits(*lo)),
                _ => format!("{} to {} {unit}", four_digits(*lo), four_digits(*hi)),
            };
            Some(format!(
                "{label}: {} point(s) out of the model's regime, {span} (no value there; docs/REGIME.md)",
                xs.len()
            ))
        })
        .collect();
    parts.join("; ")
}

/// Figs. 13-16, `(file stem, chart)`: angle and rate against the guideway length and the
/// shoe distance.
pub fn study_figures(lg: &SetCurves, sd: &SetCurves) -> Vec<(String, LineChart)> {
    let at = "take-off pitch angle θ(t_{R}) (deg)";
    let rt = "take-off pitch rate θ′(t_{R}) (deg/s)";
    let p = tipoff::Params::default();
    vec![
        (
            "fig13_guideway_length_theta".into(),
            curve_chart(
                "Fig. 13: take-off pitch angle vs guideway length",
                ("guideway length L_{g} (m)", at),
                (&lg.theta, &lg.legends, &lg.out_of_regime),
                p.l_g,
            ),
        ),
        (
            "fig14_guideway_length_theta_dot".into(),
            curve_chart(
                "Fig. 14: take-off pitch rate vs guideway length",
                ("guideway length L_{g} (m)", rt),
                (&lg.rate, &lg.legends, &lg.out_of_regime),
                p.l_g,
            ),
        ),
        (
            "fig15_shoe_distance_theta".into(),
            curve_chart(
                "Fig. 15: take-off pitch angle vs shoe distance",
                ("distance between the shoes d (m)", at),
                (&sd.theta, &sd.legends, &sd.out_of_regime),
                p.d,
            ),
        ),
        (
            "fig16_shoe_distance_theta_dot".into(),
            curve_chart(
                "Fig. 16: take-off pitch rate vs shoe distance",
                ("distance between the shoes d (m)", rt),
                (&sd.rate, &sd.legends, &sd.out_of_regime),
                p.d,
            ),
        ),
    ]
}

/// Figs. 17-18, `(file stem, contour map)`: angle and rate over M_r x R_r, both log axes.
pub fn contour_figures(mr: &RatioMaps) -> Vec<(String, ContourMap)> {
    let map = |title: &str, z_label: &str, g: &Grid, levels: Option<Vec<f64>>| ContourMap {
        title: title.to_string(),
        x_label: "rigidity ratio R_{r} = E_{v}I_{v}/(E_{g}I_{g})".into(),
        y_label: "mass ratio M_{r} = ρ_{v}A_{v}L_{v}/(ρ_{g}A_{g}L_{g})".into(),
        z_label: z_label.to_string(),
        x: g.cols.clone(),
        y: g.rows.clone(),
        z: g.z.clone(),
        log_x: true,
        log_y: true,
        levels,
        limits: Vec::new(),
    };
    // The take-off angle is flat (-2.47 .. -2.25 deg) over half the map: finer levels there.
    let angle_levels = vec![
        -2.45, -2.4, -2.35, -2.3, -2.25, -2.0, -1.75, -1.5, -1.25, -1.0, -0.75, -0.5, -0.25,
    ];
    vec![
        (
            "fig17_mass_rigidity_theta".into(),
            map(
                "Fig. 17: take-off pitch angle over M_{r} × R_{r}",
                "take-off pitch angle θ(t_{R}) (deg)",
                &mr.theta,
                Some(angle_levels),
            ),
        ),
        (
            "fig18_mass_rigidity_theta_dot".into(),
            map(
                "Fig. 18: take-off pitch rate over M_{r} × R_{r}",
                "take-off pitch rate θ′(t_{R}) (deg/s)",
                &mr.rate,
                None,
            ),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The note says which set has points out of regime, how many and where (Fig. 13's EI02).
    #[test]
    fn the_regime_note_names_the_set_the_count_and_the_span() {
        let c = Curves {
            x: vec![10.5, 10.6, 10.7, 10.8],
            labels: vec!["EI01".into(), "EI02".into()],
            y: vec![vec![0.0; 4], vec![0.0, 0.0, 1.0, 1.0]],
        };
        assert_eq!(
            regime_note(&c, "m"),
            "EI02: 2 point(s) out of the model's regime, 10.70 to 10.80 m (no value there; docs/REGIME.md)"
        );
        let none = Curves {
            y: vec![vec![0.0; 4]; 2],
            ..c
        };
        assert_eq!(regime_note(&none, "m"), "");
    }
}
