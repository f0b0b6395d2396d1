//! A designer's inputs: keys a study, launch file or Python `Params` may give in place of a
//! solver field, in the units a designer thinks in -- the vehicle's total mass `m_v` for the
//! mass per length `rho_v_a_v`, and angles in degrees beside the radian fields.
//!
//! An alternative and its field are one parameter: a table giving both is refused, naming
//! both keys; the later of two tables (an axis over `[base]`) wins whichever spelling either
//! uses. While tables are merged an alternative stays *pending* in the parameters' JSON form
//! under its own key; when the parameters are read from it ([`crate::overrides`]), each pending
//! alternative is converted into its field and removed:
//!
//! - degrees: `field = value.to_radians()` (Rust's `f64::to_radians`; `inf` stays `inf`, a
//!   regime limit switched off);
//! - `m_v`: `rho_v_a_v = m_v / l_v`, with the point's own `l_v`, so the mass stays what was
//!   given when an axis varies `l_v`.
//!
//! The solver, its JSON and every resume key see only the fields: a study written with
//! `m_v = 80, l_v = 3` resolves to the same `Params`, bit for bit, as one with `rho_v_a_v =
//! 80.0 / 3.0` (`26.666666666666668`), and a table's parameter columns are the fields (an axis
//! over an alternative is still a column named after its key, with the values given).

/// How an alternative's value becomes its field's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Conversion {
    /// An angle in degrees: `field = value.to_radians()`.
    Degrees,
    /// The vehicle's total mass: `rho_v_a_v = value / l_v`.
    MassOverLength,
}

/// One alternative input key.
#[derive(Clone, Copy, Debug)]
pub struct Alternative {
    /// The key, dotted (`m_v`, `theta_e_deg`, `regime.max_slope_deg`).
    pub key: &'static str,
    /// The solver field it sets, dotted (`rho_v_a_v`, `theta_e`, `regime.max_slope`).
    pub field: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// How its value becomes the field's.
    pub conversion: Conversion,
    /// Whether `inf` is accepted (the regime limits: the check switched off).
    pub takes_inf: bool,
}

/// Every alternative input key.
pub const ALTERNATIVES: [Alternative; 7] = [
    Alternative {
        key: "m_v",
        field: "rho_v_a_v",
        unit: "kg",
        conversion: Conversion::MassOverLength,
        takes_inf: false,
    },
    Alternative {
        key: "theta_e_deg",
        field: "theta_e",
        unit: "deg",
        conversion: Conversion::Degrees,
        takes_inf: false,
    },
    Alternative {
        key: "heading_deg",
        field: "heading",
        unit: "deg",
        conversion: Conversion::Degrees,
        takes_inf: false,
    },
    Alternative {
        key: "regime.max_slope_deg",
        field: "regime.max_slope",
        unit: "deg",
        conversion: Conversion::Degrees,
        takes_inf: true,
    },
    Alternative {
        key: "regime.max_abs_theta_deg",
        field: "regime.max_abs_theta",
        unit: "deg",
        conversion: Conversion::Degrees,
        takes_inf: true,
    },
    Alternative {
        key: "wind_from_deg",
        field: "wind_from",
        unit: "deg",
        conversion: Conversion::Degrees,
        takes_inf: false,
    },
    Alternative {
        key: "regime.max_aoa_deg",
        field: "regime.max_aoa",
        unit: "deg",
        conversion: Conversion::Degrees,
        takes_inf: true,
    },
];

/// The alternative spelled `key` (dotted), if it is one.
pub fn by_key(key: &str) -> Option<&'static Alternative> {
    ALTERNATIVES.iter().find(|a| a.key == key)
}

/// The alternative of solver field `field` (dotted), if it has one.
pub fn of_field(field: &str) -> Option<&'static Alternative> {
    ALTERNATIVES.iter().find(|a| a.field == field)
}

/// The solver field a key sets: its alternative's field, or the key itself.
pub fn field_of(key: &str) -> &str {
    by_key(key).map_or(key, |a| a.field)
}

/// The alternative of `field` as `table` spells it (nested or dotted) and its value, if the
/// table gives the field that way: what a message about the field should name.
pub fn spelled_in<'t>(
    table: &'t toml::Table,
    field: &str,
) -> Option<(&'static Alternative, &'t toml::Value)> {
    let alt = of_field(field)?;
    let nested = alt
        .key
        .split('.')
        .try_fold(None, |at: Option<&toml::Value>, k| {
            match at {
                None => table.get(k),
                Some(v) => v.as_table()?.get(k),
            }
            .map(Some)
        });
    let value = nested.flatten().or_else(|| table.get(alt.key))?;
    Some((alt, value))
}

impl Alternative {
    /// The last segment of the key (`max_slope_deg`), as a table spells it.
    pub fn leaf(&self) -> &'static str {
        self.key.rsplit('.').next().expect("a key has a segment")
    }

    /// The last segment of the field (`max_slope`).
    pub fn field_leaf(&self) -> &'static str {
        self.field
            .rsplit('.')
            .next()
            .expect("a field has a segment")
    }

    /// The field's value for the alternative's `value`, given the vehicle length `l_v` (m).
    pub fn to_field(&self, value: f64, l_v: f64) -> f64 {
        match self.conversion {
            Conversion::Degrees => value.to_radians(),
            Conversion::MassOverLength => value / l_v,
        }
    }

    /// The alternative's value of parameters `p` (the inverse of [`Self::to_field`], to
    /// rounding): what a design's nominal or a check report shows.
    pub fn value_of(&self, p: &tipoff::Params) -> f64 {
        match self.key {
            "m_v" => p.m_v(),
            "theta_e_deg" => p.theta_e.to_degrees(),
            "heading_deg" => p.heading.to_degrees(),
            "regime.max_slope_deg" => p.regime.max_slope.to_degrees(),
            "regime.max_abs_theta_deg" => p.regime.max_abs_theta.to_degrees(),
            "wind_from_deg" => p.wind_from.to_degrees(),
            "regime.max_aoa_deg" => p.regime.max_aoa.to_degrees(),
            other => unreachable!("no alternative `{other}`"),
        }
    }

    /// How the field follows from the alternative, for messages and the parameter page.
    pub fn relation(&self) -> String {
        match self.conversion {
            Conversion::Degrees => format!("{} = {} in radians", self.field, self.key),
            Conversion::MassOverLength => format!("{} = {} / l_v", self.field, self.key),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_fields_and_values() {
        let p = tipoff::Params::default();
        for a in &ALTERNATIVES {
            assert_eq!(by_key(a.key).unwrap().key, a.key);
            assert_eq!(of_field(a.field).unwrap().key, a.key);
            assert_eq!(field_of(a.key), a.field);
            // The round trip to rounding: to_field(value_of(p)) is p's field.
            let x = a.to_field(a.value_of(&p), p.l_v);
            let field = match a.field {
                "rho_v_a_v" => p.rho_v_a_v,
                "theta_e" => p.theta_e,
                "heading" => p.heading,
                "regime.max_slope" => p.regime.max_slope,
                "regime.max_abs_theta" => p.regime.max_abs_theta,
                "wind_from" => p.wind_from,
                "regime.max_aoa" => p.regime.max_aoa,
                f => panic!("{f}"),
            };
            assert!(
                (x - field).abs() <= 4.0 * f64::EPSILON * field.abs(),
                "{}",
                a.key
            );
        }
        assert_eq!(field_of("l_g"), "l_g");
        // Table 1: m_v = 400 kg/m x 4 m = 1600 kg; 15 deg is the default pitch limit.
        assert_eq!(by_key("m_v").unwrap().value_of(&p), 1600.0);
        let theta = by_key("regime.max_abs_theta_deg").unwrap();
        assert_eq!(theta.to_field(15.0, 4.0), p.regime.max_abs_theta);
        assert_eq!(theta.leaf(), "max_abs_theta_deg");
        assert_eq!(theta.field_leaf(), "max_abs_theta");
    }
}
