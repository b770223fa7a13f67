//! Test-only solvers that fail on purpose (registered only under [`super::INJECT_FAULTS`]`=1`).

use super::{Degrees, Roots, Solver};

/// Whether this process runs with the fault solvers ([`super::INJECT_FAULTS`]`=1`).
pub fn injected() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os(super::INJECT_FAULTS).is_some_and(|v| v == "1"))
}

/// Panics on every polynomial.
pub struct FaultPanic;
/// Returns NaN roots.
pub struct FaultNan;
pub(crate) static PANIC: FaultPanic = FaultPanic;
/// The planted solver that returns NaN roots.
pub static NAN: FaultNan = FaultNan;

impl Solver for FaultPanic {
    fn name(&self) -> &'static str {
        "fault-panic"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, _: &[f64]) -> Roots {
        panic!("fault-panic: injected failure")
    }
}

impl Solver for FaultNan {
    fn name(&self) -> &'static str {
        "fault-nan"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, c: &[f64]) -> Roots {
        Roots { real: vec![f64::NAN; c.len() - 1], complex: vec![] }
    }
}
