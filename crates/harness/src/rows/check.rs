//! One verification check = one row of `checks.csv`.

use crate::rows::fields::{Input, Label, MethodId, Oracle, Subject, Value};
use crate::rows::metric::{Metric, Pass};
use crate::spec::names::{RayClass, Sweep, SweepAt, SweepTag};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The columns of `checks.csv`, in order.
pub const CHECK_COLUMNS: [&str; 13] =
    ["case", "surface", "formula", "method", "oracle", "sample", "metric", "error", "tolerance", "pass", "value", "reference", "input"];

/// One row of `checks.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// The case.
    pub case: String,
    /// The `surface` column.
    pub subject: Subject,
    /// The `formula` column.
    pub label: Label,
    /// The `method` column.
    pub method: MethodId,
    /// The `oracle` column.
    pub oracle: Oracle,
    /// The sample's index.
    pub sample: usize,
    /// The metric.
    pub metric: Metric,
    /// The error in that metric.
    pub error: f64,
    /// The tolerance the error is judged against.
    pub tolerance: f64,
    /// By the metric's rule ([`Metric::judge`]).
    pub pass: Pass,
    /// The value measured.
    pub value: Value,
    /// The reference value.
    pub reference: Value,
    /// The sweep the input belongs to (written before the input: `sweep=<tag>;…`).
    pub sweep: Option<SweepTag>,
    /// The exact inputs.
    pub input: Input,
}

impl Check {
    /// The `input` column: the sweep tag, then the exact inputs.
    pub fn input_text(&self) -> String {
        match &self.sweep {
            Some(SweepTag { sweep: Sweep::Class(c), .. }) => format!("class={};{}", c.name(), self.input),
            Some(t) => format!("sweep={t};{}", self.input),
            None => self.input.to_string(),
        }
    }
}

/// The row as written.
#[derive(Serialize, Deserialize)]
struct Raw {
    case: String,
    surface: String,
    formula: String,
    method: String,
    oracle: String,
    sample: usize,
    metric: String,
    error: f64,
    tolerance: f64,
    pass: String,
    value: String,
    reference: String,
    input: String,
}

impl Serialize for Check {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Raw {
            case: self.case.clone(),
            surface: self.subject.to_string(),
            formula: self.label.to_string(),
            method: self.method.to_string(),
            oracle: self.oracle.to_string(),
            sample: self.sample,
            metric: self.metric.to_string(),
            error: self.error,
            tolerance: self.tolerance,
            pass: self.pass.name().into(),
            value: self.value.to_string(),
            reference: self.reference.to_string(),
            input: self.input_text(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for Check {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Check, D::Error> {
        use serde::de::Error;
        let r = Raw::deserialize(d)?;
        let label: Label = r.formula.parse().map_err(D::Error::custom)?;
        let (sweep, input) = match label {
            Label::Exercise(_) if r.input.is_empty() => (None, Input::None),
            Label::Exercise(_) => (None, Input::Text(r.input.clone())),
            _ if r.input.starts_with("class=") => match r.input["class=".len()..].split_once(';') {
                Some((c, rest)) if RayClass::parse(c).is_some() => {
                    let class = RayClass::parse(c).map(|c| SweepTag { sweep: Sweep::Class(c), at: SweepAt::Drawn });
                    (class, Input::read(rest))
                }
                _ => (None, Input::Text(r.input.clone())),
            },
            _ => match r.input.strip_prefix("sweep=").and_then(|x| x.split_once(';')) {
                Some((tag, rest)) => match tag.parse::<SweepTag>() {
                    Ok(t) if format!("sweep={t};{rest}") == r.input => (Some(t), Input::read(rest)),
                    _ => (None, Input::Text(r.input.clone())),
                },
                None => (None, Input::read(&r.input)),
            },
        };
        Ok(Check {
            case: r.case,
            subject: r.surface.parse().map_err(D::Error::custom)?,
            label,
            method: MethodId::from(r.method.as_str()),
            oracle: Oracle::parse(&r.oracle).ok_or_else(|| D::Error::custom(format!("unknown oracle `{}`", r.oracle)))?,
            sample: r.sample,
            metric: Metric::parse(&r.metric).ok_or_else(|| D::Error::custom(format!("unknown metric `{}`", r.metric)))?,
            error: r.error,
            tolerance: r.tolerance,
            pass: Pass::parse(&r.pass).ok_or_else(|| D::Error::custom(format!("pass `{}`: accepted are true, false, n/a", r.pass)))?,
            value: Value::from(r.value.as_str()),
            reference: Value::from(r.reference.as_str()),
            sweep,
            input,
        })
    }
}

/// Relative error with an absolute floor: |v − r| / max(|r|, floor). NaN/Inf give +Inf.
pub fn rel_error(v: f64, r: f64, floor: f64) -> f64 {
    // Exact agreement is no error, even where the scale is 0 (a floor that underflowed).
    if v == r && v.is_finite() {
        return 0.0;
    }
    let e = (v - r).abs() / r.abs().max(floor);
    if e.is_finite() {
        e
    } else {
        f64::INFINITY
    }
}

/// Distance in units in the last place of `r` (f64), measured against a more precise reference `r`.
pub fn ulp_error(v: f64, r: f64) -> f64 {
    if r == 0.0 || !r.is_finite() {
        return if v == r { 0.0 } else { f64::INFINITY };
    }
    let e = r.abs().log2().floor() as i32;
    let ulp = 2f64.powi(e - 52);
    (v - r).abs() / ulp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors() {
        assert_eq!(rel_error(1.0, 0.0, 1e-3), 1000.0);
        assert_eq!(rel_error(f64::NAN, 1.0, 1e-3), f64::INFINITY);
        // Exact agreement is 0 even when the floor underflowed to 0 (0/0 was ∞); two
        // overflows are not an agreement.
        assert_eq!(rel_error(-0.0, 0.0, 0.0), 0.0);
        assert_eq!(rel_error(1e-300, 1e-300, 0.0), 0.0);
        assert_eq!(rel_error(f64::INFINITY, f64::INFINITY, 1.0), f64::INFINITY);
        assert_eq!(ulp_error(1.0 + f64::EPSILON, 1.0), 1.0);
    }

    #[test]
    fn rows_round_trip_through_csv() {
        let text = "case,surface,formula,method,oracle,sample,metric,error,tolerance,pass,value,reference,input\n\
            x,t@k=3,3.1,torus-shifted/quartic-odm,certified,2,t-rel,0.0,1e-13,true,1.0000000000000000e0,1.0000000000000000e0,\"sweep=thin-graze:k=3;o=0x1p+0,0x0p+0,0x1.8p+1;d=0x0p+0,0x0p+0,-0x1p+0;t=0x0p+0,inf\"\n\
            x,[solvers],3.1,aberth,certified,15,t-rel,inf,1e-10,false,,8 polynomials,sweep=pair-gap:k=15;coeffs=0x1p+0\n\
            x,[exercises],ex-2,answer #1,reference,0,verdict,0.0,0.0,true,correct,correct,\"cross(dD(s), v)\"\n";
        let rows: Vec<Check> = csv::Reader::from_reader(text.as_bytes()).deserialize().collect::<Result<_, _>>().unwrap();
        assert_eq!(rows[0].sweep.map(|t| t.to_string()).as_deref(), Some("thin-graze:k=3"));
        assert!(matches!(rows[1].subject, Subject::Solvers));
        let mut w = csv::Writer::from_writer(vec![]);
        for r in &rows {
            w.serialize(r).unwrap();
        }
        assert_eq!(String::from_utf8(w.into_inner().unwrap()).unwrap(), text);
    }
}
