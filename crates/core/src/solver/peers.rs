//! The `roots` crate (0.0.8), a peer under test, not a trusted reference.

use super::{Degrees, Roots, Solver};

/// `roots::find_roots_quadratic/cubic/quartic`, chosen by degree (real roots only).
pub struct RootsCrate;

impl Solver for RootsCrate {
    fn name(&self) -> &'static str {
        "roots-crate"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Range(1, 4)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let r = match k.len() - 1 {
            1 => roots::find_roots_linear(k[1], k[0]),
            2 => roots::find_roots_quadratic(k[2], k[1], k[0]),
            3 => roots::find_roots_cubic(k[3], k[2], k[1], k[0]),
            _ => roots::find_roots_quartic(k[4], k[3], k[2], k[1], k[0]),
        };
        Roots::from_real(r.as_ref().to_vec())
    }
}

/// `roots::find_roots_sturm` on the monic polynomial, with its `SimpleConvergency`
/// at eps = 1e-12 and 200 iterations (real roots only; search errors are dropped). At
/// eps = 1e-15 it reports `NoConvergency` for most roots, so 1e-12 is its best setting.
/// Known defect (test `roots_sturm_misses_the_largest_root`): on (t+1.7)(t+0.3)(t−0.4)(t−2.5)
/// it returns three roots and silently drops 2.5.
pub struct RootsSturm;

impl Solver for RootsSturm {
    fn name(&self) -> &'static str {
        "roots-sturm"
    }
    fn degrees(&self) -> Degrees {
        Degrees::AtLeast(1)
    }
    fn solve_exact_degree(&self, k: &[f64]) -> Roots {
        let n = k.len() - 1;
        // x^n + a[0] x^{n-1} + ... + a[n-1]
        let a: Vec<f64> = (0..n).map(|i| k[n - 1 - i] / k[n]).collect();
        let mut conv = roots::SimpleConvergency { eps: 1e-12, max_iter: 200 };
        let found = roots::find_roots_sturm(&a, &mut conv);
        Roots::from_real(found.into_iter().filter_map(Result::ok).collect())
    }
}
