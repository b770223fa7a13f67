//! Criterion bench of `surfbench hunt` (issue #31): evaluations per second of one work
//! item's search (scoring a ray: its certified reference and its check rows), one thread,
//! 1 000 evaluations per iteration, on the careful built-in methods of a sphere and a torus.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

const CASE: &str = "name = 'bench'\nformulas = ['3.1']\n[rays]\nmethods = ['sphere-geometric', 'torus-culled/quartic-fast']\n[[surface]]\nname = 'sphere'\nkind = 'sphere'\nradius = 1.0\n[[surface]]\nname = 'torus'\nkind = 'torus'\nmajor = 1.0\nminor = 0.25\n";

fn hunt(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("surfbench-bench-hunt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let file = dir.join("bench.toml");
    std::fs::write(&file, CASE).expect("the case file");
    let cases = surfbench::load_cases(&[file]).expect("the case loads");
    let items = surfbench::hunt::items(&cases, None);
    let opt = surfbench::hunt::HuntOptions { seed: 0, budget: 1000, filter: None, plugin_timeout: 60.0 };
    let mut g = c.benchmark_group("hunt/evaluations");
    g.throughput(Throughput::Elements(opt.budget as u64));
    g.sample_size(10);
    for it in &items {
        g.bench_function(it.label().replace('/', "_"), |b| b.iter(|| surfbench::hunt::hunt_item(it, &opt).evals));
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, hunt);
criterion_main!(benches);
