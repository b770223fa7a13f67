//! The `surfbench solvers` / `surfbench solve` contract that scripts depend on.

mod common;
use common::run;



#[test]
fn solvers_lists_the_registry_one_per_line() {
    let (code, out, _) = run(&["solvers"]);
    assert_eq!(code, Some(0));
    let names: Vec<&str> = out.lines().collect();
    let want: Vec<&str> = surfbench::solver::registry()
        .iter()
        .map(|s| s.name())
        .collect();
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
    let (code, out, _) = run(&[
        "solve",
        "--solver",
        "quartic-odm",
        "--",
        "1",
        "0",
        "-5",
        "0",
        "4",
    ]);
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
    assert!(
        out.lines()
            .skip(1)
            .all(|l| l.ends_with(",1e0") || l.ends_with(",-1e0")),
        "{out}"
    );
    // --solver all: every solver that applies to degree 2.
    let (code, out, _) = run(&["solve", "--solver", "all", "--", "1", "-3", "2"]);
    assert_eq!(code, Some(0));
    let used: std::collections::BTreeSet<&str> = out
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert!(
        used.contains("quadratic-naive")
            && used.contains("aberth")
            && !used.contains("quartic-odm"),
        "{used:?}"
    );
}

#[test]
fn solve_bad_input_exits_2_with_one_line() {
    for (args, word) in [
        (
            vec!["--solver", "quartic-odm", "--", "1", "x", "2"],
            "not a number",
        ),
        (
            vec!["--solver", "quartic-odm", "--", "1", "inf", "2"],
            "not finite",
        ),
        (
            vec!["--solver", "all", "--", "0", "0", "0"],
            "identically zero",
        ),
        (vec!["--solver", "all", "--", "0", "3"], "degree drops to 0"),
        (vec!["--solver", "nope", "--", "1", "2"], "unknown solver"),
        (
            vec!["--solver", "quadratic-naive", "--", "1", "0", "0", "1"],
            "does not support degree 3",
        ),
        (
            vec!["--solver", "quadratic-naive", "--", "0", "1", "2"],
            "does not support degree 1",
        ),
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
