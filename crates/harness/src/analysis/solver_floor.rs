//! The report's target for the general-degree solvers: one solver of any degree at the
//! conditioning floor on every polynomial of every family. Judged here, from the solver
//! rows and the registry (which solvers take any degree), for the report to show.

use crate::rows::solver::SolverRow;

/// Each general-degree solver's polynomials off the floor, and the ones at it everywhere.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GeneralFloor {
    /// (solver, polynomials off the floor, polynomials), over all families.
    pub per: Vec<(String, usize, usize)>,
    /// The solvers off the floor on none, in every family.
    pub winners: Vec<String>,
}

/// For each solver of any degree (the registry's, and plugins' that say so), the polynomials
/// off the floor over all families, and whether one is at the floor everywhere.
pub fn general_at_floor(rows: &[SolverRow]) -> GeneralFloor {
    let general = |name: &str| crate::solver::by_name(name).is_some_and(|s| matches!(s.degrees(), crate::solver::Degrees::AtLeast(1)));
    let names = crate::numeric::unique(rows.iter().filter(|r| general(&r.solver)).map(|r| r.solver.as_str()));
    let fams = crate::numeric::unique(rows.iter().map(|r| r.family.as_str()));
    let per: Vec<(String, usize, usize)> = names
        .iter()
        .map(|n| {
            let mine: Vec<_> = rows.iter().filter(|r| r.solver == *n).collect();
            (n.to_string(), mine.iter().map(|r| r.off_floor).sum(), mine.iter().map(|r| r.n).sum())
        })
        .collect();
    let winners = per
        .iter()
        .filter(|(n, off, _)| *off == 0 && rows.iter().filter(|r| r.solver == *n).count() == fams.len())
        .map(|(n, _, _)| n.clone())
        .collect();
    GeneralFloor { per, winners }
}
