//! The error metrics of the check rows. Each metric owns its pass rule.

surfbench_core::named! {
    /// How a check's error is measured, and so how it passes.
    #[derive(PartialOrd, Ord)]
    pub enum Metric {
        /// |v − r| / max(|r|, floor).
        Rel => "rel",
        /// Angle in radians between two lines.
        Angle => "angle",
        /// |F(P)| / (|∇F(P)|·L), the first-order distance to the surface.
        Residual => "residual",
        /// A magnitude claimed to be non-zero: passes when it exceeds the tolerance.
        Nonzero => "nonzero",
        /// Units in the last place against a double-double reference.
        Ulp => "ulp",
        /// Relative error of the hit parameters t (∞ for a wrong hit count).
        TRel => "t-rel",
        /// Missed plus spurious hits.
        Misclassified => "misclassified",
        /// The reference itself could not be computed: always a failure.
        Reference => "reference",
        /// The work item could not run (a panic, a missing feature): always a failure.
        Panic => "panic",
        /// A bounded search or iteration gave up (no sample points, no convergence): always a failure.
        GaveUp => "gave-up",
        /// None of the case's checks applies to a surface: a failure, never "0 checks, pass".
        NothingChecked => "nothing-checked",
        /// An exercise checker's verdict against the declared one (0: same, 1: different).
        Verdict => "verdict",
        /// An Embree hit that disagrees beyond its bound away from the silhouette (1) or not (0).
        GenuineDisagreement => "genuine-disagreement",
        /// Violations of the plugin contract in one call (a hit outside [t_min, t_max], hits
        /// not ascending, a NaN, a count above max_hits, the FP environment changed): passes at 0.
        Contract => "contract",
        /// A ray class or sweep whose every ray misses the surface: its rows cannot fail, so
        /// the family is a failure, never a pass.
        Vacuous => "vacuous",
    }
}

impl Metric {
    /// The unit an error in this metric is measured in (`columns.csv`).
    pub fn unit(self) -> &'static str {
        match self {
            Metric::Rel => "relative: |v − r| / max(|r|, floor)",
            Metric::Angle => "radians",
            Metric::Residual => "relative: |F(P)| / (|∇F(P)|·L), a distance over the case's length scale",
            Metric::Nonzero => "the magnitude itself, in the quantity's unit (must exceed the tolerance)",
            Metric::Ulp => "units in the last place",
            Metric::TRel => "relative error of t (∞: a wrong hit count)",
            Metric::Misclassified => "count of missed plus spurious hits",
            Metric::Reference => "count (1: the reference could not be computed)",
            Metric::Panic => "count (1: the work item could not run)",
            Metric::GaveUp => "count (1: a bounded search gave up)",
            Metric::NothingChecked => "count (1: no check applied)",
            Metric::Verdict => "0: the same verdict, 1: a different one",
            Metric::GenuineDisagreement => "0 or 1",
            Metric::Contract => "count of contract violations in one call",
            Metric::Vacuous => "count (1: every ray of the family misses)",
        }
    }
}

surfbench_core::named! {
    /// A row's judgement: pass, fail, or unconditioned — its tolerance is not finite (the
    /// condition number of a multiple root, or one that overflowed), so it cannot fail and
    /// is not counted as a pass either. Written `true`, `false` and `n/a`.
    pub enum Pass {
        /// It passes.
        Yes => "true",
        /// It fails.
        No => "false",
        /// Neither: its tolerance is not finite.
        Unconditioned => "n/a",
    }
}

impl Pass {
    /// It passed.
    pub fn passed(self) -> bool {
        self == Pass::Yes
    }
    /// It failed.
    pub fn failed(self) -> bool {
        self == Pass::No
    }
}

impl From<bool> for Pass {
    fn from(b: bool) -> Pass {
        if b {
            Pass::Yes
        } else {
            Pass::No
        }
    }
}

impl Metric {
    /// Judge a row: [`Metric::passes`], except that a non-finite tolerance of an error
    /// metric leaves the row unconditioned.
    pub fn judge(self, error: f64, tolerance: f64) -> Pass {
        match self.rule() {
            Rule::Never => Pass::No,
            Rule::Above => Pass::from(self.passes(error, tolerance)),
            Rule::AtMost if tolerance.is_finite() => Pass::from(self.passes(error, tolerance)),
            Rule::AtMost => Pass::Unconditioned,
        }
    }

    /// The pass rule: error ≤ tolerance, except `nonzero` (error > tolerance) and the
    /// rows that report a failure to check (`reference`, `panic`), which never pass.
    pub fn passes(self, error: f64, tolerance: f64) -> bool {
        match self.rule() {
            Rule::Above => error > tolerance,
            Rule::Never => false,
            Rule::AtMost => error <= tolerance,
        }
    }

    /// Each metric's pass rule, in one exhaustive match (a new metric must choose one).
    fn rule(self) -> Rule {
        match self {
            Metric::Nonzero => Rule::Above,
            Metric::Reference | Metric::Panic | Metric::GaveUp | Metric::NothingChecked | Metric::Vacuous => Rule::Never,
            Metric::Rel
            | Metric::Angle
            | Metric::Residual
            | Metric::Ulp
            | Metric::TRel
            | Metric::Misclassified
            | Metric::Verdict
            | Metric::GenuineDisagreement
            | Metric::Contract => Rule::AtMost,
        }
    }

    /// Does a larger value mean a worse result (an error), so growth is a regression?
    pub fn is_error(self) -> bool {
        self != Metric::Nonzero
    }
}

/// How a metric's rows pass: error ≤ tolerance, error > tolerance, or never (a row that
/// reports a failure to check).
#[derive(Clone, Copy)]
enum Rule {
    AtMost,
    Above,
    Never,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pass_rules() {
        assert!(Metric::Rel.passes(1e-12, 1e-11));
        assert!(!Metric::Rel.passes(f64::NAN, 1e-11));
        assert!(Metric::Nonzero.passes(1e-3, 1e-12));
        assert!(!Metric::Nonzero.passes(0.0, 1e-12));
        assert!(!Metric::Panic.passes(0.0, 1.0));
        for m in Metric::ALL {
            assert_eq!(Metric::parse(m.name()), Some(m));
        }
    }
}
