//! The run history (issue #17): recorded runs survive failures, the schema migrates, and
//! `history steps` finds an injected step and none in pure noise.

use crate::common;

use common::{bin, run, tmpdir, write_case};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;
use surfbench::history::Store;
use surfbench::rows::summary::SummaryRow;

const CASE: &str =
    "name = 'h'\nsamples = 2\nformulas = ['2.1']\nmethods = ['autodiff']\n[[surface]]\nname = 'ball'\nkind = 'sphere'\nradius = 1.0\n";

fn runs(db: &Path) -> usize {
    Store::open_existing(db).map(|s| s.list().unwrap().len()).unwrap_or(0)
}

#[test]
fn two_runs_are_two_runs_and_a_killed_run_adds_none() {
    let d = tmpdir("history-runs");
    let case = write_case(&d, "h.toml", CASE);
    let (out, db) = (d.join("out"), d.join("h.sqlite"));
    let args = ["run", &case, "--out", out.to_str().unwrap(), "--quiet", "--history", db.to_str().unwrap()];
    for _ in 0..2 {
        assert_eq!(run(&args).0, Some(0));
    }
    assert_eq!(runs(&db), 2);
    let (_, list, _) = run(&["history", "list", "--db", db.to_str().unwrap()]);
    assert!(list.starts_with("2 runs in"), "{list}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("History") && html.contains("2 runs recorded"), "no History section");
    // Killed while the report is being swapped in: the run was inserted but not committed.
    let mut child =
        bin().args(args).env("SURFBENCH_TEST_HOOK", "pause-in-replace").stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.as_mut().unwrap()).read_line(&mut line).unwrap();
    assert!(line.contains("paused"), "{line}");
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(runs(&db), 2, "a killed run was recorded");
    // Killed mid-run, before any report: nothing either; the next run is the third.
    let slow = write_case(
        &d,
        "slow.toml",
        "name = 's'\nformulas = ['3.1']\n[rays]\nrandom = 200000\n[[surface]]\nname = 'big'\nkind = 'torus'\nmajor = 1.0\nminor = 0.3\n",
    );
    let mut child = bin()
        .args(["run", &slow, "--out", out.to_str().unwrap(), "--quiet", "--history", db.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(800));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(runs(&db), 2);
    assert_eq!(run(&args).0, Some(0));
    assert_eq!(runs(&db), 3);
}

fn summary(err_max: f64) -> SummaryRow {
    SummaryRow {
        case: "syn".into(),
        formula: "3.1".into(),
        method: "implicit/quartic-odm".into(),
        oracle: "certified".into(),
        metric: surfbench::Metric::TRel,
        n: 100,
        pass: 100,
        fail: 0,
        err_max,
        err_p99: err_max,
        err_median: err_max,
        worst_input: String::new(),
        worst_surface: String::new(),
        repro: String::new(),
        unconditioned: 0,
    }
}

/// A synthetic history: 40 runs of one error series, `f(i)` at run i, commit `c<i>`.
fn synthetic(db: &Path, f: impl Fn(usize) -> f64) {
    let mut store = Store::open(db).unwrap();
    for i in 0..40 {
        let mut r = surfbench::Results::default();
        r.env.commit = format!("c{i}");
        let mut a = surfbench::Analysis::of(&r);
        a.summary = vec![summary(f(i))];
        store.record(&r, &a).unwrap();
    }
}

#[test]
fn history_steps_finds_an_injected_step_and_none_in_pure_noise() {
    use rand::{Rng, SeedableRng};
    let d = tmpdir("history-steps");
    let noise = |seed: u64| {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..40).map(|_| 10f64.powf(rng.gen_range(-0.1..0.1))).collect::<Vec<f64>>()
    };
    let n1 = noise(3);
    let (stepped, quiet) = (d.join("stepped.sqlite"), d.join("quiet.sqlite"));
    synthetic(&stepped, |i| 1e-15 * n1[i] * if i >= 27 { 50.0 } else { 1.0 });
    let n2 = noise(4);
    synthetic(&quiet, |i| 1e-15 * n2[i]);
    let (code, out, err) = run(&["history", "steps", "--db", stepped.to_str().unwrap()]);
    assert_eq!(code, Some(1), "a step up exits 1: {out}{err}");
    assert!(
        out.contains("since run 28") && out.contains("first commit after: c27") && out.contains("syn | 3.1 | implicit/quartic-odm"),
        "{out}"
    );
    assert_eq!(out.lines().count(), 1, "{out}");
    let (code, out, _) = run(&["history", "steps", "--db", quiet.to_str().unwrap()]);
    assert_eq!((code, out.trim()), (Some(0), "no step changes"));
    // The trend plots draw it, the regression marked.
    let plots = d.join("trend");
    let (code, out, err) = run(&["history", "trend", "--db", stepped.to_str().unwrap(), "--out", plots.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("1 plots"), "{out}");
    let svg = std::fs::read_to_string(plots.join("error-3.1-implicit_quartic-odm.svg")).unwrap();
    assert!(svg.contains("regression") && svg.contains("c27"), "the step is not marked");
    assert!(plots.join("error-3.1-implicit_quartic-odm.png").exists());
}

#[test]
fn the_schema_migrates_forward_and_refuses_a_newer_one() {
    let d = tmpdir("history-schema");
    let db = d.join("v1.sqlite");
    {
        let c = rusqlite::Connection::open(&db).unwrap();
        c.execute_batch(surfbench::history::schema::MIGRATIONS[0]).unwrap();
        c.execute_batch("PRAGMA user_version = 1; INSERT INTO runs (commit_id, branch, date, host, seed, threads, run_seconds, version, shard, checks, failed, unexpected) VALUES ('old', 'main', '2026-01-01T00:00:00Z', 'h', 0, 2, 1.0, '0.0.9', NULL, 10, 0, 0);").unwrap();
    }
    let s = Store::open(&db).unwrap();
    assert_eq!(s.version(), surfbench::history::schema::VERSION);
    let runs = s.list().unwrap();
    assert_eq!((runs.len(), runs[0].commit.as_str(), runs[0].exit_code), (1, "old", 0));
    drop(s);
    let newer = d.join("v99.sqlite");
    rusqlite::Connection::open(&newer).unwrap().execute_batch("PRAGMA user_version = 99").unwrap();
    let e = Store::open(&newer).err().unwrap();
    assert!(e.contains("newer"), "{e}");
    let (code, _, err) = run(&["history", "list", "--db", d.join("absent.sqlite").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(!d.join("absent.sqlite").exists(), "listing created a database");
}

#[test]
fn nightly_local_with_two_shards_equals_the_unsharded_run_and_records_it() {
    let d = tmpdir("nightly-local");
    let cases = ["cases/lecture/sphere.toml", "cases/lecture/torus.toml", "cases/lecture/simple.toml", "cases/exercises/answers.toml"]
        .map(|c| common::repo(c).display().to_string());
    let (out, db) = (d.join("nightly"), d.join("h.sqlite"));
    let st = std::process::Command::new("bash")
        .arg(common::repo(".ci/nightly-local"))
        .env("SURFBENCH", env!("CARGO_BIN_EXE_surfbench"))
        .env("CASES", cases.join(" "))
        .env("SHARDS", "2")
        .env("OUT", &out)
        .env("HISTORY", &db)
        .env("BASELINE", d.join("no-baseline"))
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    let single = d.join("single");
    let mut args = vec!["run".to_string()];
    args.extend(cases.iter().cloned());
    args.extend(["--out".into(), single.display().to_string(), "--quiet".into()]);
    assert_eq!(run(&args.iter().map(String::as_str).collect::<Vec<_>>()).0, Some(0));
    for f in ["checks.csv", "summary.csv", "lecture.csv"] {
        assert!(
            std::fs::read(out.join(f)).unwrap() == std::fs::read(single.join(f)).unwrap(),
            "{f} differs between the merged shards and the unsharded run"
        );
    }
    assert_eq!(runs(&db), 1);
}

#[test]
fn a_history_inside_the_report_folder_is_refused() {
    let d = tmpdir("history-inside");
    let case = write_case(&d, "h.toml", CASE);
    let out = d.join("out");
    let (code, _, err) =
        run(&["run", &case, "--out", out.to_str().unwrap(), "--quiet", "--history", out.join("h.sqlite").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("--history") && err.contains("inside --out"), "{err}");
    assert!(!out.exists());
}
