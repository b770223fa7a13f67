//! Nothing outside `--out` is lost, `--out` survives kills and concurrent runs, and `merge`
//! refuses shards that are not whole.

use crate::common;
use common::{bin, run, tmpdir, write_case};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::Stdio;

const CASE: &str = "name='tiny'\nsamples=2\nformulas=['4.1b']\nmethods=['autodiff']\n[[surface]]\nname='a'\nkind='sphere'\nradius=1.0\n[[surface]]\nname='b'\nkind='torus'\nmajor=1.0\nminor=0.3\n[[surface]]\nname='c'\nkind='ellipsoid'\naxes=[1.0, 2.0, 0.5]\n";

fn tiny(d: &Path) -> String {
    write_case(d, "tiny.toml", CASE)
}

fn go(args: &[&str]) -> (Option<i32>, String) {
    let (code, _, err) = run(args);
    (code, err)
}

#[test]
fn out_never_replaces_what_is_not_a_report() {
    let d = tmpdir("out-foreign");
    let case = tiny(&d);
    // A folder with someone's file.
    let thesis = d.join("mine");
    std::fs::create_dir(&thesis).unwrap();
    std::fs::write(thesis.join("thesis.tex"), "precious").unwrap();
    let (code, err) = go(&["run", &case, "--out", thesis.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("not a surfbench report"), "{err}");
    assert_eq!(std::fs::read_to_string(thesis.join("thesis.tex")).unwrap(), "precious");
    // The folder of the case files.
    let (code, err) = go(&["run", &case, "--out", d.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("holds the case file"), "{err}");
    assert!(Path::new(&case).exists());
    // A regular file, a device, `.`, `..`.
    let file = d.join("notes.txt");
    std::fs::write(&file, "keep").unwrap();
    for out in [file.to_str().unwrap(), "/dev/null", ".", "..", "/"] {
        let (code, err) = go(&["run", &case, "--out", out, "--quiet"]);
        assert_eq!(code, Some(2), "{out}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
    assert!(Path::new("/dev/null").exists());
    // A report folder is replaced, and only it.
    let out = d.join("report");
    assert_eq!(go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).0, Some(0));
    assert!(out.join(".surfbench-report").exists());
    assert_eq!(go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).0, Some(0));
    let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    assert!(names.iter().all(|n| !n.starts_with(".surfbench-")), "leftovers: {names:?}");
}

/// Start a run that pauses inside the replace; return it once it says so.
fn paused_run(case: &str, out: &Path, exchange: bool) -> std::process::Child {
    let mut cmd = bin();
    cmd.args(["run", case, "--out", out.to_str().unwrap(), "--quiet"])
        .env("SURFBENCH_TEST_HOOK", "pause-in-replace")
        .stderr(Stdio::piped())
        .stdout(Stdio::null());
    if !exchange {
        cmd.env("SURFBENCH_NO_RENAME_EXCHANGE", "1");
    }
    let mut child = cmd.spawn().unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.as_mut().unwrap()).read_line(&mut line).unwrap();
    assert!(line.contains("paused"), "{line}");
    child
}

#[test]
fn a_kill_in_the_replace_loses_nothing_and_a_second_run_refuses_while_one_writes() {
    for exchange in [true, false] {
        let d = tmpdir(&format!("kill-{exchange}"));
        let case = tiny(&d);
        let out = d.join("latest");
        assert_eq!(go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).0, Some(0));
        let before = std::fs::read(out.join("checks.csv")).unwrap();
        let mut child = paused_run(&case, &out, exchange);
        // A second run into the same folder refuses while the first holds it.
        let (code, err) = go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]);
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("another surfbench run"), "{err}");
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        if exchange {
            assert!(out.join("checks.csv").exists(), "the exchange never leaves the folder missing");
        }
        // The next run restores or cleans up, and succeeds.
        let (code, err) = go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]);
        assert_eq!(code, Some(0), "{err}");
        assert_eq!(std::fs::read(out.join("checks.csv")).unwrap(), before, "same seed, same rows");
        let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
        assert!(names.iter().all(|n| !n.starts_with(".surfbench-")), "leftovers: {names:?}");
    }
}

#[test]
fn a_killed_fallback_replace_is_restored_by_the_next_run() {
    let d = tmpdir("restore");
    let case = tiny(&d);
    let out = d.join("latest");
    assert_eq!(go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).0, Some(0));
    let mut child = paused_run(&case, &out, false);
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "killed between the two renames");
    // Even a command that fails later restores the previous report first.
    let (_, err) = go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet", "--filter", "nomatch"]);
    assert!(err.contains("matches no work item"), "{err}");
    let (code, err) = go(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.join("checks.csv").exists());
}

fn shards(d: &Path, case: &str, n: usize, seed: &str) -> Vec<String> {
    (1..=n)
        .map(|k| {
            let s = d.join(format!("s{k}-{seed}"));
            let (code, err) = go(&["run", case, "--out", s.to_str().unwrap(), "--shard", &format!("{k}/{n}"), "--seed", seed, "--quiet"]);
            assert!(code.is_some_and(|c| c <= 1), "{err}");
            s.to_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn merge_refuses_shards_that_are_not_whole() {
    let d = tmpdir("merge");
    let case = tiny(&d);
    let s = shards(&d, &case, 3, "0");
    let merged = d.join("merged");
    let m = |dirs: &[&str]| {
        let mut a = vec!["merge"];
        a.extend(dirs);
        a.extend(["--out", merged.to_str().unwrap()]);
        go(&a)
    };
    assert_eq!(m(&[&s[0], &s[1], &s[2]]).0, Some(0));
    let (code, err) = m(&[&s[0], &s[2]]);
    assert_eq!(code, Some(2));
    assert!(err.contains("shard 2/3 is missing"), "{err}");
    // A shard folder that does not exist is named as such (two missing paths once looked
    // like the same folder, and the merge said --out was one of its shards).
    let gone = d.join("no-such-shard");
    let (code, err) = go(&["merge", &s[0], gone.to_str().unwrap(), "--out", d.join("new-merge").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no-such-shard") && !err.contains("one of the shards being merged"), "{err}");
    let (code, err) = m(&[&s[0], &s[1], &s[1]]);
    assert_eq!(code, Some(2));
    assert!(err.contains("both shard 2/3"), "{err}");
    let other = shards(&d, &case, 3, "5");
    let (code, err) = m(&[&s[0], &other[1], &s[2]]);
    assert_eq!(code, Some(2));
    assert!(err.contains("seed"), "{err}");
    // Truncated, emptied, cut to its header, replaced by a folder.
    let checks = Path::new(&s[1]).join("checks.csv");
    let text = std::fs::read_to_string(&checks).unwrap();
    for bad in [&text[..text.len() / 2], "", text.lines().next().unwrap()] {
        std::fs::write(&checks, bad).unwrap();
        let (code, err) = m(&[&s[0], &s[1], &s[2]]);
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("checks.csv"), "{err}");
    }
    std::fs::remove_file(&checks).unwrap();
    std::fs::create_dir(&checks).unwrap();
    let (code, err) = m(&[&s[0], &s[1], &s[2]]);
    assert_eq!(code, Some(2));
    assert!(err.contains("checks.csv"), "{err}");
    assert!(merged.join("checks.csv").exists(), "the earlier merge is intact");
}

#[test]
fn merge_reads_only_files_inside_its_shards() {
    let d = tmpdir("merge-paths");
    let case = write_case(&d, "img.toml", "name='img'\nsamples=1\nformulas=['3.1']\n[rays]\nmethods=['sphere-geometric']\n[image]\nsize=8\ncameras=[{name='c', eye=[0.0,-4.0,0.0], look_at=[0.0,0.0,0.0], fov=40.0}]\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n");
    let s = d.join("s");
    assert_eq!(go(&["run", &case, "--out", s.to_str().unwrap(), "--quiet"]).0, Some(0));
    std::fs::write(d.join("secret.png"), "outside").unwrap();
    let idx = s.join("images.csv");
    let text = std::fs::read_to_string(&idx).unwrap();
    let first_file = text.lines().nth(1).unwrap().split(',').nth(3).unwrap().to_string();
    std::fs::write(&idx, text.replacen(&first_file, "../../secret", 1)).unwrap();
    let (code, err) = go(&["merge", s.to_str().unwrap(), "--out", d.join("m").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("images.csv"), "{err}");
}

#[test]
fn names_holding_html_are_shown_never_rendered() {
    let d = tmpdir("html-names");
    let case = write_case(
        &d,
        "h.toml",
        "name = \"x<b onmouseover='alert(2)'>\\\"&amp\"\nsamples = 2\nformulas = [\"2.1\", \"3.1\"]\nmethods = [\"autodiff\"]\n[rays]\nrandom = 3\n[image]\nsize = 8\ncameras = [{ name = \"front\", eye = [0.0, -5.0, 0.0], look_at = [0.0, 0.0, 0.0], fov = 40.0 }]\n[[surface]]\nname = \"<img src=x onerror=alert(1)>\"\nkind = \"sphere\"\nradius = 1.0\n",
    );
    let out = d.join("o");
    let (code, err) = go(&["run", &case, "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(html.contains("&lt;img src=x onerror=alert(1)&gt;"), "the name is not shown");
    // Parsed as a browser would: no element carries an event handler, and no <img> or <b>
    // element comes from a name.
    let py = "import sys,html.parser\nclass P(html.parser.HTMLParser):\n  def handle_starttag(s,t,a):\n    for k,v in a:\n      assert not k.startswith('on'), (t,k,v)\n    if t=='img': assert dict(a).get('src','').startswith(('images/','plots/')), a\nP().feed(open(sys.argv[1]).read())\nprint('ok')\n";
    let o = std::process::Command::new("python3").args(["-c", py, out.join("index.html").to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(!md.contains("<img") && !md.contains("<b "), "report.md renders a name as HTML");
    assert!(md.contains("&lt;img src=x onerror=alert(1)&gt;"));
    // The CSV keeps the name as written; file names are reduced to a fixed alphabet.
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert!(checks.contains("<img src=x onerror=alert(1)>"));
    for sub in ["images", "plots"] {
        for e in std::fs::read_dir(out.join(sub)).unwrap() {
            let n = e.unwrap().file_name().to_string_lossy().to_string();
            assert!(n.chars().all(|c| c.is_ascii_alphanumeric() || "._-=@".contains(c)), "{sub}/{n}");
        }
    }
    let py = "import sys,glob,xml.dom.minidom as m\nfor f in glob.glob(sys.argv[1]+'/plots/*.svg')+[sys.argv[1]+'/junit.xml']: m.parse(f)\nprint('ok')\n";
    let o = std::process::Command::new("python3").args(["-c", py, out.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The legal inputs that once ran for minutes (issue #16): a ray from 1e200 (its F(L(t))
/// coefficients overflow), a ray down the torus axis from its centre (companion-eigen's
/// Schur loop, which now converges), and an empty quadric (the sample search). Each ends quickly with failed rows
/// that say what gave up, and the methods that can answer still do.
#[test]
fn inputs_that_once_ran_for_minutes_end_with_rows_that_say_what_gave_up() {
    let d = tmpdir("once-slow");
    let case = write_case(
        &d,
        "slow.toml",
        "name = \"once-slow\"\nsamples = 4\nformulas = [\"2.1\", \"3.1\"]\nmethods = [\"autodiff\"]\n[rays]\nexplicit = [{ origin = [1e200, 0.0, 0.0], dir = [-1.0, 0.0, 0.0] }, { origin = [0.0, 0.0, 0.0], dir = [0.0, 0.0, 1.0] }]\n[[surface]]\nname = \"sphere\"\nkind = \"sphere\"\nradius = 1.0\n[[surface]]\nname = \"torus\"\nkind = \"torus\"\nmajor = 1.0\nminor = 0.5\n[[surface]]\nname = \"empty\"\nkind = \"quadric\"\ncoeffs = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]\n",
    );
    let out = d.join("o");
    let (code, _, err) = common::run_bounded(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"], 120);
    assert_eq!(code, Some(1), "{err}");
    let mut rd = csv::Reader::from_path(out.join("checks.csv")).unwrap();
    let h = rd.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (s, m, k, met, pass, val, refv) =
        (col("surface"), col("method"), col("sample"), col("metric"), col("pass"), col("value"), col("reference"));
    let rows: Vec<csv::StringRecord> = rd.records().map(Result::unwrap).collect();
    let find = |surf: &str, method: &str, sample: &str, metric: &str| -> &csv::StringRecord {
        rows.iter()
            .find(|r| &r[s] == surf && &r[m] == method && &r[k] == sample && &r[met] == metric)
            .unwrap_or_else(|| panic!("no row {surf} {method} {sample} {metric}"))
    };
    // The empty quadric: a failed row that gave up, not "0 checks, pass".
    let g = find("empty", "-", "0", "gave-up");
    assert_eq!(&g[pass], "false");
    assert!(g[val].contains("found 0 of 4 points"), "{:?}", g);
    // The far ray: its two hits (1e200 ± 1 round to one f64) are both in the reference, the
    // scaled Hearn–Baker form finds both, and the f64 polynomial methods say why they cannot.
    let hb = find("sphere", "sphere-geometric", "0", "misclassified");
    assert_eq!(&hb[pass], "true", "{:?}", hb);
    // (They are one f64 apart: a cluster, either way for the count; both found.)
    assert!(hb[refv].starts_with("2 hits"), "{:?}", hb);
    // From 1e200 the ray problem's own floor (one rounding of the origin, normwise: 64·ε·1e200)
    // dwarfs the unit torus: its four hits are one cluster that may be reported or not.
    let t = find("torus", "torus-shifted/quartic-odm", "0", "misclassified");
    assert_eq!(&t[refv], "4 hits (4 either way)");
    let f = find("sphere", "implicit/quadratic-stable", "0", "t-rel");
    assert_eq!(&f[pass], "false");
    assert!(f[val].contains("leaves the f64 range"), "{:?}", f);
    // The torus axis ray misses (F(L(t)) = (t² + 0.75)² has roots of equal modulus):
    // companion-eigen's Schur iteration once cycled there and gave up within its cap; since
    // Reliability III it retries after an orthogonal similarity and answers, like the others.
    let c = find("torus", "implicit/companion-eigen", "1", "t-rel");
    assert_eq!(&c[pass], "true", "{:?}", c);
    assert_eq!(&find("torus", "implicit/quartic-odm", "1", "misclassified")[pass], "true");
}

#[test]
fn merge_refuses_rows_out_of_work_item_order() {
    // A report whose manifest is consistent but whose checks.csv holds the items' rows in
    // another order: the streaming merge reads each shard once, so it must say so, not drop rows.
    use sha2::Digest;
    let d = tmpdir("merge-order");
    let case = tiny(&d);
    let s = d.join("s");
    assert_eq!(go(&["run", &case, "--out", s.to_str().unwrap(), "--quiet"]).0, Some(0));
    let merged = d.join("m");
    assert_eq!(go(&["merge", s.to_str().unwrap(), "--out", merged.to_str().unwrap()]).0, Some(0), "a whole run merges alone");
    let checks = s.join("checks.csv");
    let text = std::fs::read_to_string(&checks).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[1..].reverse();
    let bad = lines.join("\n") + "\n";
    std::fs::write(&checks, &bad).unwrap();
    let run_json = s.join("run.json");
    let mut run: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&run_json).unwrap()).unwrap();
    let sum: String = sha2::Sha256::digest(bad.as_bytes()).iter().map(|b| format!("{b:02x}")).collect();
    for f in run["manifest"]["files"].as_array_mut().unwrap() {
        if f["name"] == "checks.csv" {
            f["sha256"] = serde_json::Value::String(sum.clone());
        }
    }
    std::fs::write(&run_json, serde_json::to_string_pretty(&run).unwrap()).unwrap();
    let (code, err) = go(&["merge", s.to_str().unwrap(), "--out", merged.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("checks.csv: line ") && err.contains("work-item order"), "{err}");
    assert!(merged.join("checks.csv").exists(), "the earlier merge is intact");
    let names: Vec<String> = std::fs::read_dir(&d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    assert!(names.iter().all(|n| !n.starts_with(".surfbench-")), "leftovers: {names:?}");
}
