//! Fault injection (feature `fault-injection`): a solver that panics or returns NaN on a
//! sample yields failed rows carrying the reason, and the run still completes.
#![cfg(feature = "fault-injection")]

mod common;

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
        .args([
            "run",
            d.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let text = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    // NaN roots: failed t-rel rows for that method; the honest solver still passes.
    assert!(text.lines().any(
        |l| l.starts_with("faulty,nan-sphere,3.1,implicit/fault-nan,") && l.contains(",false,")
    ));
    assert!(text
        .lines()
        .filter(|l| l.starts_with("faulty,nan-sphere,3.1,implicit/quadratic-stable,"))
        .all(|l| l.contains(",true,")));
    // The panic: one failed row naming it, for that surface only.
    let p: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("panicky,p-sphere,run,"))
        .collect();
    assert_eq!(p.len(), 1, "{text}");
    assert!(
        p[0].contains("panic: fault-panic: injected failure"),
        "{}",
        p[0]
    );
    assert!(out.join("report.md").exists());
}
