//! From a study file's text to a [`Plan`]: the TOML read into the schema (a parameter file
//! given by mistake is told so), its motor files resolved, then every check in the order the
//! errors are reported, each a [`Builder`] method of the module of its part, and the
//! expansion.

use std::path::Path;

use tipoff::Params;

use super::caps::{DEFAULT_MAX_POINTS, SHARDED_MAX_POINTS};
use super::check::Builder;
use super::design::DesignSpec;
use super::expand::{resume_sha256, Expansion};
use super::grid::{Axis, Dim};
use super::invalid::on_invalid;
use super::names::{name_rule_broken, ZETA_F_DERIVED};
use super::optimization::OPTIMIZE;
use super::plan::Plan;
use super::sampled::Sampling;
use super::schema::{OnInvalid, StudyFile, StudySection};
use super::search::{as_variable_error, optimization_sha256};
use crate::digest::sha256_hex;
use crate::error::StudyError;
use crate::overrides;
use crate::text::excerpt;

impl Plan {
    /// Read, check and expand a study file.
    pub fn from_file(path: &Path) -> Result<Plan, StudyError> {
        let text =
            crate::input::read_text(path, crate::input::MAX_STUDY_BYTES).map_err(|source| {
                StudyError::Read {
                    path: path.to_path_buf(),
                    source,
                }
            })?;
        Plan::from_str(&text, path)
    }

    /// Check and expand a study given as text; `path` names it in messages and gives the
    /// default name.
    pub fn from_str(text: &str, path: &Path) -> Result<Plan, StudyError> {
        let file: StudyFile = match toml::from_str(text) {
            Ok(f) => f,
            Err(source) => {
                // A parameter file (`sweep launch`) given to a study command?
                if let Ok(t) = toml::from_str::<toml::Table>(text) {
                    let known = ["study", "base", "axis", "couplings", "outputs"];
                    if let Some(k) = t.keys().find(|k| {
                        !known.contains(&k.as_str())
                            && (overrides::default_at(k).is_some()
                                || *k == overrides::MODEL_KEY
                                || *k == overrides::RIGID_KEY)
                    }) {
                        return Err(StudyError::key(
                            path,
                            k.as_str(),
                            "a parameter at the top level: in a study, parameters go in [base] or on an [[axis]]; a file of top-level parameters is a parameter file for `sweep launch`",
                        ));
                    }
                }
                return Err(StudyError::Toml {
                    path: path.to_path_buf(),
                    what: "study file",
                    source: Box::new(source),
                });
            }
        };
        let mut file = file;
        let curves = crate::motor::resolve_study(
            path,
            &mut file.base,
            file.axis
                .iter_mut()
                .map(|a| (a.param.as_deref(), a.sets.as_mut())),
        )?;
        let mut plan = Builder { path }.build(file, text)?;
        plan.curves = curves;
        Ok(plan)
    }
}

impl Builder<'_> {
    /// Check and expand a parsed study: an optimization ([`Builder::build_optimization`]), or
    /// a grid or sampled study, which has no optimization keys.
    fn build(&self, file: StudyFile, text: &str) -> Result<Plan, StudyError> {
        if file.study.design.as_deref() == Some(OPTIMIZE) {
            return self.build_optimization(file, text);
        }
        self.no_search_keys(&file)?;
        self.build_plan(file, text, false)
    }

    /// An optimization: its problem checked, its variables as the axes of the box's two
    /// corners (all low, all high; zipped), the plan built as any other, its variables' keys
    /// in the messages, and its resume identity.
    fn build_optimization(&self, mut file: StudyFile, text: &str) -> Result<Plan, StudyError> {
        let optimization = self.search_problem(&mut file)?;
        let mut plan = self
            .build_plan(file, text, true)
            .map_err(as_variable_error)?;
        self.bounds_break_no_rule_alone(&plan, &optimization)?;
        plan.resume_sha256 = optimization_sha256(&plan, &optimization);
        for o in optimization.outputs() {
            if !plan.columns.contains(&o) {
                plan.columns.push(o);
            }
        }
        plan.optimization = Some(optimization);
        Ok(plan)
    }

    /// Check and expand a parsed grid or sampled study, in the order the errors are reported
    /// (`search`: an optimization's, whose axes are its variables).
    fn build_plan(&self, file: StudyFile, text: &str, search: bool) -> Result<Plan, StudyError> {
        let name = self.study_name(&file.study)?;
        let (base, base_fields) = self.base(&file.base)?;
        let (axes, dims) = self.grid(&file, &base, &base_fields)?;
        let columns = self.output_list("outputs.columns", file.outputs.columns.as_ref(), None)?;
        let design = DesignSpec {
            design: file.study.design.as_deref(),
            samples: file.study.samples,
            seed: file.study.seed,
        };
        let mut sampling = self.sampling(design, &file.uncertain, &base)?;
        let limits = self.limits(&file.limits, &columns)?;
        if let Some(sm) = &mut sampling {
            self.sampled_conflicts(sm, &axes, &base_fields, file.couplings, search)?;
        }
        let rows = sampling.as_ref().map(Sampling::rows);
        let total = self.grid_size(&axes, &dims, rows, file.study.max_points)?;
        let matrices =
            self.matrices(file.outputs.matrices.as_ref(), &columns, sampling.is_some())?;
        let expansion = Expansion {
            base: &base,
            base_table: &file.base,
            axes: &axes,
            dims: &dims,
            couplings: file.couplings,
            sampling: sampling.as_ref(),
        };
        let (points, plan_sha256) = self.expand(&expansion, total)?;
        self.axis_names_hide_no_quantity(&axes, &points)?;
        if let Some(sm) = &sampling {
            self.no_ramp_under_a_curve(sm, &points)?;
        }
        let resume_sha256 = resume_sha256(sampling.as_ref(), &points, &plan_sha256);
        let on_invalid = on_invalid(file.study.on_invalid, sampling.is_some());
        if on_invalid == OnInvalid::Error {
            self.refuse_invalid(
                &points,
                &axes,
                &base_fields,
                file.couplings,
                &base,
                &file.base,
            )?;
        }
        let path = self.path;
        Ok(Plan {
            path: path.to_path_buf(),
            file_name: path
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            name,
            description: file.study.description,
            study_sha256: sha256_hex(text.as_bytes()),
            plan_sha256,
            resume_sha256,
            base,
            base_table: file.base,
            base_fields,
            axes,
            dims,
            combine: file.study.combine,
            couplings: file.couplings,
            on_invalid,
            columns,
            matrices,
            sampling,
            limits,
            optimization: None,
            curves: Vec::new(),
            points,
        })
    }

    /// The axes, each checked on `[base]` and then together, and the grid's dimensions.
    fn grid(
        &self,
        file: &StudyFile,
        base: &Params,
        base_fields: &[String],
    ) -> Result<(Vec<Axis>, Vec<Dim>), StudyError> {
        self.axis_lengths(file)?;
        let axes = file
            .axis
            .iter()
            .enumerate()
            .map(|(a, spec)| self.axis(a, spec, base))
            .collect::<Result<Vec<_>, _>>()?;
        self.conflicts(&axes, base_fields, file.couplings)?;
        self.axis_names(&axes)?;
        let dims = self.dims(&file.axis, &axes, file.study.combine)?;
        Ok((axes, dims))
    }

    /// Refuse an axis that lists more values or sets than the study's cap on points, before
    /// any value is checked: such an axis alone puts the grid above the cap (every other
    /// axis has at least one value), which [`Builder::grid_size`] would refuse only after
    /// every value had been type-checked (50 MB of `values` took 88 s and 2.6 GB). An invalid
    /// `max_points` is left to `grid_size`, which names it.
    fn axis_lengths(&self, file: &StudyFile) -> Result<(), StudyError> {
        let cap = match file.study.max_points {
            Some(m) if m == 0 || m > SHARDED_MAX_POINTS => return Ok(()),
            Some(m) => m,
            None => DEFAULT_MAX_POINTS,
        };
        for (a, spec) in file.axis.iter().enumerate() {
            let lists = [
                (
                    "values",
                    spec.values
                        .as_ref()
                        .and_then(|v| v.as_array())
                        .map(Vec::len),
                ),
                ("sets", spec.sets.as_ref().map(Vec::len)),
            ];
            for (what, n) in lists {
                if let Some(n) = n.filter(|&n| n > cap) {
                    return Err(self.err(
                        format!("axis[{a}].{what}"),
                        format!("{n} {what}, more than the study's cap of {cap} points (study.max_points) allows: the grid would exceed it"),
                    ));
                }
            }
        }
        Ok(())
    }

    /// `[study] name`, or the file stem; it must pass [`name_rule_broken`].
    fn study_name(&self, study: &StudySection) -> Result<String, StudyError> {
        let stem = self
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "study".into());
        let name = study.name.clone().unwrap_or(stem);
        let Some(rule) = name_rule_broken(&name) else {
            return Ok(name);
        };
        let origin = if study.name.is_some() {
            "`[study] name`"
        } else {
            "the study name (the file stem, unless `[study] name` is set)"
        };
        Err(self.err(
            "study.name",
            format!("{origin} `{}` {rule}", excerpt(&name)),
        ))
    }

    /// `[base]` applied to the defaults, and the fields it sets.
    fn base(&self, table: &toml::Table) -> Result<(Params, Vec<String>), StudyError> {
        let mut base = Params::default();
        overrides::apply_table(&mut base, table, "base", &[]).map_err(|e| self.key_err(e))?;
        let fields = overrides::fields_set_by(table, &[]);
        if fields.iter().any(|f| f == "zeta_f") {
            return Err(self.err("base.zeta_f", ZETA_F_DERIVED));
        }
        Ok((base, fields))
    }
}

#[cfg(test)]
mod tests {
    use crate::study::testing::{key_of, plan};

    #[test]
    fn bad_axes_name_their_keys() {
        let cases = [
            ("[[axis]]\nparam = \"l_gg\"\nvalues = [1.0]\n", "axis[0].param"),
            ("[[axis]]\nparam = \"l_g\"\n", "axis[0]"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\nfrom = 1.0\n", "axis[0]"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\nsteps = 0\n", "axis[0].steps"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 12.0\n", "axis[0].steps"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 4.0\nto = 4.0\nsteps = 3\n", "axis[0].to"),
            ("[[axis]]\nparam = \"l_g\"\nfrom = 0.0\nto = 4.0\nsteps = 3\nscale = \"log\"\n", "axis[0].from"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = { from = 4.0, to = 8.0 }\n", "axis[0].values.steps"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [\"long\"]\n", "axis[0].values[0]"),
            ("[[axis]]\nparam = \"times\"\nfrom = 1.0\nto = 2.0\nsteps = 1\n", "axis[0].param"),
            ("[[axis]]\nsets = [{label = \"a\"}]\n", "axis[0].name"),
            ("[[axis]]\nname = \"s\"\nsets = [{n_v = 2}]\n", "axis[0].sets[0]"),
            ("[[axis]]\nname = \"s\"\nsets = [{label = \"a\", n_vv = 2}]\n", "axis[0].sets[0].n_vv"),
            ("[[axis]]\nname = \"s\"\nsets = [{label = \"a\"}, {label = \"a\"}]\n", "axis[0].sets[1].label"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n[[axis]]\nparam = \"l_g\"\nvalues = [9.0]\n", "axis[1].param"),
            ("[[axis]]\nparam = \"l_g\"\nvalues = [8.0]\n[[axis]]\nparam = \"d\"\nname = \"l_g\"\nvalues = [3.0]\n", "axis[1].name"),
            ("[[axis]]\nparam = \"l_g\"\nname = \"theta_deg\"\nvalues = [8.0]\n", "axis[0].name"),
            ("[outputs]\ncolumns = [\"theta\"]\n", "outputs.columns[0]"),
            ("[outputs]\nmatrices = [\"t_max_abs_theta\"]\n", "outputs.matrices[0]"),
            ("[study]\nname = \"../x\"\n", "study.name"),
            ("[study]\nmax_points = 0\n", "study.max_points"),
            ("model = \"rigid_rigid\"\n", "model"),
        ];
        for (text, key) in cases {
            let e = plan(text).unwrap_err();
            assert_eq!(key_of(e).0, key, "{text}");
        }
    }
}
