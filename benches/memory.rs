//! The memory target of issue #15: peak RSS of `surfbench run` on random sphere rays with one
//! method, at growing ray counts, with the time of each (linear in rays?).
//!
//! `cargo bench --bench memory` (or `make bench-memory`); `SURFBENCH_MEMORY_RAYS` lists the
//! ray counts (default `1000,200000,1000000`). Under `cargo test` (no `--bench` argument) it
//! only checks that it works, on 1000 and 2000 rays. Each run is a child process measured by
//! `wait4`'s resource usage, so the figure is the whole process's peak resident set.

use std::path::Path;
use std::time::Instant;

/// Target: 2·10⁵ rays within this peak RSS, and 10⁶ about the same.
const TARGET_MB: f64 = 200.0;

fn case(dir: &Path, rays: usize) -> std::path::PathBuf {
    let p = dir.join(format!("mem{rays}.toml"));
    let text = format!(
        "name = \"mem{rays}\"\ndescription = \"memory: {rays} random sphere rays, one method\"\nsamples = 1\nformulas = [\"3.1\"]\n\n[rays]\nrandom = {rays}\nmethods = [\"sphere-geometric\"]\n\n[[surface]]\nname = \"s\"\nkind = \"sphere\"\nradius = 1.0\n"
    );
    std::fs::write(&p, text).expect("the case is written");
    p
}

/// Run the case; (peak RSS in MB, seconds, check rows).
fn measure(exe: &str, case: &Path, out: &Path) -> (f64, f64, usize) {
    let t0 = Instant::now();
    // Reaped by wait4 below (for its rusage), not by Child::wait.
    #[allow(clippy::zombie_processes)]
    let child = std::process::Command::new(exe)
        .arg("run")
        .arg(case)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .stdout(std::process::Stdio::null())
        .spawn()
        .expect("surfbench starts");
    let mut status = 0;
    // SAFETY: a zeroed rusage is a valid value; wait4 fills it for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = child.id() as libc::pid_t;
    // SAFETY: waiting for a child we spawned, with pointers to our own locals.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4 failed");
    assert!(libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0, "surfbench run failed on {}", case.display());
    let secs = t0.elapsed().as_secs_f64();
    // Counted as a stream: this process stays small, so a child it forks next does not start
    // with (and count in its peak RSS) a copy of a big buffer here.
    let rows = std::fs::File::open(out.join("checks.csv"))
        .map(|f| std::io::BufRead::lines(std::io::BufReader::new(f)).count().saturating_sub(1))
        .unwrap_or(0);
    (usage.ru_maxrss as f64 / 1024.0, secs, rows)
}

fn main() {
    let exe = env!("CARGO_BIN_EXE_surfbench");
    let bench = std::env::args().any(|a| a == "--bench");
    let default = if bench { "1000,200000,1000000" } else { "1000,2000" };
    let counts: Vec<usize> = std::env::var("SURFBENCH_MEMORY_RAYS")
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|s| s.trim().parse().expect("SURFBENCH_MEMORY_RAYS: comma-separated ray counts"))
        .collect();
    let dir = std::env::temp_dir().join(format!("surfbench-memory-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    println!("{:>9} {:>12} {:>10} {:>14} {:>12}", "rays", "check rows", "peak MB", "seconds", "µs per ray");
    let mut results = vec![];
    for &n in &counts {
        let out = dir.join(format!("out{n}"));
        let (mb, secs, rows) = measure(exe, &case(&dir, n), &out);
        let _ = std::fs::remove_dir_all(&out);
        println!("{n:>9} {rows:>12} {mb:>10.1} {secs:>14.2} {:>12.1}", secs * 1e6 / n as f64);
        results.push((n, mb, secs));
    }
    if let (Some(a), Some(b)) = (results.iter().find(|r| r.0 == 200_000), results.iter().find(|r| r.0 == 1_000_000)) {
        println!(
            "target: 2·10⁵ rays ≤ {TARGET_MB} MB: {} ({:.1} MB); 10⁶ / 2·10⁵ peak: {:.2}×; time ratio {:.2}× for 5× the rays",
            if a.1 <= TARGET_MB { "met" } else { "missed" },
            a.1,
            b.1 / a.1,
            b.2 / a.2
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
