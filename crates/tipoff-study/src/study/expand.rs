//! Every point of a checked study, in grid order (the sample rows of a grid point together),
//! resolved to `tipoff::Params` and validated: `[base]`, each axis's value in axis order, the
//! sampled values, then the couplings (`r1_d` follows `d`) and the derived ratios
//! (`rho_g A_g = m_v / (M_r L_g)`, `E_g I_g = E_v I_v / R_r`, from the point's own `m_v`,
//! `L_g`, `E_v I_v`); and the hashes that identify the plan and what may resume it.

use serde_json::Value as Json;
use sha2::{Digest, Sha256};
use tipoff::Params;

use super::check::Builder;
use super::grid::{grid_coords, Axis, AxisKind, AxisValue, Dim};
use super::plan::Point;
use super::sampled::{Sampling, Target};
use super::schema::{Couplings, R1Coupling, StiffnessCoupling};
use crate::digest::{hex, sha256_hex};
use crate::error::StudyError;
use crate::overrides;

/// What [`Builder::expand`] resolves every point from.
pub(super) struct Expansion<'a> {
    pub(super) base: &'a Params,
    /// The `[base]` table as given: its alternative inputs (`m_v`, `theta_e_deg`) stay
    /// pending until every axis has been applied ([`crate::alternatives`]).
    pub(super) base_table: &'a toml::Table,
    pub(super) axes: &'a [Axis],
    pub(super) dims: &'a [Dim],
    pub(super) couplings: Couplings,
    pub(super) sampling: Option<&'a Sampling>,
}

impl Builder<'_> {
    /// Every point in grid order, resolved and validated (`Params::validate`), and the plan
    /// hash over their resolved parameters.
    pub(super) fn expand(
        &self,
        e: &Expansion<'_>,
        total: usize,
    ) -> Result<(Vec<Point>, String), StudyError> {
        let base_json = overrides::pending_json(e.base, e.base_table);
        let mut plan_hasher = Sha256::new();
        plan_hasher.update(b"sweep plan v1\n");
        let mut points = Vec::with_capacity(total);
        let mut coords = vec![0usize; e.axes.len()];
        let rows = e.sampling.map_or(1, Sampling::rows);
        // The sample rows are the same at every grid point: drawn once.
        let draws: Vec<Vec<f64>> = match e.sampling {
            Some(sm) => sm.draws(),
            None => vec![Vec::new()],
        };
        for index in 0..total {
            let (grid, row) = (index / rows, index % rows);
            grid_coords(grid, e.dims, &mut coords);
            let sampled = e.sampling.map(|sm| (sm, draws[row].as_slice()));
            let params = self.resolve(e, &base_json, &coords, sampled)?;
            // The solver's JSON, the thrust curve as its reference (`crate::curves`).
            let params_json = overrides::canonical(&params);
            let params_sha256 = sha256_hex(params_json.as_bytes());
            plan_hasher.update(params_sha256.as_bytes());
            // The parameters' rules, then (resting shoes) the rule of the static start:
            // the vehicle rests on its shoes. Both are found here, before anything runs.
            let invalid = params
                .validate()
                .and_then(|()| tipoff::check_rest(&params))
                .err();
            points.push(Point {
                index,
                sample: e.sampling.map(|_| row),
                coords: coords.clone(),
                params,
                params_json,
                params_sha256,
                invalid,
            });
        }
        Ok((points, hex(&plan_hasher.finalize())))
    }

    /// The parameters of one point: `[base]`, each axis's value, the sampled values, then
    /// the couplings and the ratios (axes' first, then sampled).
    fn resolve(
        &self,
        e: &Expansion<'_>,
        base_json: &Json,
        coords: &[usize],
        sampled: Option<(&Sampling, &[f64])>,
    ) -> Result<Params, StudyError> {
        let (base, axes, couplings) = (e.base, e.axes, e.couplings);
        // Work on the JSON form and deserialise once; only a `model` preset needs the
        // parameters themselves in between.
        let mut json = base_json.clone();
        let mut ratios = Vec::new();
        for (a, (ax, &i)) in axes.iter().zip(coords).enumerate() {
            let key = |what: &str| format!("axis[{a}].{what}[{i}]");
            match (&ax.kind, &ax.values[i]) {
                (AxisKind::Param(path), AxisValue::Value(v)) if path == overrides::MODEL_KEY => {
                    let mut p = overrides::from_json(json, "").map_err(|e| self.key_err(e))?;
                    overrides::apply_value(&mut p, path, v, &key("values"))
                        .map_err(|e| self.key_err(e))?;
                    json = overrides::to_json(&p);
                }
                (AxisKind::Param(path), AxisValue::Value(v)) => {
                    overrides::set_path(&mut json, path, v, &key("values"))
                        .map_err(|e| self.key_err(e))?
                }
                (AxisKind::Sets, AxisValue::Set { table, .. }) => {
                    if table.contains_key(overrides::MODEL_KEY) {
                        let mut p = overrides::from_json(json, "").map_err(|e| self.key_err(e))?;
                        overrides::apply_table(&mut p, table, &key("sets"), &[])
                            .map_err(|e| self.key_err(e))?;
                        json = overrides::to_json(&p);
                    } else {
                        overrides::merge_table(&mut json, table, &key("sets"))
                            .map_err(|e| self.key_err(e))?
                    }
                }
                (kind, AxisValue::Ratio(r)) => {
                    ratios.push((format!("axis[{a}].param"), kind.clone(), *r))
                }
                _ => unreachable!("axis kinds and values agree"),
            }
        }
        if let Some((sm, values)) = sampled {
            for (j, (q, &x)) in sm.uncertain.iter().zip(values).enumerate() {
                let key = format!("uncertain[{j}].param");
                match &q.target {
                    Target::Field(path) => {
                        let x = match q.about_design {
                            true => q.about(design_value(&json, path), x),
                            false => x,
                        };
                        overrides::set_path(&mut json, path, &toml::Value::Float(x), &key)
                            .map_err(|e| self.key_err(e))?
                    }
                    Target::MassRatio => ratios.push((key, AxisKind::MassRatio, x)),
                    Target::RigidityRatio => ratios.push((key, AxisKind::RigidityRatio, x)),
                }
            }
        }
        let mut p = overrides::from_json(json, "").map_err(|e| self.key_err(e))?;
        if couplings.r1_d == R1Coupling::FollowsD {
            p.r1_d = base.r1_d * (p.d / base.d);
        }
        for (key, kind, r) in ratios {
            match kind {
                AxisKind::MassRatio => p.rho_g_a_g = p.m_v() / (r * p.l_g),
                AxisKind::RigidityRatio => {
                    if p.rigid_guideway {
                        return Err(self.err(
                            key,
                            "the guideway is truly rigid (rigid_guideway = true), so e_g_i_g and the rigidity ratio have no effect",
                        ));
                    }
                    p.e_g_i_g = p.e_v_i_v / r
                }
                _ => unreachable!(),
            }
        }
        // After the ratios: a mass-ratio axis sets rho_g_a_g, which the stiffness follows.
        if couplings.e_g_i_g == StiffnessCoupling::FollowsRhoGAG {
            p.e_g_i_g *= p.rho_g_a_g / base.rho_g_a_g;
        }
        Ok(p)
    }
}

/// The value a design variable's axis gave dotted field `path` (an uncertain quantity taken
/// about the design; an alternative input is pending at its own key, as the axis gave it).
fn design_value(json: &Json, path: &str) -> f64 {
    path.split('.')
        .try_fold(json, |node, seg| node.get(seg))
        .and_then(Json::as_f64)
        .expect("a variable's axis sets its real-valued field")
}

/// What the records of a results directory must carry to be resumed
/// ([`Plan::resume_sha256`](super::Plan::resume_sha256)): the plan hash, or for an extendable
/// sampled design its [`family_sha256`].
pub(super) fn resume_sha256(
    sampling: Option<&Sampling>,
    points: &[Point],
    plan_sha256: &str,
) -> String {
    match sampling {
        Some(sm) if sm.kind.extendable() => family_sha256(sm, points),
        _ => plan_sha256.to_string(),
    }
}

/// The resume identity of an extendable sampled design ([`Plan::resume_sha256`](super::Plan::resume_sha256)):
/// the design's kind and seed, each uncertain quantity with its distribution, and the
/// parameters of sample row 0 at every grid point. Row r depends on (seed, r, quantity)
/// alone, so two such studies that differ only in `samples` share it, and every other change
/// (a distribution, the seed, `[base]`, an axis) changes it.
fn family_sha256(sm: &Sampling, points: &[Point]) -> String {
    let mut h = Sha256::new();
    h.update(format!(
        "sweep sampled family v1\n{}\n{}\n",
        sm.kind.as_str(),
        sm.seed
    ));
    for u in &sm.uncertain {
        h.update(format!("{} ~ {:?}\n", u.param, u.distribution));
    }
    for p in points.iter().filter(|p| p.sample == Some(0)) {
        h.update(p.params_sha256.as_bytes());
    }
    hex(&h.finalize())
}

#[cfg(test)]
mod tests {
    use serde_json::Value as Json;

    use crate::study::testing::{key_of, plan};

    #[test]
    fn product_order_first_axis_slowest() {
        let p = plan(
            "[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n[[axis]]\nparam = \"d\"\nfrom = 3.0\nto = 3.5\nsteps = 2\n",
        )
        .unwrap();
        assert_eq!(p.name, "test");
        assert_eq!(p.len(), 6);
        let got: Vec<(f64, f64)> = p
            .points
            .iter()
            .map(|x| (x.params.l_g, x.params.d))
            .collect();
        assert_eq!(
            got,
            [
                (6.0, 3.0),
                (6.0, 3.25),
                (6.0, 3.5),
                (8.0, 3.0),
                (8.0, 3.25),
                (8.0, 3.5)
            ]
        );
        assert_eq!(p.points[4].coords, [1, 1]);
        assert_eq!(p.shape_text(), "2 (l_g) x 3 (d)");
        // zeta_f and d_r stay derived.
        assert!(p
            .points
            .iter()
            .all(|x| x.params.zeta_f.is_none() && x.params.d_r.is_none()));
    }

    #[test]
    fn derived_ratio_axes_vary_the_guideway_only() {
        let p = plan(
            "[base]\nl_g = 10.0\n[[axis]]\nparam = \"mass_ratio\"\nvalues = [0.5, 2]\n[[axis]]\nparam = \"rigidity_ratio\"\nfrom = 0.1\nto = 10\nsteps = 2\nscale = \"log\"\n",
        )
        .unwrap();
        assert_eq!(p.len(), 6);
        for x in &p.points {
            let (mr, rr) = (
                p.axes[0].values[x.coords[0]].label().as_f64().unwrap(),
                p.axes[1].values[x.coords[1]].label().as_f64().unwrap(),
            );
            assert_eq!(x.params.rho_g_a_g, 1600.0 / (mr * 10.0));
            assert_eq!(x.params.e_g_i_g, 1.2e7 / rr);
            assert!((x.params.mass_ratio() - mr).abs() < 1e-12 * mr);
            assert!((x.params.rigidity_ratio() - rr).abs() < 1e-12 * rr);
            assert_eq!(x.params.e_v_i_v, 1.2e7);
            assert_eq!(x.params.rho_v_a_v, 400.0);
        }
        assert_eq!(p.axes[1].values[1].label(), Json::from(1.0));
        let e =
            plan("[base]\nrho_g_a_g = 100.0\n[[axis]]\nparam = \"mass_ratio\"\nvalues = [1.0]\n")
                .unwrap_err();
        assert_eq!(key_of(e).0, "base.rho_g_a_g");
        let e = plan("[[axis]]\nparam = \"mass_ratio\"\nvalues = [1.0, -1.0]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].values[1]");
        let e = plan("[[axis]]\nparam = \"rigidity_ratio\"\nvalues = [1.0]\n[[axis]]\nname = \"s\"\nsets = [{label = \"a\", model = \"rigid_rigid\"}]\n").unwrap_err();
        assert_eq!(key_of(e).0, "axis[1].sets[0].e_g_i_g");
    }

    /// A designer's inputs everywhere a key is read: `[base]`'s `m_v` holds the mass while an
    /// axis varies `l_v` (`rho_v_a_v = m_v / l_v` at each point); an axis, a set and an
    /// uncertain quantity over `m_v` or a degree key set the field; a later field wins.
    #[test]
    fn alternative_inputs_in_every_part_of_a_study() {
        let p = plan(
            r#"
            [base]
            m_v = 80
            theta_e_deg = 85
            d = 2.0
            r1_d = 1.0
            [[axis]]
            param = "l_v"
            values = [3.0, 4.0]
        "#,
        )
        .unwrap();
        let rho: Vec<f64> = p.points.iter().map(|x| x.params.rho_v_a_v).collect();
        assert_eq!(rho, [80.0 / 3.0, 80.0 / 4.0]);
        assert!(p
            .points
            .iter()
            .all(|x| x.params.theta_e == 85f64.to_radians()));
        assert_eq!(p.base_fields, ["d", "rho_v_a_v", "r1_d", "theta_e"]);
        let p = plan(
            r#"
            [base]
            l_v = 3.0
            d = 2.0
            r1_d = 1.0
            [[axis]]
            param = "m_v"
            values = [80, 100]
            [[axis]]
            param = "theta_e_deg"
            values = [80, 85]
        "#,
        )
        .unwrap();
        let got: Vec<(f64, f64)> = p
            .points
            .iter()
            .map(|x| (x.params.rho_v_a_v, x.params.theta_e))
            .collect();
        let (a, b) = (80f64.to_radians(), 85f64.to_radians());
        let (m80, m100) = (80.0 / 3.0, 100.0 / 3.0);
        assert_eq!(got, [(m80, a), (m80, b), (m100, a), (m100, b)]);
        assert_eq!(p.axes[0].fields, ["rho_v_a_v"]);
        // Integer values of an alternative are floats, as a float field's (one column format).
        assert_eq!(p.axes[0].values[0].label(), Json::from(80.0));
        // An axis of the field replaces [base]'s alternative.
        let p =
            plan("[base]\nm_v = 80\n[[axis]]\nparam = \"rho_v_a_v\"\nvalues = [10.0]\n").unwrap();
        assert_eq!(p.points[0].params.rho_v_a_v, 10.0);
        let sets = |s: &str| {
            plan(&format!(
                "[[axis]]\nname = \"v\"\nsets = [{{ label = \"a\", {s} }}]\n"
            ))
        };
        let set = sets("m_v = 80, l_v = 4.0").unwrap();
        assert_eq!(set.points[0].params.rho_v_a_v, 20.0);
        let e = sets("m_v = 80, rho_v_a_v = 2.0").unwrap_err();
        assert_eq!(key_of(e).0, "axis[0].sets[0].m_v");
        // Uncertain: the nominal in the key's unit, each sample set through the field.
        let p = plan(
            r#"
            [study]
            design = "monte_carlo"
            samples = 4
            [base]
            m_v = 80
            [[uncertain]]
            param = "m_v"
            tolerance = 0.1
            [[uncertain]]
            param = "theta_e_deg"
            distribution = "normal"
            sd = 1.0
        "#,
        )
        .unwrap();
        let sm = p.sampling.as_ref().unwrap();
        assert_eq!(sm.uncertain[0].nominal, 80.0);
        assert!((sm.uncertain[1].nominal - 0.5f64.to_degrees()).abs() < 1e-12);
        for x in &p.points {
            // tolerance 0.1: m_v within 80 +- 8 kg (the uniform's support).
            let m = x.params.m_v();
            assert!((72.0..=88.0).contains(&m), "{m}");
        }
        let e = plan("[[axis]]\nparam = \"m_g\"\nvalues = [1.0]\n").unwrap_err();
        assert!(key_of(e).1.contains("is derived (m_g = rho_g_a_g * l_g)"));
    }

    #[test]
    fn plan_hash_ignores_comments_and_outputs_but_not_values() {
        let a = plan("[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.0]\n").unwrap();
        let b = plan("# a comment\n[outputs]\ncolumns = [\"theta_deg\"]\n[[axis]]\nparam = \"l_g\"\nvalues = [6, 8]\n").unwrap();
        let c = plan("[[axis]]\nparam = \"l_g\"\nvalues = [6.0, 8.5]\n").unwrap();
        assert_eq!(a.plan_sha256, b.plan_sha256);
        assert_ne!(a.study_sha256, b.study_sha256);
        assert_ne!(a.plan_sha256, c.plan_sha256);
        assert_eq!(a.plan_sha256.len(), 64);
    }
}
