//! What the checks are fed: seeded sample points, rays, polynomial families and clusters.

pub mod classes;
pub mod clusters;
pub mod families;
pub mod rays;
pub mod samples;
pub mod seed;
