//! Numerics with no knowledge of surfaces: polynomials, exact arithmetic, the certified root
//! reference, double-double, statistics.

pub mod certified;
pub mod dd;
pub mod exact;
pub mod hexfloat;
pub mod poly;
pub mod stats;
