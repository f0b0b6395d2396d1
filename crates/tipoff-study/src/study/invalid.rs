//! `[study] on_invalid`: its default (`"error"` for a grid, `"record"` for a sampled design,
//! where a draw beyond a rule is a counted, excluded row), and the refusal of a study at its
//! first invalid point, saying where the offending field was set and how many points are
//! invalid.

use super::check::Builder;
use super::grid::{coords_text, Axis, AxisValue};
use super::plan::Point;
use super::schema::{Couplings, OnInvalid, R1Coupling, StiffnessCoupling};
use crate::error::StudyError;

/// `[study] on_invalid`, or its default: sampled designs record invalid samples (one draw
/// beyond a rule, a normal's far tail, is a counted, excluded row, not a refused study).
pub(super) fn on_invalid(given: Option<OnInvalid>, sampled: bool) -> OnInvalid {
    given.unwrap_or(match sampled {
        true => OnInvalid::Record,
        false => OnInvalid::Error,
    })
}

impl Builder<'_> {
    /// With `on_invalid = "error"`: refuse the study at its first invalid point, saying where
    /// the offending field was set and how many points are invalid.
    pub(super) fn refuse_invalid(
        &self,
        points: &[Point],
        axes: &[Axis],
        base_fields: &[String],
        couplings: Couplings,
        base: &tipoff::Params,
        base_table: &toml::Table,
    ) -> Result<(), StudyError> {
        let mut invalid = points
            .iter()
            .filter_map(|p| p.invalid.as_ref().map(|e| (p, e)));
        let Some((p, e)) = invalid.next() else {
            return Ok(());
        };
        let set_by = match source_of(e.field, axes, &p.coords, base_fields, couplings) {
            // [base] in a designer's unit (`theta_e_deg = 100`): the key and value as given.
            Some(s) if s == format!("base.{}", e.field) => {
                match crate::alternatives::spelled_in(base_table, e.field) {
                    Some((alt, v)) => format!(
                        " (`{}` set by base.{} = {v}: {})",
                        e.field,
                        alt.key,
                        alt.relation()
                    ),
                    None => format!(" (`{}` set by {s})", e.field),
                }
            }
            Some(s) => format!(" (`{}` set by {s})", e.field),
            None => format!(
                " ({}{})",
                crate::parameters::default_note(e.field, "this study"),
                fix(e.field, axes, base)
            ),
        };
        Err(StudyError::InvalidPoint {
            path: self.path.to_path_buf(),
            index: p.index,
            coords: coords_text(axes, &p.coords),
            set_by,
            count: 1 + invalid.count(),
            total: points.len(),
            source: Box::new(e.clone()),
        })
    }
}

/// What to do about a default that breaks a rule: set it in `[base]`; for `r1_d` while an
/// axis varies `d`, or `[couplings] r1_d = "follows_d"` (which keeps `[base]`'s r1_d / d,
/// so only when `[base]`'s own r1_d lies between its shoes).
fn fix(field: &str, axes: &[Axis], base: &tipoff::Params) -> String {
    let derived = crate::parameters::find(field).is_some_and(|p| p.derived_default.is_some());
    let set = match derived {
        true => format!("; set `{field}` in [base] if the derived value is not the design's"),
        false => format!("; set `{field}` in [base] to the design's value"),
    };
    let d_varies = axes.iter().any(|a| a.fields.iter().any(|f| f == "d"));
    if field == "r1_d" && d_varies && base.r1_d <= base.d {
        return format!(
            "{set}, or `[couplings] r1_d = \"follows_d\"` to keep r1_d / d = {} / {} as d varies",
            crate::text::num(base.r1_d),
            crate::text::num(base.d)
        );
    }
    set
}

/// Where a field of a point was last set: an axis, the couplings, or `[base]`.
fn source_of(
    field: &str,
    axes: &[Axis],
    coords: &[usize],
    base_fields: &[String],
    couplings: Couplings,
) -> Option<String> {
    for (a, ax) in axes.iter().enumerate().rev() {
        let sets_it = match &ax.values[coords[a]] {
            AxisValue::Set { fields, .. } => fields.iter().any(|f| f == field),
            _ => ax.fields.iter().any(|f| f == field),
        };
        if sets_it {
            return Some(match &ax.values[coords[a]] {
                AxisValue::Set { label, .. } => format!("axis[{a}] `{}`, set `{label}`", ax.name),
                _ => format!("axis[{a}] `{}`", ax.name),
            });
        }
    }
    if field == "r1_d" && couplings.r1_d == R1Coupling::FollowsD {
        return Some("[couplings] r1_d = \"follows_d\"".into());
    }
    if field == "e_g_i_g" && couplings.e_g_i_g == StiffnessCoupling::FollowsRhoGAG {
        return Some("[couplings] e_g_i_g = \"follows_rho_g_a_g\"".into());
    }
    if base_fields.iter().any(|f| f == field) {
        return Some(format!("base.{field}"));
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::error::StudyError;
    use crate::study::testing::plan;

    #[test]
    fn invalid_points_error_or_record() {
        let text = "[[axis]]\nparam = \"l_g\"\nvalues = [3.5, 8.0]\n";
        match plan(text).unwrap_err() {
            StudyError::InvalidPoint {
                index,
                count,
                source,
                coords,
                ..
            } => {
                assert_eq!((index, count), (0, 1));
                assert_eq!(source.field, "zeta_r");
                assert_eq!(coords, "l_g = 3.5");
            }
            e => panic!("{e:?}"),
        }
        let p = plan(&format!("[study]\non_invalid = \"record\"\n{text}")).unwrap();
        assert_eq!(p.invalid_count(), 1);
        assert!(p.points[1].invalid.is_none());
        // [base] in a designer's unit: the key and value as written, not the radian field's.
        match plan("[base]\ntheta_e_deg = 100.0\n").unwrap_err() {
            StudyError::InvalidPoint { set_by, .. } => assert_eq!(
                set_by,
                " (`theta_e` set by base.theta_e_deg = 100.0: theta_e = theta_e_deg in radians)"
            ),
            e => panic!("{e:?}"),
        }
        // A Table 1 default that breaks a rule says so, and how to fix it.
        match plan("[[axis]]\nparam = \"d\"\nvalues = [2.0, 3.0]\n").unwrap_err() {
            StudyError::InvalidPoint { set_by, .. } => assert_eq!(
                set_by,
                " (`r1_d` = 2.5 is Table 1's default, not set in this study; set `r1_d` in [base] to the design's value, or `[couplings] r1_d = \"follows_d\"` to keep r1_d / d = 2.5 / 3.7 as d varies)"
            ),
            e => panic!("{e:?}"),
        }
        match plan("[base]\nxi_v = 1.5\n").unwrap_err() {
            StudyError::InvalidPoint { set_by, .. } => {
                assert!(set_by.contains("base.xi_v"), "{set_by}")
            }
            e => panic!("{e:?}"),
        }
    }
}
