//! A Rust user's own solver and intersector, put through surfbench's checks beside the
//! built-in ones: register them, load cases, run, read the rows.
//!
//! `cargo run --release --example own_solver` prints the solver-family rows of `newton2`
//! and the ray checks of `my-sphere`.

use surfbench::intersect::external::{ExternalError, Intersector, Shape};
use surfbench::intersect::Ray;
use surfbench::solver::{Degrees, Roots, Solver};

/// The textbook quadratic, polished by one Newton step.
struct Newton2;

impl Solver for Newton2 {
    fn name(&self) -> &'static str {
        "newton2"
    }
    fn degrees(&self) -> Degrees {
        Degrees::Exactly(2)
    }
    fn solve_exact_degree(&self, c: &[f64]) -> Roots {
        let (a, b, k) = (c[2], c[1], c[0]);
        let disc = b * b - 4.0 * a * k;
        if disc < 0.0 {
            return Roots::default();
        }
        let s = disc.sqrt();
        let polish = |x: f64| x - (a * x * x + b * x + k) / (2.0 * a * x + b);
        Roots::from_real(vec![polish((-b - s) / (2.0 * a)), polish((-b + s) / (2.0 * a))])
    }
}

/// A sphere intersector in the style of a renderer: only kind 1.
struct MySphere;

impl Intersector for MySphere {
    fn name(&self) -> &'static str {
        "my-sphere"
    }
    fn intersect(&self, shape: &Shape, ray: &Ray) -> Result<Vec<f64>, ExternalError> {
        let Shape::Sphere { center, r } = *shape else {
            return Err(ExternalError::Unsupported(shape.kind()));
        };
        let f = ray.origin - nalgebra::Vector3::from(center);
        let a = ray.dir.norm_squared();
        let b = f.dot(&ray.dir);
        let disc = b * b - a * (f.norm_squared() - r * r);
        if disc < 0.0 {
            return Ok(vec![]);
        }
        let q = -(b + b.signum() * disc.sqrt());
        let mut t = vec![q / a, (f.norm_squared() - r * r) / q];
        t.sort_by(f64::total_cmp);
        t.retain(|x| (ray.t_min..=ray.t_max).contains(x));
        Ok(t)
    }
}

static NEWTON2: Newton2 = Newton2;
static MY_SPHERE: MySphere = MySphere;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    surfbench::solver::register(&NEWTON2)?;
    surfbench::intersect::external::register(&MY_SPHERE)?;
    let dir = std::env::temp_dir().join("surfbench-own-solver");
    std::fs::create_dir_all(&dir)?;
    let case = dir.join("mine.toml");
    std::fs::write(
        &case,
        "name = 'mine'\nformulas = ['3.1']\n[solvers]\nfamilies = ['sphere-rays']\ncount = 500\n[rays]\nrandom = 200\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\n",
    )?;
    let cases = surfbench::load_cases(&[&case])?;
    let results = surfbench::run(&cases, &surfbench::RunOptions::default());
    for r in results.solvers.iter().filter(|r| r.solver == "newton2" || r.solver == "quadratic-stable") {
        println!(
            "{:>16}  {:>12}  median {:.1} ns  max rel. error {:.2e}  wrong counts {}",
            r.solver, r.family, r.ns_median, r.err_max, r.wrong_count
        );
    }
    for m in ["my-sphere", "implicit/newton2", "sphere-geometric"] {
        // The per-group digests of the rows (counts, errors, worst row).
        let mine: Vec<_> = results.checks.groups().iter().filter(|g| g.method.to_string() == m).collect();
        let n: usize = mine.iter().map(|g| g.n).sum();
        let failed: usize = mine.iter().map(|g| g.fail).sum();
        println!("{m:>20}: {n} ray checks, {failed} fail");
    }
    Ok(())
}
