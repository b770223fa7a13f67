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
        label: "3.1".parse().unwrap(),
        method: "implicit/quartic-odm".into(),
        oracle: surfbench::rows::Oracle::Certified,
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
    synthetic_cases(db, f, |_| "cases-a".into())
}

/// [`synthetic`] with the case-file hash `h(i)` at run i.
fn synthetic_cases(db: &Path, f: impl Fn(usize) -> f64, h: impl Fn(usize) -> String) {
    let mut store = Store::open(db).unwrap();
    for i in 0..40 {
        let mut r = surfbench::Results::default();
        r.env.commit = format!("c{i}");
        r.env.run_id = format!("synthetic-{i}");
        // Nightly: one run a day from 2026-11-01.
        r.env.date = surfbench::rows::env::rfc3339(1_793_491_200 + 86_400 * i as u64);
        r.cases_hash = h(i);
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
    assert!(svg.contains("2026-11-") && svg.contains("date of the run"), "the x axis is not the date");
    assert!(plots.join("error-3.1-implicit_quartic-odm.png").exists());
    // A report recorded into that history draws the stepped series against date and links
    // the plot from its step table.
    let case = common::write_case(
        &d,
        "c.toml",
        "name='c'\nsamples=2\nformulas=['4.1b']\nmethods=['autodiff']\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n",
    );
    let out = d.join("report");
    let (code, _, err) = run(&["run", &case, "-o", out.to_str().unwrap(), "-q", "--history", stepped.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("href=\"plots/trend-1.svg\""), "no trend link in the History section");
    let svg = std::fs::read_to_string(out.join("plots/trend-1.svg")).unwrap();
    assert!(svg.contains("syn | 3.1 | implicit/quartic-odm") && svg.contains("c27"), "the linked plot is not the stepped series");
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

/// A case with one failing check (the printed 4.1a on a sphere of radius 2, undeclared).
const FAILING: &str = "name='f'\nsamples=4\nformulas=['4.1a']\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n";

#[test]
fn first_opens_of_a_new_database_from_many_processes_do_not_race() {
    // Reliability III: two first runs migrated concurrently and the loser failed ("table
    // runs already exists"). Eight threads open one new file at once, three rounds.
    for round in 0..3 {
        let d = tmpdir(&format!("history-race-{round}"));
        let db = d.join("new.sqlite");
        let barrier = std::sync::Arc::new(std::sync::Barrier::new(8));
        let handles: Vec<_> = (0..8)
            .map(|_| {
                let (db, b) = (db.clone(), barrier.clone());
                std::thread::spawn(move || {
                    b.wait();
                    Store::open(&db).map(|s| s.version())
                })
            })
            .collect();
        for h in handles {
            assert_eq!(h.join().unwrap(), Ok(surfbench::history::schema::VERSION));
        }
    }
    // And as processes: three first runs with --history into one new database.
    let d = tmpdir("history-race-runs");
    let case = write_case(&d, "h.toml", CASE);
    let db = d.join("h.sqlite");
    let children: Vec<_> = (0..3)
        .map(|i| {
            bin()
                .args(["run", &case, "--out", d.join(format!("o{i}")).to_str().unwrap(), "--quiet", "--history", db.to_str().unwrap()])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(runs(&db), 3);
}

#[test]
fn history_record_reads_the_check_rows_and_records_a_report_once() {
    let d = tmpdir("history-record");
    let case = write_case(&d, "f.toml", FAILING);
    let (out, db) = (d.join("out"), d.join("h.sqlite"));
    assert_eq!(run(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).0, Some(1));
    let (code, text, err) = run(&["history", "record", out.to_str().unwrap(), "--db", db.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(text.contains("as run 1"), "{text}");
    let r = &Store::open_existing(&db).unwrap().list().unwrap()[0];
    assert!(r.checks > 0 && r.failed > 0 && r.exit_code == 1, "recorded as clean: {r:?}");
    // The same report again: refused, nothing added.
    let (code, _, err) = run(&["history", "record", out.to_str().unwrap(), "--db", db.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("already recorded, as run 1"), "{err}");
    assert_eq!(runs(&db), 1);
    // A report `run --history` recorded: refused too.
    let out2 = d.join("out2");
    assert_eq!(run(&["run", &case, "--out", out2.to_str().unwrap(), "--quiet", "--history", db.to_str().unwrap()]).0, Some(1));
    let (code, _, err) = run(&["history", "record", out2.to_str().unwrap(), "--db", db.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(runs(&db), 2);
}

#[test]
fn reading_never_writes_and_a_foreign_or_future_database_is_refused_before_any_work() {
    let d = tmpdir("history-foreign");
    let case = write_case(&d, "h.toml", CASE);
    // A read-only history (a downloaded artifact) is listed, its bytes unchanged.
    let db = d.join("h.sqlite");
    assert_eq!(run(&["run", &case, "--out", d.join("o").to_str().unwrap(), "--quiet", "--history", db.to_str().unwrap()]).0, Some(0));
    let before = std::fs::read(&db).unwrap();
    let mut perm = std::fs::metadata(&db).unwrap().permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(&db, perm).unwrap();
    for args in [&["history", "list"][..], &["history", "show", "latest"], &["history", "steps"]] {
        let mut a = args.to_vec();
        a.extend(["--db", db.to_str().unwrap()]);
        let (code, text, err) = run(&a);
        assert_eq!(code, Some(0), "{args:?}: {err}");
        assert!(!text.is_empty());
    }
    assert_eq!(std::fs::read(&db).unwrap(), before, "a read changed the database");
    // Another program's database: never written, by reads or by runs.
    let foreign = d.join("theirs.sqlite");
    rusqlite::Connection::open(&foreign)
        .unwrap()
        .execute_batch("CREATE TABLE accounts (id INTEGER, owner TEXT); INSERT INTO accounts VALUES (1, 'x');")
        .unwrap();
    let theirs = std::fs::read(&foreign).unwrap();
    let (code, _, err) = run(&["history", "list", "--db", foreign.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("not a surfbench history database"), "{err}");
    let out = d.join("never");
    let (code, _, err) = run(&["run", &case, "--out", out.to_str().unwrap(), "--quiet", "--history", foreign.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("not a surfbench history database"), "{err}");
    assert!(!out.exists(), "the run worked before refusing the database");
    assert_eq!(std::fs::read(&foreign).unwrap(), theirs, "another program's database was written");
    // A future schema: refused before any work too.
    let newer = d.join("v99.sqlite");
    {
        let c = rusqlite::Connection::open(&newer).unwrap();
        c.execute_batch(surfbench::history::schema::MIGRATIONS[0]).unwrap();
        c.execute_batch("PRAGMA user_version = 99").unwrap();
    }
    let (code, _, err) = run(&["run", &case, "--out", out.to_str().unwrap(), "--quiet", "--history", newer.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("newer"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_step_where_the_case_files_changed_is_said_so_not_blamed_on_a_commit() {
    let d = tmpdir("history-cases");
    let db = d.join("h.sqlite");
    // The error grows 32 420× at run 28, where the case file changed (a tolerance edited).
    synthetic_cases(&db, |i| if i >= 27 { 3.242e-11 } else { 1e-15 }, |i| if i >= 27 { "cases-b".into() } else { "cases-a".into() });
    let (code, out, err) = run(&["history", "steps", "--db", db.to_str().unwrap()]);
    assert_eq!(code, Some(1), "{err}");
    assert!(out.contains("since run 28 (the case files changed at this run; commit c27)") && out.contains("(3.24e4×)"), "{out}");
    // The same step with the case files unchanged is the commit's.
    let db2 = d.join("h2.sqlite");
    synthetic(&db2, |i| if i >= 27 { 3.242e-11 } else { 1e-15 });
    let (_, out, _) = run(&["history", "steps", "--db", db2.to_str().unwrap()]);
    assert!(out.contains("first commit after: c27") && !out.contains("case files changed"), "{out}");
}

#[test]
fn a_key_this_version_does_not_know_is_an_error_naming_the_file_and_the_value() {
    // The keys are read back typed, field by field (never split from joined text): a
    // formula renamed since a run was recorded is said, not silently dropped or mismatched.
    let d = tmpdir("history-unknown-key");
    let db = d.join("h.sqlite");
    synthetic(&db, |_| 1e-15);
    {
        let c = rusqlite::Connection::open(&db).unwrap();
        c.execute("UPDATE summary SET formula = '9.9' WHERE run = 3", []).unwrap();
    }
    for args in [["history", "steps", "--db"], ["history", "trend", "--db"]] {
        let mut a: Vec<&str> = args.to_vec();
        a.push(db.to_str().unwrap());
        let out = d.join("t");
        if args[1] == "trend" {
            a.extend(["--out", out.to_str().unwrap()]);
        }
        let (code, _, err) = run(&a);
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("h.sqlite") && err.contains("formula `9.9`") && err.contains("accepted: 1.1, 1.2"), "{err}");
    }
}
