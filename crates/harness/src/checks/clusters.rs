//! Root-cluster sweeps of the solver comparison (`[solvers] sweeps`): every quartic solver
//! on the quartics of [`crate::inputs::clusters`]. Each (k, solver) becomes two rows tagged
//! with the sweep, so the sweep table and plots show where each solver breaks: `t-rel`, the
//! worst relative root error over the polynomials of k (∞ for a wrong real-root count), and
//! `misclassified`, their total missed plus spurious roots.

use crate::checks::ctx::{CheckCtx, Measured};
use crate::checks::ray_reference::root_condition;
use crate::checks::roots::compare;
use crate::geom::formula::Formula;
use crate::inputs::clusters::polynomials;
use crate::rows::{Input, Label, MethodId, Metric, Oracle, Value};
use crate::spec::names::{ClusterSweep, Sweep, SweepAt, SweepTag};
use crate::tolerance;

/// The rows of one sweep for every quartic solver.
pub fn cluster_checks(ctx: &mut CheckCtx, sweep: ClusterSweep) {
    let t_int = ctx.tol(tolerance::INTERSECT_T);
    for k in sweep.exponents() {
        let (polys, tally) = crate::solver::reference::traced(|| polynomials(sweep, k, ctx.seed));
        ctx.count_reference(crate::rows::env::SourceKind::Cluster, sweep.to_string(), &tally);
        let tag = SweepTag { sweep: Sweep::Cluster(sweep), at: SweepAt::K(k as f64) };
        let input = Input::Coeffs(polys.first().map(|p| p.coeffs.clone()).unwrap_or_default());
        let coeffs: Vec<&[f64]> = polys.iter().map(|p| p.coeffs.as_slice()).collect();
        for s in crate::solver::for_case(ctx.plugins).iter().filter(|s| s.supports(4)) {
            let (mut worst, mut miscl, mut tol) = (0.0f64, 0usize, 0.0f64);
            for (p, r) in polys.iter().zip(s.solve_batch(&coeffs)) {
                let found = r.map(|r| r.real).unwrap_or_default();
                let e = compare(&found, &p.reference, 0.0);
                worst = if e.max_rel.is_nan() { f64::INFINITY } else { worst.max(e.max_rel) };
                miscl += e.missed + e.spurious;
                let cond = p.reference.iter().map(|t| root_condition(&p.coeffs, *t, 1.0)).fold(0.0, f64::max);
                tol = tol.max(t_int * f64::EPSILON * cond);
            }
            let row = |metric, error, tolerance, value| Measured {
                label: Label::Formula(Formula::IntersectImplicit),
                method: MethodId::named(s.name()),
                oracle: Oracle::Certified,
                sample: k as usize,
                metric,
                error,
                tolerance,
                value,
                reference: Value::Text(format!("{} polynomials", polys.len())),
                sweep: Some(tag),
                input: input.clone(),
            };
            ctx.push(row(Metric::TRel, worst, tol, Value::text("")));
            ctx.push(row(Metric::Misclassified, miscl as f64, 0.0, Value::Text(format!("missed + spurious {miscl}"))));
        }
    }
}
