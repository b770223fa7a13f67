//! Criterion bench of the certified reference (issue #30), one thread, the filtered and the
//! exact path timed in the same run on the same inputs: random rays of the sphere and the
//! torus (composition included: what one ray's reference costs), the composition alone, and
//! the torus-rays quartics of the solver families. Before timing, the two paths are checked
//! to agree on every input and the filter's decided share is printed.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use surfbench::geom::implicit::Implicit;
use surfbench::numeric::certified::real_roots_int;
use surfbench::numeric::exact::{from_rational, IPoly};
use surfbench::solver::reference::{filtered, real_roots};

fn rays(n: usize) -> Vec<([f64; 3], [f64; 3])> {
    let mut s: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut u = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n).map(|_| ([3.0 * u(), 3.0 * u(), 3.0 * u()], [u(), u(), u()])).collect()
}

fn agree(name: &str, polys: &[IPoly], t_min: f64) {
    let decided = polys.iter().filter(|p| filtered(p, t_min, f64::INFINITY).is_some()).count();
    for p in polys {
        assert_eq!(real_roots(p, t_min, f64::INFINITY), real_roots_int(p, t_min, f64::INFINITY), "{name}");
    }
    eprintln!("{name}: the filter decided {decided} of {}", polys.len());
}

fn reference(c: &mut Criterion) {
    let surfaces =
        [("sphere", Implicit::Sphere { center: [0.1, -0.2, 0.3], r: 1.0 }), ("torus", Implicit::Torus { major: 1.0, minor: 0.3 })];
    let rs = rays(512);
    for (name, s) in &surfaces {
        let polys: Vec<IPoly> = rs.iter().map(|(o, d)| s.line_poly_int(*o, *d).unwrap().0).collect();
        agree(name, &polys, 0.0);
        let mut g = c.benchmark_group(format!("reference/{name}-rays"));
        g.throughput(Throughput::Elements(rs.len() as u64));
        g.bench_function("filtered", |b| {
            b.iter(|| {
                rs.iter().map(|(o, d)| real_roots(&s.line_poly_int(*o, *d).unwrap().0, 0.0, f64::INFINITY).unwrap().len()).sum::<usize>()
            })
        });
        g.bench_function("exact", |b| {
            b.iter(|| {
                rs.iter()
                    .map(|(o, d)| real_roots_int(&s.line_poly_int(*o, *d).unwrap().0, 0.0, f64::INFINITY).unwrap().len())
                    .sum::<usize>()
            })
        });
        g.bench_function("compose", |b| {
            b.iter(|| rs.iter().map(|(o, d)| s.line_poly_int(black_box(*o), *d).unwrap().0.len()).sum::<usize>())
        });
        g.bench_function("compose-rational", |b| {
            b.iter(|| rs.iter().map(|(o, d)| s.line_poly_int_rational(black_box(*o), *d).unwrap().0.len()).sum::<usize>())
        });
        g.finish();
    }
    let fam = surfbench::spec::names::SolverFamily::parse("torus-rays").expect("a family");
    let quartics: Vec<IPoly> = surfbench::inputs::families::generate(fam, 256, 1)
        .iter()
        .map(|p| from_rational(&p.coeffs.iter().map(|x| num_rational::BigRational::from_float(*x).unwrap()).collect::<Vec<_>>()))
        .collect();
    agree("torus-rays quartics", &quartics, f64::NEG_INFINITY);
    let mut g = c.benchmark_group("reference/torus-rays-quartics");
    g.throughput(Throughput::Elements(quartics.len() as u64));
    g.bench_function("filtered", |b| {
        b.iter(|| quartics.iter().map(|p| real_roots(p, f64::NEG_INFINITY, f64::INFINITY).unwrap().len()).sum::<usize>())
    });
    g.bench_function("exact", |b| {
        b.iter(|| quartics.iter().map(|p| real_roots_int(p, f64::NEG_INFINITY, f64::INFINITY).unwrap().len()).sum::<usize>())
    });
    g.finish();
}

criterion_group!(benches, reference);
criterion_main!(benches);
