//! Fault injection (the runtime switch `SURFBENCH_INJECT_FAULTS=1`): a solver that panics or
//! returns NaN on a sample yields failed rows carrying the reason, and the run still completes.

use crate::common;

#[test]
fn panicking_and_nan_solvers_become_failed_rows() {
    let d = common::tmpdir("faults");
    std::fs::write(
        d.join("a.toml"),
        "name='faulty'\nsamples=1\nformulas=['3.1']\n[rays]\nrandom=5\nmethods=['implicit/fault-nan', 'implicit/quadratic-stable']\n[[surface]]\nname='nan-sphere'\nkind='sphere'\nradius=1.0\n[[surface]]\nname='panic-sphere'\nkind='sphere'\nradius=2.0\n",
    )
    .unwrap();
    // The panicking solver only on the second case, so the first keeps its rows.
    std::fs::write(
        d.join("b.toml"),
        "name='panicky'\nsamples=1\nformulas=['3.1']\n[rays]\nrandom=3\nmethods=['implicit/fault-panic']\n[[surface]]\nname='p-sphere'\nkind='sphere'\nradius=1.0\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = common::bin()
        .env(surfbench::solver::INJECT_FAULTS, "1")
        .args(["run", d.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stdout));
    let text = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    // NaN roots: failed t-rel rows for that method; the honest solver still passes.
    assert!(text.lines().any(|l| l.starts_with("faulty,nan-sphere,3.1,implicit/fault-nan,") && l.contains(",false,")));
    assert!(text.lines().filter(|l| l.starts_with("faulty,nan-sphere,3.1,implicit/quadratic-stable,")).all(|l| l.contains(",true,")));
    // The panic: one failed row naming it, for that surface only.
    let p: Vec<&str> = text.lines().filter(|l| l.starts_with("panicky,p-sphere,run,")).collect();
    assert_eq!(p.len(), 1, "{text}");
    assert!(p[0].contains("panic: fault-panic: injected failure"), "{}", p[0]);
    assert!(out.join("report.md").exists());
}

#[test]
fn the_fault_solvers_exist_only_under_the_switch() {
    let d = common::tmpdir("faults-off");
    let case = common::write_case(
        &d,
        "a.toml",
        "name='faulty'\nsamples=1\nformulas=['3.1']\n[rays]\nrandom=1\nmethods=['implicit/fault-nan']\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n",
    );
    let o = common::bin()
        .env_remove(surfbench::solver::INJECT_FAULTS)
        .args(["run", &case, "--out", d.join("out").to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fault-nan"));
    assert!(!d.join("out").exists());
}
