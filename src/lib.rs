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

pub mod affine;
pub mod case;
pub mod certified;
pub mod check;
pub mod cluster;
pub mod compare;
pub mod curvature;
pub mod dd;
pub mod derivative;
#[cfg(feature = "embree")]
pub mod embree_suite;
pub mod embree_table;
pub mod exact;
pub mod exercise;
pub mod families;
pub mod fd_step;
pub mod html;
pub mod image;
pub mod implicit;
pub mod intersect;
pub mod lecture;
pub mod model;
pub mod normal;
#[cfg(feature = "embree")]
pub mod oracle;
pub mod parametric;
pub mod pareto;
pub mod plots;
pub mod poly;
pub mod precision;
pub mod procedural;
pub mod ray_suite;
pub mod reference;
pub mod report;
pub mod run;
pub mod sample;
pub mod solver;
pub mod solver_table;
pub mod stats;
pub mod suite;
pub mod sweep;
pub mod tolerance;
pub mod vary;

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
