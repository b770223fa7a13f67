//! Check rows streamed to spool parts give the same report as rows held in memory: the same
//! checks.csv byte for byte and the same tables, on cases with failing rows (declared), sweeps,
//! finite-difference steps and exercise verdicts; and the CLI leaves no spool behind.

use crate::common;

use surfbench::analysis::Analysis;
use surfbench::rows::Results;

const CASES: [&str; 4] =
    ["cases/lecture/rays.toml", "cases/extremes/fd-step.toml", "cases/exercises/answers.toml", "cases/extremes/thin-torus.toml"];

fn run(spool: Option<std::path::PathBuf>) -> Results {
    let paths: Vec<_> = CASES.iter().map(|c| common::repo(c)).collect();
    let cases = surfbench::load_cases(&paths).expect("the shipped cases load");
    let opt = surfbench::RunOptions { seed: 7, spool, ..Default::default() };
    surfbench::run::run(&cases, &opt, &|_, _, _| {})
}

#[test]
fn spooled_rows_give_the_report_of_rows_in_memory() {
    let d = common::tmpdir("streaming");
    let spool = d.join("spool");
    std::fs::create_dir_all(&spool).unwrap();
    let mem = run(None);
    let disk = run(Some(spool.clone()));
    assert!(mem.checks.all().is_some() && disk.checks.all().is_none(), "one run in memory, one spooled");
    assert!(std::fs::read_dir(&spool).unwrap().count() >= CASES.len(), "one part per work item");
    mem.checks.write_csv(&d.join("mem.csv")).unwrap();
    disk.checks.write_csv(&d.join("disk.csv")).unwrap();
    let (a, b) = (std::fs::read(d.join("mem.csv")).unwrap(), std::fs::read(d.join("disk.csv")).unwrap());
    assert!(a.len() > 100_000, "the cases make rows");
    assert!(a == b, "checks.csv differs between memory and spool");
    assert_eq!(std::fs::read_dir(&spool).unwrap().count(), 0, "the parts are removed once copied");
    assert_eq!(
        (mem.checks.len(), mem.checks.failed(), mem.checks.kept().len()),
        (disk.checks.len(), disk.checks.failed(), disk.checks.kept().len())
    );
    let (x, y) = (Analysis::of(&mem), Analysis::of(&disk));
    assert!(
        mem.checks.failed() > 0 && !x.sweeps.is_empty() && !x.fd.is_empty() && !x.verdicts.is_empty(),
        "the cases exercise failing, sweep, FD and verdict rows"
    );
    assert_eq!(x.summary, y.summary);
    assert_eq!(x.verdicts, y.verdicts);
    assert_eq!(x.findings, y.findings);
    // (Debug text: an unmeasured sweep metric is NaN, which is not equal to itself.)
    assert_eq!(format!("{:?}", x.sweeps), format!("{:?}", y.sweeps));
    assert_eq!(format!("{:?}", x.fd), format!("{:?}", y.fd));
    assert_eq!(x.outcome, y.outcome);
    // The digests say what the rows say.
    let rows: Vec<surfbench::rows::Check> = csv::Reader::from_path(d.join("mem.csv")).unwrap().deserialize().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), disk.checks.len());
    assert_eq!(rows.iter().filter(|c| c.pass.failed()).count(), disk.checks.failed());
    assert_eq!(rows.iter().filter(|c| c.pass.passed()).count(), disk.checks.passed());
    let n: usize = disk.checks.groups().iter().map(|g| g.errors.len()).sum();
    assert_eq!(n, rows.len());
}

#[test]
fn a_cli_run_leaves_no_spool() {
    let d = common::tmpdir("streaming-cli");
    let out = d.join("out");
    let case = common::repo("cases/lecture/rays.toml");
    let o = common::run_quiet(&["run", case.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!out.join(surfbench::report::dir::SPOOL).exists(), "the spool folder is gone from the report");
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    assert_eq!(left, vec!["out".to_string()], "nothing beside the report");
    let rows = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    let summary: Vec<surfbench::rows::summary::SummaryRow> =
        csv::Reader::from_path(out.join("summary.csv")).unwrap().deserialize().map(|r| r.unwrap()).collect();
    assert_eq!(rows.lines().count() - 1, summary.iter().map(|s| s.n).sum::<usize>(), "every spooled row reached checks.csv");
}
