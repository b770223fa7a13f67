//! What the checks are fed: seeded sample points, rays and polynomial families.

pub mod families;
pub mod samples;
