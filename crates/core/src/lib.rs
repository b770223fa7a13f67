//! surfbench's core, with no I/O: exact, double-double and certified arithmetic
//! ([`numeric`]), the lecture's surfaces, normals and curvatures ([`geom`]), the root solvers
//! ([`solver`]) and ray-surface intersection ([`intersect`]), and the [`tolerance`] table
//! every check reads. Folders depend only downward in that order (a test checks it).

// `!(x > 0.0)` and `!(a && x <= hi)` are used on purpose: they are also true for NaN, which
// must be rejected; the "simplified" forms are not.
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::nonminimal_bool)]

pub mod geom;
pub mod intersect;
pub mod names;
pub mod numeric;
pub mod solver;
pub mod tolerance;

pub use numeric::unique;
