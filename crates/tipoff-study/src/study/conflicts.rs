//! What a study must not pin or set twice, checked before anything is expanded: no field set
//! by two axes (a set's fields count as its axis's), a derived ratio axis owns its guideway
//! field, `[couplings] r1_d = "follows_d"` alone sets `r1_d`, the defaults that follow other
//! fields (`d_r`, `j`) are not pinned while what they follow varies, axis names are free
//! columns; and an uncertain quantity is neither an axis nor pinned, nor a thrust-ramp
//! parameter where the thrust is a motor curve.

use super::check::Builder;
use super::grid::{has, Axis, AxisKind, AxisValue};
use super::names::RESERVED;
use super::plan::Point;
use super::sampled::{Sampling, Target};
use super::schema::{Couplings, R1Coupling, StiffnessCoupling};
use crate::error::StudyError;
use crate::outputs;
use crate::text::excerpt;

impl Builder<'_> {
    /// Structural checks: what a study must not pin or set twice.
    pub(super) fn conflicts(
        &self,
        axes: &[Axis],
        base_fields: &[String],
        couplings: Couplings,
    ) -> Result<(), StudyError> {
        self.ratio_axes_own_their_fields(axes, base_fields)?;
        self.one_axis_per_field(axes)?;
        self.r1_d_follows_d_alone(axes, couplings)?;
        self.stiffness_follows_mass_alone(axes, couplings)?;
        self.followers_not_pinned(axes, base_fields)
    }

    /// A derived ratio axis owns its guideway field: one such axis, and neither `[base]` nor
    /// another axis sets the field.
    fn ratio_axes_own_their_fields(
        &self,
        axes: &[Axis],
        base_fields: &[String],
    ) -> Result<(), StudyError> {
        for (kind, field, what) in [
            (
                AxisKind::MassRatio,
                "rho_g_a_g",
                "rho_g_a_g = m_v / (M_r l_g)",
            ),
            (
                AxisKind::RigidityRatio,
                "e_g_i_g",
                "e_g_i_g = e_v_i_v / R_r",
            ),
        ] {
            let owners: Vec<usize> = (0..axes.len()).filter(|&a| axes[a].kind == kind).collect();
            let Some(&owner) = owners.first() else {
                continue;
            };
            if owners.len() > 1 {
                return Err(self.err(
                    format!("axis[{}].param", owners[1]),
                    format!("a second `{}` axis", axes[owner].name),
                ));
            }
            let reason = format!(
                "`{field}` is set by the {} axis (axis[{owner}]: {what}); remove it here",
                axes[owner].name
            );
            if has(base_fields, field) {
                return Err(self.err(format!("base.{field}"), reason));
            }
            for (a, ax) in axes.iter().enumerate() {
                if a != owner && has(&ax.fields, field) {
                    return Err(self.err(self.field_key(a, ax, field), reason));
                }
            }
        }
        Ok(())
    }

    /// No field is set by two axes: the later would override the earlier at every point, and
    /// the earlier's column would show values that no launch uses. The fields of a
    /// categorical axis (any set's, a `model` preset's included) count as that axis's.
    fn one_axis_per_field(&self, axes: &[Axis]) -> Result<(), StudyError> {
        for (b, bx) in axes.iter().enumerate() {
            for field in &bx.fields {
                let Some(a) = axes[..b].iter().position(|ax| has(&ax.fields, field)) else {
                    continue;
                };
                let (first, second) = (excerpt(&axes[a].name), excerpt(&bx.name));
                return Err(self.err(
                    self.field_key(b, bx, field),
                    format!("`{field}` is set by two axes, axis[{a}] `{first}` and axis[{b}] `{second}`: every launch would take axis[{b}]'s value while the column `{first}` shows axis[{a}]'s; vary `{field}` on one axis only (to pair its values with another axis's, give both the same `group`)"),
                ));
            }
        }
        Ok(())
    }

    /// `[couplings] r1_d = "follows_d"` sets `r1_d` from `d`: no axis may also set it.
    fn r1_d_follows_d_alone(&self, axes: &[Axis], couplings: Couplings) -> Result<(), StudyError> {
        if couplings.r1_d != R1Coupling::FollowsD {
            return Ok(());
        }
        match axes.iter().enumerate().find(|(_, ax)| has(&ax.fields, "r1_d")) {
            Some((a, ax)) => Err(self.err(
                self.field_key(a, ax, "r1_d"),
                "[couplings] r1_d = \"follows_d\" sets r1_d from d; remove it here (set the ratio through r1_d and d in [base])",
            )),
            None => Ok(()),
        }
    }

    /// `[couplings] e_g_i_g = "follows_rho_g_a_g"` sets `e_g_i_g` from `rho_g_a_g`: no axis
    /// may also set it (a rigidity-ratio axis included).
    fn stiffness_follows_mass_alone(
        &self,
        axes: &[Axis],
        couplings: Couplings,
    ) -> Result<(), StudyError> {
        if couplings.e_g_i_g != StiffnessCoupling::FollowsRhoGAG {
            return Ok(());
        }
        match axes.iter().enumerate().find(|(_, ax)| has(&ax.fields, "e_g_i_g")) {
            Some((a, ax)) => Err(self.err(
                self.field_key(a, ax, "e_g_i_g"),
                "[couplings] e_g_i_g = \"follows_rho_g_a_g\" sets e_g_i_g from rho_g_a_g; remove it here (set the reference stiffness in [base], or drop the coupling)",
            )),
            None => Ok(()),
        }
    }

    /// Defaults that follow other fields (`d_r`, `j`) must not be pinned in `[base]` or a set
    /// while an axis varies what they follow.
    fn followers_not_pinned(
        &self,
        axes: &[Axis],
        base_fields: &[String],
    ) -> Result<(), StudyError> {
        for (field, follows, rule) in [
            (
                "d_r",
                ["d", "l_v"],
                "d_r = (l_v - d)/2 (docs/MODEL.md, Section 4)",
            ),
            ("j", ["rho_v_a_v", "l_v"], "j = m_v l_v^2 / 12"),
        ] {
            let varies = |except: Option<usize>| {
                axes.iter().enumerate().find(|(a, ax)| {
                    Some(*a) != except && follows.iter().any(|f| has(&ax.fields, f))
                })
            };
            if has(base_fields, field) {
                if let Some((a, ax)) = varies(None) {
                    return Err(self.err(
                        format!("base.{field}"),
                        format!("pins `{field}` while axis[{a}] `{}` varies {}; leave it unset so that it follows them ({rule}), or vary it on an axis", ax.name, follows.join("/")),
                    ));
                }
            }
            for (a, ax) in axes.iter().enumerate() {
                if ax.kind == AxisKind::Sets && has(&ax.fields, field) {
                    if let Some((b, bx)) = varies(Some(a)) {
                        return Err(self.err(
                            self.field_key(a, ax, field),
                            format!("pins `{field}` while axis[{b}] `{}` varies {}; leave it unset so that it follows them ({rule})", bx.name, follows.join("/")),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The key where an axis sets a field (the first set member that does, for sets).
    fn field_key(&self, a: usize, ax: &Axis, field: &str) -> String {
        if ax.kind == AxisKind::Sets {
            for (i, v) in ax.values.iter().enumerate() {
                if let AxisValue::Set { fields, .. } = v {
                    if fields.iter().any(|f| f == field) {
                        return format!("axis[{a}].sets[{i}].{field}");
                    }
                }
            }
        }
        format!("axis[{a}].param")
    }

    /// Axis names are table columns: none reserved, none twice.
    pub(super) fn axis_names(&self, axes: &[Axis]) -> Result<(), StudyError> {
        for (a, ax) in axes.iter().enumerate() {
            let name = excerpt(&ax.name);
            let reserved = format!("`{name}` is a column name the table reserves for an output or its own use; name the axis otherwise");
            let twin = axes[..a].iter().position(|b| b.name == ax.name);
            let twice = format!(
                "axis[{}] is named `{name}` too; give one a `name`",
                twin.unwrap_or_default()
            );
            let key = format!("axis[{a}].name");
            let taken = RESERVED.contains(&ax.name.as_str()) || outputs::find(&ax.name).is_some();
            self.refuse_first(&[(taken, key.clone(), reserved), (twin.is_some(), key, twice)])?;
        }
        Ok(())
    }
}

impl Builder<'_> {
    /// What an uncertain quantity must not meet: an axis that sets the same field, a
    /// `[base]` value or coupling that pins it (or what it follows). In an optimization
    /// (`search`), a variable that is also uncertain is not a conflict: its samples are taken
    /// about the design ([`Uncertain::about`](super::sampled::Uncertain::about)), and marked so.
    pub(super) fn sampled_conflicts(
        &self,
        sm: &mut Sampling,
        axes: &[Axis],
        base_fields: &[String],
        couplings: Couplings,
        search: bool,
    ) -> Result<(), StudyError> {
        let has = |fields: &[String], f: &str| fields.iter().any(|x| x == f);
        for j in 0..sm.uncertain.len() {
            let q = &sm.uncertain[j];
            let key = format!("uncertain[{j}].param");
            let field = match &q.target {
                // An alternative input (`m_v`) as the field it sets (`rho_v_a_v`).
                Target::Field(f) => crate::alternatives::field_of(f),
                Target::MassRatio => "rho_g_a_g",
                Target::RigidityRatio => "e_g_i_g",
            };
            // About the design only when the variable is the same key (a variable `m_v` and an
            // uncertain `rho_v_a_v` set one field in two units: a conflict).
            let about_design = search
                && matches!(q.target, Target::Field(_))
                && axes.iter().any(|ax| {
                    ax.fields == [field] && matches!(&ax.kind, AxisKind::Param(p) if *p == q.param)
                });
            if about_design {
                sm.uncertain[j].about_design = true;
                continue;
            }
            if let Some((a, ax)) = axes
                .iter()
                .enumerate()
                .find(|(_, ax)| has(&ax.fields, field))
            {
                return Err(self.err(
                    key,
                    format!("`{field}` is set by axis[{a}] `{}` as well: a quantity is either an axis or uncertain; sample it at every grid point by removing it from the axis", ax.name),
                ));
            }
            // A field's own [base] value (either spelling) is the nominal; a ratio's field is not.
            if !matches!(q.target, Target::Field(_)) && has(base_fields, field) {
                return Err(self.err(
                    key,
                    format!("the uncertain {} sets `{field}`, which [base] pins (base.{field}); remove base.{field}", q.param),
                ));
            }
            if field == "r1_d" && couplings.r1_d == R1Coupling::FollowsD {
                return Err(self.err(
                    key,
                    "[couplings] r1_d = \"follows_d\" sets r1_d from d at every point; sample d (r1_d follows it) or drop the coupling",
                ));
            }
            if q.target == Target::RigidityRatio
                && couplings.e_g_i_g == StiffnessCoupling::FollowsRhoGAG
            {
                return Err(self.err(
                    key,
                    "[couplings] e_g_i_g = \"follows_rho_g_a_g\" sets e_g_i_g from rho_g_a_g; sample e_g_i_g (the stiffness at [base]'s mass, scaled with it) instead of the rigidity ratio",
                ));
            }
            // d_r and j follow other fields unless pinned: sampling them pins them, so what
            // they follow must not vary; a [base] pin must not hold them while it does.
            for (follower, follows) in [("d_r", ["d", "l_v"]), ("j", ["rho_v_a_v", "l_v"])] {
                let varied = |f: &str| {
                    axes.iter().any(|ax| has(&ax.fields, f))
                        || sm
                            .uncertain
                            .iter()
                            .any(|u| u.target == Target::Field(f.into()))
                };
                if field == follower {
                    if let Some(f) = follows.iter().find(|f| varied(f)) {
                        return Err(self.err(
                            key,
                            format!("sampling `{follower}` pins it while `{f}` varies, which it follows by default; sample `{f}` alone"),
                        ));
                    }
                }
                if follows.contains(&field) && has(base_fields, follower) {
                    return Err(self.err(
                        key,
                        format!("base.{follower} pins `{follower}` while `{field}` is sampled, which it follows by default; remove base.{follower}"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// A sampled `p_max` or `t_b` where a point's thrust is a motor curve
    /// (`thrust_curve`): the ramp they describe is not used there, so the samples would be
    /// silently ignored. Sample `thrust_scale` instead.
    pub(super) fn no_ramp_under_a_curve(
        &self,
        sm: &Sampling,
        points: &[Point],
    ) -> Result<(), StudyError> {
        let Some(curve) = points.iter().find(|p| p.params.thrust_curve.is_some()) else {
            return Ok(());
        };
        for (j, q) in sm.uncertain.iter().enumerate() {
            if matches!(q.param.as_str(), "p_max" | "t_b") {
                return Err(self.err(
                    format!("uncertain[{j}].param"),
                    format!("`{}` describes the thrust ramp, and point {} (at least) takes its thrust from a `thrust_curve`: sample `thrust_scale` (a factor on the curve) instead", q.param, curve.index),
                ));
            }
        }
        Ok(())
    }

    /// An axis named after a quantity that varies over `points` while the axis does not set
    /// it (`name = "d"` on an axis over `l_g`, beside a set that varies `d`): the tables have
    /// one column by that name, the axis's, so the quantity's values would be missing and
    /// the column would read as them (`table::columns` leaves out a quantity an axis is named
    /// after). A fixed quantity of that name is left alone (it is in `metadata.fixed`).
    pub(super) fn axis_names_hide_no_quantity(
        &self,
        axes: &[Axis],
        points: &[Point],
    ) -> Result<(), StudyError> {
        let Some(first) = points.first() else {
            return Ok(());
        };
        for (a, ax) in axes.iter().enumerate() {
            let own = match &ax.kind {
                AxisKind::Param(p) => p.as_str(),
                AxisKind::MassRatio => super::names::MASS_RATIO,
                AxisKind::RigidityRatio => super::names::RIGIDITY_RATIO,
                AxisKind::Sets => "",
            };
            if own == ax.name {
                continue;
            }
            let Some(v0) = quantity(&first.params, &ax.name) else {
                continue;
            };
            let other = points.iter().find_map(|pt| {
                quantity(&pt.params, &ax.name)
                    .filter(|v| *v != v0)
                    .map(|v| (pt.index, v))
            });
            if let Some((i, v)) = other {
                let name = excerpt(&ax.name);
                return Err(self.err(
                    format!("axis[{a}].name"),
                    format!("`{name}` is a parameter that varies over the points without this axis setting it ({} at point {}, {} at point {i}): the tables' one column `{name}` would show this axis's values, not it; name the axis otherwise", excerpt(&v0.to_string()), first.index, excerpt(&v.to_string())),
                ));
            }
        }
        Ok(())
    }
}

/// The value of quantity `name` of `p` as the tables' columns give it (`table::quantities`):
/// a derived one (`d_r`, `j`, `zeta_f`, the masses and ratios) or a parameter by its dotted
/// key, every optional one included; `None` if `name` is none of them.
fn quantity(p: &tipoff::Params, name: &str) -> Option<serde_json::Value> {
    let derived = match name {
        "d_r" => Some(p.d_r()),
        "j" => Some(p.j()),
        "zeta_f" => Some(p.zeta_f()),
        "m_v" => Some(p.m_v()),
        "m_g" => Some(p.m_g()),
        "mass_ratio" => Some(p.mass_ratio()),
        "rigidity_ratio" => Some(p.rigidity_ratio()),
        _ => None,
    };
    if let Some(v) = derived {
        return Some(serde_json::Value::from(v));
    }
    let json = crate::overrides::full_json(p);
    name.split('.')
        .try_fold(&json, |v, k| v.get(k))
        .filter(|v| !v.is_object())
        .cloned()
}

#[cfg(test)]
mod tests {
    use crate::study::testing::{key_of, plan};

    #[test]
    fn the_guideway_stiffness_follows_its_mass_per_length() {
        // E_g I_g = 1.2e7 x rho_g_a_g / 150 (Table 1's section at Table 1's mass): 60 kg/m
        // gives 4.8e6 N m^2, 300 kg/m 2.4e7; the rigidity ratio follows.
        let c = "[couplings]\ne_g_i_g = \"follows_rho_g_a_g\"\n";
        let p = plan(&format!(
            "{c}[[axis]]\nparam = \"rho_g_a_g\"\nvalues = [60.0, 150.0, 300.0]\n"
        ))
        .unwrap();
        let e: Vec<f64> = p.points.iter().map(|x| x.params.e_g_i_g).collect();
        assert_eq!(e, [4.8e6, 1.2e7, 2.4e7]);
        // A mass-ratio axis sets rho_g_a_g = m_v / (M_r l_g): M_r = 1600 / (150 x 8) = 4/3 at
        // Table 1, so M_r = 2/3 doubles the mass per length, and the stiffness with it.
        let p = plan(&format!(
            "{c}[[axis]]\nparam = \"mass_ratio\"\nvalues = [0.6666666666666666]\n"
        ))
        .unwrap();
        let q = &p.points[0].params;
        assert!(
            (q.rho_g_a_g - 300.0).abs() < 1e-9 && (q.e_g_i_g - 2.4e7).abs() < 1e-3,
            "{} {}",
            q.rho_g_a_g,
            q.e_g_i_g
        );
        // Without the coupling, none of it.
        let p = plan("[[axis]]\nparam = \"rho_g_a_g\"\nvalues = [60.0]\n").unwrap();
        assert_eq!(p.points[0].params.e_g_i_g, 1.2e7);
        // What sets e_g_i_g otherwise is refused, naming the coupling.
        for (text, key) in [
            (format!("{c}[[axis]]\nparam = \"e_g_i_g\"\nvalues = [1e6, 2e6]\n"), "axis[0].param"),
            (format!("{c}[[axis]]\nparam = \"rigidity_ratio\"\nvalues = [1.0, 2.0]\n"), "axis[0].param"),
            (format!("[study]\ndesign = \"monte_carlo\"\nsamples = 4\n{c}[[uncertain]]\nparam = \"rigidity_ratio\"\ntolerance = 0.1\n"), "uncertain[0].param"),
        ] {
            let (k, why) = key_of(plan(&text).unwrap_err());
            assert_eq!(k, key, "{text}");
            assert!(why.contains("follows_rho_g_a_g"), "{why}");
        }
        // A sampled stiffness is the one at [base]'s mass (1.2e7 +- 10 % at 75 kg/m here),
        // scaled with the point's (x 2 at 150 kg/m).
        let p = plan(&format!("[study]\ndesign = \"monte_carlo\"\nsamples = 4\n{c}[base]\nrho_g_a_g = 75.0\n[[axis]]\nparam = \"rho_g_a_g\"\nvalues = [150.0]\n[[uncertain]]\nparam = \"e_g_i_g\"\ntolerance = 0.1\n")).unwrap();
        for x in &p.points {
            let e = x.params.e_g_i_g;
            assert!((2.16e7..=2.64e7).contains(&e), "2 x (1.2e7 +- 10 %): {e}");
        }
    }

    #[test]
    fn shoe_distance_couplings() {
        let p = plan(
            "[couplings]\nr1_d = \"follows_d\"\n[[axis]]\nparam = \"d\"\nfrom = 2.0\nto = 3.7\nsteps = 17\n",
        )
        .unwrap();
        for x in &p.points {
            assert!((x.params.r1_d / x.params.d - 2.5 / 3.7).abs() < 1e-15);
            assert_eq!(x.params.d_r(), (4.0 - x.params.d) / 2.0);
            assert_eq!(x.params.zeta_f(), 8.0 - x.params.d - 0.1);
        }
        assert_eq!(p.points[17].params.r1_d, 2.5);
        assert_eq!(p.points[3].params.d, 2.3);
        let e = plan("[base]\nd_r = 0.15\n[[axis]]\nparam = \"d\"\nvalues = [3.0]\n").unwrap_err();
        let (k, r) = key_of(e);
        assert_eq!(k, "base.d_r");
        assert!(r.contains("axis[0]"), "{r}");
        let e = plan("[base]\nzeta_f = 4.2\n").unwrap_err();
        assert_eq!(key_of(e).0, "base.zeta_f");
        let e = plan("[[axis]]\nparam = \"zeta_f\"\nvalues = [4.2]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].param");
        let e =
            plan("[couplings]\nr1_d = \"follows_d\"\n[[axis]]\nparam = \"r1_d\"\nvalues = [2.0]\n")
                .unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].param");
        // d_r on its own axis is explicit and allowed.
        assert!(plan("[[axis]]\nparam = \"d_r\"\nvalues = [0.1, 0.15]\n").is_ok());
    }

    #[test]
    fn one_field_is_set_by_one_axis_only() {
        // Column `a` would show 6/7 while every launch used 8/9.
        let (k, r) = key_of(plan("[[axis]]\nparam = \"l_g\"\nname = \"a\"\nvalues = [6, 7]\n[[axis]]\nparam = \"l_g\"\nname = \"b\"\nvalues = [8, 9]\n").unwrap_err());
        assert_eq!(k, "axis[1].param");
        assert!(
            r.starts_with("`l_g` is set by two axes, axis[0] `a` and axis[1] `b`"),
            "{r}"
        );
        // Zipped is no different.
        let e = plan("[study]\ncombine = \"zip\"\n[[axis]]\nparam = \"l_g\"\nname = \"a\"\nvalues = [6, 7]\n[[axis]]\nparam = \"l_g\"\nname = \"b\"\nvalues = [8, 9]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[1].param");
        // A set's field counts as its axis's, whichever axis comes first.
        let l_g = "[[axis]]\nparam = \"l_g\"\nvalues = [6, 7]\n";
        let sets =
            "[[axis]]\nname = \"s\"\nsets = [{ label = \"x\" }, { label = \"y\", l_g = 9 }]\n";
        let (k, r) = key_of(plan(&format!("{l_g}{sets}")).unwrap_err());
        assert_eq!(k, "axis[1].sets[1].l_g");
        assert!(r.contains("axis[0] `l_g` and axis[1] `s`"), "{r}");
        let (k, r) = key_of(plan(&format!("{sets}{l_g}")).unwrap_err());
        assert_eq!(k, "axis[1].param");
        assert!(r.contains("axis[0] `s` and axis[1] `l_g`"), "{r}");
        // So do the fields of a `model` preset.
        let e = plan("[[axis]]\nparam = \"model\"\nvalues = [\"elastic_elastic\", \"rigid_elastic\"]\n[[axis]]\nname = \"ei\"\nsets = [{ label = \"soft\", e_v_i_v = 1.2e6 }]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[1].sets[0].e_v_i_v");
        // An axis named after a field another axis varies would take its column: refused.
        let hides = "[[axis]]\nparam = \"l_g\"\nname = \"d\"\nvalues = [8.0, 9.0]\n[[axis]]\nname = \"s\"\nsets = [{ label = \"A\", d = 3.0 }, { label = \"B\", d = 3.5 }]\n";
        let (k, r) = key_of(plan(hides).unwrap_err());
        assert_eq!(k, "axis[0].name");
        assert!(r.contains("(3.0 at point 0, 3.5 at point 1)"), "{r}");
        // ... or a derived quantity that varies (m_g = rho_g_a_g l_g with l_g on the axis).
        let derived = "[[axis]]\nparam = \"l_g\"\nname = \"m_g\"\nvalues = [8.0, 9.0]\n";
        assert_eq!(key_of(plan(derived).unwrap_err()).0, "axis[0].name");
        // A fixed quantity of that name is no column, and an axis's own name is its column.
        assert!(plan("[[axis]]\nparam = \"l_g\"\nname = \"d\"\nvalues = [8.0, 9.0]\n").is_ok());
        assert!(plan("[[axis]]\nparam = \"m_v\"\nvalues = [800.0, 1600.0]\n").is_ok());
        // Different fields, or [base] and an axis, are fine.
        assert!(plan(&format!("[base]\nl_g = 10.0\n{l_g}[[axis]]\nname = \"s\"\nsets = [{{ label = \"x\", d = 3.0 }}]\n")).is_ok());
    }
}
