//! The figures of a launch's directory (`history.json`, as `sweep launch` writes it): the pitch
//! angle and rate of both formulations and the shoe forces against time, t_F and t_R marked;
//! with resting shoes that lifted off, the contact events (lift-offs, impacts, closures) as
//! points on the shoe forces and the gaps g_1, g_2 while the shoes are off (`shoe_gaps`). And
//! the overlay of several launches' pitch angle and rate, one curve each.

use std::path::{Path, PathBuf};

use serde_json::Value as Json;

use tipoff_plot::labels::typeset;
use tipoff_plot::{line_chart, LineChart, Marker, PlotError, Series};

/// `path` parsed as JSON.
fn read_json(path: &Path) -> Result<Json, PlotError> {
    let text = std::fs::read_to_string(path).map_err(PlotError::io("read", path))?;
    serde_json::from_str(&text).map_err(|e| PlotError::Format {
        path: path.to_path_buf(),
        reason: format!("not valid JSON: {e}"),
    })
}

/// A launch's history, as `sweep launch` writes it: `tipoff-launch/2` names each column with
/// its unit (`t_s`, `theta_deg`, `lambda_1_n`, ...; angles in deg); `tipoff-launch/1` files
/// (bare field names, SI units, angles in rad) are still read, converted.
pub(super) struct Launch {
    /// The parameter file's stem (`case3`), or the directory's name.
    name: String,
    /// The model in a few words, from `params` (`E.E., N_{v} = N_{g} = 10`); empty when the
    /// file has none.
    model: String,
    t: Vec<f64>,
    cols: serde_json::Map<String, Json>,
    t_f: f64,
    t_r: f64,
    /// Contact events of resting shoes: time, shoe (`rear`/`front`), kind
    /// (`lift_off`/`impact`/`closure`); empty for captive shoes and older files.
    events: Vec<(f64, String, String)>,
}

impl Launch {
    pub(super) fn load(path: &Path) -> Result<Launch, PlotError> {
        let doc = read_json(path)?;
        let bad = |reason: &str| PlotError::Format {
            path: path.to_path_buf(),
            reason: reason.to_string(),
        };
        let cols = doc["history"]
            .as_object()
            .cloned()
            .ok_or_else(|| bad("no `history` object (not a `sweep launch` history)"))?;
        let series = |k: &str| -> Option<Vec<f64>> {
            cols.get(k)?
                .as_array()
                .map(|a| a.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect())
        };
        let t = series("t_s")
            .or_else(|| series("t"))
            .ok_or_else(|| bad("no `history.t_s` array"))?;
        if t.is_empty() {
            return Err(bad("the history has no samples"));
        }
        // t_F: where the phase switches to tip_off (the last two-shoe sample is at t_F);
        // t_R: the last sample. The summary has both; it wins when present.
        let phase_switch = cols.get("phase").and_then(|p| p.as_array()).and_then(|p| {
            let i = p.iter().position(|s| s.as_str() == Some("tip_off"))?;
            Some(t[i.saturating_sub(1)])
        });
        let t_f = doc["summary"]["t_f"]
            .as_f64()
            .or(phase_switch)
            .unwrap_or(f64::NAN);
        let t_r = doc["summary"]["t_r"]
            .as_f64()
            .unwrap_or(*t.last().expect("non-empty"));
        let name = doc["metadata"]["params_file"]
            .as_str()
            .map(|f| f.strip_suffix(".toml").unwrap_or(f).to_string())
            .or_else(|| {
                path.parent()
                    .and_then(|d| d.file_name())
                    .map(|s| s.to_string_lossy().into_owned())
            })
            .unwrap_or_else(|| "launch".into());
        // `events` (tipoff-launch/3), else the summary's contact log.
        let list = doc["events"]
            .as_array()
            .filter(|a| !a.is_empty())
            .or_else(|| doc["summary"]["contact"]["events"].as_array());
        let events = list
            .into_iter()
            .flatten()
            .filter_map(|e| {
                let t = e["t_s"].as_f64().or_else(|| e["t"].as_f64())?;
                let text = |k: &str| e[k].as_str().unwrap_or("").to_string();
                Some((t, text("shoe"), text("kind")))
            })
            .collect();
        Ok(Launch {
            name,
            model: model_tag(&doc["params"]),
            t,
            cols,
            t_f,
            t_r,
            events,
        })
    }

    /// A history column (NaN for null) in its unit: `k` (a name with its unit, e.g.
    /// `theta_deg`) or, in a `tipoff-launch/1` file, `old` (e.g. `theta`, in rad) times
    /// `old_scale`; all NaN when absent.
    fn column(&self, k: &str, old: &str, old_scale: f64) -> Vec<f64> {
        let found = |name: &str, scale: f64| {
            self.cols
                .get(name)
                .and_then(|v| v.as_array())
                .map(|a| -> Vec<f64> {
                    a.iter()
                        .map(|v| v.as_f64().map_or(f64::NAN, |x| x * scale))
                        .collect()
                })
        };
        found(k, 1.0)
            .or_else(|| found(old, old_scale))
            .unwrap_or_else(|| vec![f64::NAN; self.t.len()])
    }

    fn points(&self, k: &str, old: &str, old_scale: f64) -> Vec<(f64, f64)> {
        self.t
            .iter()
            .copied()
            .zip(self.column(k, old, old_scale))
            .collect()
    }

    fn markers(&self, suffix: &str) -> Vec<Marker> {
        vec![
            Marker {
                x: self.t_f,
                label: format!("t_{{F}} = {:.4} s{suffix}", self.t_f),
            },
            Marker {
                x: self.t_r,
                label: format!("t_{{R}} = {:.4} s{suffix}", self.t_r),
            },
        ]
    }

    /// The contact events as point series at height `y(t)`: one series per kind that
    /// happened (lift-offs, impacts, closures), both shoes together.
    fn event_series(&self, y: impl Fn(f64) -> f64) -> Vec<Series> {
        [
            ("lift_off", "lift-offs"),
            ("impact", "impacts"),
            ("closure", "closures (the shoe stays on)"),
        ]
        .into_iter()
        .filter_map(|(kind, label)| {
            let points: Vec<(f64, f64)> = self
                .events
                .iter()
                .filter(|e| e.2 == kind)
                .map(|e| (e.0, y(e.0)))
                .collect();
            let shoes = |shoe: &str| self.events.iter().any(|e| e.2 == kind && e.1 == shoe);
            let which = match (shoes("rear"), shoes("front")) {
                (true, true) => "rear and front shoe",
                (true, false) => "rear shoe",
                _ => "front shoe",
            };
            (!points.is_empty()).then(|| Series {
                label: format!("{label}, {which} ({})", points.len()),
                points,
                dashed: false,
                points_only: true,
            })
        })
        .collect()
    }

    /// `points` (one per sample) with a NaN point before every sample where the shoe's
    /// `on` flag turns true (a closure or impact: the force jumps), splitting the line there.
    fn broken_at_closures(&self, points: &[(f64, f64)], on: &str) -> Vec<(f64, f64)> {
        let Some(flags) = self.cols.get(on).and_then(|v| v.as_array()) else {
            return points.to_vec();
        };
        let mut out = Vec::with_capacity(points.len() + 8);
        for (i, &p) in points.iter().enumerate() {
            let now = flags.get(i).and_then(Json::as_bool).unwrap_or(true);
            let before = i > 0 && flags.get(i - 1).and_then(Json::as_bool).unwrap_or(true);
            if i > 0 && now && !before {
                out.push((p.0, f64::NAN));
            }
            out.push(p);
        }
        out
    }

    /// A shoe's gap while it is off (`g_k` where `<shoe>_on` is false), in mm; NaN where it
    /// bears.
    fn gap_points(&self, gap: &str, on: &str) -> Vec<(f64, f64)> {
        let flags = |k: &str| -> Option<Vec<bool>> {
            let a = self.cols.get(k)?.as_array()?;
            Some(a.iter().map(|v| v.as_bool().unwrap_or(true)).collect())
        };
        let mut on = flags(on).unwrap_or_else(|| vec![true; self.t.len()]);
        if gap == "g_2_m" {
            // The front shoe has left the guideway in tip-off: no gap there.
            if let Some(phase) = self.cols.get("phase").and_then(|p| p.as_array()) {
                for (o, p) in on.iter_mut().zip(phase) {
                    *o |= p.as_str() == Some("tip_off");
                }
            }
        }
        self.points(gap, gap, 1.0)
            .into_iter()
            .zip(on)
            .map(|((t, g), on)| (t, if on { f64::NAN } else { g * 1e3 }))
            .collect()
    }

    /// `<what> of launch <name> (<model>)`.
    fn title(&self, what: &str) -> String {
        let name = typeset(&self.name);
        if self.model.is_empty() {
            format!("{what} of launch {name}")
        } else {
            format!("{what} of launch {name} ({})", self.model)
        }
    }

    /// Every chart of the launch, written into `out`: the pitch angle and rate, the shoe
    /// forces and, when a resting shoe lifted off, the gaps.
    pub(super) fn plot(&self, out: &Path) -> Result<Vec<PathBuf>, PlotError> {
        let mut charts: Vec<(&str, LineChart)> = PITCH
            .iter()
            .map(|p| (p.file, self.pitch_chart(p)))
            .collect();
        charts.push(("shoe_forces", self.force_chart()));
        if !self.events.is_empty() {
            charts.push(("shoe_gaps", self.gap_chart()));
        }
        let mut written = Vec::new();
        for (file, chart) in charts {
            written.extend(line_chart(&chart, &out.join(file))?);
        }
        Ok(written)
    }

    /// A pitch chart: the vehicle formulation, and the guideway formulation where defined.
    fn pitch_chart(&self, p: &Pitch) -> LineChart {
        let deg = 180.0 / std::f64::consts::PI;
        let with_finite = |s: Series| s.points.iter().any(|p| p.1.is_finite()).then_some(s);
        let (main, gw) = (p.vehicle.0, p.guideway.0);
        let series = [
            Series {
                label: p.vehicle.1.into(),
                points: self.points(&format!("{main}{}", p.suffix), main, deg),
                dashed: false,
                points_only: false,
            },
            Series {
                label: p.guideway.1.into(),
                points: self.points(&format!("{gw}{}", p.suffix), gw, deg),
                dashed: true,
                points_only: false,
            },
        ]
        .into_iter()
        .filter_map(with_finite)
        .collect();
        LineChart {
            title: self.title(p.what),
            x_label: "time t (s)".into(),
            y_label: p.y_label.into(),
            series,
            markers: self.markers(""),
            log_x: false,
            note: String::new(),
        }
    }

    /// The shoe forces; with contact events, broken at the closures and the events marked.
    fn force_chart(&self) -> LineChart {
        let mut forces = LineChart {
            title: self.title("Shoe forces λ_{1}, λ_{2}"),
            x_label: "time t (s)".into(),
            y_label: "shoe force (N)".into(),
            series: vec![
                Series {
                    label: "λ_{1}, rear shoe".into(),
                    points: self.points("lambda_1_n", "lambda_1", 1.0),
                    dashed: false,
                    points_only: false,
                },
                Series {
                    label: "λ_{2}, front shoe (0 after t_{F})".into(),
                    points: self.points("lambda_2_n", "lambda_2", 1.0),
                    dashed: false,
                    points_only: false,
                },
            ],
            markers: self.markers(""),
            log_x: false,
            note: if self.model.starts_with("E.") {
                RINGING.into()
            } else {
                String::new()
            },
        };
        if !self.events.is_empty() {
            // A closure makes the force jump from 0: break the curve there rather than draw
            // the jump (the bitmap backend's wide-line joins spike at such reversals).
            for (s, on) in forces.series.iter_mut().zip(["rear_on", "front_on"]) {
                s.points = self.broken_at_closures(&s.points, on);
            }
            // The events where they happen: every one at zero force (a lift-off is where the
            // force reaches zero; an impact's impulse is no force on this scale).
            forces.series.extend(self.event_series(|_| 0.0));
            forces.note = RESTING.into();
        }
        forces
    }

    /// The gaps of the resting shoes while they are off, the events marked.
    fn gap_chart(&self) -> LineChart {
        let mut series: Vec<Series> = [
            ("g_1_m", "rear_on", "g_{1}, rear shoe"),
            ("g_2_m", "front_on", "g_{2}, front shoe"),
        ]
        .into_iter()
        .map(|(gap, on, label)| Series {
            label: label.into(),
            points: self.gap_points(gap, on),
            dashed: false,
            points_only: false,
        })
        .filter(|s| s.points.iter().any(|p| p.1.is_finite()))
        .collect();
        series.extend(self.event_series(|_| 0.0));
        LineChart {
            title: self.title("Shoe gaps g_{1}, g_{2} while off"),
            x_label: "time t (s)".into(),
            y_label: "gap between shoe and guideway (mm)".into(),
            series,
            markers: self.markers(""),
            log_x: false,
            note:
                "resting shoes: the gap while a shoe is off the guideway; none drawn while it bears"
                    .into(),
        }
    }
}

/// One of a launch's pitch charts: its file, title and y label, and its two curves, each a
/// history column (without the unit suffix, which is also its `tipoff-launch/1` name) and
/// its legend.
struct Pitch {
    file: &'static str,
    what: &'static str,
    y_label: &'static str,
    /// The unit suffix of the columns (`_deg`).
    suffix: &'static str,
    vehicle: (&'static str, &'static str),
    guideway: (&'static str, &'static str),
}

/// The pitch angle and the pitch rate.
const PITCH: [Pitch; 2] = [
    Pitch {
        file: "pitch_angle",
        what: "Pitch angle θ",
        y_label: "pitch angle θ (deg)",
        suffix: "_deg",
        vehicle: ("theta", "θ, vehicle formulation (Eq. 2.27)"),
        guideway: (
            "theta_guideway",
            "θ, guideway formulation (chord between the shoes)",
        ),
    },
    Pitch {
        file: "pitch_rate",
        what: "Pitch rate θ′",
        y_label: "pitch rate θ′ (deg/s)",
        suffix: "_deg_s",
        vehicle: ("theta_dot", "θ′, Eq. 2.28"),
        guideway: (
            "theta_guideway_dot",
            "θ′, guideway formulation (chord between the shoes)",
        ),
    },
];

/// Why λ_1 oscillates after t_F with an elastic vehicle (measured on Case 3,
/// `results/README.md`, Figures): physics, not sampling.
const RINGING: &str = "after t_{F} λ_{1} rings: the front shoe's release excites the elastic vehicle's bending modes (decaying, 3 % damping)";

/// The note of the shoe forces of a launch whose resting shoes lifted off.
const RESTING: &str =
    "resting shoes: the force is 0 while a shoe is off; the points mark the contact events";

/// The model of a launch in a few words, from its `params`: `E.E.`, `R.E.`, ... (vehicle,
/// guideway; rigid = no modes or a rigidity of 10¹⁴ N m² or more) and the mode counts of the
/// elastic bodies.
fn model_tag(p: &Json) -> String {
    let (Some(ev), Some(eg)) = (p["e_v_i_v"].as_f64(), p["e_g_i_g"].as_f64()) else {
        return String::new();
    };
    let rigid_v = p["rigid_vehicle"].as_bool().unwrap_or(false) || ev >= 1e14;
    let rigid_g = p["rigid_guideway"].as_bool().unwrap_or(false) || eg >= 1e14;
    let letter = |rigid: bool| if rigid { "R" } else { "E" };
    let mut tag = format!("{}.{}.", letter(rigid_v), letter(rigid_g));
    let (nv, ng) = (p["n_v"].as_u64(), p["n_g"].as_u64());
    match (rigid_v, rigid_g, nv, ng) {
        (false, false, Some(a), Some(b)) if a == b => tag += &format!(", N_{{v}} = N_{{g}} = {a}"),
        (false, false, Some(a), Some(b)) => tag += &format!(", N_{{v}} = {a}, N_{{g}} = {b}"),
        (false, true, Some(a), _) => tag += &format!(", N_{{v}} = {a}"),
        (true, false, _, Some(b)) => tag += &format!(", N_{{g}} = {b}"),
        _ => {}
    }
    tag
}

/// Pitch angle and rate of several launches on one chart each.
pub(super) fn overlay(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let launches: Vec<(String, Launch)> = dirs
        .iter()
        .map(|d| {
            let name = d
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            Launch::load(&d.join("history.json")).map(|l| (name, l))
        })
        .collect::<Result<_, _>>()?;
    let deg = 180.0 / std::f64::consts::PI;
    let names: Vec<&str> = launches.iter().map(|(n, _)| n.as_str()).collect();
    let first = &launches[0];
    let suffix = if launches.len() > 1 {
        format!(" ({})", typeset(&first.0))
    } else {
        String::new()
    };
    let mut written = Vec::new();
    for (file, what, unit, key, old) in [
        ("pitch_angle", "pitch angle θ", "deg", "theta_deg", "theta"),
        (
            "pitch_rate",
            "pitch rate θ′",
            "deg/s",
            "theta_dot_deg_s",
            "theta_dot",
        ),
    ] {
        let chart = LineChart {
            title: format!("{what}: {}", typeset(&names.join(", "))),
            x_label: "time t (s)".into(),
            y_label: format!("{what} ({unit})"),
            series: launches
                .iter()
                .map(|(n, l)| Series {
                    label: typeset(n),
                    points: l.points(key, old, deg),
                    dashed: false,
                    points_only: false,
                })
                .collect(),
            markers: first.1.markers(&suffix),
            log_x: false,
            note: String::new(),
        };
        written.extend(line_chart(&chart, &out.join(file))?);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn launch(history: Json) -> Launch {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("history.json");
        let doc = serde_json::json!({"summary": {"t_f": 0.1, "t_r": 0.2}, "history": history});
        std::fs::write(&p, doc.to_string()).unwrap();
        Launch::load(&p).unwrap()
    }

    #[test]
    fn histories_with_units_and_old_ones_in_rad_read_alike() {
        let new = launch(serde_json::json!({
            "t_s": [0.0, 0.1, 0.2],
            "theta_deg": [0.0, 90.0, null],
            "lambda_1_n": [1.0, 2.0, 3.0],
        }));
        let old = launch(serde_json::json!({
            "t": [0.0, 0.1, 0.2],
            "theta": [0.0, std::f64::consts::FRAC_PI_2, null],
            "lambda_1": [1.0, 2.0, 3.0],
        }));
        let deg = 180.0 / std::f64::consts::PI;
        for l in [&new, &old] {
            assert_eq!(l.t, [0.0, 0.1, 0.2]);
            let th = l.column("theta_deg", "theta", deg);
            assert!(th[0] == 0.0 && (th[1] - 90.0).abs() < 1e-12 && th[2].is_nan());
            assert_eq!(l.column("lambda_1_n", "lambda_1", 1.0), [1.0, 2.0, 3.0]);
            assert!(l.column("theta_dot_deg_s", "theta_dot", deg)[0].is_nan());
        }
    }
}
