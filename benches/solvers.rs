//! Criterion benches of every registered root solver on every input family (§3.1): one
//! group per family, `BenchmarkId(solver, family)`, throughput in polynomials. Before
//! timing, each solver's accuracy on the family is checked against the certified reference
//! and printed, so a fast wrong solver is visible next to its time.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use surfbench::checks::roots::compare;
use surfbench::inputs::families::generate;
use surfbench::solver::registry;
use surfbench::spec::names::SolverFamily;

fn solvers(c: &mut Criterion) {
    for fam in SolverFamily::ALL {
        let family = fam.name();
        let problems = generate(fam, 256, 1);
        let degree = problems[0].coeffs.len() - 1;
        // The coefficients side by side, as the report times them.
        let flat: Vec<f64> = problems.iter().flat_map(|p| p.coeffs.iter().copied()).collect();
        let mut g = c.benchmark_group(format!("solve/{family}"));
        g.throughput(Throughput::Elements(problems.len() as u64));
        for s in registry().iter().filter(|s| s.supports(degree)) {
            let wrong = problems
                .iter()
                .filter(|p| !compare(&s.solve(&p.coeffs).map(|r| r.real).unwrap_or_default(), &p.reference, 0.0).count_ok)
                .count();
            eprintln!("{family}/{}: {wrong} of {} polynomials with a wrong real-root count", s.name(), problems.len());
            g.bench_function(BenchmarkId::new(s.name(), family), |b| {
                b.iter(|| {
                    for c in flat.chunks_exact(degree + 1) {
                        black_box(s.solve(black_box(c)).ok());
                    }
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, solvers);
criterion_main!(benches);
