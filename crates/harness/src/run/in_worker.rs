//! The worker's side of a plugin worker (`surfbench __worker`): the parent's side is
//! [`super::worker`]. Above [`super::execute`], which it calls, so that no two files of the
//! runner import each other.

use super::output::Wire;
use std::path::Path;

/// The worker's side: load the case, run its K-th item (only the plugin method `method`
/// when given, else only its built-in methods' rows are left to the parent), return the
/// JSON of its rows.
pub fn serve(case_file: &Path, k: usize, seed: u64, method: Option<String>) -> Result<String, String> {
    crate::plugin::set_in_worker();
    let case = super::load::load(case_file).map_err(|e| e.to_string())?;
    let cases = [case];
    let (item, job) = super::plan::all(&cases).into_iter().nth(k).ok_or_else(|| format!("{} has no work item {k}", case_file.display()))?;
    let select = method.map_or(crate::checks::ctx::Select::All, crate::checks::ctx::Select::Only);
    let out = super::execute::one(&item, job, seed, None, &select);
    serde_json::to_string(&Wire::pack(&out)?).map_err(|e| e.to_string())
}

/// The child's side of a plugin solver's polynomial hunt (`surfbench __hunt --family F
/// --solver S`): load the case with its plugins, hunt that family × solver, answer the row.
pub fn serve_poly_hunt(case_file: &Path, family: &str, solver: &str, seed: u64, budget: usize) -> Result<String, String> {
    crate::plugin::set_in_worker();
    let case = super::load::load(case_file).map_err(|e| e.to_string())?;
    let cases = [case];
    let it = crate::hunt::poly::items(&cases, None)
        .into_iter()
        .find(|i| i.family.name() == family && i.solver.name() == solver)
        .ok_or_else(|| format!("{} has no polynomial hunt item {family}/{solver}", case_file.display()))?;
    let opt = crate::hunt::HuntOptions { seed, budget, filter: None, plugin_timeout: 0.0 };
    serde_json::to_string(&crate::hunt::poly::hunt_item(&it, &opt)).map_err(|e| e.to_string())
}

/// The child's side (`surfbench __hunt`): load the case with its plugins, hunt surface K's
/// method `method`, and answer the row as JSON.
pub fn serve_hunt(case_file: &std::path::Path, surface: usize, method: &str, seed: u64, budget: usize) -> Result<String, String> {
    crate::plugin::set_in_worker();
    let case = super::load::load(case_file).map_err(|e| e.to_string())?;
    let cases = [case];
    let it = crate::hunt::items(&cases, None)
        .into_iter()
        .find(|i| i.surface == surface && i.method.name() == method)
        .ok_or_else(|| format!("{} has no hunt item {surface}/{method}", case_file.display()))?;
    let opt = crate::hunt::HuntOptions { seed, budget, filter: None, plugin_timeout: 0.0 };
    serde_json::to_string(&crate::hunt::hunt_item(&it, &opt)).map_err(|e| e.to_string())
}
