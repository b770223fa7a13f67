//! The rows of `embree.csv` (always compiled, so reports merge and read without Embree).

use serde::{Deserialize, Serialize};

/// One row of `embree.csv`: one surface at one resolution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EmbreeRow {
    /// The case.
    pub case: String,
    /// The surface.
    pub surface: String,
    /// The mesh resolution n.
    pub resolution: usize,
    /// Triangles of the mesh.
    pub triangles: usize,
    /// The longest triangle edge.
    pub max_edge: f64,
    /// Rays traced.
    pub rays: usize,
    /// Rays whose Embree hit agrees within its bound.
    pub agree: usize,
    /// Disagreements explained by the silhouette.
    pub silhouette: usize,
    /// Genuine disagreements.
    pub genuine: usize,
    /// |t_embree − t_ref| over rays both hit, max and p99.
    #[serde(serialize_with = "crate::rows::missing::ser", deserialize_with = "crate::rows::missing::de")]
    pub t_err_max: f64,
    #[serde(serialize_with = "crate::rows::missing::ser", deserialize_with = "crate::rows::missing::de")]
    /// 99th-percentile |t_embree − t_ref| over the rays that agree.
    pub t_err_p99: f64,
    /// Embree ns per ray, single-ray API, one thread.
    pub embree_ns_single: f64,
    /// Embree ns per ray, stream API, one thread.
    pub embree_ns_stream: f64,
    /// Embree ns per ray, all threads.
    pub embree_ns_all_threads: f64,
    /// The analytic method timed beside it.
    pub analytic_method: String,
    /// Its ns per ray, one thread.
    pub analytic_ns: f64,
    /// The same method returning t only (no hit records, normals or allocation of hits).
    pub analytic_ns_t_only: f64,
    /// Analytic hit error (max over the same rays, with hit records and t only) against the
    /// certified reference.
    pub analytic_err_max: f64,
}

/// The columns of `embree.csv`.
pub const COLUMNS: [&str; 18] = [
    "case",
    "surface",
    "resolution",
    "triangles",
    "max_edge",
    "rays",
    "agree",
    "silhouette",
    "genuine",
    "t_err_max",
    "t_err_p99",
    "embree_ns_single",
    "embree_ns_stream",
    "embree_ns_all_threads",
    "analytic_method",
    "analytic_ns",
    "analytic_ns_t_only",
    "analytic_err_max",
];

surfbench_core::named! {
    /// How the Embree mesh's answer for one ray compares with the certified reference (its
    /// name is how the check rows and the EmbreeRow columns write it).
    pub enum Agreement {
        /// The same hit within the tessellation bound, or both miss.
        Agree => "agree",
        /// Different, near the silhouette, where the mesh may differ by its sag.
        Silhouette => "silhouette",
        /// Different where the bound says they must not be.
        Genuine => "genuine",
    }
}

/// The analytic method the oracle times on an undeformed sphere (its rows' `analytic_method`).
pub fn sphere_method() -> crate::intersect::Method {
    crate::intersect::Method::SphereGeometric
}

/// The analytic method the oracle times on an undeformed torus (its rows' `analytic_method`).
pub fn torus_method() -> crate::intersect::Method {
    crate::intersect::Method::TorusCulled(crate::solver::builtin::QUARTIC_FAST)
}
