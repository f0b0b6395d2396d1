//! `sweep report DIR` (and `sweep run --report`): one self-contained HTML page of a results
//! directory, `DIR/report.html` -- the study file, the plan, the fixed design, the outcome
//! counts, the key numbers with units (statistics, sensitivity indices, the optimum), every
//! figure (drawn first if the directory has none) and the points that are not `ok` with their
//! reasons. The page embeds its figures as `data:` URIs and loads nothing: it can be mailed or
//! archived as one file.
//!
//! The page is made of the directory's files only (plus the study file, when found), in a
//! fixed order, with no date: the same directory gives the same bytes.

mod html;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde_json::Value as Json;
use tipoff_study::results::{self, Table};
use tipoff_study::text::{json_text, num};
use tipoff_study::{quantity_unit, Plan};

use crate::figures;
use html::{Cell, Page};

/// The report's file name in the results directory.
pub const REPORT_FILE: &str = "report.html";

/// Points not `ok` listed in full; beyond, the page gives their count.
const MAX_LISTED: usize = 500;

/// What a results directory holds that the page reports on.
enum Holds {
    /// A grid or sampled study's tables (`table.json`), and the raw metadata object.
    Study(Box<Table>, Json),
    /// An optimization's `optimum.json` (and `evaluations.csv`).
    Optimization(Json),
}

/// Write `dir/report.html` (or `out`) and return its path. `study`: the study file, when the
/// caller knows it (else `studies/<study file>` is looked for, relative to the working
/// directory). Draws the figures into `dir/figures` first if there are none.
pub fn write(dir: &Path, study: Option<&Path>, out: Option<&Path>) -> Result<PathBuf> {
    let holds = read(dir)?;
    let figures_dir = dir.join("figures");
    if pngs(&figures_dir)?.is_empty() {
        figures::plot_dir(dir, &figures_dir, &[])
            .with_context(|| format!("cannot draw the figures of {}", dir.display()))?;
    }
    let mut page = match &holds {
        Holds::Study(t, meta) => study_page(t, meta, study)?,
        Holds::Optimization(o) => optimization_page(o, dir, study)?,
    };
    statistics(&mut page, dir)?;
    figure_section(&mut page, &figures_dir)?;
    if let Holds::Study(t, _) = &holds {
        not_ok(&mut page, t);
    }
    let path = out.map_or_else(|| dir.join(REPORT_FILE), Path::to_path_buf);
    tipoff_study::atomic::write_atomic(&path, page.finish().as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

/// What `dir` holds: a study's `table.json` or an optimization's `optimum.json`.
fn read(dir: &Path) -> Result<Holds> {
    if dir.join("table.json").is_file() {
        let table = results::read(dir)?;
        let raw: Json = serde_json::from_slice(&std::fs::read(dir.join("table.json"))?)?;
        return Ok(Holds::Study(Box::new(table), raw["metadata"].clone()));
    }
    let optimum = dir.join("optimum.json");
    if optimum.is_file() {
        let text = std::fs::read(&optimum)
            .with_context(|| format!("cannot read {}", optimum.display()))?;
        let o: Json = serde_json::from_slice(&text)
            .with_context(|| format!("{}: not valid JSON", optimum.display()))?;
        return Ok(Holds::Optimization(o));
    }
    anyhow::bail!(
        "{}: nothing to report: it holds neither table.json (a study's tables) nor optimum.json (an optimization's)",
        dir.display()
    )
}

/// The study file: `given`, or `studies/<file_name>` if it exists.
fn find_study(given: Option<&Path>, file_name: &str) -> Option<PathBuf> {
    match given {
        Some(p) => Some(p.to_path_buf()),
        None => Some(Path::new("studies").join(file_name)).filter(|p| p.is_file()),
    }
}

/// The header, study file, plan, fixed design and outcome of a study's tables.
fn study_page(t: &Table, meta: &Json, study: Option<&Path>) -> Result<Page> {
    let m = &t.metadata;
    let mut page = Page::new(&format!("Study {}", m.study));
    if let Some(d) = &m.description {
        page.paragraph(d, None);
    }
    page.paragraph(
        &format!(
            "Solver {} {} (build {}), sweep {}; study file {} (sha256 {}), plan {}.",
            m.solver.name,
            m.solver.version,
            m.solver.fingerprint,
            m.sweep_version,
            m.study_file,
            &m.study_sha256[..16],
            &m.plan_sha256[..16]
        ),
        Some("note"),
    );
    study_file(&mut page, find_study(study, &m.study_file), Some(m))?;
    plan(&mut page, t, meta);
    fixed(&mut page, meta);
    outcome(&mut page, &m.totals);
    output_ranges(&mut page, t);
    Ok(page)
}

/// Each numeric output's smallest and largest value over the `ok` points, and where.
fn output_ranges(page: &mut Page, t: &Table) {
    let ok: Vec<&results::Row> = t.rows.iter().filter(|r| r.is_ok()).collect();
    let mut rows = Vec::new();
    for c in t.outputs() {
        let values: Vec<(f64, &results::Row)> = ok
            .iter()
            .filter_map(|r| r.number(&c.name).map(|x| (x, *r)))
            .collect();
        let lo = values.iter().min_by(|a, b| a.0.total_cmp(&b.0));
        let hi = values.iter().max_by(|a, b| a.0.total_cmp(&b.0));
        let (Some(lo), Some(hi)) = (lo, hi) else {
            continue;
        };
        rows.push(vec![
            Cell::text(&c.name),
            Cell::text(c.unit_text()),
            Cell::Num(Sig(lo.0).to_string()),
            Cell::Num(json_text(lo.1.get("index"))),
            Cell::Num(Sig(hi.0).to_string()),
            Cell::Num(json_text(hi.1.get("index"))),
            Cell::text(&c.description),
        ]);
    }
    if rows.is_empty() {
        return;
    }
    page.heading("outputs", "Outputs over the ok points");
    page.table(
        &[
            "output", "unit", "min", "at index", "max", "at index", "what",
        ],
        &rows,
    );
}

/// The study file's text, checked against the tables' hashes when they are known.
fn study_file(
    page: &mut Page,
    path: Option<PathBuf>,
    meta: Option<&results::Metadata>,
) -> Result<()> {
    page.heading("study", "Study file");
    let Some(path) = path else {
        page.paragraph(
            "The study file was not found (give it with --study FILE).",
            Some("note"),
        );
        return Ok(());
    };
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read the study file {}", path.display()))?;
    match meta {
        Some(m) => match Plan::from_file(&path) {
            Ok(p) if p.study_sha256 == m.study_sha256 => page.paragraph(
                &format!("{} (the file the tables were computed from):", path.display()),
                None,
            ),
            Ok(p) if p.plan_sha256 == m.plan_sha256 => page.paragraph(
                &format!(
                    "{}: edited since the tables were written, the same plan (every point the same launch):",
                    path.display()
                ),
                Some("note"),
            ),
            _ => page.paragraph(
                &format!(
                    "{}: changed since the tables were written (another plan): the tables are not this file's.",
                    path.display()
                ),
                Some("bad"),
            ),
        },
        None => page.paragraph(&format!("{} (found by the study's name):", path.display()), None),
    }
    page.pre(&text);
    Ok(())
}

/// The plan: grid, design, axes, couplings, limits.
fn plan(page: &mut Page, t: &Table, meta: &Json) {
    let m = &t.metadata;
    page.heading("plan", "Plan");
    page.paragraph(
        &format!(
            "{} points: {} ({}).",
            t.rows.len(),
            m.grid,
            json_text(&meta["combine"])
        ),
        None,
    );
    if let Some(s) = m.design.sampled() {
        page.paragraph(
            &format!(
                "Sampled design: {} of {} samples (seed {}), {} rows at each grid point.",
                s.kind, s.samples, s.seed, s.rows_per_grid_point
            ),
            None,
        );
        let rows: Vec<Vec<Cell>> = s
            .uncertain
            .iter()
            .map(|u| vec![Cell::text(&u.param), Cell::text(&u.distribution)])
            .collect();
        page.table(&["uncertain", "distribution"], &rows);
    }
    let rows: Vec<Vec<Cell>> = m
        .axes
        .iter()
        .map(|a| {
            let first = a.values.first().map(json_text).unwrap_or_default();
            let last = a.values.last().map(json_text).unwrap_or_default();
            vec![
                Cell::text(&a.name),
                Cell::text(a.param.clone().unwrap_or_else(|| "(sets)".into())),
                Cell::Num(a.values.len().to_string()),
                Cell::text(format!("{first} .. {last}")),
                Cell::text(unit_of(a.param.as_deref().unwrap_or(&a.name))),
            ]
        })
        .collect();
    if !rows.is_empty() {
        page.table(
            &["axis", "parameter", "values", "from .. to", "unit"],
            &rows,
        );
    }
    for key in ["couplings", "limits"] {
        let v = &meta[key];
        if !v.is_null() && v.as_object().is_none_or(|o| !o.is_empty()) {
            page.paragraph(&format!("{key}: {}", json_text(v)), None);
        }
    }
}

/// The unit of a quantity, `-` when it has none.
fn unit_of(name: &str) -> String {
    quantity_unit(name).unwrap_or("-").to_string()
}

/// The unit of a quantity; for an angle in radians also its value in degrees.
fn unit_with_degrees(name: &str, v: &Json) -> String {
    let unit = unit_of(name);
    match v.as_f64() {
        Some(x) if unit == "rad" => format!("rad (= {} deg)", Sig(x.to_degrees())),
        _ => unit,
    }
}

/// Every quantity the same at all points: the design the axes vary about.
fn fixed(page: &mut Page, meta: &Json) {
    let Some(fixed) = meta["fixed"].as_object() else {
        return;
    };
    page.heading("fixed", "Fixed design (the same at every point)");
    let rows: Vec<Vec<Cell>> = fixed
        .iter()
        .map(|(k, v)| {
            let value = v.as_f64().map_or_else(|| json_text(v), num);
            vec![
                Cell::text(k),
                Cell::Num(value),
                Cell::text(unit_with_degrees(k, v)),
            ]
        })
        .collect();
    page.table(&["quantity", "value", "unit"], &rows);
}

/// The count of points per status.
fn outcome(page: &mut Page, totals: &std::collections::BTreeMap<String, u64>) {
    page.heading("outcome", "Outcome");
    let order = ["points", "ok", "out_of_regime", "invalid", "failed"];
    let rows: Vec<Vec<Cell>> = order
        .iter()
        .filter_map(|k| {
            totals
                .get(*k)
                .map(|n| vec![Cell::text(*k), Cell::Num(n.to_string())])
        })
        .collect();
    page.table(&["status", "points"], &rows);
    let not_ok =
        totals.get("points").copied().unwrap_or(0) - totals.get("ok").copied().unwrap_or(0);
    if not_ok > 0 {
        page.paragraph(
            "Out-of-regime points lie outside the model's validity regime (docs/REGIME.md) and invalid points break a parameter rule: findings, listed with their reasons at the end. Failed points are launches the solver could not finish.",
            Some("note"),
        );
    }
}

/// The optimum of an optimization: its search, design, objective, constraints and
/// verification.
fn optimization_page(o: &Json, dir: &Path, study: Option<&Path>) -> Result<Page> {
    let name = o["study"].as_str().unwrap_or("?");
    let mut page = Page::new(&format!("Optimization {name}"));
    page.paragraph(
        &format!(
            "Method {}, {} evaluations: {} ({}).",
            json_text(&o["method"]),
            json_text(&o["evaluations"]),
            json_text(&o["status"]),
            o["stop"].as_str().unwrap_or("")
        ),
        None,
    );
    study_file(&mut page, find_study(study, &format!("{name}.toml")), None)?;
    page.heading("optimum", "Optimum");
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    if let Some(design) = o["design"].as_object() {
        for (k, v) in design {
            rows.push(vec![
                Cell::text(format!("design: {k}")),
                Cell::Num(json_text(v)),
                Cell::text(unit_of(k)),
            ]);
        }
    }
    let obj = &o["objective"];
    rows.push(vec![
        Cell::text(format!(
            "objective: {} {}",
            json_text(&obj["sense"]),
            json_text(&obj["name"])
        )),
        Cell::Num(json_text(&obj["value"])),
        Cell::text(obj["name"].as_str().map(unit_of).unwrap_or_default()),
    ]);
    page.table(&["", "value", "unit"], &rows);
    for (key, title) in [
        ("constraints", "Constraints at the optimum"),
        ("verification", "Verification"),
    ] {
        if !o[key].is_null() {
            page.paragraph(title, None);
            page.pre(&serde_json::to_string_pretty(&o[key])?);
        }
    }
    let evaluations = dir.join("evaluations.csv");
    if evaluations.is_file() {
        page.paragraph("Every design evaluated (evaluations.csv):", None);
        csv_table(&mut page, &evaluations, &[])?;
    }
    Ok(page)
}

/// The statistics and sensitivity indices of a sampled design, when written.
fn statistics(page: &mut Page, dir: &Path) -> Result<()> {
    let stats = dir.join("stats.csv");
    if stats.is_file() {
        page.heading("statistics", "Statistics (95 % intervals)");
        let cols = [
            "output",
            "unit",
            "n",
            "mean",
            "sd",
            "p5",
            "p50",
            "p95",
            "min",
            "max",
            "limit",
            "exceed",
            "p_exceed",
            "p_exceed_lo",
            "p_exceed_hi",
        ];
        csv_table(page, &stats, &cols)?;
    }
    let sens = dir.join("sensitivity.csv");
    if sens.is_file() {
        page.heading(
            "sensitivity",
            "Sensitivity (Sobol' indices, 95 % intervals)",
        );
        let cols = [
            "output", "param", "S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi",
        ];
        csv_table(page, &sens, &cols)?;
    }
    Ok(())
}

/// A CSV file as a table: the columns `cols` (all when empty), numbers right-aligned.
fn csv_table(page: &mut Page, path: &Path, cols: &[&str]) -> Result<()> {
    let mut r =
        csv::Reader::from_path(path).with_context(|| format!("cannot read {}", path.display()))?;
    let header: Vec<String> = r.headers()?.iter().map(String::from).collect();
    let wanted: Vec<usize> = if cols.is_empty() {
        (0..header.len()).collect()
    } else {
        cols.iter()
            .filter_map(|c| header.iter().position(|h| h == c))
            .collect()
    };
    let mut rows = Vec::new();
    for rec in r.records() {
        let rec = rec.with_context(|| format!("cannot read {}", path.display()))?;
        rows.push(
            wanted
                .iter()
                .map(|&i| cell(rec.get(i).unwrap_or("")))
                .collect(),
        );
    }
    let names: Vec<&str> = wanted.iter().map(|&i| header[i].as_str()).collect();
    page.table(&names, &rows);
    Ok(())
}

/// A CSV cell: a number shortened to 6 significant digits for reading (the files keep every
/// digit), text as it is.
fn cell(text: &str) -> Cell {
    match text.parse::<f64>() {
        Ok(x) if !text.is_empty() => Cell::Num(format!("{}", Sig(x))),
        _ => Cell::text(text),
    }
}

/// A number to 6 significant digits, plain or in exponent form like [`num`].
struct Sig(f64);

impl std::fmt::Display for Sig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() {
            return write!(f, "{}", num(x));
        }
        let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
        write!(f, "{}", num(rounded))
    }
}

/// The PNG files of `dir`, by name (none when it does not exist).
fn pngs(dir: &Path) -> Result<Vec<PathBuf>> {
    if !dir.is_dir() {
        return Ok(Vec::new());
    }
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "png"))
        .collect();
    found.sort();
    Ok(found)
}

/// Every figure of the directory, embedded.
fn figure_section(page: &mut Page, dir: &Path) -> Result<()> {
    page.heading("figures", "Figures");
    for png in pngs(dir)? {
        let bytes =
            std::fs::read(&png).with_context(|| format!("cannot read {}", png.display()))?;
        let name = png
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        page.png(&bytes, &name);
    }
    Ok(())
}

/// The points that are not `ok`, with their axis values and reasons.
fn not_ok(page: &mut Page, t: &Table) {
    let bad: Vec<&results::Row> = t.rows.iter().filter(|r| !r.is_ok()).collect();
    if bad.is_empty() {
        return;
    }
    page.heading("not-ok", &format!("Points not ok ({})", bad.len()));
    let axes: Vec<&str> = t.metadata.axes.iter().map(|a| a.name.as_str()).collect();
    let mut header = vec!["index"];
    header.extend(&axes);
    header.extend(["status", "reason"]);
    let rows: Vec<Vec<Cell>> = bad
        .iter()
        .take(MAX_LISTED)
        .map(|r| {
            let mut row = vec![Cell::Num(json_text(r.get("index")))];
            row.extend(axes.iter().map(|a| Cell::text(json_text(r.get(a)))));
            row.push(Cell::text(json_text(r.get("status"))));
            row.push(Cell::text(r.get("error").as_str().unwrap_or("")));
            row
        })
        .collect();
    page.table(&header, &rows);
    if bad.len() > MAX_LISTED {
        page.paragraph(
            &format!(
                "... and {} more (table.csv has every point).",
                bad.len() - MAX_LISTED
            ),
            Some("note"),
        );
    }
}
