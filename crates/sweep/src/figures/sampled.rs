//! The figures of a sampled study's results directory: per numeric output a histogram with
//! its percentiles and limits marked (`hist_<output>`), the output against each uncertain
//! input (`scatter_<output>`, one panel per input), and for a Saltelli study the first-order
//! and total Sobol' indices with their intervals (`sobol_<output>`).
//!
//! Read from the directory's `table.json` (one row per launch: the sampled values and the
//! outputs), `stats.json` (percentiles, limits) and `sensitivity.json`. Only ok launches are
//! drawn (the tables leave the others' outputs empty). With grid axes the histograms overlay
//! one outline per grid point; scatter and index figures are drawn for studies without axes.
//! The charts themselves are `tipoff_plot`'s.

use std::path::{Path, PathBuf};

use serde_json::Value as Json;
use tipoff_plot::format::four_digits;
use tipoff_plot::{labels, Histogram, IndexBars, PlotError, Scatter, SCATTER_POINTS};
use tipoff_study::results::{Row, Table};

/// The short symbol of a quantity for a bar's tick (`p_max` -> `P_{max}`, `mass_ratio` ->
/// `M_{r}`): the last word of its display label, before any ` = `.
fn symbol(name: &str) -> String {
    let l = labels::label(name);
    let l = l.split(" = ").next().unwrap_or(&l);
    l.rsplit(' ').next().unwrap_or(l).to_string()
}

/// The display label of uncertain input `name` with its unit, and the factor its values are
/// drawn with: angles in degrees (the tables' unit for every output angle), so `theta_e` in
/// rad is drawn in deg (`elevation θ_{E} (deg)`, values x 180/π); other inputs in their unit.
fn input_axis(name: &str) -> (String, f64) {
    match labels::param_unit(name) {
        "rad" => (
            labels::with_unit(&labels::label(name), "deg"),
            180.0 / std::f64::consts::PI,
        ),
        unit => (labels::with_unit(&labels::label(name), unit), 1.0),
    }
}

/// A limit's event as `stats.json` writes it (`|theta_dot_deg| > 30`) for a reader: the
/// output's symbol for its name and the unit after the number (`|θ′(t_{R})| > 30 deg/s`).
fn event_text(event: &str, name: &str, unit: &str) -> String {
    let text = event.replace(name, &symbol(name));
    match unit.trim() {
        "" | "-" => text,
        u => format!("{text} {u}"),
    }
}

/// `path` parsed as JSON, `None` when there is no such file.
fn read_json(path: &Path) -> Result<Option<Json>, PlotError> {
    if !path.is_file() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path).map_err(PlotError::io("read", path))?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| PlotError::Format {
            path: path.to_path_buf(),
            reason: format!("not valid JSON: {e}"),
        })
}

/// Every figure of a sampled study's directory (`table` is its `table.json`, a sampled
/// design's).
pub(crate) fn plot_sampled(
    dir: &Path,
    out: &Path,
    table: &Table,
) -> Result<Vec<PathBuf>, PlotError> {
    let study = Sampled {
        out,
        table,
        axes: table
            .metadata
            .axes
            .iter()
            .map(|a| a.name.as_str())
            .collect(),
        uncertain: table
            .metadata
            .design
            .sampled()
            .map(|d| d.uncertain.iter().map(|u| u.param.as_str()).collect())
            .unwrap_or_default(),
        stats: read_json(&dir.join("stats.json"))?,
        sensitivity: read_json(&dir.join("sensitivity.json"))?,
    };
    let mut written = Vec::new();
    for o in table.outputs().filter(|c| c.unit.is_some()) {
        written.extend(study.figures(&o.name, o.unit_text())?);
    }
    if written.is_empty() {
        return Err(PlotError::NothingToPlot {
            dir: dir.to_path_buf(),
            expected: "a sampled study with at least one ok launch (its table has none)".into(),
        });
    }
    Ok(written)
}

/// A sampled study's results as its figures read them.
struct Sampled<'a> {
    /// Where the figures go.
    out: &'a Path,
    table: &'a Table,
    /// The grid axes (none: one sample).
    axes: Vec<&'a str>,
    /// The uncertain quantities.
    uncertain: Vec<&'a str>,
    /// `stats.json`, when there.
    stats: Option<Json>,
    /// `sensitivity.json`, when there (Saltelli designs).
    sensitivity: Option<Json>,
}

impl Sampled<'_> {
    /// The typeset study name, for titles.
    fn name(&self) -> String {
        labels::typeset(&self.table.metadata.study)
    }

    /// The ok rows.
    fn ok_rows(&self) -> impl Iterator<Item = &Row> {
        self.table.rows.iter().filter(|r| r.is_ok())
    }

    /// The figures of output `name` (in `unit`): its histogram and, for a study without grid
    /// axes, its scatter panels and Sobol' indices; none when no launch produced it.
    fn figures(&self, name: &str, unit: &str) -> Result<Vec<PathBuf>, PlotError> {
        let label = labels::with_unit(&labels::label(name), unit);
        let samples = self.samples(name);
        if samples.is_empty() {
            return Ok(Vec::new());
        }
        let hist = self.histogram(name, (&label, unit), samples);
        let mut written = tipoff_plot::histogram(&hist, &self.out.join(format!("hist_{name}")))?;
        if !self.axes.is_empty() {
            return Ok(written);
        }
        if let Some(sc) = self.scatter(name, &label) {
            let stem = self.out.join(format!("scatter_{name}"));
            written.extend(tipoff_plot::scatter_panels(&sc, &stem)?);
        }
        if let Some(b) = self.sobol(name) {
            let stem = self.out.join(format!("sobol_{name}"));
            written.extend(tipoff_plot::index_bars(&b, &stem)?);
        }
        Ok(written)
    }

    /// The values of `name` over the ok launches: one sample per grid point (labelled by its
    /// axis values), in table order.
    fn samples(&self, name: &str) -> Vec<(String, Vec<f64>)> {
        let group_key = |r: &Row| -> String {
            self.axes
                .iter()
                .map(|a| format!("{a} = {}", tipoff_study::text::json_text(&r[a])))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut samples: Vec<(String, Vec<f64>)> = Vec::new();
        for r in self.ok_rows() {
            let Some(v) = r.number(name) else { continue };
            let key = group_key(r);
            match samples.last_mut() {
                Some((k, vs)) if *k == key => vs.push(v),
                _ => samples.push((key, vec![v])),
            }
        }
        samples
    }

    /// The histogram of `name`; for a study without grid axes, its percentiles, limits and
    /// statistics from `stats.json`.
    fn histogram(
        &self,
        name: &str,
        (label, unit): (&str, &str),
        samples: Vec<(String, Vec<f64>)>,
    ) -> Histogram {
        let launches: usize = samples.iter().map(|s| s.1.len()).sum();
        let mut hist = Histogram {
            title: format!("{}: {label}", self.name()),
            note: format!("{launches} ok launches"),
            x_label: label.to_string(),
            samples,
            percentiles: Vec::new(),
            limits: Vec::new(),
        };
        if let Some(s) = self.stats.as_ref().filter(|_| self.axes.is_empty()) {
            mark(&mut hist, &s[name], name, unit);
        }
        hist
    }

    /// `name` against each uncertain input (the first [`SCATTER_POINTS`] ok launches).
    fn scatter(&self, name: &str, label: &str) -> Option<Scatter> {
        let ok_count = self.ok_rows().count();
        let panels: Vec<(String, Vec<(f64, f64)>)> = self
            .uncertain
            .iter()
            .map(|u| {
                let (axis, factor) = input_axis(u);
                let pts = self
                    .ok_rows()
                    .filter_map(|r| Some((factor * r.number(u)?, r.number(name)?)))
                    .take(SCATTER_POINTS)
                    .collect();
                (axis, pts)
            })
            .collect();
        let subset = match ok_count > SCATTER_POINTS {
            true => format!(" (the first {SCATTER_POINTS} of {ok_count} launches)"),
            false => String::new(),
        };
        (!panels.is_empty()).then(|| Scatter {
            title: format!(
                "{}: {} against each uncertain input{subset}",
                self.name(),
                labels::label(name),
            ),
            y_label: label.to_string(),
            panels,
        })
    }

    /// The Sobol' indices of `name` from `sensitivity.json`, when it has them.
    fn sobol(&self, name: &str) -> Option<IndexBars> {
        let sj = self
            .sensitivity
            .as_ref()
            .map(|s| &s[name])
            .filter(|s| s.is_object())?;
        let f = |v: &Json| v.as_f64().unwrap_or(f64::NAN);
        let bars: Vec<_> = self
            .uncertain
            .iter()
            .map(|u| {
                let i = &sj[u];
                (
                    symbol(u),
                    f(&i["S1"]),
                    (f(&i["S1_ci"][0]), f(&i["S1_ci"][1])),
                    f(&i["ST"]),
                    (f(&i["ST_ci"][0]), f(&i["ST_ci"][1])),
                )
            })
            .collect();
        let first = &sj[self.uncertain[0]];
        let used = first["n_used"].as_u64().unwrap_or(0);
        let base = first["n_base"].as_u64().unwrap_or(0);
        Some(IndexBars {
            title: format!("{}: Sobol' indices of the {}", self.name(), labels::label(name)),
            note: format!("{used} of {base} base samples used; bars: estimate, whiskers: bootstrap 95 % interval"),
            bars,
        })
    }
}

/// An output's entry of `stats.json` on its histogram: the P1, P50 and P99 percentiles, the
/// limits, and in the note the limit's exceedance with its interval, the mean and the sd.
fn mark(hist: &mut Histogram, s: &Json, name: &str, unit: &str) {
    for p in ["1", "50", "99"] {
        if let Some(x) = s["percentiles"][p]["value"].as_f64() {
            hist.percentiles
                .push((format!("P{p} = {}", four_digits(x)), x));
        }
    }
    let l = &s["limit"];
    if let Some(m) = l["abs_max"].as_f64() {
        hist.limits.push((format!("-{}", four_digits(m)), -m));
        hist.limits.push((format!("+{}", four_digits(m)), m));
    }
    for k in ["min", "max"] {
        if let Some(m) = l[k].as_f64() {
            hist.limits.push((format!("{k} {}", four_digits(m)), m));
        }
    }
    if let (Some(ev), Some(p)) = (l["event"].as_str(), l["p"].as_f64()) {
        let ci = &l["ci"];
        hist.note.push_str(&format!(
            "; P({}) = {} [{}, {}] (95 % Wilson)",
            event_text(ev, name, unit),
            four_digits(p),
            four_digits(ci[0].as_f64().unwrap_or(f64::NAN)),
            four_digits(ci[1].as_f64().unwrap_or(f64::NAN))
        ));
    }
    if let (Some(m), Some(sd)) = (s["mean"].as_f64(), s["sd"].as_f64()) {
        hist.note.push_str(&format!(
            "; mean {}, sd {}",
            four_digits(m),
            four_digits(sd)
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scatter_inputs_carry_their_unit_and_angles_are_in_degrees() {
        let (label, factor) = input_axis("theta_e");
        assert_eq!(label, "elevation θ_{E} (deg)");
        assert_eq!(factor * std::f64::consts::FRAC_PI_2, 90.0);
        assert_eq!(input_axis("p_max"), ("thrust P_{max} (N)".to_string(), 1.0));
    }

    #[test]
    fn a_limits_event_reads_with_the_outputs_symbol_and_unit() {
        assert_eq!(
            event_text("|theta_dot_deg| > 30", "theta_dot_deg", "deg/s"),
            "|θ′(t_{R})| > 30 deg/s"
        );
        assert_eq!(event_text("steps > 900", "steps", "-"), "steps > 900");
    }
}
