//! Thrust curves held once, named by their content (issue 23).
//!
//! A motor curve is read once per process and shared: every parameter set that uses it holds
//! the same [`Arc`] ([`tipoff::Params::thrust_curve`]), so a 10,000-point study of a
//! 3,001-point curve holds the points once, not 10,000 times. In the engine's JSON form of the
//! parameters -- the canonical JSON a point's resume key hashes, the `params` of every
//! `points.jsonl` record -- the curve is its reference, `"thrust_curve": "sha256:<64 hex>"`:
//! the SHA-256 of the curve's own JSON (`{"points":[[t,P],...]}`, the solver's serde form,
//! shortest round-trip numbers), so the same points give the same reference whatever file,
//! comments or line endings they came from, and other points another. A results directory of
//! a study with curves holds each curve once, in [`CURVES_FILE`] ([`file_bytes`]); the tables
//! name a curve by its file and the reference's first 16 hex digits ([`Curve::label`]).
//!
//! The references are resolved by a process-wide table ([`share`], [`get`]): content-addressed,
//! so the same reference always means the same points, whichever study or launch file
//! interned them first. A curve stays in it for the life of the process (at most
//! `MAX_MOTOR_POINTS` points, 160 KB, per distinct curve).

use std::collections::HashMap;
use std::sync::{Arc, OnceLock, RwLock};

use serde_json::{Map, Value as Json};
use tipoff::ThrustCurve;

use crate::digest::sha256_hex;

/// How a reference begins: `sha256:` and 64 hex digits.
pub const PREFIX: &str = "sha256:";

/// The file of a results directory that holds every curve its records reference, once each
/// ([`file_bytes`]). Absent for a study without curves.
pub const CURVES_FILE: &str = "curves.json";

/// The format of [`CURVES_FILE`], its first field.
pub const CURVES_FORMAT: &str = "curves/1";

/// The reference of a curve's content: [`PREFIX`] and the SHA-256 (hex) of its JSON
/// (module docs). Cost: the curve's JSON once (~1 ms for 3,001 points); [`reference`] of a
/// shared curve is a table look-up instead.
pub fn content_reference(c: &ThrustCurve) -> String {
    let text = serde_json::to_string(c).expect("a thrust curve serialises");
    format!("{PREFIX}{}", sha256_hex(text.as_bytes()))
}

/// The shared curves: by reference, and the reference of each shared `Arc` by its address
/// (an address stays unique while the table holds its `Arc`).
#[derive(Default)]
struct Shared {
    by_ref: HashMap<String, Arc<ThrustCurve>>,
    by_addr: HashMap<usize, String>,
}

fn shared() -> &'static RwLock<Shared> {
    static S: OnceLock<RwLock<Shared>> = OnceLock::new();
    S.get_or_init(RwLock::default)
}

fn addr(c: &Arc<ThrustCurve>) -> usize {
    Arc::as_ptr(c) as usize
}

/// The reference of `c` if it is the shared `Arc` of its content.
fn known(c: &Arc<ThrustCurve>) -> Option<String> {
    let s = shared().read().unwrap_or_else(|e| e.into_inner());
    s.by_addr.get(&addr(c)).cloned()
}

/// The shared curve of `c`'s content and its reference: `c` itself if it is the first of its
/// content (kept from now on), else the `Arc` shared already.
pub fn share(c: Arc<ThrustCurve>) -> (String, Arc<ThrustCurve>) {
    if let Some(r) = known(&c) {
        return (r, c);
    }
    let r = content_reference(&c);
    let mut s = shared().write().unwrap_or_else(|e| e.into_inner());
    if let Some(first) = s.by_ref.get(&r) {
        return (r, Arc::clone(first));
    }
    s.by_addr.insert(addr(&c), r.clone());
    s.by_ref.insert(r.clone(), Arc::clone(&c));
    (r, c)
}

/// The reference of a curve ([`content_reference`]; a look-up for a shared one).
pub fn reference(c: &Arc<ThrustCurve>) -> String {
    known(c).unwrap_or_else(|| share(Arc::clone(c)).0)
}

/// The shared curve a reference names, if this process has read it.
pub fn get(reference: &str) -> Option<Arc<ThrustCurve>> {
    let s = shared().read().unwrap_or_else(|e| e.into_inner());
    s.by_ref.get(reference).cloned()
}

/// `sha256:` and the first 16 hex digits of a reference: how the tables show it.
pub fn short(reference: &str) -> &str {
    &reference[..(PREFIX.len() + 16).min(reference.len())]
}

/// A curve of a study: the shared points, their reference and the motor file they were read
/// from (the path as the study gives it, and the SHA-256 of the file's bytes).
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// [`content_reference`] of the points.
    pub reference: String,
    /// The motor file, as the study file names it (relative to the study file).
    pub file: String,
    /// SHA-256 (hex) of the motor file's bytes (comments included: not the reference).
    pub file_sha256: String,
    /// The points, shared.
    pub curve: Arc<ThrustCurve>,
}

impl Curve {
    /// `motors/NAME.eng (sha256:0123456789abcdef)`: a table cell.
    pub fn label(&self) -> String {
        format!("{} ({})", self.file, short(&self.reference))
    }
}

/// The table cell of the curve `c` among a study's `curves`: its [`Curve::label`], or the
/// short reference alone for a curve no file of the study gave.
pub fn label_of(c: &Arc<ThrustCurve>, curves: &[Curve]) -> String {
    let r = reference(c);
    curves
        .iter()
        .find(|k| k.reference == r)
        .map_or_else(|| short(&r).to_string(), Curve::label)
}

/// The bytes of [`CURVES_FILE`] for `curves` (in study order, each once): `format`, then
/// `curves`, an object from each reference to its `file`, `file_sha256`, `impulse_n_s`
/// (N s) and `points` (`[[t_s, thrust_n], ...]`), one curve per line. They depend on the
/// study alone.
pub fn file_bytes(curves: &[Curve]) -> Vec<u8> {
    let mut out = format!("{{\n  \"format\": \"{CURVES_FORMAT}\",\n  \"curves\": {{");
    for (i, c) in curves.iter().enumerate() {
        let mut body = Map::new();
        body.insert("file".into(), Json::from(c.file.as_str()));
        body.insert("file_sha256".into(), Json::from(c.file_sha256.as_str()));
        body.insert("impulse_n_s".into(), crate::cell::number(c.curve.impulse()));
        body.insert(
            "points".into(),
            serde_json::to_value(&c.curve.points).expect("points serialise"),
        );
        let sep = if i == 0 { "" } else { "," };
        out.push_str(&format!(
            "{sep}\n    {}: {}",
            Json::from(c.reference.as_str()),
            Json::Object(body)
        ));
    }
    out.push_str("\n  }\n}\n");
    out.into_bytes()
}

/// The curves of a [`CURVES_FILE`]'s text, by reference, each checked against its reference
/// (a curve whose points do not hash to it is refused, naming it).
pub fn read_file(text: &str) -> Result<Vec<(String, ThrustCurve)>, String> {
    let j: Json = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    if j["format"] != CURVES_FORMAT {
        return Err(format!("format {} is not {CURVES_FORMAT}", j["format"]));
    }
    let curves = j["curves"].as_object().ok_or("no `curves` object")?;
    let mut out = Vec::new();
    for (r, body) in curves {
        let c = ThrustCurve {
            points: serde_json::from_value(body["points"].clone())
                .map_err(|e| format!("curve {r}: its points are not [[t, P], ...] ({e})"))?,
        };
        let actual = content_reference(&c);
        if &actual != r {
            return Err(format!(
                "curve {r}: its points hash to {actual}, not to its reference"
            ));
        }
        out.push((r.clone(), c));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(points: Vec<[f64; 2]>) -> Arc<ThrustCurve> {
        Arc::new(ThrustCurve { points })
    }

    #[test]
    fn the_same_points_share_one_arc_and_one_reference() {
        let a = curve(vec![[0.0, 0.0], [0.1, 5.0e4], [0.7, 0.0]]);
        let b = curve(vec![[0.0, 0.0], [0.1, 5.0e4], [0.7, 0.0]]);
        let (ra, sa) = share(Arc::clone(&a));
        let (rb, sb) = share(b);
        assert_eq!(ra, rb);
        assert!(Arc::ptr_eq(&sa, &sb) && Arc::ptr_eq(&sa, &a));
        // The reference is the SHA-256 of the solver's JSON of the curve.
        let text = r#"{"points":[[0.0,0.0],[0.1,50000.0],[0.7,0.0]]}"#;
        assert_eq!(serde_json::to_string(&*a).unwrap(), text);
        assert_eq!(ra, format!("sha256:{}", sha256_hex(text.as_bytes())));
        assert_eq!(ra.len(), PREFIX.len() + 64);
        assert!(Arc::ptr_eq(&get(&ra).unwrap(), &a));
        assert_eq!(reference(&a), ra);
        // One bit elsewhere: another reference.
        let c = curve(vec![[0.0, 0.0], [0.1, 5.000000000000001e4], [0.7, 0.0]]);
        assert_ne!(reference(&c), ra);
        assert_eq!(short(&ra).len(), "sha256:".len() + 16);
    }

    /// Every point of a study holds the one curve its motor file gave (the same `Arc`, not a
    /// copy); its canonical JSON names it by reference, without the points.
    #[test]
    fn the_points_of_a_study_share_the_curve() {
        let dir = tempfile::tempdir().unwrap();
        let eng = "M 1 1 0 1 2 x\n0.05 60000\n1.5 60000\n1.6 0\n";
        std::fs::write(dir.path().join("a.eng"), eng).unwrap();
        let text = "[base]\nthrust_curve = \"a.eng\"\n[[axis]]\nparam = \"l_g\"\nvalues = [7.0, 8.0, 9.0]\n[[axis]]\nparam = \"thrust_scale\"\nvalues = [0.9, 1.0]\n";
        let plan = crate::Plan::from_str(text, &dir.path().join("s.toml")).unwrap();
        assert_eq!(plan.len(), 6);
        assert_eq!(plan.curves.len(), 1);
        let shared = &plan.curves[0];
        assert_eq!(shared.file, "a.eng");
        for p in &plan.points {
            let c = p.params.thrust_curve.as_ref().unwrap();
            assert!(Arc::ptr_eq(c, &shared.curve), "point {}", p.index);
            assert!(p
                .params_json
                .contains(&format!("\"thrust_curve\":\"{}\"", shared.reference)));
            assert!(!p.params_json.contains("points"), "{}", p.params_json);
        }
        // Cloning the parameters clones the Arc: still one curve.
        let q = plan.points[0].params.clone();
        assert!(Arc::ptr_eq(q.thrust_curve.as_ref().unwrap(), &shared.curve));
    }

    #[test]
    fn the_curves_file_reads_back_and_refuses_an_edited_curve() {
        let (r, c) = share(curve(vec![[0.0, 0.0], [0.2, 1.0e3], [0.5, 0.0]]));
        let k = Curve {
            reference: r.clone(),
            file: "m/a.eng".into(),
            file_sha256: "ab".repeat(32),
            curve: c,
        };
        assert_eq!(k.label(), format!("m/a.eng ({})", &r[..23]));
        let text = String::from_utf8(file_bytes(std::slice::from_ref(&k))).unwrap();
        let back = read_file(&text).unwrap();
        assert_eq!(back, [(r.clone(), (*k.curve).clone())]);
        let edited = text.replace("1000.0", "1001.0");
        assert_ne!(edited, text);
        let why = read_file(&edited).unwrap_err();
        assert!(why.contains("not to its reference"), "{why}");
    }
}
