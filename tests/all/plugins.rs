//! Plugins (issue #13): user code through the C ABI and the batch protocol, isolated in
//! worker processes. Each test builds the plugins it needs from `plugins/` with the system C
//! compiler into its own temporary folder, so `cargo test` needs no `make plugins` first.

use crate::common;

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
    // A plugin's rays have a third row each, `contract`.
    assert!(n_car > 600 && 2 * n_car == 3 * n_geo && n_nai == n_car, "rows: {n_geo} {n_car} {n_nai}; {err}");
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
    // Each method's time is its own: a plugin worker times its plugin under the plugin's
    // name (they were once laid out by the unfiltered method list, so a plugin's times
    // came out as `sphere-geometric`'s, one row per worker).
    let th = header(&out, "timings.csv");
    let (tm, tf) = (th.iter().position(|x| x == "method").unwrap(), th.iter().position(|x| x == "family").unwrap());
    let random: Vec<String> = rows(&out, "timings.csv").iter().filter(|r| &r[tf] == "class-outside").map(|r| r[tm].to_string()).collect();
    let mut sorted = random.clone();
    sorted.sort();
    assert_eq!(sorted, ["plugin:careful", "plugin:naive", "sphere-geometric"], "timing rows of the outside rays: {random:?}");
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
    if !crate::common::in_own_process("plugins::a_registered_rust_solver_and_intersector_are_checked_like_built_in_ones") {
        return;
    }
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

// ---- The whole ray contract (issue #28): planted bugs flagged, careful code never. ----

/// The case the README teaches a renderer team: only `random = 200` and the two sweeps, on
/// a sphere and an ellipsoid; the plugin joins each surface's default methods.
fn taught_case(lib: &Path) -> String {
    format!(
        "name = 'taught'\n{SPHERE_RAYS}[[plugin]]\nname = 'p'\nlibrary = '{}'\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\ncenter = [0.1, -0.2, 0.3]\n[[surface]]\nname = 'egg'\nkind = 'ellipsoid'\naxes = [2.0, 1.0, 0.5]\n",
        lib.display()
    )
}

/// Run the taught case on `planted.c` built with `defs`: (exit code, failed rows of
/// plugin:p on the ball, on the egg, the run's folder).
fn planted(tag: &str, defs: &[&str]) -> (Option<i32>, usize, usize, PathBuf) {
    let d = tmpdir(&format!("planted-{tag}"));
    let lib = build(&d, "tests/planted.c", "planted", defs);
    let path = write_case(&d, "t.toml", &taught_case(&lib));
    let out = d.join("out");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 120);
    assert!(out.join("checks.csv").exists(), "{tag}: no report: {err}");
    let (ball, n_ball) = failures(&out, "ball", "plugin:p");
    let (egg, n_egg) = failures(&out, "egg", "plugin:p");
    // (A plugin that exits in its first call leaves one failed row per surface.)
    if !defs.contains(&"-DBUG_EXIT") {
        assert!(n_ball > 600 && n_egg > 600, "{tag}: the plugin ran on both surfaces ({n_ball}, {n_egg} rows)");
    }
    (code, ball, egg, out)
}

#[test]
fn the_taught_case_flags_every_planted_renderer_bug_and_never_careful_code() {
    let (code, ball, egg, _) = planted("careful", &[]);
    assert_eq!((ball, egg), (0, 0), "careful code flagged");
    // The built-in defaults may fail as their cases declare; the plugin's rows decide here.
    let _ = code;
    for bug in ["INSIDE", "TMAX", "UNIT", "EPS", "FLOAT"] {
        let (code, ball, egg, _) = planted(bug, &[&format!("-DBUG_{bug}")]);
        assert_eq!(code, Some(1), "{bug}");
        assert!(ball > 0 && egg > 0, "BUG_{bug} not flagged on both surfaces: ball {ball}, egg {egg}");
    }
}

/// The failed rows of plugin:p with `metric` (and the value of the first).
fn metric_failures(out: &Path, metric: &str) -> (usize, String) {
    let h = header(out, "checks.csv");
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let mine: Vec<_> = rows(out, "checks.csv")
        .into_iter()
        .filter(|r| &r[col("method")] == "plugin:p" && &r[col("metric")] == metric && &r[col("pass")] == "false")
        .collect();
    (mine.len(), mine.first().map(|r| r[col("value")].to_string()).unwrap_or_default())
}

#[test]
fn each_rule_of_the_ray_contract_is_a_failed_contract_row_naming_it() {
    for (bug, says) in [
        ("TMIN", "outside [t_min, t_max]"),
        ("TMAX", "outside [t_min, t_max]"),
        ("ORDER", "not ascending"),
        ("COUNT", "returned 17 hits"),
        ("NAN", "returned t = NaN"),
        ("FPENV", "rounding mode (toward +∞)"),
    ] {
        let (code, _, _, out) = planted(bug, &[&format!("-DBUG_{bug}")]);
        assert_eq!(code, Some(1), "{bug}");
        let (n, first) = metric_failures(&out, "contract");
        assert!(n > 0 && first.contains(says), "BUG_{bug}: {n} contract rows, first: {first}");
    }
    // Careful code keeps the contract on every ray: every contract row passes.
    let (_, _, _, out) = planted("careful-contract", &[]);
    assert_eq!(metric_failures(&out, "contract").0, 0);
}

/// Every row of the built-in methods, as text.
fn builtin_rows(out: &Path) -> Vec<String> {
    let h = header(out, "checks.csv");
    let m = h.iter().position(|x| x == "method").unwrap();
    rows(out, "checks.csv").into_iter().filter(|r| !r[m].starts_with("plugin:")).map(|r| r.iter().collect::<Vec<_>>().join(",")).collect()
}

#[test]
fn a_plugin_that_changes_the_fp_environment_prints_or_exits_leaves_the_builtin_rows_bit_identical() {
    let (_, _, _, base) = planted("quiet", &[]);
    let want = builtin_rows(&base);
    assert!(want.len() > 1000);
    for bug in ["FPENV", "PRINT", "EXIT"] {
        let (_, _, _, out) = planted(&format!("same-{bug}"), &[&format!("-DBUG_{bug}")]);
        assert!(builtin_rows(&out) == want, "BUG_{bug}: the built-in rows changed");
    }
    // The chatty plugin is judged like a quiet one, and what it printed is kept.
    let (code, ball, egg, out) = planted("chatty", &["-DBUG_PRINT"]);
    assert_eq!((ball, egg), (0, 0), "{code:?}");
    let said = std::fs::read_to_string(out.join("plugins.csv")).unwrap();
    assert!(said.contains("plugin:p,stdout") && said.contains("debug: kind 1") && said.contains("plugin:p,stderr"), "{said}");
    // exit(0) inside a call costs the plugin's method only: one failed row per surface naming it.
    let (code, _, _, out) = planted("exits", &["-DBUG_EXIT"]);
    assert_eq!(code, Some(1));
    let (n, first) = metric_failures(&out, "panic");
    assert!(n == 2 && first.contains("exited with status 0 before it answered"), "{n}: {first}");
}

#[test]
fn a_probe_answer_that_breaks_the_contract_is_refused_naming_it() {
    let d = tmpdir("planted-probe");
    let lib = build(&d, "tests/planted.c", "planted", &["-DBUG_PROBE"]);
    let path = write_case(&d, "t.toml", &taught_case(&lib));
    let out = d.join("out");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 60);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("t.toml") && err.contains("returned 17 hits for kind 1"), "{err}");
    assert!(!out.exists());
}

#[test]
fn solver_plugins_are_judged_on_complex_pairs_fp_environment_and_a_crash_in_one_degree() {
    let d = tmpdir("planted-solver");
    let case = |lib: &Path| {
        format!("name = 's'\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n[solvers]\nfamilies = ['sphere-rays', 'kahan', 'torus-rays']\ncount = 100\n", lib.display())
    };
    let go = |tag: &str, defs: &[&str]| {
        let lib = build(&d, "tests/planted_solver.c", tag, defs);
        let path = write_case(&d, &format!("{tag}.toml"), &case(&lib));
        let out = d.join(format!("out-{tag}"));
        let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 120);
        (code, err, out)
    };
    let solver_rows = |out: &Path| -> Vec<csv::StringRecord> {
        let h = header(out, "solvers.csv");
        let s = h.iter().position(|x| x == "solver").unwrap();
        rows(out, "solvers.csv").into_iter().filter(|r| &r[s] == "plugin:p").collect()
    };
    let col = |out: &Path, name: &str| header(out, "solvers.csv").iter().position(|x| x == name).unwrap();
    // Careful: both members of every pair, the environment kept.
    let (code, err, out) = go("careful", &[]);
    assert_eq!(code, Some(0), "{err}");
    let r = solver_rows(&out);
    assert!(r.len() == 2 && r.iter().all(|r| &r[col(&out, "complex_missed")] == "0" && &r[col(&out, "contract")] == "0"), "{r:?}");
    // One member of each pair: counted and failed.
    let (code, _, out) = go("half", &["-DBUG_HALF"]);
    assert_eq!(code, Some(1));
    let kahan = solver_rows(&out).into_iter().find(|r| &r[col(&out, "family")] == "kahan").unwrap();
    assert!(kahan[col(&out, "complex_missed")].parse::<usize>().unwrap() > 0, "{kahan:?}");
    // The FP environment: a contract count per family and a failed row.
    let (code, _, out) = go("fpenv", &["-DBUG_FPENV"]);
    assert_eq!(code, Some(1));
    assert!(solver_rows(&out).iter().all(|r| &r[col(&out, "contract")] == "100"));
    // A crash on quartics only: not refused at load; the [solvers] item fails naming the
    // signal, and the built-in solvers' rows are still there.
    let (code, err, out) = go("segv4", &["-DBUG_SEGV4"]);
    assert_eq!(code, Some(1), "{err}");
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert!(checks.contains("SIGSEGV") && checks.contains("plugin:p"), "{checks}");
    let all = rows(&out, "solvers.csv");
    assert!(all.iter().any(|r| &r[col(&out, "solver")] == "quartic-odm"), "the built-ins were lost");
}

#[test]
fn a_listed_method_that_applies_to_no_surface_is_refused() {
    let d = tmpdir("listed-method");
    let path = write_case(&d, "m.toml", "name = 'm'\n[rays]\nrandom = 4\nmethods = ['sphere-geometric', 'torus-culled/quartic-fast']\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\n");
    let (code, _, err) = run_bounded(&["run", &path, "--out", d.join("out").to_str().unwrap()], 60);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("m.toml") && err.contains("torus-culled/quartic-fast"), "{err}");
    assert!(err.contains("applies to none of the case's surfaces"), "{err}");
}

#[test]
fn a_family_whose_every_ray_misses_is_a_vacuous_failure_and_the_ellipsoid_grazing_sweep_hits() {
    let d = tmpdir("vacuous");
    // From three bounding radii no ray reaches the sphere by t = 1e-12, even with |d| = 2^30.
    let path = write_case(&d, "v.toml", "name = 'v'\nformulas = ['3.1']\n[rays]\nrandom = 20\nclasses = ['outside', 'scaled']\nt_max = 1e-12\nmethods = ['sphere-geometric']\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\n");
    let out = d.join("out");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 60);
    assert_eq!(code, Some(1), "{err}");
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert_eq!(checks.matches(",vacuous,").count(), 2, "{checks}");
    // The grazing sweep of an ellipsoid grazes the ellipsoid: every k ray hits it.
    let path = write_case(&d, "g.toml", "name = 'g'\nformulas = ['3.1']\n[rays]\nmethods = ['deformed:sphere-geometric']\nsweep = [{ kind = 'grazing', exponents = [1, 12] }]\n[[surface]]\nname = 'egg'\nkind = 'ellipsoid'\naxes = [2.0, 1.0, 0.5]\n");
    let out = d.join("out-g");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 60);
    assert_eq!(code, Some(0), "{err}");
    let h = header(&out, "checks.csv");
    let (m, i, r) = (
        h.iter().position(|x| x == "metric").unwrap(),
        h.iter().position(|x| x == "input").unwrap(),
        h.iter().position(|x| x == "reference").unwrap(),
    );
    let k_rows: Vec<_> = rows(&out, "checks.csv").into_iter().filter(|x| &x[m] == "misclassified" && x[i].contains("grazing:k=")).collect();
    assert_eq!(k_rows.len(), 12);
    assert!(k_rows.iter().all(|x| x[r].starts_with("2 hits")), "{k_rows:?}");
}

#[test]
fn careful_code_fails_nowhere_on_the_full_battery_of_a_sphere_an_ellipsoid_and_a_torus() {
    let d = tmpdir("careful-battery");
    let lib = build(&d, "examples/careful.c", "careful", &[]);
    let careful =
        ["plugin:careful", "sphere-geometric", "deformed:sphere-geometric", "torus-culled/quartic-fast", "torus-shifted/quartic-odm"];
    let case = format!(
        "name = 'battery'\n{SPHERE_RAYS}methods = {careful:?}\n[[plugin]]\nname = 'careful'\nlibrary = '{}'\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\ncenter = [0.1, -0.2, 0.3]\n[[surface]]\nname = 'egg'\nkind = 'ellipsoid'\naxes = [2.0, 1.0, 0.5]\n[[surface]]\nname = 'ring'\nkind = 'torus'\nmajor = 1.0\nminor = 0.3\n",
        lib.display()
    )
    .replace("random = 200", "random = 600");
    let path = write_case(&d, "b.toml", &case);
    let out = d.join("out");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 300);
    assert_eq!(code, Some(0), "careful code flagged: {err}");
    // Every class reached every surface, and the plugin ran on all three.
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    for class in ["outside", "scaled", "inside", "near", "segment", "tangent"] {
        assert!(checks.contains(&format!("class={class};")), "{class}");
    }
    for s in ["ball", "egg", "ring"] {
        assert!(failures(&out, s, "plugin:careful").1 > 1500, "{s}");
    }
}

/// Processes whose command line holds `marker` (helpers a plugin or peer left).
fn left_running(marker: &str) -> Vec<String> {
    let o = std::process::Command::new("pgrep").args(["-f", marker]).output().unwrap();
    String::from_utf8_lossy(&o.stdout).lines().map(str::to_string).collect()
}

#[test]
fn broken_batch_peers_are_refused_at_load_or_fail_their_rows_with_the_reason() {
    let d = tmpdir("peer-broken");
    let case = |name: &str, argv: &str| {
        write_case(
            &d,
            &format!("{name}.toml"),
            &format!("name = '{name}'\n[[plugin]]\nname = 'p'\ncommand = {argv}\n[solvers]\nfamilies = ['sphere-rays']\ncount = 20\n"),
        )
    };
    let peer = |file: &str, body: &str| {
        std::fs::write(d.join(file), body).unwrap();
    };
    // A good peer for comparison: numpy-free, the closed-form quadratic.
    peer("good.py", "import sys, cmath\nfor line in sys.stdin:\n    a, b, k = [float(x) for x in line.split()]\n    s = cmath.sqrt(b*b - 4*a*k)\n    for z in ((-b - s)/(2*a), (-b + s)/(2*a)):\n        print(f'{z.real!r},{z.imag!r}')\n    print()\n");
    peer("garbage.py", "import sys\nfor line in sys.stdin:\n    print('hello there')\n    print()\n");
    peer("exit3.py", "import sys\nsys.stderr.write('peer: out of licences\\n')\nsys.exit(3)\n");
    peer("hang.py", "import time\ntime.sleep(1000)\n");
    // Passes the probe (one polynomial), then breaks on the run's batch.
    peer("later.py", "import sys\nlines = sys.stdin.readlines()\nif len(lines) > 1:\n    sys.stderr.write('peer: batch too big\\n'); sys.exit(4)\nprint('1.0,0.0'); print('2.0,0.0'); print()\n");
    let refused: [(&str, &str, &str); 4] = [
        ("missing", "['./no-such-peer']", "cannot start `./no-such-peer`"),
        ("exit3", "['python3', 'exit3.py']", "exited with exit status: 3: peer: out of licences"),
        ("garbage", "['python3', 'garbage.py']", "output line 1: `hello there` is not `re,im`"),
        ("hang", "['python3', 'hang.py']", "did not finish within the plugin timeout of 2 s"),
    ];
    for (name, argv, want) in refused {
        let path = case(name, argv);
        let out = d.join(format!("out-{name}"));
        let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet", "--plugin-timeout", "2"], 60);
        assert_eq!(code, Some(2), "{name}: {err}");
        assert!(err.contains(&format!("{name}.toml")) && err.contains(want), "{name}: {err}");
        assert!(!out.exists(), "{name}: a report was written");
    }
    assert_eq!(left_running("hang.py"), Vec::<String>::new(), "the hung peer outlived the run");
    // Broken after the probe: a failed contract row that carries the reason; the built-in
    // solvers keep their rows.
    let path = case("later", "['python3', 'later.py']");
    let out = d.join("out-later");
    let (code, _, err) = run_bounded(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"], 120);
    assert_eq!(code, Some(1), "{err}");
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert!(
        checks.lines().any(|l| l.contains("plugin:p")
            && l.contains(",contract,")
            && l.contains("exited with exit status: 4: peer: batch too big")
            && l.contains(",false,")),
        "no failed contract row with the reason"
    );
    let solvers = std::fs::read_to_string(out.join("solvers.csv")).unwrap();
    assert!(solvers.lines().any(|l| l.contains(",quadratic-stable,") && l.contains("sphere-rays")), "the built-in rows went with it");
    assert!(solvers.lines().any(|l| l.contains("plugin:p") && l.contains("batch too big")), "solvers.csv has no failure reason");
    // Careful code is never flagged: the good peer passes.
    let path = case("good", "['python3', 'good.py']");
    let (code, _, err) = run_bounded(&["run", &path, "--out", d.join("out-good").to_str().unwrap(), "--quiet"], 120);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn a_peer_whose_helper_holds_stdout_open_passes_and_nothing_outlives_the_run() {
    let d = tmpdir("peer-helper");
    // The answer is right; a helper it starts keeps stdout open for 987 s.
    std::fs::write(
        d.join("helper.py"),
        "import sys, cmath, subprocess\nsubprocess.Popen(['sleep', '987652'])\nfor line in sys.stdin:\n    a, b, k = [float(x) for x in line.split()]\n    s = cmath.sqrt(b*b - 4*a*k)\n    for z in ((-b - s)/(2*a), (-b + s)/(2*a)):\n        print(f'{z.real!r},{z.imag!r}')\n    print()\nsys.stdout.flush()\n",
    )
    .unwrap();
    // A peer that prints without end: capped, not buffered whole.
    std::fs::write(d.join("flood.py"), "import sys\nsys.stdin.read()\nwhile True:\n    sys.stdout.write('1.0,0.0\\n' * 100000)\n").unwrap();
    let path = write_case(
        &d,
        "h.toml",
        "name = 'h'\n[[plugin]]\nname = 'p'\ncommand = ['python3', 'helper.py']\n[solvers]\nfamilies = ['sphere-rays']\ncount = 20\n",
    );
    let t0 = std::time::Instant::now();
    let (code, _, err) = run_bounded(&["run", &path, "--out", d.join("out").to_str().unwrap(), "--quiet", "--plugin-timeout", "30"], 120);
    assert_eq!(code, Some(0), "{err}");
    assert!(t0.elapsed().as_secs() < 25, "the run waited for the helper");
    assert_eq!(left_running("987652"), Vec::<String>::new(), "a helper outlived the run");
    let path = write_case(
        &d,
        "f.toml",
        "name = 'f'\n[[plugin]]\nname = 'p'\ncommand = ['python3', 'flood.py']\n[solvers]\nfamilies = ['sphere-rays']\ncount = 20\n",
    );
    let (code, _, err) = run_bounded(&["run", &path, "--out", d.join("out-f").to_str().unwrap(), "--quiet"], 120);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("printed more than") && err.contains("was killed"), "{err}");
}

#[test]
fn a_library_that_checks_nothing_hangs_at_load_or_starts_helpers_is_handled() {
    let d = tmpdir("plugin-load");
    let decline = build(&d, "tests/faulty.c", "decline", &["-DFAULT_NOSYM", "-DFAULT_DECLINE"]);
    let hang = build(&d, "tests/faulty.c", "ctorhang", &["-DFAULT_CTOR_HANG"]);
    let helper = build(&d, "tests/faulty.c", "ctorhelper", &["-DFAULT_CTOR_HELPER"]);
    let case = |name: &str, lib: &Path| {
        write_case(
            &d,
            &format!("{name}.toml"),
            &format!(
                "name = '{name}'\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n[solvers]\nfamilies = ['sample-b']\ncount = 20\n",
                lib.display()
            ),
        )
    };
    let (code, _, err) = run_bounded(&["run", &case("decline", &decline), "--out", d.join("o1").to_str().unwrap(), "--quiet"], 60);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("decline.toml") && err.contains("checks nothing"), "{err}");
    let t0 = std::time::Instant::now();
    let (code, _, err) =
        run_bounded(&["run", &case("hang", &hang), "--out", d.join("o2").to_str().unwrap(), "--quiet", "--plugin-timeout", "2"], 60);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("did not finish within the plugin timeout of 2 s"), "{err}");
    assert!(t0.elapsed().as_secs() < 30, "the probe's timeout is the plugin timeout");
    let path = write_case(
        &d,
        "helper.toml",
        &format!("name = 'helper'\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n[[surface]]\nname = 's'\nkind = 'sphere'\nradius = 1.0\n[rays]\nrandom = 10\nmethods = ['plugin:p']\n", helper.display()),
    );
    let (code, _, err) = run_bounded(&["run", &path, "--out", d.join("o3").to_str().unwrap(), "--quiet"], 120);
    assert!(code == Some(0) || code == Some(1), "{err}");
    assert_eq!(left_running("987651"), Vec::<String>::new(), "a helper a constructor started outlived the run");
    // A constructor that prints (JSON among it) is not mistaken for the probe's answer.
    let printer = build(&d, "tests/faulty.c", "ctorprint", &["-DFAULT_CTOR_PRINT"]);
    let path = write_case(
        &d,
        "printer.toml",
        &format!("name = 'printer'\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n[[surface]]\nname = 's'\nkind = 'sphere'\nradius = 1.0\n[rays]\nrandom = 10\nmethods = ['plugin:p']\n", printer.display()),
    );
    let (code, _, err) = run_bounded(&["run", &path, "--out", d.join("o4").to_str().unwrap(), "--quiet"], 120);
    assert!(code == Some(0) || code == Some(1), "{err}");
}

#[test]
fn one_library_reached_by_two_relative_paths_is_one_plugin() {
    let d = tmpdir("plugin-paths");
    std::fs::create_dir_all(d.join("a/lib")).unwrap();
    std::fs::create_dir_all(d.join("b")).unwrap();
    build(&d.join("a/lib"), "examples/careful.c", "careful", &[]);
    let body = |lib: &str, name: &str| {
        format!("name = '{name}'\n[[plugin]]\nname = 'careful'\nlibrary = '{lib}'\n[[surface]]\nname = 's-{name}'\nkind = 'sphere'\nradius = 1.0\n[rays]\nrandom = 5\nmethods = ['plugin:careful']\n")
    };
    let a = write_case(&d.join("a"), "a.toml", &body("lib/libcareful.so", "a"));
    let b = write_case(&d.join("b"), "b.toml", &body("../a/./lib/../lib/libcareful.so", "b"));
    let (code, _, err) = run_bounded(&["run", &a, &b, "--out", d.join("out").to_str().unwrap(), "--quiet"], 120);
    assert!(code == Some(0) || code == Some(1), "refused: {err}");
    assert!(!err.contains("another source"), "{err}");
    let checks = std::fs::read_to_string(d.join("out/checks.csv")).unwrap();
    assert!(
        checks.lines().any(|l| l.starts_with("a,s-a,3.1,plugin:careful"))
            && checks.lines().any(|l| l.starts_with("b,s-b,3.1,plugin:careful"))
    );
}
