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
use tipoff_plot::{labels, Histogram, IndexBars, PlotError, Scatter, SCATTER_POINTS};

/// The short symbol of a quantity for a bar's tick (`p_max` -> `P_{max}`, `mass_ratio` ->
/// `M_{r}`): the last word of its display label, before any ` = `.
fn symbol(name: &str) -> String {
    let l = labels::label(name);
    let l = l.split(" = ").next().unwrap_or(&l);
    l.rsplit(' ').next().unwrap_or(l).to_string()
}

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

fn num_text(x: f64) -> String {
    tipoff_study::text::num(x)
}

/// `dir/table.json` parsed, when it is a sampled study's (its `metadata.design` an object).
pub(crate) fn sampled_table(dir: &Path) -> Result<Option<Json>, PlotError> {
    let Some(doc) = read_json(&dir.join("table.json"))? else {
        return Ok(None);
    };
    Ok(doc["metadata"]["design"].is_object().then_some(doc))
}

/// Every figure of a sampled study's directory (`table` is its parsed `table.json`).
pub(crate) fn plot_sampled(
    dir: &Path,
    out: &Path,
    table: &Json,
) -> Result<Vec<PathBuf>, PlotError> {
    let bad = |reason: String| PlotError::Format {
        path: dir.join("table.json"),
        reason,
    };
    let meta = &table["metadata"];
    let design = &meta["design"];
    let columns = table["columns"]
        .as_array()
        .ok_or_else(|| bad("no `columns`".into()))?;
    let rows = table["rows"]
        .as_array()
        .ok_or_else(|| bad("no `rows`".into()))?;
    let axes: Vec<String> = meta["axes"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|x| x["name"].as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let uncertain: Vec<String> = design["uncertain"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|u| u["param"].as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let stats = read_json(&dir.join("stats.json"))?;
    let sensitivity = read_json(&dir.join("sensitivity.json"))?;
    let outputs: Vec<(String, String)> = columns
        .iter()
        .filter(|c| c["kind"] == "output" && c["unit"].is_string())
        .map(|c| {
            (
                c["name"].as_str().unwrap_or_default().to_string(),
                c["unit"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect();
    let ok = |r: &&Json| r["status"] == "ok";
    let value = |r: &Json, name: &str| r[name].as_f64();
    let group_key = |r: &Json| -> String {
        axes.iter()
            .map(|a| format!("{a} = {}", tipoff_study::text::json_text(&r[a])))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let study = meta["study"].as_str().unwrap_or("study").to_string();
    let mut written = Vec::new();
    for (name, unit) in &outputs {
        let label = labels::with_unit(&labels::label(name), unit);
        // Histograms: one sample per grid point, in table order.
        let mut samples: Vec<(String, Vec<f64>)> = Vec::new();
        for r in rows.iter().filter(ok) {
            let Some(v) = value(r, name) else { continue };
            let key = group_key(r);
            match samples.last_mut() {
                Some((k, vs)) if *k == key => vs.push(v),
                _ => samples.push((key, vec![v])),
            }
        }
        if samples.is_empty() {
            continue;
        }
        let s = stats
            .as_ref()
            .filter(|_| axes.is_empty())
            .map(|s| &s[name.as_str()]);
        let mut percentiles = Vec::new();
        let mut limits = Vec::new();
        let mut note = format!(
            "{} ok launches",
            samples.iter().map(|s| s.1.len()).sum::<usize>()
        );
        if let Some(s) = s {
            for p in ["1", "50", "99"] {
                if let Some(x) = s["percentiles"][p]["value"].as_f64() {
                    percentiles.push((format!("P{p} = {}", short(x)), x));
                }
            }
            let l = &s["limit"];
            if let Some(m) = l["abs_max"].as_f64() {
                limits.push((format!("-{}", short(m)), -m));
                limits.push((format!("+{}", short(m)), m));
            }
            for k in ["min", "max"] {
                if let Some(m) = l[k].as_f64() {
                    limits.push((format!("{k} {}", short(m)), m));
                }
            }
            if let (Some(ev), Some(p)) = (l["event"].as_str(), l["p"].as_f64()) {
                let ci = &l["ci"];
                note.push_str(&format!(
                    "; P({ev}) = {} [{}, {}] (95 % Wilson)",
                    short(p),
                    short(ci[0].as_f64().unwrap_or(f64::NAN)),
                    short(ci[1].as_f64().unwrap_or(f64::NAN))
                ));
            }
            if let (Some(m), Some(sd)) = (s["mean"].as_f64(), s["sd"].as_f64()) {
                note.push_str(&format!("; mean {}, sd {}", short(m), short(sd)));
            }
        }
        let hist = Histogram {
            title: format!("{}: {label}", labels::typeset(&study)),
            note,
            x_label: label.clone(),
            samples,
            percentiles,
            limits,
        };
        written.extend(tipoff_plot::histogram(
            &hist,
            &out.join(format!("hist_{name}")),
        )?);
        if !axes.is_empty() {
            continue;
        }
        let ok_count = rows.iter().filter(ok).count();
        let panels: Vec<(String, Vec<(f64, f64)>)> = uncertain
            .iter()
            .map(|u| {
                let pts = rows
                    .iter()
                    .filter(ok)
                    .filter_map(|r| Some((value(r, u)?, value(r, name)?)))
                    .take(SCATTER_POINTS)
                    .collect();
                (labels::label(u), pts)
            })
            .collect();
        if !panels.is_empty() {
            let sc = Scatter {
                title: format!(
                    "{}: {} against each uncertain input{}",
                    labels::typeset(&study),
                    labels::label(name),
                    match ok_count > SCATTER_POINTS {
                        true => format!(" (the first {SCATTER_POINTS} of {ok_count} launches)"),
                        false => String::new(),
                    }
                ),
                y_label: label.clone(),
                panels,
            };
            written.extend(tipoff_plot::scatter_panels(
                &sc,
                &out.join(format!("scatter_{name}")),
            )?);
        }
        if let Some(sj) = sensitivity
            .as_ref()
            .map(|s| &s[name.as_str()])
            .filter(|s| s.is_object())
        {
            let f = |v: &Json| v.as_f64().unwrap_or(f64::NAN);
            let bars: Vec<_> = uncertain
                .iter()
                .map(|u| {
                    let i = &sj[u.as_str()];
                    (
                        symbol(u),
                        f(&i["S1"]),
                        (f(&i["S1_ci"][0]), f(&i["S1_ci"][1])),
                        f(&i["ST"]),
                        (f(&i["ST_ci"][0]), f(&i["ST_ci"][1])),
                    )
                })
                .collect();
            let used = sj[uncertain[0].as_str()]["n_used"].as_u64().unwrap_or(0);
            let base = sj[uncertain[0].as_str()]["n_base"].as_u64().unwrap_or(0);
            let b = IndexBars {
                title: format!("{}: Sobol' indices of the {}", labels::typeset(&study), labels::label(name)),
                note: format!("{used} of {base} base samples used; bars: estimate, whiskers: bootstrap 95 % interval"),
                bars,
            };
            written.extend(tipoff_plot::index_bars(
                &b,
                &out.join(format!("sobol_{name}")),
            )?);
        }
    }
    if written.is_empty() {
        return Err(PlotError::NothingToPlot {
            dir: dir.to_path_buf(),
            expected: "a sampled study with at least one ok launch (its table has none)".into(),
        });
    }
    Ok(written)
}

/// Four significant digits, for notes and marker labels.
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return num_text(x);
    }
    let digits = 4 - 1 - x.abs().log10().floor() as i32;
    if (-4..=8).contains(&digits) {
        format!("{:.*}", digits.max(0) as usize, x)
    } else {
        format!("{x:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_numbers_keep_four_significant_digits() {
        assert_eq!(short(-27.8787), "-27.88");
        assert_eq!(short(0.0001), "0.0001000");
        assert_eq!(short(12345.0), "12345");
        assert_eq!(short(1.5e-7), "1.500e-7");
    }
}
