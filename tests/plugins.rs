//! Plugins (issue #13): user code through the C ABI and the batch protocol, isolated in
//! worker processes. Each test builds the plugins it needs from `plugins/` with the system C
//! compiler into its own temporary folder, so `cargo test` needs no `make plugins` first.

mod common;

use common::{run_bounded, tmpdir, write_case};
use std::path::{Path, PathBuf};

/// Compile `plugins/<src>` into `dir/lib<name>.so` with the given -D flags.
fn build(dir: &Path, src: &str, name: &str, defs: &[&str]) -> PathBuf {
    let out = dir.join(format!("lib{name}.so"));
    let st = std::process::Command::new("cc")
        .args(["-O2", "-fPIC", "-shared", "-o"])
        .arg(&out)
        .arg(common::repo(&format!("plugins/{src}")))
        .args(defs)
        .arg("-lm")
        .status()
        .expect("cc runs");
    assert!(st.success(), "cc {src}");
    out
}

fn rows(dir: &Path, file: &str) -> Vec<csv::StringRecord> {
    let mut r = csv::Reader::from_path(dir.join(file)).unwrap();
    r.records().map(Result::unwrap).collect()
}

fn header(dir: &Path, file: &str) -> csv::StringRecord {
    csv::Reader::from_path(dir.join(file)).unwrap().headers().unwrap().clone()
}

/// (failed, total) check rows of `method` on `surface`.
fn failures(out: &Path, surface: &str, method: &str) -> (usize, usize) {
    let h = header(out, "checks.csv");
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (s, m, p) = (col("surface"), col("method"), col("pass"));
    let mine: Vec<_> = rows(out, "checks.csv").into_iter().filter(|r| &r[s] == surface && &r[m] == method).collect();
    (mine.iter().filter(|r| &r[p] == "false").count(), mine.len())
}

const SPHERE_RAYS: &str = "formulas = ['3.1']\n[rays]\nrandom = 200\nsweep = [{ kind = 'distance', exponents = [0, 13] }, { kind = 'grazing', exponents = [1, 12] }]\n";

#[test]
fn a_careful_sphere_fails_no_more_than_sphere_geometric_and_a_naive_one_is_flagged_on_the_distance_sweep() {
    let d = tmpdir("plugin-sphere");
    let careful = build(&d, "examples/careful.c", "careful", &[]);
    let naive = build(&d, "examples/naive.c", "naive", &[]);
    let case = format!(
        "name = 'p'\n{SPHERE_RAYS}methods = ['sphere-geometric', 'plugin:careful', 'plugin:naive']\n[[plugin]]\nname = 'careful'\nlibrary = '{}'\n[[plugin]]\nname = 'naive'\nlibrary = '{}'\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\ncenter = [0.1, -0.2, 0.3]\n",
        careful.display(),
        naive.display()
    );
    let path = write_case(&d, "p.toml", &case);
    let out = d.join("out");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 120);
    let (geo, n_geo) = failures(&out, "ball", "sphere-geometric");
    let (car, n_car) = failures(&out, "ball", "plugin:careful");
    let (nai, n_nai) = failures(&out, "ball", "plugin:naive");
    assert!(n_car > 400 && n_car == n_geo && n_nai == n_geo, "rows: {n_geo} {n_car} {n_nai}; {err}");
    assert!(car <= geo, "careful fails {car}, sphere-geometric {geo}");
    assert!(nai > 0, "the naive sphere is not flagged");
    // Its failures sit on the distance sweep.
    let h = header(&out, "checks.csv");
    let (m, p, i) = (
        h.iter().position(|x| x == "method").unwrap(),
        h.iter().position(|x| x == "pass").unwrap(),
        h.iter().position(|x| x == "input").unwrap(),
    );
    assert!(rows(&out, "checks.csv")
        .iter()
        .filter(|r| &r[m] == "plugin:naive" && &r[p] == "false")
        .all(|r| r[i].starts_with("sweep=distance")));
    assert_eq!(code, Some(1), "the naive failures are not declared: exit 1");
}

#[test]
fn a_segfaulting_or_hanging_plugin_yields_failed_rows_and_the_run_completes() {
    let d = tmpdir("plugin-faults");
    let segv = build(&d, "tests/faulty.c", "segv", &["-DFAULT_SEGV"]);
    let hang = build(&d, "tests/faulty.c", "hang", &["-DFAULT_HANG"]);
    let surface = |n: &str| format!("[[surface]]\nname = '{n}'\nkind = 'sphere'\nradius = 1.0\n");
    const RAYS: &str = "formulas = ['3.1']\n[rays]\nrandom = 200\n";
    let a = write_case(
        &d,
        "a.toml",
        &format!("name = 'a'\n{RAYS}[[plugin]]\nname = 'segv'\nlibrary = '{}'\n{}", segv.display(), surface("s-segv")),
    );
    let b = write_case(
        &d,
        "b.toml",
        &format!("name = 'b'\n{RAYS}[[plugin]]\nname = 'hang'\nlibrary = '{}'\n{}", hang.display(), surface("s-hang")),
    );
    let c = write_case(&d, "c.toml", &format!("name = 'c'\n{RAYS}{}", surface("s-plain")));
    let out = d.join("out");
    let (code, stdout, err) = run_bounded(&["run", &a, &b, &c, "--out", out.to_str().unwrap(), "--quiet", "--plugin-timeout", "3"], 120);
    assert_eq!(code, Some(1), "{stdout}{err}");
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert!(checks.contains("SIGSEGV"), "no row names the signal");
    assert!(checks.contains("plugin timeout of 3 s"), "no row names the timeout");
    // The plain case ran in full and passes.
    let (f, n) = failures(&out, "s-plain", "sphere-geometric");
    assert!(n > 100 && f == 0, "{f}/{n}");
}

#[test]
fn bad_plugins_are_refused_before_anything_runs_naming_the_case_file() {
    let d = tmpdir("plugin-bad");
    let abi2 = build(&d, "tests/faulty.c", "abi2", &["-DFAULT_ABI2"]);
    let nosym = build(&d, "tests/faulty.c", "nosym", &["-DFAULT_NOSYM"]);
    let not_a_lib = d.join("text.so");
    std::fs::write(&not_a_lib, "not a library").unwrap();
    let cases: [(&str, String, &str); 6] = [
        ("abi2", format!("library = '{}'", abi2.display()), "ABI version 2"),
        ("nosym", format!("library = '{}'", nosym.display()), "neither surfbench_solve nor surfbench_intersect"),
        ("missing", "library = 'nowhere/libx.so'".into(), "no such file"),
        ("text", format!("library = '{}'", not_a_lib.display()), "cannot load"),
        ("both", format!("library = '{}'\ncommand = ['true']", abi2.display()), "exactly one of `library`"),
        ("bad name!", format!("library = '{}'", abi2.display()), "field `name`"),
    ];
    for (name, src, want) in cases {
        let path = write_case(
            &d,
            "bad.toml",
            &format!("name = 'x'\n[[plugin]]\nname = '{name}'\n{src}\n[[surface]]\nname = 's'\nkind = 'sphere'\nradius = 1.0\n"),
        );
        let out = d.join(format!("out-{}", name.len()));
        let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 60);
        assert_eq!(code, Some(2), "{name}: {err}");
        assert!(err.contains("bad.toml") && err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}: a report was written");
    }
}

#[test]
fn a_batch_peer_is_judged_and_its_time_marked_not_comparable() {
    let d = tmpdir("plugin-batch");
    // A peer in Python: the closed-form quadratic (it needs only the standard library).
    let peer = d.join("peer.py");
    std::fs::write(
        &peer,
        "import sys, cmath\nfor line in sys.stdin:\n    c = [float(x) for x in line.split()]\n    if len(c) != 3:\n        print('error')\n    else:\n        a, b, k = c\n        s = cmath.sqrt(b*b - 4*a*k)\n        for z in ((-b - s)/(2*a), (-b + s)/(2*a)):\n            print(f'{z.real!r},{z.imag!r}')\n    print()\n",
    )
    .unwrap();
    let path = write_case(
        &d,
        "b.toml",
        "name = 'b'\n[[plugin]]\nname = 'pyquad'\ncommand = ['python3', 'peer.py']\n[solvers]\nfamilies = ['sphere-rays']\ncount = 200\n",
    );
    let out = d.join("out");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 120);
    assert!(code == Some(0) || code == Some(1), "{err}");
    let h = header(&out, "solvers.csv");
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let peer_row = rows(&out, "solvers.csv").into_iter().find(|r| &r[col("solver")] == "plugin:pyquad").expect("a row for the peer");
    assert_eq!(&peer_row[col("timing")], "process, not comparable");
    assert_eq!(&peer_row[col("pareto")], "false");
    assert_eq!(&peer_row[col("n")], "200");
    let err_max: f64 = peer_row[col("err_max")].parse().unwrap();
    assert!(err_max.is_finite() && err_max < 1e-3, "the textbook quadratic, judged: {err_max}");
}

#[test]
fn a_solver_plugin_joins_the_families_the_sweeps_and_the_rays() {
    let d = tmpdir("plugin-solver");
    let gsl = d.join("libgsl_poly.so");
    let st = std::process::Command::new("cc")
        .args(["-O2", "-fPIC", "-shared", "-o"])
        .arg(&gsl)
        .arg(common::repo("plugins/peers/gsl_poly.c"))
        .args(["-lgsl", "-lgslcblas", "-lm"])
        .status()
        .unwrap();
    assert!(st.success(), "GSL (libgsl-dev) is needed: .ci/deps installs it");
    let path = write_case(
        &d,
        "g.toml",
        &format!("name = 'g'\nformulas = ['3.1']\n[[plugin]]\nname = 'gsl'\nlibrary = '{}'\n[solvers]\nfamilies = ['cubic-real-roots']\ncount = 100\n[rays]\nrandom = 50\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\n", gsl.display()),
    );
    let out = d.join("out");
    let (_, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 120);
    let solvers = std::fs::read_to_string(out.join("solvers.csv")).unwrap_or_else(|_| panic!("{err}"));
    assert!(solvers.contains("plugin:gsl"), "no solver row");
    let (f, n) = failures(&out, "ball", "implicit/plugin:gsl");
    assert!(n >= 100 && f == 0, "implicit/plugin:gsl on the sphere: {f} of {n} rows fail");
}

/// A library user's own solver and intersector, registered before the cases are loaded.
mod rust_users {
    use surfbench::intersect::external::{ExternalError, Intersector, Shape};
    use surfbench::intersect::Ray;
    use surfbench::solver::{Degrees, Roots, Solver};

    pub struct Halver;
    impl Solver for Halver {
        fn name(&self) -> &'static str {
            "halver"
        }
        fn degrees(&self) -> Degrees {
            Degrees::Exactly(2)
        }
        /// Wrong on purpose: every root halved. The checks must catch it.
        fn solve_exact_degree(&self, c: &[f64]) -> Roots {
            let r = surfbench::solver::QuadraticStable.solve(c).unwrap_or_default();
            Roots::from_real(r.real.iter().map(|x| x / 2.0).collect())
        }
    }

    pub struct Ball;
    impl Intersector for Ball {
        fn name(&self) -> &'static str {
            "ball-x"
        }
        fn intersect(&self, shape: &Shape, ray: &Ray) -> Result<Vec<f64>, ExternalError> {
            let Shape::Sphere { center, r } = *shape else {
                return Err(ExternalError::Unsupported(shape.kind()));
            };
            Ok(surfbench::intersect::sphere_geometric(&center.into(), r, ray)
                .into_iter()
                .filter(|t| (ray.t_min..=ray.t_max).contains(t))
                .collect())
        }
    }
    pub static HALVER: Halver = Halver;
    pub static BALL: Ball = Ball;
}

#[test]
fn a_registered_rust_solver_and_intersector_are_checked_like_built_in_ones() {
    surfbench::solver::register(&rust_users::HALVER).unwrap();
    surfbench::intersect::external::register(&rust_users::BALL).unwrap();
    assert!(surfbench::solver::register(&rust_users::HALVER).is_err(), "a name registered twice");
    let d = tmpdir("plugin-rust");
    let path = write_case(
        &d,
        "r.toml",
        "name = 'r'\nformulas = ['3.1']\n[solvers]\nfamilies = ['sphere-rays']\ncount = 100\n[rays]\nrandom = 100\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\n",
    );
    let cases = surfbench::load_cases(&[&path]).unwrap();
    let r = surfbench::run(&cases, &surfbench::RunOptions::default());
    let row = r.solvers.iter().find(|s| s.solver == "halver").expect("a families row");
    assert!(row.err_max >= 0.5, "the halved roots are caught: {}", row.err_max);
    let all = r.checks.all().expect("a library run keeps its rows in memory");
    let rows = |m: &str| all.iter().filter(|c| c.method.to_string() == m).collect::<Vec<_>>();
    let (good, bad) = (rows("ball-x"), rows("implicit/halver"));
    assert!(good.len() >= 200 && good.iter().all(|c| !c.pass.failed()), "ball-x: {} rows", good.len());
    assert!(!bad.is_empty() && bad.iter().any(|c| c.pass.failed()), "implicit/halver: {} rows", bad.len());
}
