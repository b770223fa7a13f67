//! Criterion bench of the plugin ABI path's own cost (issue #32), one thread: the code of
//! `plugins/examples/empty.c` linked in behind surfbench's plugin path, against the same
//! empty answer from a direct call, in the same run on the same inputs. The difference is
//! what the harness adds to every plugin call: for a solver (the torus-rays quartics, through
//! `Solver::solve`, whose checks both pay) and for an intersector (rays at the unit sphere).
//! The solver is timed twice: with the floating-point environment checked after each call
//! (every judged call), and once a pass, as the solver table's timing loop does.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use surfbench::inputs::families::generate;
use surfbench::intersect::external::Shape;
use surfbench::intersect::Ray;
use surfbench::spec::names::SolverFamily;

fn abi(c: &mut Criterion) {
    let problems = generate(SolverFamily::TorusRays, 512, 1);
    let flat: Vec<f64> = problems.iter().flat_map(|p| p.coeffs.iter().copied()).collect();
    let mut g = c.benchmark_group("abi/solve");
    g.throughput(Throughput::Elements(problems.len() as u64));
    for s in surfbench::plugin::empty_solvers() {
        g.bench_function(s.name(), |b| {
            b.iter(|| {
                for k in flat.chunks_exact(5) {
                    let _ = black_box(s.solve(black_box(k)));
                }
            })
        });
    }
    // As the solver table times them: the environment checked once a pass, not each call.
    let [abi, _] = surfbench::plugin::empty_solvers();
    g.bench_function("abi:empty, checked once a pass", |b| {
        b.iter(|| {
            surfbench::plugin::fpenv::checked_once(|| {
                for k in flat.chunks_exact(5) {
                    let _ = black_box(abi.solve(black_box(k)));
                }
            })
        })
    });
    g.finish();
    let shape = Shape::Sphere { center: [0.0; 3], r: 1.0 };
    let rays: Vec<Ray> = (0..512)
        .map(|i| {
            let a = i as f64 * 0.37;
            Ray::new(
                nalgebra::Vector3::new(3.0 * a.cos(), 3.0 * a.sin(), 0.5),
                nalgebra::Vector3::new(-a.cos(), -a.sin(), 0.0),
                0.0,
                f64::INFINITY,
            )
            .unwrap()
        })
        .collect();
    let mut g = c.benchmark_group("abi/intersect");
    g.throughput(Throughput::Elements(rays.len() as u64));
    for x in surfbench::plugin::empty_intersectors() {
        g.bench_function(x.name(), |b| {
            b.iter(|| {
                for r in &rays {
                    let _ = black_box(x.intersect(black_box(&shape), black_box(r)));
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, abi);
criterion_main!(benches);
