//! `surfbench hunt` (issue #31): planted bugs that the ray classes reach only by luck are
//! found within the default budget, the shrunk ray reproduces under `surfbench run` and is
//! the planted bug's (the careful build of the same code passes it), the result is the
//! same for a seed whatever the thread count, and bad input is refused before any work.

use crate::common::{repo, run, run_bounded, tmpdir, write_case};
use std::path::{Path, PathBuf};

fn build(dir: &Path, defs: &[&str], name: &str) -> PathBuf {
    build_from(dir, "plugins/tests/planted.c", defs, name)
}

/// `lib<name>.so` in `dir`, built from the repository's C file `src` with `defs`.
fn build_from(dir: &Path, src: &str, defs: &[&str], name: &str) -> PathBuf {
    let out = dir.join(format!("lib{name}.so"));
    let st = std::process::Command::new("cc")
        .args(["-O2", "-fPIC", "-shared", "-o"])
        .arg(&out)
        .arg(repo(src))
        .args(defs)
        .arg("-lm")
        .status()
        .expect("cc runs");
    assert!(st.success(), "cc {src}");
    out
}

fn plugin_case(lib: &Path) -> String {
    format!(
        "name = 'h'\nformulas = ['3.1']\n[rays]\nmethods = ['plugin:p']\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\ncenter = [0.1, -0.2, 0.3]\n",
        lib.display()
    )
}

/// hunt.csv as (header, rows).
fn hunt_csv(dir: &Path) -> (csv::StringRecord, Vec<csv::StringRecord>) {
    let mut r = csv::Reader::from_path(dir.join("hunt.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    (h, r.records().map(Result::unwrap).collect())
}

fn col(h: &csv::StringRecord, name: &str) -> usize {
    h.iter().position(|x| x == name).unwrap_or_else(|| panic!("no column {name}"))
}

/// The failing rows of plugin:p in a run's checks.csv.
fn plugin_failures(out: &Path) -> usize {
    let mut r = csv::Reader::from_path(out.join("checks.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let (m, p) = (col(&h, "method"), col(&h, "pass"));
    r.records().map(Result::unwrap).filter(|x| &x[m] == "plugin:p" && &x[p] == "false").count()
}

#[test]
fn the_hunt_finds_each_planted_bug_and_its_repro_fails_it_but_not_the_careful_build() {
    let d = tmpdir("hunt-planted");
    let careful = build(&d, &[], "careful");
    for bug in ["NEAR", "BIGDIR", "CONE"] {
        let lib = build(&d, &[&format!("-DBUG_{bug}")], bug);
        let case = write_case(&d, &format!("{bug}.toml"), &plugin_case(&lib));
        let out = d.join(format!("hunt-{bug}"));
        let (code, stdout, err) = run_bounded(&["hunt", &case, "-o", out.to_str().unwrap(), "-q"], 300);
        assert_eq!(code, Some(1), "BUG_{bug}: {stdout} {err}");
        let (h, rows) = hunt_csv(&out);
        assert_eq!(rows.len(), 1, "one work item");
        assert_eq!(&rows[0][col(&h, "verdict")], "fail", "BUG_{bug} not found: {:?}", rows[0]);
        // The default budget (above degree 4 an evaluation counts 50).
        let evals: usize = rows[0][col(&h, "evals")].parse().unwrap();
        assert!((19_000..=20_000).contains(&evals), "the default budget: {evals} evaluations");
        // The shrunk ray fails under `surfbench run` (the repro case) ...
        let repro = out.join("hunt.toml");
        let r = d.join(format!("repro-{bug}"));
        let (code, _, err) = run_bounded(&["run", repro.to_str().unwrap(), "-o", r.to_str().unwrap(), "-q"], 120);
        assert_eq!(code, Some(1), "BUG_{bug}: the repro does not fail: {err}");
        assert!(plugin_failures(&r) > 0, "BUG_{bug}: the repro's plugin rows pass");
        // ... and it is the planted bug's: the careful build of the same code passes it.
        let text = std::fs::read_to_string(&repro).unwrap().replace(&lib.display().to_string(), &careful.display().to_string());
        let swapped = write_case(&d, &format!("careful-{bug}.toml"), &text);
        let r = d.join(format!("careful-{bug}"));
        let _ = run_bounded(&["run", &swapped, "-o", r.to_str().unwrap(), "-q"], 120);
        assert_eq!(plugin_failures(&r), 0, "BUG_{bug}: the careful build fails the shrunk ray too: not the planted bug");
    }
}

/// No false alarms: the careful built-in methods and the careful plugin come out `pass`
/// after the default budget (20 000 evaluations each).
#[test]
fn careful_methods_and_a_careful_plugin_pass_the_hunt() {
    let d = tmpdir("hunt-careful");
    let lib = build(&d, &[], "careful");
    let case = write_case(
        &d,
        "c.toml",
        &format!(
            "name = 'c'\nformulas = ['3.1', '3.3']\n[rays]\nmethods = ['sphere-geometric', 'torus-culled/quartic-fast', 'deformed:sphere-geometric', 'plugin:p']\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\ncenter = [0.1, -0.2, 0.3]\n[[surface]]\nname = 'ring'\nkind = 'torus'\nmajor = 1.0\nminor = 0.25\n[[surface]]\nname = 'egg'\nkind = 'ellipsoid'\naxes = [1.5, 1.0, 0.7]\n",
            lib.display()
        ),
    );
    let out = d.join("o");
    let (code, stdout, err) = run_bounded(&["hunt", &case, "-o", out.to_str().unwrap(), "-q"], 600);
    let (h, rows) = hunt_csv(&out);
    let got: Vec<(String, String, String)> = rows
        .iter()
        .map(|r| (r[col(&h, "surface")].to_string(), r[col(&h, "method")].to_string(), r[col(&h, "verdict")].to_string()))
        .collect();
    for (s, m) in [
        ("ball", "sphere-geometric"),
        ("ring", "torus-culled/quartic-fast"),
        ("egg", "deformed:sphere-geometric"),
        ("ball", "plugin:p"),
        ("egg", "plugin:p"),
    ] {
        assert!(got.iter().any(|g| g.0 == s && g.1 == m), "{s}/{m} was not hunted: {got:?}");
    }
    // The plugin answers "not supported" on the torus: no ray is judged there.
    for g in &got {
        let want = if g.0 == "ring" && g.1 == "plugin:p" { "n/a" } else { "pass" };
        assert_eq!(g.2, want, "careful code flagged: {got:?}\n{stdout}");
    }
    assert_eq!(code, Some(0), "{stdout} {err}");
    // The default budget (above degree 4 an evaluation counts 50).
    let spent = |r: &csv::StringRecord| r[col(&h, "evals")].parse::<usize>().unwrap();
    assert!(rows.iter().filter(|r| &r[col(&h, "verdict")] == "pass").all(|r| (19_000..=20_000).contains(&spent(r))), "the default budget");
}

#[test]
fn a_hunt_is_the_same_for_a_seed_whatever_the_threads_and_its_failures_are_shrunk() {
    let d = tmpdir("hunt-determinism");
    let case = write_case(
        &d,
        "c.toml",
        "name = 'c'\nformulas = ['3.1']\n[rays]\nmethods = ['implicit-f64/quadratic-stable', 'sphere-geometric']\n[[surface]]\nname = 's'\nkind = 'sphere'\nradius = 1.0\n",
    );
    let mut tables = vec![];
    for (j, seed) in [("1", "5"), ("2", "5"), ("2", "6")] {
        let out = d.join(format!("o{j}-{seed}"));
        let (code, _, err) = run(&["hunt", &case, "-o", out.to_str().unwrap(), "-q", "--budget", "3000", "-j", j, "--seed", seed]);
        assert!(matches!(code, Some(0 | 1)), "{err}");
        let (h, rows) = hunt_csv(&out);
        // Everything but the speed and the repro command (it names the folder).
        let skip = [col(&h, "evals_per_s"), col(&h, "repro")];
        let keep: Vec<Vec<String>> =
            rows.iter().map(|r| r.iter().enumerate().filter(|(i, _)| !skip.contains(i)).map(|(_, x)| x.to_string()).collect()).collect();
        tables.push(keep);
    }
    assert_eq!(tables[0], tables[1], "-j 1 and -j 2 differ");
    assert_ne!(tables[1], tables[2], "another seed searched the same rays");
    // The f64-composed quadratic fails (a finding: F(L(t)) composed in f64 from far origins
    // misclassifies hits), and its shrunk ray is short where it can be: every number but one
    // has at most 20 significant bits (a random ray has 53 in each), and it still fails.
    // (The naive quadratic used to fail here, on t² + 2⁻¹⁰²¹t − 1: the scaling overflowed,
    // fixed; see `solver::tests::coefficients_spanning_more_than_2_960_...`.)
    let row = tables[0].iter().find(|r| r[2] == "implicit-f64/quadratic-stable").expect("the f64-composed row");
    assert_eq!(row[4], "fail", "{row:?}");
    let long = row[8]
        .split(['=', ',', ';'])
        .filter(|t| t.starts_with("0x") || t.starts_with("-0x"))
        .filter(|t| {
            let m = t.trim_start_matches('-').trim_start_matches("0x1.").trim_start_matches("0x0.").split('p').next().unwrap_or("");
            4 * m.trim_end_matches('0').len() > 20
        })
        .count();
    assert!(long <= 1, "the shrunk ray {} keeps {long} numbers of more than 20 bits", row[8]);
    let repro = d.join("o1-5").join("hunt.toml");
    let r = d.join("repro");
    let (code, _, err) = run(&["run", repro.to_str().unwrap(), "-o", r.to_str().unwrap(), "-q"]);
    assert_eq!(code, Some(1), "the shrunk ray does not fail under run: {err}");
}

#[test]
fn shrinking_cuts_bits_while_the_ray_still_fails() {
    use surfbench::hunt::shrink::cut_bits;
    let x = f64::from_bits(0x3ff5_5555_5555_5555);
    for bits in [0, 1, 4, 16, 32] {
        let y = cut_bits(x, bits);
        assert_eq!(y.to_bits() & ((1u64 << (52 - bits)) - 1), 0, "{bits} bits kept");
        assert!((y - x).abs() <= 2f64.powi(-(bits as i32)) * x.abs(), "rounded to nearest");
    }
}

#[test]
fn bad_hunt_input_is_refused_before_any_work() {
    let d = tmpdir("hunt-bad");
    let case = write_case(&d, "c.toml", "name = 'c'\n[rays]\n[[surface]]\nname = 's'\nkind = 'sphere'\nradius = 1.0\n");
    for (args, says) in [
        (vec!["--budget", "0"], "--budget 0"),
        (vec!["--filter", "nope/*"], "nothing to hunt"),
        (vec!["--plugin-timeout", "-1"], "--plugin-timeout"),
        (vec!["-j", "0"], "--threads 0"),
    ] {
        let out = d.join("o");
        let mut a = vec!["hunt", case.as_str(), "-o", out.to_str().unwrap()];
        a.extend(args.iter());
        let (code, _, err) = run(&a);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let (code, _, err) = run(&["hunt", d.join("absent.toml").to_str().unwrap(), "-o", d.join("o").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
}

/// The `[solvers]` domain: the naive quadratic is found off its floor and its shrunk
/// polynomial is short; a careful solver (aberth) passes the same budget.
#[test]
fn a_solver_family_hunt_finds_the_naive_quadratic_and_passes_a_careful_solver() {
    let d = tmpdir("hunt-solvers");
    let case = write_case(&d, "s.toml", "name = 's'\n[solvers]\nfamilies = ['sphere-rays']\ncount = 10\n");
    let out = d.join("o");
    let (code, stdout, err) = run_bounded(&["hunt", &case, "-o", out.to_str().unwrap(), "-q", "--budget", "4000"], 300);
    assert_eq!(code, Some(1), "{stdout} {err}");
    let (h, rows) = hunt_csv(&out);
    let row = |m: &str| rows.iter().find(|r| &r[col(&h, "method")] == m).unwrap_or_else(|| panic!("no {m} row"));
    let naive = row("quadratic-naive");
    assert_eq!(&naive[col(&h, "verdict")], "fail");
    assert!(naive[col(&h, "input")].starts_with("coeffs="), "{:?}", naive);
    assert!(naive[col(&h, "repro")].starts_with("surfbench solve --solver quadratic-naive -- "), "{:?}", naive);
    assert_eq!(&row("aberth")[col(&h, "verdict")], "pass");
    assert_eq!(&row("quadratic-stable")[col(&h, "verdict")], "pass");
    // The repro command runs.
    let repro = naive[col(&h, "repro")].to_string();
    let args: Vec<&str> = repro.split(' ').skip(1).collect();
    let (code, out, err) = run(&args);
    assert_eq!(code, Some(0), "{repro}: {out} {err}");
}

/// The hunt inside `run` (`[hunt] budget`): a planted bug the case's own 16 random rays
/// miss is found there, as a failing row tagged `sweep=hunt:drawn` on the same ray that
/// `surfbench hunt` finds with the same seed, and listed in the Hunt section; the careful
/// build passes (its hunt rows exist and pass); a bad `[hunt]` key is refused (exit 2).
#[test]
fn the_hunt_inside_run_adds_its_worst_ray_as_check_rows() {
    let d = tmpdir("hunt-in-run");
    let case_of = |lib: &Path| plugin_case(lib).replace("[rays]\n", "[hunt]\nbudget = 20000\n[rays]\nrandom = 16\n");
    let hunt_rows = |out: &Path| -> Vec<(String, String)> {
        let mut r = csv::Reader::from_path(out.join("checks.csv")).unwrap();
        let h = r.headers().unwrap().clone();
        let (m, p, i) = (col(&h, "method"), col(&h, "pass"), col(&h, "input"));
        r.records()
            .map(Result::unwrap)
            .filter(|x| &x[m] == "plugin:p" && x[i].starts_with("sweep=hunt:drawn;"))
            .map(|x| (x[p].to_string(), x[i].to_string()))
            .collect()
    };
    let lib = build(&d, &["-DBUG_NEAR"], "near");
    let case = write_case(&d, "near.toml", &case_of(&lib));
    let out = d.join("run-near");
    let (code, stdout, err) = run_bounded(&["run", &case, "-o", out.to_str().unwrap(), "-q", "--seed", "5"], 300);
    assert_eq!(code, Some(1), "{stdout} {err}");
    let rows = hunt_rows(&out);
    assert!(rows.iter().any(|(p, _)| p == "false"), "no failing hunt row: {rows:?}");
    // The same ray as `surfbench hunt --seed 5`.
    let h = d.join("hunt-near");
    let (code, _, err) = run_bounded(&["hunt", &case, "-o", h.to_str().unwrap(), "-q", "--seed", "5"], 300);
    assert_eq!(code, Some(1), "{err}");
    let (hh, hr) = hunt_csv(&h);
    let ray = &hr[0][col(&hh, "input")];
    assert!(rows.iter().all(|(_, i)| i == &format!("sweep=hunt:drawn;{ray}")), "{rows:?} vs {ray}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("## Hunt") && md.contains("1 of 1 hunted methods fail on their worst input, 0 of them as declared"),
        "no Hunt section"
    );
    // The careful build: hunt rows, all passing.
    let careful = build(&d, &[], "careful");
    let case = write_case(&d, "careful.toml", &case_of(&careful));
    let out = d.join("run-careful");
    let (code, stdout, err) = run_bounded(&["run", &case, "-o", out.to_str().unwrap(), "-q", "--seed", "5"], 300);
    assert_eq!(code, Some(0), "{stdout} {err}");
    let rows = hunt_rows(&out);
    assert!(!rows.is_empty() && rows.iter().all(|(p, _)| p == "true"), "{rows:?}");
    // Bad [hunt] input: exit 2, naming the key, nothing written.
    for (bad, says) in [
        ("budget = 0", "`budget` = 0"),
        ("budjet = 5", "budjet"),
        ("dir_exponents = [5, -5]", "dir_exponents"),
        ("distance = 0.5", "distance"),
    ] {
        let text = case_of(&careful).replace("budget = 20000", bad);
        let case = write_case(&d, "bad.toml", &text);
        let out = d.join("bad");
        let (code, _, err) = run(&["run", &case, "-o", out.to_str().unwrap(), "-q"]);
        assert_eq!(code, Some(2), "{bad}: {err}");
        assert!(err.contains(says) && err.contains("bad.toml"), "{bad}: {err}");
        assert!(!out.exists(), "{bad}: a report was written");
    }
}

/// A C-ABI solver plugin is hunted on its `[solvers]` families too (in a child process):
/// a quadratic that zeroes a root 10³⁰ times smaller than the other (`BUG_TINY`, which
/// the `sphere-rays` family never draws) is found, and the careful build passes.
#[test]
fn the_polynomial_hunt_finds_a_planted_solver_bug_and_passes_the_careful_build() {
    let d = tmpdir("hunt-solver-plugin");
    for (name, defs, verdict) in [("tiny", &["-DBUG_TINY"][..], "fail"), ("careful", &[][..], "pass")] {
        let so = build_from(&d, "plugins/tests/planted_solver.c", defs, name);
        let case = write_case(
            &d,
            &format!("{name}.toml"),
            &format!(
                "name = 's'\n[solvers]\nfamilies = ['sphere-rays']\ncount = 50\n[[plugin]]\nname = 'p'\nlibrary = '{}'\n",
                so.display()
            ),
        );
        let out = d.join(format!("hunt-{name}"));
        let (code, stdout, err) = run_bounded(&["hunt", &case, "-o", out.to_str().unwrap(), "-q", "--budget", "3000"], 300);
        assert!(matches!(code, Some(0 | 1)), "{stdout} {err}");
        let (h, rows) = hunt_csv(&out);
        let mine = rows.iter().find(|r| &r[col(&h, "method")] == "plugin:p").expect("the plugin solver is hunted");
        assert_eq!(&mine[col(&h, "verdict")], verdict, "{name}: {mine:?}");
        // Inside `run` ([hunt] budget): the worst polynomial is a check row tagged hunt, in
        // the plugin's worker; it fails the run exactly when the hunt's verdict is fail.
        let text = std::fs::read_to_string(&case).unwrap().replace("[solvers]", "[hunt]\nbudget = 3000\n[solvers]");
        let case = write_case(&d, &format!("{name}-run.toml"), &text);
        let out = d.join(format!("run-{name}"));
        let (code, stdout, err) = run_bounded(&["run", &case, "-o", out.to_str().unwrap(), "-q"], 300);
        let mut r = csv::Reader::from_path(out.join("checks.csv")).unwrap();
        let hh = r.headers().unwrap().clone();
        let hunted: Vec<String> = r
            .records()
            .map(Result::unwrap)
            .filter(|x| &x[col(&hh, "method")] == "plugin:p" && x[col(&hh, "input")].starts_with("sweep=hunt:drawn;coeffs="))
            .map(|x| x[col(&hh, "pass")].to_string())
            .collect();
        assert_eq!(hunted, [if verdict == "fail" { "false" } else { "true" }], "{name}: {stdout} {err}");
        // (The built-in naive quadratic and the peers fail their hunts too: findings, not
        // declared here; the plugin is named among the failures exactly when it fails.)
        assert!(matches!(code, Some(0 | 1)), "{err}");
        assert_eq!(stdout.contains("[plugin:p]"), verdict == "fail", "{name}: {stdout}");
    }
}

/// Families above degree 4 are hunted, each evaluation whose certified reference takes the
/// exact path counting 50 against the budget (`hunt::EXACT_COST`): Wilkinson's degree
/// 10 with a budget of 200 makes 4 evaluations per solver, and `interval` passes.
#[test]
fn high_degree_families_are_hunted_within_a_budget_that_counts_the_exact_path() {
    let d = tmpdir("hunt-high-degree");
    let case = write_case(&d, "w.toml", "name = 'w'\n[solvers]\nfamilies = ['wilkinson-10']\ncount = 20\n");
    let out = d.join("hunt");
    let (code, stdout, err) = run_bounded(&["hunt", &case, "-o", out.to_str().unwrap(), "-q", "--budget", "200"], 120);
    assert!(matches!(code, Some(0 | 1)), "{stdout} {err}");
    let (h, rows) = hunt_csv(&out);
    assert!(rows.len() >= 3, "{rows:?}");
    for r in &rows {
        assert_eq!(&r[col(&h, "evals")], "4", "{r:?}");
    }
    let interval = rows.iter().find(|r| &r[col(&h, "method")] == "interval").expect("interval is hunted");
    assert_eq!(&interval[col(&h, "verdict")], "pass", "{interval:?}");
}
