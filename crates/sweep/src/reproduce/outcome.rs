//! The values a reproduction passes around: how to run it ([`Options`]), what each Section 4
//! study gave ([`StudyRun`]) and what the whole run found ([`Outcome`]).

use std::path::PathBuf;

use super::claims::{Check, Claim, Verdict};

/// How to reproduce.
#[derive(Clone, Debug)]
pub struct Options {
    /// Where the report, figures and study directories go (`results/` for the full run).
    pub out_dir: PathBuf,
    /// Where the study files are (`studies/`).
    pub studies_dir: PathBuf,
    /// Coarse grids (a quarter of the steps of each numeric axis).
    pub quick: bool,
    /// Worker threads.
    pub jobs: usize,
    /// Progress bars for the studies.
    pub progress: bool,
    /// Discard earlier study results in `out_dir` (as `sweep run --force`).
    pub force: bool,
}

/// One Section 4 study of the reproduction.
#[derive(Clone, Debug)]
pub struct StudyRun {
    /// Study name (`guideway_length`, ...).
    pub name: String,
    /// Its results directory.
    pub dir: PathBuf,
    /// Grid points, ok points.
    pub points: usize,
    /// Points that ran ok.
    pub ok: usize,
    /// Points where a shoe force went negative (the rigid contact pulled), per set of the
    /// second axis (or `("all", ..)`): `(label, pulled, ok points)`.
    pub pulled: Vec<(String, usize, usize)>,
    /// Points outside the model's validity regime, by reason (the check, from the record's
    /// error): `(reason, points, largest excess over the limit)`.
    pub out_of_regime: Vec<(String, usize, f64)>,
}

/// What a reproduction found.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The report written.
    pub report: PathBuf,
    /// Every figure file written.
    pub figures: Vec<PathBuf>,
    /// Published numbers.
    pub checks: Vec<Check>,
    /// Textual claims.
    pub claims: Vec<Claim>,
}

/// The verdict of every textual claim, in the report's order, as the committed
/// `results/REPRODUCTION.md` (full grids) and the quick reproduction (coarse grids) both give
/// it. A `Fail` here is a documented finding: a sentence of the paper this model does not
/// reproduce, with the numbers in the report (the paper's figures disagreeing with its text,
/// or EI02's guideway sagging out of regime past L_g = 10.6 m). A claim whose verdict
/// differs from this list -- in either direction -- is a check that broke or a model that
/// changed: the reproduction exits 1 until the list (and the report) are updated on purpose.
pub const EXPECTED: [Verdict; 27] = {
    use Verdict::{Fail as F, Pass as P, Reported as R};
    [
        P, P, P, P, R, P, P, P, R, P, // 1-10: Sec. 3
        P, P, F, F, F, F, P, // 11-17: Sec. 4.1 (13-16: EI02 on long guideways)
        P, F, F, F, F, F, // 18-23: Sec. 4.2 (19-23: EI02 and the signed readings)
        P, P, F, F, // 24-27: Sec. 4.3 and the Conclusions (26-27: the rate over R_r, M_r)
    ]
};

/// A claim whose verdict is not its [`EXPECTED`] one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Deviation {
    /// The claim's number in the report (1-based).
    pub number: usize,
    /// Where the paper makes it.
    pub source: &'static str,
    /// The verdict expected (`None`: the list has no entry, the report has more claims).
    pub expected: Option<Verdict>,
    /// The verdict found.
    pub found: Verdict,
}

impl Outcome {
    /// True unless a published number with a tolerance left it.
    pub fn published_ok(&self) -> bool {
        self.checks.iter().all(|c| c.verdict() != Verdict::Fail)
    }

    /// The claims whose verdict differs from [`EXPECTED`] (a documented finding is not one).
    pub fn deviations(&self) -> Vec<Deviation> {
        deviations(&self.claims, &EXPECTED)
    }

    /// Exit 0: every published number within its tolerance and every claim's verdict the
    /// expected one (failing claims that are documented findings included).
    pub fn ok(&self) -> bool {
        self.published_ok() && self.deviations().is_empty()
    }
}

/// The claims of `claims` whose verdict is not `expected`'s at the same place; a list of
/// another length deviates at every place past the shorter one.
fn deviations(claims: &[Claim], expected: &[Verdict]) -> Vec<Deviation> {
    let mut out: Vec<Deviation> = claims
        .iter()
        .enumerate()
        .filter(|(i, c)| expected.get(*i) != Some(&c.verdict))
        .map(|(i, c)| Deviation {
            number: i + 1,
            source: c.source,
            expected: expected.get(i).copied(),
            found: c.verdict,
        })
        .collect();
    // Claims the list expects but the report lacks: a missing claim is a deviation too.
    out.extend(
        expected
            .iter()
            .enumerate()
            .skip(claims.len())
            .map(|(i, &e)| Deviation {
                number: i + 1,
                source: "(no such claim in the report)",
                expected: Some(e),
                found: Verdict::Reported,
            }),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(verdict: Verdict) -> Claim {
        Claim {
            source: "Sec. 9",
            text: "a sentence",
            reading: String::new(),
            verdict,
            evidence: String::new(),
        }
    }

    #[test]
    fn a_documented_failure_is_no_deviation_and_a_changed_verdict_is() {
        use Verdict::{Fail, Pass, Reported};
        let expected = [Pass, Fail, Reported];
        let same = [claim(Pass), claim(Fail), claim(Reported)];
        assert_eq!(deviations(&same, &expected), []);
        // A passing claim that fails: a check that broke.
        let broke = [claim(Fail), claim(Fail), claim(Reported)];
        let d = deviations(&broke, &expected);
        assert_eq!(d.len(), 1);
        assert_eq!(
            (d[0].number, d[0].expected, d[0].found),
            (1, Some(Pass), Fail)
        );
        // A documented finding that now passes is a change too (the report must be updated).
        let d = deviations(&[claim(Pass), claim(Pass), claim(Reported)], &expected);
        assert_eq!(
            (d[0].number, d[0].expected, d[0].found),
            (2, Some(Fail), Pass)
        );
        // One claim more, or one fewer, than the list.
        let more = [claim(Pass), claim(Fail), claim(Reported), claim(Pass)];
        assert_eq!(deviations(&more, &expected)[0].expected, None);
        assert_eq!(deviations(&same[..2], &expected)[0].number, 3);
    }

    #[test]
    fn the_expected_list_has_the_committed_reports_counts() {
        // results/REPRODUCTION.md's summary: "14 PASS, 11 FAIL, 2 REPORTED".
        let n = |v: Verdict| EXPECTED.iter().filter(|&&e| e == v).count();
        assert_eq!(
            (n(Verdict::Pass), n(Verdict::Fail), n(Verdict::Reported)),
            (14, 11, 2)
        );
    }
}
