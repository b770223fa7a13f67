//! surfbench: a numerical verification and benchmarking harness for the formulas of the
//! lecture "Surfaces I — The General Theory" (implicit, parametric, deformed and
//! procedural surfaces; their normals, intersections and curvatures).
//!
//! Module map, after the lecture's concepts:
//! - [`implicit`] F(P) = 0 (§1.1), [`parametric`] P(s,t) (§1.2), [`affine`] and deformed
//!   surfaces (§1.3), [`procedural`] blends (§1.4), [`poly`] exact polynomials;
//! - [`derivative`] analytic / autodiff / finite differences, [`normal`] (§2), [`curvature`] (§4);
//! - [`reference`] closed forms in double-double, [`tolerance`] the one tolerance table,
//!   [`check`] rows and metrics, [`suite`] the checks, [`lecture`] verdicts and findings;
//! - [`case`] case files, [`model`] what a case builds, [`sample`] seeded samples, [`report`] outputs.

// `!(x > 0.0)` is used on purpose: it is also true for NaN, which must be rejected.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod checks;
pub mod exercise;
pub mod geom;
pub mod inputs;
pub mod intersect;
pub mod numeric;
pub mod report;
pub mod rows;
pub mod run;
pub mod solver;
pub mod spec;
pub mod tolerance;

/// The distinct items in first-appearance order (report tables and plots list families,
/// methods and surfaces in the order the run produced them).
pub fn unique<T: PartialEq>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut out = vec![];
    for x in items {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out
}
