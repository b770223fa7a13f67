//! Numerics with no knowledge of surfaces: polynomials, exact arithmetic, the certified root
//! reference, double-double, statistics.

pub mod certified;
pub mod dd;
pub mod exact;
pub mod hexfloat;
pub mod poly;
pub mod stats;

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
