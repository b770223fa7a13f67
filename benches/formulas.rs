//! Criterion benches of the derivative methods behind the normal (2.1) and curvature
//! (4.1), (4.2) formulas: hand-derived, autodiff and finite differences, per surface.
//! Run with `make bench` (or `cargo bench -p surfbench-benches --bench formulas`).

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use nalgebra::Vector3;
use surfbench::geom::curvature::{h_implicit_std, k_implicit_std};
use surfbench::geom::derivative::{implicit_derivs, parametric_derivs, Method};
use surfbench::geom::implicit::Implicit;
use surfbench::geom::parametric::Parametric;

fn implicit_curvature(c: &mut Criterion) {
    let surfaces = [
        ("torus", Implicit::Torus { major: 1.0, minor: 0.35 }, Vector3::new(1.2, 0.3, 0.2)),
        ("heart", Implicit::Heart, Vector3::new(0.6, 0.3, 0.5)),
    ];
    let mut g = c.benchmark_group("implicit K,H (4.1-std, 4.2-std)");
    g.throughput(Throughput::Elements(1));
    for (name, s, p) in &surfaces {
        for m in [Method::Analytic, Method::Autodiff, Method::Fd(1e-4)] {
            g.bench_with_input(BenchmarkId::new(m.name(), name), p, |b, p| {
                b.iter(|| {
                    let (gr, h) = implicit_derivs(s, black_box(p), m, 1.0);
                    (k_implicit_std(&gr, &h), h_implicit_std(&gr, &h))
                })
            });
        }
    }
    g.finish();
}

fn parametric_normal(c: &mut Criterion) {
    let s = Parametric::Torus { major: 1.0, minor: 0.35 };
    let mut g = c.benchmark_group("parametric N = P_s x P_t (2.2)");
    g.throughput(Throughput::Elements(1));
    for m in [Method::Analytic, Method::Autodiff, Method::Fd(1e-5)] {
        g.bench_function(BenchmarkId::new(m.name(), "torus"), |b| {
            b.iter(|| {
                let j = parametric_derivs(&s, black_box([0.4, 1.1]), m);
                j.ps.cross(&j.pt)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, implicit_curvature, parametric_normal);
criterion_main!(benches);
