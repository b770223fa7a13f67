//! The rows of `lecture.csv` (one verdict per lecture label and surface) and `findings.csv`
//! (each printed formula that fails, at its worst sample).

use serde::{Deserialize, Serialize};

/// `holds`, `fails` or `not-applicable`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VerdictKind {
    Holds,
    Fails,
    NotApplicable,
}

impl VerdictKind {
    pub fn name(self) -> &'static str {
        match self {
            VerdictKind::Holds => "holds",
            VerdictKind::Fails => "fails",
            VerdictKind::NotApplicable => "not-applicable",
        }
    }
}

impl std::fmt::Display for VerdictKind {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One row of `lecture.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    pub label: String,
    pub statement: String,
    pub surface: String,
    pub verdict: VerdictKind,
    pub max_err: String,
    pub worst_input: String,
}

pub const LECTURE_COLUMNS: [&str; 6] = ["label", "statement", "surface", "verdict", "max_err", "worst_input"];

/// A printed formula that failed: formula, surface, point, printed and correct values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    pub label: String,
    pub surface: String,
    pub point: String,
    pub printed: String,
    pub correct: String,
    pub ratio: String,
    /// The standard correct form, implemented beside the printed one, and the diagnosis.
    pub correct_form: String,
}

pub const FINDING_COLUMNS: [&str; 7] = ["label", "surface", "point", "printed", "correct", "ratio", "correct_form"];
