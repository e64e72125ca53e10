//! What `trackdyn validate` writes: `report.md` (every check in a table per
//! group, with its reference, source, tolerance, value and verdict, then
//! the notes and the figures) and `validation.json` (the same, for
//! programs).

pub mod check;

pub use check::{sig, Check, Spec, Status, Tolerance};

use std::fmt::Write as _;

use serde::Serialize;

use crate::error::Result;
use crate::output::Files;

/// The whole report of one validation.
#[derive(Debug, Clone, Serialize)]
pub struct ValidationReport {
    /// Tool name.
    pub tool: &'static str,
    /// Tool version.
    pub version: &'static str,
    /// `quick` or `full`.
    pub suite: &'static str,
    /// Number of checks.
    pub checks_total: usize,
    /// Checks that passed.
    pub passed: usize,
    /// Checks that failed.
    pub failed: usize,
    /// Comparisons with the paper that differ for a stated reason.
    pub differ: usize,
    /// Every check, group by group.
    pub checks: Vec<Check>,
    /// The figures, by file stem, with their captions.
    pub figures: Vec<(String, String)>,
}

impl ValidationReport {
    /// The report of `checks` (with `figures`: stem and caption).
    pub fn new(quick: bool, checks: Vec<Check>, figures: Vec<(String, String)>) -> Self {
        let count = |s: Status| checks.iter().filter(|c| c.status == s).count();
        ValidationReport {
            tool: "trackdyn",
            version: env!("CARGO_PKG_VERSION"),
            suite: if quick { "quick" } else { "full" },
            checks_total: checks.len(),
            passed: count(Status::Pass),
            failed: count(Status::Fail),
            differ: count(Status::Differs),
            checks,
            figures,
        }
    }

    /// The failed checks' names.
    pub fn failures(&self) -> Vec<&str> {
        self.checks
            .iter()
            .filter(|c| c.status == Status::Fail)
            .map(|c| c.name.as_str())
            .collect()
    }

    /// `report.md`.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "# trackdyn validation report\n");
        let _ = writeln!(
            s,
            "{} {}, the {} suite (`trackdyn validate{}`). **{} checks: {} pass, {} fail, {} differ from the paper for a stated reason.**\n",
            self.tool,
            self.version,
            self.suite,
            if self.suite == "quick" { " --quick" } else { "" },
            self.checks_total,
            self.passed,
            self.failed,
            self.differ
        );
        let _ = writeln!(
            s,
            "Each check compares a value trackdyn computes with a reference: a value the paper states, a closed form, a refined run, a stored scipy result, a conservation law. *differs* marks a comparison with the paper that the model does not reproduce, for the reason in its note; it does not fail the suite. `validation.json` holds the same, for programs.\n"
        );
        let mut groups: Vec<&str> = Vec::new();
        for c in &self.checks {
            if !groups.contains(&c.group.as_str()) {
                groups.push(&c.group);
            }
        }
        let mut notes = Vec::new();
        for g in groups {
            let _ = writeln!(s, "## {}\n", heading(g));
            let _ = writeln!(
                s,
                "| check | quantity | obtained | reference | tolerance | verdict |"
            );
            let _ = writeln!(s, "|---|---|---|---|---|---|");
            for c in self.checks.iter().filter(|c| c.group == g) {
                let mut name = c.name.clone();
                if !c.note.is_empty() {
                    notes.push((c.name.clone(), c.note.clone()));
                    let _ = write!(name, " [{}]", notes.len());
                }
                let reference = match c.reference {
                    Some(r) => format!("{} ({})", sig(r), c.reference_words),
                    None => c.reference_words.clone(),
                };
                let diff = c
                    .relative_difference()
                    .filter(|d| d.is_finite())
                    .map(|d| format!(" ({:+.3} %)", 100.0 * d))
                    .unwrap_or_default();
                let verdict = match c.status {
                    Status::Pass => "pass",
                    Status::Fail => "**FAIL**",
                    Status::Differs => "*differs*",
                };
                let _ = writeln!(
                    s,
                    "| {} | {} | {}{diff} | {}; {} | {} | {verdict} |",
                    cell(&name),
                    cell(&c.quantity),
                    sig(c.obtained),
                    cell(&reference),
                    cell(&c.source),
                    c.tolerance_words
                );
            }
            let _ = writeln!(s);
        }
        if !notes.is_empty() {
            let _ = writeln!(s, "## Notes\n");
            for (i, (name, note)) in notes.iter().enumerate() {
                let _ = writeln!(s, "{}. {name}: {note}", i + 1);
            }
            let _ = writeln!(s);
        }
        if !self.figures.is_empty() {
            let _ = writeln!(s, "## Figures\n");
            for (stem, caption) in &self.figures {
                let _ = writeln!(s, "![{caption}]({stem}.png)\n");
                let _ = writeln!(s, "*{caption}* (`{stem}.svg`)\n");
            }
        }
        s
    }

    /// Write `report.md` and `validation.json` into `dir`.
    pub fn write(&self, dir: &mut dyn Files) -> Result<()> {
        dir.write("report.md", self.markdown().as_bytes())?;
        // A non-finite number can only be the value of a failed check (a
        // tolerance never holds for one): JSON null, the verdict "fail" and
        // the exit status say so.
        let value = serde_json::to_value(self).map_err(|e| crate::Error::Message(e.to_string()))?;
        dir.write_json("validation.json", &value)
    }
}

/// Text for a Markdown table cell (`|` escaped).
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

fn heading(group: &str) -> String {
    let mut c = group.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
