//! One validation check: a value obtained, its reference, where the
//! reference comes from, the tolerance and the verdict.

use serde::Serialize;

/// How close a value must come to its reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Tolerance {
    /// `|obtained / reference − 1| ≤ of` (1).
    Relative {
        /// The largest relative difference (1).
        of: f64,
    },
    /// `|obtained − reference| ≤ of` (units of the quantity).
    Absolute {
        /// The largest difference.
        of: f64,
    },
    /// `obtained ≤ limit` (no reference value).
    AtMost {
        /// The limit.
        limit: f64,
    },
    /// `obtained ≥ limit` (no reference value).
    AtLeast {
        /// The limit.
        limit: f64,
    },
}

impl Tolerance {
    /// Whether `obtained` keeps the tolerance against `reference`
    /// (a non-finite value never does).
    pub fn holds(&self, obtained: f64, reference: Option<f64>) -> bool {
        if !obtained.is_finite() {
            return false;
        }
        match (*self, reference) {
            (Tolerance::Relative { of }, Some(r)) => (obtained / r - 1.0).abs() <= of,
            (Tolerance::Absolute { of }, Some(r)) => (obtained - r).abs() <= of,
            (Tolerance::AtMost { limit }, _) => obtained <= limit,
            (Tolerance::AtLeast { limit }, _) => obtained >= limit,
            _ => false,
        }
    }

    /// The tolerance in words, e.g. `±0.5 %` or `≤ 0.02`.
    pub fn words(&self) -> String {
        match *self {
            Tolerance::Relative { of } => format!("±{} %", sig(100.0 * of)),
            Tolerance::Absolute { of } => format!("±{}", sig(of)),
            Tolerance::AtMost { limit } => format!("≤ {}", sig(limit)),
            Tolerance::AtLeast { limit } => format!("≥ {}", sig(limit)),
        }
    }
}

/// The verdict of a check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Within the tolerance.
    Pass,
    /// Outside it: the exit status of `validate` is non-zero.
    Fail,
    /// Outside it against a value the paper states, where the model is
    /// known to differ for a stated reason (the note): reported, not failed.
    Differs,
}

/// One check of the validation suite.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The section of the report (`paper`, `closed forms`, …).
    pub group: String,
    /// What is checked.
    pub name: String,
    /// The quantity with its unit.
    pub quantity: String,
    /// The value trackdyn obtained.
    pub obtained: f64,
    /// The reference value, where the tolerance compares with one.
    pub reference: Option<f64>,
    /// How the reference is obtained (a formula with its inputs, a
    /// refined run, a stated value).
    pub reference_words: String,
    /// Where the reference comes from (paper and section, textbook, file).
    pub source: String,
    /// The tolerance.
    pub tolerance: Tolerance,
    /// The tolerance in words.
    pub tolerance_words: String,
    /// The verdict.
    pub status: Status,
    /// Why the model differs, or what else the reader should know.
    pub note: String,
}

/// The description of a check before its value is known.
#[derive(Debug, Clone)]
pub struct Spec<'a> {
    /// See [`Check::group`].
    pub group: &'a str,
    /// See [`Check::name`].
    pub name: &'a str,
    /// See [`Check::quantity`].
    pub quantity: &'a str,
    /// See [`Check::source`].
    pub source: &'a str,
}

impl Check {
    /// The check of `obtained` against `reference` under `tolerance`.
    pub fn new(
        spec: Spec<'_>,
        obtained: f64,
        reference: Option<f64>,
        reference_words: impl Into<String>,
        tolerance: Tolerance,
    ) -> Check {
        let status = if tolerance.holds(obtained, reference) {
            Status::Pass
        } else {
            Status::Fail
        };
        Check {
            group: spec.group.into(),
            name: spec.name.into(),
            quantity: spec.quantity.into(),
            obtained,
            reference,
            reference_words: reference_words.into(),
            source: spec.source.into(),
            tolerance,
            tolerance_words: tolerance.words(),
            status,
            note: String::new(),
        }
    }

    /// A check that could not be computed: failed, with the error as its
    /// note.
    pub fn error(group: &str, name: &str, error: &crate::Error) -> Check {
        Check {
            group: group.into(),
            name: name.into(),
            quantity: String::new(),
            obtained: f64::NAN,
            reference: None,
            reference_words: String::new(),
            source: String::new(),
            tolerance: Tolerance::AtMost { limit: 0.0 },
            tolerance_words: String::new(),
            status: Status::Fail,
            note: format!("could not be computed: {error}"),
        }
    }

    /// With a note.
    pub fn note(mut self, note: impl Into<String>) -> Check {
        self.note = note.into();
        self
    }

    /// A comparison with a value the paper states that the model is known
    /// not to reproduce, for the reason `why`: outside the tolerance it is
    /// [`Status::Differs`], not a failure, as long as the value stays in
    /// `model` (lo, hi), where this model is known to land; outside that
    /// range it fails (a change of the model, not the known difference).
    pub fn known_difference(mut self, why: impl Into<String>, model: (f64, f64)) -> Check {
        let (lo, hi) = model;
        self.note = why.into();
        if self.status == Status::Fail {
            if self.obtained >= lo && self.obtained <= hi {
                self.status = Status::Differs;
                self.note = format!(
                    "{} (the model's value is known to lie in {}–{})",
                    self.note,
                    sig(lo),
                    sig(hi)
                );
            } else {
                self.note = format!(
                    "{}; but the value left the range {}–{} this model is known to give: a change of the model",
                    self.note,
                    sig(lo),
                    sig(hi)
                );
            }
        }
        self
    }

    /// The relative difference from the reference (1), where there is one.
    pub fn relative_difference(&self) -> Option<f64> {
        self.reference.map(|r| self.obtained / r - 1.0)
    }
}

/// Four significant digits, without trailing zeros (`0.005`, `1.5e-06`).
pub fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if !(1e-3..1e6).contains(&a) {
        return format!("{x:.3e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerances_hold_where_they_should() {
        let r = Tolerance::Relative { of: 0.01 };
        assert!(r.holds(1.009, Some(1.0)));
        assert!(!r.holds(1.011, Some(1.0)));
        assert!(!r.holds(f64::NAN, Some(1.0)));
        assert!(!r.holds(1.0, None));
        assert!(Tolerance::AtMost { limit: 0.0 }.holds(0.0, None));
        assert!(!Tolerance::AtLeast { limit: 0.99 }.holds(0.98, None));
        assert!(Tolerance::Absolute { of: 0.1 }.holds(-0.05, Some(0.0)));
    }

    #[test]
    fn a_known_difference_is_reported_not_failed() {
        let spec = Spec {
            group: "paper",
            name: "n",
            quantity: "q",
            source: "s",
        };
        let c = Check::new(
            spec.clone(),
            1.46,
            Some(2.0),
            "about 2",
            Tolerance::Relative { of: 0.15 },
        );
        assert_eq!(c.status, Status::Fail);
        assert_eq!(
            c.clone().known_difference("why", (1.4, 1.6)).status,
            Status::Differs
        );
        // Outside the range the model is known to give: a failure.
        assert_eq!(
            c.clone().known_difference("why", (1.5, 1.6)).status,
            Status::Fail
        );
        let ok = Check::new(
            spec,
            1.9,
            Some(2.0),
            "about 2",
            Tolerance::Relative { of: 0.15 },
        );
        assert_eq!(ok.known_difference("why", (1.4, 1.6)).status, Status::Pass);
    }

    #[test]
    fn numbers_are_written_with_four_significant_digits() {
        assert_eq!(sig(0.5), "0.5");
        assert_eq!(sig(0.005), "0.005");
        assert_eq!(sig(123.456), "123.5");
        assert_eq!(sig(1.5e-6), "1.500e-6");
    }
}
