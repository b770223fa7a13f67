//! The rows of `solvers.csv`: one per (family, solver) of the root-solver comparison.

use serde::{Deserialize, Serialize};

/// The columns of `solvers.csv`.
pub const COLUMNS: [&str; 22] = [
    "case",
    "family",
    "solver",
    "n",
    "ns_median",
    "ns_p99",
    "err_median",
    "err_p99",
    "err_max",
    "wrong_count",
    "missed",
    "spurious",
    "off_floor",
    "fallbacks",
    "complex_missed",
    "complex_spurious",
    "contract",
    "nominal_err_max",
    "pareto",
    "timing",
    "abi_ns",
    "failure",
];

/// One (family, solver) row of `solvers.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverRow {
    /// The case whose `[solvers]` section ran it.
    pub case: String,
    /// The polynomial family.
    pub family: String,
    /// The solver.
    pub solver: String,
    /// Polynomials solved.
    pub n: usize,
    /// Median ns per call.
    pub ns_median: f64,
    /// The 99th percentile over the polynomials of the ns per call, each polynomial timed
    /// alone ([`crate::checks::solvers::time_solvers`]): the tail a fallback path adds. No
    /// value for a batch peer.
    #[serde(
        default = "crate::rows::missing::nan",
        serialize_with = "crate::rows::missing::ser",
        deserialize_with = "crate::rows::missing::de"
    )]
    pub ns_p99: f64,
    /// Median relative error of the real roots.
    pub err_median: f64,
    /// 99th-percentile relative error.
    pub err_p99: f64,
    /// Largest relative error.
    pub err_max: f64,
    /// Polynomials with a wrong real-root count.
    pub wrong_count: usize,
    /// Real roots missed.
    pub missed: usize,
    /// Real roots invented.
    pub spurious: usize,
    /// Polynomials on which the solver is not at the conditioning floor
    /// ([`crate::checks::roots::at_floor`]).
    #[serde(default)]
    pub off_floor: usize,
    /// Polynomials the solver sent to its robust fallback path (`quartic-fast`'s, when its
    /// a-posteriori test does not pass); no value for a solver without one.
    #[serde(default)]
    pub fallbacks: Option<usize>,
    /// For a solver that returns every root (a plugin, by the ABI; aberth, companion-eigen):
    /// complex roots missing, a conjugate pair's member included (the real-coefficient
    /// polynomial's non-real roots come in pairs, as many as the degree less the certified
    /// real roots).
    #[serde(default)]
    pub complex_missed: usize,
    /// Complex roots beyond that number, on problems not at the floor (a real root found as
    /// a pair within its floor is not spurious).
    #[serde(default)]
    pub complex_spurious: usize,
    /// Calls that broke the plugin contract (the FP environment changed, a count out of range).
    #[serde(default)]
    pub contract: usize,
    /// Max relative error against the nominal roots (families built from roots), else no
    /// value (an empty field).
    #[serde(serialize_with = "crate::rows::missing::ser", deserialize_with = "crate::rows::missing::de")]
    pub nominal_err_max: f64,
    /// On the speed–accuracy front of its family.
    pub pareto: bool,
    /// Where the time was taken (the CSV writes "" for this process, else why the time is
    /// not comparable).
    #[serde(default)]
    pub timing: SolverTiming,
    /// For a plugin row: the plugin path's own share of its time, in the same loop: the median
    /// ns per call of surfbench's own empty solver (the code of `plugins/examples/empty.c`)
    /// behind the same ABI path, less that of an empty solver called directly. The plugin's
    /// time less this is comparable with the built-ins'. No value for the other rows.
    #[serde(
        default = "crate::rows::missing::nan",
        serialize_with = "crate::rows::missing::ser",
        deserialize_with = "crate::rows::missing::de"
    )]
    pub abi_ns: f64,
    /// Why the solver failed as a program on some polynomials (a batch peer that could not
    /// start, exited, printed garbage, was killed; counted in `contract`), else empty.
    #[serde(default)]
    pub failure: String,
}

impl SolverRow {
    /// The error a solver is ranked by on the front: its max relative error, ∞ when it got a
    /// real-root count wrong or missed or invented a root (a complex one included).
    pub fn front_error(&self) -> f64 {
        let r = self;
        if r.wrong_count > 0 || r.missed > 0 || r.spurious > 0 || r.complex_missed > 0 || r.complex_spurious > 0 || r.contract > 0 {
            f64::INFINITY
        } else {
            r.err_max
        }
    }
}

/// Where a solver row's time was taken.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(from = "String", into = "String")]
pub enum SolverTiming {
    /// In this process, in the loop of every solver: comparable, on the Pareto front.
    #[default]
    Here,
    /// Elsewhere, with the reason the time is not comparable ("process, not comparable"
    /// for a batch peer); never on the front.
    NotComparable(String),
}

impl SolverTiming {
    /// Timed in this process (comparable with the others).
    pub fn is_here(&self) -> bool {
        *self == SolverTiming::Here
    }

    /// From a solver's timing note (`Solver::timing_note`).
    pub fn of_note(note: Option<&str>) -> SolverTiming {
        note.map_or(SolverTiming::Here, |n| SolverTiming::NotComparable(n.to_string()))
    }
}

impl From<String> for SolverTiming {
    fn from(s: String) -> SolverTiming {
        if s.is_empty() {
            SolverTiming::Here
        } else {
            SolverTiming::NotComparable(s)
        }
    }
}

impl From<SolverTiming> for String {
    fn from(t: SolverTiming) -> String {
        match t {
            SolverTiming::Here => String::new(),
            SolverTiming::NotComparable(why) => why,
        }
    }
}
