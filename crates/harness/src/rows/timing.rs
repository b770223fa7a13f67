//! Intersection timings: the per-ray samples of one (surface, method, ray family), and the
//! summarized row of `timings.csv`.

use crate::geom::formula::Formula;
use crate::spec::names::{SurfaceName, Sweep};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The problem family of a ray: a sweep, or the random and explicit rays (`random`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RayFamily {
    Random,
    Sweep(Sweep),
}

impl std::fmt::Display for RayFamily {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            RayFamily::Random => f.write_str("random"),
            RayFamily::Sweep(s) => write!(f, "{s}"),
        }
    }
}

impl std::str::FromStr for RayFamily {
    type Err = String;
    fn from_str(s: &str) -> Result<RayFamily, String> {
        match s {
            // Old baselines have no family column: their rows are random rays.
            "random" | "" => Ok(RayFamily::Random),
            _ => s.parse().map(RayFamily::Sweep),
        }
    }
}

/// Intersection timings of one method on one surface and ray family.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    pub case: String,
    pub surface: SurfaceName,
    pub formula: Formula,
    pub method: String,
    pub family: RayFamily,
    /// ns per intersect call, one entry per ray.
    pub ns: Vec<f64>,
}

/// A summarized timing row of `timings.csv` (its `method` column is `surface:method`).
#[derive(Debug, Clone, PartialEq)]
pub struct TimingRow {
    pub case: String,
    pub formula: Formula,
    pub surface: SurfaceName,
    pub method: String,
    pub n: usize,
    pub ns_median: f64,
    pub ns_p10: f64,
    pub ns_p90: f64,
    pub family: RayFamily,
}

pub const TIMING_COLUMNS: [&str; 8] = ["case", "formula", "method", "n", "ns_median", "ns_p10", "ns_p90", "family"];

impl TimingRow {
    pub fn from_samples(t: &Timing) -> TimingRow {
        use statrs::statistics::{Data, OrderStatistics};
        let mut d = Data::new(t.ns.clone());
        TimingRow {
            case: t.case.clone(),
            formula: t.formula,
            surface: t.surface.clone(),
            method: t.method.clone(),
            n: t.ns.len(),
            ns_median: d.median(),
            ns_p10: d.quantile(0.1),
            ns_p90: d.quantile(0.9),
            family: t.family,
        }
    }
}

#[derive(Serialize, Deserialize)]
struct Raw {
    case: String,
    formula: String,
    method: String,
    n: usize,
    ns_median: f64,
    ns_p10: f64,
    ns_p90: f64,
    #[serde(default)]
    family: String,
}

impl Serialize for TimingRow {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Raw {
            case: self.case.clone(),
            formula: self.formula.label().into(),
            method: format!("{}:{}", self.surface, self.method),
            n: self.n,
            ns_median: self.ns_median,
            ns_p10: self.ns_p10,
            ns_p90: self.ns_p90,
            family: self.family.to_string(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for TimingRow {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<TimingRow, D::Error> {
        use serde::de::Error;
        let r = Raw::deserialize(d)?;
        // Surface names have no `:` (refused when a case is read), method names may.
        let (surface, method) =
            r.method.split_once(':').ok_or_else(|| D::Error::custom(format!("timing method `{}` is not `surface:method`", r.method)))?;
        Ok(TimingRow {
            case: r.case,
            formula: Formula::parse(&r.formula).ok_or_else(|| D::Error::custom(format!("unknown formula `{}`", r.formula)))?,
            surface: surface.parse().map_err(D::Error::custom)?,
            method: method.into(),
            n: r.n,
            ns_median: r.ns_median,
            ns_p10: r.ns_p10,
            ns_p90: r.ns_p90,
            family: r.family.parse().map_err(D::Error::custom)?,
        })
    }
}
