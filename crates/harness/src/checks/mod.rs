//! The checks: each produces rows from a case's inputs against an independent reference,
//! in a [`ctx::CheckCtx`].

pub mod answers;
pub mod clusters;
pub mod ctx;
pub mod deformed;
#[cfg(feature = "embree")]
pub mod embree;
pub mod formulas;
pub mod images;
pub mod measure;
pub mod ray_reference;
pub mod rays;
pub mod references;
pub mod roots;
pub mod solvers;
pub mod surface;

pub use ctx::{CheckCtx, Measured};
