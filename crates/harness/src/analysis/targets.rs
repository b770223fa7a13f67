//! The performance and accuracy targets the report states, as one table like the tolerance
//! table (`surfbench-core`'s `tolerance.rs`): each with its name, what it measures, its bound
//! and its reason. [`measure`] finds the rows each speaks of in a run and judges them; the
//! report only shows the result.

use crate::rows::embree::EmbreeRow;
use crate::rows::solver::SolverRow;

/// Which side of its threshold a target's quantity must be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// At least this value.
    AtLeast(f64),
    /// At most this value.
    AtMost(f64),
}

/// One target with its justification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Its name.
    pub name: &'static str,
    /// What is measured.
    pub quantity: &'static str,
    /// The bound the quantity must meet.
    pub bound: Bound,
    /// The bound as the report writes it.
    pub shown: &'static str,
    /// Why this bound.
    pub reason: &'static str,
}

impl Target {
    /// Whether `x` meets the target (NaN meets none).
    pub fn met(&self, x: f64) -> bool {
        match self.bound {
            Bound::AtLeast(t) => x >= t,
            Bound::AtMost(t) => x <= t,
        }
    }
}

pub(crate) const EMBREE_SPHERE_SPEEDUP: Target = Target {
    name: "embree-sphere-speedup",
    quantity: "Embree's ns per ray on one thread over the analytic sphere test's (t only), at about 20 000 triangles",
    bound: Bound::AtLeast(20.0),
    shown: "≥ 20×",
    reason:
        "the margin an analytic sphere must keep over a mesh fine enough to stand for it (the target set when the Embree oracle was added)",
};

pub(crate) const EMBREE_TORUS_SPEEDUP: Target = Target {
    name: "embree-torus-speedup",
    quantity: "Embree's ns per ray on one thread over the culled, origin-shifted torus quartic's (t only), at about 20 000 triangles",
    bound: Bound::AtLeast(1.5),
    shown: "≥ 1.5×",
    reason: "an analytic torus slower than a matching mesh would be traded for the mesh by a renderer team (the target of the torus intersection work)",
};

pub(crate) const EMBREE_TORUS_ERROR: Target = Target {
    name: "embree-torus-error",
    quantity: "max error of the analytic torus hits against the certified reference",
    bound: Bound::AtMost(1e-13),
    shown: "≤ 1e-13",
    reason: "the accuracy the culled, origin-shifted quartic was built to keep while being faster than the mesh",
};

pub(crate) const ODM_SAMPLE_B_ERROR: Target = Target {
    name: "odm-sample-b-error",
    quantity: "quartic-odm's median relative root error on TOMS 1010's sample B",
    bound: Bound::AtMost(1e-15),
    shown: "≤ 1e-15",
    reason: "TOMS 1010 (Orellana and De Michele) is the accurate quartic; its own test sample is where it must be at the floor",
};

pub(crate) const ODM_SAMPLE_B_WRONG: Target = Target {
    name: "odm-sample-b-wrong",
    quantity: "quartic-odm's wrong real-root counts on sample B",
    bound: Bound::AtMost(0.0),
    shown: "0",
    reason: "a wrong count is a missed or invented root, whatever the error of the others",
};

pub(crate) const ODM_SAMPLE_B_TIME: Target = Target {
    name: "odm-sample-b-time",
    quantity: "quartic-odm's median time over roots-crate's on sample B",
    bound: Bound::AtMost(2.5),
    shown: "≤ 2.5",
    reason: "the accurate solver may cost a small factor over the fast peer, not an order of magnitude (the target set with the solver comparison)",
};

/// The accuracy a solver needs on every torus ray to count for [`FAST_ACCURATE`].
pub const FAST_ACCURATE_ERROR: f64 = 1e-12;

pub(crate) const FAST_ACCURATE: Target = Target {
    name: "fast-and-accurate",
    quantity:
        "median time of the fastest solver with max relative error ≤ 1e-12 and no wrong root count on the torus rays, over roots-crate's",
    bound: Bound::AtMost(1.0),
    shown: "≤ 1.0×",
    reason: "accuracy at the speed of the fast peer, so that nobody has to trade one for the other on the rays that matter",
};

pub(crate) const QUARTIC_FAST_FLOOR: Target = Target {
    name: "quartic-fast-floor",
    quantity: "quartic-fast's polynomials off the conditioning floor, over every family it ran on",
    bound: Bound::AtMost(0.0),
    shown: "0",
    reason: "the recommended fast quartic must not buy its speed with lost or wrong roots: its a-posteriori test sends every answer it cannot prove to the robust path (issue #32)",
};

pub(crate) const QUARTIC_FAST_VS_ROOTS: Target = Target {
    name: "quartic-fast-vs-roots-crate",
    quantity: "quartic-fast's median time over roots-crate's on torus-rays and on sample-b, the larger, fallbacks included",
    bound: Bound::AtMost(1.0),
    shown: "≤ 1.0×",
    reason: "the test and the fallback must not cost the speed that put quartic-fast on the front",
};

pub(crate) const QUARTIC_FAST_VS_ODM: Target = Target {
    name: "quartic-fast-vs-odm",
    quantity: "quartic-fast's median time over quartic-odm's on torus-rays and on sample-b, the larger",
    bound: Bound::AtMost(0.5),
    shown: "≤ 0.5×",
    reason: "quartic-odm is at the floor at about 4× the time: the fast one must keep most of that margin",
};

pub(crate) const ABI_SOLVE: Target = Target {
    name: "abi-solve",
    quantity:
        "the plugin ABI path's own ns per solve on torus-rays (abi_ns: the empty solver through it less a direct one, in the same loop)",
    bound: Bound::AtMost(15.0),
    shown: "≤ 15 ns",
    reason: "a peer's time must be its own: a few ns of call over a direct call, not the 90 ns the path cost when the issue was filed",
};

/// Every target, in the report's order.
pub const ALL: [Target; 11] = [
    EMBREE_SPHERE_SPEEDUP,
    EMBREE_TORUS_SPEEDUP,
    EMBREE_TORUS_ERROR,
    ODM_SAMPLE_B_ERROR,
    ODM_SAMPLE_B_WRONG,
    ODM_SAMPLE_B_TIME,
    FAST_ACCURATE,
    QUARTIC_FAST_FLOOR,
    QUARTIC_FAST_VS_ROOTS,
    QUARTIC_FAST_VS_ODM,
    ABI_SOLVE,
];

/// quartic-fast at the floor and at speed (issue #32).
#[derive(Debug, Clone, PartialEq)]
pub struct QuarticFastTarget {
    /// Per family: (family, polynomials, off the floor, sent to the fallback).
    pub families: Vec<(String, usize, usize, usize)>,
    /// Polynomials off the floor, summed, and whether that meets [`QUARTIC_FAST_FLOOR`].
    pub off_floor: (usize, bool),
    /// Per speed family (torus-rays, sample-b, where both rows exist): (family, over
    /// roots-crate, over quartic-odm).
    pub ratios: Vec<(String, f64, f64)>,
    /// Whether the larger ratio meets [`QUARTIC_FAST_VS_ROOTS`], and [`QUARTIC_FAST_VS_ODM`].
    pub speed_met: (bool, bool),
}

/// The Embree rows the targets speak of, and the measured ratios.
#[derive(Debug, Clone, PartialEq)]
pub struct EmbreeTarget {
    /// The Embree row.
    pub row: EmbreeRow,
    /// Embree's single-thread ns over the analytic method's (t only).
    pub speedup: f64,
    /// Whether the speedup meets its target.
    pub speedup_met: bool,
    /// For the torus: whether the analytic max error meets [`EMBREE_TORUS_ERROR`].
    pub error_met: bool,
}

/// quartic-odm against roots-crate on sample B.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleB {
    /// quartic-odm's row.
    pub odm: SolverRow,
    /// roots-crate's row.
    pub roots_crate: SolverRow,
    /// quartic-odm's median time over roots-crate's.
    pub ratio: f64,
    /// Whether the median error meets its target.
    pub error_met: bool,
    /// Whether the wrong root counts meet their target.
    pub wrong_met: bool,
    /// Whether the time ratio meets its target.
    pub time_met: bool,
}

/// The fastest accurate solver on the torus rays against roots-crate.
#[derive(Debug, Clone, PartialEq)]
pub struct FastAccurate {
    /// roots-crate's row.
    pub roots_crate: SolverRow,
    /// The fastest accurate solver timed in this process, its time ratio, and whether it
    /// meets [`FAST_ACCURATE`]; None when no solver is accurate.
    pub fastest: Option<(SolverRow, f64, bool)>,
}

/// The targets measured in a run (None: the run has no rows for it).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measured {
    /// The sphere's Embree target.
    pub embree_sphere: Option<EmbreeTarget>,
    /// The torus's Embree target.
    pub embree_torus: Option<EmbreeTarget>,
    /// quartic-odm on sample B.
    pub sample_b: Option<SampleB>,
    /// The fastest accurate solver on the torus rays.
    pub fast_accurate: Option<FastAccurate>,
    /// quartic-fast at the floor and at speed.
    pub quartic_fast: Option<QuarticFastTarget>,
    /// The largest ABI share of a solve over the families, and whether it meets [`ABI_SOLVE`].
    pub abi_solve: Option<(f64, bool)>,
}

/// Triangles of the mesh the Embree targets are measured at.
pub const EMBREE_TRIANGLES: usize = 20_000;

/// Measure every target on the run's Embree and solver rows.
pub fn measure(embree: &[EmbreeRow], solvers: &[SolverRow]) -> Measured {
    // The oracle's rows of an undeformed sphere and torus, told apart by the analytic
    // method the oracle ran on them (typed, never by the surface's name).
    let pick = |method: String| {
        embree.iter().filter(|r| r.analytic_method == method).min_by_key(|r| (r.triangles as i64 - EMBREE_TRIANGLES as i64).abs()).cloned()
    };
    // Embree's single-thread time over the analytic method's (t only), judged by `speed`.
    let judged = |row: EmbreeRow, speed: &Target, error_met: bool| {
        let speedup = row.embree_ns_single / row.analytic_ns_t_only;
        EmbreeTarget { speedup, speedup_met: speed.met(speedup), error_met, row }
    };
    let embree_sphere = pick(crate::rows::embree::sphere_method().name()).map(|row| judged(row, &EMBREE_SPHERE_SPEEDUP, true));
    let embree_torus = pick(crate::rows::embree::torus_method().name()).map(|row| {
        let error_met = EMBREE_TORUS_ERROR.met(row.analytic_err_max);
        judged(row, &EMBREE_TORUS_SPEEDUP, error_met)
    });
    let find = |f: &str, n: &str| solvers.iter().find(|r| r.family == f && r.solver == n).cloned();
    let sample_b = match (find("sample-b", "quartic-odm"), find("sample-b", "roots-crate")) {
        (Some(odm), Some(roots_crate)) => {
            let ratio = odm.ns_median / roots_crate.ns_median;
            Some(SampleB {
                error_met: ODM_SAMPLE_B_ERROR.met(odm.err_median),
                wrong_met: ODM_SAMPLE_B_WRONG.met(odm.wrong_count as f64),
                time_met: ODM_SAMPLE_B_TIME.met(ratio),
                ratio,
                odm,
                roots_crate,
            })
        }
        _ => None,
    };
    let fast_accurate = find("torus-rays", "roots-crate").map(|roots_crate| {
        // Of this process: a batch peer's time is not comparable.
        let fastest = solvers
            .iter()
            .filter(|r| r.family == "torus-rays" && r.timing.is_here() && r.err_max <= FAST_ACCURATE_ERROR && r.wrong_count == 0)
            .min_by(|a, b| a.ns_median.total_cmp(&b.ns_median))
            .map(|f| {
                let ratio = f.ns_median / roots_crate.ns_median;
                (f.clone(), ratio, FAST_ACCURATE.met(ratio))
            });
        FastAccurate { roots_crate, fastest }
    });
    Measured { embree_sphere, embree_torus, sample_b, fast_accurate, quartic_fast: quartic_fast(solvers), abi_solve: abi_solve(solvers) }
}

/// [`QuarticFastTarget`] from the rows of `quartic-fast` (None when it did not run).
fn quartic_fast(solvers: &[SolverRow]) -> Option<QuarticFastTarget> {
    let mine: Vec<&SolverRow> = solvers.iter().filter(|r| r.solver == "quartic-fast").collect();
    if mine.is_empty() {
        return None;
    }
    let families: Vec<(String, usize, usize, usize)> =
        mine.iter().map(|r| (r.family.clone(), r.n, r.off_floor, r.fallbacks.unwrap_or(0))).collect();
    let off: usize = families.iter().map(|f| f.2).sum();
    let find = |f: &str, n: &str| solvers.iter().find(|r| r.family == f && r.solver == n);
    let ratios: Vec<(String, f64, f64)> = ["torus-rays", "sample-b"]
        .iter()
        .filter_map(|f| {
            let (q, rc, odm) = (find(f, "quartic-fast")?, find(f, "roots-crate")?, find(f, "quartic-odm")?);
            Some((f.to_string(), q.ns_median / rc.ns_median, q.ns_median / odm.ns_median))
        })
        .collect();
    let worst = |i: usize| ratios.iter().map(|r| if i == 0 { r.1 } else { r.2 }).fold(f64::NAN, f64::max);
    let speed_met =
        if ratios.is_empty() { (false, false) } else { (QUARTIC_FAST_VS_ROOTS.met(worst(0)), QUARTIC_FAST_VS_ODM.met(worst(1))) };
    Some(QuarticFastTarget { families, off_floor: (off, QUARTIC_FAST_FLOOR.met(off as f64)), ratios, speed_met })
}

/// The `abi_ns` of the run's torus-rays plugin rows (the measurement: quartics with
/// plain coefficients), judged (None: no such row has one).
fn abi_solve(solvers: &[SolverRow]) -> Option<(f64, bool)> {
    let ns = solvers.iter().filter(|r| r.family == "torus-rays").map(|r| r.abi_ns).find(|x| !x.is_nan())?;
    Some((ns, ABI_SOLVE.met(ns)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_hold_on_their_side_and_nan_meets_none() {
        assert!(EMBREE_SPHERE_SPEEDUP.met(20.0) && !EMBREE_SPHERE_SPEEDUP.met(19.9));
        assert!(ODM_SAMPLE_B_TIME.met(2.5) && !ODM_SAMPLE_B_TIME.met(2.6));
        assert!(ODM_SAMPLE_B_WRONG.met(0.0) && !ODM_SAMPLE_B_WRONG.met(1.0));
        assert!(ALL.iter().all(|t| !t.met(f64::NAN)));
        let names: std::collections::BTreeSet<_> = ALL.iter().map(|t| t.name).collect();
        assert_eq!(names.len(), ALL.len(), "target names are unique");
    }
}
