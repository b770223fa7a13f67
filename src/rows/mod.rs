//! The data contract: the rows of the report's CSV files (and of `merge`).

pub mod check;
pub mod embree;
