//! Criterion benches of the Embree mesh oracle against the analytic intersection on the same
//! rays: a 9 800-triangle sphere against the Hearn–Baker test, a 20 000-triangle torus against
//! the origin-shifted quartic (`quartic-odm`, `quartic-fast`, `roots-crate`, `interval`), with and without
//! the bounding slab and cylinder cull, the culled first hit ray by ray, and the first hits of
//! all rays (two at a time where the solver can: the report's "t only"). Embree traces the
//! torus one ray at a time and as one stream.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use nalgebra::Vector3;
use rand::SeedableRng;
use surfbench::checks::embree::oracle::{first_hit, stream_of, trace_stream, with_scene, Mesh};
use surfbench::geom::parametric::Parametric;
use surfbench::inputs::rays::random_ray;
use surfbench::intersect::torus::{bounding_range, culled_roots, first_culled_root, first_hits};
use surfbench::intersect::{sphere_geometric, torus_quartic, Ray};
use surfbench::solver::by_name;

fn rays(n: usize, r: f64) -> Vec<Ray> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    (0..n)
        .map(|_| {
            let (o, d) = random_ray(&mut rng, r);
            Ray { origin: o, dir: d, t_min: 0.0, t_max: f64::INFINITY }
        })
        .collect()
}

fn f32rays(r: &[Ray]) -> Vec<([f32; 3], [f32; 3])> {
    r.iter().map(|x| (x.origin.map(|v| v as f32).into(), x.dir.map(|v| v as f32).into())).collect()
}

/// Embree single-ray tracing of `rays` on one thread, as one benchmark.
fn embree_bench(g: &mut criterion::BenchmarkGroup<criterion::measurement::WallTime>, name: &str, mesh: &Mesh, rays: &[Ray]) {
    with_scene(mesh, |scene| {
        let fr = f32rays(rays);
        g.bench_function(BenchmarkId::new("embree-1-thread", format!("{name}-{}tri", mesh.triangles.len())), |b| {
            b.iter(|| {
                let mut ctx = embree::IntersectContext::coherent();
                fr.iter().filter_map(|(o, d)| first_hit(scene, &mut ctx, *o, *d)).count()
            })
        });
    });
}

fn bench(c: &mut Criterion) {
    let n = 4096;
    let sphere_mesh = surfbench::checks::embree::uv_sphere([0.0; 3], 1.0, 100);
    let torus_mesh = Mesh::grid(&Parametric::Torus { major: 1.0, minor: 0.25 }, 100, 100, true, true);
    let rs = rays(n, 1.0);
    let rt = rays(n, 1.25);
    let mut g = c.benchmark_group("embree-vs-analytic");
    g.throughput(Throughput::Elements(n as u64));
    embree_bench(&mut g, "sphere", &sphere_mesh, &rs);
    g.bench_function(BenchmarkId::new("sphere-geometric", "sphere"), |b| {
        b.iter(|| rs.iter().map(|r| sphere_geometric(&Vector3::zeros(), 1.0, black_box(r)).len()).sum::<usize>())
    });
    embree_bench(&mut g, "torus", &torus_mesh, &rt);
    with_scene(&torus_mesh, |scene| {
        let fr = f32rays(&rt);
        g.bench_function(
            BenchmarkId::new("embree-stream-1-thread", format!("torus-{}tri", torus_mesh.triangles.len())),
            // A fresh stream for each pass (the trace writes the hits into it), built untimed.
            |b| b.iter_batched_ref(|| stream_of(&fr), |st| trace_stream(scene, st), BatchSize::LargeInput),
        );
    });
    // The torus fast path step by step: the shifted quartic alone, the cull alone (no
    // solve), cull + solve in the culled range, and its first hit only, per solver.
    for name in ["quartic-odm", "quartic-fast", "roots-crate", "interval"] {
        let s = by_name(name).expect("registered");
        g.bench_function(BenchmarkId::new(format!("torus-shifted/{name}"), "torus"), |b| {
            b.iter(|| {
                rt.iter()
                    .map(|r| {
                        let ts = -r.origin.dot(&r.dir) / r.dir.norm_squared();
                        // Checked, as the method and the culled path solve.
                        s.solve(&torus_quartic(1.0, 0.25, &r.at(ts), &r.dir)).map_or(0, |x| x.real.len())
                    })
                    .sum::<usize>()
            })
        });
        g.bench_function(BenchmarkId::new(format!("torus-culled/{name}"), "torus"), |b| {
            b.iter(|| rt.iter().map(|r| culled_roots(1.0, 0.25, black_box(r), s).map_or(0, |t| t.len())).sum::<usize>())
        });
        // The report's "t only": every ray's first hit, two rays at a time where the solver
        // can (quartic-fast), ray by ray otherwise.
        g.bench_function(BenchmarkId::new(format!("torus-first-hits/{name}"), "torus"), |b| {
            let mut out = vec![Ok(None); rt.len()];
            b.iter(|| {
                first_hits(1.0, 0.25, black_box(&rt), s, &mut out);
                out.iter().filter(|h| matches!(h, Ok(Some(_)))).count()
            })
        });
        // The first hit ray by ray, on the stack where the solver can.
        g.bench_function(BenchmarkId::new(format!("torus-first-hit/{name}"), "torus"), |b| {
            b.iter(|| rt.iter().filter_map(|r| first_culled_root(1.0, 0.25, black_box(r), s).ok().flatten()).sum::<f64>())
        });
    }
    g.bench_function(BenchmarkId::new("torus-cull-only", "torus"), |b| {
        b.iter(|| rt.iter().filter(|r| bounding_range(1.0, 0.25, black_box(r)).is_some()).count())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
