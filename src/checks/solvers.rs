//! The root-solver comparison: every registered solver on the same seeded families, the
//! same error metric against the certified reference, and the time per solve.

use crate::checks::roots::compare;
use crate::inputs::families::{generate, Problem};
pub use crate::rows::solver::{SolverRow, COLUMNS};
use crate::numeric::stats::summarize;
use crate::solver::{registry, Solver};
use crate::spec::names::{Named, SolverFamily};
use std::hint::black_box;
use std::time::Instant;

/// Median time per solve in ns, from batches of 32 (median of batch means).
pub fn time_solver(s: &dyn Solver, problems: &[Problem]) -> f64 {
    for p in problems.iter().take(64) {
        let _ = black_box(s.solve(black_box(&p.coeffs)));
    }
    let mut per: Vec<f64> = vec![];
    for _round in 0..3 {
        for chunk in problems.chunks(32) {
            let t0 = Instant::now();
            for p in chunk {
                let _ = black_box(s.solve(black_box(&p.coeffs)));
            }
            per.push(t0.elapsed().as_nanos() as f64 / chunk.len() as f64);
        }
    }
    summarize(&per).median
}

/// Evaluate one solver on one family.
pub fn evaluate(family: SolverFamily, s: &dyn Solver, problems: &[Problem]) -> Option<SolverRow> {
    let degree = problems.first()?.coeffs.len() - 1;
    if !s.supports(degree) {
        return None;
    }
    let mut errs = vec![];
    let mut nominal = vec![];
    let (mut wrong, mut missed, mut spurious) = (0, 0, 0);
    for p in problems {
        let found = s.solve(&p.coeffs).map(|r| r.real).unwrap_or_default();
        let e = compare(&found, &p.reference, 0.0);
        errs.push(e.max_rel);
        wrong += (!e.count_ok) as usize;
        missed += e.missed;
        spurious += e.spurious;
        if let Some(nom) = &p.nominal {
            nominal.push(compare(&found, nom, 0.0).max_rel);
        }
    }
    let sm = summarize(&errs);
    Some(SolverRow {
        case: String::new(),
        family: family.name().into(),
        solver: s.name().into(),
        n: problems.len(),
        ns_median: time_solver(s, problems),
        err_median: sm.median,
        err_p99: sm.p99,
        err_max: sm.max,
        wrong_count: wrong,
        missed,
        spurious,
        nominal_err_max: if nominal.is_empty() {
            f64::NAN
        } else {
            summarize(&nominal).max
        },
        pareto: false,
    })
}

/// Mark the Pareto front (minimal median time and minimal p99 error) within each family.
pub fn mark_pareto(rows: &mut [SolverRow]) {
    let fams: Vec<String> = rows.iter().map(|r| r.family.clone()).collect();
    for i in 0..rows.len() {
        let dominated = (0..rows.len()).any(|j| {
            j != i
                && fams[j] == fams[i]
                && rows[j].ns_median <= rows[i].ns_median
                && rows[j].err_p99 <= rows[i].err_p99
                && (rows[j].ns_median < rows[i].ns_median || rows[j].err_p99 < rows[i].err_p99)
        });
        rows[i].pareto = !dominated && rows[i].err_p99.is_finite();
    }
}

/// The whole table: every family × every applicable solver.
pub fn table(families: &[SolverFamily], n: usize, seed: u64) -> Vec<SolverRow> {
    let mut rows = vec![];
    for &f in families {
        let problems = generate(f, n, seed);
        for s in registry() {
            if let Some(r) = evaluate(f, *s, &problems) {
                rows.push(r);
            }
        }
    }
    mark_pareto(&mut rows);
    rows
}
