//! The rows of `lecture.csv` (one verdict per lecture label and surface) and `findings.csv`
//! (each printed formula that fails, at its worst sample).

use crate::geom::formula::Formula;
use crate::rows::fields::Value;
use serde::{Deserialize, Serialize};

surfbench_core::named! {
    /// A lecture statement's verdict on one surface.
    pub enum VerdictKind {
        /// The statement holds on the surface.
        Holds => "holds",
        /// It fails there.
        Fails => "fails",
        /// It does not apply to the surface.
        NotApplicable => "not-applicable",
    }
}

/// One row of `lecture.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    #[serde(with = "crate::rows::text::by_name")]
    /// The lecture label.
    pub label: Formula,
    /// The statement as printed.
    pub statement: String,
    /// The surface.
    pub surface: String,
    #[serde(with = "crate::rows::text::by_name")]
    /// holds, fails or not-applicable.
    pub verdict: VerdictKind,
    /// The worst error of the label's rows on the surface (None: not applicable); the CSV
    /// writes it with 4 significant digits, empty for None.
    #[serde(with = "sci4")]
    pub max_err: Option<f64>,
    /// The worst row's input.
    pub worst_input: String,
}

/// An optional error as `lecture.csv` writes it: `{:.3e}`, or empty.
mod sci4 {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) => s.serialize_str(&format!("{x:.3e}")),
            None => s.serialize_str(""),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        let t = String::deserialize(d)?;
        if t.is_empty() {
            return Ok(None);
        }
        t.parse().map(Some).map_err(|e| serde::de::Error::custom(format!("max_err `{t}`: {e}")))
    }
}

/// A finding's ratio as text: 6 decimals, or empty.
pub fn ratio_text(r: Option<f64>) -> String {
    r.map_or(String::new(), |r| format!("{r:.6}"))
}

/// An optional ratio as `findings.csv` writes it: `{:.6}`, or empty.
mod fixed6 {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&super::ratio_text(*v))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        let t = String::deserialize(d)?;
        if t.is_empty() {
            return Ok(None);
        }
        t.parse().map(Some).map_err(|e| serde::de::Error::custom(format!("ratio `{t}`: {e}")))
    }
}

pub(crate) const LECTURE_COLUMNS: [&str; 6] = ["label", "statement", "surface", "verdict", "max_err", "worst_input"];

/// A printed formula that failed: formula, surface, point, printed and correct values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    #[serde(with = "crate::rows::text::by_name")]
    /// The printed formula.
    pub label: Formula,
    /// The surface.
    pub surface: String,
    /// The worst sample's input (the `input` column of `checks.csv`).
    pub point: String,
    /// The printed formula's value there, and the reference's.
    #[serde(with = "crate::rows::text::by_text")]
    pub printed: Value,
    #[serde(with = "crate::rows::text::by_text")]
    /// The reference's value there.
    pub correct: Value,
    /// printed / correct, for scalars with a non-zero reference (written with 6 decimals,
    /// empty for None).
    #[serde(with = "fixed6")]
    pub ratio: Option<f64>,
    /// The standard correct form, implemented beside the printed one, and the diagnosis.
    pub correct_form: String,
}

pub(crate) const FINDING_COLUMNS: [&str; 7] = ["label", "surface", "point", "printed", "correct", "ratio", "correct_form"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn max_err_is_written_as_before_and_read_back() {
        let row = |e| Verdict {
            label: Formula::parse("4.1a").unwrap(),
            statement: "K".into(),
            surface: "s".into(),
            verdict: VerdictKind::Fails,
            max_err: e,
            worst_input: String::new(),
        };
        let mut w = csv::Writer::from_writer(vec![]);
        w.serialize(row(Some(0.012345678))).unwrap();
        w.serialize(row(None)).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert!(text.contains(",fails,1.235e-2,"), "{text}");
        assert!(text.lines().nth(2).unwrap().contains(",fails,,"), "{text}");
        let back: Vec<Verdict> = csv::Reader::from_reader(text.as_bytes()).deserialize().collect::<Result<_, _>>().unwrap();
        assert_eq!(back[0].max_err, Some(1.235e-2));
        assert_eq!(back[1].max_err, None);
    }
}
