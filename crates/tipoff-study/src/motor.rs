//! Motor files: a thrust curve from a RASP `.eng` or a `.csv` file, named by
//! `thrust_curve = "motors/NAME.eng"` in a launch file, a study's `[base]` or a categorical
//! set (the path relative to the TOML file that names it).
//!
//! - `.eng` (RASP): `;` starts a comment (whole lines or trailing); the first other line is
//!   the header `name diameter_mm length_mm delays propellant_kg total_kg maker`; then one
//!   `time_s thrust_n` pair per line.
//! - `.csv`: `time_s,thrust_n` per line; a first line that is not two numbers is a header,
//!   blank lines and lines starting with `#` are skipped. No propellant mass.
//!
//! A curve whose first point is later than `t = 0` starts at `(0, 0)` (inserted). Refused,
//! naming the file and the line: a line that is not two numbers, a negative time or thrust,
//! times not increasing, fewer than two points; and, in the table naming the file, `p_max` or
//! `t_b` (they describe the ramp a curve replaces); a file that is not a regular file (a FIFO,
//! a device such as `/dev/zero` behind a symlink: [`crate::input`]), larger than
//! [`MAX_MOTOR_BYTES`] or with more than [`MAX_MOTOR_POINTS`] points. The curve is read once
//! and shared ([`crate::curves`]): the resolved table holds its reference
//! (`thrust_curve = "sha256:<64 hex>"`, the hash of the points), so the parameters' JSON, and
//! with it a sweep's resume key, changes when the file's curve does, and not when only its
//! comments do. The thrust factor
//! `thrust_scale` and the rail stop `rail_stop` are ordinary parameters
//! (`tipoff::Params`).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use tipoff::{ParamError, Params, ThrustCurve};

use crate::curves::{self, Curve};
use crate::error::StudyError;
use crate::text::join;

/// The parameter key naming a motor file.
pub const KEY: &str = "thrust_curve";

/// The largest motor file read (bytes): 1 MiB. A static-fire curve of 3,001 points is
/// ~50 KB; the cap leaves twenty times that, comments included.
pub const MAX_MOTOR_BYTES: u64 = 1 << 20;

/// The most points a motor curve may have: 10,000 (a 3,001-point static-fire curve, sampled
/// at 1 kHz over 3 s, is the largest realistic one). The points of a study share one copy of
/// the curve ([`crate::curves`]), so the cap bounds the work of a launch's thrust (its
/// kinematics walk the pieces) and that one copy: 160 KB of `f64` pairs in memory, about
/// 250 KB of text in `curves.json` (up to ~25 characters a point).
pub const MAX_MOTOR_POINTS: usize = 10_000;

/// The RASP header of an `.eng` file.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EngHeader {
    /// Motor name.
    pub name: String,
    /// Diameter, mm.
    pub diameter_mm: f64,
    /// Length, mm.
    pub length_mm: f64,
    /// Ejection delays as written (`0`, `3-5-7`, `P`).
    pub delays: String,
    /// Propellant mass, kg.
    pub propellant_kg: f64,
    /// Loaded (total) mass, kg.
    pub total_kg: f64,
    /// Manufacturer.
    pub maker: String,
}

/// A motor file, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Motor {
    /// The path as written in the TOML file.
    pub given: String,
    /// The path it resolves to (relative to the TOML file's directory).
    pub path: PathBuf,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
    /// The `.eng` header (`None` for `.csv`).
    pub header: Option<EngHeader>,
    /// The curve, `(0, 0)` first, shared ([`crate::curves::share`]).
    pub curve: Arc<ThrustCurve>,
    /// Its reference ([`crate::curves::content_reference`]).
    pub reference: String,
    /// The file's line (from 1) of each point; 0 for an inserted `(0, 0)`.
    pub lines: Vec<usize>,
}

/// Why a motor file is refused: the line (from 1; 0 for the file as a whole) and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct MotorError {
    /// The offending line, from 1 (0: the file as a whole).
    pub line: usize,
    /// Why.
    pub reason: String,
}

fn err(line: usize, reason: impl Into<String>) -> MotorError {
    MotorError {
        line,
        reason: reason.into(),
    }
}

fn number(s: &str, line: usize, what: &str) -> Result<f64, MotorError> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(err(line, format!("{what} `{s}` is not a finite number"))),
    }
}

/// A parsed motor file: the RASP header (`None` for `.csv`), the points (`(0, 0)` first), and
/// the file's line of each point (0 for an inserted `(0, 0)`).
pub type Parsed = (Option<EngHeader>, Vec<[f64; 2]>, Vec<usize>);

/// Parse a motor file's text; `eng`: RASP, else CSV.
pub fn parse(text: &str, eng: bool) -> Result<Parsed, MotorError> {
    let mut reader = Reader {
        eng,
        header: None,
        points: Vec::new(),
        lines: Vec::new(),
    };
    for (i, raw) in text.lines().enumerate() {
        reader.line(i + 1, raw)?;
    }
    reader.finish()
}

/// What [`parse`] has read so far.
struct Reader {
    /// RASP (else CSV).
    eng: bool,
    header: Option<EngHeader>,
    points: Vec<[f64; 2]>,
    /// The line of each point; a 0 first while a CSV header is the only line read.
    lines: Vec<usize>,
}

impl Reader {
    /// Line `line` (from 1): skipped (blank, a comment), the header, or a point.
    fn line(&mut self, line: usize, raw: &str) -> Result<(), MotorError> {
        let Some(fields) = self.fields(raw) else {
            return Ok(());
        };
        if self.eng && self.header.is_none() {
            self.header = Some(rasp_header(&fields, line)?);
            return Ok(());
        }
        if !self.eng
            && self.points.is_empty()
            && self.lines.is_empty()
            && fields.iter().any(|f| f.parse::<f64>().is_err())
        {
            // The CSV header (time_s,thrust_n).
            self.lines.push(0);
            return Ok(());
        }
        self.point(&fields, line)
    }

    /// The fields of a line, `None` for one without any (blank, or a comment).
    fn fields<'t>(&self, raw: &'t str) -> Option<Vec<&'t str>> {
        let eng = self.eng;
        let body = if eng {
            raw.split(';').next().unwrap_or("")
        } else {
            raw
        }
        .trim();
        if body.is_empty() || (!eng && body.starts_with('#')) {
            return None;
        }
        Some(if eng {
            body.split_whitespace().collect()
        } else {
            body.split(',').map(str::trim).collect()
        })
    }

    /// A `time thrust` line: two finite numbers, neither negative, the time after the last.
    fn point(&mut self, fields: &[&str], line: usize) -> Result<(), MotorError> {
        if fields.len() != 2 {
            return Err(err(
                line,
                format!(
                    "expected `time thrust` (two numbers), found {} fields",
                    fields.len()
                ),
            ));
        }
        let t = number(fields[0], line, "the time")?;
        let f = number(fields[1], line, "the thrust")?;
        if t < 0.0 {
            return Err(err(line, format!("negative time {t} s")));
        }
        if f < 0.0 {
            return Err(err(line, format!("negative thrust {f} N at t = {t} s")));
        }
        if let Some(&[before, _]) = self.points.last() {
            if t <= before {
                return Err(err(
                    line,
                    format!("times not increasing: {t} s after {before} s"),
                ));
            }
        }
        if self.points.len() >= MAX_MOTOR_POINTS {
            return Err(err(
                line,
                format!("more than {MAX_MOTOR_POINTS} points, the cap of a motor curve"),
            ));
        }
        self.points.push([t, f]);
        self.lines.push(line);
        Ok(())
    }

    /// The file read: a RASP file has its header, the curve starts at `t = 0` (a `(0, 0)`
    /// inserted) and has at least two points.
    fn finish(self) -> Result<Parsed, MotorError> {
        let Reader {
            eng,
            header,
            mut points,
            mut lines,
        } = self;
        if !eng && lines.first() == Some(&0) {
            lines.remove(0);
        }
        if eng && header.is_none() {
            return Err(err(
                0,
                "no RASP header line (name diameter_mm length_mm delays propellant_kg total_kg maker)",
            ));
        }
        if let Some(&[t0, _]) = points.first() {
            if t0 > 0.0 {
                points.insert(0, [0.0, 0.0]);
                lines.insert(0, 0);
            }
        }
        if points.len() < 2 {
            return Err(err(
                0,
                format!(
                    "a thrust curve needs at least 2 points, the file has {}",
                    points.len()
                ),
            ));
        }
        Ok((header, points, lines))
    }
}

/// The RASP header at `line`: `name diameter_mm length_mm delays propellant_kg total_kg maker`.
fn rasp_header(fields: &[&str], line: usize) -> Result<EngHeader, MotorError> {
    if fields.len() != 7 {
        return Err(err(line, format!(
            "the RASP header must have 7 fields (name diameter_mm length_mm delays propellant_kg total_kg maker), not {}",
            fields.len()
        )));
    }
    Ok(EngHeader {
        name: fields[0].to_string(),
        diameter_mm: number(fields[1], line, "the diameter")?,
        length_mm: number(fields[2], line, "the length")?,
        delays: fields[3].to_string(),
        propellant_kg: number(fields[4], line, "the propellant mass")?,
        total_kg: number(fields[5], line, "the total mass")?,
        maker: fields[6].to_string(),
    })
}

/// Read and check the motor file `given`, relative to `dir`.
pub fn load(given: &str, dir: &Path) -> Result<Motor, String> {
    let path = dir.join(given);
    let eng = match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("eng") => true,
        Some("csv") => false,
        _ => {
            return Err(format!(
                "motor file `{given}`: expected a `.eng` (RASP) or `.csv` file"
            ))
        }
    };
    let bytes = crate::input::read_bytes(&path, MAX_MOTOR_BYTES)
        .map_err(|e| format!("cannot read motor file {}: {e}", path.display()))?;
    let text = String::from_utf8_lossy(&bytes);
    let (header, points, lines) =
        parse(&text, eng).map_err(|e| located(&path, e.line, &e.reason))?;
    let (reference, curve) = curves::share(Arc::new(ThrustCurve { points }));
    Ok(Motor {
        given: given.to_string(),
        path,
        sha256: crate::digest::sha256_hex(&bytes),
        header,
        curve,
        reference,
        lines,
    })
}

impl Motor {
    /// The study's record of this motor's curve: reference, file as given, its bytes' hash.
    pub fn as_curve(&self) -> Curve {
        Curve {
            reference: self.reference.clone(),
            file: self.given.clone(),
            file_sha256: self.sha256.clone(),
            curve: Arc::clone(&self.curve),
        }
    }
}

/// `file line N: reason` (or `file: reason` for line 0).
fn located(path: &Path, line: usize, reason: &str) -> String {
    if line == 0 {
        format!("motor file {}: {reason}", path.display())
    } else {
        format!("motor file {} line {line}: {reason}", path.display())
    }
}

/// Replace `thrust_curve = "FILE"` in an override table by the reference of the curve it
/// names (files relative to `dir`; the curve shared, [`crate::curves`]); `prefix` is the
/// table's dotted location. Refuses `p_max`/`t_b` beside it.
/// Returns the motor, if the table names one.
pub fn resolve_table(
    table: &mut toml::Table,
    dir: &Path,
    prefix: &str,
) -> Result<Option<Motor>, (String, String)> {
    let key = join(prefix, KEY);
    let Some(v) = table.get(KEY) else {
        return Ok(None);
    };
    let Some(given) = v.as_str() else {
        return Err((
            key,
            "expected the path of a motor file (`.eng` or `.csv`), relative to this file".into(),
        ));
    };
    for ramp in ["p_max", "t_b"] {
        if table.contains_key(ramp) {
            return Err((join(prefix, ramp), format!("`{ramp}` describes the paper's thrust ramp, which `thrust_curve` replaces: set one or the other")));
        }
    }
    let motor = load(given, dir).map_err(|e| (key.clone(), e))?;
    table.insert(KEY.into(), toml::Value::String(motor.reference.clone()));
    Ok(Some(motor))
}

/// Resolve the motor files of a study: `[base]` and every categorical set (relative to the
/// study file's directory). A curve and the ramp's `p_max`/`t_b` may not meet in one point:
/// refused between `[base]` and a set, and for an axis over `p_max` or `t_b`. Returns the
/// study's curves, each once, in file order (the first file that gives a curve names it).
pub fn resolve_study<'a>(
    path: &Path,
    base: &mut toml::Table,
    axes: impl IntoIterator<Item = (Option<&'a str>, Option<&'a mut Vec<toml::Table>>)>,
) -> Result<Vec<Curve>, StudyError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let key_err = |(k, r): (String, String)| StudyError::key(path, k, r);
    let mut curves: Vec<Curve> = Vec::new();
    let mut keep = |m: Option<Motor>| {
        let Some(m) = m else { return false };
        if !curves.iter().any(|c| c.reference == m.reference) {
            curves.push(m.as_curve());
        }
        true
    };
    let base_motor = keep(resolve_table(base, dir, "base").map_err(key_err)?);
    let base_ramp = ["p_max", "t_b"].into_iter().find(|k| base.contains_key(*k));
    let mut any_motor = base_motor;
    let mut ramp_axes = Vec::new();
    for (a, (param, sets)) in axes.into_iter().enumerate() {
        if let Some(p) = param.filter(|p| *p == "p_max" || *p == "t_b") {
            ramp_axes.push((a, p.to_string()));
        }
        for (s, set) in sets.into_iter().flatten().enumerate() {
            let prefix = format!("axis[{a}].sets[{s}]");
            let has = keep(resolve_table(set, dir, &prefix).map_err(key_err)?);
            any_motor |= has;
            let ramp = ["p_max", "t_b"].into_iter().find(|k| set.contains_key(*k));
            if let (true, Some(r)) = (base_motor, ramp) {
                return Err(StudyError::key(path, join(&prefix, r), format!("`base.thrust_curve` replaces the thrust ramp `{r}` describes: set one or the other")));
            }
            if let (true, Some(r)) = (has, base_ramp) {
                return Err(StudyError::key(path, join(&prefix, KEY), format!("`base.{r}` describes the thrust ramp this curve replaces: set one or the other")));
            }
        }
    }
    if let (true, Some((a, p))) = (any_motor, ramp_axes.first()) {
        return Err(StudyError::key(path, format!("axis[{a}].param"), format!("`{p}` describes the thrust ramp, and the study sets a `thrust_curve`: vary `thrust_scale` instead")));
    }
    Ok(curves)
}

/// A [`ParamError`] on `thrust_curve` told in the motor file's lines (`point i` becomes its
/// line; the peak's line for a curve too weak to lift the vehicle).
pub fn explain(e: &ParamError, motor: &Motor) -> String {
    let line_of = |i: usize| motor.lines.get(i).copied().unwrap_or(0);
    if let Some(i) = e
        .rule
        .strip_prefix("point ")
        .and_then(|r| r.split(':').next())
        .and_then(|n| n.parse::<usize>().ok())
    {
        return located(&motor.path, line_of(i), &e.to_string());
    }
    if e.rule.contains("peak") {
        let peak = motor
            .curve
            .points
            .iter()
            .enumerate()
            .max_by(|a, b| a.1[1].total_cmp(&b.1[1]))
            .map_or(0, |(i, _)| i);
        return located(&motor.path, line_of(peak), &format!("the peak thrust: {e}"));
    }
    located(&motor.path, 0, &e.to_string())
}

/// Propellant burnt on the rail: `(burnt, total)`, kg, taking the mass flow proportional to
/// the thrust (the burnt fraction is the impulse fraction delivered by `t_r`). `None` without
/// an `.eng` header.
pub fn propellant_burnt(motor: &Motor, t_r: f64) -> Option<(f64, f64)> {
    let h = motor.header.as_ref()?;
    let total = motor.curve.impulse();
    (total > 0.0).then(|| {
        (
            h.propellant_kg * motor.curve.impulse_until(t_r) / total,
            h.propellant_kg,
        )
    })
}

/// The lines `sweep launch` adds for a motor: the file, its impulse, the burnout if on the
/// rail, and the propellant burnt there against the vehicle mass the model keeps constant.
pub fn launch_text(motor: &Motor, p: &Params, t_r: f64, burnout: Option<f64>) -> String {
    let mut out = String::new();
    let mut line = |k: &str, v: String| out.push_str(&format!("{k:<44} {v}\n"));
    let name = motor
        .header
        .as_ref()
        .map_or(String::new(), |h| format!(" ({} by {})", h.name, h.maker));
    line(
        "motor",
        format!(
            "{}{name}, total impulse {:.1} N s x thrust_scale {}",
            motor.given,
            motor.curve.impulse(),
            p.thrust_scale
        ),
    );
    if let Some(t) = burnout {
        line(
            "burnout on the rail",
            format!("at t = {t:.4} s: the vehicle coasts off (P = 0 after)"),
        );
    }
    match propellant_burnt(motor, t_r) {
        Some((burnt, total)) => line(
            "propellant burnt on the rail",
            format!(
                "{burnt:.3} kg of {total:.3} kg ({:.2} % of m_v = {} kg, which the model keeps constant)",
                100.0 * burnt / p.m_v(),
                p.m_v()
            ),
        ),
        None => line("propellant burnt on the rail", "unknown (a .csv curve has no propellant mass)".into()),
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eng_files_parse_with_comments_and_a_start_at_zero() {
        let text = "; a comment\n;another\nTEST 75 500 0 1.5 3.0 tipoff ; trailing\n0.1 100\n0.5 200 ; peak\n\n1.0 0\n";
        let (h, pts, lines) = parse(text, true).unwrap();
        let h = h.unwrap();
        assert_eq!(
            (h.name.as_str(), h.propellant_kg, h.maker.as_str()),
            ("TEST", 1.5, "tipoff")
        );
        assert_eq!(
            pts,
            vec![[0.0, 0.0], [0.1, 100.0], [0.5, 200.0], [1.0, 0.0]]
        );
        assert_eq!(lines, vec![0, 4, 5, 7]);
        let (h, pts, lines) = parse("time_s,thrust_n\n0,5\n0.2, 10\n", false).unwrap();
        assert!(h.is_none());
        assert_eq!(pts, vec![[0.0, 5.0], [0.2, 10.0]]);
        assert_eq!(lines, vec![2, 3]);
    }

    #[test]
    fn bad_lines_are_named() {
        let h = "M 1 1 0 1 2 x\n";
        for (body, line, part) in [
            ("0.1 5\n0.1 6\n", 3, "times not increasing"),
            ("0.1 5\n0.05 6\n", 3, "times not increasing"),
            ("0.1 -5\n", 2, "negative thrust"),
            ("-0.1 5\n", 2, "negative time"),
            ("0.1 5 7\n", 2, "two numbers"),
            ("0.1 abc\n", 2, "not a finite number"),
            ("0 5\n", 0, "at least 2 points"),
        ] {
            let e = parse(&format!("{h}{body}"), true).unwrap_err();
            assert_eq!(e.line, line, "{body}: {e:?}");
            assert!(e.reason.contains(part), "{body}: {e:?}");
        }
        assert!(parse("M 1 1 0 1 x\n0 1\n1 1\n", true)
            .unwrap_err()
            .reason
            .contains("7 fields"));
    }

    #[test]
    fn propellant_burnt_is_the_impulse_fraction() {
        // Constant 100 N for 1 s: half the impulse, half the 2 kg, at 0.5 s.
        let m = Motor {
            given: "m.eng".into(),
            path: "m.eng".into(),
            sha256: String::new(),
            header: parse("M 1 1 0 2 3 x\n0 100\n1 100\n", true).unwrap().0,
            curve: Arc::new(ThrustCurve {
                points: vec![[0.0, 100.0], [1.0, 100.0]],
            }),
            reference: String::new(),
            lines: vec![2, 3],
        };
        assert_eq!(propellant_burnt(&m, 0.5), Some((1.0, 2.0)));
        assert_eq!(propellant_burnt(&m, 5.0), Some((2.0, 2.0)));
    }
}
