//! End-to-end tests of the `surfbench` binary: the report files, the lecture verdicts,
//! determinism, the exit statuses and bad input.

use crate::common;
use common::{bin, run_quiet as run, tmpdir, write_case};
use std::path::Path;

fn cases() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/lecture").display().to_string()
}

fn lecture_rows(dir: &Path) -> Vec<csv::StringRecord> {
    let mut r = csv::Reader::from_path(dir.join("lecture.csv")).unwrap();
    r.records().map(|x| x.unwrap()).collect()
}

fn verdict(rows: &[csv::StringRecord], label: &str, surface: &str) -> String {
    rows.iter().find(|r| &r[0] == label && &r[2] == surface).map(|r| r[3].to_string()).unwrap_or_else(|| "missing".into())
}

#[test]
fn shipped_cases_write_the_report_and_verdicts() {
    let out = tmpdir("report").join("latest");
    let o = run(&["run", &cases(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert_eq!(
        checks.lines().next().unwrap(),
        "case,surface,formula,method,oracle,sample,metric,error,tolerance,pass,value,reference,input"
    );
    let rows = lecture_rows(&out);
    // The misprints: (4.1) first form and (4.2) both forms fail; the rest hold.
    for s in ["sphere-r2", "torus", "ellipsoid", "torus-sheared", "hyperboloid"] {
        assert_eq!(verdict(&rows, "4.1a", s), "fails", "4.1a on {s}");
        assert_eq!(verdict(&rows, "4.1b", s), "holds", "4.1b on {s}");
        assert_eq!(verdict(&rows, "4.2a", s), "fails", "4.2a on {s}");
        assert_eq!(verdict(&rows, "4.2b", s), "fails", "4.2b on {s}");
        assert_eq!(verdict(&rows, "2.1", s), "holds", "2.1 on {s}");
        assert_eq!(verdict(&rows, "5.1-H", s), "not-applicable", "5.1-H on {s}");
    }
    for s in ["sphere-r2", "torus", "ellipsoid", "torus-sheared"] {
        assert_eq!(verdict(&rows, "4.3", s), "holds", "4.3 on {s}");
        assert_eq!(verdict(&rows, "4.4", s), "holds", "4.4 on {s}");
        assert_eq!(verdict(&rows, "2.2", s), "holds", "2.2 on {s}");
    }
    for s in ["ellipsoid", "torus-sheared", "elliptic-cone"] {
        assert_eq!(verdict(&rows, "1.1", s), "holds");
        assert_eq!(verdict(&rows, "1.2", s), "holds");
        assert_eq!(verdict(&rows, "2.3", s), "holds");
        assert_eq!(verdict(&rows, "2.3-tangent-rule", s), "holds");
        assert_eq!(verdict(&rows, "S4.3", s), "holds");
    }
    assert_eq!(verdict(&rows, "2.3-w", "torus-sheared"), "holds");
    assert_eq!(verdict(&rows, "2.3-tangent-rule", "sphere-moved"), "holds");
    // Findings carry the printed/correct ratio: exactly 2 for (4.2).
    let f = std::fs::read_to_string(out.join("findings.csv")).unwrap();
    let l = f.lines().find(|l| l.starts_with("4.2a,torus,")).expect("4.2a finding on the torus");
    assert!(l.contains(",2.000000"), "{l}");
    assert!(out.join("report.md").exists());
    // Intersection rows (§3) against the certified reference.
    let mut r = csv::Reader::from_path(out.join("checks.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    for (surface, formula, method) in [
        ("ray-torus", "3.1", "torus-shifted/quartic-odm"),
        ("ray-torus", "3.1", "implicit/quartic-odm"),
        ("ray-sphere", "3.1", "sphere-geometric"),
        ("ray-ellipsoid", "3.3", "deformed:sphere-geometric"),
        ("ray-torus-sheared", "3.3", "deformed:torus-shifted/quartic-odm"),
    ] {
        let mine: Vec<_> = rows.iter().filter(|x| &x[0] == "rays" && &x[1] == surface && &x[2] == formula && &x[3] == method).collect();
        assert!(mine.len() >= 100, "{surface} {method}: {} rows", mine.len());
        assert!(mine.iter().all(|x| &x[9] == "true"), "{surface} {method} has failures");
    }
    let t = std::fs::read_to_string(out.join("timings.csv")).unwrap();
    assert_eq!(
        t.lines().next(),
        Some("case,formula,surface,method,n,ns_median,ns_p10,ns_p90,family,ns_round_1,ns_round_2,ns_round_3,ns_round_4,ns_round_5,ns_round_6,ns_round_7,ns_round_8")
    );
    assert!(t.contains("rays,3.1,ray-torus,torus-shifted/quartic-odm,"));
}

#[test]
fn solver_families_write_solvers_csv_with_every_solver() {
    let d = tmpdir("solvers");
    let case = write_case(&d, "s.toml", "name='s'\n[solvers]\nfamilies=['sample-b','sphere-rays']\ncount=40\n");
    let out = d.join("o");
    let o = run(&["run", &case, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let mut r = csv::Reader::from_path(out.join("solvers.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    let quartic: Vec<&str> = rows.iter().filter(|x| &x[1] == "sample-b").map(|x| x.get(2).unwrap()).collect();
    for n in ["quartic-ferrari", "quartic-odm", "roots-crate", "roots-sturm", "companion-eigen", "sturm-bisect", "aberth"] {
        assert!(quartic.contains(&n), "{n} missing: {quartic:?}");
    }
    let odm = rows.iter().find(|x| &x[1] == "sample-b" && &x[2] == "quartic-odm").unwrap();
    let col = r.headers().unwrap().iter().position(|h| h == "wrong_count").unwrap();
    assert_eq!(&odm[col], "0", "quartic-odm wrong root counts on sample B");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Root solvers") && md.contains("Targets, measured in this run"));
}

#[test]
fn one_and_two_threads_give_identical_outputs() {
    let d = tmpdir("threads");
    let (a, b) = (d.join("t1"), d.join("t2"));
    for (o, t) in [(&a, "1"), (&b, "2")] {
        let r = run(&["run", &cases(), "--out", o.to_str().unwrap(), "--threads", t]);
        assert_eq!(r.status.code(), Some(0));
    }
    for f in ["checks.csv", "summary.csv", "lecture.csv", "findings.csv"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} differs between 1 and 2 threads");
    }
}

#[test]
fn same_seed_gives_identical_outputs() {
    let d = tmpdir("det");
    let (a, b) = (d.join("a"), d.join("b"));
    // (Seed 7 draws other rays than the seed-0 findings the cases declare: the exit status
    // may be 1; the two runs must agree on it, and on every file.)
    let mut codes = vec![];
    for o in [&a, &b] {
        let r = run(&["run", &cases(), "--out", o.to_str().unwrap(), "--seed", "7"]);
        codes.push(r.status.code());
    }
    assert!(codes[0] == codes[1] && matches!(codes[0], Some(0 | 1)), "{codes:?}");
    for f in ["checks.csv", "summary.csv", "lecture.csv", "findings.csv"] {
        assert_eq!(std::fs::read(a.join(f)).unwrap(), std::fs::read(b.join(f)).unwrap(), "{f} differs");
    }
    let c = d.join("c");
    run(&["run", &cases(), "--out", c.to_str().unwrap(), "--seed", "8"]);
    assert_ne!(std::fs::read(a.join("checks.csv")).unwrap(), std::fs::read(c.join("checks.csv")).unwrap());
}

#[test]
fn exit_status_1_on_unexpected_failure_and_on_expected_failure_that_passes() {
    let d = tmpdir("exit");
    let failing = write_case(&d, "f.toml", "name='f'\nsamples=4\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n");
    let o = run(&["run", &failing, "--out", d.join("o1").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(said.contains("FAIL f / s / 4.1a ["), "{said}");
    // Each FAIL line says how bad and how to reproduce it.
    let line = said.lines().find(|l| l.starts_with("FAIL f / s / 4.1a [autodiff]")).expect("a FAIL line");
    assert!(line.contains("4 of 4 rel checks fail, max error 3.000e0; reproduce: surfbench run "), "{line}");
    let passing = write_case(
        &d,
        "p.toml",
        "name='p'\nsamples=4\nexpect_fail=['4.1a','4.2a','4.2b','4.1b']\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n",
    );
    let o = run(&["run", &passing, "--out", d.join("o2").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stdout).contains("EXPECTED FAILURE NOW PASSES p / s / 4.1b"));
    let ok = write_case(
        &d,
        "ok.toml",
        "name='ok'\nsamples=4\nexpect_fail=['4.1a','4.2a','4.2b']\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n",
    );
    assert_eq!(run(&["run", &ok, "--out", d.join("o3").to_str().unwrap()]).status.code(), Some(0));
}

#[test]
fn bad_cases_exit_2_with_a_clear_message_and_no_report() {
    // Every file of the corpus is one kind of bad input; its `# expect:` lines (at the end,
    // so line numbers stay) are the fragments the message must hold.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_cases");
    let mut files: Vec<_> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "toml")).collect();
    files.sort();
    assert!(files.len() >= 40, "the corpus lost files: {}", files.len());
    for path in &files {
        let file = path.file_name().unwrap().to_string_lossy().to_string();
        let text = std::fs::read_to_string(path).unwrap();
        let words: Vec<&str> = text.lines().filter_map(|l| l.strip_prefix("# expect: ")).collect();
        assert!(!words.is_empty(), "{file} has no `# expect:` lines");
        let d = tmpdir(&file);
        let out = d.join("latest");
        let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/lecture/sphere.toml");
        let o = run(&["run", good.to_str().unwrap(), path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{file}: {err}");
        assert!(err.contains(&file), "{file}: the message does not name the file: {err}");
        for w in &words {
            assert!(err.contains(w), "{file}: message lacks `{w}`: {err}");
        }
        assert!(!err.contains("panicked"), "{file}: {err}");
        assert!(!err.chars().any(|c| c.is_control() && c != '\n'), "{file}: raw control characters reach the terminal: {err:?}");
        assert!(!out.exists(), "{file}: a report was written");
    }
}

#[test]
fn unknown_path_and_usage_errors_exit_2() {
    assert_eq!(run(&["run", "/nonexistent/case.toml"]).status.code(), Some(2));
    assert_eq!(bin().args(["frobnicate"]).output().unwrap().status.code(), Some(2));
}

#[test]
fn shards_merge_to_the_unsharded_run() {
    let d = tmpdir("shard");
    let full = d.join("full");
    assert_eq!(run(&["run", &cases(), "--out", full.to_str().unwrap()]).status.code(), Some(0));
    let mut shards = vec![];
    for k in 1..=3 {
        let s = d.join(format!("s{k}"));
        let o = run(&["run", &cases(), "--out", s.to_str().unwrap(), "--shard", &format!("{k}/3")]);
        assert!(matches!(o.status.code(), Some(0) | Some(1)), "{}", String::from_utf8_lossy(&o.stderr));
        shards.push(s.to_str().unwrap().to_string());
    }
    let merged = d.join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = bin().args(&args).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["checks.csv", "summary.csv", "lecture.csv", "findings.csv", "work.csv"] {
        assert_eq!(std::fs::read(full.join(f)).unwrap(), std::fs::read(merged.join(f)).unwrap(), "{f} differs after merge");
    }
    // A shard holds about a third of the work.
    let n = |p: &Path| std::fs::read_to_string(p.join("checks.csv")).unwrap().lines().count();
    assert!(n(Path::new(&shards[0])) < n(&full));
    assert_eq!(run(&["run", &cases(), "--shard", "4/3"]).status.code(), Some(2));
}

#[test]
fn compare_detects_an_injected_regression() {
    let d = tmpdir("compare");
    let base = d.join("base");
    assert_eq!(run(&["run", &cases(), "--out", base.to_str().unwrap()]).status.code(), Some(0));
    let same = d.join("same");
    std::fs::create_dir_all(&same).unwrap();
    std::fs::copy(base.join("summary.csv"), same.join("summary.csv")).unwrap();
    let o = bin().args(["compare", base.to_str().unwrap(), same.to_str().unwrap()]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stdout));
    assert!(same.join("compare.md").exists() && same.join("compare.csv").exists());
    // Inject: one summary row's max error grows 1000× and one gains a failure.
    let text = std::fs::read_to_string(base.join("summary.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let row = lines.iter().position(|l| l.starts_with("torus,4.1b,autodiff,closed-form,rel,")).expect("a 4.1b row");
    let mut f: Vec<String> = lines[row].split(',').map(String::from).collect();
    let max: f64 = f[8].parse().unwrap();
    f[8] = format!("{:e}", max.max(1e-16) * 1000.0);
    f[7] = "1".into();
    f[6] = (f[6].parse::<usize>().unwrap() - 1).to_string();
    lines[row] = f.join(",");
    let bad = d.join("bad");
    std::fs::create_dir_all(&bad).unwrap();
    std::fs::write(bad.join("summary.csv"), lines.join("\n") + "\n").unwrap();
    let o = bin().args(["compare", base.to_str().unwrap(), bad.to_str().unwrap()]).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("new-failure") && out.contains("error-growth") && out.contains("torus | 4.1b | autodiff"), "{out}");
    assert_eq!(
        exit_with_stdout_closed(&["compare", base.to_str().unwrap(), bad.to_str().unwrap()]),
        Some(1),
        "a closed pipe hid the regression"
    );
    assert_eq!(bin().args(["compare", "/nonexistent", bad.to_str().unwrap()]).output().unwrap().status.code(), Some(2));
}

#[test]
fn explicit_points_and_tolerance_overrides() {
    let d = tmpdir("explicit");
    let case = write_case(
        &d,
        "e.toml",
        "name='e'\nsamples=1\nformulas=['4.1b']\nmethods=['autodiff']\n[tolerances]\ncurvature-rel-exact = 1e-9\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\npoints=[[0.0, 0.0, 2.0]]\n",
    );
    let out = d.join("o");
    assert_eq!(run(&["run", &case, "--out", out.to_str().unwrap()]).status.code(), Some(0));
    let mut r = csv::Reader::from_path(out.join("checks.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 2, "one explicit and one random sample");
    assert!(rows[0][12].starts_with("p=0x0p+0,0x0p+0,0x1p+1"), "{}", &rows[0][12]);
    assert!(rows.iter().all(|x| x[8].parse::<f64>().unwrap() == 1e-9), "override recorded: {}", &rows[0][8]);
    let bad = write_case(&d, "b.toml", "name='b'\n[tolerances]\ncurvature-rel = 1e-9\n[[surface]]\nname='s2'\nkind='sphere'\nradius=2.0\n");
    let o = run(&["run", &bad, "--out", d.join("o2").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown tolerance `curvature-rel`"));
}

#[cfg(feature = "embree")]
#[test]
fn embree_oracle_agrees_on_sphere_and_torus_meshes() {
    let d = tmpdir("embree");
    let case = write_case(
        &d,
        "e.toml",
        "name='e'\nsamples=1\nformulas=['2.1']\nmethods=['autodiff']\n[embree]\nresolutions=[16, 64]\nrays=300\n[[surface]]\nname='es'\nkind='sphere'\nradius=1.0\n[[surface]]\nname='et'\nkind='torus'\nmajor=1.0\nminor=0.25\n",
    );
    let out = d.join("o");
    let o = run(&["run", &case, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stdout));
    let mut r = csv::Reader::from_path(out.join("embree.csv")).unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(rows.len(), 4);
    for x in &rows {
        assert_eq!(&x[8], "0", "genuine disagreements on {} n={}", &x[1], &x[2]);
        assert!(x[6].parse::<usize>().unwrap() >= 280, "agreement on {} n={}: {}", &x[1], &x[2], &x[6]);
    }
    // Finer mesh, smaller error (O(h²)).
    let err = |s: &str, n: &str| rows.iter().find(|x| &x[1] == s && &x[2] == n).unwrap()[10].parse::<f64>().unwrap();
    assert!(err("es", "64") < err("es", "16") / 4.0);
    assert!(out.join("plots/embree-convergence.png").exists());
}

#[test]
fn extremes_write_surface_sweeps_pareto_tables_and_error_images() {
    let d = tmpdir("extremes");
    let case = write_case(
        &d,
        "x.toml",
        "name='x'\nsamples=1\nformulas=['3.1']\nexpect_fail=['3.1']\n\
         [rays]\nmethods=['implicit/quartic-odm','torus-shifted/quartic-odm','implicit/quartic-ferrari']\n\
         [image]\nsize=12\ncameras=[{name='near', eye=[0.5,-4.0,2.0], look_at=[0.0,0.0,0.0], fov=40.0}]\n\
         [[surface]]\nname='t'\nkind='torus'\nmajor=1.0\nminor=0.5\nvary={kind='thin', exponents=[1, 5], step=2}\n",
    );
    let out = d.join("o");
    let o = run(&["run", &case, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stdout));
    // One surface per exponent, rays tagged by family; expectations judged for `t` as a whole.
    let sweeps = std::fs::read_to_string(out.join("sweeps.csv")).unwrap();
    for k in ["1", "3", "5"] {
        assert!(sweeps.contains(&format!("x,t,thin-tube,torus-shifted/quartic-odm,{k}.0,k={k},")), "{sweeps}");
    }
    // Pareto rows per family, with a front.
    let pareto = std::fs::read_to_string(out.join("pareto.csv")).unwrap();
    assert!(pareto.lines().any(|l| l.starts_with("x/thin-graze,torus-shifted/quartic-odm,3,")), "{pareto}");
    assert!(pareto.lines().skip(1).any(|l| l.ends_with(",true")), "{pareto}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("## Intersections: what to use for what accuracy"));
    assert!(md.contains("**x/thin-graze** — ≤ 1e-12:"), "{md}");
    // Error images: 3 surfaces × (3 methods + normal, K, H), each a 12 × 12 PNG, plus the legend.
    let images = std::fs::read_to_string(out.join("images.csv")).unwrap();
    assert_eq!(images.lines().count(), 1 + 3 * 6, "{images}");
    let png = std::fs::read(out.join("images/t@k=3-near-torus-shifted_quartic-odm.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_eq!(u32::from_be_bytes(png[16..20].try_into().unwrap()), 12);
    assert!(out.join("images/legend.png").exists());
    assert!(std::fs::read_to_string(out.join("index.html")).unwrap().contains("images/t@k=1-near-normal.png"));
    // Sharded runs merge to the same images.
    let mut shards = vec![];
    for k in 1..=2 {
        let sd = d.join(format!("s{k}"));
        let o = run(&["run", &case, "--shard", &format!("{k}/2"), "--out", sd.to_str().unwrap()]);
        assert!(o.status.code().is_some_and(|c| c <= 1));
        shards.push(sd.to_str().unwrap().to_string());
    }
    let merged = d.join("merged");
    let o = bin().args(["merge", &shards[0], &shards[1], "--out", merged.to_str().unwrap()]).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(merged.join("images.csv")).unwrap(), images);
    assert_eq!(std::fs::read(merged.join("images/t@k=3-near-torus-shifted_quartic-odm.png")).unwrap(), png);
}

/// `--reference exact` (the exact path only) and the default filtered reference give the
/// same bytes on the lecture's cases (rays of the sphere, torus, ellipsoid and the deformed
/// quadrics), and the environment says which ran and what the filter decided.
#[test]
fn the_filtered_and_the_exact_reference_write_the_same_rows() {
    let d = tmpdir("reference");
    let (f, e) = (d.join("filtered"), d.join("exact"));
    let rf = run(&["run", &cases(), "--out", f.to_str().unwrap()]);
    let re = run(&["run", &cases(), "--out", e.to_str().unwrap(), "--reference", "exact"]);
    assert!(rf.status.code() == re.status.code() && matches!(rf.status.code(), Some(0 | 1)), "{rf:?}");
    for file in ["checks.csv", "summary.csv", "lecture.csv", "findings.csv"] {
        assert!(std::fs::read(f.join(file)).unwrap() == std::fs::read(e.join(file)).unwrap(), "{file} differs");
    }
    let env = |dir: &Path| -> serde_json::Value {
        serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()["environment"]
            ["reference"]
            .clone()
    };
    let (a, b) = (env(&f), env(&e));
    assert_eq!(a["exact_only"], false);
    assert!(a["filtered"].as_u64().unwrap() > 500 && a["filtered"].as_u64() > a["exact"].as_u64(), "{a}");
    assert_eq!((b["exact_only"].as_bool(), b["filtered"].as_u64()), (Some(true), Some(0)), "{b}");
    assert_eq!(b["exact"].as_u64().unwrap(), a["filtered"].as_u64().unwrap() + a["exact"].as_u64().unwrap(), "the same polynomials");
    assert!(std::fs::read_to_string(f.join("report.md")).unwrap().contains("decided by the filter"));
    // Per input family (reference.csv): every ray family of the cases has a row, their sums
    // stay within the run's totals, and the exact path's rows show no filtered polynomial.
    let per_family = |dir: &Path| -> Vec<(String, String, u64, u64)> {
        let mut r = csv::Reader::from_path(dir.join("reference.csv")).unwrap();
        let h = r.headers().unwrap().clone();
        let col = |name: &str| h.iter().position(|x| x == name).unwrap();
        let (src, fam, fi, ex) = (col("source"), col("family"), col("filtered"), col("exact"));
        r.records()
            .map(|x| {
                let x = x.unwrap();
                (x[src].to_string(), x[fam].to_string(), x[fi].parse().unwrap(), x[ex].parse().unwrap())
            })
            .collect()
    };
    let (pf, pe) = (per_family(&f), per_family(&e));
    assert!(pf.iter().any(|(s, fam, n, _)| s == "rays" && fam == "random" && *n > 0), "{pf:?}");
    let sum = |rows: &[(String, String, u64, u64)]| rows.iter().map(|r| r.2 + r.3).sum::<u64>();
    assert!(sum(&pf) > 0 && sum(&pf) <= a["filtered"].as_u64().unwrap() + a["exact"].as_u64().unwrap(), "{pf:?}");
    assert_eq!(sum(&pf), sum(&pe), "the same calls on both paths");
    assert!(pe.iter().all(|r| r.2 == 0), "{pe:?}");
    assert!(a["undecided"].is_object(), "{a}");
    let typo = run(&["run", &cases(), "--out", d.join("t").to_str().unwrap(), "--reference", "exakt"]);
    assert_eq!(typo.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&typo.stderr).contains("filtered, exact"), "{}", String::from_utf8_lossy(&typo.stderr));
    assert!(!d.join("t").exists());
}

/// The exit status of surfbench with its stdout a pipe whose reader has gone (`… | head -0`).
fn exit_with_stdout_closed(args: &[&str]) -> Option<i32> {
    let mut child = bin().args(args).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::null()).spawn().unwrap();
    drop(child.stdout.take());
    child.wait().unwrap().code()
}

#[test]
fn a_closed_stdout_never_changes_the_verdict() {
    let d = tmpdir("closed-stdout");
    let failing = write_case(&d, "f.toml", "name='f'\nsamples=4\nformulas=['4.1a']\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n");
    for fmt in ["text", "json"] {
        let out = d.join(format!("o-{fmt}"));
        assert_eq!(exit_with_stdout_closed(&["run", &failing, "--out", out.to_str().unwrap(), "--format", fmt]), Some(1), "{fmt}");
        assert!(out.join("index.html").is_file(), "the report is whole");
    }
    // A passing run stays 0, and bad input stays 2.
    let ok = write_case(&d, "ok.toml", "name='ok'\nsamples=2\nformulas=['2.1']\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n");
    assert_eq!(exit_with_stdout_closed(&["run", &ok, "--out", d.join("ok").to_str().unwrap()]), Some(0));
    assert_eq!(exit_with_stdout_closed(&["run", d.join("absent.toml").to_str().unwrap(), "--out", d.join("x").to_str().unwrap()]), Some(2));
}

#[test]
fn a_damaged_or_hostile_baseline_is_refused_naming_its_line() {
    let d = tmpdir("baseline-hostile");
    let case = write_case(
        &d,
        "ok.toml",
        "name='ok'\nsamples=2\nformulas=['2.1']\n[rays]\nrandom=20\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n",
    );
    let base = d.join("base");
    assert_eq!(run(&["run", &case, "--out", base.to_str().unwrap()]).status.code(), Some(0));
    let summary = std::fs::read_to_string(base.join("summary.csv")).unwrap();
    let timings = std::fs::read_to_string(base.join("timings.csv")).unwrap();
    let tamper = |name: &str, summary: &str, timings: &str| -> String {
        let b = d.join(name);
        std::fs::create_dir_all(&b).unwrap();
        std::fs::write(b.join("summary.csv"), summary).unwrap();
        std::fs::write(b.join("timings.csv"), timings).unwrap();
        b.display().to_string()
    };
    // A repeated key: a clean copy of a row after its failing one would win.
    let mut lines: Vec<&str> = summary.lines().collect();
    lines.insert(2, lines[1]);
    let repeated = tamper("repeated", &(lines.join("\n") + "\n"), &timings);
    // Times of NaN, ∞ and below zero.
    let t: Vec<&str> = timings.lines().collect();
    let mut f: Vec<String> = t[1].split(',').map(String::from).collect();
    let mut bad_times = vec![];
    for v in ["NaN", "inf", "-5.0"] {
        f[4] = v.into();
        bad_times.push(tamper(&format!("t{v}"), &summary, &format!("{}\n{}\n", t[0], f.join(","))));
    }
    for b in std::iter::once(&repeated).chain(&bad_times) {
        let o = bin().args(["compare", b, base.to_str().unwrap()]).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{b}: {err}");
        assert!(err.contains("line 2") || err.contains("line 3"), "{b}: {err}");
        let out = d.join("never");
        let o = bin().args(["run", &case, "--out", out.to_str().unwrap(), "--baseline", b]).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{b}");
        assert!(!out.exists(), "worked before refusing the baseline");
    }
    let err = String::from_utf8_lossy(&bin().args(["compare", &repeated, base.to_str().unwrap()]).output().unwrap().stderr).to_string();
    assert!(err.contains("line 3: the row `ok | 2.1") && err.contains("repeats line 2"), "{err}");
    // The untouched baseline is accepted.
    assert_eq!(bin().args(["compare", base.to_str().unwrap(), base.to_str().unwrap()]).output().unwrap().status.code(), Some(0));
}

#[test]
fn an_expectation_that_matches_nothing_is_reported() {
    let d = tmpdir("stale-expect");
    // 4.2b is declared, but the case runs 2.1 only.
    let case = write_case(
        &d,
        "s.toml",
        "name='s'\nsamples=2\nformulas=['2.1']\nexpect_fail=['4.2b', '2.1@ball']\n[[surface]]\nname='ball'\nkind='sphere'\nradius=1.0\n",
    );
    let out = d.join("out");
    let o = bin().args(["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    // 2.1@ball fires (and passes: that fails the run); 4.2b matches nothing (a warning).
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("warning: expect_fail s / 4.2b matches no check row"), "{err}");
    assert!(!err.contains("s / 2.1@ball matches"), "{err}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["stale_expectations"], serde_json::json!(["s / 4.2b"]));
    assert!(std::fs::read_to_string(out.join("report.md")).unwrap().contains("Expectations that match nothing"));
    // A filtered run holds part of the rows: no warning.
    let o = bin().args(["run", &case, "--out", out.to_str().unwrap(), "--quiet", "--filter", "nothing/*"]).output().unwrap();
    assert!(!String::from_utf8_lossy(&o.stderr).contains("matches no check row"));
}

#[test]
fn a_fifo_is_no_case_file_and_an_escape_in_the_commit_never_reaches_report_md() {
    let d = tmpdir("fifo-esc");
    let fifo = d.join("pipe.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let o = bin().args(["run", fifo.to_str().unwrap(), "--out", d.join("x").to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("pipe.toml: a FIFO (named pipe), not a case file"), "{err}");
    let case = write_case(&d, "ok.toml", "name='ok'\nsamples=2\nformulas=['2.1']\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n");
    let out = d.join("out");
    let o = bin()
        .args(["run", &case, "--out", out.to_str().unwrap(), "--quiet"])
        .env("SURFBENCH_COMMIT", "abc\u{1b}[2J\u{1b}]0;pwned\u{7}")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(!md.contains('\u{1b}') && !md.contains('\u{7}'), "a raw control character in report.md");
    assert!(md.contains("abc"), "the commit is shown");
}

#[test]
fn threads_beyond_the_cap_are_capped_with_a_warning() {
    let d = tmpdir("threads-cap");
    let case = write_case(&d, "ok.toml", "name='ok'\nsamples=2\nformulas=['2.1']\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n");
    let o = bin().args(["run", &case, "--out", d.join("o").to_str().unwrap(), "--quiet", "--threads", "100000"]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("--threads 100000: capped at 256"), "{err}");
    let run: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("o/run.json")).unwrap()).unwrap();
    assert_eq!(run["env"]["threads"], 256);
}

#[test]
fn run_outside_the_repository_names_the_working_directory() {
    let d = tmpdir("outside");
    let o = bin().current_dir(&d).args(["run", "--out", "o"]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("cases: no such file or directory (looked in") && err.contains(d.file_name().unwrap().to_str().unwrap()), "{err}");
    assert!(!d.join("o").exists());
}

#[test]
fn status_words_are_coloured_only_when_asked_or_on_a_terminal() {
    let d = tmpdir("color");
    let failing = write_case(&d, "f.toml", "name='f'\nsamples=4\nformulas=['4.1a']\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n");
    let out = d.join("o");
    let go = |extra: &[&str], no_color: bool| -> String {
        let mut c = bin();
        c.args(["run", &failing, "--out", out.to_str().unwrap(), "--quiet"]).args(extra);
        if no_color {
            c.env("NO_COLOR", "1");
        }
        String::from_utf8_lossy(&c.output().unwrap().stdout).to_string()
    };
    let always = go(&["--color", "always"], true);
    assert!(always.starts_with("\u{1b}[1;31mFAIL\u{1b}[0m: "), "{always:?}");
    // A pipe (auto), NO_COLOR, and never: plain.
    for s in [go(&[], false), go(&["--color", "auto"], true), go(&["--color", "never"], false)] {
        assert!(!s.contains('\u{1b}') && s.starts_with("FAIL: "), "{s:?}");
    }
}
