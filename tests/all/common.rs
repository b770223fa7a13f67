//! Helpers shared by the integration tests: running the binary, temporary folders, case
//! files, and the proptest configuration (fixed seed, overridable from the environment).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `surfbench` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_surfbench"))
}

/// Run it and return (exit status, stdout, stderr).
pub fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let o = bin().args(args).output().expect("the binary runs");
    (o.status.code(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

/// Run it with `--quiet` appended (for `run`).
pub fn run_quiet(args: &[&str]) -> Output {
    bin().args(args).arg("--quiet").output().expect("the binary runs")
}

/// A fresh temporary folder for one test.
pub fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("surfbench-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Write a case file into `dir` and return its path.
pub fn write_case(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// A path below the crate root.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The proptest configuration: `cases` cases from a fixed seed; SURFBENCH_PROPTEST_SEED
/// and PROPTEST_CASES override them.
pub fn proptest_config(cases: u32, seed: u64) -> proptest::test_runner::Config {
    let env = |k: &str| std::env::var(k).ok().and_then(|s| s.parse::<u64>().ok());
    proptest::test_runner::Config {
        cases: env("PROPTEST_CASES").map_or(cases, |n| n as u32),
        rng_seed: proptest::test_runner::RngSeed::Fixed(env("SURFBENCH_PROPTEST_SEED").unwrap_or(seed)),
        failure_persistence: None,
        ..proptest::test_runner::Config::default()
    }
}

/// The seed proptest runs use (for messages).
pub fn proptest_seed(default: u64) -> u64 {
    std::env::var("SURFBENCH_PROPTEST_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// Run it, killing it after `secs` seconds: a hang is a failure (this bounds a loop, it does
/// not time anything). Returns (exit status, stdout, stderr).
pub fn run_bounded(args: &[&str], secs: u64) -> (Option<i32>, String, String) {
    use std::io::Read;
    use std::process::Stdio;
    let mut child = bin().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("the binary runs");
    let (mut so, mut se) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let out = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = so.read_to_string(&mut s);
        s
    });
    let err = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = se.read_to_string(&mut s);
        s
    });
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(secs);
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if std::time::Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            panic!("`surfbench {}` ran past {secs} s", args.join(" ").chars().take(120).collect::<String>());
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    (status.code(), out.join().unwrap(), err.join().unwrap())
}

/// For a test that changes process-wide state (the solver registry, say): all integration
/// tests share one process, so the test body runs alone in a child process of this test
/// binary. Call it first with the test's full path (`module::name`): it returns `true` in
/// the child, where the body then runs; in the parent it runs the child, asserts that it
/// passed, and returns `false`.
pub fn in_own_process(test: &str) -> bool {
    const KEY: &str = "SURFBENCH_TEST_CHILD";
    if std::env::var(KEY).is_ok_and(|v| v == test) {
        return true;
    }
    let o = Command::new(std::env::current_exe().expect("the test binary"))
        .args([test, "--exact", "--test-threads=1", "--nocapture"])
        .env(KEY, test)
        .output()
        .expect("the test binary runs");
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{test} failed in its own process:\n{out}\n{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.contains("1 passed"), "{test} did not run in its own process:\n{out}");
    false
}
