//! The checks: each produces rows from a case's inputs against an independent reference.

pub mod clusters;
#[cfg(feature = "embree")]
pub mod embree;
pub mod formulas;
pub mod images;
pub mod rays;
pub mod solvers;
