//! Intersection timings: the per-ray samples of one (surface, method, ray family), and the
//! summarized row of `timings.csv`.

use crate::geom::formula::Formula;
use crate::spec::names::{SurfaceName, Sweep};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The problem family of a ray: a sweep, or the random and explicit rays (`random`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RayFamily {
    /// Random and explicit rays.
    Random,
    /// A sweep family.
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
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: SurfaceName,
    /// The formula (an intersection formula).
    pub formula: Formula,
    /// The ray method.
    pub method: String,
    /// The ray family.
    pub family: RayFamily,
    /// ns per intersect call, one entry per ray.
    pub ns: Vec<f64>,
}

/// Rounds a timing row's rays are dealt into (ray i to round i mod [`ROUNDS`]): each round's
/// median is one repetition of the measurement, what `compare`'s Mann–Whitney U-test between
/// a baseline and a new run takes as its samples (as Google Benchmark's compare.py does with
/// its repetitions).
pub const ROUNDS: usize = 8;

/// A summarized timing row of `timings.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingRow {
    /// The case.
    pub case: String,
    /// The formula (an intersection formula).
    pub formula: Formula,
    /// The surface.
    pub surface: SurfaceName,
    /// The ray method.
    pub method: String,
    /// Rays timed.
    pub n: usize,
    /// Median ns per intersect call.
    pub ns_median: f64,
    /// 10th-percentile ns.
    pub ns_p10: f64,
    /// 90th-percentile ns.
    pub ns_p90: f64,
    /// The ray family.
    pub family: RayFamily,
    /// The median ns of each round (NaN: a round without rays, or a baseline written before
    /// rounds were recorded).
    pub rounds: [f64; ROUNDS],
}

pub(crate) const TIMING_COLUMNS: [&str; 17] = [
    "case",
    "formula",
    "surface",
    "method",
    "n",
    "ns_median",
    "ns_p10",
    "ns_p90",
    "family",
    "ns_round_1",
    "ns_round_2",
    "ns_round_3",
    "ns_round_4",
    "ns_round_5",
    "ns_round_6",
    "ns_round_7",
    "ns_round_8",
];

impl TimingRow {
    pub(crate) fn from_samples(t: &Timing) -> TimingRow {
        use statrs::statistics::{Data, OrderStatistics};
        let mut d = Data::new(t.ns.clone());
        let mut rounds = [f64::NAN; ROUNDS];
        for (j, r) in rounds.iter_mut().enumerate() {
            let x: Vec<f64> = t.ns.iter().skip(j).step_by(ROUNDS).copied().collect();
            if !x.is_empty() {
                *r = Data::new(x).median();
            }
        }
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
            rounds,
        }
    }

    /// The rounds that hold a value.
    pub fn round_samples(&self) -> Vec<f64> {
        self.rounds.iter().copied().filter(|x| !x.is_nan()).collect()
    }
}

/// A row as written; `surface` is empty in files written before it had its own column,
/// whose `method` was `surface:method`.
#[derive(Serialize, Deserialize)]
struct Raw {
    case: String,
    formula: String,
    #[serde(default)]
    surface: String,
    method: String,
    n: usize,
    ns_median: f64,
    ns_p10: f64,
    ns_p90: f64,
    #[serde(default)]
    family: String,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_1: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_2: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_3: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_4: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_5: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_6: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_7: f64,
    #[serde(default = "nan", serialize_with = "super::missing::ser", deserialize_with = "super::missing::de")]
    ns_round_8: f64,
}

fn nan() -> f64 {
    f64::NAN
}

impl Serialize for TimingRow {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let r = self.rounds;
        Raw {
            case: self.case.clone(),
            formula: self.formula.label().into(),
            surface: self.surface.to_string(),
            method: self.method.clone(),
            n: self.n,
            ns_median: self.ns_median,
            ns_p10: self.ns_p10,
            ns_p90: self.ns_p90,
            family: self.family.to_string(),
            ns_round_1: r[0],
            ns_round_2: r[1],
            ns_round_3: r[2],
            ns_round_4: r[3],
            ns_round_5: r[4],
            ns_round_6: r[5],
            ns_round_7: r[6],
            ns_round_8: r[7],
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for TimingRow {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<TimingRow, D::Error> {
        use serde::de::Error;
        let r = Raw::deserialize(d)?;
        // Older files: `surface:method` in one column (surface names have no `:`, refused
        // when a case is read; method names may have one).
        let (surface, method) = if r.surface.is_empty() {
            let (s, m) = r
                .method
                .split_once(':')
                .ok_or_else(|| D::Error::custom(format!("timing row without a surface: method `{}` is not `surface:method`", r.method)))?;
            (s.to_string(), m.to_string())
        } else {
            (r.surface, r.method)
        };
        Ok(TimingRow {
            case: r.case,
            formula: Formula::parse(&r.formula).ok_or_else(|| D::Error::custom(format!("unknown formula `{}`", r.formula)))?,
            surface: surface.parse().map_err(D::Error::custom)?,
            method,
            n: r.n,
            ns_median: r.ns_median,
            ns_p10: r.ns_p10,
            ns_p90: r.ns_p90,
            family: r.family.parse().map_err(D::Error::custom)?,
            rounds: [r.ns_round_1, r.ns_round_2, r.ns_round_3, r.ns_round_4, r.ns_round_5, r.ns_round_6, r.ns_round_7, r.ns_round_8],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// timings.csv written before the surface had its own column and before rounds: still
    /// read (an old baseline), rounds missing; and the current form reads back to itself.
    #[test]
    fn old_and_new_timing_files_read() {
        let old = "case,formula,method,n,ns_median,ns_p10,ns_p90,family\nrays,3.1,ray-torus:torus-shifted/quartic-odm,64,410.0,300.0,600.0,random\n";
        let rows: Vec<TimingRow> = csv::Reader::from_reader(old.as_bytes()).deserialize().map(Result::unwrap).collect();
        assert_eq!((rows[0].surface.to_string().as_str(), rows[0].method.as_str()), ("ray-torus", "torus-shifted/quartic-odm"));
        assert!(rows[0].round_samples().is_empty());
        let mut w = csv::Writer::from_writer(vec![]);
        let mut r = rows[0].clone();
        r.rounds = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, f64::NAN];
        w.serialize(&r).unwrap();
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert!(text.starts_with(&TIMING_COLUMNS.join(",")), "{text}");
        let back: TimingRow = csv::Reader::from_reader(text.as_bytes()).deserialize().next().unwrap().unwrap();
        assert_eq!(back.round_samples(), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]);
        assert_eq!(back.method, r.method);
        // A row without a surface in either form is an error, not a guess.
        let bad = "case,formula,method,n,ns_median,ns_p10,ns_p90,family\nrays,3.1,no-surface,64,1,1,1,random\n";
        let e = csv::Reader::from_reader(bad.as_bytes()).deserialize::<TimingRow>().next().unwrap();
        assert!(e.is_err_and(|e| e.to_string().contains("without a surface")));
    }
}
