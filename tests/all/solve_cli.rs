//! The `surfbench solvers` / `surfbench solve` contract that scripts depend on.

use crate::common;
use common::run;

#[test]
fn solvers_lists_the_registry_one_per_line() {
    let (code, out, _) = run(&["solvers"]);
    assert_eq!(code, Some(0));
    let names: Vec<&str> = out.lines().collect();
    let want: Vec<&str> = surfbench::solver::registry().iter().map(|s| s.name()).collect();
    assert_eq!(names, want);
    for n in [
        "quadratic-naive",
        "quadratic-stable",
        "cubic-cardano",
        "cubic-blinn",
        "quartic-ferrari",
        "quartic-odm",
        "roots-crate",
        "roots-sturm",
        "companion-eigen",
        "sturm-bisect",
        "aberth",
    ] {
        assert!(names.contains(&n), "{n}");
    }
}

#[test]
fn solve_prints_csv_roots_highest_power_first() {
    // t⁴ − 5t² + 4 = (t² − 1)(t² − 4)
    let (code, out, _) = run(&["solve", "--solver", "quartic-odm", "--", "1", "0", "-5", "0", "4"]);
    assert_eq!(code, Some(0));
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("solver,re,im"));
    let roots: Vec<f64> = lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f[0], "quartic-odm");
            assert_eq!(f[2], "0");
            f[1].parse().unwrap()
        })
        .collect();
    assert_eq!(roots, vec![-2.0, -1.0, 1.0, 2.0]);
    // Complex roots carry im ≠ 0: t² + 1.
    let (code, out, _) = run(&["solve", "--solver", "quadratic-stable", "--", "1", "0", "1"]);
    assert_eq!(code, Some(0));
    assert!(out.lines().skip(1).all(|l| l.ends_with(",1e0") || l.ends_with(",-1e0")), "{out}");
    // --solver all: every solver that applies to degree 2.
    let (code, out, _) = run(&["solve", "--solver", "all", "--", "1", "-3", "2"]);
    assert_eq!(code, Some(0));
    let used: std::collections::BTreeSet<&str> = out.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    assert!(used.contains("quadratic-naive") && used.contains("aberth") && !used.contains("quartic-odm"), "{used:?}");
}

#[test]
fn solve_all_runs_every_solver_past_one_that_fails_and_exits_0() {
    // x⁴ + 2x² + 1 = (x² + 1)²: companion-eigen's Schur iteration does not converge on it
    // (a finding of its own); the solvers after it still answer.
    let (code, out, err) = run(&["solve", "--solver", "all", "--", "1", "0", "2", "0", "1"]);
    assert_eq!(code, Some(0), "{err}");
    let names: Vec<&str> = out.lines().skip(1).map(|l| l.split(',').next().unwrap()).collect();
    let registry = run(&["solvers"]).1;
    let quartic: Vec<&str> = registry.lines().filter(|s| names.contains(s)).collect();
    for s in ["quartic-fast", "roots-crate", "interval", "aberth", "quartic-odm"] {
        assert!(quartic.contains(&s), "{s} missing from:\n{out}");
    }
    // quartic-fast finds no real root: its line is `quartic-fast,,`.
    assert!(out.lines().any(|l| l == "quartic-fast,,"), "{out}");
    // Failures are lines `NAME,error,"message"`, and only failures have `error`.
    for l in out.lines().skip(1).filter(|l| l.split(',').nth(1) == Some("error")) {
        assert!(l.split_once(",error,").is_some_and(|(_, m)| m.starts_with('"') && m.ends_with('"') && m.len() > 2), "{l}");
    }
    // Bad input is still exit 2.
    assert_eq!(run(&["solve", "--solver", "all", "--", "1", "x"]).0, Some(2));
}

#[test]
fn solve_bad_input_exits_2_with_one_line() {
    for (args, word) in [
        (vec!["--solver", "quartic-odm", "--", "1", "x", "2"], "not a number"),
        (vec!["--solver", "quartic-odm", "--", "1", "inf", "2"], "not finite"),
        (vec!["--solver", "all", "--", "0", "0", "0"], "identically zero"),
        (vec!["--solver", "all", "--", "0", "3"], "degree drops to 0"),
        (vec!["--solver", "nope", "--", "1", "2"], "unknown solver"),
        (vec!["--solver", "quadratic-naive", "--", "1", "0", "0", "1"], "does not support degree 3"),
        (vec!["--solver", "quadratic-naive", "--", "0", "1", "2"], "does not support degree 1"),
    ] {
        let mut a = vec!["solve"];
        a.extend(args.iter());
        let (code, out, err) = run(&a);
        assert_eq!(code, Some(2), "{a:?}: {err}");
        assert!(out.is_empty(), "{a:?} printed {out}");
        assert_eq!(err.trim().lines().count(), 1, "{a:?}: {err}");
        assert!(err.contains(word), "{a:?}: {err}");
    }
}

/// The hostile inputs of issue #16: each ends within the bound, prints no NaN or ±inf root,
/// and either solves (exit 0), names the solver that gave up (exit 1, the others printed), or
/// refuses the input (exit 2, nothing printed).
#[test]
fn hostile_polynomials_never_hang_and_never_print_a_non_finite_root() {
    let mut big = vec!["1".to_string()];
    big.extend(std::iter::repeat_n("0".to_string(), 99_999));
    big.push("1".into());
    let cases: Vec<(Vec<String>, &[i32])> = vec![
        (words("1 0 0 0 1 0 0 0 1"), &[0, 1]),
        (words("1 0 1 0 1"), &[0, 1]),
        (words("1 0 1.875 0 0.87890625"), &[0, 1]),
        (words("1e-300 0 1e300"), &[0]),
        (words("1e-310 1 1 1"), &[0, 1]),
        (words("5e-324 0 0 0 1"), &[0, 1]),
        (big, &[2]),
    ];
    for (c, allowed) in &cases {
        let label = if c.len() > 10 { format!("degree {}", c.len() - 1) } else { c.join(" ") };
        let mut args = vec!["solve", "--solver", "all", "--"];
        args.extend(c.iter().map(String::as_str));
        let (code, out, err) = common::run_bounded(&args, 60);
        let code = code.expect("exits normally, not by a signal");
        assert!(allowed.contains(&code), "{label}: exit {code}: {err}");
        assert!(!err.contains("panicked"), "{label}: {err}");
        if code == 2 {
            assert!(out.is_empty() && err.contains("error:"), "{label}: {out}{err}");
            continue;
        }
        for l in out.lines().skip(1) {
            let f: Vec<&str> = l.split(',').collect();
            // `NAME,error,"…"` (a solver that failed) and `NAME,,` (no root) print no number.
            if f[1] == "error" || (f[1].is_empty() && f[2].is_empty()) {
                continue;
            }
            for v in &f[1..] {
                let x: f64 = v.parse().unwrap_or_else(|_| panic!("{label}: `{l}`"));
                assert!(x.is_finite(), "{label}: non-finite root printed: {l}");
            }
        }
        if code == 1 {
            assert!(err.contains("did not converge") || err.contains("not finite"), "{label}: {err}");
        }
    }
    // The roots of 1e-300·t² + 1e300 are ±1e300·i: both quadratic forms find them (scaled).
    let (code, out, _) = common::run_bounded(&["solve", "--solver", "quadratic-stable", "--", "1e-300", "0", "1e300"], 60);
    assert_eq!(code, Some(0));
    let im: Vec<f64> = out.lines().skip(1).map(|l| l.split(',').nth(2).unwrap().parse().unwrap()).collect();
    assert_eq!(im.len(), 2, "{out}");
    assert!(im.iter().all(|x| (x.abs() / 1e300 - 1.0).abs() < 1e-15), "{out}");
    // 1e-310·t³ + t² + t + 1 has a root near −1e310, outside the f64 range: Cardano says so.
    let (code, _, err) = common::run_bounded(&["solve", "--solver", "cubic-cardano", "--", "1e-310", "1", "1", "1"], 60);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("outside the f64 range"), "{err}");
}

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

#[test]
fn the_degree_cap_is_each_solvers_own() {
    // (x − 1)(x − 2)…: a product would overflow; a random-coefficient polynomial of degree
    // 1000 has all its roots near the unit circle, a well-scaled test of the O(n²) solvers.
    let mut state = 12345u64;
    let mut coeff = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        format!("{:.6}", (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
    };
    let c: Vec<String> = (0..=1000).map(|_| coeff()).collect();
    let args =
        |solver: &str| -> Vec<String> { ["solve", "--solver", solver].iter().map(|s| s.to_string()).chain(c.iter().cloned()).collect() };
    for s in ["aberth", "sturm-bisect"] {
        let a = args(s);
        let (code, out, err) = common::run(&a.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(code, Some(0), "{s}: {err}");
        assert!(out.lines().count() > 2, "{s}: no roots");
    }
    let a = args("companion-eigen");
    let (code, _, err) = common::run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("past this solver's limit of 100"), "{err}");
    let mut a = args("aberth");
    a.push("1.0".into());
    let (code, _, err) = common::run(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("degree 1001: accepted are degrees up to 1000"), "{err}");
}

#[test]
fn solve_takes_hex_floats_as_the_reports_print_them() {
    let dec = common::run(&["solve", "--solver", "quadratic-stable", "1", "0", "-4"]);
    let hex = common::run(&["solve", "--solver", "quadratic-stable", "--", "0x1p+0", "0x0p+0", "-0x1p+2"]);
    assert_eq!(dec.0, Some(0));
    assert_eq!(dec, hex);
    let (code, _, err) = common::run(&["solve", "--solver", "quadratic-stable", "1", "0", "0xZZ"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("hex floats such as 0x1.8p+1"), "{err}");
}

#[test]
fn a_misspelt_flag_gets_clap_s_suggestion() {
    let (code, _, err) = common::run(&["solve", "--solvr", "all", "--", "1", "0", "-1"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("unexpected argument '--solvr'") && err.contains("'--solver'"), "{err}");
}
