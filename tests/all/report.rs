//! The report for its readers: the verdict first, machine-readable outputs that parse,
//! Markdown tables whose rows keep their width, every method drawn, honest statistics, and
//! the CLI's manners.

use crate::common;
use common::{bin, repo, run, run_quiet, tmpdir, write_case};
use std::io::Read;
use std::process::Stdio;

/// A small run with intersections (many methods), formulas and a failing expectation.
fn small_report(name: &str) -> std::path::PathBuf {
    let d = tmpdir(name);
    let out = d.join("o");
    let o = run_quiet(&[
        "run",
        repo("cases/lecture/rays.toml").to_str().unwrap(),
        repo("cases/lecture/sphere.toml").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[test]
fn summary_json_and_junit_xml_parse_and_say_how_the_run_went() {
    let out = small_report("machine");
    let py = "import json,sys,xml.dom.minidom as m\nj=json.load(open(sys.argv[1]))\nassert j['status']=='pass' and j['exit_code']==0, j['status']\nassert j['totals']['checks']>1000 and j['environment']['seed']==0\nassert all(isinstance(r['err_max'],(int,float)) or r['err_max'] in ('inf','-inf',None) for r in j['summary'])\nassert j['schema_version']==2\nimport jsonschema\njsonschema.Draft202012Validator(json.load(open(sys.argv[3]))).validate(j)\nassert {'formulas','methods','areas','regressions'} <= set(j)\nx=m.parse(sys.argv[2])\nts=x.getElementsByTagName('testsuites')[0]\nassert int(ts.getAttribute('tests'))==len(j['summary']), (ts.getAttribute('tests'), len(j['summary']))\nassert int(ts.getAttribute('failures'))==0\nassert len(x.getElementsByTagName('testcase'))==len(j['summary'])\nassert float(ts.getAttribute('time'))>0 and ts.getAttribute('timestamp')\nfor s in x.getElementsByTagName('testsuite'):\n    assert s.getAttribute('timestamp') and s.getAttribute('hostname') and s.getAttribute('time'), s.attributes.items()\n    p={e.getAttribute('name'): e.getAttribute('value') for e in s.getElementsByTagName('property')}\n    assert p['seed']=='0' and p['commit'] and p['run_id'], p\nassert all('.' not in c.getAttribute('classname') for c in x.getElementsByTagName('testcase'))\nprint('ok')\n";
    // Debian's python3 (.ci/deps installs python3-jsonschema for it).
    let o = std::process::Command::new("/usr/bin/python3")
        .args([
            "-c",
            py,
            out.join("summary.json").to_str().unwrap(),
            out.join("junit.xml").to_str().unwrap(),
            repo("docs/summary.schema.json").to_str().unwrap(),
        ])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    // --format json prints the same document on stdout.
    let d = tmpdir("json-stdout");
    let (code, stdout, _) = run(&[
        "run",
        repo("cases/lecture/sphere.toml").to_str().unwrap(),
        "--out",
        d.join("o").to_str().unwrap(),
        "--quiet",
        "--format",
        "json",
    ]);
    assert_eq!(code, Some(0));
    let v: serde_json::Value = serde_json::from_str(&stdout).expect("stdout is JSON");
    assert_eq!(v["status"], "pass");
}

/// Split a Markdown table row into cells at unescaped `|`.
fn cells(line: &str) -> usize {
    let (mut n, mut esc) = (0usize, false);
    for ch in line.trim().chars() {
        match (ch, esc) {
            ('\\', false) => esc = true,
            ('|', false) => n += 1,
            _ => esc = false,
        }
    }
    n.saturating_sub(1)
}

#[test]
fn markdown_rows_have_as_many_cells_as_their_header_and_the_verdict_comes_first() {
    let out = small_report("markdown");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let lines: Vec<&str> = md.lines().collect();
    let mut tables = 0;
    let mut i = 0;
    while i + 1 < lines.len() {
        if lines[i].starts_with('|') && lines[i + 1].starts_with("|---") {
            tables += 1;
            let width = cells(lines[i]);
            let mut j = i + 2;
            while j < lines.len() && lines[j].starts_with('|') {
                assert_eq!(cells(lines[j]), width, "line {}: {}", j + 1, lines[j]);
                j += 1;
            }
            i = j;
        } else {
            i += 1;
        }
    }
    assert!(tables > 10, "{tables} tables");
    let order = ["## Verdict", "## Counts", "## Environment", "**Contents:**", "## Findings"];
    let at: Vec<usize> = order.iter().map(|h| md.find(h).unwrap_or_else(|| panic!("{h} missing"))).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    let (v, t) = (html.find("id=\"verdict\"").unwrap(), html.find("class=\"toc\"").unwrap());
    assert!(v < html.find("id=\"environment\"").unwrap() && html.find("id=\"environment\"").unwrap() < t);
    assert!(html.contains("name=\"viewport\""));
}

#[test]
fn every_intersection_method_appears_in_a_plot() {
    let out = small_report("plots");
    let mut methods = std::collections::BTreeSet::new();
    for r in csv::Reader::from_path(out.join("checks.csv")).unwrap().records() {
        let r = r.unwrap();
        if &r[6] == "t-rel" {
            methods.insert(r[3].to_string());
        }
    }
    assert!(methods.len() > 8, "{methods:?}: more than a plot holds");
    let drawn: std::collections::BTreeSet<String> =
        csv::Reader::from_path(out.join("plots.csv")).unwrap().records().map(|r| r.unwrap()[2].to_string()).collect();
    let missing: Vec<_> = methods.iter().filter(|m| !drawn.contains(*m)).collect();
    assert!(missing.is_empty(), "not in any plot: {missing:?}");
    for r in csv::Reader::from_path(out.join("plots.csv")).unwrap().records() {
        assert!(out.join("plots").join(format!("{}.png", &r.unwrap()[0])).exists());
    }
}

#[test]
fn no_statistic_is_an_interpolation_against_a_cap() {
    // Rays at the heart's axes have triple roots that solvers split (wrong counts, ∞).
    let out = small_report("stats");
    let text = std::fs::read_to_string(out.join("summary.csv")).unwrap();
    for r in csv::Reader::from_reader(text.as_bytes()).records() {
        let r = r.unwrap();
        for i in 8..=10 {
            let v: f64 = r[i].parse().unwrap();
            assert!(v.is_infinite() || v.is_nan() || v < 1e300, "{}: {v}", &r[i]);
        }
    }
    assert!(text.contains(",inf,"), "some statistic is ∞");
}

#[test]
fn a_baseline_regression_fails_the_run_and_heads_the_report() {
    let d = tmpdir("baseline");
    // FD derivatives: errors ~1e-9, well above the comparison's 4ε floor.
    let case = write_case(
        &d,
        "c.toml",
        "name='c'\nsamples=4\nformulas=['4.1b']\nmethods=['fd-h1e-4']\n[[surface]]\nname='s'\nkind='sphere'\nradius=2.0\n",
    );
    let base = d.join("base");
    assert_eq!(run_quiet(&["run", &case, "--out", base.to_str().unwrap()]).status.code(), Some(0));
    // Pretend the baseline was 1000× more accurate.
    let p = base.join("summary.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut rows: Vec<csv::StringRecord> = csv::Reader::from_reader(text.as_bytes()).records().map(|r| r.unwrap()).collect();
    let header = csv::Reader::from_reader(text.as_bytes()).headers().unwrap().clone();
    for r in rows.iter_mut() {
        let e: f64 = r[8].parse().unwrap();
        let mut v: Vec<String> = r.iter().map(String::from).collect();
        v[8] = format!("{:e}", e / 1000.0);
        *r = csv::StringRecord::from(v);
    }
    let mut w = csv::Writer::from_path(&p).unwrap();
    w.write_record(&header).unwrap();
    for r in &rows {
        w.write_record(r).unwrap();
    }
    w.flush().unwrap();
    let out = d.join("new");
    let o = run_quiet(&["run", &case, "--out", out.to_str().unwrap(), "--baseline", base.to_str().unwrap(), "--error-factor", "2"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{stdout}");
    assert!(stdout.starts_with("FAIL") && stdout.contains("REGRESSION error-growth"), "{stdout}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    let verdict = &md[md.find("## Verdict").unwrap()..md.find("## Counts").unwrap()];
    assert!(verdict.contains("**FAIL**") && verdict.contains("error-growth"), "{verdict}");
    let csv_text = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    assert_eq!(csv_text.lines().filter(|l| l.starts_with("kind,")).count(), 1, "one header: {csv_text}");
    assert!(csv_text.lines().next().unwrap().ends_with(",ratio,p_value"));
    // `compare` prints a plain-text table with 3 significant digits; the other way round
    // the same change is an improvement, and nothing regressed (exit 0).
    let (code, text, _) = run(&["compare", base.to_str().unwrap(), out.to_str().unwrap(), "--error-factor", "2"]);
    assert_eq!(code, Some(1));
    assert!(text.starts_with("REGRESSION: 1 regression, 0 improvements") && !text.contains("\\|") && !text.contains("<a"), "{text}");
    assert!(text.contains("error-growth") && text.contains("1.00e3×"), "{text}");
    let (code, text, _) = run(&["compare", out.to_str().unwrap(), base.to_str().unwrap(), "--error-factor", "2"]);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.starts_with("PASS: 0 regressions") && text.contains("improvements:") && text.contains("error-shrink"), "{text}");
    let (code, json, _) = run(&["compare", out.to_str().unwrap(), base.to_str().unwrap(), "--error-factor", "2", "--format", "json"]);
    assert_eq!(code, Some(0));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["rows"].as_array().unwrap().is_empty() && v["improvements"][0]["kind"] == "error-shrink", "{json}");
    let (_, md, _) = run(&["compare", out.to_str().unwrap(), base.to_str().unwrap(), "--error-factor", "2", "--format", "md"]);
    assert!(md.starts_with("# surfbench compare") && md.contains("## Improvements"), "{md}");
    // An infinite factor would turn the check off: refused.
    let (code, _, err) = run(&["compare", base.to_str().unwrap(), out.to_str().unwrap(), "--error-factor", "inf"]);
    assert_eq!(code, Some(2), "{err}");
    // So would a baseline whose errors are negative (every new error is "smaller"): refused,
    // naming the file, the line and the field.
    let mut v: Vec<String> = rows[0].iter().map(String::from).collect();
    v[8] = "-1e300".into();
    let mut w = csv::Writer::from_path(&p).unwrap();
    w.write_record(&header).unwrap();
    w.write_record(&v).unwrap();
    w.flush().unwrap();
    let (code, _, err) = run(&["compare", base.to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("summary.csv") && err.contains("line 2") && err.contains("err_max"), "{err}");
}

#[test]
fn cli_manners() {
    // A broken pipe ends quietly.
    let mut child = bin().arg("tolerances").stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let mut first = [0u8; 8];
    child.stdout.as_mut().unwrap().read_exact(&mut first).unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    assert!(!err.contains("panicked") && status.code() == Some(0), "{status:?} {err}");
    // A mistyped subcommand gets clap's own suggestion.
    let (code, _, err) = run(&["runn"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("a similar subcommand exists: 'run'"), "{err}");
    // Negative numbers reach our own messages.
    let (code, _, err) = run(&["run", "--threads", "-1"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--threads -1: accepted is 1 or more"), "{err}");
    // A filter that matches nothing is an error, and nothing is written.
    let d = tmpdir("filter");
    let (code, _, err) =
        run(&["run", repo("cases/lecture/sphere.toml").to_str().unwrap(), "--filter", "nomatch*", "--out", d.join("o").to_str().unwrap()]);
    assert_eq!(code, Some(2));
    assert!(err.contains("matches no work item"), "{err}");
    assert!(!d.join("o").exists());
    // Long help lines wrap.
    let (_, help, _) = run(&["run", "--help"]);
    assert!(help.lines().all(|l| l.chars().count() <= 120), "{help}");
    // Short flags and examples.
    for f in ["-o, --out", "-q, --quiet", "-j, --threads", "-s, --seed", "Examples:"] {
        assert!(help.contains(f), "run --help lacks {f}: {help}");
    }
    // The top-level list gives each subcommand one line.
    let (_, top, _) = run(&["--help"]);
    let run_line = top.lines().find(|l| l.trim_start().starts_with("run ")).unwrap();
    assert!(run_line.contains("Run case files") && !top.contains("index.html"), "{top}");
}

#[test]
fn completions_man_pages_and_the_schema_are_generated() {
    let (code, bash, _) = run(&["completions", "bash"]);
    assert_eq!(code, Some(0));
    assert!(bash.contains("_surfbench()") && bash.contains("--plugin-timeout"), "{}", &bash[..bash.len().min(400)]);
    let (code, _, err) = run(&["completions", "tcsh"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("possible values") && err.contains("bash"), "{err}");
    let d = tmpdir("man");
    let (code, out, err) = run(&["man", "-o", d.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.contains("man pages"), "{out}");
    let page = std::fs::read_to_string(d.join("surfbench-exercise-grade.1")).unwrap();
    assert!(page.starts_with(".ie") || page.contains(".TH"), "{page}");
    assert!(page.contains("Gradescope") || page.contains("submissions"), "{page}");
    assert!(d.join("surfbench.1").exists() && d.join("surfbench-history-steps.1").exists());
    // A file where the folder should be: refused, the file untouched.
    let f = d.join("surfbench.1");
    let before = std::fs::read(&f).unwrap();
    let (code, _, err) = run(&["man", "-o", f.to_str().unwrap()]);
    assert_eq!(code, Some(2));
    assert!(err.contains("not a folder"), "{err}");
    assert_eq!(std::fs::read(&f).unwrap(), before);
    // The shipped schema is the one the types derive, and `surfbench schema` prints it.
    let (code, schema, _) = run(&["schema"]);
    assert_eq!(code, Some(0));
    let shipped = std::fs::read_to_string(repo("docs/summary.schema.json")).expect("docs/summary.schema.json is shipped");
    assert!(
        shipped == schema,
        "docs/summary.schema.json is stale: regenerate it with `surfbench schema > docs/summary.schema.json` (make docs)"
    );
}

#[test]
fn a_hex_float_radius_runs_and_the_worst_input_replays() {
    let d = tmpdir("hex");
    let case = write_case(&d, "h.toml", "name='h'\nsamples=1\nformulas=['4.1b']\nmethods=['autodiff']\n[[surface]]\nname='s'\nkind='sphere'\nradius=\"0x1.8p+0\"\npoints=[[\"0x1.8p+0\", 0, 0]]\n");
    let out = d.join("o");
    let o = run_quiet(&["run", &case, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert!(checks.contains("p=0x1.8p+0,0x0p+0,0x0p+0"), "{checks}");
    // K = 1/R² = 4/9 exactly in the reference.
    assert!(checks.contains("4.4444444444444442e-1"), "{checks}");
}

/// Every file states its units: each column of each CSV file of a report is in columns.csv
/// with a unit, and columns.csv lists no column a file does not have.
#[test]
fn columns_csv_names_the_unit_of_every_column_of_every_csv_file() {
    let out = small_report("columns");
    // A comparison too, so compare.csv exists.
    let (code, _, err) = run(&["compare", out.to_str().unwrap(), out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let mut listed: std::collections::BTreeMap<(String, String), String> = Default::default();
    let mut rd = csv::Reader::from_path(out.join("columns.csv")).expect("columns.csv is written");
    assert_eq!(rd.headers().unwrap().iter().collect::<Vec<_>>(), ["file", "column", "unit", "meaning"]);
    for r in rd.records().map(Result::unwrap) {
        assert!(!r[2].is_empty() && !r[3].is_empty(), "no unit or meaning: {r:?}");
        assert!(listed.insert((r[0].to_string(), r[1].to_string()), r[2].to_string()).is_none(), "listed twice: {r:?}");
    }
    let mut seen = std::collections::BTreeSet::new();
    for e in std::fs::read_dir(&out).unwrap().map(Result::unwrap) {
        let name = e.file_name().to_string_lossy().to_string();
        if !name.ends_with(".csv") {
            continue;
        }
        let mut rd = csv::Reader::from_path(e.path()).unwrap();
        for col in rd.headers().unwrap().iter() {
            assert!(listed.contains_key(&(name.clone(), col.to_string())), "{name}: column `{col}` has no unit in columns.csv");
            seen.insert((name.clone(), col.to_string()));
        }
    }
    for (file, col) in listed.keys() {
        if file == "(metric)" {
            continue;
        }
        assert!(seen.contains(&(file.clone(), col.clone())), "columns.csv lists {file} `{col}`, which no file of the report has");
    }
    // Every metric of checks.csv has its unit.
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    let mut rd = csv::Reader::from_reader(checks.as_bytes());
    let m = rd.headers().unwrap().iter().position(|c| c == "metric").unwrap();
    for r in rd.records().map(Result::unwrap) {
        assert!(listed.contains_key(&("(metric)".to_string(), r[m].to_string())), "metric `{}` has no unit", &r[m]);
    }
}
